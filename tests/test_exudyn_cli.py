"""``python -m flexarm simulate --method exudyn``: the same move run by Exudyn (geometrically
exact ANCF cables), the same JSON fields, and numbers close to flexarm's linear ones."""

import contextlib
import io
import json
import sys

import numpy as np
import pytest
from shared import run_cli

from flexarm import paper_manipulator
from flexarm.cli import main
from flexarm.motion import simulate

#: flexarm's linear model (the default of simulate is the coupled one)
LINEAR = {"physics": "linear"}
MOVE = ["--move", "rest-to-rest", "--time", "1", "--angle", "90", "--json"]


def run(capsys, *argv):
    return run_cli(capsys, "simulate", *argv)


def needs_exudyn():
    pytest.importorskip(
        "exudyn",
        reason="Exudyn is not installed (pip install exudyn==1.13.6, see environment.txt)",
    )


@pytest.fixture(scope="module")
def measured():
    """The JSON of flexarm's and Exudyn's CLI runs, keyed by (method, shaper), and flexarm's
    linear and coupled summaries as ("linear", shaper) and ("coupled", shaper)."""
    needs_exudyn()
    robot = paper_manipulator(joint_angles_deg=(0.0, 0.0))  # the default robot of simulate
    data = {}
    for shaper in ("none", "zv"):
        for method in ("eigh", "exudyn"):
            buffer = io.StringIO()
            with contextlib.redirect_stdout(buffer):
                code = main(["simulate", *MOVE, "--shaper", shaper, "--method", method])
            assert code == 0
            data[method, shaper] = json.loads(buffer.getvalue())
        linear = simulate(robot, move_time=1.0, angle_deg=90.0, shaper=shaper, **LINEAR)
        data["linear", shaper] = linear.summary()
        coupled = simulate(robot, move_time=1.0, angle_deg=90.0, shaper=shaper)
        data["coupled", shaper] = coupled.summary()
    return data


def test_same_fields_as_flexarm_plus_method(measured):
    for shaper in ("none", "zv"):
        linear, exudyn = measured["eigh", shaper], measured["exudyn", shaper]
        assert set(exudyn) == set(linear) | {"method"}
        assert exudyn["method"] == "exudyn" and exudyn["shaper"] == shaper


def test_peak_and_residual_close_to_the_linear_model(measured):
    linear, exudyn = measured["linear", "none"], measured["exudyn", "none"]
    # measured (theta2 = 0, dt = 1e-3 s, 8 cables per arm): omega1 ratio 1.000015 (Exudyn's
    # is prestressed by the weight at theta1 = 0), peak 1.00041, residual 0.9696 (flexarm's
    # linear residual 3.1 % above Exudyn's: the weight's geometric stiffness, issue 12)
    assert exudyn["omega1_rad_s"] / linear["omega1_rad_s"] == pytest.approx(1.0, abs=1e-4)
    assert exudyn["peak_error_m"] / linear["peak_error_m"] == pytest.approx(1.0, abs=2e-3)
    ratio = exudyn["residual_amplitude_m"] / linear["residual_amplitude_m"]
    assert 0.95 < ratio < 1.0


def test_zv_floor_is_higher_in_exudyn(measured):
    # measured: ZV residual 1.28e-5 m (Exudyn) vs 1.34e-6 m (flexarm linear), ratio 9.6;
    # reduction 99.54 % (Exudyn) vs 99.95 % (flexarm). The peak barely changes (1.00037).
    linear, exudyn = measured["linear", "zv"], measured["exudyn", "zv"]
    assert exudyn["peak_error_m"] / linear["peak_error_m"] == pytest.approx(1.0, abs=2e-3)
    ratio = exudyn["residual_amplitude_m"] / linear["residual_amplitude_m"]
    assert 3.0 < ratio < 15.0
    reduction = (
        1 - exudyn["residual_amplitude_m"] / measured["exudyn", "none"]["residual_amplitude_m"]
    )
    assert 0.99 < reduction < 0.999


def test_same_command_and_window_as_flexarm():
    needs_exudyn()
    from flexarm.motion.multibody import simulate_exudyn

    robot = paper_manipulator(joint_angles_deg=(0.0, 0.0))
    kwargs = dict(move_time=0.5, angle_deg=30.0, shaper="zvd", start_deg=10.0, settle=0.1)
    linear = simulate(robot, **kwargs)  # the default physics: the same shaper design
    exudyn = simulate_exudyn(robot, **kwargs, dt=2e-3)
    t = np.linspace(0.0, linear.command.end_time, 101)
    assert np.array_equal(exudyn.command.theta(t), linear.command.theta(t))
    assert exudyn.move_end == pytest.approx(linear.move_end, rel=1e-12)
    assert exudyn.t[-1] >= exudyn.move_end + 0.1 - 2e-3
    assert set(exudyn.summary()) == set(linear.summary()) | {"method"}
    assert exudyn.summary()["n_modes"] is None and exudyn.summary()["method"] == "exudyn"
    # the rigid tip is the same: both start and end on the rigid robot's path
    assert np.allclose(exudyn.history.rigid_tip[[0, -1]], linear.rigid[[0, -1]], atol=1e-12)


def test_missing_exudyn_is_one_line_with_the_install_hint(capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "exudyn", None)  # makes `import exudyn` fail
    code, out, err = run(capsys, *MOVE, "--method", "exudyn")
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "pip install exudyn==1.13.6" in err


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--damping", "0.01"], "--damping: --method exudyn models no damping"),
        (["--modes", "3"], "--modes"),
        (["--tip-mass", "1"], "no payload"),
        (["--shaper", "none", "--design-omega", "30"], "--design-omega"),
        (["--dt", "0.5"], "--dt must be at most T1/8"),
    ],
)
def test_what_exudyn_does_not_model_is_refused_in_one_line(capsys, extra, needle):
    code, out, err = run(capsys, *MOVE, "--method", "exudyn", *extra)
    assert code == 2 and out == ""
    assert err.startswith("flexarm: error: ") and err.count("\n") == 1
    assert needle in err
