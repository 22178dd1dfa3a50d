"""The structural pieces: a flexible :class:`Arm` (a straight uniform beam) and the general
planar :class:`Frame` of members, supports, springs, point masses and static nodal loads that
every model is meshed from (:class:`~flexarm.model.Manipulator` builds one).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from . import _validate as check
from . import spec

#: The degrees of freedom of a node, in order, as :meth:`Frame.add_spring` names them.
NODE_DOFS = ("u", "v", "theta")
#: The optional section constants of out-of-plane bending and torsion (m^4).
OUT_OF_PLANE_SECTION = ("inertia_out", "torsion_constant")


@dataclass(frozen=True)
class Arm:
    """One flexible arm: a straight uniform beam.

    Parameters
    ----------
    length : float
        Arm length L (m).
    E : float
        Young's modulus (Pa).
    rho : float
        Density (kg/m^3).
    area : float
        Cross-section area S (m^2).
    inertia : float
        Second moment of area I about the bending axis (m^4).
    poisson : float
        Poisson's ratio, used only by the Timoshenko element (shear modulus ``E / (2 (1 + nu))``).
    shear_coefficient : float
        Timoshenko shear coefficient kappa (5/6 for a rectangle).
    inertia_out, torsion_constant : float, optional
        Second moment of area about the arm's in-plane normal (bending out of the plane) and
        St-Venant torsion constant J (m^4), for ``modal(..., plane="out")``; the polar moment
        of the torsional inertia is ``inertia + inertia_out``. :mod:`flexarm.sections`
        derives them from a rectangle or a tube. None (default): no out-of-plane model.

    >>> Arm(1.0, 71e9, 2710.0, 0.0012, 9e-8).mass
    3.252
    """

    length: float
    E: float
    rho: float
    area: float
    inertia: float
    poisson: float = 0.33
    shear_coefficient: float = 5.0 / 6.0
    inertia_out: float | None = None
    torsion_constant: float | None = None

    def __post_init__(self):
        for field in dataclasses.fields(self):  # each a declared input (flexarm.spec)
            value = getattr(self, field.name)
            if value is None and field.name in OUT_OF_PLANE_SECTION:
                continue  # optional: needed by plane="out" only
            value = spec.check(field.name, value, f"Arm.{field.name}")
            object.__setattr__(self, field.name, value)

    @property
    def mass(self) -> float:
        """Mass of the arm, rho S L (kg)."""
        return self.rho * self.area * self.length

    def section(self) -> dict:
        """Section and material keywords for :meth:`Frame.add_member`."""
        return dict(
            E=self.E,
            rho=self.rho,
            area=self.area,
            inertia=self.inertia,
            poisson=self.poisson,
            shear_coefficient=self.shear_coefficient,
            inertia_out=self.inertia_out,
            torsion_constant=self.torsion_constant,
        )


@dataclass(frozen=True)
class Member:
    """A straight uniform member of a :class:`Frame` between two of its nodes."""

    start: int
    end: int
    E: float
    rho: float
    area: float
    inertia: float
    elements: int = 1
    poisson: float = 0.33
    shear_coefficient: float = 5.0 / 6.0
    inertia_out: float | None = None
    torsion_constant: float | None = None


class Frame:
    """A general planar frame: nodes, members, supports, grounded springs, point masses and
    static nodal loads.

    Every node has three degrees of freedom in global X-Y: u, v and theta. Members are
    divided into ``elements`` equal beam elements when the frame is meshed.

    >>> f = Frame()
    >>> a, b = f.add_node(0.0, 0.0), f.add_node(2.0, 0.0)
    >>> f.add_member(a, b, E=71e9, rho=2710.0, area=0.0012, inertia=9e-8, elements=4)
    0
    >>> f.support(a)
    >>> f.n_nodes, len(f.members)
    (2, 1)
    """

    def __init__(self) -> None:
        self.nodes: list[tuple[float, float]] = []
        self.members: list[Member] = []
        self.supports: dict[int, tuple[bool, bool, bool]] = {}
        self.masses: dict[int, tuple[float, float]] = {}
        self.springs: dict[int, tuple[float, float, float]] = {}
        self.loads: dict[int, tuple[float, float, float]] = {}

    @property
    def n_nodes(self) -> int:
        return len(self.nodes)

    def add_node(self, x: float, y: float) -> int:
        """Add a node at (x, y) in metres and return its index."""
        self.nodes.append((check.finite("Frame.add_node x", x, "m"), check.finite("y", y, "m")))
        return len(self.nodes) - 1

    def add_member(
        self,
        i: int,
        j: int,
        *,
        E: float,
        rho: float,
        area: float,
        inertia: float,
        elements: int = 1,
        poisson: float = 0.33,
        shear_coefficient: float = 5.0 / 6.0,
        inertia_out: float | None = None,
        torsion_constant: float | None = None,
    ) -> int:
        """Add a member from node ``i`` to node ``j``; return its index (the keywords are
        those of :class:`Arm`)."""
        self._check_node("Frame.add_member i", i)
        self._check_node("Frame.add_member j", j)
        if i == j:
            raise ValueError(f"Frame.add_member needs two different nodes, got i = j = {i}")
        (xi, yi), (xj, yj) = self.nodes[i], self.nodes[j]
        length = math.hypot(xj - xi, yj - yi)
        if length == 0.0:
            raise ValueError(f"Frame.add_member: nodes {i} and {j} coincide (zero length)")
        arm = Arm(  # validates
            length, E, rho, area, inertia, poisson, shear_coefficient, inertia_out,
            torsion_constant,
        )  # fmt: skip
        elements = check.positive_int("Frame.add_member elements", elements)
        self.members.append(Member(i, j, elements=elements, **arm.section()))
        return len(self.members) - 1

    def support(self, node: int, u: bool = True, v: bool = True, theta: bool = True) -> None:
        """Fix the chosen degrees of freedom of ``node`` (all three by default: clamped)."""
        self._check_node("Frame.support node", node)
        self.supports[node] = (bool(u), bool(v), bool(theta))

    def add_mass(self, node: int, mass: float, inertia: float = 0.0) -> None:
        """Add a point mass (kg) with rotary inertia (kg m^2) at ``node``."""
        self._check_node("Frame.add_mass node", node)
        m = check.non_negative("Frame.add_mass mass", mass, "kg")
        j = check.non_negative("Frame.add_mass inertia", inertia, "kg m^2")
        m0, j0 = self.masses.get(node, (0.0, 0.0))
        self.masses[node] = (m0 + m, j0 + j)

    def add_load(self, node: int, fx: float = 0.0, fy: float = 0.0, moment: float = 0.0) -> None:
        """Apply a static load at ``node``: forces ``fx``, ``fy`` (N) along global X, Y and a
        ``moment`` (N m) about Z; loads on the same node add up.

        The loads are part of the model: :func:`~flexarm.modal` always solves a loaded frame
        about its static state under them (plus its weight with ``gravity``, plus the
        centrifugal load with ``base_rate``), i.e. with ``K + K_G(N)``, N the axial forces of
        that static state; ``gravity=0`` gives the prestress of the loads alone. A load adds
        no mass and no distributed load, and it keeps its direction (a dead load).

        >>> f = Frame(); a = f.add_node(0.0, 0.0); f.add_load(a, fy=-10.0); f.loads
        {0: (0.0, -10.0, 0.0)}
        """
        self._check_node("Frame.add_load node", node)
        new = (
            check.finite("Frame.add_load fx", fx, "N"),
            check.finite("Frame.add_load fy", fy, "N"),
            check.finite("Frame.add_load moment", moment, "N m"),
        )
        old = self.loads.get(node, (0.0, 0.0, 0.0))
        self.loads[node] = (old[0] + new[0], old[1] + new[1], old[2] + new[2])

    def add_spring(self, node: int, dof: str, stiffness: float) -> None:
        """Restrain DOF ``dof`` ("u", "v" or "theta") of ``node`` by a grounded linear spring of
        ``stiffness`` (N/m for u and v, N m/rad for theta); it adds ``stiffness`` to the
        diagonal of K (Eq. 4). Springs on the same DOF add up.

        >>> f = Frame(); a = f.add_node(0.0, 0.0); f.add_spring(a, "theta", 500.0)
        >>> f.springs
        {0: (0.0, 0.0, 500.0)}
        """
        self._check_node("Frame.add_spring node", node)
        check.choice("Frame.add_spring dof", dof, NODE_DOFS)
        unit = "N m/rad" if dof == "theta" else "N/m"
        k = check.positive("Frame.add_spring stiffness", stiffness, unit)
        ks = list(self.springs.get(node, (0.0, 0.0, 0.0)))
        ks[NODE_DOFS.index(dof)] += k
        self.springs[node] = (ks[0], ks[1], ks[2])

    def _check_node(self, name, node):
        if isinstance(node, bool) or not isinstance(node, int | np.integer):
            raise ValueError(f"{name} must be a node index (int), got {check.shown(node)}")
        if not 0 <= node < len(self.nodes):
            raise ValueError(
                f"{name} must be a node index in [0, {len(self.nodes) - 1}], "
                f"got {check.shown(node)}"
            )


__all__ = [
    "Arm",
    "Frame",
    "Member",
    "NODE_DOFS",
    "OUT_OF_PLANE_SECTION",
]
