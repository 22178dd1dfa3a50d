"""Symbolic element matrices (sympy): the derivation from the shape functions, and the paper's
Eq. 2, 3 and 9 transcribed literally, misprints included, to show what was corrected.

>>> K = derived_stiffness()
>>> K[5, 1]
6*E*I/L**2
>>> misprints(printed_stiffness(), in_paper_notation(derived_stiffness()))
[((5, 1), 6*L, 6*L*a)]
"""

from __future__ import annotations

import sympy as sp

x, L, E, I, S, rho, beta = sp.symbols("x L E I S rho beta", positive=True)
a, b = sp.symbols("a b", positive=True)


def shape_functions():
    """Linear axial and Hermite cubic bending shape functions, rows (N_u, N_v) over the
    local DOF (u1, v1, theta1, u2, v2, theta2), as functions of x in [0, L]."""
    xi = x / L
    Nu = sp.Matrix([[1 - xi, 0, 0, xi, 0, 0]])
    Nv = sp.Matrix(
        [
            [
                0,
                1 - 3 * xi**2 + 2 * xi**3,
                L * (xi - 2 * xi**2 + xi**3),
                0,
                3 * xi**2 - 2 * xi**3,
                L * (xi**3 - xi**2),
            ]
        ]
    )
    return Nu, Nv


def derived_stiffness() -> sp.Matrix:
    """Ke = integral of E S N_u'^T N_u' + E I N_v''^T N_v'' over the element (Eq. 2, derived)."""
    Nu, Nv = shape_functions()
    integrand = E * S * Nu.diff(x).T * Nu.diff(x) + E * I * Nv.diff(x, 2).T * Nv.diff(x, 2)
    return sp.simplify(sp.integrate(integrand, (x, 0, L)))


def derived_mass() -> sp.Matrix:
    """Me = integral of rho S (N_u^T N_u + N_v^T N_v) over the element (Eq. 3, derived)."""
    Nu, Nv = shape_functions()
    return sp.simplify(sp.integrate(rho * S * (Nu.T * Nu + Nv.T * Nv), (x, 0, L)))


def derived_rotation() -> sp.Matrix:
    """T(beta) of Eq. 9 on one node: global (U, V, theta) to local (u, v, theta)."""
    c, s = sp.cos(beta), sp.sin(beta)
    return sp.Matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def printed_stiffness() -> sp.Matrix:
    """Eq. 2 exactly as printed, with a = E I / L^3 and b = E S / L (Eq. 1) kept symbolic.

    Row 6 prints ``6L`` where ``6aL`` belongs.
    """
    return sp.Matrix(
        [
            [b, 0, 0, -b, 0, 0],
            [0, 12 * a, 6 * a * L, 0, -12 * a, 6 * a * L],
            [0, 6 * L * a, 4 * a * L**2, 0, -6 * a * L, 2 * a * L**2],
            [-b, 0, 0, b, 0, 0],
            [0, -12 * a, -6 * a * L, 0, 12 * a, -6 * a * L],
            [0, 6 * L, 2 * a * L**2, 0, -6 * a * L, 4 * a * L**2],
        ]
    )


def printed_mass() -> sp.Matrix:
    """Eq. 3 as printed, without its factor rho S L / 420.

    Row 6 prints only ``0, -13L-3L^2, 0, -22L, 4L^2``: five entries for six columns, the
    ``-13L`` and ``-3L^2`` run together. Read literally, in order, the row is
    ``(0, -13L - 3L^2, 0, -22L, 4L^2, 0)``.
    """
    return sp.Matrix(
        [
            [140, 0, 0, 70, 0, 0],
            [0, 156, 22 * L, 0, 54, -13 * L],
            [0, 22 * L, 4 * L**2, 0, 13 * L, -3 * L**2],
            [70, 0, 0, 140, 0, 0],
            [0, 54, 13 * L, 0, 156, -22 * L],
            [0, -13 * L - 3 * L**2, 0, -22 * L, 4 * L**2, 0],
        ]
    )


def printed_rotation() -> sp.Matrix:
    """Eq. 9 as printed: the second row ``-sin(beta) cos(beta) & 0`` lost a column separator,
    leaving two entries; padded here with the missing one as 0."""
    c, s = sp.cos(beta), sp.sin(beta)
    return sp.Matrix([[c, s, 0], [-s * c, 0, 0], [0, 0, 1]])


def in_paper_notation(matrix: sp.Matrix) -> sp.Matrix:
    """Rewrite a derived stiffness in the paper's a = E I / L^3, b = E S / L (Eq. 1)."""
    return sp.simplify(matrix.subs({E * I: a * L**3}).subs({E * S: b * L}))


def misprints(printed: sp.Matrix, derived: sp.Matrix):
    """The entries where ``printed`` differs from ``derived``: ``((row, col), printed, correct)``
    with 0-based indices."""
    rows, cols = derived.shape
    return [
        ((i, j), printed[i, j], derived[i, j])
        for i in range(rows)
        for j in range(cols)
        if sp.simplify(printed[i, j] - derived[i, j]) != 0
    ]
