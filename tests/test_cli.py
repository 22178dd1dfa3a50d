"""The CLI: output formats, Table I default, ``--config`` in every model-building subcommand,
and a one-line error for every bad input."""

import json
import subprocess
import sys

import pytest

from flexarm import paper_manipulator
from flexarm.cli import main
from flexarm.config import load_config
from flexarm.motion import simulate

ROBOT = {
    "arms": [{"length": 1.0, "E": 71e9, "rho": 2710, "area": 0.0012, "inertia": 9e-8}] * 2,
    "joint_angles_deg": [45, -15],
    "base": "clamped",
    "tip_mass": 0.0,
    "tip_inertia": 0.0,
    "elements_per_arm": 10,
}
#: The README's robot.json: a shorter, thinner second arm and a 0.5 kg payload.
README_ROBOT = {
    "arms": [
        {"length": 1.0, "E": 71e9, "rho": 2710, "area": 0.0012, "inertia": 9e-8},
        {"length": 0.8, "E": 71e9, "rho": 2710, "area": 0.0008, "inertia": 4e-8},
    ],
    "joint_angles_deg": [45, -15],
    "base": "clamped",
    "tip_mass": 0.5,
    "tip_inertia": 0.0,
    "elements_per_arm": 10,
}


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_gives_the_paper_configuration_frequencies(capsys):
    code, out, _ = run(capsys, "modal", "--nodes", "21", "--json")
    data = json.loads(out)
    assert code == 0
    assert [round(w, 2) for w in data["omega_rad_s"][:3]] == [39.26, 236.53, 683.55]
    assert data["n_nodes"] == 21 and data["n_dof"] == 63 and data["method"] == "cholesky"
    assert len(data["freq_hz"]) == 6


def test_table_output_and_pinned_base_shows_a_rigid_mode(capsys):
    code, out, _ = run(capsys, "modal", "--nodes", "9", "--base", "pinned", "--modes", "3")
    lines = out.splitlines()
    assert code == 0
    assert "shift of Eq. 24" in out
    assert lines[-3].split()[:2] == ["1", "0.0000"]


def test_config_file_equals_the_default(capsys, tmp_path):
    path = tmp_path / "robot.json"
    path.write_text(json.dumps(ROBOT))
    _, a, _ = run(capsys, "modal", "--config", str(path), "--json")
    _, b, _ = run(capsys, "modal", "--nodes", "21", "--json")
    assert json.loads(a)["omega_rad_s"] == json.loads(b)["omega_rad_s"]


def test_overrides_change_the_model(capsys):
    _, a, _ = run(capsys, "modal", "--json", "--theta2", "0")
    _, b, _ = run(capsys, "modal", "--json", "--tip-mass", "1.0")
    _, c, _ = run(capsys, "modal", "--json")
    assert json.loads(a)["omega_rad_s"] != json.loads(c)["omega_rad_s"]
    assert json.loads(b)["omega_rad_s"][0] < json.loads(c)["omega_rad_s"][0]


BAD = [
    (["modal", "--nodes", "20"], "nodes must be of the form 2*n + 1"),
    (["modal", "--nodes", "x"], "argument --nodes: invalid int value"),
    (["modal", "--elements-per-arm", "0"], "elements_per_arm must be an integer >= 1"),
    (["modal", "--nodes", "9", "--elements-per-arm", "4"], "not allowed with argument"),
    (["modal", "--base", "hinge"], "Manipulator.base must be one of"),
    (["modal", "--method", "magic"], "method must be one of"),
    (["modal", "--element", "shell"], "element must be one of"),
    (["modal", "--modes", "0"], "n_modes must be an integer >= 1"),
    (["modal", "--modes", "100", "--nodes", "9"], "n_modes must be at most"),
    (["modal", "--tip-mass", "-1"], "tip_mass must be a non-negative"),
    (["modal", "--theta1", "nan"], "joint_angles_deg[0] must be a finite"),
    (["modal", "--config", "missing.json"], "missing.json: no such file"),
    (["wobble"], "invalid choice"),
    ([], "required: command"),
]


@pytest.mark.parametrize(("argv", "message"), BAD)
def test_bad_input_exits_2_with_one_line(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1
    assert err.startswith("flexarm: error: ")
    assert message in err


BAD_CONFIGS = [
    ("{not json", "not valid JSON"),
    ("[1, 2]", "top level must be a JSON object"),
    (json.dumps({"arms": ROBOT["arms"]}), "missing field 'joint_angles_deg'"),
    (json.dumps({**ROBOT, "joint_angles_deg": [45]}), "one angle per arm (2)"),
    (json.dumps({**ROBOT, "arms": [{"length": 1.0}] * 2}), "field 'arms[0]' is missing 'E'"),
    (
        json.dumps({**ROBOT, "arms": [{**ROBOT["arms"][0], "E": -1}] * 2}),
        "field 'arms[0]': Arm.E must be a positive",
    ),
    (json.dumps({**ROBOT, "colour": "red"}), "unknown field(s) 'colour'"),
    (json.dumps({**ROBOT, "elements_per_arm": 0}), "elements_per_arm must be an integer >= 1"),
    (json.dumps({**ROBOT, "base": "glued"}), "Manipulator.base must be one of"),
]


@pytest.mark.parametrize("command", [["modal"], ["simulate", "--time", "1"]])
@pytest.mark.parametrize(("text", "message"), BAD_CONFIGS)
def test_bad_config_names_the_file_and_the_field(capsys, tmp_path, text, message, command):
    path = tmp_path / "robot.json"
    path.write_text(text)
    code, out, err = run(capsys, *command, "--config", str(path))
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert str(path) in err and message in err


def test_simulate_reads_the_same_robot_json_as_modal(capsys, tmp_path):
    """Table I's robot.json in ``simulate``: the straight-at-the-hub robot with theta2 = -15 deg
    from the file, the same end-of-arm figures as the library and as ``--theta2 -15``."""
    path = tmp_path / "robot.json"
    path.write_text(json.dumps(ROBOT))
    code, out, err = run(capsys, "simulate", "--config", str(path), "--time", "1", "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    _, same, _ = run(capsys, "simulate", "--theta2", "-15", "--time", "1", "--json")
    assert json.loads(same) == data
    r = simulate(paper_manipulator(joint_angles_deg=(0, -15)), move_time=1.0)
    assert data["omega1_rad_s"] == pytest.approx(r.arm.omega1, rel=1e-12)
    assert data["residual_amplitude_m"] == pytest.approx(r.residual_amplitude, rel=1e-12)
    _, straight, _ = run(capsys, "simulate", "--time", "1", "--json")  # default theta2 = 0
    assert json.loads(straight)["omega1_rad_s"] != data["omega1_rad_s"]


def test_readme_robot_json_in_modal_and_simulate(capsys, tmp_path):
    """Another robot (README): both subcommands solve the file's robot, not Table I's, and the
    command-line overrides apply on top of it."""
    path = tmp_path / "robot.json"
    path.write_text(json.dumps(README_ROBOT))
    robot, n = load_config(path)
    _, a, _ = run(capsys, "modal", "--config", str(path), "--json")
    _, b, _ = run(capsys, "modal", "--json")
    assert json.loads(a)["omega_rad_s"] != json.loads(b)["omega_rad_s"]
    code, out, _ = run(capsys, "simulate", "--config", str(path), "--time", "1", "--json")
    r = simulate(robot, move_time=1.0, elements_per_arm=n)
    assert code == 0
    assert json.loads(out)["peak_error_m"] == pytest.approx(r.peak_error, rel=1e-12)
    _, light, _ = run(
        capsys, "simulate", "--config", str(path), "--time", "1", "--json", "--tip-mass", "0"
    )
    assert json.loads(light)["omega1_rad_s"] > json.loads(out)["omega1_rad_s"]  # less payload


def test_python_dash_m_entry_point():
    proc = subprocess.run(
        [sys.executable, "-m", "flexarm", "modal", "--nodes", "9", "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0 and json.loads(proc.stdout)["n_nodes"] == 9
    proc = subprocess.run(
        [sys.executable, "-m", "flexarm", "modal", "--nodes", "8"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1


def test_python_dash_m_simulate_with_the_modal_robot_json(tmp_path):
    path = tmp_path / "robot.json"
    path.write_text(json.dumps(ROBOT))
    outputs = []
    for argv in (["modal", "--json"], ["simulate", "--time", "1", "--nodes", "9", "--json"]):
        proc = subprocess.run(
            [sys.executable, "-m", "flexarm", *argv, "--config", str(path)],
            capture_output=True,
            text=True,
            check=False,
        )
        assert proc.returncode == 0 and proc.stderr == ""
        outputs.append(json.loads(proc.stdout))
    assert outputs[0]["n_nodes"] == 21  # the file's elements_per_arm
    # the same clamped robot turned to theta1 = 0: the same omega1 up to the 9-node mesh error
    assert outputs[1]["omega1_rad_s"] == pytest.approx(outputs[0]["omega_rad_s"][0], rel=1e-3)
