"""The solvers of :func:`flexarm.modal`, as objects: each one knows how it solves a mesh, the
shift it takes, the memory it needs and the accuracy check its result goes through.

A :class:`FEMSolver` solves flexarm's own assembled K and M (the paper's Cholesky reduction,
Eq. 16-24; LAPACK's eigh; shift-invert Lanczos) and composes with a prestress: ``solve(...,
prestress=K_G)`` solves ``K + K_G`` and :meth:`~FEMSolver.accuracy` is then the prestressed
Rayleigh check. A :class:`ReferenceSolver` wraps an independent code (exact, OpenSeesPy,
CalculiX). Every solver returns raw eigenpairs; :func:`flexarm.results.finalize` does the rest.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import partial
from typing import Any

import numpy as np

from . import eigen
from ._memory import dense_bytes, sparse_bytes
from .assembly import apply_boundary_conditions, global_matrices
from .dense import DENSE_DOF, dense_system, topology
from .diagnosis import (
    free_motion_summary,
    mesh_advice,
    prestressed_mesh_advice,
    soft_spring_advice,
)
from .mesh import Mesh
from .prestress import buckling_factor, prestressed_rayleigh
from .results import RAYLEIGH, AccuracyCheck, RawEigen, SolverCheckError, energy_omega_squared

#: Why a prestressed K + K_G cannot be factored.
PRESTRESS_UNSTABLE = (
    "gravity/base_rate: K + K_G is not positive definite: the prestress reaches a buckling "
    "load (or the base rate a frequency) of the model"
)
#: Why an assembled matrix with an infinite or NaN entry is refused.
OVERFLOW_MESSAGE = (
    "model: the {} matrix overflows double precision (entries beyond 1e308 from E, rho, S, I, "
    "lengths or point masses): rescale the model"
)


@dataclass
class Prestress:
    """The prestress of one :func:`~flexarm.modal` call: the geometric stiffness ``matrix``
    (sparse, all DOF) of the static state under ``gravity``, ``base_rate`` and the model's
    loads, why K + K_G may fail to factor (``unstable``), and ``state`` a solver may keep
    between its solve and its accuracy check."""

    matrix: Any
    gravity: float = 0.0
    base_rate: float = 0.0
    unstable: str = PRESTRESS_UNSTABLE
    state: dict = field(default_factory=dict)


class Solver:
    """A way to solve the eigenproblem of a mesh (see the module docstring)."""

    description: str = ""
    #: Whether :meth:`solve` takes a prestress (geometric stiffness) K_G.
    takes_prestress: bool = False
    #: Whether it solves the out-of-plane problem (:mod:`flexarm.out_of_plane`) too.
    out_of_plane: bool = False
    #: Whether it takes the shift of Eq. 24 (``modal(..., shift=...)``).
    takes_shift: bool = True
    #: Significant digits of its buckling factor worth showing (the CLI's text).
    buckling_digits: int = 6
    #: The method a refusal of its result suggests instead.
    fallback: str = "cholesky"
    #: Whether its accuracy advice may suggest the dense Cholesky path (not Cholesky's own).
    suggests_dense: bool = True

    def solve(self, mesh: Mesh, n_modes: int, element, shift, prestress: Prestress | None = None):
        """Raw eigenpairs (:class:`~flexarm.results.RawEigen`) of the ``n_modes`` lowest modes
        of ``mesh``, under ``prestress`` if given."""
        raise NotImplementedError

    def accuracy(self, prestress: Prestress | None = None) -> AccuracyCheck:
        """The accuracy check :func:`~flexarm.results.finalize` runs on this solver's result."""
        raise NotImplementedError

    def memory(self, n_free: int, n_modes: int) -> float:
        """Bytes the solve needs beyond the mesh (the memory guard refuses before it runs)."""
        return sparse_bytes(n_free, n_modes)

    def resolve(
        self, name: str, mesh: Mesh, prestressed: bool, shifted: bool = False
    ) -> tuple[str, Solver]:
        """The method that solves ``mesh`` under this name: itself (a rule such as
        :class:`flexarm.size_rule.BySize` picks another by the mesh's size)."""
        return name, self

    def buckling_factor(self, mesh: Mesh, P, element, gravity: float, base_rate: float) -> float:
        """The load factor lambda_cr of the prestress P (all DOF) of ``gravity``, ``base_rate``
        and the mesh's loads, as this solver's model has it: by default the FEM's
        (:func:`~flexarm.prestress.buckling_factor`)."""
        return buckling_factor(mesh, P, element)


class FEMSolver(Solver):
    """flexarm's assembled FE model: K, M (Eq. 4), supports, then :meth:`eigenpairs`."""

    takes_prestress = True
    out_of_plane = True
    #: Small unstressed models are assembled dense (:mod:`flexarm.dense`) when True.
    dense_lane = True

    def eigenpairs(self, K, M, n_modes: int, alpha: float, mesh: Mesh, element):
        raise NotImplementedError

    def shift(self, K, M, shift: float | None, mesh: Mesh) -> float:
        """The alpha of Eq. 24: the user's, else automatic where the supports leave K
        singular (rigid-body modes counted from the geometry: no pivot threshold decides)."""
        singular = topology(mesh).n_rigid > 0
        if shift is None:
            return eigen.auto_shift(K, M) if singular else 0.0
        if shift == 0.0 and singular:
            raise eigen.SingularStiffnessError(
                f"{eigen.SINGULAR_MESSAGE}: {free_motion_summary(mesh)}; pass shift=None for one"
            )
        return shift

    def accuracy(self, prestress: Prestress | None = None) -> AccuracyCheck:
        if prestress is None:
            check, advice = RAYLEIGH, mesh_advice
        else:
            check, advice = prestressed_rayleigh(prestress.matrix), prestressed_mesh_advice
        return replace(
            check, advice=partial(advice, dense=self.suggests_dense), fallback=self.fallback
        )

    def memory(self, n_free: int, n_modes: int) -> float:
        return dense_bytes(n_free, n_modes)

    def solve(self, mesh, n_modes, element, shift, prestress: Prestress | None = None):
        if prestress is None and self.dense_lane and len(mesh.free_dofs) <= DENSE_DOF:
            return self._solve_dense(mesh, n_modes, element, shift)
        K_full, M_full = global_matrices(mesh, element)
        if prestress is not None:
            K_full = (K_full + prestress.matrix).tocsr()
        for name, A in (("stiffness", K_full), ("mass", M_full)):
            if not np.all(np.isfinite(A.data)):
                raise ValueError(OVERFLOW_MESSAGE.format(name))
        K, M = apply_boundary_conditions(K_full, M_full, mesh)
        alpha = self.shift(K, M, shift, mesh)
        try:
            w2, q = self.eigenpairs(K, M, n_modes, alpha, mesh, element)
        except (eigen.SingularStiffnessError, np.linalg.LinAlgError) as exc:
            if prestress is not None:
                raise ValueError(prestress.unstable) from None
            _raise_singular(mesh, exc)
        modes = np.zeros((mesh.n_dof, q.shape[1]))
        modes[mesh.free_dofs] = q
        return RawEigen(w2, modes, alpha, K_full, M_full)

    def _solve_dense(self, mesh: Mesh, n_modes: int, element, shift: float | None):
        """The lean path of a small model (:mod:`flexarm.dense`): the same solve on the
        reduced K and M assembled dense from the mesh's cached index arrays; the sparse
        matrices of all DOF are built only if the result is asked for them."""
        systems = topology(mesh).systems  # one per element: assembled and checked once
        system = systems.get(element)
        if system is None:
            system = dense_system(mesh, element)
            for name, A in (("stiffness", system.K), ("mass", system.M)):
                if not np.isfinite(A).all():
                    raise ValueError(OVERFLOW_MESSAGE.format(name))
                A.flags.writeable = False  # shared by every solve and result of this mesh
            systems[element] = system
        K, M = system.K, system.M
        alpha = self.shift(K, M, shift, mesh)
        try:
            w2, q = self.eigenpairs(K, M, n_modes, alpha, mesh, element)
        except (eigen.SingularStiffnessError, np.linalg.LinAlgError) as exc:
            _raise_singular(mesh, exc)
        modes = np.zeros((mesh.n_dof, q.shape[1]))
        modes[topology(mesh).free] = q
        return RawEigen(w2, modes, alpha, dense=system)


class Cholesky(FEMSolver):
    description = "the paper's Cholesky reduction, Eq. 16-24"
    fallback = "eigh"
    suggests_dense = False

    def eigenpairs(self, K, M, n_modes, alpha, mesh, element):
        return eigen.solve_cholesky_reduction(K, M, n_modes, alpha)


class Eigh(FEMSolver):
    description = "LAPACK's dense generalized eigensolver"

    def shift(self, K, M, shift, mesh) -> float:
        return 0.0  # eigh needs no regular K

    def eigenpairs(self, K, M, n_modes, alpha, mesh, element):
        return eigen.solve_eigh(K, M, n_modes)


class Sparse(FEMSolver):
    description = "shift-invert Lanczos (ARPACK)"
    dense_lane = False

    def memory(self, n_free: int, n_modes: int) -> float:
        return sparse_bytes(n_free, n_modes)

    def eigenpairs(self, K, M, n_modes, alpha, mesh, element):
        """The rigid-body motions are deflated: Lanczos gets the elastic modes only, and the
        rigid ones are the geometric basis with their element-energy Rayleigh quotients."""
        R = topology(mesh).rigid
        n_rigid = R.shape[1]
        w2, q = eigen.solve_sparse(K, M, max(n_modes - n_rigid, 1), alpha, R[mesh.free_dofs])
        if not n_rigid:
            return w2, q
        rigid = _m_orthonormal(R[mesh.free_dofs], M)
        full = np.zeros((mesh.n_dof, n_rigid))
        full[mesh.free_dofs] = rigid
        _, M_full = global_matrices(mesh, element)
        w2_rigid = energy_omega_squared(mesh, element, full, M_full)
        return np.concatenate([w2_rigid, w2]), np.hstack([rigid, q])


@dataclass(frozen=True)
class ReferenceSolver(Solver):
    """An independent code as a solver: ``function(mesh, n_modes, element)`` returns
    (omega^2, modes); ``mesh_vectors`` False: its modes sample a continuous solution at the
    nodes (:attr:`~flexarm.results.RawEigen.mesh_vectors`)."""

    function: Callable
    check: AccuracyCheck
    description: str
    mesh_vectors: bool = True
    bytes_needed: Callable[[int, int], float] = sparse_bytes

    def solve(self, mesh, n_modes, element, shift, prestress: Prestress | None = None):
        w2, modes = self.function(mesh, n_modes, element)
        return RawEigen(np.asarray(w2, dtype=float), modes, mesh_vectors=self.mesh_vectors)

    def accuracy(self, prestress: Prestress | None = None) -> AccuracyCheck:
        return self.check

    def memory(self, n_free: int, n_modes: int) -> float:
        return self.bytes_needed(n_free, n_modes)


def _m_orthonormal(R: np.ndarray, M) -> np.ndarray:
    """An M-orthonormal basis of the columns of R (Cholesky of R^T M R)."""
    C = np.linalg.cholesky(R.T @ (M @ R))
    return np.linalg.solve(C, R.T).T


def _raise_singular(mesh: Mesh, exc: Exception):
    """Re-raise a failed factorization; a fully supported K that is singular in floating
    point becomes a SolverCheckError that says why (:func:`_precision_message`)."""
    if topology(mesh).n_rigid or not isinstance(exc, eigen.SingularStiffnessError):
        raise exc
    raise SolverCheckError(_precision_message(mesh)) from None


def _precision_message(mesh: Mesh) -> str:
    """Why K of a fully supported model can still be singular in floating point: a near-zero
    spring (:func:`~flexarm.diagnosis.soft_spring_advice`), or S L^2 / I of the elements."""
    cause = soft_spring_advice(mesh)
    if cause:
        return f"K is singular to working precision: {cause}"
    spread = float(np.max(mesh.area * mesh.length**2 / mesh.inertia))
    return (
        "K is singular to working precision although the supports hold every rigid motion: "
        f"the elements' axial to bending stiffness ratio S L^2 / I reaches {spread:.1e}, "
        "beyond what double precision resolves (about 1e13); use fewer, longer elements or "
        "check the section's units"
    )


__all__ = [
    "OVERFLOW_MESSAGE",
    "PRESTRESS_UNSTABLE",
    "Cholesky",
    "Eigh",
    "FEMSolver",
    "Prestress",
    "ReferenceSolver",
    "Solver",
    "Sparse",
]
