"""Time integration of the equations of motion: exact modal oscillators and direct Newmark.

Each modal equation ``eta'' + 2 zeta w eta' + w^2 eta = p(t)`` (modal superposition of
Eq. 1-4's M, K) is integrated *exactly* for a load linear between samples
(:func:`integrate_modal`); :func:`newmark` integrates the full ``M u'' + C u' + K u = f``
directly, as an independent check.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from numpy.typing import ArrayLike

from .. import _validate as check
from .. import spec
from .._numerics import dense, expm_taylor

#: Below this ``omega dt`` the one-step matrices come from the augmented exponential.
SMALL_STEP = 1.0
_CHUNK = 20_000


def damping_ratio(zeta) -> float:
    """Validate a modal damping ratio: a finite number in [0, 1)."""
    return spec.check("damping", zeta, "damping (zeta)")


def transition(omega: ArrayLike, zeta: ArrayLike, tau: ArrayLike) -> np.ndarray:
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


def oscillator_step(
    omega: ArrayLike, zeta: ArrayLike, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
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
    round-off (:func:`flexarm._numerics.expm_taylor`); the result is scaled back,
    ``E_ij = G_ij S_j / S_i``.
    """
    m = len(w)
    B = np.zeros((m, 4, 4))
    B[:, 0, 1], B[:, 1, 0], B[:, 1, 1], B[:, 1, 2], B[:, 2, 3] = 1.0, -1.0, -2 * z, 1.0, 1.0
    G = expm_taylor(B * (w * dt)[:, None, None], squarings=squarings, terms=terms)
    S = np.stack([w, np.ones_like(w), 1 / w, 1 / w**2], axis=-1)  # x_scaled = S x
    return G * S[:, None, :] / S[:, :, None]


def integrate_modal(
    omega: ArrayLike, zeta: ArrayLike, dt: float, p: ArrayLike, x0: ArrayLike | None = None
) -> tuple[np.ndarray, np.ndarray]:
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
    filter per mode (:func:`second_order_filter`): with ``y_n = x_n - c1 p_n``,
    ``y_{n+1} = Phi y_n + b p_n`` (``b = Phi c1 + c0``), whose transfer function has the
    denominator ``1 - tr(Phi) z^-1 + det(Phi) z^-2``; the initial state is propagated with
    the closed-form ``Phi(n dt)``.

    >>> w = np.array([2.0]); p = np.full((101, 1), 4.0)  # a constant load, starting at rest
    >>> eta, _ = integrate_modal(w, 0.0, 0.01, p, x0=np.zeros((1, 2)))
    >>> bool(abs(eta[-1, 0] - (1.0 - np.cos(2.0))) < 1e-12)  # 1 - cos(w t) at t = 1
    True
    """
    dt = check.positive("dt", dt, "s")
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    p = np.asarray(p, dtype=float)
    p = p.reshape(len(p), len(w))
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
    b2_eta = Phi[:, 0, 1] * b[:, 1] - Phi[:, 1, 1] * b[:, 0]
    b2_vel = Phi[:, 1, 0] * b[:, 0] - Phi[:, 0, 0] * b[:, 1]
    y[:, :, 0] += second_order_filter(b[:, 0], b2_eta, -trace, det, p)
    y[:, :, 1] += second_order_filter(b[:, 1], b2_vel, -trace, det, p)
    x = y + c1[None] * p[:, :, None]
    return x[..., 0], x[..., 1]


#: Samples filtered by the numpy loop of :func:`second_order_filter` in this process; past
#: :data:`LOOP_BUDGET` it hands over to scipy.signal.lfilter (a second or two to import, then
#: C speed). Both give the same floating-point operations in the same order.
_looped = [0]
LOOP_BUDGET = 100_000


def second_order_filter(b1, b2, a1, a2, x: np.ndarray) -> np.ndarray:
    """``lfilter([0, b1[k]], ..., [1, a1[k], a2[k]], x[:, k])`` for every column k of ``x``:
    ``y_n = z_n``, ``z_{n+1} = w_n + b1 x_n - a1 y_n``, ``w_{n+1} = b2 x_n - a2 y_n`` (the
    transposed direct form of scipy.signal.lfilter, operation by operation, so the results
    are the same numbers).

    Short runs loop in numpy (no scipy.signal import); past :data:`LOOP_BUDGET` samples in a
    process, lfilter takes over.

    >>> x = np.ones((4, 1))
    >>> second_order_filter([1.0], [0.0], [-1.0], [0.0], x)[:, 0].tolist()  # y_n = y_{n-1} + x
    [0.0, 1.0, 2.0, 3.0]
    """
    b1, b2, a1, a2 = (np.asarray(c, dtype=float) for c in (b1, b2, a1, a2))
    if _looped[0] > LOOP_BUDGET:
        from scipy.signal import lfilter  # imported here: scipy.signal takes a second to load

        columns = [
            lfilter([0.0, b1[k], b2[k]], [1.0, a1[k], a2[k]], x[:, k]) for k in range(x.shape[1])
        ]
        return np.column_stack(columns) if columns else np.empty_like(x)
    _looped[0] += len(x)
    y = np.empty_like(x)
    z, w = np.zeros(x.shape[1]), np.zeros(x.shape[1])
    for n, xn in enumerate(x):
        yn = z + 0.0 * xn
        y[n] = yn
        z = w + xn * b1 - yn * a1
        w = xn * b2 - yn * a2
    return y


def newmark(
    M,
    K,
    f: ArrayLike,
    dt: float,
    u0: ArrayLike,
    v0: ArrayLike,
    C=None,
    beta: float = 0.25,
    gamma: float = 0.5,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Direct Newmark integration of ``M u'' + C u' + K u = f`` (average acceleration by default).

    ``M``, ``K``, ``C`` dense or sparse (n, n); ``f`` is (n_t, n) loads at ``t_n = n dt``;
    returns ``u, v, a`` of shape (n_t, n). Average acceleration (beta = 1/4, gamma = 1/2) is
    unconditionally stable, second-order accurate and conserves the energy of undamped free
    vibration exactly.
    """
    dt = check.positive("dt", dt, "s")
    M, K = dense(M), dense(K)
    C = np.zeros_like(M) if C is None else dense(C)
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


__all__ = [
    "LOOP_BUDGET",
    "SMALL_STEP",
    "damping_ratio",
    "integrate_modal",
    "newmark",
    "oscillator_step",
    "second_order_filter",
    "transition",
]
