"""Element matrices that some readings of Table II use instead of Eq. 2-3 as corrected: the
printed (misprinted) Ke and Me evaluated literally, and a lumped mass.

All are stacks like :func:`flexarm.elements.stiffness`: scalar arguments give one (6, 6)
matrix wrapped in a stack of one, arrays of n values give (n, 6, 6). The printed matrices are
those of :mod:`flexarm.study.verification.symbolic`, turned into numbers once (first use).
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np
import sympy as sp

from flexarm.study.verification import symbolic


def printed_stiffness(E, area, inertia, length) -> np.ndarray:
    """Eq. 2 as printed (Ke[5, 1] = 6L, not 6aL): ``symbolic.printed_stiffness`` evaluated
    with ``a = E I / L^3``, ``b = E S / L`` (Eq. 1).

    The matrix is not symmetric. (n_elements, 6, 6) like :func:`flexarm.elements.stiffness`.
    """
    f = _printed_stiffness_function()
    E, area, inertia, length = np.broadcast_arrays(*map(np.asarray, (E, area, inertia, length)))
    a, b = E * inertia / length**3, E * area / length
    return np.stack([f(*v) for v in zip(a.ravel(), b.ravel(), length.ravel(), strict=True)])


def printed_mass(rho, area, length) -> np.ndarray:
    """Eq. 3 as printed, row 6 read literally in order: ``(0, -13L - 3L^2, 0, -22L, 4L^2, 0)``
    (``symbolic.printed_mass`` evaluated, times ``rho S L / 420``). Not symmetric, and its last
    diagonal entry is 0."""
    f = _printed_mass_function()
    rho, area, length = np.broadcast_arrays(*map(np.asarray, (rho, area, length)))
    c = (rho * area * length / 420.0).ravel()
    return np.stack([ci * f(L) for ci, L in zip(c, length.ravel(), strict=True)])


def lumped_mass(rho, area, length) -> np.ndarray:
    """Lumped mass: ``rho S L / 2`` on the two translations of each node, no rotary mass.

    >>> m = lumped_mass(2710.0, 0.0012, 1.0)
    >>> round(float(np.trace(m)), 6), float(m[2, 2])  # twice the mass rho S L; no rotation
    (6.504, 0.0)
    """
    rho, area, length = np.broadcast_arrays(*map(np.asarray, (rho, area, length)))
    m = np.zeros((*rho.shape, 6, 6))
    for d in (0, 1, 3, 4):
        m[..., d, d] = 0.5 * rho * area * length
    return m


@functools.cache
def _printed_stiffness_function() -> Callable[..., np.ndarray]:
    return _lambdify(symbolic.printed_stiffness(), (symbolic.a, symbolic.b, symbolic.L))


@functools.cache
def _printed_mass_function() -> Callable[..., np.ndarray]:
    return _lambdify(symbolic.printed_mass(), (symbolic.L,))


def _lambdify(matrix: sp.Matrix, symbols) -> Callable[..., np.ndarray]:
    f = sp.lambdify(symbols, matrix, "numpy")
    return lambda *v: np.array(f(*v), dtype=float)


__all__ = [
    "lumped_mass",
    "printed_mass",
    "printed_stiffness",
]
