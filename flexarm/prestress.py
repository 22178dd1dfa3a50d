"""Prestress: the axial forces of the weight, of a steady base rate and of a Frame's nodal loads
(:meth:`~flexarm.structure.Frame.add_load`), the stiffness they add to a modal analysis
(``fa.modal(..., gravity=9.81, base_rate=...)``), and the distance to buckling.

The linearization about the static state keeps the undeformed geometry and adds

- ``K_G(N)`` (:func:`~flexarm.elements.geometric_stiffness_profile`) of the axial forces of
  ``K q = f`` under the weight (along -Y), the centrifugal load ``Omega^2 M_t r`` and the
  nodal loads, N varying along each element
  (:func:`~flexarm.assembly.axial_force_profile`), so the frequencies converge as h^4;
- with a base rate, the spin softening ``-Omega^2 M_t``
  (:func:`~flexarm.assembly.translational_mass_matrix`); Coriolis is left out (it needs a
  quadratic eigenproblem).

The buckling load factor is the smallest positive lambda with ``K + lambda P`` singular
(:func:`buckling_factor`); :func:`check_buckling` refuses a load at or past it and warns
within :data:`NEAR_BUCKLING` of it.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import spec
from .assembly import (
    apply_boundary_conditions,
    axial_force_profile,
    axial_forces,
    geometric_stiffness_matrix,
    global_matrices,
    rigid_translation,
    translational_mass_matrix,
)
from .dense import DENSE_DOF
from .mesh import Mesh
from .results import AccuracyCheck, ModalResult, energy_omega_squared
from .spec import STANDARD_GRAVITY
from .statics import static_deflection

#: Within this load factor of buckling (lambda_cr below it) a prestressed solve warns.
NEAR_BUCKLING = 1.1


class BucklingWarning(UserWarning):
    """The prestress is within :data:`NEAR_BUCKLING` of a buckling load: the frequencies are
    right for the model but very sensitive to the load."""


def _prestress_field(
    mesh: Mesh, gravity: float = STANDARD_GRAVITY, base_rate: float = 0.0
) -> np.ndarray:
    """The acceleration field (nodal values, all DOF) whose load ``M @ field`` is the
    prestress's: the weight ``(0, -g)`` and the centrifugal ``Omega^2 (x, y)`` about the base.
    Both are linear along each element (exact in its shape functions)."""
    field = rigid_translation(mesh, (0.0, -gravity))
    if base_rate:
        r = np.zeros((mesh.n_nodes, 3))
        r[:, :2] = mesh.coords
        field = field + base_rate**2 * r.ravel()
    return field


def prestress_axial_profile(
    mesh: Mesh,
    gravity: float = STANDARD_GRAVITY,
    base_rate: float = 0.0,
    element: str = "euler-bernoulli",
) -> np.ndarray:
    """Static axial force (N, tension positive) at ``xi = 0, 1/2, 1`` of each element,
    (n_elements, 3), under the weight and the centrifugal load of a steady ``base_rate``
    (:func:`~flexarm.assembly.axial_force_profile`)."""
    q = static_deflection(mesh, gravity, base_rate, element)
    return axial_force_profile(mesh, q, _prestress_field(mesh, gravity, base_rate))


def prestress_axial_forces(
    mesh: Mesh,
    gravity: float = STANDARD_GRAVITY,
    base_rate: float = 0.0,
    element: str = "euler-bernoulli",
) -> np.ndarray:
    """Mean static axial force of each element (N, tension positive) under the weight (gravity
    along -Y) and the centrifugal load of a steady ``base_rate`` (rad/s) about the base.

    >>> from flexarm.mesh import mesh_model
    >>> mesh = mesh_model(paper_manipulator().with_angles((90.0, 0.0)), nodes=9)
    >>> bool(np.all(prestress_axial_forces(mesh) < 0))  # an upright arm is in compression
    True
    """
    q = static_deflection(mesh, gravity, base_rate, element)
    return axial_forces(mesh, q)


def prestress_matrix(
    mesh: Mesh,
    gravity: float = STANDARD_GRAVITY,
    base_rate: float = 0.0,
    element: str = "euler-bernoulli",
) -> sp.csr_matrix:
    """What the prestress adds to K (global, all DOF): ``K_G(N(x)) - base_rate^2 M_t``."""
    P = geometric_stiffness_matrix(
        mesh, prestress_axial_profile(mesh, gravity, base_rate, element)
    )
    if base_rate:
        P = (P - base_rate**2 * translational_mass_matrix(mesh)).tocsr()
    return P


def buckling_factor(mesh: Mesh, P, element: str = "euler-bernoulli") -> float:
    """The load factor lambda_cr at which the prestress P (:func:`prestress_matrix`, all DOF)
    buckles the mesh: the smallest positive lambda with ``K + lambda P`` singular, i.e. of the
    generalized eigenproblem ``K phi = -lambda P phi`` (inf if no multiple of the load
    buckles it: tension everywhere). It converges as h^4 from above (Rayleigh-Ritz).

    >>> from flexarm.mesh import mesh_model
    >>> mesh = mesh_model(paper_manipulator().with_angles((90.0, 0.0)), nodes=9)
    >>> bool(buckling_factor(mesh, prestress_matrix(mesh)) > 100)  # Table I arm up: far
    True
    """
    K_full, _ = global_matrices(mesh, element)
    K, Pr = apply_boundary_conditions(K_full, sp.csr_matrix(P), mesh)
    return _reduced_buckling_factor(K, Pr)


#: A top eigenvalue ``mu = 1 / lambda`` below this fraction of the largest ``|P_ii / K_ii|``
#: (a lower bound of the spectrum's extent) is round-off: no multiple of the load buckles the
#: model, lambda_cr is inf.
ROUND_OFF_MU = 1e-10


def _reduced_buckling_factor(K, P) -> float:
    """lambda_cr of :func:`buckling_factor` on matrices already reduced to the free DOF (K
    positive definite; dense or sparse): ``1 / mu_max`` of ``-P phi = mu K phi``, inf if
    mu_max is round-off (:data:`ROUND_OFF_MU`). Dense LAPACK up to
    :data:`~flexarm.dense.DENSE_DOF` free DOF, else Lanczos (ARPACK) on ``K^-1 (-P)``."""
    n = K.shape[0]
    scale = float(np.max(np.abs(P.diagonal() / K.diagonal()), initial=0.0))
    if n <= DENSE_DOF:
        Kd, Pd = (A.toarray() if sp.issparse(A) else np.asarray(A) for A in (K, P))
        top = la.eigh(-Pd, Kd, eigvals_only=True, subset_by_index=[n - 1, n - 1])[0]
    else:
        top = _sparse_top(sp.csr_matrix(K), sp.csr_matrix(P))
    if not top > ROUND_OFF_MU * scale:
        return float("inf")
    return float(1.0 / top)


def _sparse_top(K, P) -> float:
    """The top of ``-P phi = mu K phi`` by Lanczos. If Lanczos does not converge, the top is
    a cluster of round-off about 0 (no buckling): the inertia of ``K + NEAR_BUCKLING P`` (the
    pivots of its symmetric LU) must confirm it (0 is returned), else it raises."""
    lu = spla.splu(sp.csc_matrix(K))
    Kinv = spla.LinearOperator(K.shape, matvec=lu.solve, dtype=float)
    try:
        mu = spla.eigsh(-P, k=1, M=K, Minv=Kinv, which="LA", ncv=20, maxiter=400, tol=1e-12)
        return float(mu[0][0])
    except spla.ArpackNoConvergence:
        shifted = spla.splu(
            sp.csc_matrix(K + NEAR_BUCKLING * P),
            permc_spec="MMD_AT_PLUS_A",
            diag_pivot_thresh=0.0,
            options=dict(SymmetricMode=True),
        )
        if np.any(shifted.U.diagonal() <= 0):
            raise np.linalg.LinAlgError(
                "gravity/base_rate: Lanczos did not resolve the buckling factor of this mesh "
                "and K + K_G is near singular: use a coarser mesh"
            ) from None
        return 0.0


def _loads_named(gravity: float, base_rate: float, loaded: bool = False) -> str:
    """What prestresses the model, in words (for the messages of :func:`check_buckling`)."""
    parts = (["its own weight"] if gravity else []) + (
        ["the centrifugal load of its base rate"] if base_rate else []
    )
    parts += ["its nodal loads"] if loaded else []
    return " and ".join(parts) or "its loads"


def prestress_source(gravity: float, base_rate: float, loaded: bool = False) -> str:
    """The inputs a prestress message names first: ``gravity/base_rate``, with the nodal loads
    of :meth:`~flexarm.structure.Frame.add_load` ``loads`` (alone) or ``.../loads``."""
    if not loaded:
        return "gravity/base_rate"
    return "gravity/base_rate/loads" if gravity or base_rate else "loads"


def factor_text(lam: float) -> str:
    """lambda_cr with the digits that tell it from 1."""
    digits = 3
    while digits < 12 and lam != 1.0 and float(f"{lam:.{digits}g}") == 1.0:
        digits += 1
    return f"{lam:.{digits}g}"


def _buckling_message(lam: float, loads: str, source: str = "gravity/base_rate") -> str:
    """The one line that refuses a load at or past buckling."""
    return (
        f"{source}: the model buckles under {loads}: λ_cr = {factor_text(lam)} "
        "< 1 (K + K_G is not positive definite; its frequencies do not exist)"
    )


def check_buckling(lam: float, gravity: float, base_rate: float, loaded: bool = False) -> None:
    """Refuse (ValueError) a prestress at or past buckling (``lambda_cr <= 1``); warn
    (:class:`BucklingWarning`) within :data:`NEAR_BUCKLING` of it."""
    loads = _loads_named(gravity, base_rate, loaded)
    source = prestress_source(gravity, base_rate, loaded)
    if lam <= 1.0:
        raise ValueError(_buckling_message(lam, loads, source))
    if lam < NEAR_BUCKLING:
        warnings.warn(
            BucklingWarning(
                f"{source}: the model is within {NEAR_BUCKLING - 1:.0%} of buckling "
                f"under {loads}: λ_cr = {factor_text(lam)} (its lowest frequencies fall "
                "to 0 as the load approaches lambda_cr times itself)"
            ),
            stacklevel=3,
        )


def prestress_inputs(gravity, base_rate) -> tuple[float, float]:
    """``gravity`` (m/s^2) and ``base_rate`` (rad/s) checked finite, as floats."""
    return spec.check("gravity", gravity), spec.check("base_rate", base_rate)


def prestressed_rayleigh(P) -> AccuracyCheck:
    """The Rayleigh check of a prestressed solve: each omega against
    ``(2 U + q^T P q) / (q^T M q)``, U the elements' strain energy
    (:func:`~flexarm.results.energy_omega_squared`) and P the :func:`prestress_matrix`."""

    def estimate(result: ModalResult) -> np.ndarray:
        if result.modes is None:
            raise ValueError(f"method {result.method!r} gives no mode shapes")
        q = result.modes
        mass = np.einsum("im,im->m", q, result.M @ q)
        # result.K is K + P: the elastic quotient needs the unstressed element energies
        rq = energy_omega_squared(result.mesh, result.element, q, result.M)
        rq = rq + np.einsum("im,im->m", q, P @ q) / mass
        exact = np.sqrt(np.clip(rq, 0.0, None))
        with np.errstate(divide="ignore", invalid="ignore"):
            err = np.abs(result.omega - exact) / exact
        err[: result.n_rigid] = 0.0
        return np.where(np.isfinite(err), err, 1.0)

    return AccuracyCheck("the prestressed element-energy Rayleigh quotient", estimate)


__all__ = [
    "BucklingWarning",
    "NEAR_BUCKLING",
    "ROUND_OFF_MU",
    "buckling_factor",
    "check_buckling",
    "factor_text",
    "prestress_axial_forces",
    "prestress_axial_profile",
    "prestress_inputs",
    "prestress_matrix",
    "prestress_source",
    "prestressed_rayleigh",
]
