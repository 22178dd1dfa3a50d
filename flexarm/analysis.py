"""``modal()``: the one-call modal analysis, and the registry of its methods.

Each method is a :class:`~flexarm.solvers.Solver` that turns a mesh into raw eigenpairs
(:class:`~flexarm.results.RawEigen`); every one of them then goes through the same
:func:`~flexarm.results.finalize` step, which verifies the rigid-body modes, sorts, normalises
signs and runs the solver's accuracy check. This module holds the registry (with the reference
solvers' checks, which solve the FEM again) and nothing branches on a method's name.
"""

from __future__ import annotations

import warnings
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any, Literal, overload

import numpy as np

from . import _validate as check
from ._memory import ALWAYS_FITS, dense_bytes, guard_memory, guard_mesh, mesh_advice, mesh_size
from ._threads import blas_context
from .cantilever import Relative
from .dense import clear_topologies, topology
from .diagnosis import calculix_advice, exact_advice
from .element_types import ELEMENTS, element_type
from .mesh import Mesh, element_count, mesh_model
from .model import Manipulator
from .out_of_plane import OUT_OF_PLANE_ELEMENT, OutOfPlaneResult, out_of_plane_mesh
from .prestress import (
    check_buckling,
    factor_text,
    prestress_inputs,
    prestress_matrix,
    prestress_source,
)
from .references import calculix, exact, opensees, wittrick_williams
from .references.exact_buckling import exact_buckling_factor
from .references.prestressed_exact import exact_prestressed
from .results import (
    RAYLEIGH,
    AccuracyCheck,
    AccuracyWarning,
    ModalResult,
    SolverCheckError,
    finalize,
)
from .size_rule import BySize
from .solvers import (
    PRESTRESS_UNSTABLE,
    Cholesky,
    Eigh,
    Prestress,
    ReferenceSolver,
    Solver,
    Sparse,
)
from .spectrum import PLANES, PlaneSpectrum
from .validity import warn_if_outside

#: CalculiX's 3-D shear-flexible model may differ from flexarm's Timoshenko FEM by this much
#: (relative) before modal() warns: it is another discretization, not round-off.
CALCULIX_RTOL = 0.05
#: An exact frequency may exceed the FEM's on the same mesh (an upper bound, Rayleigh-Ritz)
#: by this much: the FEM's own round-off on fine meshes.
EXACT_BOUND_RTOL = 1e-7


def _fem_omega(result: ModalResult, element: str | None = None) -> np.ndarray:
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
            fem = _same_fem(result).omega
    except (AccuracyWarning, SolverCheckError, np.linalg.LinAlgError):
        return miscount
    with np.errstate(divide="ignore", invalid="ignore"):
        excess = np.where(fem > 0, result.omega / fem - 1.0, 0.0)
    return np.maximum(miscount, np.clip(excess, 0.0, None) * (excess > EXACT_BOUND_RTOL))


def _same_fem(result: ModalResult) -> ModalResult:
    """The FEM of the problem ``result`` solved (out of the plane: the grillage element)."""
    if result.mesh.plane == "out":
        return modal(result.mesh, n_modes=result.n_modes, plane="out")
    return modal(result.mesh, n_modes=result.n_modes, element=result.element)


def _calculix_agreement(result: ModalResult) -> np.ndarray:
    """distance to flexarm's Timoshenko FEM on the same mesh"""
    fem = _fem_omega(result, "timoshenko")
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(fem > 0, np.abs(result.omega / fem - 1.0), 0.0)


@dataclass(frozen=True)
class ExactSolver(ReferenceSolver):
    """The exact reference: unstressed, the dynamic stiffness of the members; under a
    prestress, their power-series solution in the same static state
    (:mod:`~flexarm.references.prestressed_exact`), whose check is the Wittrick-Williams count
    and the prestressed FEM upper bound, and its own exact buckling factor."""

    takes_prestress = True
    out_of_plane = True
    buckling_digits = 10  # bisected to 1e-12 (exact_buckling.BUCKLING_RTOL)

    def solve(self, mesh, n_modes, element, shift, prestress: Prestress | None = None):
        if prestress is None:
            return super().solve(mesh, n_modes, element, shift)
        fem_prestress = Prestress(prestress.matrix, unstable=prestress.unstable)

        def fem(mesh, n_modes, element, shift):
            return Cholesky().solve(mesh, n_modes, element, shift, fem_prestress)

        g, rate = prestress.gravity, prestress.base_rate
        solve, prestress.state["check"] = exact_prestressed(mesh, g, rate, element, fem)
        return solve(mesh, n_modes, element, shift)

    def accuracy(self, prestress: Prestress | None = None) -> AccuracyCheck:
        return self.check if prestress is None else prestress.state["check"]

    def buckling_factor(self, mesh, P, element, gravity: float, base_rate: float) -> float:
        """The exact lambda_cr (:mod:`~flexarm.references.exact_buckling`), its bracket
        started from the FEM's on the same mesh (an upper bound)."""
        fem = super().buckling_factor(mesh, P, element, gravity, base_rate)
        return exact_buckling_factor(mesh, gravity, base_rate, element, fem)


#: Every method of :func:`modal`, by name.
METHOD_REGISTRY: dict[str, Solver] = {
    "cholesky": Cholesky(),
    "eigh": Eigh(),
    "sparse": Sparse(),
    "exact": ExactSolver(
        exact.modal_exact,
        AccuracyCheck(
            "the Wittrick-Williams count and the FEM upper bound", _exact_check, 0.0, exact_advice
        ),
        "dynamic stiffness and the Wittrick-Williams count",
        mesh_vectors=False,
    ),
    "opensees": ReferenceSolver(
        opensees.modal_opensees, RAYLEIGH, "OpenSeesPy, same mesh", bytes_needed=dense_bytes
    ),
    "calculix": ReferenceSolver(
        calculix.modal_calculix,
        AccuracyCheck(
            "agreement with the Timoshenko FEM",
            _calculix_agreement,
            CALCULIX_RTOL,
            calculix_advice,
        ),
        "CalculiX 3-D beam model (in-plane modes)",
    ),
    "relative": Relative(),
}
#: The default: dense Cholesky on small meshes, relative coordinates (or Lanczos) on large.
METHOD_REGISTRY = {
    "auto": BySize(METHOD_REGISTRY, "cholesky", ("relative", "sparse")),
    **METHOD_REGISTRY,
}
METHODS = tuple(METHOD_REGISTRY)
#: The methods that take ``gravity`` and ``base_rate`` (they solve K + K_G).
PRESTRESS_METHODS = tuple(name for name, s in METHOD_REGISTRY.items() if s.takes_prestress)


# fmt: off
@overload
def modal(model, elements_per_arm: int | None = ..., nodes: int | None = ..., n_modes: int = ...,
          method: str = ..., element: str = ..., shift: float | None = ..., gravity: float = ...,
          base_rate: float = ..., plane: Literal["in", "out"] = ...) -> ModalResult: ...
@overload
def modal(model, elements_per_arm: int | None = ..., nodes: int | None = ..., n_modes: int = ...,
          method: str = ..., element: str = ..., shift: float | None = ..., gravity: float = ...,
          base_rate: float = ..., *, plane: Literal["both"]) -> PlaneSpectrum: ...
@overload
def modal(model, elements_per_arm: int | None = ..., nodes: int | None = ..., n_modes: int = ...,
          method: str = ..., element: str = ..., shift: float | None = ..., gravity: float = ...,
          base_rate: float = ..., *, plane: str) -> Any: ...
# fmt: on


def modal(
    model,
    elements_per_arm: int | None = None,
    nodes: int | None = None,
    n_modes: int = 6,
    method: str = "auto",
    element: str = "euler-bernoulli",
    shift: float | None = None,
    gravity: float = 0.0,
    base_rate: float = 0.0,
    plane: str = "in",
) -> ModalResult | PlaneSpectrum:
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
        "auto" (default: "cholesky" up to :data:`~flexarm.size_rule.CROSSOVER_DOF` free DOF,
        above it "relative" where it applies, else "sparse"; the result names the one used),
        "cholesky" (the paper's Eq. 16-22), "eigh" (dense LAPACK), "sparse" (shift-invert
        Lanczos), "relative" (relative coordinates, :mod:`~flexarm.cantilever`), or a
        reference: "exact", "opensees", "calculix" (:data:`METHOD_REGISTRY`).
    element : {"euler-bernoulli", "timoshenko"}
    shift : float, optional
        The alpha of Eq. 24 for "cholesky" and "sparse". By default none if K is regular and
        :func:`~flexarm.eigen.auto_shift` if K is singular (pinned or free base); 0 forbids it.
    gravity : float
        Weight's acceleration (m/s^2) along -Y of the drawing, in the plane. If not 0, K
        becomes ``K + K_G(N)`` with N the static axial forces under the weight
        (:mod:`~flexarm.prestress`); needs a clamped base and method "cholesky", "eigh",
        "sparse" or "exact" (Euler-Bernoulli members,
        :mod:`~flexarm.references.prestressed_exact`). 0 (default): no prestress.
    base_rate : float
        Steady base rate Omega (rad/s) about the base: adds the centrifugal pair
        ``K_G(N_centrifugal) - Omega^2 M_t`` (no Coriolis); same methods and base as gravity.
        A static state outside the linear model warns (:func:`~flexarm.validity.warn_if_outside`).
    plane : {"in", "out", "both"}
        "in" (default: the paper's planar model, and every result as before): u, v, theta.
        "out": the decoupled out-of-plane problem, out-of-plane bending and torsion
        (:mod:`flexarm.out_of_plane`; needs each arm's ``inertia_out`` and
        ``torsion_constant``, no prestress, methods "cholesky", "eigh", "sparse" or "exact":
        :mod:`~flexarm.references.out_of_plane_exact`), an
        :class:`~flexarm.out_of_plane.OutOfPlaneResult`. "both": the two merged, a
        :class:`~flexarm.spectrum.PlaneSpectrum` with each mode's ``plane``.

    A Frame with static nodal loads (:meth:`~flexarm.structure.Frame.add_load`), or a
    Manipulator with a ``tip_load``, is always solved prestressed by them, with no switch: the
    loads are part of the model, like its masses. ``gravity`` and ``base_rate`` add their
    loads to the same static state, and with both 0 the prestress is the loads' alone. The
    same methods and supports apply. A prestressed result's ``buckling_factor`` is the FEM's
    on the mesh, and with method "exact" the exact one
    (:mod:`~flexarm.references.exact_buckling`).

    A Manipulator's mesh is cached by value (:data:`MESH_CACHE_SIZE` models), and each mesh
    keeps its index arrays (:mod:`flexarm.dense`); up to :data:`~flexarm.dense.DENSE_DOF` free
    DOF "cholesky" and "eigh" assemble dense matrices (once per mesh and element), and BLAS
    runs on one thread up to :data:`~flexarm._threads.SINGLE_THREAD_DOF` (untouched up to
    :data:`~flexarm._threads.SERIAL_DOF` on OpenBLAS, which is serial there).
    ``result.K`` and ``result.M`` are then built when first asked for.

    >>> r = modal(paper_manipulator(base="pinned"), nodes=9, n_modes=2)
    >>> r.shift > 0, r.n_rigid, float(r.omega[0])
    (True, 1, 0.0)
    """
    check.choice("plane", plane, PLANES)
    if plane == "both":
        args = (elements_per_arm, nodes, n_modes, method, element, shift, gravity, base_rate)
        return _both_planes(model, *args)
    check.choice("method", method, METHODS)
    check.choice("element", element, ELEMENTS)
    solver = METHOD_REGISTRY[method]
    mesh = _cached_mesh(model, elements_per_arm, nodes)
    if plane == "out":
        mesh, element = _out_of_plane(mesh, solver, method, element, gravity, base_rate)
    elif mesh.plane != "in":
        raise ValueError(f"model: an out-of-plane mesh is solved with plane='out', got {plane!r}")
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
    prestressed = bool(gravity or base_rate or mesh.loaded)
    method, solver = solver.resolve(method, mesh, prestressed, shift is not None)
    need = solver.memory(len(mesh.free_dofs), n_modes)
    n_free = len(mesh.free_dofs)
    if need > ALWAYS_FITS:
        what = f"method {method!r} {mesh_size(n_elements, n_free)}"
        guard_memory(what, need, mesh_advice(n_free))
    source = prestress_source(gravity, base_rate, mesh.loaded)
    if prestressed and not solver.takes_prestress:
        raise ValueError(
            f"{source}: method {method!r} has no prestress; use one of "
            + ", ".join(repr(m) for m in PRESTRESS_METHODS)
        )
    lam, prestress = None, None
    with blas_context(len(mesh.free_dofs)):
        if prestressed:
            P = prestress_matrix(mesh, gravity, base_rate, element)
            lam = solver.buckling_factor(mesh, P, element, gravity, base_rate)
            check_buckling(lam, gravity, base_rate, mesh.loaded)
            unstable = PRESTRESS_UNSTABLE.replace("gravity/base_rate", source, 1)
            unstable = f"{unstable} (λ_cr = {factor_text(lam)})"
            prestress = Prestress(P, gravity, base_rate, unstable)
        raw = solver.solve(mesh, n_modes, element, shift, prestress)
        result = finalize(raw, mesh, n_modes, method, element, solver.accuracy(prestress), lam)
    if prestressed:  # the numbers are right for the model: is the model right?
        warn_if_outside(mesh, gravity, base_rate, element)
    return OutOfPlaneResult.of(result) if plane == "out" else result


def _out_of_plane(mesh: Mesh, solver: Solver, method, element, gravity, base_rate):
    """The out-of-plane view of ``mesh`` and its element, or one ValueError line."""
    if not solver.out_of_plane:
        allowed = ", ".join(repr(n) for n, s in METHOD_REGISTRY.items() if s.out_of_plane)
        raise ValueError(
            f"method {method!r} has no out-of-plane model (plane='out'): use {allowed}"
        )
    if element_type(element).shear_flexible:  # the grillage bends by Euler-Bernoulli
        raise ValueError(
            f"element {element!r}: plane='out' bends members by Euler-Bernoulli (the grillage "
            f"element); use element={ELEMENTS[0]!r}"
        )
    gravity, base_rate = prestress_inputs(gravity, base_rate)
    if gravity or base_rate or mesh.loaded:
        source = prestress_source(gravity, base_rate, mesh.loaded)
        raise ValueError(f"{source}: plane='out' has no prestress (out-of-plane K_G): omit it")
    return out_of_plane_mesh(mesh), OUT_OF_PLANE_ELEMENT


def _both_planes(model, elements_per_arm, nodes, n_modes, *rest) -> PlaneSpectrum:
    """``plane="both"``: each plane's lowest modes (as many as it has), merged."""
    mesh = _cached_mesh(model, elements_per_arm, nodes)
    sizes = [len(mesh.free_dofs), len(out_of_plane_mesh(mesh).free_dofs)]
    n_modes = check.n_modes(n_modes, sum(sizes))
    results = [
        modal(mesh, None, None, min(n_modes, size), *rest, plane=plane)
        for plane, size in zip(("in", "out"), sizes, strict=True)
    ]
    return PlaneSpectrum(results[0], results[1], n_modes)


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
    guard_mesh(n_elements, "meshing (nodes, elements_per_arm)")
    mesh = mesh_model(model, elements_per_arm, nodes)
    if key is not None:
        _MESHES[key] = mesh
        if len(_MESHES) > MESH_CACHE_SIZE:
            _MESHES.popitem(last=False)
    return mesh


__all__ = [
    "CALCULIX_RTOL",
    "EXACT_BOUND_RTOL",
    "MESH_CACHE_SIZE",
    "METHODS",
    "METHOD_REGISTRY",
    "PRESTRESS_METHODS",
    "ExactSolver",
    "clear_caches",
    "modal",
]
