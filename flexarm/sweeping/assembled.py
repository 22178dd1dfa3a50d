"""fa.sweep where the chain operator does not apply: under a prestress (``gravity``,
``base_rate``) and out of the plane (``plane="out"``, :mod:`flexarm.out_of_plane`).

Each configuration is solved by dense LAPACK (``eigh`` of the pair ``K + K_G``, M on the free
DOF), and what configurations share is computed once:

* theta1 turns the whole robot. Out of the plane, and under a base rate alone, it changes no
  frequency: configurations with the same theta2.. are one :class:`Group`, solved once. Under
  gravity it turns the weight in the robot's axes. The static state is linear in the load, so
  in the axes of the robot at theta1 = 0 the prestress is
  ``P(theta1) = -g sin(theta1) P_X - g cos(theta1) P_Y + P_rate``, with ``P_X``, ``P_Y`` those
  of a unit acceleration along the robot's X and Y and ``P_rate`` the base rate's
  (:mod:`flexarm.prestress`: ``K_G(N(x))``, and ``-Omega^2 M_t``). A group costs one mesh, one
  factorization of K and three static solves; each theta1 one dense ``eigh``.
* every frequency is checked like :func:`flexarm.modal`'s: the element-energy Rayleigh quotient
  of its vector (plus ``q^T P q``, :func:`~flexarm.prestress.prestressed_rayleigh`) must agree
  within :data:`~flexarm.results.ACCURACY_RTOL`. A configuration that fails it, whose
  ``K + P`` is not positive definite (buckled) or within
  :data:`~flexarm.prestress.NEAR_BUCKLING` of it, or whose K is singular (a free base), is
  solved by :func:`flexarm.modal` itself, which then answers, warns or refuses as it does
  alone; a static state near the limits of the linear model is handed to
  :func:`~flexarm.validity.warn_if_outside` on that configuration's own mesh.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg as la

from .. import _validate as check
from .._memory import guard_memory
from .._threads import single_blas_thread
from ..analysis import modal
from ..assembly import (
    apply_boundary_conditions,
    axial_force_profile,
    axial_forces,
    centrifugal_load,
    geometric_stiffness_matrix,
    global_matrices,
    rigid_translation,
    translational_mass_matrix,
)
from ..element_types import ELEMENTS, element_type
from ..mesh import mesh_model
from ..model import Manipulator
from ..out_of_plane import OUT_OF_PLANE_ELEMENT, out_of_plane_mesh
from ..prestress import NEAR_BUCKLING, prestress_inputs
from ..results import ACCURACY_RTOL, energy_omega_squared
from ..spectrum import PLANES
from ..validity import SMALL_AXIAL_STRAIN, SMALL_DEFLECTION, warn_if_outside

#: A static state within this factor of a limit of :mod:`flexarm.validity` is checked there.
NEAR_LIMIT = 0.99
#: Dense n x n matrices a group holds at once (K, M, three prestresses, a sum, its factors).
DENSE_MATRICES = 10
#: Matrices whose half-bandwidth is at most this share of their size (a chain's: 5 of 3 per
#: node) are factored banded and solved by subspace iteration, else by dense LAPACK.
BAND_SHARE = 0.25
#: Guard vectors of the subspace iteration, the most iterations, and the relative change of
#: the wanted Ritz values at which it stops (then the dense solve of Eq. 20-22 takes over).
SUBSPACE_GUARD = 4
MAX_ITERATIONS = 40
SUBSPACE_RTOL = 1e-12


class Group:
    """The configurations that share theta2..: the robot's mesh at theta1 = 0 (its
    out-of-plane view for ``plane="out"``), K and M on its free DOF (dense) and K's Cholesky
    factor (None if K is singular)."""

    def __init__(self, robot: Manipulator, n: int, element: str, plane: str):
        mesh = mesh_model(robot, n)
        if plane == "out":
            mesh, element = out_of_plane_mesh(mesh), OUT_OF_PLANE_ELEMENT
        self.robot, self.n, self.mesh, self.element = robot, n, mesh, element
        K, self.M_full = global_matrices(mesh, element)
        self.free = mesh.free_dofs
        self.K, self.M = (
            np.asarray(a.toarray()) for a in apply_boundary_conditions(K, self.M_full, mesh)
        )
        try:
            self.factor = la.cho_factor(self.K, lower=True)
        except la.LinAlgError:
            self.factor = None
        rows, cols = np.nonzero((self.K != 0) | (self.M != 0))  # a chain: a narrow band
        band = int(np.abs(rows - cols).max(initial=0))
        self.band = band if band <= BAND_SHARE * len(self.K) else None
        self.start: np.ndarray | None = None  # the last subspace: the next theta1's start

    def full(self, x: np.ndarray) -> np.ndarray:
        """Vectors on the free DOF as vectors on all DOF (zeros at the supports)."""
        q = np.zeros((self.mesh.n_dof, *x.shape[1:]))
        q[self.free] = x
        return q

    def prestresses(self, base_rate: float):
        """``(P, q, strain)`` of a unit acceleration along X, along Y and of the base rate
        (if not 0): the prestress on the free DOF (dense), the static deflection (all DOF) and
        each element's axial strain ``N / (E S)``."""
        mesh, M = self.mesh, self.M_full
        fields = [rigid_translation(mesh, (1.0, 0.0)), rigid_translation(mesh, (0.0, 1.0))]
        loads = [M @ f for f in fields]
        if base_rate:
            r = np.zeros((mesh.n_nodes, 3))
            r[:, :2] = mesh.coords
            fields.append(base_rate**2 * r.ravel())
            loads.append(centrifugal_load(mesh, translational_mass_matrix(mesh), base_rate))
        assert self.factor is not None  # a prestress needs a clamped base (checked first)
        out = []
        for field, load in zip(fields, loads, strict=True):
            q = self.full(la.cho_solve(self.factor, load[self.free]))
            P = geometric_stiffness_matrix(mesh, axial_force_profile(mesh, q, field))
            out.append([_free(P, self.free), q, axial_forces(mesh, q) / (mesh.E * mesh.area)])
        if base_rate:
            out[2][0] = out[2][0] - base_rate**2 * _free(
                translational_mass_matrix(mesh), self.free
            )
        return out

    def solve(self, n_modes: int, P: np.ndarray | None):
        """The ``n_modes`` lowest omega^2 of ``K + P`` (P None: of K) and M and the estimated
        relative error of each omega (the Rayleigh check's), or None if they do not pass
        (singular K, buckled or near it, the check failed)."""
        if self.factor is None:
            return None
        A = self.K if P is None else self.K + P
        try:  # K + lambda P positive definite at lambda = 1 and NEAR_BUCKLING
            if P is not None:
                _banded_cholesky(self.K + NEAR_BUCKLING * P, self.band)
            factor = _banded_cholesky(A, self.band)
        except la.LinAlgError:
            return None
        pairs = None if factor is None else self._subspace(factor, n_modes)
        if pairs is None:
            # the lowest modes as the largest mu = 1 / omega^2 of (M, K + P): the
            # well-conditioned reduction of Eq. 20-22 (the stiff matrix factored, not the mass)
            n = len(A)
            mu, x = la.eigh(self.M, A, subset_by_index=[n - n_modes, n - 1])
            pairs = 1.0 / mu[::-1], x[:, ::-1]
        w2, x = pairs
        q = self.full(x)
        rq = energy_omega_squared(self.mesh, self.element, q, self.M_full)
        if P is not None:
            rq = rq + np.einsum("im,im->m", x, P @ x) / np.einsum("im,im->m", x, self.M @ x)
        with np.errstate(divide="ignore", invalid="ignore"):
            error = np.abs(np.sqrt(np.clip(w2, 0.0, None)) / np.sqrt(rq) - 1.0)
        return (w2, error) if np.all(error <= ACCURACY_RTOL) else None

    def _subspace(self, factor: np.ndarray, k: int):
        """``(omega^2, vectors)`` of the ``k`` lowest modes by subspace iteration with
        :data:`SUBSPACE_GUARD` guard vectors, solving with the banded factor of ``K + P``,
        started from the last configuration's subspace (else a fixed random block); None if
        the Ritz values did not settle to :data:`SUBSPACE_RTOL` in :data:`MAX_ITERATIONS`."""
        n = len(self.M)
        p = min(n, k + SUBSPACE_GUARD)
        X = self.start
        if X is None or X.shape[1] != p:
            X = np.random.default_rng(1).standard_normal((n, p))  # fixed: deterministic
        previous = None
        for _ in range(MAX_ITERATIONS):
            MX = self.M @ X
            Y = la.cho_solve_banded((factor, False), MX)
            stiff, mass = Y.T @ MX, Y.T @ (self.M @ Y)  # Y^T (K + P) Y = Y^T M X
            w2, V = la.eigh(0.5 * (stiff + stiff.T), 0.5 * (mass + mass.T))
            X = Y @ V
            if previous is not None and np.all(
                np.abs(w2[:k] - previous) <= SUBSPACE_RTOL * w2[:k]
            ):
                self.start = X
                return w2[:k], X[:, :k] / np.sqrt(
                    np.einsum("ik,ik->k", X[:, :k], self.M @ X[:, :k])
                )
            previous = w2[:k]
        return None


def _banded_cholesky(A: np.ndarray, band: int | None) -> np.ndarray | None:
    """The upper banded Cholesky factor of A (half-bandwidth ``band``); with ``band`` None,
    A's dense factorization as the positive-definiteness test (None returned). Raises
    LinAlgError if A is not positive definite."""
    if band is None:
        la.cholesky(A, lower=True)
        return None
    ab = np.zeros((band + 1, len(A)))
    for d in range(band + 1):
        ab[band - d, d:] = np.diagonal(A, d)
    return la.cholesky_banded(ab, lower=False)


def _free(A, free: np.ndarray) -> np.ndarray:
    return np.asarray(A[free][:, free].toarray())


def sweep_assembled(
    manipulator: Manipulator,
    angles: np.ndarray,
    n: int,
    n_modes: int,
    element: str,
    gravity: float = 0.0,
    base_rate: float = 0.0,
    plane: str = "in",
    errors: bool = False,
):
    """omega (rad/s), shape (n_configs, n_modes), of ``manipulator`` at the configurations
    ``angles`` (deg, checked) on ``n`` elements per arm, under the prestress of ``gravity``
    (m/s^2, along -Y) and ``base_rate`` (rad/s), in plane ``"in"`` or ``"out"``; with
    ``errors``, ``(omega, error)``: each omega's estimated relative error as well."""
    solve_all: dict[str, Any] = {"elements_per_arm": n, "n_modes": n_modes, "element": element}
    solve_all.update(gravity=gravity, base_rate=base_rate, plane=plane)
    turning = bool(gravity)  # only the weight turns with theta1
    relative, inverse = np.unique(angles[:, 1:], axis=0, return_inverse=True)
    inverse = inverse.ravel()
    n_dof = 3.0 * (manipulator.n_arms * n + 1)  # before meshing: the dense matrices' size
    guard_memory(
        f"fa.sweep with a prestress or out of the plane ({n_dof:.0f} DOF, dense)",
        DENSE_MATRICES * 8.0 * n_dof**2,
        "use a smaller elements_per_arm (or nodes)",
    )
    first = manipulator.with_angles((0.0, *relative[0]))
    mesh = mesh_model(first, n)
    n_modes = check.n_modes(
        n_modes, len((out_of_plane_mesh(mesh) if plane == "out" else mesh).free_dofs)
    )
    if (gravity or base_rate) and not _clamped(mesh):
        modal(first, **solve_all)  # refuses a prestress off a clamped base, in its words
    omega, error = np.empty((len(angles), n_modes)), np.empty((len(angles), n_modes))
    with single_blas_thread():  # small dense matrices: BLAS threads only contend
        for j, rel in enumerate(relative):
            rows = np.flatnonzero(inverse == j)
            group = Group(manipulator.with_angles((0.0, *rel)), n, element, plane)
            theta1 = angles[rows, 0] if turning else np.zeros(len(rows))
            turns, back = np.unique(theta1, return_inverse=True)
            w2, e = _group_omega_squared(group, turns, n_modes, gravity, base_rate, solve_all)
            omega[rows] = np.sqrt(np.clip(w2, 0.0, None))[back.ravel()]
            error[rows] = e[back.ravel()]
    return (omega, error) if errors else omega


def _clamped(mesh) -> bool:
    """True if the mesh's supports hold the base node entirely (a static state exists)."""
    return bool(mesh.fixed.reshape(-1, 3)[0].all())


def _group_omega_squared(group: Group, turns, n_modes, gravity, base_rate, solve_all):
    """omega^2 (len(turns), n_modes) of one group at the theta1 ``turns`` (deg)."""
    w2, error = np.empty((len(turns), n_modes)), np.empty((len(turns), n_modes))
    prestressed = (gravity or base_rate) and group.factor is not None
    parts = group.prestresses(base_rate) if prestressed else None
    for i, t in enumerate(turns):
        P = None
        if parts is not None:
            c = (-gravity * np.sin(np.radians(t)), -gravity * np.cos(np.radians(t)), 1.0)
            P, q, strain = (
                sum(ci * part[k] for ci, part in zip(c[: len(parts)], parts, strict=True))
                for k in range(3)
            )
            _check_static(group, t, q, strain, gravity, base_rate)
        found = group.solve(n_modes, P)
        if found is None:  # fa.modal answers, warns or refuses as it does alone
            robot = group.robot.with_angles((float(t), *group.robot.joint_angles_deg[1:]))
            result = modal(robot, **solve_all)
            found = result.omega**2, result.error_estimate
        w2[i], error[i] = found
    return w2, error


def _check_static(group: Group, theta1, q, strain, gravity, base_rate) -> None:
    """Hand a static state near the linear model's limits to
    :func:`~flexarm.validity.warn_if_outside` (on the configuration's own mesh)."""
    mesh = group.mesh
    sag = float(np.hypot(q[0::3], q[1::3]).max())
    near = sag > NEAR_LIMIT * SMALL_DEFLECTION * float(mesh.length.sum())
    near |= float(np.abs(strain).max()) > NEAR_LIMIT * SMALL_AXIAL_STRAIN
    if near:
        robot = group.robot.with_angles((float(theta1), *group.robot.joint_angles_deg[1:]))
        warn_if_outside(mesh_model(robot, group.n), gravity, base_rate, group.element)


def sweep_options(gravity, base_rate, plane, element: str) -> tuple[float, float]:
    """``gravity`` and ``base_rate`` checked (:data:`flexarm.spec.INPUTS`), and ``plane``;
    refused in one line as :func:`flexarm.modal` refuses them (no prestress and only the
    grillage element out of the plane)."""
    check.choice("plane", plane, PLANES)
    gravity, base_rate = prestress_inputs(gravity, base_rate)
    if plane != "in" and (gravity or base_rate):
        raise ValueError(
            f"gravity/base_rate: plane={plane!r} has no prestress (out-of-plane K_G): omit it"
        )
    if plane != "in" and element_type(element).shear_flexible:  # grillage: Euler-Bernoulli
        raise ValueError(
            f"element {element!r}: plane={plane!r} bends members by Euler-Bernoulli (the "
            f"grillage element); use element={ELEMENTS[0]!r}"
        )
    return gravity, base_rate


def both_planes(sweep_plane, manipulator: Manipulator, n: int, n_modes: int) -> np.ndarray:
    """``plane="both"``: each plane's lowest modes (as many as it has, ``sweep_plane(plane,
    n_modes)``), merged in ascending order; the first ``n_modes``."""
    mesh = mesh_model(manipulator, n)
    sizes = [len(mesh.free_dofs), len(out_of_plane_mesh(mesh).free_dofs)]
    n_modes = check.n_modes(n_modes, sum(sizes))
    parts = [
        sweep_plane(min(n_modes, size), plane=plane)
        for plane, size in zip(("in", "out"), sizes, strict=True)
    ]
    return np.sort(np.hstack(parts), axis=1)[:, :n_modes]


__all__ = [
    "BAND_SHARE",
    "DENSE_MATRICES",
    "MAX_ITERATIONS",
    "SUBSPACE_GUARD",
    "SUBSPACE_RTOL",
    "Group",
    "NEAR_LIMIT",
    "both_planes",
    "sweep_assembled",
    "sweep_options",
]
