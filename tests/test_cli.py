"""The CLI: output formats, Table I default, ``--config`` in every model-building subcommand,
and a one-line error for every bad input."""

import importlib.util
import json
import os
import subprocess
import sys

import pytest
from shared import run_cli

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


run = run_cli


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


def test_simulate_with_the_modal_robot_json(capsys, tmp_path):
    """One robot file in both subcommands (in process: ``python -m flexarm`` itself is
    test_python_dash_m_entry_point)."""
    path = tmp_path / "robot.json"
    path.write_text(json.dumps(ROBOT))
    outputs = []
    for argv in (["modal", "--json"], ["simulate", "--time", "1", "--nodes", "9", "--json"]):
        code, out, err = run(capsys, *argv, "--config", str(path))
        assert code == 0 and err == ""
        outputs.append(json.loads(out))
    assert outputs[0]["n_nodes"] == 21  # the file's elements_per_arm
    # the same clamped robot turned to theta1 = 0: the same omega1 up to the 9-node mesh error
    assert outputs[1]["omega1_rad_s"] == pytest.approx(outputs[0]["omega_rad_s"][0], rel=1e-3)


# ------------------------------------------------------------- the one handler of main()
def test_opensees_json_on_stdout_is_strict_json():
    """OpenSees prints to the console (and "Process 0 Terminating" at exit): stdout stays the
    JSON document alone."""
    if importlib.util.find_spec("openseespy") is None:  # not imported here: it prints at exit
        pytest.skip("openseespy is not installed")
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "flexarm",
            "modal",
            "--method",
            "opensees",
            "--nodes",
            "9",
            "--json",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    if proc.returncode == 2 and "openseespy" in proc.stderr:  # installed, not importable
        pytest.skip(proc.stderr)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert data["method"] == "opensees" and round(data["omega_rad_s"][0], 1) == 39.3


def chatty(monkeypatch):
    """modal() as LAPACK's error handler makes it: a message written to file descriptor 1."""
    import flexarm.cli.modal as command

    real = command.modal

    def modal(*args, **kwargs):
        os.write(1, b" ** On entry to DLASCL parameter number  4 had an illegal value\n")
        print("Python-level chatter")
        return real(*args, **kwargs)

    monkeypatch.setattr(command, "modal", modal)


def test_third_party_chatter_never_reaches_stdout(monkeypatch, capfd):
    chatty(monkeypatch)
    assert main(["modal", "--nodes", "9", "--json"]) == 0
    out, err = capfd.readouterr()
    assert json.loads(out)["n_nodes"] == 9 and "DLASCL" not in out + err
    assert main(["modal", "--nodes", "9", "--debug"]) == 0  # --debug shows it, on stderr
    out, err = capfd.readouterr()
    assert out.startswith("flexarm modal: 9 nodes") and "DLASCL" not in out
    assert "DLASCL" in err and "Python-level chatter" in err


def failing(monkeypatch, exc):
    import flexarm.cli.modal as command

    def modal(*args, **kwargs):
        raise exc

    monkeypatch.setattr(command, "modal", modal)


def test_an_internal_error_is_one_line_with_exit_1(monkeypatch, capsys):
    failing(monkeypatch, ZeroDivisionError("float division by zero\nin the solver"))
    code, out, err = run(capsys, "modal")
    assert code == 1 and out == ""
    assert err == (
        "flexarm: internal error: ZeroDivisionError: float division by zero | in the solver "
        "(please report; --debug shows the traceback)\n"
    )
    with pytest.raises(ZeroDivisionError):
        main(["--debug", "modal"])
    with pytest.raises(ZeroDivisionError):
        main(["modal", "--debug"])


def test_ctrl_c_exits_130_quietly(monkeypatch, capsys):
    failing(monkeypatch, KeyboardInterrupt())
    assert run(capsys, "modal") == (130, "", "")


def test_an_expected_error_is_one_bounded_line(monkeypatch, capsys):
    failing(monkeypatch, ValueError("x" * 10_000 + "\nsecond line"))
    code, out, err = run(capsys, "modal")
    assert code == 2 and out == "" and err.count("\n") == 1 and len(err) < 400


def test_a_non_finite_result_is_an_error_not_nan_text(monkeypatch, capsys):
    """``--json`` never prints NaN or Infinity (``allow_nan=False``), nor does the table."""
    import flexarm.cli.modal as command

    real = command.result_json
    monkeypatch.setattr(
        command, "result_json", lambda r: {**real(r), "omega_rad_s": [float("inf")]}
    )
    for extra in (["--json"], []):
        code, out, err = run(capsys, "modal", "--nodes", "9", *extra)
        assert code == 2 and out == ""
        assert "flexarm: error: the result is not finite (omega_rad_s[0] = inf)" in err


def test_bench_json_is_strict_a_failed_measurement_is_null(monkeypatch, capsys, tmp_path):
    import flexarm.study.bench.__main__ as command

    monkeypatch.setattr(command, "run_benchmark", lambda mode, progress: {"omega1": float("nan")})
    path = tmp_path / "bench.json"
    code, out, _ = run(capsys, "bench", "--quick", "--json", "--output", str(path))
    assert code == 0 and json.loads(out) == {"omega1": None} == json.loads(path.read_text())


def test_config_limits(tmp_path):
    """Refused before parsing: over MAX_CONFIG_BYTES; parsed: 32 levels accepted, 33 not."""
    from flexarm.config import MAX_CONFIG_BYTES, ConfigError, nesting_depth, parse_config

    assert nesting_depth(parse_config("[" * 32 + "]" * 32)) == 32
    with pytest.raises(ConfigError, match="nested too deep"):
        parse_config("[" * 33 + "]" * 33)
    path = tmp_path / "robot.json"
    path.write_text(json.dumps(ROBOT) + " " * MAX_CONFIG_BYTES)
    with pytest.raises(ConfigError, match="larger than"):
        load_config(path)
    path.write_text(json.dumps(ROBOT))
    assert load_config(str(path))[0] == load_config(path)[0]
