"""What the benchmark measures flexarm against: OpenSeesPy, a plain ``scipy.linalg.eigh`` loop,
and the exact (dynamic stiffness) omega1 that every error is relative to."""

from __future__ import annotations

import numpy as np
import scipy.linalg as la

from flexarm.assembly import apply_boundary_conditions, global_matrices
from flexarm.mesh import Mesh, mesh_model
from flexarm.model import Manipulator
from flexarm.references import opensees
from flexarm.references.exact import exact_frequencies


def opensees_available() -> bool:
    """True if OpenSeesPy can be imported here (otherwise its columns are left out)."""
    return opensees.available()


def opensees_omega(mesh: Mesh, n_modes: int, solver: str = "-fullGenLapack") -> np.ndarray:
    """The lowest ``n_modes`` omega (rad/s) of ``mesh`` by OpenSeesPy's ``eigen solver``.

    A negative omega^2 gives NaN, as OpenSees users see it.
    """
    ops = opensees.import_opensees()
    ops.wipe()
    try:
        opensees.build_model(ops, mesh)
        w2 = np.asarray(ops.eigen(solver, int(n_modes)), dtype=float)
    finally:
        ops.wipe()
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.sort(w2))


def eigh_omega(robot: Manipulator, angles, n_modes: int = 3) -> np.ndarray:
    """One configuration the plain way: mesh, assemble, dense ``scipy.linalg.eigh(K, M)``."""
    mesh = mesh_model(robot.with_angles(tuple(angles)), 10)
    K_all, M_all = global_matrices(mesh)
    K, M = apply_boundary_conditions(K_all, M_all, mesh)
    w2 = la.eigh(K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[0, n_modes - 1])
    return np.sqrt(w2)


def exact_omega1(robot: Manipulator) -> float:
    """omega1 (rad/s) of the continuous robot (dynamic stiffness, Wittrick-Williams)."""
    return float(exact_frequencies(robot, 1)[0])


__all__ = [
    "eigh_omega",
    "exact_omega1",
    "opensees_available",
    "opensees_omega",
]
