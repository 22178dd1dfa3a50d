"""The grillage element (:mod:`flexarm.grillage`) derived symbolically from its shape
functions, like the in-plane one in :mod:`~flexarm.study.verification.symbolic`.

Local DOF ``(phi1, psi1, w1, phi2, psi2, w2)``: the twist phi is linear along the element,
w a Hermite cubic whose slope is ``w' = -psi`` (a rotation psi about the in-plane normal y
lowers the axis). Stiffness ``int G J phi'^2 + E I_out w''^2``, mass
``int rho I_p phi^2 + rho S w^2`` (Euler-Bernoulli: no rotary inertia of bending, as in-plane).

>>> K, M = derived_grillage()
>>> K[0, 3], K[2, 1]
(-G*J/L, -6*E*Io/L**2)
"""

from __future__ import annotations

import functools

import sympy as sp

from .symbolic import E, G, L, S, rho, x

#: Out-of-plane second moment, torsion constant and polar moment of the section.
Io, J, Ip = sp.symbols("Io J Ip", positive=True)


def grillage_shape_functions() -> tuple[sp.Matrix, sp.Matrix]:
    """Rows (N_phi, N_w) over the local DOF, as functions of x in [0, L]."""
    xi = x / L
    n_phi = sp.Matrix([[1 - xi, 0, 0, xi, 0, 0]])
    # Hermite cubics in (w1, w1', w2, w2'), with w' = -psi at both nodes
    h1, h2 = 1 - 3 * xi**2 + 2 * xi**3, L * (xi - 2 * xi**2 + xi**3)
    h3, h4 = 3 * xi**2 - 2 * xi**3, L * (xi**3 - xi**2)
    n_w = sp.Matrix([[0, -h2, h1, 0, -h4, h3]])
    return n_phi, n_w


@functools.cache
def _derived() -> tuple[sp.Matrix, sp.Matrix]:
    n_phi, n_w = grillage_shape_functions()
    k = G * J * n_phi.diff(x).T * n_phi.diff(x) + E * Io * n_w.diff(x, 2).T * n_w.diff(x, 2)
    m = rho * Ip * n_phi.T * n_phi + rho * S * n_w.T * n_w
    return (
        sp.simplify(sp.integrate(k, (x, 0, L))),
        sp.simplify(sp.integrate(m, (x, 0, L))),
    )


def derived_grillage() -> tuple[sp.Matrix, sp.Matrix]:
    """The local stiffness and consistent mass (6 x 6), derived (fresh copies)."""
    k, m = _derived()
    return k.copy(), m.copy()


def grillage_functions():
    """:func:`derived_grillage` as numeric functions ``k(E, G, Io, J, L)`` and
    ``m(rho, S, Ip, L)``."""
    k, m = _derived()
    return sp.lambdify((E, G, Io, J, L), k, "numpy"), sp.lambdify((rho, S, Ip, L), m, "numpy")


__all__ = ["Io", "Ip", "J", "derived_grillage", "grillage_functions", "grillage_shape_functions"]
