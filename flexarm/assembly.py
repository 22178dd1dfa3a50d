"""Global stiffness and mass matrices (Eq. 4) and boundary conditions.

Two assemblies give the same matrices: the paper's ``K_G = B^T K_des B`` with the Boolean
matrix B and the block-diagonal unassembled ``K_des``, and a vectorized scatter-add of all
element matrices at once through COO into CSR (no Python loop over elements).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from . import elements as el
from .element_types import Element, element_type
from .mesh import Mesh, boolean_matrix
from .spec import STANDARD_GRAVITY


def element_matrices(mesh: Mesh, element: str = "euler-bernoulli"):
    """Global-axis stiffness and mass of every element, each of shape (n_elements, 6, 6)."""
    k, m = local_element_matrices(mesh, element)
    return el.to_global(k, mesh.beta), el.to_global(m, mesh.beta)


def local_element_matrices(mesh: Mesh, element: str | Element = "euler-bernoulli"):
    """Local-axis stiffness and mass of every element (Eq. 2-3), each (n_elements, 6, 6):
    :meth:`Element.local_matrices <flexarm.element_types.Element.local_matrices>` of the
    element named ``element``. They depend on the sections and lengths only."""
    return element_type(element).local_matrices(mesh)


def assemble(mesh: Mesh, matrices: np.ndarray) -> sp.csr_matrix:
    """Scatter-add (n_elements, 6, 6) element matrices into a sparse (n_dof, n_dof) matrix."""
    dofs = mesh.element_dofs
    rows = np.broadcast_to(dofs[:, :, None], matrices.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], matrices.shape).ravel()
    shape = (mesh.n_dof, mesh.n_dof)
    return sp.coo_matrix((matrices.ravel(), (rows, cols)), shape=shape).tocsr()


def assemble_boolean(mesh: Mesh, matrices: np.ndarray) -> sp.csr_matrix:
    """The paper's assembly, Eq. 4: ``B^T blockdiag(Ke^1 ... Ke^N) B``."""
    B = boolean_matrix(mesh)
    unassembled = sp.block_diag(list(matrices), format="csr")
    return (B.T @ unassembled @ B).tocsr()


def point_mass_matrix(mesh: Mesh) -> sp.dia_matrix:
    """Diagonal mass matrix of the point masses and rotary inertias at the nodes."""
    return sp.diags(mesh.nodal_masses().ravel())


def point_spring_matrix(mesh: Mesh) -> sp.dia_matrix:
    """Diagonal stiffness of the grounded springs at the nodes (:meth:`Frame.add_spring`)."""
    return sp.diags(mesh.point_springs.ravel())


def global_matrices(mesh: Mesh, element: str = "euler-bernoulli", boolean: bool = False):
    """Global K and M (sparse CSR, all DOF, supports not yet applied), grounded springs and
    payloads included."""
    ke, me = element_matrices(mesh, element)
    build = assemble_boolean if boolean else assemble
    K = build(mesh, ke)
    if mesh.point_springs.any():
        K = (K + point_spring_matrix(mesh)).tocsr()
    return K, (build(mesh, me) + point_mass_matrix(mesh)).tocsr()


def apply_boundary_conditions(K, M, mesh: Mesh):
    """Remove the supported DOF: rows and columns of ``mesh.free_dofs`` only."""
    free = mesh.free_dofs
    return K[free][:, free], M[free][:, free]


def rigid_translation(mesh: Mesh, direction) -> np.ndarray:
    """The global DOF vector of a unit rigid translation along ``direction`` = (dx, dy)."""
    r = np.zeros((mesh.n_nodes, 3))
    r[:, :2] = direction
    return r.ravel()


def gravity_load(mesh: Mesh, M, g: float = STANDARD_GRAVITY) -> np.ndarray:
    """Consistent nodal load of the structure's own weight, gravity along -Y.

    Rigid translation is exact in the element's shape functions, so the consistent load of a
    uniform acceleration field is ``f = M r`` with r the rigid translation ``(0, -g)``.
    """
    return M @ rigid_translation(mesh, (0.0, -g))


def axial_forces(mesh: Mesh, q: np.ndarray) -> np.ndarray:
    """Axial force of each element (N, tension positive) from a global DOF vector q:
    ``N_e = (E S / L) (u2 - u1)`` with u the displacements along the element's local axis."""
    local = el.rotation(mesh.beta) @ q[mesh.element_dofs][:, :, None]
    return mesh.E * mesh.area / mesh.length * (local[:, 3, 0] - local[:, 0, 0])


def _element_axial_loads(mesh: Mesh, field: np.ndarray) -> np.ndarray:
    """Consistent local axial loads (f1, f2) of each element, (n_elements, 2), of the
    distributed load ``rho S a`` of an acceleration field a given by its nodal values
    (``field``, all DOF, as in a load ``M @ field``) and linear along each element.

    The axial block of every element's mass is ``rho S L / 6 [[2, 1], [1, 2]]``, so these are
    the axial rows of the element's share of ``M @ field``.
    """
    local = el.rotation(mesh.beta) @ np.asarray(field, dtype=float)[mesh.element_dofs][:, :, None]
    a1, a2 = local[:, 0, 0], local[:, 3, 0]
    c = mesh.rho * mesh.area * mesh.length / 6.0
    return np.column_stack([c * (2 * a1 + a2), c * (a1 + 2 * a2)])


def axial_force_profile(mesh: Mesh, q: np.ndarray, field: np.ndarray | None = None) -> np.ndarray:
    """Axial force of each element at ``xi = 0, 1/2, 1`` (N, tension positive), (n_elements,
    3), of the static solution q under the distributed load of ``field`` (the acceleration
    field of :func:`_element_axial_loads`; None: nodal loads only) and any nodal loads.

    The element's axial displacements are nodally exact, so its mean force is
    :func:`axial_forces`; along it the force falls by the distributed load,
    ``N' = -p`` with p linear, so N is the quadratic with ``N(0) = N_e + f1``,
    ``N(L) = N_e - f2`` and ``N(L/2) = N_e + (f2 - f1) / 4`` (f the consistent loads).
    """
    N = axial_forces(mesh, q)
    profile = np.repeat(N[:, None], 3, axis=1)
    if field is not None:
        f1, f2 = _element_axial_loads(mesh, field).T
        profile += np.column_stack([f1, (f2 - f1) / 4.0, -f2])
    return profile


def geometric_stiffness_matrix(mesh: Mesh, axial_force) -> sp.csr_matrix:
    """Global geometric stiffness K_G (sparse, all DOF) of the elements' axial forces, turned
    to global axes like Ke: one force per element, shape (n_elements,)
    (:func:`~flexarm.elements.geometric_stiffness`), or its profile along each element,
    shape (n_elements, 3) (:func:`axial_force_profile`,
    :func:`~flexarm.elements.geometric_stiffness_profile`)."""
    axial_force = np.asarray(axial_force, dtype=float)
    if axial_force.ndim == 2:
        kg = el.geometric_stiffness_profile(axial_force, mesh.length)
    else:
        kg = el.geometric_stiffness(axial_force, mesh.length)
    return assemble(mesh, el.to_global(kg, mesh.beta))


def translational_mass_matrix(mesh: Mesh) -> sp.csr_matrix:
    """Global mass of the translations only: the Euler-Bernoulli consistent mass (Hermite
    translation shape functions) and the point masses, without any rotary inertia. It is the
    matrix of the centrifugal force ``Omega^2 M_t q`` of a displacement in a turning frame."""
    me = el.consistent_mass(mesh.rho, mesh.area, mesh.length)
    m, _ = mesh.point_masses.T
    point = sp.diags(np.column_stack([m, m, 0.0 * m]).ravel())
    return (assemble(mesh, el.to_global(me, mesh.beta)) + point).tocsr()


def centrifugal_load(mesh: Mesh, M, base_rate: float, center=(0.0, 0.0)) -> np.ndarray:
    """Consistent nodal load of the centrifugal field ``Omega^2 (r - center)`` of a frame
    turning at ``base_rate`` (rad/s) about ``center``.

    The field is linear along each straight element, so it is exact in the shape functions:
    its transverse component is constant along an element, and the nodal vector is
    ``(x, y, 0)`` at every node; the load is ``f = Omega^2 M r``.
    """
    r = np.zeros((mesh.n_nodes, 3))
    r[:, :2] = mesh.coords - np.asarray(center, dtype=float)
    return base_rate**2 * (M @ r.ravel())


__all__ = [
    "apply_boundary_conditions",
    "assemble",
    "assemble_boolean",
    "axial_force_profile",
    "axial_forces",
    "centrifugal_load",
    "element_matrices",
    "geometric_stiffness_matrix",
    "global_matrices",
    "gravity_load",
    "local_element_matrices",
    "point_mass_matrix",
    "point_spring_matrix",
    "rigid_translation",
    "translational_mass_matrix",
]
