"""Exact dynamic stiffness of one frame member, and its clamped-clamped frequency counts.

The axial bar (``E A u'' = -rho A omega^2 u``) and the Bernoulli-Euler beam
(``E I v'''' = rho A omega^2 v``) are solved in closed form, which gives the member's dynamic
stiffness ``D(omega)``: the end forces of a harmonic motion of amplitude q, ``f = D(omega) q``,
transcendental in omega; for small omega it is ``Ke - omega^2 Me + O(omega^4)`` with the Ke,
Me of Eq. 2-3. The Timoshenko beam (shear and rotary inertia) is solved by the transfer matrix
of its state ``(v, psi, Q, M)``.

The counts ``J0`` of the member's own clamped-clamped frequencies below omega (the modes the
nodal DOF cannot see) are the first term of the Wittrick-Williams count
(:mod:`flexarm.references.wittrick_williams`).
"""

from __future__ import annotations

from math import factorial

import numpy as np

from .._numerics import AXIAL, BENDING, expm_taylor
from .errors import ReferenceSolverError

#: Below this lambda = beta L the bending functions use their power series (no cancellation).
SERIES_BELOW = 1.5
#: Largest count of clamped-member frequencies below a trial omega (beyond, mu / pi is not
#: an exact integer in floating point).
MAX_COUNT = 2.0**52
#: The lowest roots lambda of ``cos(lambda) cosh(lambda) = 1`` (clamped-clamped beam); beyond,
#: ``(n + 1/2) pi`` to within 1e-9.
CLAMPED_CLAMPED_LAMBDA = np.array(
    [4.730040744862704, 7.853204624095838, 10.99560783800167, 14.13716549125746]
)

_TERMS = 12
_K = np.arange(_TERMS)
_A = (-4.0) ** _K  # alternating coefficients of the products cos cosh, sin cosh, ...
_F = np.array([1.0 / factorial(n) for n in range(4 * _TERMS + 8)])


def axial_dynamic_stiffness(E, rho, area, length, omega) -> np.ndarray:
    """Exact dynamic stiffness of the axial bar, shape (..., 2, 2) on (u1, u2).

    With ``mu = omega L sqrt(rho / E)``: ``(E A / L) mu / sin(mu) [[cos mu, -1], [-1, cos mu]]``;
    it tends to the static ``E A / L [[1, -1], [-1, 1]]`` as omega -> 0 and has poles at the
    clamped-clamped bar frequencies ``mu = n pi``.

    >>> d = axial_dynamic_stiffness(71e9, 2710.0, 0.0012, 1.0, 0.0)
    >>> bool(np.allclose(d, 71e9 * 0.0012 * np.array([[1, -1], [-1, 1]])))
    True
    """
    E, rho, area, length, omega = np.broadcast_arrays(
        *map(np.asarray, (E, rho, area, length, omega))
    )
    mu = omega * length * np.sqrt(rho / E)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = 1.0 / np.sinc(mu / np.pi)  # mu / sin(mu), 1 at mu = 0
    k = E * area / length
    d = np.empty((*mu.shape, 2, 2))
    d[..., 0, 0] = d[..., 1, 1] = k * ratio * np.cos(mu)
    d[..., 0, 1] = d[..., 1, 0] = -k * ratio
    return d


def bending_dynamic_stiffness(E, rho, area, inertia, length, omega) -> np.ndarray:
    """Exact dynamic stiffness of the Bernoulli-Euler beam, shape (..., 4, 4) on (v1 t1 v2 t2).

    With ``lambda = L (rho A omega^2 / (E I))^(1/4)``, ``c, s = cos, sin(lambda)``,
    ``C, S = cosh, sinh(lambda)`` and ``Delta = 1 - c C`` (e.g. Banerjee, J. Sound Vib. 1997;
    Howson, Comput. Struct. 1979), in the sign convention of Eq. 2::

        F1 = EI/L^3 lambda^3 (s C + c S) / Delta     F2 = EI/L^2 lambda^2 s S / Delta
        F3 = -EI/L^3 lambda^3 (s + S) / Delta        F4 = EI/L^2 lambda^2 (C - c) / Delta
        F5 = EI/L lambda (s C - c S) / Delta         F6 = EI/L lambda (S - s) / Delta

        D = [[F1, F2, F3, F4], [F2, F5, -F4, F6], [F3, -F4, F1, -F2], [F4, F6, -F2, F5]]

    Small lambda uses the power series of the six functions (no cancellation in Delta), large
    lambda their forms divided by cosh (no overflow). At omega = 0 this is the bending block of
    Eq. 2 (12, 6L, 4L^2, 2L^2 times EI/L^3).

    >>> d = bending_dynamic_stiffness(71e9, 2710.0, 0.0012, 9e-8, 1.0, 0.0)
    >>> (d / (71e9 * 9e-8)).round(9)[0].tolist()
    [12.0, 6.0, -12.0, 6.0]
    """
    E, rho, area, inertia, length, omega = np.broadcast_arrays(
        *map(np.asarray, (E, rho, area, inertia, length, omega))
    )
    lam = length * np.sqrt(np.sqrt(rho * area * omega**2 / (E * inertia)))
    flat = lam.ravel()
    small = flat < SERIES_BELOW
    f = np.empty((6, flat.size))
    f[:, small] = bending_series(flat[small])
    f[:, ~small] = bending_closed(flat[~small])
    f = f.reshape(6, *lam.shape)
    ei = E * inertia
    F1, F3 = ei / length**3 * f[0], ei / length**3 * f[2]
    F2, F4 = ei / length**2 * f[1], ei / length**2 * f[3]
    F5, F6 = ei / length * f[4], ei / length * f[5]
    rows = [[F1, F2, F3, F4], [F2, F5, -F4, F6], [F3, -F4, F1, -F2], [F4, F6, -F2, F5]]
    return np.moveaxis(np.array(rows), (0, 1), (-2, -1))


def bending_series(lam: np.ndarray) -> np.ndarray:
    """The six ``F * L^k / EI`` of :func:`bending_dynamic_stiffness` from power series.

    In ``y = lambda^4``: ``1 - cC = lambda^4 4 sum (-4)^k y^k / (4k + 4)!``,
    ``sC + cS = 2 lambda sum (-4)^k y^k / (4k + 1)!``, ``sS = lambda^2 2 sum (-4)^k y^k /
    (4k + 2)!``, ``s + S = 2 lambda sum y^k / (4k + 1)!``, ``C - c = 2 lambda^2 sum y^k /
    (4k + 2)!``, ``sC - cS = 4 lambda^3 sum (-4)^k y^k / (4k + 3)!``, ``S - s = 2 lambda^3 sum
    y^k / (4k + 3)!``; the powers of lambda cancel in the ratios.
    """
    y = lam[..., None] ** 4
    powers = y**_K
    fac = lambda n: _F[4 * _K + n]  # noqa: E731  1 / (4k + n)!
    d = 4.0 * (powers * _A * fac(4)).sum(-1)
    p1 = 2.0 * (powers * _A * fac(1)).sum(-1)
    p2 = 2.0 * (powers * _A * fac(2)).sum(-1)
    p3 = 2.0 * (powers * fac(1)).sum(-1)
    p4 = 2.0 * (powers * fac(2)).sum(-1)
    p5 = 4.0 * (powers * _A * fac(3)).sum(-1)
    p6 = 2.0 * (powers * fac(3)).sum(-1)
    return np.array([p1, p2, -p3, p4, p5, p6]) / d


def bending_closed(lam: np.ndarray) -> np.ndarray:
    """The six ``F * L^k / EI`` from the closed forms divided by cosh (t = tanh, e = sech)."""
    s, c = np.sin(lam), np.cos(lam)
    x = np.exp(-lam)
    t = (1.0 - x * x) / (1.0 + x * x)
    e = 2.0 * x / (1.0 + x * x)
    with np.errstate(divide="ignore", invalid="ignore"):
        den = 1.0 / (e - c)  # (1 - c C) / C
    return np.array(
        [
            lam**3 * (s + c * t) * den,
            lam**2 * s * t * den,
            -(lam**3) * (s * e + t) * den,
            lam**2 * (1.0 - c * e) * den,
            lam * (s - c * t) * den,
            lam * (t - s * e) * den,
        ]
    )


def member_dynamic_stiffness(E, rho, area, inertia, length, omega) -> np.ndarray:
    """Exact dynamic stiffness of the Euler-Bernoulli frame member in local axes, (..., 6, 6).

    Local DOF order ``(u1, v1, theta1, u2, v2, theta2)`` as in Eq. 2; for small omega it is
    ``Ke - omega^2 Me + O(omega^4)`` with the Ke, Me of Eq. 2-3.

    >>> d = member_dynamic_stiffness(71e9, 2710.0, 0.0012, 9e-8, 1.0, 100.0)
    >>> d.shape, bool(np.allclose(d, d.T))
    ((6, 6), True)
    """
    a = axial_dynamic_stiffness(E, rho, area, length, omega)
    b = bending_dynamic_stiffness(E, rho, area, inertia, length, omega)
    d = np.zeros((*a.shape[:-2], 6, 6))
    d[..., AXIAL[:, None], AXIAL[None, :]] = a
    d[..., BENDING[:, None], BENDING[None, :]] = b
    return d


def state_matrix(ei, shear, rho, area, inertia, length, omega, rotary: bool = True) -> np.ndarray:
    """Coefficients (..., 4, 4) of the beam's state equation ``y' = A y`` in member units.

    The scaled state is ``y = (v / L, psi, Q L^2 / EI, M L / EI)`` along ``x / L``, with
    ``Q = kappa G S (v' - psi)`` (``shear`` = kappa G S) and ``M = E I psi'``:
    ``v' = psi + Q / (kappa G S)``, ``psi' = M / (E I)``, ``Q' = -rho S omega^2 v``,
    ``M' = -Q - rho I omega^2 psi``. The coefficients are ``phi / 12 = E I / (kappa G S L^2)``,
    ``-lambda^4`` and (``rotary``) ``-rho I omega^2 L^2 / (E I)``; ``shear = inf`` and
    ``rotary=False`` give the Euler-Bernoulli beam.
    """
    L = length
    a = np.zeros((*np.shape(L), 4, 4))
    a[..., 0, 1] = 1.0
    a[..., 0, 2] = ei / (shear * L**2)  # phi / 12
    a[..., 1, 3] = 1.0
    a[..., 2, 0] = -rho * area * omega**2 * L**4 / ei  # -lambda^4
    if rotary:
        a[..., 3, 1] = -rho * inertia * omega**2 * L**2 / ei
    a[..., 3, 2] = -1.0
    return a


def timoshenko_bending_dynamic_stiffness(
    E, shear, rho, area, inertia, length, omega
) -> np.ndarray:
    """Exact dynamic stiffness of the Timoshenko beam, shape (..., 4, 4) on (v1 psi1 v2 psi2).

    ``shear`` is kappa G S. The transfer matrix over the member is the matrix exponential of
    :func:`state_matrix`, accurate for the short pieces the exact solver uses (lambda below
    the clamped-clamped value). The end forces are ``(-Q, -M)`` at x = 0 and ``(Q, M)`` at L.
    At omega = 0 this is the element of :func:`flexarm.elements.timoshenko_stiffness`, and
    ``-dD/d omega^2`` there is its consistent mass (tests check both).
    """
    E, shear, rho, area, inertia, length, omega = np.broadcast_arrays(
        *map(np.asarray, (E, shear, rho, area, inertia, length, omega))
    )
    ei, L = E * inertia, length
    t = expm_taylor(state_matrix(ei, shear, rho, area, inertia, L, omega))
    t_dd, t_ds, t_sd, t_ss = t[..., :2, :2], t[..., :2, 2:], t[..., 2:, :2], t[..., 2:, 2:]
    eye = np.broadcast_to(np.eye(2), t_dd.shape)
    x = np.linalg.solve(t_ds, np.concatenate([-t_dd, eye], axis=-1))  # s(0) from (d0, dL)
    y = np.concatenate([t_sd, np.zeros_like(t_sd)], axis=-1) + t_ss @ x  # s(L)
    d = np.concatenate([-x, y], axis=-2)  # rows (Q1 M1 Q2 M2), columns (v1 psi1 v2 psi2)
    force = np.stack([ei / L**2, ei / L, ei / L**2, ei / L], axis=-1)
    disp = np.stack([1.0 / L, np.ones_like(L), 1.0 / L, np.ones_like(L)], axis=-1)
    return force[..., :, None] * d * disp[..., None, :]


def timoshenko_clamped_bound(E, shear, rho, area, inertia, length) -> np.ndarray:
    """A lower bound (rad/s) on the first clamped-clamped frequency of a Timoshenko member.

    With both ends fixed, ``int v^2 <= (L/pi)^2 int v'^2`` (Wirtinger) and ``v' = gamma + psi``
    bound the kinetic by the strain energy term by term:
    ``omega_1^2 >= min(kappa G S pi^2 / (2 rho S L^2), E I pi^4 / (2 rho S L^4 + rho I pi^2
    L^2))``, and the bar's is ``pi sqrt(E / rho) / L``. Below it the member contributes
    nothing to J0, which the exact Timoshenko solution relies on.
    """
    L2 = np.asarray(length) ** 2
    shear_bound = shear * np.pi**2 / (2.0 * rho * area * L2)
    bend_bound = (
        E * inertia * np.pi**4 / (2.0 * rho * area * L2**2 + rho * inertia * np.pi**2 * L2)
    )
    axial = np.pi**2 * E / (rho * L2)
    return np.sqrt(np.minimum(np.minimum(shear_bound, bend_bound), axial))


def clamped_axial_count(E, rho, length, omega) -> np.ndarray:
    """Number of natural frequencies of the clamped-clamped bar below omega.

    Its frequencies are ``n pi sqrt(E / rho) / L`` (n = 1, 2, ...), so the count is
    ``floor(mu / pi)`` with ``mu = omega L sqrt(rho / E)``.

    >>> int(clamped_axial_count(71e9, 2710.0, 1.0, 2.0 * np.pi * np.sqrt(71e9 / 2710.0) + 1))
    2
    """
    mu = np.asarray(omega) * np.asarray(length) * np.sqrt(np.asarray(rho) / np.asarray(E))
    return _as_count(np.floor(mu / np.pi), omega)


def clamped_bending_count(E, rho, area, inertia, length, omega) -> np.ndarray:
    """Number of natural frequencies of the clamped-clamped Bernoulli-Euler beam below omega.

    Williams and Wittrick (Int. J. Mech. Sci. 12, 1970, 781-791):
    ``j = i - (1 - (-1)^i sgn(1 - cos(lambda) cosh(lambda))) / 2`` with ``i = floor(lambda /
    pi)``; the roots of ``cos(lambda) cosh(lambda) = 1`` are 4.7300, 7.8532, 10.9956, ...

    >>> [int(clamped_bending_count(1.0, 1.0, 1.0, 1.0, 1.0, x**2)) for x in (4.7, 4.8, 7.9)]
    [0, 1, 2]
    """
    E, rho, area, inertia, length, omega = np.broadcast_arrays(
        *map(np.asarray, (E, rho, area, inertia, length, omega))
    )
    lam = length * np.sqrt(np.sqrt(rho * area * omega**2 / (E * inertia)))
    i = _as_count(np.floor(lam / np.pi), omega)
    # sign of 1 - c C, i.e. of sech(lambda) - cos(lambda); positive for small lambda
    x = np.exp(-lam)
    sign = np.where((lam < SERIES_BELOW) | (2.0 * x / (1.0 + x * x) - np.cos(lam) > 0), 1, -1)
    return i - (1 - (1 - 2 * (i % 2)) * sign) // 2


def _as_count(x: np.ndarray, omega) -> np.ndarray:
    """``x`` (whole numbers) as ints, or ReferenceSolverError if a count passes :data:`MAX_COUNT`
    (the spectrum of the members spans more than a float resolves)."""
    if not np.all(x <= MAX_COUNT):
        raise ReferenceSolverError(
            f"more than {MAX_COUNT:.0e} clamped-member frequencies lie below omega = "
            f"{float(np.max(omega)):.3g} rad/s: the members' axial and bending frequencies "
            "are too far apart for the exact solver; use method 'cholesky'"
        )
    return x.astype(int)


__all__ = [
    "CLAMPED_CLAMPED_LAMBDA",
    "MAX_COUNT",
    "SERIES_BELOW",
    "axial_dynamic_stiffness",
    "bending_closed",
    "bending_dynamic_stiffness",
    "bending_series",
    "clamped_axial_count",
    "clamped_bending_count",
    "member_dynamic_stiffness",
    "state_matrix",
    "timoshenko_bending_dynamic_stiffness",
    "timoshenko_clamped_bound",
]
