"""``modal()``: the one-call modal analysis, and the registry of its methods.

Each method turns a mesh into raw eigenpairs (:class:`~flexarm.results.RawEigen`); every one
of them then goes through the same :func:`~flexarm.results.finalize` step, which verifies the
rigid-body modes, sorts, normalises signs and runs the method's accuracy check.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import _validate as check
from . import eigen
from .assembly import apply_boundary_conditions, global_matrices
from .elements import ELEMENTS
from .mesh import Mesh, mesh_model, rigid_body_count
from .references import calculix, exact, opensees
from .results import RAYLEIGH, AccuracyCheck, ModalResult, RawEigen, finalize

#: CalculiX's 3-D shear-flexible model may differ from flexarm's Timoshenko FEM by this much
#: (relative) before modal() warns: it is another discretization, not round-off.
CALCULIX_RTOL = 0.05
#: An exact frequency may exceed the FEM's on the same mesh (an upper bound, Rayleigh-Ritz)
#: by this much: the FEM's own round-off on fine meshes.
EXACT_BOUND_RTOL = 1e-7


@dataclass(frozen=True)
class Method:
    """A way to solve the eigenproblem of a mesh: ``solve(mesh, n_modes, element, shift)``
    returns raw eigenpairs; ``check`` is the accuracy check :func:`finalize` runs."""

    solve: Callable[[Mesh, int, str, float | None], RawEigen]
    check: AccuracyCheck
    description: str


def _fem(solver: str):
    def solve(mesh: Mesh, n_modes: int, element: str, shift: float | None) -> RawEigen:
        K_full, M_full = global_matrices(mesh, element)
        K, M = apply_boundary_conditions(K_full, M_full, mesh)
        alpha = _shift_for(solver, K, M, shift)
        if solver == "cholesky":
            w2, q = eigen.solve_cholesky_reduction(K, M, n_modes, alpha)
        elif solver == "eigh":
            w2, q = eigen.solve_eigh(K, M, n_modes)
        else:  # ask for the rigid-body modes on top: a missed zero then shows in finalize
            k = min(n_modes + rigid_body_count(mesh), K.shape[0])
            w2, q = eigen.solve_sparse(K, M, k, alpha)
        modes = np.zeros((mesh.n_dof, q.shape[1]))
        modes[mesh.free_dofs] = q
        return RawEigen(w2, modes, alpha, K_full, M_full)

    return solve


def _reference(solver: Callable) -> Callable[[Mesh, int, str, float | None], RawEigen]:
    def solve(mesh: Mesh, n_modes: int, element: str, shift: float | None) -> RawEigen:
        w2, modes = solver(mesh, n_modes, element)
        return RawEigen(np.asarray(w2, dtype=float), modes)

    return solve


def fem_omega(result: ModalResult, element: str | None = None) -> np.ndarray:
    """flexarm's FEM frequencies (Cholesky reduction) on the result's own mesh."""
    element = result.element if element is None else element
    return modal(result.mesh, n_modes=result.n_modes, element=element).omega


def _exact_bound(result: ModalResult) -> np.ndarray:
    """exact frequencies above the FEM's on the same mesh (an upper bound): the excess"""
    fem = fem_omega(result)
    with np.errstate(divide="ignore", invalid="ignore"):
        excess = np.where(fem > 0, result.omega / fem - 1.0, 0.0)
    return np.clip(excess, 0.0, None) * (excess > EXACT_BOUND_RTOL)


def _calculix_agreement(result: ModalResult) -> np.ndarray:
    """distance to flexarm's Timoshenko FEM on the same mesh"""
    fem = fem_omega(result, "timoshenko")
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(fem > 0, np.abs(result.omega / fem - 1.0), 0.0)


#: Every method of :func:`modal`, by name.
METHOD_REGISTRY: dict[str, Method] = {
    "cholesky": Method(_fem("cholesky"), RAYLEIGH, "the paper's Cholesky reduction, Eq. 16-24"),
    "eigh": Method(_fem("eigh"), RAYLEIGH, "LAPACK's dense generalized eigensolver"),
    "sparse": Method(_fem("sparse"), RAYLEIGH, "shift-invert Lanczos (ARPACK)"),
    "exact": Method(
        _reference(exact.modal_exact),
        AccuracyCheck("the FEM upper bound on the same mesh", _exact_bound, 0.0),
        "dynamic stiffness and the Wittrick-Williams count",
    ),
    "opensees": Method(_reference(opensees.modal_opensees), RAYLEIGH, "OpenSeesPy, same mesh"),
    "calculix": Method(
        _reference(calculix.modal_calculix),
        AccuracyCheck("agreement with the Timoshenko FEM", _calculix_agreement, CALCULIX_RTOL),
        "CalculiX 3-D beam model (in-plane modes)",
    ),
}
METHODS = tuple(METHOD_REGISTRY)


def modal(
    model,
    elements_per_arm: int | None = None,
    nodes: int | None = None,
    n_modes: int = 6,
    method: str = "cholesky",
    element: str = "euler-bernoulli",
    shift: float | None = None,
) -> ModalResult:
    """Modal analysis of a :class:`~flexarm.Manipulator`, a :class:`~flexarm.Frame` or a mesh.

    Parameters
    ----------
    model : Manipulator, Frame or Mesh
    elements_per_arm, nodes : int, optional
        Mesh size of a Manipulator: ``nodes = n_arms * elements_per_arm + 1`` (default 10
        elements per arm: the paper's 21-node model for two arms).
    n_modes : int
        Number of lowest modes.
    method : str
        "cholesky" (the paper's Eq. 16-22), "eigh" (dense LAPACK) or "sparse" (shift-invert
        Lanczos), or a reference: "exact", "opensees", "calculix" (:data:`METHOD_REGISTRY`).
    element : {"euler-bernoulli", "timoshenko"}
    shift : float, optional
        The alpha of Eq. 24 for "cholesky" and "sparse". By default none if K is regular and
        :func:`~flexarm.eigen.auto_shift` if K is singular (pinned or free base); 0 forbids it.

    >>> r = modal(paper_manipulator(base="pinned"), nodes=9, n_modes=2)
    >>> r.shift > 0, r.n_rigid, float(r.omega[0])
    (True, 1, 0.0)
    """
    check.choice("method", method, METHODS)
    check.choice("element", element, ELEMENTS)
    mesh = mesh_model(model, elements_per_arm, nodes)
    n_modes = check.n_modes(n_modes, len(mesh.free_dofs))
    if shift is not None:
        shift = check.non_negative("shift", shift, "rad^2/s^2")
    solver = METHOD_REGISTRY[method]
    raw = solver.solve(mesh, n_modes, element, shift)
    return finalize(raw, mesh, n_modes, method, element, solver.check)


def _shift_for(method, K, M, shift):
    """The alpha of Eq. 24 to use: the user's, else automatic where K is singular."""
    if method == "eigh":
        return 0.0
    if shift is None:
        return eigen.auto_shift(K, M) if eigen.is_singular(K) else 0.0
    if shift == 0.0 and eigen.is_singular(K):
        raise eigen.SingularStiffnessError(eigen.SINGULAR_MESSAGE + "; pass shift=None for one")
    return shift
