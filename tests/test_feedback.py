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
    with pytest.raises(ValueError, match="kp must be a positive finite"):
        simulate_pd(ROBOT, 0.0, 1.0, nodes=9)
    with pytest.raises(ValueError, match="torque_limit must be a positive finite"):
        simulate_pd(ROBOT, 1e4, 1.0, torque_limit=-1.0, nodes=9)
