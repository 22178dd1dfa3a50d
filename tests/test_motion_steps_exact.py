"""The time loops of the closed-loop (:mod:`flexarm.motion.feedback`) and coupled
(:mod:`flexarm.motion.coupled`) integrators do their arithmetic with as few numpy calls as
possible (issue 25): these tests hold them to the plain transcription of their equations, bit
for bit, since only the number of calls changed, not one floating-point operation or its order.
"""

import math

import numpy as np
import pytest

import flexarm as fa
from flexarm.motion import feedback as fb
from flexarm.motion.coupled import Coupling
from flexarm.motion.rotating import RotatingArm
from flexarm.motion.small_solve import solve_vector, solving


def plain_accelerations(servo, y, tau):
    """``(alpha, eta'')`` of the module docstring of :mod:`flexarm.motion.feedback`, one numpy
    expression per term (the form before issue 25)."""
    k = servo.k
    eta, rate, eta_dot = y[1 : 1 + k], y[1 + k], y[2 + k :]
    s, c = math.sin(y[0]), math.cos(y[0])
    cx, cy, r2 = -servo.gravity * s, -servo.gravity * c, rate * rate
    e = servo._on_eta @ eta
    gx, gy, gc, gyro_t, geo_t = (e[j * k : (j + 1) * k] for j in range(5))
    fx, fy, fc = e[5 * k], e[5 * k + 1], e[5 * k + 2]
    on_rate = servo._on_rate @ eta_dot
    rhs_e = (
        cx * (servo.fx - gx)
        + cy * (servo.fy - gy)
        + r2 * (servo.fc - gc)
        - servo._w2 * eta
        - servo._d * eta_dot
        - (2 * rate) * on_rate[:k]
    )
    q_g = -servo.gravity * (c * (servo.S[0] + fx) - s * (servo.S[1] + fy))
    inertia, rhs_h = servo.J, tau + q_g
    if servo.radial:
        inertia += 2 * fc
        rhs_h -= 2 * rate * on_rate[k]
    row = servo.fb + gyro_t
    coupling = row - geo_t
    alpha = (rhs_h - row @ rhs_e) / (inertia - row @ coupling)
    return np.concatenate([[alpha], rhs_e - alpha * coupling])


def plain_steps(servo, t, ref, y0):
    """The trapezoidal rule with Newton's iteration of :func:`flexarm.motion.feedback._steps`,
    one numpy expression per update (the form before issue 25)."""
    dt = float(t[1] - t[0])
    h, n_q = 0.5 * dt, servo.k + 1
    y, torque, cache = np.empty((len(t), len(y0))), np.empty(len(t)), {}
    y[0] = y0

    def rate_of(theta_ref, x):
        tau, sat = servo.motor.torque(theta_ref, x[0], x[1 + servo.k])
        return np.concatenate([x[1 + servo.k :], plain_accelerations(servo, x, tau)]), tau, sat

    f, torque[0], _ = rate_of(ref[0], y[0])
    for n in range(len(t) - 1):
        x = y[n].copy() if n == 0 else 2 * y[n] - y[n - 1]
        last = None
        for i in range(fb.NEWTON_ITERATIONS):
            f_new, tau, sat = rate_of(ref[n + 1], x)
            side = 0 if not sat else (1 if tau > 0 else -1)
            key = bool(sat) and side == last
            if key not in cache or i == fb.REFRESH:
                cache[key] = fb._newton_matrices(servo, key, x, f_new, h)
            (P, Q), last = cache[key], side
            r = x - y[n] - h * (f + f_new)
            delta_v = P @ r[n_q:] - Q @ r[:n_q]
            x[:n_q] -= r[:n_q] + h * delta_v
            x[n_q:] -= delta_v
            if max(np.abs(delta_v).max(), np.abs(r[:n_q] + h * delta_v).max()) <= (
                fb.NEWTON_RTOL * (np.abs(x).max() + 1.0)
            ):
                break
        f, torque[n + 1], _ = rate_of(ref[n + 1], x)
        y[n + 1] = x
    return y, torque


def _servo(physics, torque_limit=None, **robot):
    manipulator = fa.paper_manipulator(**{"joint_angles_deg": (10.0, -40.0), **robot})
    run = fb.simulate_pd(
        manipulator, kp=5e3, kd=80.0, move_time=0.3, angle_deg=60.0, hub_inertia=0.2,
        torque_limit=torque_limit, nodes=7, settle=0.3, damping=0.02, physics=physics,
    )  # fmt: skip
    return run


@pytest.mark.parametrize("physics", ["coupled", "linear"])
def test_accelerations_are_the_plain_equations_bit_for_bit(physics):
    servo = _servo(physics).servo
    rng = np.random.default_rng(3)
    for _ in range(20):
        y = rng.standard_normal(2 * servo.k + 2) * np.r_[1.0, 1e-3 * np.ones(servo.k), 2.0,
                                                         1e-2 * np.ones(servo.k)]  # fmt: skip
        tau = float(rng.standard_normal() * 50)
        assert np.array_equal(servo.accelerations(y, tau), plain_accelerations(servo, y, tau))
        out = np.empty(servo.k + 1)
        assert servo.accelerations(y, tau, out) is out
        assert np.array_equal(out, plain_accelerations(servo, y, tau))


@pytest.mark.parametrize(
    ("physics", "torque_limit", "robot"),
    [("coupled", None, {}), ("coupled", 40.0, {"tip_mass": 0.5}), ("linear", None, {})],
)
def test_closed_loop_history_is_the_plain_newton_loop_bit_for_bit(physics, torque_limit, robot):
    run = _servo(physics, torque_limit, **robot)
    assert torque_limit is None or run.peak_torque == pytest.approx(torque_limit)  # saturates
    ref = run.command.theta(run.t)
    y, torque = plain_steps(run.servo, run.t, ref, run.y[0].copy())
    assert np.array_equal(run.y, y)
    assert np.array_equal(run.torque, torque)


def test_solve_vector_is_numpy_solve_bit_for_bit():
    rng = np.random.default_rng(5)
    with solving():
        for n in (1, 2, 7, 20, 61):
            a, b = np.eye(n) + rng.standard_normal((n, n)), rng.standard_normal(n)
            assert np.array_equal(solve_vector(a, b), np.linalg.solve(a, b))


def test_a_singular_step_system_raises_as_numpy_solve_does():
    with pytest.raises(np.linalg.LinAlgError, match="Singular matrix"):
        np.linalg.solve(np.zeros((3, 3)), np.ones(3))
    with solving(), pytest.raises(np.linalg.LinAlgError, match="Singular matrix"):
        solve_vector(np.zeros((3, 3)), np.ones(3))


@pytest.mark.parametrize("coupling", [Coupling(), Coupling(True, False, True, False)])
def test_coupled_history_is_the_plain_step_recursion_bit_for_bit(coupling):
    """integrate_coupled against its recursion written out with numpy.linalg.solve."""
    from flexarm.motion.coupled import _force, _static, integrate_coupled
    from flexarm.motion.integrators import oscillator_step
    from flexarm.motion.loads import load_coefficients

    arm = RotatingArm(fa.paper_manipulator(joint_angles_deg=(0, -30), tip_mass=0.3), nodes=9,
                      n_modes=6, damping=0.01)  # fmt: skip
    command = fa.motion.command_for("rest-to-rest", 0.3, 45.0)
    t = np.arange(301) * 2e-3
    eta, eta_dot, _ = integrate_coupled(arm, command, t, coupling)
    model, w, k = arm.coupled, arm.omega, arm.n_modes
    coef = load_coefficients(command, t, arm.gravity)
    p, rate = coef @ arm.modal_fields.T, command.rate(t)
    Phi, c0, c1 = oscillator_step(w, arm.zeta, float(t[1] - t[0]))
    A = np.block([[np.diag(Phi[:, 0, 0]), np.diag(Phi[:, 0, 1])],
                  [np.diag(Phi[:, 1, 0]), np.diag(Phi[:, 1, 1])]])  # fmt: skip
    C0, C1 = np.concatenate([c0[:, 0], c0[:, 1]]), np.concatenate([c1[:, 0], c1[:, 1]])
    x = np.empty((len(t), 2 * k))
    x[0] = np.concatenate([_static(model, w, coef[0], p[0], coupling), np.zeros(k)])
    h = _force(model, coef[0], rate[0], coupling, x[0], k)
    for n in range(len(t) - 1):
        H = np.hstack(model.matrices(coef[n + 1], rate[n + 1], coupling))
        system = np.eye(2 * k) + C1[:, None] * np.vstack([H, H])
        rhs = A @ x[n] + C0 * np.tile(p[n] - h, 2) + C1 * np.tile(p[n + 1], 2)
        x[n + 1] = np.linalg.solve(system, rhs)
        h = H @ x[n + 1]
    assert np.array_equal(eta, x[:, :k])
    assert np.array_equal(eta_dot, x[:, k:])
