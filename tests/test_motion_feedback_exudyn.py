"""The closed-loop time response (flexarm.motion.feedback.simulate_pd) against Exudyn's robot on
the same PD motor (flexarm.study.verification.exudyn_servo: geometrically exact ANCF cables, the
motor a ConnectorCoordinateSpringDamper with a user-function torque on a free hub of inertia J_h):
issue 22 asks agreement within 1 % on the tip residual and the settling time (to 1 mm) for the
three moves of notebook 10a.

The 1 % is the issue's requirement, not tuned. Measured at the default steps (flexarm T1/64,
Exudyn 1e-3 s): 0.07-0.23 % on the residual, < 0.03 % on the settling time. Most of it is
flexarm's own step error (halving dt changes its residual by 0.06-0.14 %, Exudyn's by
<= 0.05 %): with both steps halved the gap is 0.008 %, 0.15 % and 0.02 % on the residual of
the three moves (settling time <= 0.008 %).
"""

import pytest

pytest.importorskip(
    "exudyn", reason="Exudyn is not installed (pip install exudyn==1.13.6, see environment.txt)"
)
from flexarm.motion.feedback import simulate_pd  # noqa: E402
from flexarm.study.verification import exudyn_cache as cache  # noqa: E402
from flexarm.study.verification import exudyn_runs  # noqa: E402
from flexarm.study.verification.exudyn_servo import simulate_pd_exudyn  # noqa: E402

#: A stiff, well-damped motor (rigid pole ~47 rad/s above omega_1 = 39 rad/s, zeta ~0.5 of
#: the rigid robot's 8.9 kg m^2) on Section VI's robot with a 0.1 kg m^2 hub: the tip settles
#: within 2 s after each move. Exudyn's runs are read from its cache of histories, each run's
#: inputs checked against its stored key (tests/test_exudyn_cache.py reruns one case live).
ROBOT, KP, KD = cache.SERVO_ROBOT, cache.SERVO_KP, cache.SERVO_KD
MOVES = [m[:3] for m in cache.SERVO_MOVES if m[4] > 0]


def exudyn(**kwargs):
    """Exudyn's closed-loop run of these arguments, read from the cache (none is made live)."""
    live = exudyn_runs.SOURCES["live"]
    run = simulate_pd_exudyn(ROBOT, KP, KD, runner=exudyn_runs.stored_or_live_servo, **kwargs)
    assert exudyn_runs.SOURCES["live"] == live, f"not cached: run {cache.REGENERATE}"
    return run


@pytest.mark.parametrize(("move", "move_time", "angle"), MOVES)
def test_simulate_pd_agrees_with_exudyn_within_one_percent(move, move_time, angle):
    kwargs = dict(move=move, move_time=move_time, angle_deg=angle, settle=2.0)
    ours = simulate_pd(ROBOT, KP, KD, **kwargs)
    theirs = exudyn(**kwargs)
    assert ours.settling_time is not None and theirs.settling_time is not None
    assert ours.settling_time > move_time  # the tip is still moving at the move's end
    assert ours.residual_amplitude == pytest.approx(theirs.residual_amplitude, rel=0.01)
    assert ours.settling_time == pytest.approx(theirs.settling_time, rel=0.01)


def test_exudyn_holds_the_sagging_robot_where_flexarm_does():
    """At 0 deg the weight's torque ~ m g L / 2 is held by kp: a static hub offset (about
    -0.00319 rad here, agreeing to 1e-5 relative) both codes find, from their own static
    equilibria."""
    kwargs = dict(move_time=0.37, angle_deg=-90.0, start_deg=90.0, settle=0.0)
    ours = simulate_pd(ROBOT, KP, KD, **kwargs)
    theirs = exudyn(**kwargs)
    assert ours.theta_final < -1e-4
    assert ours.theta_final == pytest.approx(theirs.theta_final, rel=0.01)
