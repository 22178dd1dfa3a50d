"""Independent references for the prestressed tests: power-series (Frobenius) solutions of the
beam-column ODE of a clamped-free beam with a polynomially varying axial force, in mpmath.

In ``xi = x / L`` and with ``w(xi) = sum c_n xi^n`` the free vibration of an Euler-Bernoulli
beam under the axial force ``N(xi)`` (tension positive) is, made dimensionless by ``E I / L^2``,

    ``w'''' - (n(xi) w')' - mu w = 0``,   ``mu = rho S omega^2 L^4 / (E I)``,

whose polynomial coefficients give a recurrence for ``c_{n+4}``. Clamped at 0 (``c_0 = c_1 =
0``) and free at 1 (no moment ``w'' = 0`` and no shear ``w''' - n w' = 0``), the two
solutions started by ``c_2`` and ``c_3`` make a 2 x 2 determinant whose roots are the
frequencies (or, with mu = 0, the buckling loads). The series is entire (polynomial
coefficients) and is summed to convergence at 40 digits; nothing here uses flexarm.

Cases (dimensionless):

- the standing column under its own weight q = rho S g (compression ``n = -gamma (1 - xi)``,
  ``gamma = q L^3 / (E I)``); Greenhill's critical ``gamma = 7.837347`` (Greenhill 1881;
  Timoshenko and Gere, *Theory of Elastic Stability*, 2nd ed., 1961, sec. 2.10);
- the cantilever turning about its root at the rate Omega (tension
  ``n = lam^2 (1 - xi^2) / 2``, ``lam^2 = rho S Omega^2 L^4 / (E I)``); its flapwise
  ``sqrt(mu)`` are tabulated by Wright, Smith, Thresher and Wang, "Vibration modes of
  centrifugally stiffened beams", J. Appl. Mech. 49 (1982) 197-202 (lam = 12: 13.1702). In the
  plane of the turn the spin softening ``-Omega^2`` lowers mu by ``lam^2``.
"""

from __future__ import annotations

import functools

import mpmath as mp

DIGITS = 40
#: Terms of the series: the last ones are below 1e-60 of the sum for mu < 1000 (tested)
TERMS = 160


def _series_end_values(tension, mu, terms):
    """``(w''(1), w'''(1) - n(1) w'(1))`` of the solutions started by c2 = 1 and c3 = 1.

    ``tension`` lists the coefficients of n(xi) (ascending powers)."""
    t = [mp.mpf(a) for a in tension]
    dt = [k * t[k] for k in range(1, len(t))]  # n'(xi)
    out = []
    for start in (2, 3):
        c = [mp.mpf(0)] * (terms + 4)
        c[start] = mp.mpf(1)
        for n in range(terms):
            # coefficient of xi^n in w'''' - n w'' - n' w' - mu w
            s = -mu * c[n]
            for j, a in enumerate(t):
                k = n - j + 2
                if k >= 2:
                    s -= a * k * (k - 1) * c[k]
            for j, a in enumerate(dt):
                k = n - j + 1
                if k >= 1:
                    s -= a * k * c[k]
            c[n + 4] = -s / ((n + 4) * (n + 3) * (n + 2) * (n + 1))
        d1 = mp.fsum(k * c[k] for k in range(1, len(c)))
        d2 = mp.fsum(k * (k - 1) * c[k] for k in range(2, len(c)))
        d3 = mp.fsum(k * (k - 1) * (k - 2) * c[k] for k in range(3, len(c)))
        out.append((d2, d3 - mp.fsum(t) * d1))
    return out


def _determinant(tension, mu, terms=None):
    (a2, a3), (b2, b3) = _series_end_values(tension, mu, TERMS if terms is None else terms)
    return a2 * b3 - b2 * a3


def _first_root(f, lo, hi, steps=40):
    """The first sign change of f on a uniform grid of [lo, hi], refined by bisection
    (Illinois) to the working precision."""
    grid = [lo + (hi - lo) * k / steps for k in range(steps + 1)]
    values = [f(x) for x in grid]
    for k in range(steps):
        if values[k] == 0 or values[k] * values[k + 1] < 0:
            return mp.findroot(f, (grid[k], grid[k + 1]), solver="illinois")
    raise ValueError("no root on the bracket")


@functools.cache  # the same constants are asked for on every mesh of a convergence test
def standing_column_mu(gamma) -> float:
    """Lowest ``mu = rho S omega^2 L^4 / (E I)`` of the clamped-free column under its own
    weight ``gamma = q L^3 / (E I)`` (compression growing to the clamped base)."""
    with mp.workdps(DIGITS):
        g = mp.mpf(gamma)
        return float(_first_root(lambda mu: _determinant([-g, g], mu), mp.mpf(0), mp.mpf(20)))


@functools.cache  # the same constants are asked for on every mesh of a convergence test
def greenhill_gamma() -> float:
    """The critical self-weight ``q L^3 / (E I)`` of the standing column (mu = 0)."""
    with mp.workdps(DIGITS):
        return float(_first_root(lambda g: _determinant([-g, g], 0), mp.mpf(1), mp.mpf(10)))


@functools.cache  # the same constants are asked for on every mesh of a convergence test
def rotating_cantilever_mu(lam, in_plane: bool = True) -> float:
    """Lowest ``mu`` of the cantilever turning about its root at ``lam = Omega sqrt(rho S L^4
    / (E I))``: flapwise (Wright et al. 1982), or in the plane of the turn (``- lam^2``)."""
    with mp.workdps(DIGITS):
        l2 = mp.mpf(lam) ** 2
        soft = l2 if in_plane else 0

        def det(mu):
            return _determinant([l2 / 2, 0, -l2 / 2], mu + soft)

        hi = mp.mpf(12.4) + 2 * l2  # above the first root (Southwell: mu < 12.36 + 1.19 lam^2)
        return float(_first_root(det, mp.mpf(0) - soft + mp.mpf(1e-30), hi))
