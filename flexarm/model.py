"""The structural models: a general planar :class:`Frame` and the :class:`Manipulator` built on it.

A manipulator is a chain of flexible :class:`Arm` s (paper, Section II and Table I). For modal
analysis the joints are held rigid at their angles, so the chain is a planar frame with kinks at
the joints; the angle of arm *i* with the X axis is ``beta_i = theta_1 + ... + theta_i``
(Eq. 10 with the elastic joint rotations ``psi`` of the undeformed state set to zero).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from . import _validate as check

BASES = ("clamped", "pinned", "free", "spring")
#: The degrees of freedom of a node, in order, as :meth:`Frame.add_spring` names them.
NODE_DOFS = ("u", "v", "theta")
#: Table I of the paper, shipped inside the package (read with importlib.resources).
TABLE1_CSV = "table1_properties.csv"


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

    def __post_init__(self):
        for name, unit in (
            ("length", "m"),
            ("E", "Pa"),
            ("rho", "kg/m^3"),
            ("area", "m^2"),
            ("inertia", "m^4"),
            ("shear_coefficient", ""),
        ):
            object.__setattr__(
                self, name, check.positive(f"Arm.{name}", getattr(self, name), unit)
            )
        nu = check.finite("Arm.poisson", self.poisson)
        if not -1.0 < nu < 0.5:
            raise ValueError(f"Arm.poisson must lie in (-1, 0.5), got {check.shown(self.poisson)}")
        object.__setattr__(self, "poisson", nu)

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


class Frame:
    """A general planar frame: nodes, members, supports, grounded springs and point masses.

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
    ) -> int:
        """Add a member from node ``i`` to node ``j``; return its index."""
        self._check_node("Frame.add_member i", i)
        self._check_node("Frame.add_member j", j)
        if i == j:
            raise ValueError(f"Frame.add_member needs two different nodes, got i = j = {i}")
        (xi, yi), (xj, yj) = self.nodes[i], self.nodes[j]
        length = math.hypot(xj - xi, yj - yi)
        if length == 0.0:
            raise ValueError(f"Frame.add_member: nodes {i} and {j} coincide (zero length)")
        arm = Arm(length, E, rho, area, inertia, poisson, shear_coefficient)  # validates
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


@dataclass(frozen=True)
class Manipulator:
    """A planar manipulator: N flexible arms in a chain, joints held at fixed angles.

    Parameters
    ----------
    arms : sequence of Arm
        The arms from the base outwards.
    joint_angles_deg : sequence of float
        Relative joint angles theta_i in degrees; arm i points along
        ``beta_i = theta_1 + ... + theta_i`` (Eq. 10).
    base : {"clamped", "pinned", "free", "spring"}
        "clamped" fixes u, v, theta at the base; "pinned" is a free revolute base (u, v fixed);
        "free" fixes nothing (a floating robot); "spring" fixes u, v and restrains theta by a
        grounded rotational spring of ``base_stiffness`` (a servo's stiffness), between the
        pinned (k -> 0) and the clamped (k -> infinity) base.
    tip_mass, tip_inertia : float
        Payload at the end of the last arm (kg, kg m^2).
    hub_inertia : float
        Rotary inertia of the hub at the base (kg m^2); it matters only when the base can turn.
    base_stiffness : float or None
        Rotational stiffness of the base (N m/rad): required with ``base="spring"`` (positive,
        finite), refused with any other base.

    >>> robot = paper_manipulator()
    >>> [round(b, 1) for b in robot.beta_deg]
    [45.0, 30.0]
    """

    arms: tuple[Arm, ...]
    joint_angles_deg: tuple[float, ...]
    base: str = "clamped"
    tip_mass: float = 0.0
    tip_inertia: float = 0.0
    hub_inertia: float = 0.0
    base_stiffness: float | None = None

    def __post_init__(self):
        arms = tuple(self.arms) if not isinstance(self.arms, Arm) else (self.arms,)
        if not arms or not all(isinstance(a, Arm) for a in arms):
            raise ValueError(
                "Manipulator.arms must be a non-empty sequence of Arm, "
                f"got {check.shown(self.arms)}"
            )
        angles = np.atleast_1d(np.asarray(self.joint_angles_deg, dtype=object))
        if angles.ndim != 1 or len(angles) != len(arms):
            raise ValueError(
                f"Manipulator.joint_angles_deg must have one angle per arm ({len(arms)}), "
                f"got {check.shown(self.joint_angles_deg)}"
            )
        angles = tuple(
            check.angle(f"Manipulator.joint_angles_deg[{k}]", a) for k, a in enumerate(angles)
        )
        object.__setattr__(self, "arms", arms)
        object.__setattr__(self, "joint_angles_deg", angles)
        check.choice("Manipulator.base", self.base, BASES)
        for name, unit in (
            ("tip_mass", "kg"),
            ("tip_inertia", "kg m^2"),
            ("hub_inertia", "kg m^2"),
        ):
            value = check.non_negative(f"Manipulator.{name}", getattr(self, name), unit)
            object.__setattr__(self, name, value)
        if self.base == "spring":
            if self.base_stiffness is None:
                raise ValueError(
                    "Manipulator.base_stiffness is required with base='spring': give the "
                    "rotational stiffness of the base in N m/rad (a positive finite number)"
                )
            k = check.positive("Manipulator.base_stiffness", self.base_stiffness, "N m/rad")
            object.__setattr__(self, "base_stiffness", k)
        elif self.base_stiffness is not None:
            raise ValueError(
                f"Manipulator.base_stiffness applies to base='spring' only, got "
                f"{check.shown(self.base_stiffness)} with base={self.base!r}"
            )

    @property
    def n_arms(self) -> int:
        return len(self.arms)

    @property
    def beta(self) -> np.ndarray:
        """Absolute angle of each arm with the X axis, in radians (Eq. 10)."""
        return np.cumsum(np.radians(self.joint_angles_deg))

    @property
    def beta_deg(self) -> list[float]:
        return [float(b) for b in np.degrees(self.beta)]

    @property
    def joints(self) -> np.ndarray:
        """Rigid positions of the base, the joints and the tip, shape (n_arms + 1, 2) (Eq. 7)."""
        lengths = np.array([a.length for a in self.arms])
        steps = lengths[:, None] * np.column_stack([np.cos(self.beta), np.sin(self.beta)])
        return np.vstack([[0.0, 0.0], np.cumsum(steps, axis=0)])

    @property
    def total_mass(self) -> float:
        """Mass of the arms plus the payload (kg)."""
        return sum(a.mass for a in self.arms) + self.tip_mass

    def with_angles(self, joint_angles_deg) -> Manipulator:
        """The same robot at other joint angles."""
        return dataclasses.replace(self, joint_angles_deg=joint_angles_deg)

    def elements_per_arm(
        self, elements_per_arm: int | None = None, nodes: int | None = None
    ) -> int:
        """Resolve the mesh size from ``elements_per_arm`` or ``nodes`` (default 10 per arm).

        The paper's "9 nodes" and "21 nodes" models are 4 and 10 elements per arm.

        >>> paper_manipulator().elements_per_arm(nodes=9)
        4
        """
        if elements_per_arm is not None and nodes is not None:
            raise ValueError("give either nodes or elements_per_arm, not both")
        if nodes is not None:
            n = check.positive_int("nodes", nodes)
            if n < self.n_arms + 1 or (n - 1) % self.n_arms:
                raise ValueError(
                    f"nodes must be of the form {self.n_arms}*n + 1 with n >= 1 "
                    f"(e.g. {self.n_arms * 4 + 1} or {self.n_arms * 10 + 1}) for "
                    f"{self.n_arms} arm(s), got {check.shown(nodes)}"
                )
            return (n - 1) // self.n_arms
        if elements_per_arm is None:
            return 10
        return check.positive_int("elements_per_arm", elements_per_arm)

    def to_frame(self, elements_per_arm: int = 10) -> Frame:
        """The manipulator as a :class:`Frame` with ``elements_per_arm`` elements per arm."""
        n = check.positive_int("elements_per_arm", elements_per_arm)
        frame = Frame()
        ids = [frame.add_node(x, y) for x, y in self.joints]
        for k, arm in enumerate(self.arms):
            frame.add_member(ids[k], ids[k + 1], elements=n, **arm.section())
        fixed = {"clamped": (True, True, True), "pinned": (True, True, False)}
        fixed["spring"] = fixed["pinned"]
        if self.base in fixed:
            frame.support(ids[0], *fixed[self.base])
        if self.base == "spring":
            assert self.base_stiffness is not None  # validated in __post_init__
            frame.add_spring(ids[0], "theta", self.base_stiffness)
        if self.hub_inertia:
            frame.add_mass(ids[0], 0.0, self.hub_inertia)
        if self.tip_mass or self.tip_inertia:
            frame.add_mass(ids[-1], self.tip_mass, self.tip_inertia)
        return frame


def read_table1(path: Path | str | None = None) -> dict[str, float]:
    """Read Table I (symbol -> value in SI units, angles in degrees): the copy shipped with
    flexarm (``flexarm/data/table1_properties.csv``), or the CSV file at ``path``.

    >>> read_table1()["E"]
    71000000000.0
    """
    if path is None:
        text = resources.files("flexarm.data").joinpath(TABLE1_CSV).read_text(encoding="utf-8")
    else:
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"Table I file not found: {path}")
        text = path.read_text(encoding="utf-8")
    rows = list(csv.DictReader(io.StringIO(text)))
    try:
        return {row["symbol"]: float(row["value"]) for row in rows}
    except (KeyError, ValueError) as exc:
        raise ValueError(f"{path}: expected columns symbol,value with numbers ({exc})") from None


def paper_manipulator(**overrides) -> Manipulator:
    """The two-arm robot of Table I: E = 71 GPa, rho = 2710 kg/m^3, S = 0.0012 m^2, L = 1 m,
    I = 9e-8 m^4, theta1 = 45 deg, theta2 = -15 deg, clamped base.

    Keyword ``overrides`` replace Manipulator fields (``base``, ``joint_angles_deg``, ...).

    >>> paper_manipulator().total_mass
    6.504
    """
    t = read_table1()
    arm = Arm(t["L"], t["E"], t["rho"], t["S"], t["I"])
    fields: dict[str, Any] = dict(arms=(arm, arm), joint_angles_deg=(t["theta1"], t["theta2"]))
    fields.update(overrides)
    return Manipulator(**fields)
