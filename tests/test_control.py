"""Closed-loop modes of the robot on a PD motor (flexarm.control): the three limits of issue 22.

* kp -> infinity, kd = 0: the clamped robot. A penalty kp on the hub rotation lowers each
  clamped eigenvalue by ``R_j^2 / kp`` to first order (R_j the clamp's reaction moment in the
  M-normalised clamped mode j: the derivative of the eigenvalue with respect to the added
  flexibility 1 / kp), so ``omega_c - omega(kp) = R_j^2 / (2 omega_c kp) + O(kp^-2)``.
* kp = kd = 0: the pinned robot (flexarm.modal, base="pinned"), its rigid rotation a pole at 0.
* Rigid arms (E x 1e6): the rigid oscillator ``J s^2 + kd s + kp = 0``, omega = sqrt(kp / J),
  zeta = kd / (2 sqrt(kp J)), J the robot's rotary inertia about the joint in closed form.
"""

import dataclasses

import numpy as np
import pytest
from shared import within_estimates

import flexarm as fa
from flexarm.control import closed_loop_modes

NODES = 21
HUB = 0.1  # kg m^2


def _clamped_reactions(robot):
    clamped = fa.modal(robot, nodes=NODES, n_modes=3)
    phi, w = clamped.modes, clamped.omega
    reaction = (clamped.K @ phi - (clamped.M @ phi) * w**2)[2]  # moment at the hub rotation
    return clamped, reaction


def test_stiff_servo_gives_the_clamped_frequencies_at_the_rate_1_over_kp():
    robot = fa.paper_manipulator()
    clamped, R = _clamped_reactions(robot)
    w_c = clamped.omega
    gains = np.array([1e5, 1e6, 1e7, 1e8])
    gaps, deviations = [], []
    for kp in gains:
        r = closed_loop_modes(robot, kp, 0.0, hub_inertia=HUB, nodes=NODES, n_modes=3)
        assert r.n_rigid == 0
        assert np.all(np.abs(r.damping_ratio) <= 10 * r.error_estimate)
        estimate = R**2 / (2 * w_c * kp)  # the first-order gap, rad/s
        gap = w_c - r.omega
        # below the clamped value, within twice the 1/kp estimate
        assert np.all(gap > 0) and np.all(gap <= 2 * estimate)
        gaps.append(gap)
        deviations.append(np.abs(gap / estimate - 1))
    gaps, deviations = np.array(gaps), np.array(deviations)
    # the gap falls as 1/kp (slope -1 of log gap against log kp) ...
    slopes = np.diff(np.log(gaps), axis=0) / np.diff(np.log(gains))[:, None]
    assert np.all(np.abs(slopes + 1) <= 2 * deviations[:-1]), slopes  # its own O(1/kp)
    # ... and the first-order estimate's own error as 1/kp^2 (its relative error as 1/kp)
    ratios = deviations[1:] / deviations[:-1]
    assert np.all((ratios > 0.05) & (ratios < 0.2)), ratios


def test_no_gain_gives_the_pinned_robot_with_its_rigid_pole_at_zero():
    robot = fa.paper_manipulator()
    r = closed_loop_modes(robot, 0.0, 0.0, hub_inertia=HUB, nodes=NODES, n_modes=4)
    pinned = fa.modal(
        dataclasses.replace(robot, base="pinned", hub_inertia=HUB), nodes=NODES, n_modes=4
    )
    assert r.n_rigid == 1 and r.omega[0] == 0.0 and np.isnan(r.damping_ratio[0])
    assert pinned.n_rigid == 1
    assert (
        within_estimates(r.omega[1:], pinned.omega[1:], r.error_estimate[1:],
                         pinned.error_estimate[1:]) <= 1
    )  # fmt: skip
    assert np.all(np.abs(r.damping_ratio[1:]) <= 10 * r.error_estimate[1:])


def _rigid_inertia(robot):
    """J about the joint of two uniform arms (rho S int |r|^2 ds), the hub and the payload."""
    a1, a2 = robot.arms
    L1, L2 = a1.length, a2.length
    c2 = np.cos(np.radians(robot.joint_angles_deg[1]))
    arm1 = a1.rho * a1.area * L1**3 / 3
    arm2 = a2.rho * a2.area * (L1**2 * L2 + L1 * L2**2 * c2 + L2**3 / 3)
    tip = robot.tip_mass * (L1**2 + L2**2 + 2 * L1 * L2 * c2) + robot.tip_inertia
    return arm1 + arm2 + tip + robot.hub_inertia


@pytest.mark.parametrize("stiffening", [1e4, 1e6])
@pytest.mark.parametrize(("kp", "kd"), [(1e3, 20.0), (4e2, 150.0)])
def test_rigid_arms_follow_the_rigid_oscillator(stiffening, kp, kd):
    base = fa.paper_manipulator(tip_mass=0.5, hub_inertia=HUB)
    arms = tuple(dataclasses.replace(a, E=a.E * stiffening) for a in base.arms)
    robot = dataclasses.replace(base, arms=arms)
    J = _rigid_inertia(robot)
    r = closed_loop_modes(robot, kp, kd, nodes=NODES, n_modes=3)
    assert r.total_inertia == pytest.approx(J, rel=1e-12)
    w_n, zeta = np.sqrt(kp / J), kd / (2 * np.sqrt(kp * J))
    # the elastic modes' share: the rigid pole moves by O((w_n / omega_c1)^2)
    w_c1 = fa.modal(robot, nodes=NODES, n_modes=1).omega[0]
    coupling = (w_n / w_c1) ** 2
    if zeta < 1:
        assert within_estimates(r.omega[0], w_n, coupling, r.error_estimate[0]) <= 1
        assert within_estimates(r.damping_ratio[0], zeta, coupling, r.error_estimate[0]) <= 1
    else:  # overdamped: two real poles, the roots of J s^2 + kd s + kp
        roots = np.sort(np.abs(np.roots([J, kd, kp])))
        assert np.all(r.damping_ratio[:2] == 1.0)
        assert within_estimates(r.omega[:2], roots, coupling, r.error_estimate[:2]) <= 1
    assert r.stable


def test_derivative_gain_alone_leaves_one_pole_at_zero_and_one_at_minus_kd_over_j():
    base = fa.paper_manipulator(hub_inertia=HUB)
    robot = dataclasses.replace(
        base, arms=tuple(dataclasses.replace(a, E=a.E * 1e6) for a in base.arms)
    )
    J = _rigid_inertia(robot)
    r = closed_loop_modes(robot, 0.0, 30.0, nodes=NODES, n_modes=2)
    assert r.n_rigid == 1 and r.omega[0] == 0.0
    w_c1 = fa.modal(robot, nodes=NODES, n_modes=1).omega[0]
    coupling = (30.0 / J / w_c1) ** 2
    assert r.poles[1].imag == 0.0 and r.damping_ratio[1] == 1.0
    assert within_estimates(r.omega[1], 30.0 / J, coupling, r.error_estimate[1]) <= 1


def test_each_mode_solves_the_quadratic_eigenproblem():
    robot = fa.paper_manipulator()
    r = closed_loop_modes(robot, 2e4, 80.0, hub_inertia=HUB, strain_rate_gain=5.0, nodes=9)
    assert np.all(r.backward_error < 1e-13)
    assert np.all(np.diff(r.omega) >= 0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(kp=-1.0), "kp must be"),
        (dict(kp=np.inf), "kp must be"),
        (dict(kp=1.0, kd=np.nan), "kd must be"),
        (dict(kp=1.0, hub_inertia=-0.1), "hub_inertia must be"),
        (dict(kp=1.0, strain_rate_gain=np.inf), "strain_rate_gain must be"),
    ],
)
def test_bad_gains_are_refused_in_one_line(kwargs, match):
    with pytest.raises(ValueError, match=match) as info:
        closed_loop_modes(fa.paper_manipulator(), nodes=9, **kwargs)
    assert "\n" not in str(info.value)


def test_a_spring_base_is_refused():
    robot = fa.paper_manipulator(base="spring", base_stiffness=1e4)
    with pytest.raises(ValueError, match="base must be one of clamped, pinned"):
        closed_loop_modes(robot, 1e3, nodes=9)
