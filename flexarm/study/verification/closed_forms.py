"""Closed-form solutions the FEM and the exact solver are checked against.

Each cites its source. Euler-Bernoulli beams of flexural rigidity ``E I`` and mass per length
``rho S``: ``omega_n = lambda_n^2 sqrt(E I / (rho S L^4))``; the simply supported Timoshenko
beam (shear and rotary inertia), with the flexarm frame it describes.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from flexarm._numerics import shear_modulus
from flexarm.model import Arm, Frame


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


def simply_supported_timoshenko(
    E: float,
    rho: float,
    area: float,
    inertia: float,
    length: float,
    n: int = 1,
    poisson: float = 0.33,
    shear_coefficient: float = 5.0 / 6.0,
) -> float:
    """Flexural frequency (rad/s) of mode ``n`` of a simply supported Timoshenko beam.

    With ``v = A sin(k x)``, ``psi = B cos(k x)``, ``k = n pi / L`` the equations of motion
    ``kappa G S (v'' - psi') = -rho S omega^2 v`` and ``E I psi'' + kappa G S (v' - psi) =
    -rho I omega^2 psi`` give (Timoshenko 1921; e.g. Han, Benaroya and Wei, J. Sound Vib. 225,
    1999, Eq. 52) the quadratic in omega^2

        (rho S w^2 - kGS k^2)(rho I w^2 - E I k^2 - kGS) - (kGS k)^2 = 0,   kGS = kappa G S,

    whose lower root is the flexural frequency (the upper one belongs to the second, shear,
    spectrum). ``G = E / (2 (1 + poisson))``; a huge ``shear_coefficient`` leaves Rayleigh's
    beam (rotary inertia only), and small ``inertia`` Euler-Bernoulli's ``(n pi / L)^2
    sqrt(E I / (rho S))``.

    >>> w = simply_supported_timoshenko(71e9, 2710.0, 0.0012, 9e-8, 1.0)
    >>> eb = np.pi**2 * np.sqrt(71e9 * 9e-8 / (2710.0 * 0.0012))
    >>> round(float(w / eb), 4)  # shear and rotary inertia: 0.15 % lower
    0.9985
    """
    G = shear_modulus(E, poisson)
    ks = shear_coefficient * G * area
    k = n * np.pi / length
    a = rho * area * rho * inertia
    b = -(rho * area * (E * inertia * k**2 + ks) + ks * k**2 * rho * inertia)
    c = ks * k**2 * E * inertia * k**2  # = kGS k^2 (E I k^2 + kGS) - (kGS k)^2
    return np.sqrt(2.0 * c / (-b + np.sqrt(b * b - 4.0 * a * c)))  # the smaller root, stably


def simply_supported_beam(
    arm: Arm,
    length: float,
    elements: int = 1,
    shear_coefficient: float | None = None,
    vertical: bool = False,
) -> Frame:
    """The beam of :func:`simply_supported_timoshenko`: one member of ``arm``'s section and
    material, ``length`` long, on a pin (both translations fixed) and a roller (the transverse
    translation fixed), both rotations free.

    ``shear_coefficient`` replaces the arm's kappa (1e9: Rayleigh's beam); ``vertical`` lays
    the member along Y instead of X, so that the element rotation T(beta) of Eq. 9 is used.

    >>> beam = simply_supported_beam(Arm(1.0, 71e9, 2710.0, 0.0012, 9e-8), 0.3, elements=4)
    >>> beam.nodes, beam.supports
    ([(0.0, 0.0), (0.3, 0.0)], {0: (True, True, False), 1: (False, True, False)})
    """
    kappa = arm.shear_coefficient if shear_coefficient is None else shear_coefficient
    f = Frame()
    a = f.add_node(0.0, 0.0)
    b = f.add_node(0.0, length) if vertical else f.add_node(length, 0.0)
    f.add_member(a, b, **{**arm.section(), "shear_coefficient": kappa}, elements=elements)
    f.support(a, True, True, False)
    if vertical:
        f.support(b, True, False, False)  # global u is the transverse direction here
    else:
        f.support(b, False, True, False)
    return f


__all__ = [
    "bending_omega",
    "cantilever_omega",
    "cantilever_roots",
    "clamped_clamped_roots",
    "roots",
    "simply_supported_beam",
    "simply_supported_timoshenko",
]
