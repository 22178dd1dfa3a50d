"""Cross-sections: the section constants of a rectangle or a circular tube, for both planes.

A planar frame bends in its plane about the out-of-plane axis Z (second moment ``inertia``,
the paper's I) and, out of its plane, about the member's in-plane normal (``inertia_out``);
it twists about its own axis (St-Venant torsion constant ``torsion_constant`` J). The
rectangle's ``height`` lies in the plane of the frame and its ``width`` across it, so
``inertia = width height^3 / 12`` and ``inertia_out = height width^3 / 12``: Table I's
S = 0.0012 m^2 and I = 9e-8 m^4 are the 0.04 m wide, 0.03 m high rectangle.

>>> s = rectangle_section(width=0.04, height=0.03)
>>> [float(f"{s[k]:.12g}") for k in ("area", "inertia", "inertia_out", "torsion_constant")]
[0.0012, 9e-08, 1.6e-07, 1.94893859082e-07]
"""

from __future__ import annotations

import math

from . import _validate as check

#: Odd terms of Saint-Venant's series summed for a rectangle's J: the n-th term is below
#: ``n^-5``, so 50 terms leave less than 1e-10 of it.
SAINT_VENANT_TERMS = 50


def saint_venant_torsion_constant(a: float, b: float, terms: int = SAINT_VENANT_TERMS) -> float:
    """St-Venant torsion constant J (m^4) of a solid ``a`` x ``b`` rectangle (any order).

    With ``a >= b`` (Timoshenko and Goodier, *Theory of Elasticity*, 3rd ed., 1970, Section
    109, torsion of rectangular bars)::

        J = a b^3 / 3 [1 - (192 / pi^5) (b / a) sum_{n = 1, 3, 5, ...} tanh(n pi a / 2b) / n^5]

    For a square, ``J = 0.1406 a^4`` (their table: k1 = 0.141 at a/b = 1).

    >>> round(saint_venant_torsion_constant(1.0, 1.0), 4)
    0.1406
    """
    a = check.positive("width", a, "m")
    b = check.positive("height", b, "m")
    a, b = max(a, b), min(a, b)
    series = sum(math.tanh(n * math.pi * a / (2 * b)) / n**5 for n in range(1, 2 * terms, 2))
    return a * b**3 / 3.0 * (1.0 - 192.0 / math.pi**5 * (b / a) * series)


def rectangle_section(width: float, height: float) -> dict[str, float]:
    """Section constants of a solid rectangle, ``height`` in the frame's plane and
    ``width`` across it: area, in-plane and out-of-plane second moments and J (Saint-Venant's
    series, :func:`saint_venant_torsion_constant`); keywords of :class:`~flexarm.Arm`."""
    b = check.positive("width", width, "m")
    h = check.positive("height", height, "m")
    return dict(
        area=b * h,
        inertia=b * h**3 / 12.0,
        inertia_out=h * b**3 / 12.0,
        torsion_constant=saint_venant_torsion_constant(b, h),
    )


def tube_section(outer_diameter: float, wall: float) -> dict[str, float]:
    """Section constants of a circular tube of ``outer_diameter`` and ``wall`` thickness (m):
    ``I = pi (D^4 - d^4) / 64`` about both axes and ``J = 2 I`` (a circular section does not
    warp: its polar moment is its torsion constant; Timoshenko and Goodier, Section 104).

    >>> s = tube_section(0.05, 0.025)  # a solid bar of 5 cm
    >>> round(s["torsion_constant"] / (3.141592653589793 * 0.05**4 / 32), 12)
    1.0
    """
    D = check.positive("outer_diameter", outer_diameter, "m")
    t = check.positive("wall", wall, "m")
    if t > D / 2:
        raise ValueError(f"wall must be at most outer_diameter / 2 = {D / 2:g} m, got {t:g}")
    d = D - 2 * t
    inertia = math.pi * (D**4 - d**4) / 64.0
    return dict(
        area=math.pi * (D**2 - d**2) / 4.0,
        inertia=inertia,
        inertia_out=inertia,
        torsion_constant=2.0 * inertia,
    )


def rectangle_of(area: float, inertia: float) -> tuple[float, float]:
    """The (width, height) of the rectangle with this area S and in-plane inertia I:
    ``height = sqrt(12 I / S)``, ``width = S / height`` (Table I: 0.04 m x 0.03 m).

    >>> [round(x, 12) for x in rectangle_of(0.0012, 9e-8)]
    [0.04, 0.03]
    """
    h = math.sqrt(12.0 * inertia / area)
    return area / h, h


__all__ = [
    "SAINT_VENANT_TERMS",
    "rectangle_of",
    "rectangle_section",
    "saint_venant_torsion_constant",
    "tube_section",
]
