"""The stacked and memoised paths that make the notebooks faster (issue 25) give the numbers of
the paths they replace, bit for bit: the step matrices of CoupledModel.stacked are those of
matrices, integrate_coupled in blocks of any size is the same recursion, the 65 buckling
factors of a move in one pass are buckling_factor's, and a repeated payload or closed-loop run
is not simulated again."""

import itertools

import numpy as np
import pytest

import flexarm as fa
from flexarm.motion import RotatingArm, command_for, coupled
from flexarm.motion.coupled import Coupling
from flexarm.study import control_studies as cs
from flexarm.study import payload

ROBOT = fa.paper_manipulator(joint_angles_deg=(0.0, -15.0), tip_mass=0.5)


@pytest.fixture(scope="module")
def arm():
    return RotatingArm(ROBOT, nodes=9, n_modes=6)


@pytest.mark.parametrize("terms", list(itertools.product((False, True), repeat=4)))
def test_stacked_step_matrices_are_those_of_each_instant(arm, terms):
    rng = np.random.default_rng(25)
    coefficients, rate = rng.normal(size=(7, 4)) * 10, rng.normal(size=7)
    D, E = arm.coupled.stacked(coefficients, rate, Coupling(*terms))
    for n in range(7):
        d, e = arm.coupled.matrices(coefficients[n], rate[n], Coupling(*terms))
        assert np.array_equal(D[n], d) and np.array_equal(E[n], e)


def test_integration_in_blocks_is_the_same_recursion(arm, monkeypatch):
    """Blocks of 3 steps (a block edge inside the move and inside the settling) against one."""
    move = command_for("rest-to-rest", 0.3, 90.0)
    whole = arm.simulate(move, physics="coupled")
    monkeypatch.setattr(coupled, "STACKED_ENTRIES", 3 * 4 * arm.n_modes**2)
    blocks = arm.simulate(move, physics="coupled")
    assert np.array_equal(whole.eta, blocks.eta) and np.array_equal(whole.eta_dot, blocks.eta_dot)


@pytest.mark.parametrize("gravity", [0.0, 9.81, 400.0])
def test_buckling_factors_in_one_pass_are_buckling_factor(gravity):
    arm = RotatingArm(ROBOT, nodes=9, n_modes=6, gravity=gravity)
    angles = np.linspace(-30.0, 400.0, 87)
    one_by_one = [arm.buckling_factor(float(a)) for a in angles]
    assert np.array_equal(arm._buckling_factors(np.radians(angles)), one_by_one)


def test_a_payload_is_simulated_unshaped_once_per_process():
    quick = command_for("rest-to-rest", 0.3, 90.0)
    opts = dict(nodes=9, n_modes=4, physics="linear")
    payload._unshaped.cache_clear()
    first = payload.payload_robustness(ROBOT, [0.0, 0.5], quick, 30.0, **opts)
    second = payload.payload_robustness(ROBOT, [0.0, 0.5], quick, 40.0, **opts)
    assert payload._unshaped.cache_info().hits == 2
    assert first.unshaped_residual_m.equals(second.unshaped_residual_m)
    assert not first.zv_relative.equals(second.zv_relative)  # the design frequency still counts


def test_a_closed_loop_run_is_simulated_once_and_returned_as_a_new_dict():
    robot = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0))
    opts = dict(settle=0.2, nodes=9, n_modes=4, hub_inertia=0.1)
    cs._run.cache_clear()
    a = cs.run(robot, dict(kp=2e4, kd=300.0), "rest-to-rest", 0.3, 90.0, **opts)
    a["residual_mm"] = -1.0
    b = cs.run(robot, dict(kd=300.0, kp=2e4), "rest-to-rest", 0.3, 90.0, **opts)
    assert cs._run.cache_info().hits == 1 and b["residual_mm"] > 0
