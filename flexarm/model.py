"""The manipulator: a chain of flexible arms (:class:`Manipulator`, paper, Section II and
Table I) and the Table I robot.

For modal analysis the joints are held rigid at their angles, so the chain is a planar
:class:`~flexarm.structure.Frame` with kinks at the joints; the angle of arm *i* with the X
axis is ``beta_i = theta_1 + ... + theta_i`` (Eq. 10 with the elastic joint rotations ``psi``
of the undeformed state set to zero).
"""

from __future__ import annotations

import csv
import dataclasses
import io
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from . import _validate as check
from . import spec
from .sections import rectangle_of, rectangle_section
from .structure import NODE_DOFS, Arm, Frame, Member  # noqa: F401  (re-exported)

BASES = ("clamped", "pinned", "free", "spring")
#: Table I of the paper, shipped inside the package (read with importlib.resources).
TABLE1_CSV = "table1_properties.csv"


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
        "clamped" fixes u, v, theta at the base; "pinned" u, v (a revolute base); "free"
        nothing; "spring" fixes u, v and restrains theta by a rotational spring of
        ``base_stiffness``.
    tip_mass, tip_inertia : float
        Payload at the end of the last arm (kg, kg m^2).
    hub_inertia : float
        Rotary inertia of the hub at the base (kg m^2); it matters only when the base can turn.
    base_stiffness : float or None
        Rotational stiffness of the base (N m/rad): required with ``base="spring"`` (positive,
        finite), refused with any other base.
    joint_masses : sequence of (float, float)
        A point mass m (kg) and rotary inertia J (kg m^2) at each joint between arms (a motor
        at the elbow), from the base outwards: ``n_arms - 1`` pairs, or none (default). They
        enter M and the weight like the tip payload.
    tip_load : (float, float, float)
        A static dead load at the tip: ``fx``, ``fy`` (N) along X, Y and a ``moment`` (N m)
        about Z. Like :meth:`Frame.add_load` it is part of the model: :func:`~flexarm.modal`
        solves about the static state under it. Default (0, 0, 0): none.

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
    joint_masses: tuple[tuple[float, float], ...] = ()
    tip_load: tuple[float, float, float] = (0.0, 0.0, 0.0)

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
            spec.check("joint_angle", a, f"Manipulator.joint_angles_deg[{k}]")
            for k, a in enumerate(angles)
        )
        object.__setattr__(self, "arms", arms)
        object.__setattr__(self, "joint_angles_deg", angles)
        check.choice("Manipulator.base", self.base, BASES)
        object.__setattr__(self, "joint_masses", _joint_masses(self.joint_masses, len(arms)))
        object.__setattr__(self, "tip_load", _tip_load(self.tip_load))
        for name in ("tip_mass", "tip_inertia", "hub_inertia"):  # declared in flexarm.spec
            value = spec.check(name, getattr(self, name), f"Manipulator.{name}")
            object.__setattr__(self, name, value)
        if self.base == "spring":
            if self.base_stiffness is None:
                raise ValueError(
                    "Manipulator.base_stiffness is required with base='spring': give the "
                    "rotational stiffness of the base in N m/rad (a positive finite number)"
                )
            k = spec.check("base_stiffness", self.base_stiffness, "Manipulator.base_stiffness")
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
        """Mass of the arms plus the payload and the joint masses (kg)."""
        return (
            sum(a.mass for a in self.arms) + self.tip_mass + sum(m for m, _ in self.joint_masses)
        )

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
            most = self.n_arms * spec.MAX_ELEMENTS_PER_ARM + 1
            if n > most:
                raise ValueError(
                    f"nodes must be an integer in [{self.n_arms + 1}, {most}] "
                    f"({spec.MAX_ELEMENTS_PER_ARM} elements per arm at most), got {check.shown(n)}"
                )
            return (n - 1) // self.n_arms
        if elements_per_arm is None:
            return 10
        return int(spec.check("elements_per_arm", elements_per_arm))

    def to_frame(self, elements_per_arm: int = 10) -> Frame:
        """The manipulator as a :class:`Frame` with ``elements_per_arm`` elements per arm."""
        n = int(spec.check("elements_per_arm", elements_per_arm))
        frame = Frame()
        ids = [frame.add_node(x, y) for x, y in self.joints]
        for k, arm in enumerate(self.arms):  # validated Arms, joints apart: no second check
            frame.members.append(Member(ids[k], ids[k + 1], elements=n, **arm.section()))
        fixed = {"clamped": (True, True, True), "pinned": (True, True, False)}
        fixed["spring"] = fixed["pinned"]
        if self.base in fixed:
            frame.support(ids[0], *fixed[self.base])
        if self.base == "spring":
            assert self.base_stiffness is not None  # validated in __post_init__
            frame.add_spring(ids[0], "theta", self.base_stiffness)
        if self.hub_inertia:
            frame.add_mass(ids[0], 0.0, self.hub_inertia)
        for node, (m, j) in zip(ids[1:-1], self.joint_masses, strict=False):
            if m or j:
                frame.add_mass(node, m, j)
        if self.tip_mass or self.tip_inertia:
            frame.add_mass(ids[-1], self.tip_mass, self.tip_inertia)
        if any(self.tip_load):
            frame.add_load(ids[-1], *self.tip_load)
        return frame


def _joint_masses(value, n_arms: int) -> tuple[tuple[float, float], ...]:
    """``Manipulator.joint_masses`` checked: none, or ``n_arms - 1`` pairs (m, J) inside the
    declared ranges of ``joint_mass`` and ``joint_inertia`` (:data:`flexarm.spec.INPUTS`), as a
    tuple of float pairs (hashable: a Manipulator is a cache key)."""
    mass, inertia = (spec.INPUTS[n] for n in spec.VECTOR_INPUTS["joint_masses"])
    try:
        pairs = tuple(tuple(p) for p in value)
        ok = all(len(p) == 2 for p in pairs) and len(pairs) in (0, n_arms - 1)
        floats = tuple((check.as_float(m), check.as_float(j)) for m, j in pairs) if ok else ()
    except TypeError:
        ok, floats = False, ()
    if not ok or not all(
        m is not None and j is not None and mass.contains(m) and inertia.contains(j)
        for m, j in floats
    ):
        raise ValueError(
            f"Manipulator.joint_masses must be {n_arms - 1} pair(s) (m kg, J kg m^2) of finite "
            f"numbers >= 0, one per joint between arms (or none), got {check.shown(value)}"
        )
    return tuple((float(m), float(j)) for m, j in floats)  # type: ignore[arg-type]


def _tip_load(value) -> tuple[float, float, float]:
    """``Manipulator.tip_load`` checked: three finite numbers (fx N, fy N, moment N m) within
    their declared ranges (:data:`flexarm.spec.TIP_LOAD`), as a tuple of floats."""
    try:
        parts = () if isinstance(value, str | bytes) else tuple(value)
    except TypeError:
        parts = ()
    if len(parts) != 3:
        raise ValueError(
            "Manipulator.tip_load must be three numbers (fx N, fy N, moment N m), got "
            f"{check.shown(value)}"
        )
    return tuple(  # type: ignore[return-value]
        spec.check(name, x, f"Manipulator.tip_load[{k}] ({name.removeprefix('tip_load_')})")
        for k, (name, x) in enumerate(zip(spec.TIP_LOAD, parts, strict=True))
    )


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

    Its arms also carry the out-of-plane constants of the rectangle that S and I describe
    (0.04 m across the plane, 0.03 m in it: :func:`~flexarm.sections.rectangle_of`):
    ``inertia_out = 1.6e-7 m^4`` and Saint-Venant's J
    (:func:`~flexarm.sections.rectangle_section`).

    Keyword ``overrides`` replace Manipulator fields (``base``, ``joint_angles_deg``, ...).

    >>> paper_manipulator().total_mass
    6.504
    """
    t = read_table1()
    section = rectangle_section(*rectangle_of(t["S"], t["I"]))
    arm = Arm(
        t["L"], t["E"], t["rho"], t["S"], t["I"],
        inertia_out=section["inertia_out"], torsion_constant=section["torsion_constant"],
    )  # fmt: skip
    fields: dict[str, Any] = dict(arms=(arm, arm), joint_angles_deg=(t["theta1"], t["theta2"]))
    fields.update(overrides)
    return Manipulator(**fields)


__all__ = [
    "BASES",
    "Manipulator",
    "TABLE1_CSV",
    "paper_manipulator",
    "read_table1",
]
