"""What repeated solves share is computed once (issue 25) and gives the same numbers: the
closed-loop modes' pinned basis per robot and mesh, the rotating arm and its buckling check
per robot and move of :func:`flexarm.motion.feedback.simulate_pd`."""

import numpy as np
import pytest

import flexarm as fa
from flexarm import control
from flexarm.motion import arm_reuse
from flexarm.motion.commands import command_for
from flexarm.motion.feedback import simulate_pd


def _fields(r):
    return [r.poles, r.vectors, r.backward_error, r.error_estimate, r.total_inertia]


def test_closed_loop_modes_reuse_gives_the_fresh_numbers():
    robot = fa.paper_manipulator(joint_angles_deg=(20.0, -30.0), hub_inertia=0.2)
    control._basis_kept.cache_clear()
    fresh = [control.closed_loop_modes(robot, kp=kp, kd=40.0, nodes=9) for kp in (0.0, 3e3)]
    assert control._basis_kept.cache_info().misses == 1  # one basis for both gains
    for kp, first in zip((0.0, 3e3), fresh, strict=True):
        again = control.closed_loop_modes(robot, kp=kp, kd=40.0, nodes=9)
        for a, b in zip(_fields(first), _fields(again), strict=True):
            assert np.array_equal(a, b)
    other = control.closed_loop_modes(robot, kp=3e3, kd=40.0, nodes=11)  # another mesh
    assert control._basis_kept.cache_info().misses == 2
    assert len(other.vectors) != len(fresh[1].vectors)


def test_rotating_arm_is_shared_per_arguments_and_kept_apart_by_type():
    robot = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0))
    a = arm_reuse.rotating_arm(robot, nodes=5)
    assert arm_reuse.rotating_arm(robot, nodes=5) is a
    assert arm_reuse.rotating_arm(robot, nodes=5, damping=0) is not a  # int 0, float 0.0
    assert arm_reuse.rotating_arm(robot, nodes=7) is not a


def test_simulate_pd_reuse_repeats_the_run_bit_for_bit():
    robot = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0), hub_inertia=0.1)
    kw = dict(kp=5e3, kd=60.0, move_time=0.3, angle_deg=45.0, nodes=7, settle=0.2)
    first, second = simulate_pd(robot, **kw), simulate_pd(robot, **kw)
    assert first.servo.arm is second.servo.arm
    assert np.array_equal(first.y, second.y) and np.array_equal(first.torque, second.torque)


def test_a_buckling_refusal_is_repeated_not_kept():
    # lambda_cr = 101 at theta1 = 90 deg with 2 kg at the tip: 200 g buckles it on the way up
    robot = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0), tip_mass=2.0)
    arm = arm_reuse.rotating_arm(robot, nodes=5, gravity=200 * 9.80665)
    move = command_for("rest-to-rest", 0.5, 90.0)
    for _ in range(2):
        with pytest.raises(ValueError, match="buckles under its own weight"):
            arm_reuse.check_buckling(arm, move)
    arm_reuse.check_buckling(arm, command_for("rest-to-rest", 0.5, -10.0))  # hangs: fine
