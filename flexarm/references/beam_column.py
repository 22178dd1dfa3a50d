"""Exact dynamic stiffness of a prestressed frame member, by power series.

A straight Euler-Bernoulli piece of length l under a static axial force N (tension positive)
that varies along it as a polynomial of degree 2 at most (constant between nodal loads,
linear under the weight, quadratic under the centrifugal load of a turn), vibrating at omega
in a frame turning at Omega, obeys

    E I w'''' - (N w')' - rho A Lam w = 0,    ((E A + N) u')' + rho A Lam u = 0,

with ``Lam = omega^2 + Omega^2`` (the spin softening). These are the Euler equations of the
energy whose Rayleigh-Ritz discretization is flexarm's ``K + K_G(N(x)) - Omega^2 M_t``
(:mod:`flexarm.prestress`; the string term ``N u'^2`` included, as in
:func:`~flexarm.elements.geometric_stiffness_profile`). In ``xi = x / l``, with
``nu = N l^2 / (E I) = nu0 + nu1 xi + nu2 xi^2`` and ``b4 = rho A Lam l^4 / (E I)``, the
bending equation is ``W'''' - (nu W')' - b4 W = 0`` (``W = w / l``); its coefficients are
polynomials and its leading one is 1, so every solution is an entire power series
``W = sum a_k xi^k`` with

    a_{k+4} (k+1)(k+2)(k+3)(k+4) = (b4 + nu2 k (k+1)) a_k + nu1 (k+1)^2 a_{k+1}
                                   + nu0 (k+1)(k+2) a_{k+2},

and likewise ``b_{k+2} (k+1)(k+2) p0 = -((m2 + p2 k (k+1)) b_k + p1 (k+1)^2 b_{k+1})`` for
the axial ``(p U')' + m2 U = 0``, ``p = 1 + N / (E A)``, ``m2 = rho Lam l^2 / E``. The
fundamental solutions (``a_k = delta_kj`` for k < 4) give the transfer matrix of the state
``(w / l, w', F l^2 / EI, M l / EI)``, ``F = -E I w''' + N w'`` the transverse force and
``M = E I w''`` the moment (axially ``(u / l, (E A + N) u' / E A)``), and it the dynamic
stiffness. With N constant this is the beam-column of Howson and Williams (J. Sound Vib. 26,
1973: the stability functions); with N = 0, :mod:`~flexarm.references.dynamic_stiffness`.

The series is summed until its terms are below :data:`TAIL` of its largest; in floating point
it loses about the ratio of its largest term to its sum, which the pieces keep small
(:func:`clamped_bound`: below the first clamped-clamped frequency, ``|nu| <= NU_MAX``).
"""

from __future__ import annotations

import numpy as np

from .._numerics import AXIAL, BENDING
from .errors import ReferenceSolverError

#: The series stops when four successive terms (times k^3) are below this fraction of the
#: largest term.
TAIL = 1e-18
#: Cap on the terms of one series (pieces within :func:`clamped_bound` need about 40).
MAX_TERMS = 400
#: Largest ``|N| l^2 / (E I)`` of a piece: tension keeps the series' growth ``exp(sqrt(nu))``
#: moderate, compression keeps the clamped bound at half the unstressed one or more.
NU_MAX = 2.0 * np.pi**2
#: Lowest root of ``cos(lambda) cosh(lambda) = 1``: the clamped-clamped beam.
CC_LAMBDA = 4.730040744862704


def _coefficients(order: int, weights, starts: int):
    """Series coefficients, (n_terms, n, starts), of the recurrence of a 2nd or 4th order
    equation: ``weights(k)`` returns the factors of ``a_k, a_{k+1}, ...`` in ``a_{k+order}``."""
    a = [np.zeros((len(weights(0)[0]), starts)) for _ in range(order)]
    for j in range(starts):
        a[j][:, j] = 1.0
    peak = np.ones_like(a[0])
    for k in range(MAX_TERMS):
        w = weights(k)
        nxt = sum(wi[:, None] * a[k + i] for i, wi in enumerate(w) if wi is not None)
        a.append(nxt)
        size = np.abs(nxt) * float(k + order + 1) ** 3
        peak = np.maximum(peak, size)
        if k >= order and all(
            np.all(np.abs(x) * float(k + order + 1) ** 3 <= TAIL * peak) for x in a[-order:]
        ):
            return np.stack(a)
    raise ReferenceSolverError(
        f"the power series of a prestressed member did not converge in {MAX_TERMS} terms; use "
        "method 'cholesky'"
    )


def _derivatives(a, xi, n_der: int):
    """``d^j/dxi^j sum_k a_k xi^k`` for j < n_der at xi (one per piece): (n_der, n, starts)."""
    k = np.arange(a.shape[0], dtype=float)
    xi = np.broadcast_to(np.asarray(xi, dtype=float), a.shape[1:2])
    out = []
    for j in range(n_der):
        fall = np.prod([np.maximum(k - i, 0.0) for i in range(j)], axis=0) if j else 1 + 0 * k
        power = np.where((k >= j)[:, None], xi[None, :] ** np.maximum(k - j, 0.0)[:, None], 0.0)
        out.append(np.einsum("k,kn,kns->ns", fall, power, a))
    return np.array(out)


def _poly(c, xi):
    """``c0 + c1 xi + c2 xi^2`` of each piece (c: (n, 3))."""
    return c[:, 0] + xi * (c[:, 1] + xi * c[:, 2])


def bending_transfer(nu, b4, xi=1.0):
    """Transfer matrices (n, 4, 4) of the scaled bending state ``(W, W', F^, M^) = (w / l,
    w', F l^2 / EI, M l / EI)`` from 0 to xi, for ``nu = N l^2 / EI`` (n, 3) and ``b4``."""
    b4 = np.asarray(b4, dtype=float)
    n0, n1, n2 = nu[:, 0], nu[:, 1], nu[:, 2]

    def weights(k):
        d = (k + 1.0) * (k + 2.0) * (k + 3.0) * (k + 4.0)
        return (
            (b4 + n2 * k * (k + 1)) / d,
            n1 * (k + 1.0) ** 2 / d,
            n0 * (k + 1.0) * (k + 2.0) / d,
        )

    a = _coefficients(4, weights, 4)
    W, W1, W2, W3 = _derivatives(a, xi, 4)
    nux = _poly(nu, np.broadcast_to(np.asarray(xi, dtype=float), n0.shape))
    Y = np.stack([W, W1, -W3 + nux[:, None] * W1, W2], axis=1)  # (n, state, solution)
    S_inv = np.zeros((len(n0), 4, 4))  # solution coefficients (a0..a3) from the state at 0
    S_inv[:, 0, 0] = S_inv[:, 1, 1] = 1.0
    S_inv[:, 2, 3] = 0.5
    S_inv[:, 3, 1], S_inv[:, 3, 2] = n0 / 6.0, -1.0 / 6.0
    return Y @ S_inv


def axial_transfer(p, m2, xi=1.0):
    """Transfer matrices (n, 2, 2) of the scaled axial state ``(u / l, (E A + N) u' / E A)``
    from 0 to xi, for ``p = 1 + N / (E A)`` (n, 3) and ``m2 = rho Lam l^2 / E``."""
    m2 = np.asarray(m2, dtype=float)
    p0, p1, p2 = p[:, 0], p[:, 1], p[:, 2]

    def weights(k):
        d = -(k + 1.0) * (k + 2.0) * p0
        return ((m2 + p2 * k * (k + 1)) / d, p1 * (k + 1.0) ** 2 / d)

    b = _coefficients(2, weights, 2)
    U, U1 = _derivatives(b, xi, 2)
    px = _poly(p, np.broadcast_to(np.asarray(xi, dtype=float), p0.shape))
    Y = np.stack([U, px[:, None] * U1], axis=1)
    return Y / np.stack([np.ones_like(p0), p0], axis=-1)[:, None, :]


def _stiffness(T, m: int):
    """End forces ``(-f(0), f(1))`` of end states ``(d(0), d(1))`` from a transfer matrix of
    the state ``(d, f)`` (blocks of m): ``[[T12^-1 T11, -T12^-1], [T21 - T22 T12^-1 T11,
    T22 T12^-1]]``, symmetrized (it is symmetric to round-off)."""
    T11, T12, T21, T22 = T[:, :m, :m], T[:, :m, m:], T[:, m:, :m], T[:, m:, m:]
    B = np.linalg.inv(T12)
    A = B @ T11
    D = np.block([[A, -B], [T21 - T22 @ A, T22 @ B]])
    return 0.5 * (D + np.swapaxes(D, 1, 2))


def scaled_coefficients(E, rho, area, inertia, length, tension):
    """``nu = N l^2 / EI`` and ``p = 1 + N / EA`` (n, 3) of pieces whose axial force is
    ``tension @ (1, xi, xi^2)`` (N, (n, 3))."""
    t = np.asarray(tension, dtype=float)
    nu = t * (length**2 / (E * inertia))[:, None]
    p = t / (E * area)[:, None]
    p[:, 0] += 1.0
    return nu, p


def prestressed_member_stiffness(E, rho, area, inertia, length, tension, lam) -> np.ndarray:
    """Local dynamic stiffness (n, 6, 6) on (u1 v1 t1 u2 v2 t2) of prestressed pieces at
    ``lam = omega^2 + Omega^2``; ``tension`` (n, 3): N(xi) = t0 + t1 xi + t2 xi^2 (N).

    >>> args = (71e9, 2710.0, 0.0012, 9e-8, 1.0)
    >>> d = prestressed_member_stiffness(*(np.array([v]) for v in args), np.zeros((1, 3)), 0.0)
    >>> (d[0, 1] / (71e9 * 9e-8)).round(9).tolist()
    [0.0, 12.0, 6.0, 0.0, -12.0, 6.0]
    """
    E, rho, area, inertia, length = (
        np.asarray(v, dtype=float) for v in (E, rho, area, inertia, length)
    )
    nu, p = scaled_coefficients(E, rho, area, inertia, length, tension)
    ei = E * inertia
    bend = _stiffness(bending_transfer(nu, rho * area * lam * length**4 / ei), 2)
    s_out = np.stack([ei / length**2, ei / length] * 2, axis=-1)  # F, M from F^, M^
    s_in = np.stack([1.0 / length, np.ones_like(length)] * 2, axis=-1)  # W, W' from v, t
    bend = s_out[:, :, None] * bend * s_in[:, None, :]
    axial = _stiffness(axial_transfer(p, rho * lam * length**2 / E), 1)
    axial = axial * (E * area / length)[:, None, None]
    local = np.zeros((len(length), 6, 6))
    local[:, AXIAL[:, None], AXIAL[None, :]] = axial
    local[:, BENDING[:, None], BENDING[None, :]] = bend
    return local


def piece_motion(E, rho, area, inertia, length, tension, lam, xi, d):
    """Local axial u, transverse v and rotation of pieces at fractions xi (one per piece),
    from their local end displacements d (n, 6, modes)."""
    nu, p = scaled_coefficients(E, rho, area, inertia, length, tension)
    ei = E * inertia
    Tb = bending_transfer(nu, rho * area * lam * length**4 / ei)
    Ta = axial_transfer(p, rho * lam * length**2 / E)
    scale = np.stack([1.0 / length, np.ones_like(length)], axis=-1)[:, :, None]
    states = []
    for T, ends, m in ((Ta, d[:, AXIAL], 1), (Tb, d[:, BENDING], 2)):
        d0 = ends[:, :m] * (scale[:, :m] if m == 2 else scale[:, :1])
        d1 = ends[:, m:] * (scale[:, :m] if m == 2 else scale[:, :1])
        f0 = np.linalg.solve(T[:, :m, m:], d1 - T[:, :m, :m] @ d0)
        states.append(np.concatenate([d0, f0], axis=1))
    ya = axial_transfer(p, rho * lam * length**2 / E, xi) @ states[0]
    yb = bending_transfer(nu, rho * area * lam * length**4 / ei, xi) @ states[1]
    L = length[:, None]
    return L * ya[:, 0], L * yb[:, 0], yb[:, 1]


def clamped_bound(E, rho, area, inertia, length, tension) -> tuple[np.ndarray, np.ndarray]:
    """A lower bound of ``Lam`` at the lowest clamped-clamped frequency of each piece, and its
    largest ``|N| l^2 / (E I)``.

    Rayleigh: with both ends clamped, ``int w''^2 >= (CC_LAMBDA / l)^4 int w^2`` and
    ``int w'^2 <= l^2 / (4 pi^2) int w''^2`` (Euler's clamped-clamped column), so with
    ``N >= N_min`` the bending quotient is at least ``(1 - c) E I (CC_LAMBDA / l)^4 /
    (rho A)``, ``c = max(0, -N_min) l^2 / (4 pi^2 E I)``; the bar's is at least
    ``(E A + N_min) (pi / l)^2 / (rho A)``. Below the bound the piece has no clamped-clamped
    mode, its J0 is 0 and its dynamic stiffness no pole.
    """
    t = np.asarray(tension, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        vertex = np.where(t[:, 2] != 0.0, -t[:, 1] / (2.0 * t[:, 2]), 0.0)
    vertex = np.clip(np.nan_to_num(vertex), 0.0, 1.0)
    values = np.stack([_poly(t, x) for x in (np.zeros(len(t)), np.ones(len(t)), vertex)])
    n_min, n_abs = values.min(axis=0), np.abs(values).max(axis=0)
    ei = E * inertia
    c = np.maximum(0.0, -n_min) * length**2 / (4.0 * np.pi**2 * ei)
    bend = (1.0 - c) * ei * (CC_LAMBDA / length) ** 4 / (rho * area)
    bar = (E * area + n_min) * (np.pi / length) ** 2 / (rho * area)
    return np.minimum(bend, bar), n_abs * length**2 / ei


__all__ = [
    "CC_LAMBDA",
    "MAX_TERMS",
    "NU_MAX",
    "TAIL",
    "axial_transfer",
    "bending_transfer",
    "clamped_bound",
    "piece_motion",
    "prestressed_member_stiffness",
    "scaled_coefficients",
]
