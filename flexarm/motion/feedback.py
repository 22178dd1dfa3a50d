"""The base joint driven by a PD motor instead of prescribed: the closed-loop time response of
the rotating robot (``simulate --control pd``).

The hub angle theta is a state; the torque is ``tau = sat(kp (theta_ref(t) - theta) - kd
theta')``, saturated at ``+-torque_limit``, with no gravity feed-forward. In the frame turning
with the hub, with ``u = Phi eta`` (k modes of the robot clamped to the hub), Lagrange's
equations to first order in u (as in :mod:`~flexarm.motion.coupled`) are

* hub: ``(J + 2 c^T u) alpha + (b + G u)^T u'' + 2 Omega c^T u' = tau + Q_g``,
  ``Q_g = -g [cos theta (S_x + a_x^T u) - sin theta (S_y + a_y^T u)]``;
* arms: ``M u'' + (b + G u - K_G(N_a) u) alpha + [K + K_G(N) - Omega^2 M_t] u
  + 2 Omega G u' = f``, with ``alpha = theta''`` unknown;

J the rigid robot's and hub's rotary inertia, ``b = M (-y, x, 1)``, ``c = M (x, y, 0)``,
``a_x, a_y`` M times the unit translations, S the first moment of mass, G the gyroscopic
matrix, K_G(N_a) the prestress of the tangential inertia per unit alpha.
``physics="linear"`` keeps only J, b, the weight and K. ``hub_inertia > 0`` is required.

Integration: the trapezoidal rule on the 2k + 2 states, each step by Newton's method with the
full Jacobian (:meth:`ServoArm.tangent`), refreshed after :data:`REFRESH` iterations; the run
starts and ends at the static equilibria at ``theta_ref(0)`` and the final angle.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .. import _validate as check
from .. import spec
from .._threads import single_blas_thread
from ..model import Manipulator
from ..spec import STANDARD_GRAVITY
from .arm_reuse import check_buckling, rotating_arm
from .closed_loop import ClosedLoopResponse
from .commands import Command, command_for, shape
from .coupled import DEFAULT_PHYSICS, PHYSICS, Coupling
from .rotating import RotatingArm
from .samples import run_samples
from .shapers import check_design, make_shaper

#: Default observation time after the move, in periods of the clamped robot's first mode.
FEEDBACK_SETTLE_PERIODS = 8.0
#: Newton's iteration of one step stops when its correction is below this times the state.
NEWTON_RTOL = 1e-12
NEWTON_ITERATIONS = 30
#: ... after this many iterations the Jacobian is evaluated again at the current state.
REFRESH = 6


@dataclass(frozen=True)
class Motor:
    """The PD motor at the base joint: gains kp (N m/rad) and kd (N m s/rad) and an optional
    torque limit (N m; None: no saturation)."""

    kp: float
    kd: float = 0.0
    torque_limit: float | None = None

    def __post_init__(self):
        kp = spec.check("kp", self.kp)
        if kp == 0:  # closed_loop_modes takes kp = 0 (a rigid mode); a move needs a rest
            raise ValueError("kp must be > 0 (N m/rad) for a PD move: kp = 0 holds no position")
        object.__setattr__(self, "kp", kp)
        object.__setattr__(self, "kd", spec.check("kd", self.kd))
        if self.torque_limit is not None:
            limit = spec.check("torque_limit", self.torque_limit)
            object.__setattr__(self, "torque_limit", limit)

    def torque(self, theta_ref, theta, rate):
        """The (saturated) motor torque (N m) and whether it saturates."""
        tau = self.kp * (theta_ref - theta) - self.kd * rate
        if self.torque_limit is None:
            return tau, False
        return float(np.clip(tau, -self.torque_limit, self.torque_limit)), (
            abs(tau) > self.torque_limit
        )


class ServoArm:
    """The modal matrices of the hub-driven robot (see the module docstring)."""

    def __init__(self, arm: RotatingArm, motor: Motor, physics: str, coupling: Coupling):
        self.arm, self.motor, self.physics = arm, motor, physics
        self.coupling = coupling if physics == "coupled" else Coupling.off()
        M = arm.modal.M
        rot, pos = arm.rigid_fields[:, 2], arm.rigid_fields[:, 3]
        self.J = float(rot @ (M @ rot))
        self.S = np.array([arm.rigid_fields[:, 0] @ (M @ pos), arm.rigid_fields[:, 1] @ (M @ pos)])
        self.fx, self.fy, self.fb, self.fc = arm.modal_fields.T
        self.k = arm.n_modes
        zero, cp = np.zeros((self.k, self.k)), self.coupling
        model = arm.coupled if cp.any else None
        self.model = model
        self._gyro_t = self._geo_t = self._gx = self._gy = self._gc = self._gyro = zero
        if model is not None:  # the coupling's matrices, each switched by Coupling
            if cp.tangential:
                self._gyro_t, self._geo_t = model.gyro, model.geometric[2]
            if cp.weight_stiffness:
                self._gx, self._gy = model.geometric[0], model.geometric[1]
            if cp.centrifugal:
                self._gc = model.geometric[3] - model.mass_t
            if cp.coriolis:
                self._gyro = model.gyro
        self.radial = physics == "coupled"  # the 2 c^T u terms of the hub equation
        self.gravity = arm.gravity
        self._w2, self._d = arm.omega**2, 2 * arm.zeta * arm.omega
        self._on_eta = np.vstack(
            [self._gx, self._gy, self._gc, self._gyro_t, self._geo_t, self.fx, self.fy, self.fc]
        )
        self._on_rate = np.vstack([self._gyro, self.fc])
        # accelerations' stacked fields (f_x, f_y, f_c) and their scale (c_x, c_y, Omega^2)
        self._fields3 = np.vstack([self.fx, self.fy, self.fc])
        self._moment = (float(self.S[0]), float(self.S[1]))
        self._scale = np.empty((3, 1))

    def accelerations(
        self, y: np.ndarray, tau: float, out: np.ndarray | None = None
    ) -> np.ndarray:
        """``(alpha, eta'')`` at the state ``y = (theta, eta, Omega, eta')``: the mass matrix
        ``[[J + 2 c^T u, (b + G u)^T], [b + G u - K_G(N_a) u, I]]``, eliminated by blocks
        (written into ``out``, k + 1 values, if given)."""
        k, g = self.k, self.gravity
        eta, eta_dot = y[1 : 1 + k], y[2 + k :]
        theta, rate = float(y[0]), float(y[1 + k])  # Python floats: the same IEEE arithmetic
        s, c = math.sin(theta), math.cos(theta)
        # every product with eta, then with eta', in one matrix-vector product each
        e = np.dot(self._on_eta, eta)
        on_rate = np.dot(self._on_rate, eta_dot)
        # (f_x - G_x eta, f_y - G_y eta, f_c - G_c eta) times (c_x, c_y, Omega^2), row by row
        scale = self._scale
        scale[0], scale[1], scale[2] = -g * s, -g * c, rate * rate
        fields = self._fields3 - e[: 3 * k].reshape(3, k)
        fields *= scale
        rhs_e = fields[0] + fields[1]
        rhs_e += fields[2]
        rhs_e -= self._w2 * eta
        rhs_e -= self._d * eta_dot
        rhs_e -= (2 * rate) * on_rate[:k]
        fx, fy, fc = e[5 * k :].tolist()
        s_x, s_y = self._moment
        q_g = -g * (c * (s_x + fx) - s * (s_y + fy))
        inertia, rhs_h = self.J, tau + q_g
        if self.radial:
            inertia += 2 * fc
            rhs_h -= 2 * rate * on_rate[k].item()
        # the mass matrix of the Lagrangian is symmetric, b + G u in both off-diagonal blocks;
        # the tangential prestress -alpha K_G(N_a) u acts on the arms' row only
        row = self.fb + e[3 * k : 4 * k]
        coupling = row - e[4 * k : 5 * k]
        alpha = (rhs_h - np.dot(row, rhs_e)) / (inertia - np.dot(row, coupling))
        if out is None:
            out = np.empty(k + 1)
        out[0] = alpha
        coupling *= alpha
        np.subtract(rhs_e, coupling, out=out[1:])
        return out

    def rate_of(self, theta_ref: float, y: np.ndarray) -> tuple[np.ndarray, float, bool]:
        """``y'``, the motor torque and whether it saturates, for the reference angle."""
        k = self.k
        tau, sat = self.motor.torque(theta_ref, y[0], y[1 + k])
        out = np.empty_like(y)
        out[: k + 1] = y[1 + k :]
        self.accelerations(y, tau, out[k + 1 :])
        return out, tau, sat

    def mass_matrix(self, y: np.ndarray) -> np.ndarray:
        """The (k + 1) x (k + 1) mass matrix of ``(alpha, eta'')`` at the state y."""
        k = self.k
        eta = y[1 : 1 + k]
        row = self.fb + self._gyro_t @ eta
        M = np.eye(k + 1)
        M[0, 0] = self.J + (2 * (self.fc @ eta) if self.radial else 0.0)
        M[0, 1:], M[1:, 0] = row, row - self._geo_t @ eta
        return M

    def tangent(self, saturated: bool, y: np.ndarray, acc: np.ndarray) -> tuple:
        """``(M, K, D)`` at y with the accelerations ``acc = (alpha, eta'')`` there: the
        Jacobian of ``y' = F(y)`` is ``[[0, I], [-M^-1 K, -M^-1 D]]``, K and D the
        derivatives of ``M(y) acc`` minus the forces of :meth:`accelerations` (servo kp and kd
        unless saturated, omega^2 and 2 zeta omega, the weight, the turn's prestress and
        Coriolis terms)."""
        k, w, z = self.k, self.arm.omega, self.arm.zeta
        kp, kd = (0.0, 0.0) if saturated else (self.motor.kp, self.motor.kd)
        theta, eta, rate, eta_dot = y[0], y[1 : 1 + k], y[1 + k], y[2 + k :]
        s, c = np.sin(theta), np.cos(theta)
        cx, cy, g = -self.gravity * s, -self.gravity * c, self.gravity
        n = k + 1
        K, D = np.zeros((n, n)), np.zeros((n, n))
        K[0, 0] = kp - g * (s * (self.S[0] + self.fx @ eta) + c * (self.S[1] + self.fy @ eta))
        K[0, 1:] = g * (c * self.fx - s * self.fy)
        K[1:, 0] = -(cy * self.fx - cx * self.fy) + (cy * self._gx - cx * self._gy) @ eta
        K[1:, 1:] = np.diag(w**2) + cx * self._gx + cy * self._gy + rate**2 * self._gc
        D[0, 0] = kd
        D[1:, 0] = -2 * rate * (self.fc - self._gc @ eta) + 2 * (self._gyro @ eta_dot)
        D[1:, 1:] = np.diag(2 * z * w) + 2 * rate * self._gyro
        if self.radial:
            D[0, 0] += 2 * (self.fc @ eta_dot)
            D[0, 1:] = 2 * rate * self.fc
        alpha, eta_acc = acc[0], acc[1:]  # the mass matrix's own dependence on eta
        K[0, 1:] += self._gyro_t.T @ eta_acc + (2 * alpha * self.fc if self.radial else 0.0)
        K[1:, 1:] += alpha * (self._gyro_t - self._geo_t)
        return self.mass_matrix(y), K, D

    def equilibrium(self, theta_ref: float) -> np.ndarray:
        """The static state ``(theta, eta, 0, 0)`` held by the motor at ``theta_ref`` against
        the weight (fixed-point iteration; refused if kp cannot hold the robot up)."""
        k, w = self.k, self.arm.omega
        y = np.zeros(2 * k + 2)
        y[0] = theta_ref
        for _ in range(200):
            theta, eta = y[0], y[1 : 1 + k]
            s, c = np.sin(theta), np.cos(theta)
            cx, cy = -self.gravity * s, -self.gravity * c
            stiff = np.diag(w**2)
            if self.model is not None:
                stiff = (
                    stiff + self.model.matrices(np.array([cx, cy, 0, 0]), 0.0, self.coupling)[0]
                )
            eta_new = np.linalg.solve(stiff, cx * self.fx + cy * self.fy)
            q_g = -self.gravity * (
                c * (self.S[0] + self.fx @ eta) - s * (self.S[1] + self.fy @ eta)
            )
            theta_new = theta_ref + q_g / self.motor.kp
            change = abs(theta_new - theta) + np.abs(eta_new - eta).max()
            y[0], y[1 : 1 + k] = theta_new, eta_new
            if change <= 1e-15 * (1.0 + abs(theta_new)):
                return y
            if not np.isfinite(y).all() or abs(theta_new - theta_ref) > np.pi / 2:
                break
        raise ValueError(
            f"kp = {self.motor.kp:g} N m/rad does not hold the robot against its weight at "
            f"theta_ref = {np.degrees(theta_ref):.4g} deg (no static equilibrium found near "
            "it): give a larger kp"
        )


def check_hub_inertia(hub_inertia) -> float:
    """The motor's rotor and hub inertia (kg m^2), refused unless positive: with 0 the hub's
    inertia is only the first element's consistent-mass term (~3e-5 kg m^2 for Table I), the
    servo's hub mode is then far stiffer than the step and Newton's iteration fails."""
    x = check.as_float(hub_inertia)
    if x is None or not x > 0:
        raise ValueError(
            "hub_inertia must be a positive finite number (kg m^2) for the PD motor (the rotor "
            f"and hub it drives; 0 leaves too stiff a hub mode), got {check.shown(hub_inertia)}"
        )
    return x


def _integrate_servo(servo: ServoArm, command: Command, t: np.ndarray) -> tuple:
    """The trapezoidal rule with Newton's iteration (module docstring): states and torques."""
    dt = float(t[1] - t[0])
    y = np.empty((len(t), 2 * servo.k + 2))
    torque = np.empty(len(t))
    y[0] = servo.equilibrium(float(command.theta(0.0)))
    ref = command.theta(t)
    cache: dict = {}
    with single_blas_thread():  # 2k + 2 states: BLAS threads only contend (_threads)
        return _steps(servo, t, ref, y, torque, cache, dt)


def _newton_matrices(servo: ServoArm, saturated: bool, state, rate, h: float) -> tuple:
    """``(P, Q)`` of Newton's correction of the trapezoidal step, ``(I - h A) delta = r``, by
    blocks: ``(M + h D + h^2 K) delta_v = M r_v - h K r_q`` (``delta_q = r_q + h delta_v``);
    ``P = S^-1 M``, ``Q = h S^-1 K`` with ``S = M + h D + h^2 K``, one (k + 1)-square solve."""
    M, K, D = servo.tangent(saturated, state, rate[servo.k + 1 :])
    PQ = np.linalg.solve(M + h * D + h * h * K, np.hstack([M, h * K]))
    n = M.shape[0]
    return PQ[:, :n], PQ[:, n:]


def _steps(servo, t, ref, y, torque, cache, dt):
    """The steps of :func:`_integrate_servo`, each by Newton's iteration with (P, Q) of
    :func:`_newton_matrices` kept until an iteration converges slowly."""
    h, n_q = 0.5 * dt, servo.k + 1
    largest, rate_of = np.maximum.reduce, servo.rate_of  # ndarray.max's wrapper, skipped
    f, torque[0], sat = rate_of(ref[0], y[0])
    step = np.empty_like(y[0])  # Newton's correction (delta_q, delta_v)
    delta_q, delta_v = step[:n_q], step[n_q:]
    for n in range(len(t) - 1):
        y_n, ref_next = y[n], ref[n + 1]
        x = y_n.copy() if n == 0 else 2 * y_n - y[n - 1]  # extrapolated: O(dt^2) off
        last = None
        for i in range(NEWTON_ITERATIONS):
            f_new, tau, sat = rate_of(ref_next, x)
            side = 0 if not sat else (1 if tau > 0 else -1)
            # the saturated Jacobian (no servo) only if the torque stayed on the same limit:
            # across a switch it cycles between +-limit, the servo's sees the band between
            key = bool(sat) and side == last
            if key not in cache or i == REFRESH:  # refreshed at this state if the step is slow
                cache[key] = _newton_matrices(servo, key, x, f_new, h)
            (P, Q), last = cache[key], side
            f_new += f
            f_new *= h
            r = x - y_n
            r -= f_new  # x - y_n - h (f + f_new)
            r_q = r[:n_q]
            np.dot(P, r[n_q:], out=delta_v)
            delta_v -= np.dot(Q, r_q)
            np.multiply(h, delta_v, out=delta_q)
            delta_q += r_q
            x -= step
            if largest(np.abs(step)) <= NEWTON_RTOL * (largest(np.abs(x)) + 1.0):
                break
        else:
            raise ValueError(
                f"the closed-loop step at t = {t[n + 1]:.4g} s did not converge: give a smaller dt"
            )
        f, torque[n + 1], _ = rate_of(ref_next, x)
        y[n + 1] = x
    return y, torque


def simulate_pd(
    manipulator: Manipulator,
    kp: float,
    kd: float = 0.0,
    move: str = "rest-to-rest",
    move_time: float = 1.0,
    angle_deg: float | None = None,
    shaper: str = "none",
    design_omega: float | None = None,
    hub_inertia: float | None = None,
    torque_limit: float | None = None,
    damping: float = 0.0,
    n_modes: int | None = None,
    elements_per_arm: int | None = None,
    nodes: int | None = None,
    start_deg: float = 0.0,
    gravity: float = STANDARD_GRAVITY,
    dt: float | None = None,
    settle: float | None = None,
    physics: str = DEFAULT_PHYSICS,
) -> ClosedLoopResponse:
    """The base move of :func:`flexarm.motion.simulate` with the hub driven by a PD motor
    (module docstring) tracking the (shaped) command; from rest at the static equilibrium.

    The shaper is designed as in :func:`flexarm.motion.simulate` (on the clamped robot's
    prestressed omega_1 unless ``design_omega`` is given). ``dt`` defaults to 1/64 of the
    clamped first period (at most T1 / 8), ``settle`` (s after the move) to
    :data:`FEEDBACK_SETTLE_PERIODS` periods.
    """
    motor = Motor(kp, kd, torque_limit)
    check.choice("physics", physics, PHYSICS)
    design_omega = check_design(shaper, design_omega)
    if not isinstance(manipulator, Manipulator):
        raise TypeError(f"manipulator must be a Manipulator, got {type(manipulator).__name__}")
    j = manipulator.hub_inertia if hub_inertia is None else hub_inertia
    check_hub_inertia(j)
    manipulator = dataclasses.replace(manipulator, hub_inertia=float(j))
    if manipulator.base not in ("clamped", "pinned"):
        raise ValueError(
            f"base must be clamped or pinned for the motor at the base joint, got "
            f"{manipulator.base!r}"
        )
    base = command_for(move, move_time, angle_deg, start_deg)
    arm = rotating_arm(manipulator, elements_per_arm, nodes, n_modes, damping, gravity)
    check_buckling(arm, base)  # the arm and its check are reused across runs (arm_reuse)
    w = arm.design_omega(base, physics) if design_omega is None else design_omega
    command = shape(base, make_shaper(shaper, w, arm.zeta))
    if dt is None:
        dt = arm.default_dt(command)
    elif check.positive("dt", dt, "s") > arm.max_dt():
        raise ValueError(f"dt must be at most T1/8 = {arm.max_dt():.4g} s, got {check.shown(dt)}")
    settle = (
        FEEDBACK_SETTLE_PERIODS * arm.period1
        if settle is None
        else check.non_negative("settle", settle, "s")
    )
    dt, n_move, n_total = run_samples(command.end_time, dt, settle)
    servo = ServoArm(arm, motor, physics, Coupling())
    t = dt * np.arange(n_total + 1)
    y, torque = _integrate_servo(servo, command, t)
    final = servo.equilibrium(float(command.theta(command.end_time)))
    return ClosedLoopResponse(servo, command, t, n_move, y, torque, final)


__all__ = [
    "ClosedLoopResponse",
    "FEEDBACK_SETTLE_PERIODS",
    "Motor",
    "NEWTON_ITERATIONS",
    "NEWTON_RTOL",
    "REFRESH",
    "ServoArm",
    "check_hub_inertia",
    "simulate_pd",
]
