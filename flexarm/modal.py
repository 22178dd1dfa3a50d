"""``modal()``: the one-call modal analysis, and its :class:`ModalResult`."""

from __future__ import annotations

import dataclasses
import importlib
import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import pandas as pd
import scipy.sparse.linalg as spla

from . import _validate as check
from . import eigen
from .assembly import apply_boundary_conditions, global_matrices, local_element_matrices
from .elements import ELEMENTS
from .mesh import Mesh, mesh_model, rigid_body_count

#: Finite-element solvers of the assembled K, M.
FEM_METHODS = ("cholesky", "eigh", "sparse")
#: Independent reference solutions, ``name -> "module:function"`` taking
#: ``(mesh, n_modes, element)`` and returning ``(omega_squared, modes or None)``.
REFERENCE_METHODS: dict[str, str] = {
    "opensees": "flexarm.references.opensees:modal_opensees",
    "calculix": "flexarm.references.calculix:modal_calculix",
    "exact": "flexarm.references.exact:modal_exact",
}
METHODS = FEM_METHODS + tuple(REFERENCE_METHODS)
#: modal() warns (AccuracyWarning) when a frequency's estimated relative error exceeds this.
ACCURACY_RTOL = 1e-6


class AccuracyWarning(UserWarning):
    """Round-off has swamped some computed frequencies (a very fine mesh, or a solver that
    loses the low modes): the warning names the mesh and the estimated relative error."""


@dataclass(frozen=True, eq=False)
class ModalResult:
    """Frequencies and mode shapes of one modal analysis.

    ``modes`` holds one mode per column in global DOF order (node k: u, v, theta at rows
    3k..3k+2, zeros at supported DOF), normalized so that ``modes.T @ M @ modes = I``.
    """

    omega_squared: np.ndarray
    modes: np.ndarray | None
    mesh: Mesh
    method: str
    element: str
    shift: float = 0.0
    K: object = field(default=None, repr=False)
    M: object = field(default=None, repr=False)
    #: Estimated relative error of each omega (see :func:`energy_omega_squared`), or None.
    error_estimate: np.ndarray | None = field(default=None, repr=False)

    @property
    def omega(self) -> np.ndarray:
        """Angular frequencies (rad/s), ascending; rigid-body modes give exactly 0, never NaN.

        The supports leave :attr:`n_rigid` rigid-body modes (counted from the geometry, see
        :func:`~flexarm.mesh.rigid_body_count`); they are the lowest, and their computed
        omega^2, round-off of either sign, is reported as 0.
        """
        w2 = np.array(self.omega_squared, dtype=float)
        w2[: self.n_rigid] = 0.0
        return np.sqrt(np.clip(w2, 0.0, None))

    @cached_property
    def n_rigid(self) -> int:
        """Number of rigid-body (zero-frequency) modes among the computed ones."""
        return min(rigid_body_count(self.mesh), self.n_modes)

    @property
    def hz(self) -> np.ndarray:
        """Frequencies in Hz, ``omega / (2 pi)``."""
        return self.omega / (2.0 * np.pi)

    @property
    def n_modes(self) -> int:
        return len(self.omega_squared)

    @property
    def n_nodes(self) -> int:
        return self.mesh.n_nodes

    @property
    def n_dof(self) -> int:
        """Number of DOF of the mesh, supported ones included (3 per node)."""
        return self.mesh.n_dof

    @property
    def n_free_dof(self) -> int:
        return len(self.mesh.free_dofs)

    def nodal(self, mode: int) -> np.ndarray:
        """Nodal (u, v, theta) of mode ``mode`` (0-based) in global X-Y, shape (n_nodes, 3)."""
        self._check_mode(mode)
        return self.modes[:, mode].reshape(-1, 3)

    def residuals(self) -> np.ndarray:
        """Backward error of each mode, ``||K q - w2 M q|| / ((||K|| + |w2| ||M||) ||q||)``.

        Norms are 1-norms of the reduced matrices and 2-norms of vectors; a value near machine
        precision means the mode solves a problem within round-off of the given one.
        """
        if self.modes is None or self.K is None:
            raise ValueError(f"method {self.method!r} assembles no K and M: no residual to check")
        K, M = apply_boundary_conditions(self.K, self.M, self.mesh)
        q = self.modes[self.mesh.free_dofs]
        w2 = self.omega_squared
        r = np.linalg.norm(K @ q - (M @ q) * w2, axis=0)
        scale = (spla.norm(K, 1) + np.abs(w2) * spla.norm(M, 1)) * np.linalg.norm(q, axis=0)
        return r / scale

    def table(self) -> pd.DataFrame:
        """The frequencies as a table: mode (1-based), omega (rad/s), f (Hz)."""
        return pd.DataFrame(
            {"mode": np.arange(1, self.n_modes + 1), "omega_rad_s": self.omega, "freq_hz": self.hz}
        ).set_index("mode")

    def _check_mode(self, mode):
        if self.modes is None:
            raise ValueError(f"method {self.method!r} gives frequencies only, no mode shapes")
        if isinstance(mode, bool) or not isinstance(mode, int | np.integer):
            raise ValueError(f"mode must be an int (0-based), got {mode!r}")
        if not 0 <= mode < self.n_modes:
            raise ValueError(f"mode must be in [0, {self.n_modes - 1}] (0-based), got {mode}")


def modal(
    model,
    elements_per_arm: int | None = None,
    nodes: int | None = None,
    n_modes: int = 6,
    method: str = "cholesky",
    element: str = "euler-bernoulli",
    shift: float | None = None,
) -> ModalResult:
    """Modal analysis of a :class:`~flexarm.Manipulator` or a :class:`~flexarm.Frame`.

    Parameters
    ----------
    model : Manipulator or Frame
    elements_per_arm, nodes : int, optional
        Mesh size of a Manipulator: ``nodes = n_arms * elements_per_arm + 1`` (default 10
        elements per arm: the paper's 21-node model for two arms).
    n_modes : int
        Number of lowest modes.
    method : str
        "cholesky" (the paper's Eq. 16-22), "eigh" (dense LAPACK) or "sparse" (shift-invert
        Lanczos), or a reference method from :data:`REFERENCE_METHODS`.
    element : {"euler-bernoulli", "timoshenko"}
    shift : float, optional
        The alpha of Eq. 24 for "cholesky" and "sparse". By default none if K is regular and
        :func:`~flexarm.eigen.auto_shift` if K is singular (pinned or free base); 0 forbids it.

    >>> r = modal(paper_manipulator(base="pinned"), nodes=9, n_modes=2)
    >>> r.shift > 0, bool(r.omega[0] < 1e-3)
    (True, True)
    """
    check.choice("method", method, METHODS)
    check.choice("element", element, ELEMENTS)
    mesh = mesh_model(model, elements_per_arm, nodes)
    n_free = len(mesh.free_dofs)
    n_modes = check.positive_int("n_modes", n_modes)
    if n_modes > n_free:
        raise ValueError(
            f"n_modes must be at most the number of free DOF ({n_free}) of this mesh, "
            f"got {n_modes}"
        )
    if shift is not None:
        shift = check.non_negative("shift", shift, "rad^2/s^2")
    if method in REFERENCE_METHODS:
        module, name = REFERENCE_METHODS[method].split(":")
        solver = getattr(importlib.import_module(module), name)
        w2, modes = solver(mesh, n_modes, element)
        return ModalResult(np.asarray(w2, dtype=float), modes, mesh, method, element)
    K_full, M_full = global_matrices(mesh, element)
    K, M = apply_boundary_conditions(K_full, M_full, mesh)
    alpha = _shift_for(method, K, M, shift)
    if method == "cholesky":
        w2, q = eigen.solve_cholesky_reduction(K, M, n_modes, alpha)
    elif method == "eigh":
        w2, q = eigen.solve_eigh(K, M, n_modes)
    else:
        w2, q = eigen.solve_sparse(K, M, n_modes, alpha)
    modes = np.zeros((mesh.n_dof, n_modes))
    modes[mesh.free_dofs] = _fix_signs(q)
    result = ModalResult(w2, modes, mesh, method, element, alpha, K_full, M_full)
    estimate = relative_error_estimate(result)
    _warn_if_inaccurate(result, estimate)
    return dataclasses.replace(result, error_estimate=estimate)


def energy_omega_squared(mesh: Mesh, element: str, modes: np.ndarray, M) -> np.ndarray:
    """Rayleigh quotients ``2 U / (q^T M q)`` of the modes, the strain energy U summed over
    elements in relative (cantilever) coordinates.

    In local axes element e's far node moves by ``d = q2 - A q1`` relative to the rigid motion
    ``A q1 = (u1, v1 + L theta1, theta1)`` of its near node, and its energy is exactly
    ``d^T Ke[3:, 3:] d / 2`` (Ke annihilates rigid motion). Forming d first keeps the large
    stiffness entries of a fine mesh from multiplying the nearly equal displacements of
    neighbouring nodes, so the quotient keeps ~1e-12 accuracy where ``q^T K q`` and the
    solvers' own eigenvalues lose many digits; and it is second-order accurate in the mode.
    """
    from .elements import rotation

    k, _ = local_element_matrices(mesh, element)
    q = rotation(mesh.beta) @ modes[mesh.element_dofs]  # (n_el, 6, n_modes), local axes
    d = q[:, 3:] - q[:, :3]
    d[:, 1] -= mesh.length[:, None] * q[:, 2]
    energy = np.einsum("eim,eij,ejm->m", d, k[:, 3:, 3:], d)
    return energy / np.einsum("im,im->m", modes, M @ modes)


def relative_error_estimate(result: ModalResult) -> np.ndarray:
    """Estimated relative error of each computed omega: its distance to the element-energy
    Rayleigh quotient (:func:`energy_omega_squared`), relative to the latter.

    The rigid-body modes (:attr:`ModalResult.n_rigid`, counted from the supports) are exact
    zeros and get 0; a quotient that cannot be formed counts as the whole frequency lost (1).
    """
    rq = energy_omega_squared(result.mesh, result.element, result.modes, result.M)
    exact = np.sqrt(np.clip(rq, 0.0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        err = np.abs(result.omega - exact) / exact
    err[: result.n_rigid] = 0.0
    return np.where(np.isfinite(err), err, 1.0)


def _warn_if_inaccurate(result: ModalResult, estimate: np.ndarray) -> None:
    """Warn with an AccuracyWarning if any estimated relative error exceeds ACCURACY_RTOL."""
    worst = int(np.argmax(estimate))
    if estimate[worst] <= ACCURACY_RTOL:
        return
    mesh = result.mesh
    rq = energy_omega_squared(mesh, result.element, result.modes[:, [worst]], result.M)[0]
    warnings.warn(
        AccuracyWarning(
            f"round-off swamps omega{worst + 1} of this mesh ({mesh.n_elements} elements, "
            f"{len(mesh.free_dofs)} free DOF, method {result.method!r}): estimated relative "
            f"error {estimate[worst]:.1e} (omega = {result.omega[worst]:.6g} rad/s, the "
            f"strain-energy Rayleigh quotient gives {np.sqrt(max(rq, 0.0)):.6g}); use a "
            "coarser mesh (the elements converge as h^4), method 'cholesky', or fa.sweep "
            "for a manipulator (accurate at any mesh size)"
        ),
        stacklevel=3,
    )


def _shift_for(method, K, M, shift):
    """The alpha of Eq. 24 to use: the user's, else automatic where K is singular."""
    if method == "eigh":
        return 0.0
    if shift is None:
        return eigen.auto_shift(K, M) if eigen.is_singular(K) else 0.0
    if shift == 0.0 and eigen.is_singular(K):
        raise eigen.SingularStiffnessError(eigen._SINGULAR_MESSAGE + "; pass shift=None for one")
    return shift


def _fix_signs(q: np.ndarray) -> np.ndarray:
    """Make the largest entry of each mode positive, so results do not depend on the solver."""
    idx = np.argmax(np.abs(q), axis=0)
    return q * np.sign(q[idx, np.arange(q.shape[1])])
