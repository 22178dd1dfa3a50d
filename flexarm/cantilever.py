"""Large meshes solved in relative (cantilever) coordinates, where K is exact and block diagonal.

On a fine mesh assembled K loses about ``eps (L / h)^4`` to cancellation. In the coordinates
``d_e = T q_far - A T q_near`` of each element (:attr:`flexarm.dense.Topology.relative`) the
strain energy is ``sum d_e^T Ke[3:, 3:] d_e / 2`` exactly, so ``K = C C^T`` block by block and
the lowest modes are the largest ``lambda = 1 / omega^2`` of ``H = C^-1 S^T M S C^-T``
(Eq. 18-22), ``S = G^-1`` sparse triangular. This applies to a tree with all supports and
springs on its root (:meth:`CantileverCoordinates.applies`); the root's unsupported DOF carry
the rigid-body modes (:func:`flexarm.mesh.rigid_body_modes`).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ._memory import sparse_bytes
from .assembly import global_matrices
from .dense import topology
from .eigen import SPARSE_EXTRA, START_SEED
from .mesh import Mesh
from .results import AccuracyCheck, RawEigen, energy_omega_squared, rayleigh_check
from .solvers import Prestress, Solver

#: ARPACK's relative tolerance on H: its eigenvalues decay like omega^-2, so the wanted ones
#: are far from the rest and converge to this in a few dozen products.
TOLERANCE = 1e-14
#: ARPACK restarts allowed before the solve gives up.
MAXITER = 500


class Coordinates:
    """The relative coordinates of a tree mesh: ``G~ = [G; E_r]`` (n_free, n_free) maps the
    free nodal DOF q to the element coordinates d and the root's free DOF r; its LU, the
    element factors ``C^-1``, the springs on r and the rigid motions R = ``G~^-1 [0; I]``."""

    def __init__(self, mesh: Mesh, element: str):
        top = topology(mesh)
        n_free, n_el = top.n_free, len(top.element_dofs)
        position = np.full(mesh.n_dof, -1)
        position[top.free] = np.arange(n_free)
        cols = position[top.element_dofs]  # (n_el, 6), -1 at a support
        rows = np.broadcast_to(
            3 * np.arange(n_el)[:, None, None] + np.arange(3)[:, None], (n_el, 3, 6)
        )
        cols3 = np.broadcast_to(cols[:, None, :], (n_el, 3, 6))
        keep = cols3 >= 0
        root = _root_dofs(mesh)
        r = position[root]
        self.n_el, self.n_root = n_el, len(r)
        data = np.concatenate([top.relative[keep], np.ones(len(r))])
        i = np.concatenate([rows[keep], 3 * n_el + np.arange(len(r))])
        j = np.concatenate([cols3[keep], r])
        G = sp.csc_matrix((data, (i, j)), shape=(n_free, n_free))
        self.lu = spla.splu(G)
        k = top.element_matrices(mesh, element)[2][:, 3:, 3:]
        self.Cinv = np.linalg.inv(np.linalg.cholesky(k))  # (n_el, 3, 3): k = C C^T
        self.spring = top.springs[root]
        self.sprung = bool(len(r)) and bool(np.all(self.spring > 0))
        self.n = 3 * n_el + (len(r) if self.sprung else 0)

    def nodal(self, z: np.ndarray) -> np.ndarray:
        """``q = G~^-1 [C^-T z_d; z_r / sqrt(k_r)]`` for vectors z (n, p): free nodal DOF."""
        p = z.shape[1]
        d = np.swapaxes(self.Cinv, 1, 2) @ z[: 3 * self.n_el].reshape(self.n_el, 3, p)
        x = np.zeros((3 * self.n_el + self.n_root, p))
        x[: 3 * self.n_el] = d.reshape(-1, p)
        if self.sprung:
            x[3 * self.n_el :] = z[3 * self.n_el :] / np.sqrt(self.spring)[:, None]
        return self.lu.solve(x)

    def adjoint(self, y: np.ndarray) -> np.ndarray:
        """The transpose of :meth:`nodal`: ``[C^-1 g_d; g_r / sqrt(k_r)]``, ``g = G~^-T y``."""
        p = y.shape[1]
        g = self.lu.solve(y, trans="T")
        out = (self.Cinv @ g[: 3 * self.n_el].reshape(self.n_el, 3, p)).reshape(-1, p)
        if self.sprung:
            out = np.vstack([out, g[3 * self.n_el :] / np.sqrt(self.spring)[:, None]])
        return out

    def rigid(self) -> np.ndarray:
        """R (n_free, n_root): the nodal motion of a unit root DOF with no element strained."""
        x = np.zeros((3 * self.n_el + self.n_root, self.n_root))
        x[3 * self.n_el :] = np.eye(self.n_root)
        return self.lu.solve(x)


def _root_dofs(mesh: Mesh) -> np.ndarray:
    """The free DOF of the node that carries every support and spring; on a frame with
    none, of its heaviest point mass (its motion is then a rigid coordinate, and the mass
    enters the condensation only through ``R^T M R``: no large terms cancel), else of the
    first element's first node."""
    restrained = mesh.restrained.reshape(-1, 3).any(axis=1)
    nodes = np.flatnonzero(restrained)
    if len(nodes):
        node = int(nodes[0])
    elif mesh.point_masses[:, 0].any():
        node = int(np.argmax(mesh.point_masses[:, 0]))
    else:
        node = int(mesh.connectivity[0, 0])
    dofs = 3 * node + np.arange(3)
    return dofs[~mesh.fixed[dofs]]


def applies(mesh: Mesh) -> bool:
    """Whether ``mesh`` has relative coordinates (a tree, its supports and springs on one
    node, springs on all or none of that node's free DOF).

    >>> from flexarm import paper_manipulator
    >>> from flexarm.mesh import mesh_model
    >>> [applies(mesh_model(paper_manipulator(base=b), nodes=9)) for b in ("pinned", "free")]
    [True, True]
    """
    if mesh.n_elements != mesh.n_nodes - 1:
        return False
    restrained = mesh.restrained.reshape(-1, 3)
    if restrained.any(axis=1).sum() > 1:
        return False
    root = _root_dofs(mesh)
    springs = mesh.point_springs.ravel()[root] > 0
    if springs.any() and not springs.all():
        return False
    return len(mesh.free_dofs) == 3 * mesh.n_elements + len(root)


def solve_relative(mesh: Mesh, n_modes: int, element: str) -> RawEigen:
    """Raw eigenpairs of the ``n_modes`` lowest modes by ARPACK on H (module docstring).

    Raises np.linalg.LinAlgError if G~ is singular (the mesh is not a connected tree) or
    ARPACK does not converge."""
    try:
        c = Coordinates(mesh, element)
    except RuntimeError as exc:  # splu: G~ singular
        raise np.linalg.LinAlgError(f"relative coordinates: {exc}") from None
    K_full, M_full = global_matrices(mesh, element)
    free = mesh.free_dofs
    M = M_full[free][:, free].tocsr()
    condense = c.n_root and not c.sprung
    if condense:
        R = c.rigid()
        MR = M @ R
        A_inv = np.linalg.inv(R.T @ MR)

    def project(q):  # the elastic motion: q less its M-projection on the rigid motions
        return q - R @ (A_inv @ (MR.T @ q)) if condense else q

    def apply(z):
        z = z.reshape(c.n, -1)
        q = c.nodal(z)
        return c.adjoint(M @ project(q))

    n_rigid = c.n_root if condense else 0
    k = max(n_modes - n_rigid, 1)
    if k >= c.n - 1:
        raise np.linalg.LinAlgError("relative coordinates: too few DOF for ARPACK")
    H = spla.LinearOperator((c.n, c.n), matvec=apply, matmat=apply, dtype=float)
    v0 = np.random.default_rng(START_SEED).uniform(0.5, 1.5, c.n)
    try:
        lam, Z = spla.eigsh(
            H, k=min(k + SPARSE_EXTRA, c.n - 2), which="LA", v0=v0, tol=TOLERANCE, maxiter=MAXITER
        )
    except spla.ArpackNoConvergence as exc:
        raise np.linalg.LinAlgError(
            f"relative coordinates: ARPACK did not converge on {c.n} DOF"
        ) from exc
    order = np.argsort(lam)[::-1][:k]
    lam, Z = lam[order], Z[:, order]
    q = project(c.nodal(Z))
    q /= np.sqrt(np.einsum("ij,ij->j", q, M @ q))
    modes = np.zeros((mesh.n_dof, k))
    modes[free] = q
    w2 = 1.0 / lam
    if n_rigid:
        rigid = _m_orthonormal(topology(mesh).rigid[free], M)
        full = np.zeros((mesh.n_dof, n_rigid))
        full[free] = rigid
        w2 = np.concatenate([energy_omega_squared(mesh, element, full, M_full), w2])
        modes = np.hstack([full, modes])
    return RawEigen(w2, modes, 0.0, K_full, M_full)


def _estimate(result) -> np.ndarray:
    """The Rayleigh check's distance (:func:`~flexarm.results.rayleigh_check`) plus what
    ARPACK's stopping test leaves: :data:`TOLERANCE` on lambda, half of it on omega (a Ritz
    value is itself a Rayleigh quotient, which the check alone would not see)."""
    estimate = rayleigh_check(result)
    estimate[result.n_rigid :] += 0.5 * TOLERANCE
    return estimate


#: The accuracy check of :class:`Relative`.
CHECK = AccuracyCheck("the element-energy Rayleigh quotient and ARPACK's tolerance", _estimate)


class Relative(Solver):
    """The solver of this module (:data:`flexarm.analysis.METHOD_REGISTRY` ``"relative"``):
    unstressed in-plane trees with their supports on one node (:func:`applies`); its result
    goes through the element-energy Rayleigh check like every FEM solver's. It needs no
    shift (the rigid coordinates are condensed exactly) and takes none."""

    takes_shift = False

    description = "relative (cantilever) coordinates, Lanczos on H = L^-T M L^-1"

    def applies(self, mesh: Mesh) -> bool:
        """Whether the mesh has relative coordinates (:func:`applies`)."""
        return mesh.plane == "in" and applies(mesh)

    def solve(self, mesh, n_modes, element, shift, prestress: Prestress | None = None):
        if not self.applies(mesh):
            raise ValueError(
                "method 'relative' needs an in-plane tree frame with every support and spring "
                "on one node (a manipulator, any base); use method 'sparse' or 'cholesky'"
            )
        if shift is not None:
            raise ValueError(
                f"shift: method 'relative' takes none (it needs no shift of Eq. 24), got "
                f"{shift!r}; omit it, or use method 'cholesky' or 'sparse'"
            )
        return solve_relative(mesh, n_modes, element)

    def accuracy(self, prestress: Prestress | None = None) -> AccuracyCheck:
        return CHECK

    def memory(self, n_free: int, n_modes: int) -> float:
        return sparse_bytes(n_free, n_modes)


def _m_orthonormal(R: np.ndarray, M) -> np.ndarray:
    """An M-orthonormal basis of the columns of R (Cholesky of R^T M R)."""
    C = np.linalg.cholesky(R.T @ (M @ R))
    return np.linalg.solve(C, R.T).T


__all__ = ["CHECK", "MAXITER", "TOLERANCE", "Coordinates", "Relative", "applies", "solve_relative"]
