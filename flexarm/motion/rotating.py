"""End of the arm in motion: rigid vs flexible robot as the base turns (Section VI, Figure 9),
and input shaping at the first frequency.

The model, stated once (the notebook ``10_end_of_arm_dynamics`` repeats it with numbers):

* The base joint follows a prescribed angle ``theta1(t)``; every other joint is held rigid at its
  angle. The elastic deflection ``u`` is measured in the *body frame* that turns with the base
  joint, in which the robot is the ``base="clamped"`` structure of the modal analysis drawn at
  ``theta1 = 0`` (Eq. 7-10 with the elastic joint rotations ``psi`` zero).
* Linear elasticity, small deflection: ``M u'' + C u' + K u = f(t)`` with the consistent M, K of
  Eq. 1-4 and modal damping ``zeta`` (C = 0 by default). No geometric stiffening (neither the
  centrifugal tension nor the axial weight changes K) and no coupling of the elastic motion with
  the rigid one: the Coriolis load ``-2 M (Omega x u')`` and the loads ``-M (alpha x u)``,
  ``+M Omega^2 u`` on the *deflected* position are dropped (they are smaller than the retained
  ones by ``(Omega / omega_1)^2`` and ``Omega / omega_1``).
* Loads, consistent through the mass matrix like :func:`flexarm.assembly.gravity_load`: the
  weight, whose direction turns in the body frame, ``g_body = R(theta1)^T (0, -g)``; the
  tangential inertia of the rigid motion, ``-M (alpha x r)``; and the centripetal one,
  ``+M Omega^2 r`` (r: undeformed node positions, Omega = theta1', alpha = theta1''). Rigid
  translations and rotations are exact in the element's shape functions, so each load is M times
  a rigid field (:func:`load_fields`).
* The robot starts at rest in static equilibrium under its weight at ``theta1(0)``.
* Modal superposition of the lowest k modes, each modal oscillator integrated *exactly* for a
  load that is linear between samples (:func:`integrate_modal`); :func:`newmark` integrates the
  full M, K system directly as an independent check.
* End of the arm (Eq. 7-8): rigid ``r(t) = R(theta1) r_tip``, flexible ``r(t) + R(theta1) u_tip``;
  the error is their difference.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd
import scipy.linalg as sla

from .. import _validate as check
from ..analysis import modal
from ..assembly import apply_boundary_conditions, rigid_translation
from ..mesh import mesh_model
from ..model import Manipulator
from ..shapes import deformed_shape, tip_node

MOVES = ("turn", "rest-to-rest")
SHAPERS = ("none", "zv", "zvd")
#: Samples per period of the first mode for the default time step.
SAMPLES_PER_PERIOD = 64
#: Default observation time after the move, in periods of the first mode.
SETTLE_PERIODS = 4.0
#: Below this ``omega dt`` the one-step matrices come from the augmented exponential.
SMALL_STEP = 1.0
#: Largest number of time samples of one simulation (memory: 16 bytes per sample and mode).
MAX_SAMPLES = 400_000
_CHUNK = 20_000


# --------------------------------------------------------------------------- joint commands
@dataclass(frozen=True)
class Cycloidal:
    """A rest-to-rest cycloidal move of the base joint through ``angle`` (rad) in ``duration`` (s).

    ``theta(t) = start + angle (t / T - sin(2 pi t / T) / (2 pi))`` for 0 <= t <= T, constant
    outside: velocity and acceleration are zero at both ends, the acceleration is continuous.

    >>> move = Cycloidal(np.pi / 2, 1.0)
    >>> float(move.theta(1.0)), float(move.rate(0.5)), float(move.accel(0.25))
    (1.5707963267948966, 3.141592653589793, 9.869604401089358)
    """

    angle: float
    duration: float
    start: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "angle", check.finite("angle", self.angle, "rad"))
        object.__setattr__(self, "duration", check.positive("move_time", self.duration, "s"))
        object.__setattr__(self, "start", check.finite("start", self.start, "rad"))

    @property
    def end_time(self) -> float:
        return self.duration

    def _phase(self, t):
        t = np.asarray(t, dtype=float)
        return np.clip(t / self.duration, 0.0, 1.0), (t > 0) & (t < self.duration)

    def theta(self, t):
        s, _ = self._phase(t)
        return self.start + self.angle * (s - np.sin(2 * np.pi * s) / (2 * np.pi))

    def rate(self, t):
        s, inside = self._phase(t)
        return np.where(inside, self.angle / self.duration * (1 - np.cos(2 * np.pi * s)), 0.0)

    def accel(self, t):
        s, inside = self._phase(t)
        a = 2 * np.pi * self.angle / self.duration**2
        return np.where(inside, a * np.sin(2 * np.pi * s), 0.0)


@dataclass(frozen=True, eq=False)
class Shaper:
    """An input shaper: impulses ``amplitudes`` at ``times`` (s), summing to 1.

    Designed for the frequency ``omega`` (rad/s) and damping ratio ``zeta`` it cancels.
    """

    name: str
    times: np.ndarray
    amplitudes: np.ndarray
    omega: float
    zeta: float

    @property
    def duration(self) -> float:
        """Time added to a move by the shaper (its last impulse), s."""
        return float(self.times[-1])


def _shaper_ratio(omega, zeta):
    omega = check.positive("shaper omega", omega, "rad/s")
    zeta = damping_ratio(zeta)
    K = np.exp(-zeta * np.pi / np.sqrt(1 - zeta**2))
    half_period = np.pi / (omega * np.sqrt(1 - zeta**2))
    return omega, zeta, K, half_period


def zv_shaper(omega: float, zeta: float = 0.0) -> Shaper:
    """Zero-vibration shaper (Singer & Seering 1990): two impulses half a damped period apart.

    ``A = (1, K) / (1 + K)`` at ``t = (0, pi / omega_d)``, with
    ``K = exp(-zeta pi / sqrt(1 - zeta^2))`` and ``omega_d = omega sqrt(1 - zeta^2)``.

    >>> s = zv_shaper(2 * np.pi)
    >>> s.amplitudes.tolist(), s.times.tolist()
    ([0.5, 0.5], [0.0, 0.5])
    """
    omega, zeta, K, half = _shaper_ratio(omega, zeta)
    amplitudes = np.array([1.0, K]) / (1.0 + K)
    return Shaper("zv", np.array([0.0, half]), amplitudes, omega, zeta)


def zvd_shaper(omega: float, zeta: float = 0.0) -> Shaper:
    """Zero-vibration-and-derivative shaper: ``A = (1, 2K, K^2) / (1 + K)^2`` at
    ``t = (0, pi / omega_d, 2 pi / omega_d)``; its residual also has zero slope in omega.

    >>> zvd_shaper(2 * np.pi).amplitudes.tolist()
    [0.25, 0.5, 0.25]
    """
    omega, zeta, K, half = _shaper_ratio(omega, zeta)
    amplitudes = np.array([1.0, 2 * K, K**2]) / (1.0 + K) ** 2
    return Shaper("zvd", np.array([0.0, half, 2 * half]), amplitudes, omega, zeta)


def make_shaper(name: str, omega: float, zeta: float = 0.0) -> Shaper | None:
    """The shaper ``name`` ("none", "zv", "zvd") for ``omega`` and ``zeta``; None for "none"."""
    check.choice("shaper", name, SHAPERS)
    return {"none": lambda *a: None, "zv": zv_shaper, "zvd": zvd_shaper}[name](omega, zeta)


def shaper_residual(shaper: Shaper, omega, zeta: float = 0.0):
    """Residual vibration of a linear oscillator (omega, zeta) after the shaped impulse sequence,
    relative to one unit impulse (Singer & Seering's percentage vibration V, closed form):

    ``V = exp(-zeta w t_N) sqrt(C^2 + S^2)`` with
    ``(C, S) = sum_i A_i exp(zeta w t_i) (cos, sin)(w_d t_i)``.

    >>> bool(shaper_residual(zv_shaper(10.0, 0.05), 10.0, 0.05) < 1e-15)
    True
    >>> round(float(shaper_residual(zv_shaper(10.0), 12.0)), 4)  # |cos(pi / 2 * 12 / 10)|
    0.309
    """
    omega = np.asarray(omega, dtype=float)[..., None]
    zeta = damping_ratio(zeta)
    wd = omega * np.sqrt(1 - zeta**2)
    t, A = shaper.times, shaper.amplitudes
    weight = A * np.exp(zeta * omega * (t - t[-1]))
    C = (weight * np.cos(wd * t)).sum(axis=-1)
    S = (weight * np.sin(wd * t)).sum(axis=-1)
    return np.hypot(C, S)


@dataclass(frozen=True, eq=False)
class ShapedCommand:
    """A joint command convolved with a shaper: ``theta_s(t) = sum_i A_i theta(t - t_i)``."""

    command: Cycloidal
    shaper: Shaper

    @property
    def end_time(self) -> float:
        return self.command.end_time + self.shaper.duration

    def _sum(self, name, t):
        t = np.asarray(t, dtype=float)
        f = getattr(self.command, name)
        return sum(
            a * f(t - ti) for ti, a in zip(self.shaper.times, self.shaper.amplitudes, strict=True)
        )

    def theta(self, t):
        return self._sum("theta", t)

    def rate(self, t):
        return self._sum("rate", t)

    def accel(self, t):
        return self._sum("accel", t)


def shape(command: Cycloidal, shaper: Shaper | None):
    """``command`` convolved with ``shaper`` (the command itself if shaper is None)."""
    return command if shaper is None else ShapedCommand(command, shaper)


def cycloidal_residual(omega, move_time, angle: float = 1.0):
    """Residual amplitude of ``eta'' + omega^2 eta = theta''(t)`` after a cycloidal move.

    With ``Omega = 2 pi / T`` the acceleration is ``a sin(Omega t)`` (``a = 2 pi angle / T^2``),
    and the free vibration after the move has amplitude ``|int_0^T theta'' e^{-i w t} dt| / w``:

    ``a Omega 2 |sin(w T / 2)| / (w |w^2 - Omega^2|)``  (limit ``a T / (2 w)`` at ``w = Omega``),

    zero at ``T = n 2 pi / omega`` for n = 2, 3, ... (not n = 1, where ``w = Omega``).

    >>> bool(cycloidal_residual(10.0, 2 * (2 * np.pi / 10.0)) < 1e-15)
    True
    """
    w = np.asarray(omega, dtype=float)
    T = np.asarray(move_time, dtype=float)
    W = 2 * np.pi / T
    a = 2 * np.pi * angle / T**2
    near = np.isclose(w, W, rtol=1e-9, atol=0.0)
    denom = np.where(near, 1.0, np.abs(w**2 - W**2))
    general = a * W * 2 * np.abs(np.sin(w * T / 2)) / (w * denom)
    return np.where(near, a * T / (2 * w), general)


# ------------------------------------------------------------------------- time integration
def damping_ratio(zeta) -> float:
    """Validate a modal damping ratio: a finite number in [0, 1)."""
    z = check.finite("damping (zeta)", zeta)
    if not 0.0 <= z < 1.0:
        raise ValueError(f"damping (zeta) must lie in [0, 1), got {zeta!r}")
    return z


def transition(omega, zeta, tau) -> np.ndarray:
    """Free-vibration transition matrices of ``eta'' + 2 zeta w eta' + w^2 eta = 0`` over times
    ``tau``: ``(eta, eta')(tau) = Phi(tau) (eta, eta')(0)``, shape (n_tau, k, 2, 2).

    ``Phi = e^{-zeta w tau} [[c + zeta w s / w_d, s / w_d], [-w^2 s / w_d, c - zeta w s / w_d]]``
    with ``c, s = cos, sin(w_d tau)`` and ``w_d = w sqrt(1 - zeta^2)``.
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    z = np.broadcast_to(np.asarray(zeta, dtype=float), w.shape)
    tau = np.atleast_1d(np.asarray(tau, dtype=float))[:, None]
    wd = w * np.sqrt(1 - z**2)
    e = np.exp(-z * w * tau)
    c, s = np.cos(wd * tau), np.sin(wd * tau)
    Phi = np.empty((len(tau), len(w), 2, 2))
    Phi[..., 0, 0] = e * (c + z * w / wd * s)
    Phi[..., 0, 1] = e * s / wd
    Phi[..., 1, 0] = -e * w**2 / wd * s
    Phi[..., 1, 1] = e * (c - z * w / wd * s)
    return Phi


def oscillator_step(omega, zeta, dt):
    """Exact one-step matrices of ``eta'' + 2 zeta w eta' + w^2 eta = p``, p linear in a step.

    Returns ``(Phi, c0, c1)`` with shapes (k, 2, 2), (k, 2), (k, 2) such that
    ``x_{n+1} = Phi x_n + c0 p_n + c1 p_{n+1}`` for the state ``x = (eta, eta')``.
    The homogeneous part is :func:`transition`; the forced part follows from the particular
    solution ``(p_n + s tau) / w^2 - 2 zeta s / w^3`` of a ramp ``p = p_n + s tau``:
    ``x_{n+1} = x_p(dt) + Phi (x_n - x_p(0))``; for ``w dt < SMALL_STEP`` (where that form
    loses digits) all three come from the exponential of the augmented 4x4 system instead
    (:func:`_augmented_exponential`).
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    z = np.broadcast_to(np.asarray(zeta, dtype=float), w.shape)
    Phi = transition(w, z, dt)[0]
    # x_p(0) = P0 p_n + S0 s,  x_p(dt) = P0 p_n + S1 s,  s = (p_{n+1} - p_n) / dt
    P0 = np.stack([1 / w**2, np.zeros_like(w)], axis=-1)
    S0 = np.stack([-2 * z / w**3, 1 / w**2], axis=-1)
    S1 = S0 + np.stack([dt / w**2, np.zeros_like(w)], axis=-1)
    cp = np.einsum("kij,kj->ki", np.eye(2) - Phi, P0)  # coefficient of p_n
    cs = S1 - np.einsum("kij,kj->ki", Phi, S0)  # coefficient of s
    c0, c1 = cp - cs / dt, cs / dt
    # for w dt << 1 the closed form cancels O(1/w^3) terms down to O(dt^3): take those modes
    # from the exponential of the augmented system (eta, eta', p, p'), accurate for small norms
    small = np.flatnonzero(w * dt < SMALL_STEP)
    if len(small):
        E = _augmented_exponential(w[small], z[small], dt)
        Phi[small], c1[small] = E[:, :2, :2], E[:, :2, 3] / dt
        c0[small] = E[:, :2, 2] - c1[small]
    return Phi, c0, c1


def _augmented_exponential(w, z, dt, squarings: int = 2, terms: int = 18):
    """``expm(A dt)`` of the augmented oscillator ``(eta, eta', p, p')`` for ``w dt < 1``, batched.

    In the scaled state ``(w eta, eta', p / w, p' / w^2)`` the matrix is ``w B`` with
    ``B = [[0, 1, 0, 0], [-1, -2 zeta, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]]`` (entries of order 1),
    so a Taylor series with scaling and squaring of ``h B``, ``h = w dt < 1``, is accurate to
    round-off; the result is scaled back, ``E_ij = G_ij S_j / S_i``.
    """
    m = len(w)
    B = np.zeros((m, 4, 4))
    B[:, 0, 1], B[:, 1, 0], B[:, 1, 1], B[:, 1, 2], B[:, 2, 3] = 1.0, -1.0, -2 * z, 1.0, 1.0
    X = B * (w * dt / 2**squarings)[:, None, None]
    G, term = np.broadcast_to(np.eye(4), X.shape).copy(), np.broadcast_to(np.eye(4), X.shape)
    for n in range(1, terms + 1):
        term = term @ X / n
        G = G + term
    for _ in range(squarings):
        G = G @ G
    S = np.stack([w, np.ones_like(w), 1 / w, 1 / w**2], axis=-1)  # x_scaled = S x
    return G * S[:, None, :] / S[:, :, None]


def integrate_modal(omega, zeta, dt, p, x0=None):
    """Integrate uncoupled modal oscillators exactly for a load linear between samples.

    Parameters
    ----------
    omega : (k,) array, rad/s
    zeta : float or (k,) array in [0, 1)
    dt : float
        Sample interval (s); the solution is exact at any dt for the piecewise-linear load.
    p : (n_t, k) array
        Modal loads at ``t_n = n dt``.
    x0 : (k, 2) array, optional
        Initial (eta, eta'); default: at rest in static equilibrium, ``eta = p_0 / w^2``.

    Returns
    -------
    eta, eta_dot : (n_t, k) arrays

    Notes
    -----
    The recursion ``x_{n+1} = Phi x_n + c0 p_n + c1 p_{n+1}`` is run as a second-order digital
    filter per mode (scipy.signal.lfilter): with ``y_n = x_n - c1 p_n``,
    ``y_{n+1} = Phi y_n + b p_n`` (``b = Phi c1 + c0``), whose transfer function has the
    denominator ``1 - tr(Phi) z^-1 + det(Phi) z^-2``; the initial state is propagated with
    the closed-form ``Phi(n dt)``.

    >>> w = np.array([2.0]); p = np.full((101, 1), 4.0)  # a constant load, starting at rest
    >>> eta, _ = integrate_modal(w, 0.0, 0.01, p, x0=np.zeros((1, 2)))
    >>> bool(abs(eta[-1, 0] - (1.0 - np.cos(2.0))) < 1e-12)  # 1 - cos(w t) at t = 1
    True
    """
    from scipy.signal import lfilter  # imported here: scipy.signal takes a second to load

    dt = check.positive("dt", dt, "s")
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    p = np.asarray(p, dtype=float).reshape(len(p), len(w))
    Phi, c0, c1 = oscillator_step(w, zeta, dt)
    x0 = np.column_stack([p[0] / w**2, np.zeros_like(w)]) if x0 is None else np.array(x0, float)
    b = np.einsum("kij,kj->ki", Phi, c1) + c0
    y0 = x0 - c1 * p[0][:, None]
    n_t = len(p)
    y = np.empty((n_t, len(w), 2))
    for start in range(0, n_t, _CHUNK):  # free response of y0, a chunk of times at a time
        tau = dt * np.arange(start, min(start + _CHUNK, n_t))
        y[start : start + len(tau)] = np.einsum("nkij,kj->nki", transition(w, zeta, tau), y0)
    trace = Phi[:, 0, 0] + Phi[:, 1, 1]
    det = Phi[:, 0, 0] * Phi[:, 1, 1] - Phi[:, 0, 1] * Phi[:, 1, 0]
    for k in range(len(w)):
        den = [1.0, -trace[k], det[k]]
        num_eta = [0.0, b[k, 0], Phi[k, 0, 1] * b[k, 1] - Phi[k, 1, 1] * b[k, 0]]
        num_vel = [0.0, b[k, 1], Phi[k, 1, 0] * b[k, 0] - Phi[k, 0, 0] * b[k, 1]]
        y[:, k, 0] += lfilter(num_eta, den, p[:, k])
        y[:, k, 1] += lfilter(num_vel, den, p[:, k])
    x = y + c1[None] * p[:, :, None]
    return x[..., 0], x[..., 1]


def newmark(M, K, f, dt, u0, v0, C=None, beta: float = 0.25, gamma: float = 0.5):
    """Direct Newmark integration of ``M u'' + C u' + K u = f`` (average acceleration by default).

    ``f`` is (n_t, n) loads at ``t_n = n dt``; returns ``u, v, a`` of shape (n_t, n). Average
    acceleration (beta = 1/4, gamma = 1/2) is unconditionally stable, second-order accurate and
    conserves the energy of undamped free vibration exactly.
    """
    dt = check.positive("dt", dt, "s")
    M, K = _dense(M), _dense(K)
    C = np.zeros_like(M) if C is None else _dense(C)
    f = np.asarray(f, dtype=float)
    u, v = np.array(u0, dtype=float), np.array(v0, dtype=float)
    a = np.linalg.solve(M, f[0] - C @ v - K @ u)
    a0, a1 = 1 / (beta * dt**2), gamma / (beta * dt)
    lu = sla.lu_factor(K + a0 * M + a1 * C)
    out = np.empty((3, len(f), len(u)))
    out[:, 0] = u, v, a
    for n in range(len(f) - 1):
        mass_part = a0 * u + v / (beta * dt) + (1 / (2 * beta) - 1) * a
        damp_part = a1 * u + (gamma / beta - 1) * v + dt * (gamma / (2 * beta) - 1) * a
        u_new = sla.lu_solve(lu, f[n + 1] + M @ mass_part + C @ damp_part)
        a_new = a0 * (u_new - u) - v / (beta * dt) - (1 / (2 * beta) - 1) * a
        v = v + dt * ((1 - gamma) * a + gamma * a_new)
        u, a = u_new, a_new
        out[:, n + 1] = u, v, a
    return out[0], out[1], out[2]


def _dense(A):
    return A.toarray() if hasattr(A, "toarray") else np.asarray(A, dtype=float)


# ------------------------------------------------------------- the robot in the rotating frame
def load_fields(mesh) -> np.ndarray:
    """Rigid fields behind the loads, full DOF vectors as columns (n_dof, 4):

    unit translation along body x and y (weight), a unit rotation about the hub ``(-y, x, 1)``
    (tangential inertia) and the position field ``(x, y, 0)`` (centripetal inertia).
    """
    xy = mesh.coords
    rotation = np.column_stack([-xy[:, 1], xy[:, 0], np.ones(len(xy))]).ravel()
    position = np.column_stack([xy, np.zeros(len(xy))]).ravel()
    return np.column_stack(
        [
            rigid_translation(mesh, (1.0, 0.0)),
            rigid_translation(mesh, (0.0, 1.0)),
            rotation,
            position,
        ]
    )


def load_coefficients(command, t, g: float = 9.81) -> np.ndarray:
    """Time functions multiplying ``M @ load_fields``: (n_t, 4) =
    ``(-g sin theta, -g cos theta, -alpha, Omega^2)`` (weight in the body frame, tangential and
    centripetal inertia of the rigid motion)."""
    theta, rate, accel = command.theta(t), command.rate(t), command.accel(t)
    return np.column_stack([-g * np.sin(theta), -g * np.cos(theta), -accel, rate**2])


def rotate(theta, xy):
    """Body-frame vectors ``xy`` (n_t, ..., 2) to the fixed frame by ``R(theta)``, theta (n_t,)."""
    c, s = np.cos(theta), np.sin(theta)
    shape = (-1,) + (1,) * (xy.ndim - 2)
    c, s = c.reshape(shape), s.reshape(shape)
    return np.stack([c * xy[..., 0] - s * xy[..., 1], s * xy[..., 0] + c * xy[..., 1]], axis=-1)


class RotatingArm:
    """The clamped-at-the-hub robot in the frame turning with the base joint, reduced to k modes.

    Parameters
    ----------
    manipulator : Manipulator
        Only its arms, payload and joint angles after the first are used: the body-frame
        geometry is the robot at ``theta1 = 0``; the base is clamped to the turning hub.
    elements_per_arm, nodes : int, optional
        Mesh size (default 10 elements per arm, the paper's 21-node model for two arms).
    n_modes : int, optional
        Modes kept, k (default all free DOF).
    damping : float
        Modal damping ratio zeta of every mode, in [0, 1).
    g : float
        Gravity (m/s^2), along -Y of the fixed frame (the robot moves in a vertical plane).

    >>> import flexarm as fa
    >>> arm = RotatingArm(fa.paper_manipulator(joint_angles_deg=(0, 0)), nodes=21, n_modes=3)
    >>> arm.omega.round(2).tolist()
    [38.96, 244.19, 683.74]
    """

    def __init__(
        self,
        manipulator: Manipulator,
        elements_per_arm=None,
        nodes=None,
        n_modes=None,
        damping: float = 0.0,
        g: float = 9.81,
        element: str = "euler-bernoulli",
    ):
        if not isinstance(manipulator, Manipulator):
            raise TypeError(f"manipulator must be a Manipulator, got {type(manipulator).__name__}")
        self.body = manipulator.with_angles((0.0, *manipulator.joint_angles_deg[1:]))
        if manipulator.base != "clamped":
            self.body = Manipulator(
                self.body.arms,
                self.body.joint_angles_deg,
                "clamped",
                self.body.tip_mass,
                self.body.tip_inertia,
                self.body.hub_inertia,
            )
        n = self.body.elements_per_arm(elements_per_arm, nodes)
        self.zeta = damping_ratio(damping)
        self.g = check.finite("g", g, "m/s^2")
        n_free = len(mesh_model(self.body, n).free_dofs)
        k = n_free if n_modes is None else check.positive_int("n_modes", n_modes)
        if k > n_free:
            raise ValueError(
                f"n_modes must be at most the number of free DOF ({n_free}) of this mesh, got {k}"
            )
        result = modal(self.body, elements_per_arm=n, n_modes=k, method="eigh", element=element)
        self.modal = result
        self.mesh = result.mesh
        self.omega = result.omega
        self.modes = result.modes  # (n_dof, k), M-orthonormal
        self.n_free = n_free
        self.K, self.M = apply_boundary_conditions(result.K, result.M, self.mesh)
        self.fields = result.M @ load_fields(self.mesh)  # (n_dof, 4): M times the rigid fields
        self.modal_fields = self.modes.T @ self.fields  # (k, 4)
        tip = tip_node(self.mesh)
        self.tip_dofs = np.array([3 * tip, 3 * tip + 1])
        self.tip_body = self.mesh.coords[tip]

    @property
    def n_modes(self) -> int:
        return len(self.omega)

    @property
    def omega1(self) -> float:
        return float(self.omega[0])

    def physical_load(self, command, t) -> np.ndarray:
        """Consistent nodal loads on the free DOF at times t, (n_t, n_free)."""
        return load_coefficients(command, t, self.g) @ self.fields[self.mesh.free_dofs].T

    def static_coordinates(self, theta) -> np.ndarray:
        """Modal coordinates of the static sag under the weight at base angle(s) theta (rad)."""
        theta = np.atleast_1d(np.asarray(theta, dtype=float))
        s = np.column_stack([-self.g * np.sin(theta), -self.g * np.cos(theta)])
        return s @ self.modal_fields[:, :2].T / self.omega**2

    def damping_matrix(self) -> np.ndarray:
        """``C = M Phi diag(2 zeta w) Phi^T M`` on the free DOF (damps the kept modes only)."""
        Mq = self.M @ self.modes[self.mesh.free_dofs]
        return Mq @ np.diag(2 * self.zeta * self.omega) @ Mq.T

    def single_mode_residual(self, move_time, angle_deg, mode: int = 0):
        """Closed-form residual amplitude at the end of the arm of one mode, inertia load only.

        The tangential load ``-alpha M r_rot`` drives mode j as ``eta'' + w^2 eta = -G alpha``
        with ``G = phi_j^T M r_rot``; :func:`cycloidal_residual` gives its free vibration and
        ``|phi_j(tip)|`` turns it into metres (weight and centripetal load left out).
        """
        gain = abs(self.modal_fields[mode, 2]) * np.linalg.norm(self.modes[self.tip_dofs, mode])
        return gain * cycloidal_residual(self.omega[mode], move_time, np.radians(angle_deg))

    def default_dt(self, command) -> float:
        """``SAMPLES_PER_PERIOD`` samples per period of mode 1, and at least 200 per move."""
        return min(2 * np.pi / self.omega1 / SAMPLES_PER_PERIOD, command.end_time / 200)

    def simulate(self, command, dt=None, settle=None) -> Response:
        """Integrate the modal equations for the base command (from rest in static equilibrium)
        until ``settle`` s (default four periods of mode 1) after the end of the move.

        The step is shortened so that the end of the move falls on a sample. The integration
        is exact for the load interpolated linearly between samples; its difference from the
        smooth load, ``O(dt^2 f'')``, is what remains, and a mode with ``omega dt`` near a
        multiple of 2 pi can pick it up (aliasing). The default step resolves mode 1.
        """
        dt = self.default_dt(command) if dt is None else check.positive("dt", dt, "s")
        settle = (
            SETTLE_PERIODS * 2 * np.pi / self.omega1
            if settle is None
            else check.non_negative("settle", settle, "s")
        )
        n_move = max(int(np.ceil(command.end_time / dt - 1e-9)), 1)
        dt = command.end_time / n_move
        n_total = n_move + int(np.ceil(settle / dt - 1e-9))
        if n_total + 1 > MAX_SAMPLES:
            raise ValueError(
                f"the move needs {n_total + 1} samples at dt = {dt:.3g} s, more than "
                f"{MAX_SAMPLES}: give a larger dt (the integration is exact for any dt; "
                f"dt < {2 * np.pi / self.omega1 / 8:.3g} s resolves the first mode)"
            )
        t = dt * np.arange(n_total + 1)
        p = load_coefficients(command, t, self.g) @ self.modal_fields.T
        x0 = np.column_stack([p[0] / self.omega**2, np.zeros(self.n_modes)])
        eta, eta_dot = integrate_modal(self.omega, self.zeta, dt, p, x0)
        return Response(self, command, t, n_move, eta, eta_dot)


@dataclass(frozen=True, eq=False)
class Response:
    """The time response of a :class:`RotatingArm` to one base command."""

    arm: RotatingArm
    command: object
    t: np.ndarray
    move_index: int  # sample at which the move ends
    eta: np.ndarray  # (n_t, k) modal coordinates
    eta_dot: np.ndarray

    @cached_property
    def theta(self) -> np.ndarray:
        """Base angle (rad) at each sample."""
        return self.command.theta(self.t)

    @property
    def move_end(self) -> float:
        return float(self.t[self.move_index])

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0])

    def displacements(self, frame: str = "body") -> np.ndarray:
        """Elastic nodal displacements (n_t, n_dof); ``frame="fixed"`` rotates (u, v) by theta1."""
        q = self.eta @ self.arm.modes.T
        if frame == "body":
            return q
        check.choice("frame", frame, ("body", "fixed"))
        nodal = q.reshape(len(self.t), -1, 3)
        nodal[..., :2] = rotate(self.theta, nodal[..., :2])
        return nodal.reshape(len(self.t), -1)

    def deformed_shape(self, index: int, scale: float = 1.0, points: int = 11) -> np.ndarray:
        """Centre line of the robot at sample ``index`` in the fixed frame, elastic deflection
        magnified by ``scale`` (0 gives the rigid robot), shape (n_elements, points, 2)."""
        q = self.eta[index] @ self.arm.modes.T
        body = deformed_shape(self.arm.mesh, q, scale, points)
        return rotate(np.full(len(body), self.theta[index]), body)

    def velocities(self) -> np.ndarray:
        """Elastic nodal velocities in the body frame (n_t, n_dof)."""
        return self.eta_dot @ self.arm.modes.T

    @cached_property
    def tip_deflection(self) -> np.ndarray:
        """End-of-arm elastic deflection in the body frame, (n_t, 2)."""
        return self.eta @ self.arm.modes[self.arm.tip_dofs].T

    @cached_property
    def rigid(self) -> np.ndarray:
        """Rigid end-of-arm position ``R(theta1) r_tip`` in the fixed frame, (n_t, 2)."""
        tip = np.broadcast_to(self.arm.tip_body, (len(self.t), 2))
        return rotate(self.theta, tip)

    @cached_property
    def error(self) -> np.ndarray:
        """Flexible minus rigid end-of-arm position in the fixed frame, ``R(theta1) u_tip``."""
        return rotate(self.theta, self.tip_deflection)

    @property
    def flexible(self) -> np.ndarray:
        """Flexible end-of-arm position ``r + R(theta1) u_tip`` in the fixed frame, (n_t, 2)."""
        return self.rigid + self.error

    def error_components(self, about_final: bool = False) -> np.ndarray:
        """Tip deflection along (radial) and across (tangential) the hub-to-tip line, (n_t, 2);
        ``about_final=True`` subtracts the static sag at the final angle first."""
        e = self.arm.tip_body / np.linalg.norm(self.arm.tip_body)
        n = np.array([-e[1], e[0]])
        d = self.tip_deflection - (self.static_final if about_final else 0.0)
        return np.column_stack([d @ e, d @ n])

    @property
    def peak_error(self) -> float:
        """Largest distance between the flexible and rigid end of the arm (m), sag included."""
        return float(np.linalg.norm(self.error, axis=1).max())

    @cached_property
    def static_final(self) -> np.ndarray:
        """Static sag of the end of the arm (body frame) at the final angle, (2,)."""
        eta_s = self.arm.static_coordinates(self.theta[-1])[0]
        return self.arm.modes[self.arm.tip_dofs] @ eta_s

    def residual(self) -> np.ndarray:
        """Distance of the end of the arm from its final static position after the move (m)."""
        after = self.tip_deflection[self.move_index :]
        return np.linalg.norm(after - self.static_final, axis=1)

    @property
    def residual_amplitude(self) -> float:
        """Largest residual distance over the observation window after the move (m)."""
        return float(self.residual().max())

    def energy(self) -> np.ndarray:
        """Elastic + kinetic energy of the vibration about the final static state (per sample),
        ``0.5 (u'^T M u' + (u - u_s)^T K (u - u_s))`` from the free-DOF M and K."""
        free = self.arm.mesh.free_dofs
        u = self.displacements()[:, free]
        v = self.velocities()[:, free]
        us = self.arm.modes[free] @ self.arm.static_coordinates(self.theta[-1])[0]
        d = u - us
        return 0.5 * (
            np.einsum("ti,ti->t", v, (self.arm.M @ v.T).T)
            + np.einsum("ti,ti->t", d, (self.arm.K @ d.T).T)
        )

    def summary(self) -> dict:
        """The numbers the CLI prints."""
        shaper = getattr(self.command, "shaper", None)
        return {
            "omega1_rad_s": self.arm.omega1,
            "peak_error_m": self.peak_error,
            "residual_amplitude_m": self.residual_amplitude,
            "shaper": "none" if shaper is None else shaper.name,
            "move_end_s": self.move_end,
            "n_modes": self.arm.n_modes,
        }


# ------------------------------------------------------------------------ one-call entry point
def command_for(move: str, move_time: float, angle_deg=None, start_deg: float = 0.0) -> Cycloidal:
    """The cycloidal base command: a full 360 deg ``"turn"`` or a ``"rest-to-rest"`` move
    through ``angle_deg`` (default 90 deg), starting at ``start_deg``."""
    check.choice("move", move, MOVES)
    if move == "turn":
        if angle_deg is not None and float(angle_deg) != 360.0:
            raise ValueError(
                f"angle applies to move 'rest-to-rest' (a turn is 360 deg), got {angle_deg!r}"
            )
        angle_deg = 360.0
    elif angle_deg is None:
        angle_deg = 90.0
    angle = np.radians(check.finite("angle_deg", angle_deg, "deg"))
    start = np.radians(check.finite("start_deg", start_deg, "deg"))
    return Cycloidal(angle, check.positive("move_time", move_time, "s"), start)


def simulate(
    manipulator: Manipulator,
    move: str = "rest-to-rest",
    move_time: float = 1.0,
    angle_deg=None,
    shaper: str = "none",
    damping: float = 0.0,
    n_modes=None,
    elements_per_arm=None,
    nodes=None,
    start_deg: float = 0.0,
    design_omega=None,
    g: float = 9.81,
    dt=None,
    settle=None,
) -> Response:
    """Rigid vs flexible end of the arm for one base move, optionally input-shaped.

    The shaper ("zv" or "zvd") is designed for the computed first frequency and ``damping``,
    unless ``design_omega`` (rad/s) is given. See :class:`RotatingArm` for the model.

    >>> import flexarm as fa
    >>> r = simulate(fa.paper_manipulator(joint_angles_deg=(0, 0)), move_time=0.4, nodes=9)
    >>> round(r.arm.omega1, 2), bool(r.residual_amplitude > 1e-4)
    (38.96, True)
    """
    check.choice("shaper", shaper, SHAPERS)
    command = command_for(move, move_time, angle_deg, start_deg)
    arm = RotatingArm(manipulator, elements_per_arm, nodes, n_modes, damping, g)
    w = arm.omega1 if design_omega is None else check.positive("design_omega", design_omega)
    return arm.simulate(shape(command, make_shaper(shaper, w, arm.zeta)), dt, settle)


def residual_sweep(arm: RotatingArm, move_times, angle_deg=90.0, shaper="none", design_omega=None):
    """Residual amplitude and peak error of rest-to-rest moves for each move time (DataFrame)."""
    w = arm.omega1 if design_omega is None else design_omega
    rows = []
    for T in np.atleast_1d(move_times):
        command = shape(
            command_for("rest-to-rest", T, angle_deg), make_shaper(shaper, w, arm.zeta)
        )
        r = arm.simulate(command)
        rows.append((float(T), r.residual_amplitude, r.peak_error))
    return pd.DataFrame(rows, columns=["move_time_s", "residual_m", "peak_error_m"])


def design_sensitivity(arm: RotatingArm, command: Cycloidal, shaper: str, ratios):
    """Residual of ``command`` shaped by a ``shaper`` designed for ``ratio * omega_1`` (measured
    by simulation), relative to the unshaped residual, for each ratio (DataFrame)."""
    check.choice("shaper", shaper, SHAPERS[1:])
    plain = arm.simulate(command).residual_amplitude
    rows = []
    for ratio in np.atleast_1d(ratios):
        s = make_shaper(shaper, float(ratio) * arm.omega1, arm.zeta)
        r = arm.simulate(shape(command, s)).residual_amplitude
        rows.append((float(ratio), r, r / plain))
    return pd.DataFrame(rows, columns=["design_ratio", "residual_m", "relative_residual"])


def spectrum(t, x):
    """One-sided amplitude spectrum of a uniformly sampled signal, mean removed, Hann window.

    Returns ``(omega, amplitude)`` with omega in rad/s; a sine of amplitude A shows a peak of
    about A (the window's coherent gain is divided out).

    >>> t = np.arange(4000) * 1e-3  # 4 s: a 5 Hz sine falls on a frequency bin
    >>> w, a = spectrum(t, 0.5 * np.sin(2 * np.pi * 5.0 * t))
    >>> round(float(w[np.argmax(a)]), 4), round(float(a.max()), 3)
    (31.4159, 0.5)
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    dt = t[1] - t[0]
    window = np.hanning(len(x))
    X = np.fft.rfft((x - x.mean()) * window)
    amplitude = 2 * np.abs(X) / window.sum()
    return 2 * np.pi * np.fft.rfftfreq(len(x), dt), amplitude


def dominant_frequency(omega, amplitude, above: float = 0.0) -> float:
    """The frequency (rad/s) of the largest spectral peak above ``above`` rad/s."""
    keep = omega > above
    return float(omega[keep][np.argmax(amplitude[keep])])


def compare_newmark(arm: RotatingArm, command, dts, dt_ref: float = 1e-4, settle: float = 0.3):
    """Newmark (average acceleration) on the free-DOF M, K, C against the modal solution.

    The reference is :meth:`RotatingArm.simulate` at ``dt_ref`` (exact for a load linear
    between samples); each ``dt`` must be a multiple of ``dt_ref``. Returns a DataFrame with the
    largest end-of-arm difference (m) and the observed order between successive steps.
    """
    dt_ref = check.positive("dt_ref", dt_ref, "s")
    ref = arm.simulate(command, dt=dt_ref, settle=settle)
    free = list(arm.mesh.free_dofs)
    tip = [free.index(k) for k in arm.tip_dofs]
    K, C = arm.K.toarray(), arm.damping_matrix()
    rows = []
    for dt in dts:
        step = int(round(dt / dt_ref))
        if step < 1 or not np.isclose(step * dt_ref, dt, rtol=1e-9):
            raise ValueError(f"dts must be multiples of dt_ref = {dt_ref}, got {dt}")
        t = ref.t[::step]
        f = arm.physical_load(command, t)
        u0 = np.linalg.solve(K, f[0])
        u, _, _ = newmark(arm.M, K, f, step * dt_ref, u0, np.zeros_like(u0), C=C)
        rows.append((float(dt), float(np.abs(u[:, tip] - ref.tip_deflection[::step]).max())))
    table = pd.DataFrame(rows, columns=["dt_s", "max_tip_difference_m"])
    e, h = table["max_tip_difference_m"].to_numpy(), table["dt_s"].to_numpy()
    table["observed_order"] = np.r_[np.nan, np.log(e[1:] / e[:-1]) / np.log(h[1:] / h[:-1])]
    return table
