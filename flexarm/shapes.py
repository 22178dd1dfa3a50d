"""Deformed shapes between the nodes and the position of the end of the arm.

Inside each element the displacement is interpolated with the element's own shape functions
(linear axial, Hermite cubic bending), so a mode shape is drawn as the smooth curve the finite
element represents, not as straight lines between nodes. The end-of-arm position follows
Eq. 7-8: ``r_o = r + T^T R`` with the rigid position r and the elastic displacement R.
"""

from __future__ import annotations

import numpy as np

from .elements import rotation
from .mesh import Mesh


def hermite(xi):
    """Hermite cubics ``(H1, H2, H3, H4)`` on ``xi`` in [0, 1]; H2, H4 multiply ``L theta``.

    >>> [float(h) for h in hermite(0.5)]
    [0.5, 0.125, 0.5, -0.125]
    """
    xi = np.asarray(xi, dtype=float)
    return np.stack(
        [1 - 3 * xi**2 + 2 * xi**3, xi - 2 * xi**2 + xi**3, 3 * xi**2 - 2 * xi**3, xi**3 - xi**2]
    )


def element_displacements(mesh: Mesh, q: np.ndarray, points: int = 11):
    """Interpolated global (dx, dy) inside every element, shape (n_elements, points, 2).

    ``q`` is a full global DOF vector (3 per node).
    """
    xi = np.linspace(0.0, 1.0, points)
    T = rotation(mesh.beta)  # (n_el, 6, 6), global -> local
    d = np.einsum("eij,ej->ei", T, q[mesh.element_dofs])  # local (u1 v1 t1 u2 v2 t2)
    L = mesh.length[:, None]
    u = (1 - xi) * d[:, [0]] + xi * d[:, [3]]
    H = hermite(xi)
    v = H[0] * d[:, [1]] + H[1] * L * d[:, [2]] + H[2] * d[:, [4]] + H[3] * L * d[:, [5]]
    c, s = np.cos(mesh.beta)[:, None], np.sin(mesh.beta)[:, None]
    return np.stack([c * u - s * v, s * u + c * v], axis=-1)


def element_points(mesh: Mesh, points: int = 11) -> np.ndarray:
    """Undeformed positions of ``points`` stations along each element, (n_el, points, 2)."""
    xi = np.linspace(0.0, 1.0, points)[None, :, None]
    start, end = mesh.coords[mesh.connectivity[:, 0]], mesh.coords[mesh.connectivity[:, 1]]
    return start[:, None, :] * (1 - xi) + end[:, None, :] * xi


def deformed_shape(mesh: Mesh, q: np.ndarray, scale: float = 1.0, points: int = 11):
    """Deformed centre line of every element: undeformed stations + ``scale`` * displacement."""
    return element_points(mesh, points) + scale * element_displacements(mesh, q, points)


def mode_scale(mesh: Mesh, q: np.ndarray, fraction: float = 0.15) -> float:
    """The plot scale that makes the largest nodal displacement of ``q`` a ``fraction`` of the
    structure's size (a mode's amplitude is arbitrary, so its plot needs a stated scale)."""
    disp = np.hypot(q[0::3], q[1::3]).max()
    size = np.ptp(mesh.coords, axis=0).max()
    return fraction * size / disp if disp > 0 else 1.0


def tip_node(mesh: Mesh) -> int:
    """The mesh node at the end of the last arm (the last node of the last element)."""
    return int(mesh.connectivity[-1, 1])


def _end_of_arm_rigid(manipulator) -> np.ndarray:
    """Rigid position of the end of the last arm (Eq. 7 with R = 0), shape (2,)."""
    return manipulator.joints[-1]


def end_of_arm_flexible(manipulator, mesh: Mesh, q: np.ndarray) -> np.ndarray:
    """End-of-arm position ``r + T^T R`` (Eq. 7-8) for a global displacement vector ``q``."""
    k = tip_node(mesh)
    return _end_of_arm_rigid(manipulator) + q[3 * k : 3 * k + 2]


def tip_displacement(mesh: Mesh, q: np.ndarray) -> np.ndarray:
    """Global (u, v) of the end of the last arm in the displacement vector ``q``."""
    k = tip_node(mesh)
    return q[3 * k : 3 * k + 2]


def aligned_sign(reference_tip: np.ndarray, mesh: Mesh, q: np.ndarray) -> np.ndarray:
    """``q`` or ``-q``, whichever moves the tip in the direction of ``reference_tip``: a mode's
    sign is arbitrary, so shapes from two meshes are compared after aligning it."""
    return q if np.dot(tip_displacement(mesh, q), reference_tip) >= 0 else -q


__all__ = [
    "aligned_sign",
    "deformed_shape",
    "element_displacements",
    "element_points",
    "end_of_arm_flexible",
    "hermite",
    "mode_scale",
    "tip_displacement",
    "tip_node",
]
