"""Matrices of the 2-D frame element with 3 DOF per node (u, v, theta), local DOF order
``(u1, v1, theta1, u2, v2, theta2)``; scalars give one (6, 6) matrix, arrays an (n, 6, 6) stack.

The paper's printed Eq. 2, 3 and 9 contain misprints (Ke[5, 1] ``6L`` for ``6aL``; row 6 of
Me lost entries; the second row of T is garbled); these are the correct symmetric matrices.
"""

from __future__ import annotations

import numpy as np

from ._numerics import BENDING


def stiffness(E, area, inertia, length):
    """Local stiffness Ke of the Euler-Bernoulli frame element (Eq. 1-2).

    With ``a = E I / L^3`` and ``b = E S / L``.

    >>> k = stiffness(71e9, 0.0012, 9e-8, 0.25)
    >>> bool(np.allclose(k, k.T)), k.shape
    (True, (6, 6))
    """
    E, area, inertia, length = map(np.asarray, (E, area, inertia, length))
    return _frame_stiffness(E * area / length, E * inertia / length**3, length, 0.0 * length)


def consistent_mass(rho, area, length):
    """Local consistent mass Me of the Euler-Bernoulli frame element (Eq. 3).

    ``rho S L / 420`` times the classical matrix of linear axial and Hermite cubic bending
    shape functions.

    >>> m = consistent_mass(2710.0, 0.0012, 1.0)
    >>> round(float(m[[0, 3]][:, [0, 3]].sum()), 6)  # the element's mass, rho S L
    3.252
    """
    rho, area, length = map(np.asarray, (rho, area, length))
    c = rho * area * length / 420.0
    L = length
    entries = (
        140 * c, 70 * c, 156 * c, 22 * L * c, 54 * c, -13 * L * c, 4 * L**2 * c, 13 * L * c,
        -3 * L**2 * c, -22 * L * c,
    )  # fmt: skip
    m = _from_entries(entries, _MASS_PATTERN)
    return m


def timoshenko_stiffness(E, G, area, inertia, length, shear_coefficient=5.0 / 6.0):
    """Local stiffness of the Timoshenko frame element (shear-flexible bending).

    Bending part ``E I / ((1 + phi) L^3)`` times the classical matrix with
    ``phi = 12 E I / (kappa G S L^2)``; it equals :func:`stiffness` when ``phi -> 0``.
    """
    E, G, area, inertia, length, kappa = np.broadcast_arrays(
        *map(np.asarray, (E, G, area, inertia, length, shear_coefficient))
    )
    phi = shear_parameter(E, G, area, inertia, length, kappa)
    return _frame_stiffness(E * area / length, E * inertia / length**3, length, phi)


def _frame_stiffness(b, a, L, phi):
    """Axial ``b = E S / L`` and bending ``a = E I / L^3`` (Eq. 1) in the 6x6 local matrix of
    Eq. 2, with Timoshenko's shear parameter ``phi`` (0 for Euler-Bernoulli)."""
    a = a / (1 + phi)
    entries = (
        b, -b, 12 * a, 6 * a * L, -12 * a, (4 + phi) * a * L**2, -6 * a * L,
        (2 - phi) * a * L**2,
    )  # fmt: skip
    k = _from_entries(entries, _STIFFNESS_PATTERN)
    return k


def timoshenko_mass(rho, area, inertia, length, phi):
    """Local consistent mass of the Timoshenko element, rotary inertia included.

    The translational and rotary parts of the interdependent-interpolation element
    (Friedman and Kosmatka, 1993); with ``phi = 0`` and no rotary inertia it equals
    :func:`consistent_mass`.
    """
    rho, area, inertia, length, p = np.broadcast_arrays(
        *map(np.asarray, (rho, area, inertia, length, phi))
    )
    L = length
    ct = rho * area * L / (1 + p) ** 2
    t1 = 13 / 35 + 7 / 10 * p + p**2 / 3
    t2 = (11 / 210 + 11 / 120 * p + p**2 / 24) * L
    t3 = 9 / 70 + 3 / 10 * p + p**2 / 6
    t4 = (13 / 420 + 3 / 40 * p + p**2 / 24) * L
    t5 = (1 / 105 + p / 60 + p**2 / 120) * L**2
    t6 = (1 / 140 + p / 60 + p**2 / 120) * L**2
    trans = ct * np.stack(
        [[t1, t2, t3, -t4], [t2, t5, t4, -t6], [t3, t4, t1, -t2], [-t4, -t6, -t2, t5]]
    )
    cr = rho * inertia / ((1 + p) ** 2 * L)
    r1 = 6 / 5 + 0 * p
    r2 = (1 / 10 - p / 2) * L
    r3 = (2 / 15 + p / 6 + p**2 / 3) * L**2
    r4 = (-1 / 30 - p / 6 + p**2 / 6) * L**2
    rot = cr * np.stack(
        [[r1, r2, -r1, r2], [r2, r3, -r2, r4], [-r1, -r2, r1, -r2], [r2, r4, -r2, r3]]
    )
    c = rho * area * L / 6.0
    m = _zeros(c.shape)
    m[..., 0, 0] = m[..., 3, 3] = 2 * c
    m[..., 0, 3] = m[..., 3, 0] = c
    m[..., BENDING[:, None], BENDING[None, :]] = np.moveaxis(trans + rot, (0, 1), (-2, -1))
    return m


def geometric_stiffness(axial_force, length, axial: bool = True):
    """Local initial-stress (geometric) stiffness K_G of the frame element under an axial force.

    The second variation of ``N/2 * integral (u'^2 + v'^2) dx`` over the element's own shape
    functions (Hermite cubics for v, linear for u), with ``N`` the axial force (tension
    positive): on the bending DOF (v1 t1 v2 t2)

        ``N / (30 L) [[36, 3L, -36, 3L], [3L, 4L^2, -3L, -L^2],
        [-36, -3L, 36, -3L], [3L, -L^2, -3L, 4L^2]]``

    (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968, ch. 15; Cook, Malkus, Plesha
    and Witt, *Concepts and Applications of Finite Element Analysis*, 4th ed., 2002, ch. 18),
    and, with ``axial=True`` (default), the string term ``N / L [[1, -1], [-1, 1]]`` of
    ``u'^2`` on the axial pair (u1, u2), which makes K_G isotropic on the translations.
    Stacked like :func:`stiffness`.

    >>> kg = geometric_stiffness(-100.0, 0.5)
    >>> bool(np.allclose(kg, kg.T)), round(float(kg[1, 1]), 6)
    (True, -240.0)
    """
    N, L = np.broadcast_arrays(*map(np.asarray, (axial_force, length)))
    c = N / (30.0 * L)
    k = _zeros(c.shape)
    if axial:
        k[..., 0, 0] = k[..., 3, 3] = N / L
        k[..., 0, 3] = k[..., 3, 0] = -N / L
    bend = np.stack(
        [
            [36 * c, 3 * L * c, -36 * c, 3 * L * c],
            [3 * L * c, 4 * L**2 * c, -3 * L * c, -(L**2) * c],
            [-36 * c, -3 * L * c, 36 * c, -3 * L * c],
            [3 * L * c, -(L**2) * c, -3 * L * c, 4 * L**2 * c],
        ]
    )
    k[..., BENDING[:, None], BENDING[None, :]] = np.moveaxis(bend, (0, 1), (-2, -1))
    return k


#: The bending part of :func:`geometric_stiffness_profile`, times ``420 L``: the integrals
#: ``420 L^2 integral phi_k H'^T H' dx`` of the Hermite cubics' slopes H' (v1 t1 v2 t2, the
#: rotations' rows and columns without their factor L) weighted by the quadratic Lagrange
#: polynomials phi_k of the nodes xi = 0, 1/2, 1. Their sum is the constant force's
#: ``14 [[36, 3, -36, 3], ...]``.
_PROFILE_BENDING = np.array(
    [
        [[36, -24, -36, 18], [-24, 30, 24, -5], [-36, 24, 36, -18], [18, -5, -18, 2]],
        [[432, 48, -432, 48], [48, 24, -48, -4], [-432, -48, 432, -48], [48, -4, -48, 24]],
        [[36, 18, -36, -24], [18, 2, -18, -5], [-36, -18, 36, 24], [-24, -5, 24, 30]],
    ],
    dtype=float,
)
#: Powers of L of the bending entries (v, t, v, t): L^0 on v-v, L^1 on v-t, L^2 on t-t.
_L_POWER = np.add.outer([0, 1, 0, 1], [0, 1, 0, 1])


def geometric_stiffness_profile(profile, length, axial: bool = True):
    """Local geometric stiffness K_G of an element whose axial force varies along it.

    ``profile[..., k]`` is the axial force (N, tension positive) at ``xi = 0, 1/2, 1`` (near
    node, middle, far node); N(xi) is the quadratic through them: exactly the force of a
    distributed axial load linear along the element (constant: the weight, linear: the
    centrifugal load of a turn). K_G is ``integral N(x) (dH/dx)^T (dH/dx) dx`` over the Hermite
    cubics, in closed form (:data:`_PROFILE_BENDING`), and on the axial pair the string term
    of the mean force; the prestressed eigenvalues then converge as h^4. A constant profile
    gives :func:`geometric_stiffness`.

    >>> kg = geometric_stiffness_profile([-100.0, -100.0, -100.0], 0.5)
    >>> bool(np.allclose(kg, geometric_stiffness(-100.0, 0.5)))
    True
    """
    profile = np.asarray(profile, dtype=float)
    length = np.asarray(length, dtype=float)
    if profile.shape[-1:] != (3,):
        raise ValueError(
            f"profile must have a last axis of 3 (xi = 0, 1/2, 1), got {profile.shape}"
        )
    L = np.broadcast_to(length, profile.shape[:-1])
    scale = L[..., None, None] ** (_L_POWER - 1) / 420.0  # the entries' powers of L, and 1/L
    bend = np.einsum("...k,kij->...ij", profile, _PROFILE_BENDING) * scale
    k = _zeros(L.shape)
    if axial:
        mean = (profile[..., 0] + 4 * profile[..., 1] + profile[..., 2]) / 6.0  # Simpson: exact
        k[..., 0, 0] = k[..., 3, 3] = mean / L
        k[..., 0, 3] = k[..., 3, 0] = -mean / L
    k[..., BENDING[:, None], BENDING[None, :]] = bend
    return k


def shear_parameter(E, G, area, inertia, length, shear_coefficient=5.0 / 6.0):
    """Timoshenko's ``phi = 12 E I / (kappa G S L^2)``: the ratio of shear to bending
    flexibility of an element; it vanishes as the beam gets slender."""
    return 12.0 * E * inertia / (shear_coefficient * G * area * np.asarray(length) ** 2)


def rotation(beta):
    """Rotation T(beta) from global to local DOF of one element (Eq. 9, both nodes).

    ``T3 = [[cos b, sin b, 0], [-sin b, cos b, 0], [0, 0, 1]]`` on each node, so that
    ``q_local = T q_global`` and ``K_global = T^T K_local T``.

    >>> t = rotation(np.pi / 6)
    >>> bool(np.allclose(t @ t.T, np.eye(6)))
    True
    """
    beta = np.asarray(beta, dtype=float)
    c, s = np.cos(beta), np.sin(beta)
    return _from_entries((c, s, -s, 1.0), _ROTATION_PATTERN)


def to_global(local, beta, t=None):
    """Transform local element matrices to global axes: ``T^T A T`` (Eq. 9); ``t`` is
    ``rotation(beta)`` if already computed."""
    t = rotation(beta) if t is None else t
    g = np.swapaxes(t, -1, -2) @ local @ t
    return 0.5 * (g + np.swapaxes(g, -1, -2))  # exactly symmetric, despite round-off


#: Where each entry of :func:`consistent_mass` (1-based, 0: zero) and of
#: :func:`_frame_stiffness` sits in the 6x6 matrix, row by row: Eq. 3 and Eq. 2.
_MASS_PATTERN = np.array(
    [
        [1, 0, 0, 2, 0, 0],
        [0, 3, 4, 0, 5, 6],
        [0, 4, 7, 0, 8, 9],
        [2, 0, 0, 1, 0, 0],
        [0, 5, 8, 0, 3, 10],
        [0, 6, 9, 0, 10, 7],
    ]
)
_ROTATION_PATTERN = np.array(  # T(beta) of Eq. 9: entries c, s, -s, 1
    [
        [1, 2, 0, 0, 0, 0],
        [3, 1, 0, 0, 0, 0],
        [0, 0, 4, 0, 0, 0],
        [0, 0, 0, 1, 2, 0],
        [0, 0, 0, 3, 1, 0],
        [0, 0, 0, 0, 0, 4],
    ]
)
_STIFFNESS_PATTERN = np.array(
    [
        [1, 0, 0, 2, 0, 0],
        [0, 3, 4, 0, 5, 4],
        [0, 4, 6, 0, 7, 8],
        [2, 0, 0, 1, 0, 0],
        [0, 5, 7, 0, 3, 7],
        [0, 4, 8, 0, 7, 6],
    ]
)


def _from_entries(entries, pattern: np.ndarray) -> np.ndarray:
    """(..., 6, 6) matrices whose entry (i, j) is ``entries[pattern[i, j] - 1]`` (0 where
    ``pattern`` is 0): one gather instead of 36 assignments."""
    shape = np.broadcast_shapes(*(np.shape(e) for e in entries))
    values = np.zeros((*shape, len(entries) + 1))
    for i, entry in enumerate(entries, start=1):
        values[..., i] = entry
    return values[..., pattern]


def _zeros(shape):
    return np.zeros((*shape, 6, 6))


__all__ = [
    "consistent_mass",
    "geometric_stiffness",
    "geometric_stiffness_profile",
    "rotation",
    "shear_parameter",
    "stiffness",
    "timoshenko_mass",
    "timoshenko_stiffness",
    "to_global",
]
