"""The closed-loop time response (flexarm.motion.feedback): a first check of issue 22's item 2.

* Second order in dt (the trapezoidal rule): halving dt changes the residual four times less
  each time.
* A stiff, well-damped servo tracks the command: the residual approaches the prescribed hub's
  (flexarm.motion.simulate, same coupled model) as kp grows.
"""

import numpy as np
import pytest

import flexarm as fa
from flexarm.motion.feedback import simulate_pd

ROBOT = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0), hub_inertia=0.1)


def test_second_order_in_dt():
    runs = [
        simulate_pd(ROBOT, 2e4, 300.0, move_time=1.0, nodes=9, dt=d) for d in (4e-3, 2e-3, 1e-3)
    ]
    r = np.array([run.residual_amplitude for run in runs])
    ratio = (r[0] - r[1]) / (r[1] - r[2])
    assert 3.0 < ratio < 5.0, ratio


def test_a_stiff_servo_approaches_the_prescribed_hub():
    prescribed = fa.simulate(ROBOT, move_time=1.0, nodes=9).residual_amplitude
    gaps = []
    for kp in (1e5, 1e6, 1e7):
        kd = 2 * 0.7 * np.sqrt(kp * 8.76)
        run = simulate_pd(ROBOT, kp, kd, move_time=1.0, nodes=9, settle=0.65)
        gaps.append(abs(run.residual_amplitude / prescribed - 1))
    assert gaps[0] > gaps[1] > gaps[2]


def test_summary_and_bad_gains():
    s = simulate_pd(ROBOT, 2e4, 300.0, move_time=1.0, nodes=9).summary()
    assert s["settling_time_s"] > s["move_end_s"] and s["peak_torque_N_m"] > 0
    with pytest.raises(ValueError, match=r"kp must be > 0 \(N m/rad\) for a PD move"):
        simulate_pd(ROBOT, 0.0, 1.0, nodes=9)
    with pytest.raises(ValueError, match="torque_limit must be a positive finite"):
        simulate_pd(ROBOT, 1e4, 1.0, torque_limit=-1.0, nodes=9)


def test_the_newton_jacobian_is_the_derivative_of_the_equations():
    """ServoArm.tangent against central differences of ServoArm.rate_of at a moving, deflected
    state (the error of the differences, ~h^2 |F'''|, is far below the 1e-6 asked)."""
    from flexarm.motion.coupled import Coupling
    from flexarm.motion.feedback import Motor, ServoArm
    from flexarm.motion.rotating import RotatingArm

    arm = RotatingArm(ROBOT, None, 9, 6, 0.01, 9.81)
    servo = ServoArm(arm, Motor(2e4, 300.0), "coupled", Coupling())
    k, rng = servo.k, np.random.default_rng(1)
    y = np.r_[0.7, 1e-3 * rng.normal(size=k), 5.0, 1e-2 * rng.normal(size=k)]
    f = servo.rate_of(1.0, y)[0]
    M, K, D = servo.tangent(False, y, f[k + 1 :])
    n = k + 1
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, np.hstack([K, D]))]])
    J = np.empty_like(A)
    for j in range(len(y)):
        e = np.zeros_like(y)
        e[j] = 1e-6 * max(1.0, abs(y[j]))
        J[:, j] = (servo.rate_of(1.0, y + e)[0] - servo.rate_of(1.0, y - e)[0]) / (2 * e[j])
    assert np.abs(A - J).max() <= 1e-6 * np.abs(J).max()


def test_a_torque_limit_caps_the_torque_and_slows_the_move():
    free = simulate_pd(ROBOT, 2e4, 300.0, move_time=1.0, nodes=9)
    capped = simulate_pd(ROBOT, 2e4, 300.0, move_time=1.0, nodes=9, torque_limit=100.0)
    assert free.peak_torque > 100.0 and capped.peak_torque == 100.0
    assert capped.hub_overshoot_deg > free.hub_overshoot_deg


def test_the_hub_inertia_must_be_positive():
    for j in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="hub_inertia must be a positive finite"):
            simulate_pd(ROBOT, 2e4, 300.0, nodes=9, hub_inertia=j)
