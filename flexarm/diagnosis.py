"""Why a solve lost its digits, and what to do: the causes detected from the mesh and the
remedies of each accuracy check (:attr:`flexarm.results.AccuracyCheck.advice`, given a
:class:`~flexarm.results.ModalResult`, which this module, below it, does not import).

:func:`flexarm.results.finalize`'s :class:`~flexarm.results.AccuracyWarning` and the
refusal of a K singular to working precision (:func:`flexarm.modal`) name the cause they find
here before suggesting a remedy: a grounded spring so soft beside the structure's bending
stiffness that its slow mode is lost to round-off (:func:`_soft_spring`) is not cured by the
mesh advice that fits round-off on a very fine mesh.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .mesh import Mesh, pieces, rigid_body_modes

#: A grounded spring below this fraction of the structure's bending stiffness scale
#: (:func:`_bending_scales`) is near zero: the lowest omega^2 it sets is that fraction (or less)
#: of the elastic ones' scale, where round-off in K leaves it few digits (at 21 nodes the
#: Table I robot's check fails below ~5e-5, and finer meshes fail sooner).
SOFT_SPRING_RATIO = 1e-3
#: Advice names the dense 'cholesky' method only up to this many free DOF (time and memory).
DENSE_ADVICE_DOF = 4000
#: The names and units of a grounded spring's three DOF.
SPRING_DOF = (("u", "N/m"), ("v", "N/m"), ("theta", "N m/rad"))


def _bending_scales(mesh: Mesh) -> np.ndarray:
    """The bending stiffness scales of the structure against a grounded spring on (u, v,
    theta): ``E I / L^3`` (N/m) twice and ``E I / L`` (N m/rad), with E I the stiffest
    element's and L the total length of the elements (the robot's length, for a chain).

    >>> from flexarm.mesh import mesh_model
    >>> _bending_scales(mesh_model(paper_manipulator(), nodes=9)).round(1).tolist()
    [798.8, 798.8, 3195.0]
    """
    EI = float(np.max(mesh.E * mesh.inertia))
    L = float(mesh.length.sum())
    return np.array([EI / L**3, EI / L**3, EI / L])


def _soft_spring(mesh: Mesh) -> str:
    """A phrase naming the softest grounded spring if it is below :data:`SOFT_SPRING_RATIO`
    of its bending scale (:func:`_bending_scales`), else ``""``.

    >>> from flexarm.mesh import mesh_model
    >>> robot = paper_manipulator(base="spring", base_stiffness=1e-6)
    >>> _soft_spring(mesh_model(robot, nodes=9))  # doctest: +NORMALIZE_WHITESPACE
    'the spring on theta of node 0 (1e-06 N m/rad) is 3.1e-10 of E I / L'
    >>> _soft_spring(mesh_model(paper_manipulator(base="spring", base_stiffness=1e4), nodes=9))
    ''
    """
    springs = mesh.point_springs
    held = springs > 0.0
    if not held.any():
        return ""
    scale = _bending_scales(mesh)
    ratio = np.where(held, springs / scale, np.inf)
    node, dof = np.unravel_index(int(np.argmin(ratio)), ratio.shape)
    if not ratio[node, dof] < SOFT_SPRING_RATIO:
        return ""
    name, unit = SPRING_DOF[dof]
    what = "E I / L" if dof == 2 else "E I / L^3"
    return (
        f"the spring on {name} of node {node} ({springs[node, dof]:.3g} {unit}) is "
        f"{ratio[node, dof]:.1e} of {what}"
    )


def soft_spring_advice(mesh: Mesh) -> str:
    """The cause and remedy of a :func:`_soft_spring` (its slow mode drowns in round-off beside
    the elastic ones): a stiffer spring, or the support it tends to (k -> 0: a pinned base,
    whose rigid mode is exact), else ``""``."""
    found = _soft_spring(mesh)
    if not found:
        return ""
    return f"{found}, near zero: use a stiffer spring, or base 'pinned' (k -> 0)"


# --- the remedies of the accuracy checks (AccuracyCheck.advice) ---------------------------


def mesh_advice(result: Any, dense: bool = True) -> str:
    """The remedy for round-off in a solve of flexarm's own K and M on a fine mesh (``dense``:
    the dense Cholesky path may be suggested; not when it is the solver that needs advice)."""
    dense_ok = dense and len(result.mesh.free_dofs) <= DENSE_ADVICE_DOF
    other = ", method 'cholesky'" if dense_ok else ""
    return (
        f"use a coarser mesh (the elements converge as h^4){other}, or for a manipulator "
        "method 'relative' or fa.sweep (accurate at any mesh size)"
    )


def prestressed_mesh_advice(result: Any, dense: bool = True) -> str:
    """:func:`mesh_advice` for a prestressed K + K_G: the elements still converge as h^4
    (the geometric stiffness follows the axial force along each element). fa.sweep is not
    advised: its prestressed path solves the same assembled K + K_G, with the same round-off
    (:mod:`flexarm.sweeping.assembled`)."""
    dense_ok = dense and len(result.mesh.free_dofs) <= DENSE_ADVICE_DOF
    other = ", or method 'cholesky'" if dense_ok else ""
    return f"use a coarser mesh (the elements converge as h^4, prestressed too){other}"


def exact_advice(result: Any) -> str:
    """The remedy where an exact root fails its count or the FEM bound (mesh-independent)."""
    return (
        "the Wittrick-Williams count or the FEM's upper bound disagrees with this root (no "
        "mesh size changes it): compare with method 'cholesky' on a fine mesh"
    )


def calculix_advice(result: Any) -> str:
    """The remedy where CalculiX and the Timoshenko FEM differ: two discretizations."""
    return (
        "CalculiX's 3-D beam model and the Timoshenko FEM are two discretizations, not "
        "round-off: refine the mesh to bring them together"
    )


def free_motion_summary(mesh: Mesh) -> str:
    """Which parts of the frame the supports leave free to move rigidly, in words.

    >>> from flexarm import paper_manipulator
    >>> from flexarm.mesh import mesh_model
    >>> free_motion_summary(mesh_model(paper_manipulator(base="pinned"), nodes=9))
    'nodes 0-8 keep 1 of their 3 rigid motions (support more DOF there)'
    """
    n, (n_pieces, piece) = mesh.n_nodes, pieces(mesh)
    R = rigid_body_modes(mesh)
    moving = np.abs(R).reshape(n, 3, -1).sum(axis=1) > 0  # (n_nodes, n_rigid)
    parts = []
    for p in range(n_pieces):
        nodes = np.flatnonzero(piece == p)
        k = int(np.linalg.matrix_rank(R[(3 * nodes[:, None] + np.arange(3)).ravel()]))
        if k and moving[nodes].any():
            span = f"node {nodes[0]}" if len(nodes) == 1 else f"nodes {nodes[0]}-{nodes[-1]}"
            parts.append(f"{span} keep {k} of their 3 rigid motions")
    return "; ".join(parts) + " (support more DOF there)" if parts else "nothing moves rigidly"


__all__ = [
    "free_motion_summary",
    "DENSE_ADVICE_DOF",
    "SOFT_SPRING_RATIO",
    "SPRING_DOF",
    "calculix_advice",
    "exact_advice",
    "mesh_advice",
    "prestressed_mesh_advice",
    "soft_spring_advice",
]
