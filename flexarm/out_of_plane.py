"""The out-of-plane problem of a planar frame: the same mesh seen with other DOF.

Out of its plane a planar frame decouples (linear theory, no prestress): node k carries
``(theta_X, theta_Y, w)`` at the DOF ``3k .. 3k + 2``, so assembly, solvers and
:func:`~flexarm.results.finalize` solve it unchanged; :class:`OutOfPlaneMesh` is the mesh with
its elements :class:`~flexarm.element_types.Grillage`. Supports are hinges about Z: u and v
held hold w, theta_X, theta_Y; one held translation holds w; theta alone nothing. Point
masses act on w only; grounded springs have no out-of-plane part.

>>> from flexarm import paper_manipulator
>>> from flexarm.mesh import mesh_model
>>> view = out_of_plane_mesh(mesh_model(paper_manipulator(), nodes=9))
>>> view.plane, view.dof_names, int(view.fixed.sum())
('out', ('theta_x', 'theta_y', 'w'), 3)
"""

from __future__ import annotations

import dataclasses
import weakref
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ._numerics import shear_modulus
from .dense import topology
from .element_types import Grillage
from .grillage import torsion_stiffness
from .mesh import Mesh
from .results import ModalResult
from .structure import OUT_OF_PLANE_SECTION

#: The element of every out-of-plane solve.
OUT_OF_PLANE_ELEMENT = Grillage.name


@dataclass(frozen=True, eq=False)
class OutOfPlaneMesh(Mesh):
    """A mesh's out-of-plane view: DOF ``(theta_X, theta_Y, w)`` per node."""

    plane: ClassVar[str] = "out"
    dof_names: ClassVar[tuple[str, ...]] = ("theta_x", "theta_y", "w")

    def nodal_masses(self) -> np.ndarray:
        """(n_nodes, 3): a point mass m on w; none on the rotations about X and Y."""
        m = self.point_masses[:, 0]
        return np.column_stack([0.0 * m, 0.0 * m, m])

    def rigid_fields(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """(n, 3 DOF, 3 motions): the rotations about X and Y (through the centroid) and the
        translation along Z: ``w = y - y0``, ``w = -(x - x0)`` and ``w = 1``."""
        fields = np.zeros((len(x), 3, 3))
        fields[:, 0, 0] = fields[:, 1, 1] = fields[:, 2, 2] = 1.0
        fields[:, 2, 0], fields[:, 2, 1] = y - y.mean(), -(x - x.mean())
        return fields

    def near_node_transfer(self) -> np.ndarray:
        """(n_elements, 3, 3): the near node's rigid motion at the far node, in local axes,
        ``(phi1, psi1, w1 - L psi1)`` (``w' = -psi``)."""
        A = np.broadcast_to(np.eye(3), (self.n_elements, 3, 3)).copy()
        A[:, 2, 1] = -self.length
        return A


_VIEWS: weakref.WeakKeyDictionary[Mesh, OutOfPlaneMesh] = weakref.WeakKeyDictionary()


def out_of_plane_mesh(mesh: Mesh) -> OutOfPlaneMesh:
    """The out-of-plane view of ``mesh`` (cached per mesh); one ValueError line if a member
    lacks ``inertia_out`` or ``torsion_constant``."""
    if isinstance(mesh, OutOfPlaneMesh):
        return mesh
    found = _VIEWS.get(mesh)
    if found is None:
        found = _VIEWS[mesh] = _view(mesh)
    return found


def _view(mesh: Mesh) -> OutOfPlaneMesh:
    for name in OUT_OF_PLANE_SECTION:
        values = getattr(mesh, name)
        missing = np.flatnonzero(~np.isfinite(values)) if values is not None else [0]
        if len(missing):
            member = int(mesh.member[missing[0]]) if values is not None else 0
            raise ValueError(
                f"plane='out' needs Arm.{name} (m^4) of every arm or member, got None for "
                f"member {member}: give it (flexarm.sections derives it from a rectangle or "
                "a tube)"
            )
    f = mesh.fixed.reshape(-1, 3)
    both, one = f[:, 0] & f[:, 1], f[:, 0] | f[:, 1]
    fixed = np.column_stack([both, both, one]).ravel()
    fields = {field.name: getattr(mesh, field.name) for field in dataclasses.fields(Mesh)}
    fields.update(
        fixed=fixed,
        point_springs=np.zeros_like(mesh.point_springs),
        point_loads=np.zeros_like(mesh.point_loads),
    )
    return OutOfPlaneMesh(**fields)


def torsion_share(mesh: Mesh, modes: np.ndarray) -> np.ndarray:
    """Share of each out-of-plane mode's strain energy in torsion (0: pure bending, 1: pure
    twist); NaN for a rigid mode (no strain energy)."""
    top = topology(mesh)
    k = top.element_matrices(mesh, OUT_OF_PLANE_ELEMENT)[2]
    kt = torsion_stiffness(shear_modulus(mesh.E, mesh.poisson), mesh.torsion_constant, mesh.length)
    d = top.rotation @ modes[top.element_dofs]  # (n_el, 6, n_modes) local displacements
    total = np.einsum("eim,eim->m", d, k @ d)
    twist = np.einsum("eim,eim->m", d, kt @ d)
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.where(total > 0, twist / total, np.nan)
    return np.clip(share, 0.0, 1.0)


@dataclass(frozen=True, eq=False)
class OutOfPlaneResult(ModalResult):
    """A :class:`~flexarm.results.ModalResult` of the out-of-plane problem: ``nodal(k)`` gives
    (theta_X, theta_Y, w) per node; every mode's ``plane`` is "out"."""

    @classmethod
    def of(cls, result: ModalResult) -> OutOfPlaneResult:
        """The same result, as an OutOfPlaneResult."""
        values = {f.name: getattr(result, f.name) for f in dataclasses.fields(ModalResult)}
        return cls(**values)

    @property
    def plane(self) -> np.ndarray:
        return np.full(self.n_modes, "out")

    @property
    def torsion_share(self) -> np.ndarray:
        """Share of each mode's strain energy in torsion (:func:`torsion_share`)."""
        if self.modes is None:
            raise ValueError(f"method {self.method!r} gives no mode shapes: no torsion share")
        share = torsion_share(self.mesh, self.modes)
        share[: self.n_rigid] = np.nan
        return share


__all__ = [
    "OUT_OF_PLANE_ELEMENT",
    "OutOfPlaneMesh",
    "OutOfPlaneResult",
    "out_of_plane_mesh",
    "torsion_share",
]
