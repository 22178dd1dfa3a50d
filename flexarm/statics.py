"""Static deflection of a manipulator under its own weight, and the end of the arm it moves."""

from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from . import spec
from .assembly import (
    apply_boundary_conditions,
    centrifugal_load,
    global_matrices,
    gravity_load,
    translational_mass_matrix,
)
from .diagnosis import free_motion_summary
from .eigen import SingularStiffnessError
from .mesh import Mesh, mesh_model, rigid_body_count
from .model import Manipulator
from .shapes import end_of_arm_flexible
from .spec import STANDARD_GRAVITY


def gravity_deflection(
    model,
    elements_per_arm=None,
    nodes=None,
    gravity: float = STANDARD_GRAVITY,
    element: str = "euler-bernoulli",
):
    """Solve ``K q = f`` for the structure's own weight (and payload), gravity along -Y, and
    a Frame's nodal loads.

    Returns ``(mesh, q)`` with q the full global DOF vector (zeros at supports). Needs a base
    that carries the weight (clamped): a pinned or free robot has no static equilibrium.

    >>> mesh, q = gravity_deflection(paper_manipulator(), nodes=9)
    >>> bool(q[-2] < 0)  # the tip sags
    True
    """
    gravity = spec.check("gravity", gravity)
    mesh = mesh_model(model, elements_per_arm, nodes)
    return mesh, static_deflection(mesh, gravity, 0.0, element)


def static_deflection(
    mesh: Mesh,
    gravity: float = STANDARD_GRAVITY,
    base_rate: float = 0.0,
    element: str = "euler-bernoulli",
) -> np.ndarray:
    """Solve ``K q = f`` on a mesh for its weight (``gravity`` along -Y), its static nodal
    loads (:meth:`~flexarm.structure.Frame.add_load`) and, if ``base_rate`` is not 0, the
    centrifugal load of a steady turn at that rate (rad/s) about the origin (the base of a
    Manipulator, :func:`~flexarm.assembly.centrifugal_load`).

    Returns q, the full global DOF vector (zeros at supports). The base must carry the load
    (clamped): a pinned or free robot has no static equilibrium.
    """
    K_full, M_full = global_matrices(mesh, element)
    if rigid_body_count(mesh):
        raise SingularStiffnessError(
            "a static deflection needs supports that stop rigid-body motion (use "
            f"base='clamped'): {free_motion_summary(mesh)}"
        )
    K, _ = apply_boundary_conditions(K_full, M_full, mesh)
    f = gravity_load(mesh, M_full, gravity)
    if base_rate:
        f = f + centrifugal_load(mesh, translational_mass_matrix(mesh), base_rate)
    if mesh.loaded:
        f = f + mesh.point_loads.ravel()
    q = np.zeros(mesh.n_dof)
    q[mesh.free_dofs] = spla.spsolve(K.tocsc(), f[mesh.free_dofs])
    return q


def end_of_arm_under_gravity(
    manipulator: Manipulator,
    theta1_deg,
    elements_per_arm=None,
    nodes=None,
    gravity: float = STANDARD_GRAVITY,
):
    """Rigid and flexible (statically sagging) end-of-arm positions as theta1 goes round.

    Returns two arrays of shape (n_angles, 2): the rigid positions (Eq. 7 with R = 0) and the
    flexible ones ``r + R`` with R the gravity deflection at each angle.
    """
    theta1 = np.atleast_1d(np.asarray(theta1_deg, dtype=float))
    rigid, flexible = [], []
    for t in theta1:
        robot = manipulator.with_angles((t, *manipulator.joint_angles_deg[1:]))
        mesh, q = gravity_deflection(robot, elements_per_arm, nodes, gravity)
        rigid.append(robot.joints[-1])
        flexible.append(end_of_arm_flexible(robot, mesh, q))
    return np.array(rigid), np.array(flexible)


__all__ = [
    "end_of_arm_under_gravity",
    "gravity_deflection",
    "static_deflection",
]
