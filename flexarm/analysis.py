"""``modal()``: the one-call modal analysis, and the registry of its methods.

Each method turns a mesh into raw eigenpairs (:class:`~flexarm.results.RawEigen`); every one
of them then goes through the same :func:`~flexarm.results.finalize` step, which verifies the
rigid-body modes, sorts, normalises signs and runs the method's accuracy check.
"""

from __future__ import annotations

import warnings
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from . import _validate as check
from . import eigen
from ._memory import MESH_BYTES_PER_ELEMENT, dense_bytes, guard_memory, sparse_bytes
from ._threads import SINGLE_THREAD_DOF, single_blas_thread
from .assembly import apply_boundary_conditions, global_matrices
from .dense import DENSE_DOF, clear_topologies, dense_system, topology
from .diagnosis import calculix_advice, exact_advice, prestressed_mesh_advice, soft_spring_advice
from .elements import ELEMENTS
from .mesh import Mesh, element_count, free_motion_summary, mesh_model
from .model import Manipulator
from .prestress import (
    buckling_factor,
    check_buckling,
    factor_text,
    prestress_inputs,
    prestress_matrix,
    prestress_source,
    prestressed_rayleigh,
)
from .references import calculix, exact, opensees, wittrick_williams
from .results import (
    RAYLEIGH,
    AccuracyCheck,
    AccuracyWarning,
    ModalResult,
    RawEigen,
    SolverCheckError,
    energy_omega_squared,
    finalize,
)
from .validity import warn_if_outside

#: CalculiX's 3-D shear-flexible model may differ from flexarm's Timoshenko FEM by this much
#: (relative) before modal() warns: it is another discretization, not round-off.
CALCULIX_RTOL = 0.05
#: An exact frequency may exceed the FEM's on the same mesh (an upper bound, Rayleigh-Ritz)
#: by this much: the FEM's own round-off on fine meshes.
EXACT_BOUND_RTOL = 1e-7


#: Why a prestressed K + K_G cannot be factored.
PRESTRESS_UNSTABLE = (
    "gravity/base_rate: K + K_G is not positive definite: the prestress reaches a buckling "
    "load (or the base rate a frequency) of the model"
)
#: The methods that take ``gravity`` and ``base_rate`` (they solve flexarm's own K + K_G).
PRESTRESS_METHODS = ("cholesky", "eigh", "sparse")


@dataclass(frozen=True)
class Method:
    """A way to solve the eigenproblem of a mesh: ``solve(mesh, n_modes, element, shift)``
    returns raw eigenpairs; ``check`` is the accuracy check :func:`finalize` runs;
    ``memory(n_free, n_modes)`` estimates the bytes it needs beyond the mesh."""

    solve: Callable[[Mesh, int, str, float | None], RawEigen]
    check: AccuracyCheck
    description: str
    memory: Callable[[int, int], float] = sparse_bytes


def _fem(solver: str, prestress=None, unstable: str = ""):
    """A FEM solve; ``prestress`` (sparse, all DOF) is added to K (K + K_G, :mod:`prestress`);
    ``unstable`` says why, if K + K_G cannot be factored."""

    def solve(mesh: Mesh, n_modes: int, element: str, shift: float | None) -> RawEigen:
        if prestress is None and solver != "sparse" and len(mesh.free_dofs) <= DENSE_DOF:
            return _solve_dense(solver, mesh, n_modes, element, shift)
        K_full, M_full = global_matrices(mesh, element)
        if prestress is not None:
            K_full = (K_full + prestress).tocsr()
        for name, A in (("stiffness", K_full), ("mass", M_full)):
            if not np.all(np.isfinite(A.data)):
                raise ValueError(OVERFLOW_MESSAGE.format(name))
        K, M = apply_boundary_conditions(K_full, M_full, mesh)
        alpha = _shift_for(solver, K, M, shift, mesh)
        try:
            w2, q = _solve_fem(solver, K, M, n_modes, alpha, mesh, element)
        except (eigen.SingularStiffnessError, np.linalg.LinAlgError) as exc:
            if prestress is not None:
                raise ValueError(unstable or PRESTRESS_UNSTABLE) from None
            _raise_singular(mesh, exc)
        modes = np.zeros((mesh.n_dof, q.shape[1]))
        modes[mesh.free_dofs] = q
        return RawEigen(w2, modes, alpha, K_full, M_full)

    return solve


def _solve_dense(solver: str, mesh: Mesh, n_modes: int, element: str, shift: float | None):
    """The lean path of a small model (:mod:`flexarm.dense`): the same solve on the reduced
    K and M assembled dense from the mesh's cached index arrays; the sparse matrices of all
    DOF are built only if the result is asked for them."""
    system = dense_system(mesh, element)
    K, M = system.K, system.M
    for name, A in (("stiffness", K), ("mass", M)):
        if not np.isfinite(A).all():
            raise ValueError(OVERFLOW_MESSAGE.format(name))
    alpha = _shift_for(solver, K, M, shift, mesh)
    try:
        w2, q = _solve_fem(solver, K, M, n_modes, alpha, mesh, element)
    except (eigen.SingularStiffnessError, np.linalg.LinAlgError) as exc:
        _raise_singular(mesh, exc)
    modes = np.zeros((mesh.n_dof, q.shape[1]))
    modes[topology(mesh).free] = q
    return RawEigen(w2, modes, alpha, dense=system)


def _raise_singular(mesh: Mesh, exc: Exception):
    """Re-raise a failed factorization; a fully supported K that is singular in floating
    point becomes a SolverCheckError that says why (:func:`_precision_message`)."""
    if topology(mesh).n_rigid or not isinstance(exc, eigen.SingularStiffnessError):
        raise exc
    raise SolverCheckError(_precision_message(mesh)) from None


#: Why an assembled matrix with an infinite or NaN entry is refused.
OVERFLOW_MESSAGE = (
    "model: the {} matrix overflows double precision (entries beyond 1e308 from E, rho, S, I, "
    "lengths or point masses): rescale the model"
)


def _solve_fem(solver: str, K, M, n_modes: int, alpha: float, mesh: Mesh, element: str):
    if solver == "cholesky":
        return eigen.solve_cholesky_reduction(K, M, n_modes, alpha)
    if solver == "eigh":
        return eigen.solve_eigh(K, M, n_modes)
    # the rigid-body motions are deflated: Lanczos gets the elastic modes only, and the
    # rigid ones are the geometric basis with their element-energy Rayleigh quotients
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


def _m_orthonormal(R: np.ndarray, M) -> np.ndarray:
    """An M-orthonormal basis of the columns of R (Cholesky of R^T M R)."""
    C = np.linalg.cholesky(R.T @ (M @ R))
    return np.linalg.solve(C, R.T).T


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


def _reference(
    solver: Callable, mesh_vectors: bool = True
) -> Callable[[Mesh, int, str, float | None], RawEigen]:
    """A reference solver as a method; ``mesh_vectors`` False: its modes sample a continuous
    solution at the nodes (:attr:`~flexarm.results.RawEigen.mesh_vectors`)."""

    def solve(mesh: Mesh, n_modes: int, element: str, shift: float | None) -> RawEigen:
        w2, modes = solver(mesh, n_modes, element)
        return RawEigen(np.asarray(w2, dtype=float), modes, mesh_vectors=mesh_vectors)

    return solve


def fem_omega(result: ModalResult, element: str | None = None) -> np.ndarray:
    """flexarm's FEM frequencies (Cholesky reduction) on the result's own mesh."""
    element = result.element if element is None else element
    with warnings.catch_warnings():  # the FEM is the yardstick here, not the result checked
        warnings.simplefilter("ignore", AccuracyWarning)
        return modal(result.mesh, n_modes=result.n_modes, element=element).omega


def _exact_check(result: ModalResult) -> np.ndarray:
    """Each exact omega must be bracketed by its Wittrick-Williams count (1 where it is not)
    and lie below the FEM's on the same mesh (an upper bound, Rayleigh-Ritz: the excess).

    The FEM bound is used only where the FEM itself answers without a warning: very heavy
    payloads defeat the assembled solvers before the exact one.
    """
    miscount = wittrick_williams.exact_count_check(result.mesh, result.omega, result.element)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", AccuracyWarning)
            fem = modal(result.mesh, n_modes=result.n_modes, element=result.element).omega
    except (AccuracyWarning, SolverCheckError, np.linalg.LinAlgError):
        return miscount
    with np.errstate(divide="ignore", invalid="ignore"):
        excess = np.where(fem > 0, result.omega / fem - 1.0, 0.0)
    return np.maximum(miscount, np.clip(excess, 0.0, None) * (excess > EXACT_BOUND_RTOL))


def _calculix_agreement(result: ModalResult) -> np.ndarray:
    """distance to flexarm's Timoshenko FEM on the same mesh"""
    fem = fem_omega(result, "timoshenko")
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(fem > 0, np.abs(result.omega / fem - 1.0), 0.0)


#: Every method of :func:`modal`, by name.
METHOD_REGISTRY: dict[str, Method] = {
    "cholesky": Method(
        _fem("cholesky"), RAYLEIGH, "the paper's Cholesky reduction, Eq. 16-24", dense_bytes
    ),
    "eigh": Method(_fem("eigh"), RAYLEIGH, "LAPACK's dense generalized eigensolver", dense_bytes),
    "sparse": Method(_fem("sparse"), RAYLEIGH, "shift-invert Lanczos (ARPACK)"),
    "exact": Method(
        _reference(exact.modal_exact, mesh_vectors=False),
        AccuracyCheck(
            "the Wittrick-Williams count and the FEM upper bound", _exact_check, 0.0, exact_advice
        ),
        "dynamic stiffness and the Wittrick-Williams count",
    ),
    "opensees": Method(
        _reference(opensees.modal_opensees), RAYLEIGH, "OpenSeesPy, same mesh", dense_bytes
    ),
    "calculix": Method(
        _reference(calculix.modal_calculix),
        AccuracyCheck(
            "agreement with the Timoshenko FEM",
            _calculix_agreement,
            CALCULIX_RTOL,
            calculix_advice,
        ),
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
    gravity: float = 0.0,
    base_rate: float = 0.0,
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
    gravity : float
        Weight's acceleration (m/s^2) along -Y of the drawing, in the plane. If not 0, K
        becomes ``K + K_G(N)`` with N the static axial forces under the weight
        (:mod:`~flexarm.prestress`); needs a clamped base and method "cholesky", "eigh" or
        "sparse". 0 (default): no prestress, the unchanged analysis.
    base_rate : float
        Steady base rate Omega (rad/s) about the base: adds the centrifugal pair
        ``K_G(N_centrifugal) - Omega^2 M_t`` (no Coriolis); same methods and base as gravity.
        A static state outside the linear model warns (:func:`~flexarm.validity.warn_if_outside`).

    A Frame with static nodal loads (:meth:`~flexarm.structure.Frame.add_load`) is always
    solved prestressed by them, with no switch: the loads are part of the model, like its
    masses. ``gravity`` and ``base_rate`` add their loads to the same static state, and with
    both 0 the prestress is the loads' alone. The same methods and supports apply.

    A Manipulator's mesh is cached by value (:data:`MESH_CACHE_SIZE` models), and each mesh
    keeps its index arrays (:mod:`flexarm.dense`); up to :data:`~flexarm.dense.DENSE_DOF` free
    DOF "cholesky" and "eigh" assemble dense matrices, and BLAS runs on one thread up to
    :data:`~flexarm._threads.SINGLE_THREAD_DOF`. ``result.K`` and ``result.M`` are then built
    when first asked for.

    >>> r = modal(paper_manipulator(base="pinned"), nodes=9, n_modes=2)
    >>> r.shift > 0, r.n_rigid, float(r.omega[0])
    (True, 1, 0.0)
    """
    check.choice("method", method, METHODS)
    check.choice("element", element, ELEMENTS)
    solver = METHOD_REGISTRY[method]
    mesh = _cached_mesh(model, elements_per_arm, nodes)
    n_elements = mesh.n_elements
    n_modes = check.n_modes(n_modes, len(mesh.free_dofs))
    if shift is not None:
        shift = check.non_negative("shift", shift, "rad^2/s^2")
    gravity, base_rate = prestress_inputs(gravity, base_rate)
    lone = topology(mesh).massless
    if lone:
        raise ValueError(
            f"model: {lone} carry neither stiffness nor mass (no element reaches them): "
            "support them, give them a point mass, or remove them"
        )
    need = solver.memory(len(mesh.free_dofs), n_modes)
    guard_memory(f"method {method!r}", need, n_elements, len(mesh.free_dofs))
    solve, accuracy = solver.solve, solver.check
    prestressed = bool(gravity or base_rate or mesh.loaded)
    source = prestress_source(gravity, base_rate, mesh.loaded)
    if prestressed and method not in PRESTRESS_METHODS:
        raise ValueError(
            f"{source}: method {method!r} has no prestress; use one of "
            + ", ".join(repr(m) for m in PRESTRESS_METHODS)
        )
    lam = None
    with single_blas_thread(len(mesh.free_dofs) <= SINGLE_THREAD_DOF):
        if prestressed:
            P = prestress_matrix(mesh, gravity, base_rate, element)
            lam = buckling_factor(mesh, P, element)
            check_buckling(lam, gravity, base_rate, mesh.loaded)
            unstable = PRESTRESS_UNSTABLE.replace("gravity/base_rate", source, 1)
            unstable = f"{unstable} (λ_cr = {factor_text(lam)})"
            solve = _fem(method, P, unstable)
            accuracy = replace(prestressed_rayleigh(P), advice=prestressed_mesh_advice)
        raw = solve(mesh, n_modes, element, shift)
        result = finalize(raw, mesh, n_modes, method, element, accuracy, lam)
    if prestressed:  # the numbers are right for the model: is the model right?
        warn_if_outside(mesh, gravity, base_rate, element)
    return result


#: Meshes of recently solved Manipulators, by value (a Manipulator is immutable): repeated
#: solves of one model skip the meshing, and its mesh keeps its cached index arrays.
_MESHES: OrderedDict = OrderedDict()
MESH_CACHE_SIZE = 32


def clear_caches() -> None:
    """Forget the cached meshes and their index arrays (a solve then starts cold)."""
    _MESHES.clear()
    clear_topologies()


def _cached_mesh(model, elements_per_arm, nodes) -> Mesh:
    """:func:`~flexarm.mesh.mesh_model`, with the memory guard before meshing, and the mesh
    of a Manipulator cached by its value (a Frame is mutable and is meshed every time)."""
    key = None
    if isinstance(model, Manipulator):
        # typed: 21.0 or True equal 21 or 1 as keys, but must still be refused by meshing
        key = (model, type(elements_per_arm), elements_per_arm, type(nodes), nodes)
        try:
            mesh = _MESHES.get(key)
        except TypeError:  # an unhashable field (a list where a tuple belongs): no cache
            key, mesh = None, None
        if mesh is not None:
            _MESHES.move_to_end(key)
            return mesh
    n_elements = element_count(model, elements_per_arm, nodes)
    guard_memory(
        "meshing (nodes, elements_per_arm)", MESH_BYTES_PER_ELEMENT * n_elements, n_elements
    )
    mesh = mesh_model(model, elements_per_arm, nodes)
    if key is not None:
        _MESHES[key] = mesh
        if len(_MESHES) > MESH_CACHE_SIZE:
            _MESHES.popitem(last=False)
    return mesh


def _shift_for(method: str, K, M, shift: float | None, mesh: Mesh) -> float:
    """The alpha of Eq. 24 to use: the user's, else automatic where the supports leave K
    singular (rigid-body modes, counted from the geometry: no pivot threshold decides it)."""
    if method == "eigh":
        return 0.0
    singular = topology(mesh).n_rigid > 0
    if shift is None:
        return eigen.auto_shift(K, M) if singular else 0.0
    if shift == 0.0 and singular:
        raise eigen.SingularStiffnessError(
            f"{eigen.SINGULAR_MESSAGE}: {free_motion_summary(mesh)}; pass shift=None for one"
        )
    return shift


__all__ = [
    "CALCULIX_RTOL",
    "EXACT_BOUND_RTOL",
    "MESH_CACHE_SIZE",
    "METHODS",
    "METHOD_REGISTRY",
    "Method",
    "OVERFLOW_MESSAGE",
    "PRESTRESS_METHODS",
    "PRESTRESS_UNSTABLE",
    "clear_caches",
    "fem_omega",
    "modal",
]
