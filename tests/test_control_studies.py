"""Notebook 13's study helpers (flexarm.study.control_studies) on one number each."""

import numpy as np

import flexarm as fa
from flexarm.study import control_studies as cs

ROBOT = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0), hub_inertia=0.1)


def test_root_locus_soft_servo_is_the_rigid_oscillator():
    """kp -> 0 (kd = 0): the lowest closed-loop frequency is sqrt(kp / J), J the rigid robot's
    inertia about the joint with the hub, and the next tends to the pinned robot's first
    elastic frequency: both off by O(kp / (J omega_p^2)) relative (omega_p that pinned
    frequency; perturbation of the rank-one spring), bounded here by ten times that."""
    kp = 1.0
    locus = cs.root_locus(ROBOT, [kp], 1.0, 21)
    J = fa.closed_loop_modes(ROBOT, kp=kp, nodes=21, n_modes=1).total_inertia
    pinned = cs.base_limits(ROBOT, 21)["pinned"][1]
    bound = (
        10 * kp / (J * pinned**2) + 10 * locus[["omega1_estimate", "omega2_estimate"]].max().max()
    )
    assert abs(locus.omega1_rad_s[0] / np.sqrt(kp / J) - 1) < bound
    assert abs(locus.omega2_rad_s[0] / pinned - 1) < bound


def test_rises_within_estimates():
    assert cs.rises_within_estimates([1.0, 2.0, 2.0 - 1e-13], [1e-13, 1e-13, 1e-13])
    assert not cs.rises_within_estimates([1.0, 2.0, 1.9], [1e-13, 1e-13, 1e-13])


def test_prestressed_order_is_four_on_the_standing_column():
    """Issue 20: with the axial force varying along each element the standing column's
    prestressed omega1 converges at h^4 against the exact prestressed solution."""
    from flexarm.study.verification import prestress_orders as po

    cases = {"column": po.prestress_cases()["standing column"]}
    order = po.observed_orders(po.prestressed_convergence(cases, meshes=(10, 20))).iloc[0]
    assert abs(order.order - 4) <= 0.05 + order.spread
