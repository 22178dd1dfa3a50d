"""Closed-form solutions the FEM and the exact solver are checked against.

Each cites its source. Euler-Bernoulli beams of flexural rigidity ``E I`` and mass per length
``rho S``: ``omega_n = lambda_n^2 sqrt(E I / (rho S L^4))``.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq


def roots(f, n: int, first: float, period: float = np.pi, half_width: float = 1.2) -> np.ndarray:
    """n roots of f near ``first + k period`` by Brent's method (bracket +- half_width)."""
    brackets = [
        (first + k * period - half_width, first + k * period + half_width) for k in range(n)
    ]
    return np.array([brentq(f, a, b, xtol=1e-15, rtol=8.9e-16) for a, b in brackets])


def cantilever_roots(n: int) -> np.ndarray:
    """lambda_n = beta_n L of the clamped-free beam: ``1 + cos cosh = 0``, solved as
    ``sech + cos = 0`` (Blevins, *Formulas for Natural Frequency and Mode Shape*, Table 8-1:
    1.87510407, 4.69409113, 7.85475744, then about (n - 1/2) pi).

    >>> cantilever_roots(3).round(8).tolist()
    [1.87510407, 4.69409113, 7.85475744]
    """
    return roots(lambda x: 1 / np.cosh(x) + np.cos(x), n, 0.5 * np.pi)


def clamped_clamped_roots(n: int) -> np.ndarray:
    """lambda_n of the clamped-clamped beam: ``cos cosh = 1``, solved as ``sech - cos = 0``
    (Blevins Table 8-1: 4.73004074, 7.85320462, 10.9956078, then about (n + 1/2) pi)."""
    return roots(lambda x: 1 / np.cosh(x) - np.cos(x), n, 1.5 * np.pi)


def bending_omega(lam, E: float, inertia: float, rho: float, area: float, length: float):
    """``omega = lambda^2 sqrt(E I / (rho S L^4))`` (rad/s) of an Euler-Bernoulli beam."""
    return np.asarray(lam) ** 2 * np.sqrt(E * inertia / (rho * area * length**4))


def cantilever_omega(n: int, E: float, inertia: float, rho: float, area: float, length: float):
    """The n lowest bending frequencies (rad/s) of a clamped-free Euler-Bernoulli beam.

    >>> round(float(cantilever_omega(1, 71e9, 9e-8, 2710.0, 0.0012, 2.0)[0]), 2)
    38.96
    """
    return bending_omega(cantilever_roots(n), E, inertia, rho, area, length)
