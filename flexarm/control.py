"""Closed-loop modes of the robot on a motor: the base joint driven by a PD servo.

The motor holds the base translations (a pinned base) and turns the hub (inertia ``J_h``) with
``tau = kp (theta_ref - theta) - kd theta' - ks kappa'`` (kappa: the curvature of the first
element at the hub, a collocated strain gauge; ks optional). With ``theta_ref = 0`` this is the
quadratic eigenproblem ``(lambda^2 M + lambda C + K) x = 0``, ``K = K_pinned + kp e e^T``,
``C = kd e e^T + ks e kappa^T`` (e the hub rotation), solved in the first companion form
``A = [[0, I], [-K, -C]]``, ``B = [[I, 0], [0, M]]`` scaled as Fan, Lin & Van Dooren (SIAM J.
Matrix Anal. Appl. 26(1), 2004), with ``scipy.linalg.eig``. Each mode is checked by Tisseur's
backward error (Linear Algebra Appl. 309, 2000) times its condition number.

A mode is one pole per conjugate pair (Im lambda > 0) or a real pole: natural frequency
``|lambda|``, damping ratio ``-Re lambda / |lambda|``.
"""

from __future__ import annotations

import dataclasses
import functools
import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from . import _validate as check
from . import spec
from ._threads import SINGLE_THREAD_DOF, single_blas_thread
from .analysis import modal
from .assembly import apply_boundary_conditions
from .mesh import Mesh, mesh_model
from .model import Manipulator
from .results import ACCURACY_RTOL, UNUSABLE_ERROR, AccuracyWarning, ModalResult, SolverCheckError

#: A pole the rigid rotation explains (kp = 0) must be below this fraction of the next one.
ZERO_RTOL = 1e-2
#: Largest backward error of a computed mode: a few thousand eps (the scaled companion form is
#: backward stable, Fan, Lin & Van Dooren 2004).
BACKWARD_TOL = 1e-12
#: Bases the motor can replace: it holds the base node's translations and drives its rotation.
MOTOR_BASES = ("clamped", "pinned")


@dataclass(frozen=True, eq=False)
class ClosedLoopModes:
    """The closed-loop modes of :func:`closed_loop_modes`, ascending natural frequency.

    ``poles`` (complex, rad/s) one per mode; ``vectors`` (n_free, n) complex, unit norm;
    ``n_rigid`` the poles of the undriven rigid rotation (kp = 0), reported as exactly 0 after
    the check; ``backward_error`` and ``error_estimate`` per mode (0 for the rigid ones);
    ``total_inertia`` the rigid robot's rotary inertia about the joint, hub included (kg m^2).
    """

    poles: np.ndarray
    vectors: np.ndarray
    n_rigid: int
    backward_error: np.ndarray
    error_estimate: np.ndarray
    kp: float
    kd: float
    strain_rate_gain: float
    hub_inertia: float
    total_inertia: float
    mesh: Mesh

    @property
    def omega(self) -> np.ndarray:
        """Natural frequencies ``|lambda|`` (rad/s); the rigid poles give 0."""
        w = np.abs(self.poles)
        w[: self.n_rigid] = 0.0
        return w

    @property
    def damping_ratio(self) -> np.ndarray:
        """``-Re lambda / |lambda|``: in (0, 1) for a damped oscillation, 1 for a real pole,
        negative for an unstable one, NaN for a rigid pole at 0 (undefined)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            z = -self.poles.real / np.abs(self.poles) + 0.0  # no -0.0
        z[: self.n_rigid] = np.nan
        return z

    @property
    def damped_omega(self) -> np.ndarray:
        """Damped frequencies ``Im lambda`` (rad/s), 0 for real poles."""
        d = self.poles.imag.copy()
        d[: self.n_rigid] = 0.0
        return d

    @property
    def stable(self) -> bool:
        """True if no pole has a positive real part (beyond its error estimate)."""
        margin = self.error_estimate * np.abs(self.poles)
        return bool(np.all(self.poles.real[self.n_rigid :] <= margin[self.n_rigid :]))


def _motor_model(model: Manipulator, hub_inertia: float | None = None) -> Manipulator:
    """``model`` on a pinned base with the hub inertia (kg m^2; default the model's own): the
    structure the motor drives."""
    if not isinstance(model, Manipulator):
        raise TypeError(f"model must be a Manipulator, got {type(model).__name__}")
    if model.base not in MOTOR_BASES:
        raise ValueError(
            f"base must be one of {', '.join(MOTOR_BASES)} for a motor at the base joint (the "
            f"motor replaces the base's rotational support), got {model.base!r}"
        )
    j = model.hub_inertia if hub_inertia is None else hub_inertia
    j = check.non_negative("hub_inertia", j, "kg m^2")
    return dataclasses.replace(model, base="pinned", base_stiffness=None, hub_inertia=j)


def _rigid_rotation(mesh: Mesh) -> np.ndarray:
    """The DOF vector of a unit rigid rotation about the base, ``(-y, x, 1)`` per node."""
    xy = mesh.coords - mesh.coords[0]
    return np.column_stack([-xy[:, 1], xy[:, 0], np.ones(len(xy))]).ravel()


def _root_curvature(mesh: Mesh) -> np.ndarray:
    """Row vector (n_dof,) of the bending curvature at the hub end of the first element,
    ``v''(0) = (-6 v1 - 4 L t1 + 6 v2 - 2 L t2) / L^2`` in its local axes (Hermite cubics)."""
    a, b = mesh.connectivity[0]
    L, beta = float(mesh.length[0]), float(mesh.beta[0])
    s, c = np.sin(beta), np.cos(beta)
    row = np.zeros(mesh.n_dof)
    for node, wv, wt in ((a, -6.0, -4.0 * L), (b, 6.0, -2.0 * L)):
        row[3 * node : 3 * node + 2] += wv * np.array([-s, c]) / L**2
        row[3 * node + 2] += wt / L**2
    return row


def closed_loop_modes(
    model: Manipulator,
    kp: float,
    kd: float = 0.0,
    hub_inertia: float | None = None,
    strain_rate_gain: float = 0.0,
    n_modes: int = 6,
    elements_per_arm: int | None = None,
    nodes: int | None = None,
) -> ClosedLoopModes:
    """The lowest ``n_modes`` closed-loop modes of ``model`` driven at the base joint by a PD
    motor (see the module docstring).

    Parameters
    ----------
    model : Manipulator
        Its base ("clamped" or "pinned") is replaced by the motor on a pinned base.
    kp, kd : float
        Proportional (N m/rad) and derivative (N m s/rad) gains, finite and >= 0.
    hub_inertia : float, optional
        Rotary inertia of the hub on the motor (kg m^2); default ``model.hub_inertia``.
    strain_rate_gain : float
        ks (N m^2 s) of the torque ``-ks kappa'`` on the root curvature rate; any finite sign.
    n_modes : int
    elements_per_arm, nodes : int, optional
        Mesh size, as :func:`flexarm.modal`.

    >>> import flexarm as fa
    >>> r = closed_loop_modes(fa.paper_manipulator(), kp=1e4, kd=50.0, hub_inertia=0.1,
    ...                       nodes=21, n_modes=2)
    >>> r.omega.round(2).tolist(), r.damping_ratio.round(3).tolist()
    ([25.88, 186.48], [0.037, 0.086])
    """
    kp, kd = spec.check("kp", kp), spec.check("kd", kd)
    ks = spec.check("strain_rate_gain", strain_rate_gain)
    robot = _motor_model(model, hub_inertia)
    basis = _pinned_basis(robot, elements_per_arm, nodes)
    mesh, free, pinned = basis.mesh, basis.mesh.free_dofs, basis.pinned
    n_modes = check.n_modes(n_modes, len(free))
    with single_blas_thread(len(free) <= SINGLE_THREAD_DOF):  # 2n x 2n eig: 1 thread wins
        Phi, hub, kappa = basis.Phi, basis.hub, basis.kappa
        poles, eta, estimate = _solve(Phi, pinned.omega, Phi[hub], kappa @ Phi, kp, kd, ks)
        if pinned.error_estimate is not None:  # the modal basis's own error, at its largest
            estimate = estimate + float(np.max(pinned.error_estimate))
        n_rigid = 0 if kp > 0 else (2 if kd == 0 else 1)
        _check_rigid(poles, n_rigid, kp, kd)
        keep = _modes(poles, n_rigid)[:n_modes]
        poles, vectors, estimate = poles[keep].copy(), Phi @ eta[:, keep], estimate[keep]
        vectors = vectors / np.linalg.norm(vectors, axis=0)
        n_rigid_modes = min(1 if n_rigid else 0, n_modes)  # a double pole at 0 is one mode
        poles[:n_rigid_modes] = 0.0
        estimate[:n_rigid_modes] = 0.0
        K, M = basis.K, basis.M
        e = np.zeros(len(free))
        e[hub] = 1.0
        C = kd * np.outer(e, e) + ks * np.outer(e, kappa)
        backward = _fe_backward_error(K + kp * np.outer(e, e), C, M, poles, vectors, basis.norm_m)
        _check_accuracy(poles, estimate, backward, n_rigid_modes)
        total_inertia = basis.total_inertia
        return ClosedLoopModes(
            poles, vectors, n_rigid_modes, backward, estimate, kp, kd, ks,
            robot.hub_inertia, total_inertia, mesh,
        )  # fmt: skip


@dataclass(frozen=True, eq=False)
class _Basis:
    """What every closed-loop solve of one motor-driven robot and mesh shares: the pinned
    robot's modes, the hub's free DOF, the root curvature row, the reduced dense K and M, the
    2-norm of M and the rigid rotary inertia (deterministic: reused, the same numbers)."""

    mesh: Mesh
    pinned: ModalResult
    Phi: np.ndarray
    hub: int
    kappa: np.ndarray
    K: np.ndarray
    M: np.ndarray
    norm_m: float
    total_inertia: float


def _make_basis(robot: Manipulator, elements_per_arm, nodes) -> _Basis:
    mesh = mesh_model(robot, elements_per_arm, nodes)
    free = mesh.free_dofs
    with single_blas_thread(len(free) <= SINGLE_THREAD_DOF):  # as the solve that uses it
        pinned = modal(mesh, n_modes=len(free))
        assert pinned.modes is not None  # the default solver returns the vectors
        reduced = apply_boundary_conditions(pinned.K, pinned.M, mesh)
        K, M = (np.asarray(a.toarray()) for a in reduced)
        spin = _rigid_rotation(mesh)
        return _Basis(
            mesh, pinned, pinned.modes[free], int(np.flatnonzero(free == 2)[0]),
            _root_curvature(mesh)[free], K, M, float(np.linalg.norm(M, 2)),
            float(spin @ (pinned.M @ spin)),
        )  # fmt: skip


@functools.lru_cache(maxsize=16)
def _basis_kept(key: tuple) -> _Basis:
    return _make_basis(*(value for _, value in key))


def _pinned_basis(robot: Manipulator, elements_per_arm, nodes) -> _Basis:
    """:class:`_Basis` of ``robot`` (on the motor) and the mesh, once per process for the same
    (hashable) arguments: a root locus or a kd search solves one robot for many gains."""
    key = tuple((type(v), v) for v in (robot, elements_per_arm, nodes))
    try:
        hash(key)
    except TypeError:
        return _make_basis(robot, elements_per_arm, nodes)
    return _basis_kept(key)


def _solve(modes, w, h, kappa, kp, kd, ks):
    """All poles in the pinned robot's modal coordinates (every mode kept: the same problem),
    ascending modulus, with the coordinates eta and the relative error estimates.

    The first-order form of ``eta'' + C_m eta' + K_m eta = 0`` is taken on the state
    ``(S eta, eta')``, ``S = diag(s_i)``, ``s_i ~ w_i``, so that every block of
    ``A = [[0, S], [-K_m S^-1, -C_m]]`` is of the order of the frequencies themselves; a
    pole's error is then about eps * max|lambda| (not eps * max|lambda|^2 / |lambda| as on
    the raw companion form), which the estimate ``backward error * ||A|| / (|lambda| s)``
    states (s = |y^H z| of unit left and right vectors)."""
    Km = np.diag(w**2) + kp * np.outer(h, h)
    Cm = kd * np.outer(h, h) + ks * np.outer(h, kappa)
    diag = np.sqrt(np.diag(Km))
    s = np.where(diag > 0, diag, np.maximum(np.abs(np.diag(Cm)), 1.0))
    n = len(w)
    A = np.block([[np.zeros((n, n)), np.diag(s)], [-Km / s[None, :], -Cm]])
    lam, left, right = sla.eig(A, left=True, right=True)
    norm_a = np.linalg.norm(A, 2)
    z = right / np.linalg.norm(right, axis=0)
    y = left / np.linalg.norm(left, axis=0)
    residual = np.linalg.norm(A @ z - z * lam, axis=0) / norm_a
    backward = np.maximum(residual, np.finfo(float).eps)
    overlap = np.abs(np.einsum("ij,ij->j", y.conj(), z))
    with np.errstate(divide="ignore", invalid="ignore"):
        estimate = backward * norm_a / (np.abs(lam) * overlap)
    eta = z[:n] / s[:, None]
    order = np.argsort(np.abs(lam), kind="stable")
    return lam[order], eta[:, order], estimate[order]


def _fe_backward_error(K, C, M, lam, x, norm_m=None):
    """Tisseur's backward error of each ``(lambda, x)`` of the FE matrices (``norm_m``: the
    2-norm of M if known)."""
    nk, nc = (np.linalg.norm(a, 2) for a in (K, C))
    nm = np.linalg.norm(M, 2) if norm_m is None else norm_m
    r = (M @ x) * lam**2 + (C @ x) * lam + K @ x
    scale = (np.abs(lam) ** 2 * nm + np.abs(lam) * nc + nk) * np.linalg.norm(x, axis=0)
    return np.linalg.norm(r, axis=0) / scale


def _check_rigid(poles, n_rigid: int, kp: float, kd: float) -> None:
    """The undriven rigid rotation (kp = 0) must leave exactly ``n_rigid`` poles at 0."""
    if n_rigid == 0:
        return
    small, nxt = np.abs(poles[:n_rigid]), abs(poles[n_rigid])
    if not np.all(small <= ZERO_RTOL * nxt):
        raise SolverCheckError(
            f"kp = 0, kd = {kd:g}: the free rigid rotation should give {n_rigid} pole(s) at 0, "
            f"the smallest are {', '.join(f'{abs(p):.3g}' for p in poles[: n_rigid + 1])} "
            "rad/s: give kd = 0 or a kd whose pole kd / J is resolved, or kp > 0"
        )


def _modes(poles: np.ndarray, n_rigid: int) -> np.ndarray:
    """Indices of the poles reported as modes: the first of the rigid ones, then every pole
    with Im > 0 and every real one (a pair's Im < 0 member left out)."""
    rest = np.arange(n_rigid, len(poles))
    scale = np.abs(poles[rest])
    real = np.abs(poles[rest].imag) <= 1e-12 * np.maximum(scale, 1e-300)
    keep = rest[(poles[rest].imag > 0) | real]
    return np.concatenate([np.arange(min(n_rigid, 1)), keep]).astype(int)


def _check_accuracy(poles, estimate, backward, n_rigid: int) -> None:
    """Refuse a mode with a large backward error or no right digit; warn above 1e-6."""
    if not len(poles):
        return
    worst = int(np.argmax(backward))
    if not backward[worst] <= BACKWARD_TOL:
        raise SolverCheckError(
            f"closed-loop mode {worst + 1} (pole {poles[worst]:.6g} rad/s) has a backward "
            f"error of {backward[worst]:.1e}, above {BACKWARD_TOL:g}: the linearisation failed"
        )
    worst = int(np.argmax(np.where(np.isfinite(estimate), estimate, np.inf)))
    if not estimate[worst] <= UNUSABLE_ERROR:
        raise SolverCheckError(
            f"closed-loop mode {worst + 1} (pole {poles[worst]:.6g} rad/s) has an estimated "
            f"relative error of {estimate[worst]:.1e}: it is (nearly) defective, no digit is "
            "right; change kp or kd slightly"
        )
    if estimate[worst] > ACCURACY_RTOL:
        warnings.warn(
            AccuracyWarning(
                f"closed-loop mode {worst + 1} (pole {poles[worst]:.6g} rad/s) has an "
                f"estimated relative error of {estimate[worst]:.1e} (backward error times "
                "condition number): a near-double pole"
            ),
            stacklevel=3,
        )


__all__ = [
    "BACKWARD_TOL",
    "ClosedLoopModes",
    "MOTOR_BASES",
    "ZERO_RTOL",
    "closed_loop_modes",
]
