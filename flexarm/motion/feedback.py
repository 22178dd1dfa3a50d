"""The base joint driven by a PD motor instead of prescribed: the closed-loop time response of
the rotating robot (issue 22; ``simulate --control pd``).

The hub angle theta is a state. The motor's torque is
``tau = sat(kp (theta_ref(t) - theta) - kd theta')``, saturated at ``+-torque_limit``, with
``theta_ref`` the (optionally shaped) cycloidal command; no gravity feed-forward, so the weight
leaves a static hub offset ``tau_g / kp``. In the frame turning with the hub, with the elastic
deflection ``u = Phi eta`` of :class:`~flexarm.motion.RotatingArm` (k modes of the robot clamped
to the hub), Lagrange's equations, kept to first order in u as in
:mod:`~flexarm.motion.coupled`, are

* hub: ``(J + 2 c^T u) alpha + (b + G u)^T u'' + 2 Omega c^T u' = tau + Q_g``,
  ``Q_g = -g [cos theta (S_x + a_x^T u) - sin theta (S_y + a_y^T u)]``;
* arms: ``M u'' + (b + G u - K_G(N_a) u) alpha + [K + K_G(N) - Omega^2 M_t] u
  + 2 Omega G u' = f``, the
  coupled model's equation with ``alpha = theta''`` now unknown;

J the rigid robot's (and hub's) rotary inertia about the joint, ``b = M (-y, x, 1)``,
``c = M (x, y, 0)``, ``a_x, a_y = M`` times the unit translations, ``S`` the first moment of
mass, G the gyroscopic matrix, K_G(N_a) the prestress of the tangential inertia's axial forces
(per unit alpha). ``physics="linear"`` keeps only J, b, the weight and ``K``.

Status (issue 22, first version): a motor with rotor inertia is needed, ``hub_inertia > 0``
in practice (with 0 the hub's own inertia is the first element's consistent-mass term, ~3e-5
kg m^2, and the steps become too stiff for the Newton iteration); not yet checked against
Exudyn; the strain-rate term of :func:`flexarm.closed_loop_modes` is not in the time response.

Integration: the trapezoidal rule on the 2k + 2 first-order states (A-stable, second order in
dt, no numerical damping), each step solved by Newton's method with the Jacobian of the linear
part (the high modes are stiff: ``omega_k dt >> 1``); the state starts and is compared at the
static equilibria of the same equations at ``theta_ref(0)`` and at the final reference angle.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .. import _validate as check
from .._numerics import rotate
from ..model import Manipulator
from ..spec import STANDARD_GRAVITY
from .commands import Command, command_for, shape
from .coupled import DEFAULT_PHYSICS, PHYSICS, Coupling
from .rotating import MAX_SAMPLES, RotatingArm
from .shapers import check_design, make_shaper

#: The tip is settled once it stays within this distance of its final static position (m).
SETTLE_TOLERANCE = 1e-3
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
        object.__setattr__(self, "kp", check.positive("kp", self.kp, "N m/rad"))
        object.__setattr__(self, "kd", check.non_negative("kd", self.kd, "N m s/rad"))
        if self.torque_limit is not None:
            limit = check.positive("torque_limit", self.torque_limit, "N m")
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
        self.g = arm.g

    def accelerations(self, y: np.ndarray, tau: float) -> np.ndarray:
        """``(alpha, eta'')`` at the state ``y = (theta, eta, Omega, eta')``: the mass matrix
        ``[[J + 2 c^T u, (b + G u)^T], [b + G u - K_G(N_a) u, I]]``, eliminated by blocks."""
        k = self.k
        theta, eta, rate, eta_dot = y[0], y[1 : 1 + k], y[1 + k], y[2 + k :]
        s, c = np.sin(theta), np.cos(theta)
        cx, cy = -self.g * s, -self.g * c
        w, z = self.arm.omega, self.arm.zeta
        rhs_e = cx * self.fx + cy * self.fy + rate**2 * self.fc - w**2 * eta - 2 * z * w * eta_dot
        if self.model is not None:
            rhs_e -= (cx * self._gx + cy * self._gy + rate**2 * self._gc) @ eta
            rhs_e -= (2 * rate) * (self._gyro @ eta_dot)
        q_g = -self.g * (c * (self.S[0] + self.fx @ eta) - s * (self.S[1] + self.fy @ eta))
        inertia = self.J
        rhs_h = tau + q_g
        if self.radial:
            inertia += 2 * (self.fc @ eta)
            rhs_h -= 2 * rate * (self.fc @ eta_dot)
        # the mass matrix of the Lagrangian is symmetric, b + G u in both off-diagonal blocks;
        # the tangential prestress -alpha K_G(N_a) u acts on the arms' row only
        row = self.fb + self._gyro_t @ eta
        coupling = row - self._geo_t @ eta
        alpha = (rhs_h - row @ rhs_e) / (inertia - row @ coupling)
        return np.concatenate([[alpha], rhs_e - alpha * coupling])

    def rate_of(self, theta_ref: float, y: np.ndarray) -> tuple[np.ndarray, float, bool]:
        """``y'``, the motor torque and whether it saturates, for the reference angle."""
        k = self.k
        tau, sat = self.motor.torque(theta_ref, y[0], y[1 + k])
        return np.concatenate([y[1 + k :], self.accelerations(y, tau)]), tau, sat

    def mass_matrix(self, y: np.ndarray) -> np.ndarray:
        """The (k + 1) x (k + 1) mass matrix of ``(alpha, eta'')`` at the state y."""
        k = self.k
        eta = y[1 : 1 + k]
        row = self.fb + self._gyro_t @ eta
        M = np.eye(k + 1)
        M[0, 0] = self.J + (2 * (self.fc @ eta) if self.radial else 0.0)
        M[0, 1:], M[1:, 0] = row, row - self._geo_t @ eta
        return M

    def jacobian(self, saturated: bool, y: np.ndarray) -> np.ndarray:
        """The Jacobian of ``y' = F(y)`` without the weight's and the turn's terms: stiffness
        kp and omega^2, damping kd and 2 zeta omega, the mass matrix at y (no servo if
        saturated)."""
        k, w, z = self.k, self.arm.omega, self.arm.zeta
        kp, kd = (0.0, 0.0) if saturated else (self.motor.kp, self.motor.kd)
        M0 = self.mass_matrix(y)
        stiff = np.diag(np.concatenate([[kp], w**2]))
        damp = np.diag(np.concatenate([[kd], 2 * z * w]))
        n = k + 1
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -np.linalg.solve(M0, stiff)
        A[n:, n:] = -np.linalg.solve(M0, damp)
        return A

    def equilibrium(self, theta_ref: float) -> np.ndarray:
        """The static state ``(theta, eta, 0, 0)`` held by the motor at ``theta_ref`` against
        the weight (fixed-point iteration; refused if kp cannot hold the robot up)."""
        k, w = self.k, self.arm.omega
        y = np.zeros(2 * k + 2)
        y[0] = theta_ref
        for _ in range(200):
            theta, eta = y[0], y[1 : 1 + k]
            s, c = np.sin(theta), np.cos(theta)
            cx, cy = -self.g * s, -self.g * c
            stiff = np.diag(w**2)
            if self.model is not None:
                stiff = (
                    stiff + self.model.matrices(np.array([cx, cy, 0, 0]), 0.0, self.coupling)[0]
                )
            eta_new = np.linalg.solve(stiff, cx * self.fx + cy * self.fy)
            q_g = -self.g * (c * (self.S[0] + self.fx @ eta) - s * (self.S[1] + self.fy @ eta))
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


@dataclass(frozen=True, eq=False)
class ClosedLoopResponse:
    """The closed-loop time response: times, hub angle and rate, modal coordinates, torque."""

    servo: ServoArm
    command: Command
    t: np.ndarray
    move_index: int
    y: np.ndarray  # (n_t, 2k + 2): theta, eta, Omega, eta'
    torque: np.ndarray
    final: np.ndarray  # the static state at the final reference angle

    @property
    def theta(self) -> np.ndarray:
        return self.y[:, 0]

    @property
    def move_end(self) -> float:
        return float(self.t[self.move_index])

    def _tip(self, y: np.ndarray) -> np.ndarray:
        arm = self.servo.arm
        k = self.servo.k
        u = y[..., 1 : 1 + k] @ arm.modes[arm.tip_dofs].T
        body = arm.tip_body + u
        theta = np.atleast_1d(y[..., 0])
        return rotate(theta, np.atleast_2d(body))

    @cached_property
    def tip(self) -> np.ndarray:
        """The end of the arm in the fixed frame (n_t, 2), hub rotation and deflection."""
        return self._tip(self.y)

    @cached_property
    def tip_final(self) -> np.ndarray:
        """The end of the arm at the final static equilibrium (2,)."""
        return self._tip(self.final)[0]

    def distance(self) -> np.ndarray:
        """Distance of the tip from its final static position at every sample (m)."""
        return np.linalg.norm(self.tip - self.tip_final, axis=1)

    @property
    def residual_amplitude(self) -> float:
        """Largest distance of the tip from its final static position after the move (m)."""
        return float(self.distance()[self.move_index :].max())

    @property
    def settling_time(self) -> float | None:
        """Time (s, from the move's start) after which the tip stays within
        :data:`SETTLE_TOLERANCE` of its final static position; None if it is still outside
        at the end of the run."""
        outside = np.flatnonzero(self.distance() > SETTLE_TOLERANCE)
        if not len(outside):
            return 0.0
        last = int(outside[-1])
        if last == len(self.t) - 1:
            return None
        d = self.distance()  # the crossing interpolated linearly between the two samples
        frac = (d[last] - SETTLE_TOLERANCE) / (d[last] - d[last + 1])
        return float(self.t[last] + frac * (self.t[last + 1] - self.t[last]))

    @property
    def peak_torque(self) -> float:
        return float(np.abs(self.torque).max())

    @property
    def hub_overshoot_deg(self) -> float:
        """Largest excursion of the hub past its final static angle, in the move's direction
        (deg, >= 0)."""
        direction = np.sign(self.command.theta(self.command.end_time) - self.command.theta(0.0))
        return float(max(0.0, np.degrees((direction * (self.theta - self.final[0])).max())))

    def summary(self) -> dict:
        """The numbers ``simulate --control pd`` prints."""
        shaper = getattr(self.command, "shaper", None)
        m = self.servo.motor
        return {
            "control": "pd",
            "kp_N_m_rad": m.kp,
            "kd_N_m_s_rad": m.kd,
            "torque_limit_N_m": m.torque_limit,
            "hub_inertia_kg_m2": float(self.servo.arm.body.hub_inertia),
            "settling_time_s": self.settling_time,
            "settle_tolerance_m": SETTLE_TOLERANCE,
            "peak_torque_N_m": self.peak_torque,
            "hub_overshoot_deg": self.hub_overshoot_deg,
            "residual_amplitude_m": self.residual_amplitude,
            "shaper": "none" if shaper is None else shaper.name,
            "design_omega_rad_s": None if shaper is None else shaper.omega,
            "move_end_s": self.move_end,
            "n_modes": self.servo.k,
            "physics": self.servo.physics,
        }


def integrate_servo(servo: ServoArm, command: Command, t: np.ndarray) -> tuple:
    """The trapezoidal rule with Newton's iteration (module docstring): states and torques."""
    dt = float(t[1] - t[0])
    y = np.empty((len(t), 2 * servo.k + 2))
    torque = np.empty(len(t))
    y[0] = servo.equilibrium(float(command.theta(0.0)))
    ref = command.theta(t)
    eye = np.eye(y.shape[1])
    cache: dict = {}

    def newton(saturated, state):
        return np.linalg.inv(eye - 0.5 * dt * servo.jacobian(saturated, state))

    f, torque[0], sat = servo.rate_of(ref[0], y[0])
    for n in range(len(t) - 1):
        x = y[n].copy()
        for i in range(NEWTON_ITERATIONS):
            f_new, tau, sat = servo.rate_of(ref[n + 1], x)
            if sat not in cache or i == REFRESH:  # the Jacobian at this state, if slow
                cache[sat] = newton(sat, x)
            inverse = cache[sat]
            delta = inverse @ (x - y[n] - 0.5 * dt * (f + f_new))
            x -= delta
            if np.abs(delta).max() <= NEWTON_RTOL * (np.abs(x).max() + 1.0):
                break
        else:
            raise ValueError(
                f"the closed-loop step at t = {t[n + 1]:.4g} s did not converge: give a smaller dt"
            )
        f, torque[n + 1], _ = servo.rate_of(ref[n + 1], x)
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
    g: float = STANDARD_GRAVITY,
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
    if hub_inertia is not None:
        j = check.non_negative("hub_inertia", hub_inertia, "kg m^2")
        manipulator = dataclasses.replace(manipulator, hub_inertia=j)
    if manipulator.base not in ("clamped", "pinned"):
        raise ValueError(
            f"base must be clamped or pinned for the motor at the base joint, got "
            f"{manipulator.base!r}"
        )
    base = command_for(move, move_time, angle_deg, start_deg)
    arm = RotatingArm(manipulator, elements_per_arm, nodes, n_modes, damping, g)
    arm.check_buckling(base)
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
    n_move = max(int(np.ceil(command.end_time / dt - 1e-9)), 1)
    dt = command.end_time / n_move
    n_total = n_move + int(np.ceil(settle / dt - 1e-9))
    if n_total + 1 > MAX_SAMPLES:
        raise ValueError(
            f"the run needs {n_total + 1} samples, more than MAX_SAMPLES = {MAX_SAMPLES}: give "
            "a larger dt or a shorter settle"
        )
    servo = ServoArm(arm, motor, physics, Coupling())
    t = dt * np.arange(n_total + 1)
    y, torque = integrate_servo(servo, command, t)
    final = servo.equilibrium(float(command.theta(command.end_time)))
    return ClosedLoopResponse(servo, command, t, n_move, y, torque, final)
