"""``modal --kp --kd`` and ``simulate --control pd`` on the command line: strict JSON, the
numbers of the API, bad gains refused in one line with exit status 2."""

import json

import pytest
from shared import run_cli

import flexarm as fa
from flexarm.cli.closed_loop import PD_KEYS
from flexarm.motion.feedback import simulate_pd

run = run_cli


def test_modal_with_gains_adds_the_damping_ratio(capsys):
    code, out, _ = run_cli(
        capsys, "modal", "--kp", "1e4", "--kd", "50", "--hub-inertia", "0.1", "--modes", "3",
        "--json",
    )  # fmt: skip
    assert code == 0
    data = json.loads(out)
    api = fa.closed_loop_modes(fa.paper_manipulator(), 1e4, 50.0, hub_inertia=0.1, n_modes=3)
    assert data["omega_rad_s"] == api.omega.tolist()
    assert data["damping_ratio"] == api.damping_ratio.tolist()
    assert data["kp_N_m_rad"] == 1e4 and data["hub_inertia_kg_m2"] == 0.1
    assert all(0 < z < 1 for z in data["damping_ratio"])


def test_modal_without_gain_has_a_rigid_pole_whose_damping_is_null(capsys):
    code, out, _ = run_cli(capsys, "modal", "--kp", "0", "--modes", "2", "--json")
    data = json.loads(out)
    assert code == 0 and data["omega_rad_s"][0] == 0.0 and data["damping_ratio"][0] is None
    code, out, _ = run_cli(capsys, "modal", "--kp", "0", "--modes", "2")
    assert code == 0 and out.splitlines()[-2].split()[-1] == "rigid"


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--kp", "-1"], "kp must be a non-negative finite number"),
        (["--kp", "inf"], "kp must be a non-negative finite number"),
        (["--kp", "1e4", "--kd", "nan"], "kd must be a non-negative finite number"),
        (["--kd", "-3"], "kd must be a non-negative finite number"),
        (["--kp", "1", "--hub-inertia", "-1"], "hub_inertia must be a non-negative"),
        (["--kp", "1", "--strain-rate-gain", "inf"], "strain_rate_gain must be a finite"),
        (["--kp", "1", "--gravity", "9.81"], "--gravity: the closed-loop modes"),
        (["--kp", "1", "--method", "eigh"], "--method: the closed-loop modes"),
        (["--kp", "1", "--base", "spring", "--base-stiffness", "1"], "base must be one of"),
        (["--kp", "x"], "argument --kp: invalid float value"),
    ],
)
def test_modal_refuses_bad_gains_in_one_line(capsys, argv, needle):
    code, out, err = run_cli(capsys, "modal", *argv)
    assert code == 2 and out == "", err
    assert err.startswith("flexarm: error: ") and err.count("\n") == 1, err
    assert needle in err, err


PD = ["simulate", "--control", "pd", "--kp", "2e4", "--kd", "300", "--hub-inertia", "0.1"]


def test_simulate_pd_json_is_the_api_summary(capsys):
    code, out, _ = run(capsys, *PD, "--time", "1", "--nodes", "9", "--shaper", "zv", "--json")
    assert code == 0
    data = json.loads(out)
    robot = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0))
    api = simulate_pd(robot, 2e4, 300.0, move_time=1.0, nodes=9, shaper="zv", hub_inertia=0.1)
    assert data == {k: api.summary()[k] for k in PD_KEYS}
    assert data["settling_time_s"] > data["move_end_s"] and data["shaper"] == "zv"


def test_simulate_pd_text_names_the_four_numbers(capsys):
    code, out, _ = run(capsys, *PD, "--time", "1", "--nodes", "9", "--torque-limit", "100")
    assert code == 0
    for words in ("tip settled to 1 mm", "peak motor torque", "hub overshoot", "residual"):
        assert words in out, out
    torque = float(out.split("peak motor torque")[1].split("=")[1].split()[0])
    assert torque == pytest.approx(100.0)  # the limit saturates the 1 s move's ~150 N m


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--control", "pd", "--kp", "2e4"], "--hub-inertia must be a positive finite number"),
        (PD[1:] + ["--hub-inertia", "0"], "--hub-inertia must be a positive finite number"),
        (PD[1:] + ["--hub-inertia", "-1"], "hub-inertia"),
        (["--control", "pd", "--hub-inertia", "0.1"], "--kp: --control pd needs"),
        (PD[1:] + ["--kp", "0"], "--kp must be > 0 (N m/rad) for a PD move"),
        (PD[1:] + ["--kd", "-1"], "--kd must be a non-negative finite number"),
        (PD[1:] + ["--torque-limit", "0"], "--torque-limit must be a positive finite"),
        (PD[1:] + ["--method", "exudyn"], "--method: --control pd uses eigh"),
        (["--kp", "1e4"], "--kp: the motor's options need --control pd"),
        (["--torque-limit", "5"], "--torque-limit: the motor's options need --control pd"),
        (["--control", "pi"], "argument --control: invalid choice"),
        (PD[1:] + ["--kp", "10"], "does not hold the robot against its weight"),
    ],
)
def test_simulate_pd_refuses_bad_input_in_one_line(capsys, argv, needle):
    code, out, err = run(capsys, "simulate", "--time", "1", "--nodes", "9", *argv)
    assert code == 2 and out == "", err
    assert err.startswith("flexarm: error: ") and err.count("\n") == 1, err
    assert needle in err, err
