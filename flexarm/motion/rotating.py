"""The robot in the frame turning with the base joint (Section VI, Figure 9): its loads, its
modal reduction, and the one-call :func:`simulate` of a (shaped) base move.

* The base joint follows ``theta1(t)``; the other joints are rigid. The deflection ``u`` is
  measured in the body frame turning with the base, where the robot is the clamped structure
  drawn at ``theta1 = 0`` (Eq. 7-10 with ``psi = 0``).
* ``physics="linear"``: ``M u'' + C u' + K u = f(t)`` with M, K of Eq. 1-4 and modal damping
  ``zeta``. The default ``physics="coupled"`` (:mod:`~flexarm.motion.coupled`) adds the
  geometric stiffness of the weight and the turn, spin softening, Coriolis and ``-M (alpha x
  u)``.
* Loads through the mass matrix (:func:`load_fields`): the weight ``R(theta1)^T (0, -g)``, the
  tangential ``-M (alpha x r)`` and centripetal ``+M Omega^2 r`` inertia (r: undeformed node
  positions, ``Omega = theta1'``, ``alpha = theta1''``).
* The robot starts at rest in static equilibrium at ``theta1(0)``; the lowest k modes are
  integrated exactly for a load linear between samples
  (:func:`~flexarm.motion.integrators.integrate_modal`).
* End of the arm (Eq. 7-8): rigid ``R(theta1) r_tip``, flexible plus ``R(theta1) u_tip``.
"""

from __future__ import annotations

import dataclasses
import warnings
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from .. import _validate as check
from .. import spec
from .._memory import guard_mesh
from ..analysis import modal
from ..assembly import apply_boundary_conditions
from ..mesh import element_count, mesh_model
from ..model import Manipulator
from ..prestress import ROUND_OFF_MU, factor_text
from ..shapes import tip_node
from ..spec import STANDARD_GRAVITY
from .commands import Command, Cycloidal, ShapedCommand, command_for, shape
from .coupled import DEFAULT_PHYSICS, PHYSICS, CoupledModel, Coupling, integrate_coupled
from .integrators import damping_ratio, integrate_modal
from .loads import load_coefficients, load_fields
from .response import SMALL_DEFLECTION, Response, SmallDeflectionWarning
from .samples import MAX_SAMPLES, check_samples, samples_error
from .shapers import check_design, cycloidal_residual, make_shaper

#: Samples per period of the first mode for the default time step.
SAMPLES_PER_PERIOD = 64
#: Default observation time after the move, in periods of the first mode.
SETTLE_PERIODS = 4.0
#: Largest time step, as a fraction of the first period T1 = 2 pi / omega1. The integration is
#: exact for a load linear between samples, but the load is sampled (a 1 s cycloidal move at
#: dt = 0.5 s has zero acceleration at every sample) and so is the output whose peak is read
#: (its peak is missed above T1 / 2); both alias above T1 / 8.
MAX_DT_PERIODS = 1.0 / 8.0
#: Angles of a move at which :meth:`RotatingArm.check_buckling` checks the weight's lambda_cr.
BUCKLING_SAMPLES = 65
#: The eigen solvers a RotatingArm can use (they all return the mode shapes).
EIGEN_METHODS = ("cholesky", "eigh", "sparse")


class RotatingArm:
    """The clamped-at-the-hub robot in the frame turning with the base joint, reduced to k modes.

    Parameters
    ----------
    manipulator : Manipulator
        Only its arms, payload and joint angles after the first are used: the body-frame
        geometry is the robot at ``theta1 = 0``; the base is clamped to the turning hub.
    elements_per_arm, nodes : int, optional
        Mesh size (default 10 elements per arm, the paper's 21-node model for two arms).
    n_modes : int, optional
        Modes kept, k (default all free DOF).
    damping : float
        Modal damping ratio zeta of every mode, in [0, 1).
    gravity : float
        Gravity (m/s^2), along -Y of the fixed frame (the robot moves in a vertical plane);
        ``g`` is its former name (still accepted; the attribute ``g`` reads ``gravity``).
    element : {"euler-bernoulli", "timoshenko"}
    method : {"eigh", "cholesky", "sparse"}
        Eigen solver of :func:`flexarm.modal` for the modes (:data:`EIGEN_METHODS`).

    >>> import flexarm as fa
    >>> arm = RotatingArm(fa.paper_manipulator(joint_angles_deg=(0, 0)), nodes=21, n_modes=3)
    >>> arm.omega.round(2).tolist()
    [38.96, 244.19, 683.74]
    """

    def __init__(
        self,
        manipulator: Manipulator,
        elements_per_arm: int | None = None,
        nodes: int | None = None,
        n_modes: int | None = None,
        damping: float = 0.0,
        gravity: float = STANDARD_GRAVITY,
        element: str = "euler-bernoulli",
        method: str = "eigh",
    ) -> None:
        if not isinstance(manipulator, Manipulator):
            raise TypeError(f"manipulator must be a Manipulator, got {type(manipulator).__name__}")
        check.choice("method", method, EIGEN_METHODS)
        if manipulator.base == "spring":
            raise ValueError(
                "base 'spring': the time response prescribes theta1(t) at a base clamped to the "
                "turning hub (a perfect position servo); servo compliance is modelled only in "
                "the modal analysis (flexarm.modal): use base 'clamped' here"
            )
        if any(manipulator.tip_load):
            raise ValueError(
                "tip_load: the time response models no static tip load (a dead load turning "
                f"with the arm), got {list(manipulator.tip_load)}; its modes: flexarm.modal"
            )
        self.body = manipulator.with_angles((0.0, *manipulator.joint_angles_deg[1:]))
        if manipulator.base != "clamped":  # pinned or free: the hub drives the base joint
            self.body = dataclasses.replace(self.body, base="clamped")
        n = self.body.elements_per_arm(elements_per_arm, nodes)
        self.zeta = damping_ratio(damping)
        self.gravity = spec.check("gravity", gravity)
        guard_mesh(element_count(self.body, n))  # as modal()
        n_free = len(mesh_model(self.body, n).free_dofs)
        k = n_free if n_modes is None else check.n_modes(n_modes, n_free)
        spec.guard_run(SETTLE_PERIODS / MAX_DT_PERIODS + 1, k, False)  # the shortest run fits
        result = modal(self.body, elements_per_arm=n, n_modes=k, method=method, element=element)
        self.modal = result
        self.mesh = result.mesh
        self.omega = result.omega
        assert result.modes is not None  # every method of EIGEN_METHODS returns the vectors
        self.modes: np.ndarray = result.modes  # (n_dof, k), M-orthonormal
        self.n_free = n_free
        self.K, self.M = apply_boundary_conditions(result.K, result.M, self.mesh)
        self.rigid_fields = load_fields(self.mesh)  # (n_dof, 4): the rigid fields
        self.fields = result.M @ self.rigid_fields  # (n_dof, 4): M times the rigid fields
        self.modal_fields = self.modes.T @ self.fields  # (k, 4)
        tip = tip_node(self.mesh)
        self.tip_dofs = np.array([3 * tip, 3 * tip + 1])
        self.tip_body = self.mesh.coords[tip]

    @property
    def n_modes(self) -> int:
        """Modes kept, k."""
        return len(self.omega)

    @property
    def omega1(self) -> float:
        """First angular frequency (rad/s)."""
        return float(self.omega[0])

    @cached_property
    def coupled(self) -> CoupledModel:
        """The modal coupling matrices of ``physics="coupled"`` (built once per arm)."""
        return CoupledModel(self)

    def _weight_stiffness(self, theta: float) -> np.ndarray:
        """``Phi^T K_G(N_weight(theta)) Phi`` on the kept modes at base angle theta (rad)."""
        weight = -self.gravity * np.array([np.sin(theta), np.cos(theta), 0.0, 0.0])
        D, _ = self.coupled.matrices(weight, 0.0, Coupling(True, False, False, False))
        return D

    def buckling_factor(self, theta1_deg: float) -> float:
        """The load factor lambda_cr at which the weight at base angle ``theta1_deg`` buckles
        the robot (:func:`flexarm.prestress.buckling_factor`), on the kept modes (with every
        mode kept, the default, it is the full model's; fewer give an upper bound): ``1 /
        mu_max`` of ``-D phi = mu diag(w^2) phi``, inf if no multiple of the weight buckles
        it."""
        theta = np.radians(spec.check("joint_angle", theta1_deg, "theta1_deg"))
        scaled = -self._weight_stiffness(theta) / np.outer(self.omega, self.omega)
        mu = float(np.linalg.eigvalsh(0.5 * (scaled + scaled.T))[-1])
        return 1.0 / mu if mu > ROUND_OFF_MU * np.abs(scaled).max(initial=0.0) else np.inf

    def _buckling_factors(self, theta: np.ndarray) -> np.ndarray:
        """:meth:`buckling_factor` at the base angles ``theta`` (rad), all in one pass."""
        c = -self.gravity * np.array([np.sin(theta), np.cos(theta)])[:, :, None, None]
        geometric = self.coupled.geometric  # D of _weight_stiffness, for every angle at once
        scaled = -(c[0] * geometric[0] + c[1] * geometric[1]) / np.outer(self.omega, self.omega)
        mu = np.linalg.eigvalsh(0.5 * (scaled + scaled.transpose(0, 2, 1)))[:, -1]
        floor = ROUND_OFF_MU * np.abs(scaled).max(axis=(1, 2), initial=0.0)
        return np.divide(1.0, mu, out=np.full_like(mu, np.inf), where=mu > floor)

    def check_buckling(self, command: Command) -> None:
        """Refuse in one line a move through an angle where the weight buckles the robot
        (lambda_cr <= 1 at one of :data:`BUCKLING_SAMPLES` angles of the move)."""
        angles = np.degrees(command.theta(np.linspace(0.0, command.end_time, BUCKLING_SAMPLES)))
        factors = self._buckling_factors(np.radians(angles))
        worst = int(np.argmin(factors))
        if factors[worst] <= 1.0:
            raise ValueError(
                f"the robot buckles under its own weight at theta1 = {angles[worst]:.4g} deg "
                f"of the move: λ_cr = {factor_text(factors[worst])} < 1 (gravity = "
                f"{self.gravity:g} m/s^2, payload {self.body.tip_mass:g} kg): no motion about a "
                "buckled equilibrium"
            )

    def prestressed_omega1(self, theta1_deg: float) -> float:
        """First frequency (rad/s) at rest at base angle ``theta1_deg``, prestressed by the
        weight: the lowest root of ``diag(w^2) + Phi^T K_G(N_weight(theta1)) Phi`` on the kept
        modes (Rayleigh-Ritz; with every mode kept it is ``flexarm.modal(..., gravity=...)``).
        A weight that buckles the robot there is refused (:meth:`buckling_factor`)."""
        theta = np.radians(spec.check("joint_angle", theta1_deg, "theta1_deg"))
        lam = self.buckling_factor(theta1_deg)
        if lam <= 1.0:
            raise ValueError(
                f"the robot buckles under its own weight at theta1 = {theta1_deg:.4g} deg: "
                f"λ_cr = {factor_text(lam)} < 1: it has no prestressed omega1"
            )
        D = self._weight_stiffness(theta)
        return float(np.sqrt(np.linalg.eigvalsh(np.diag(self.omega**2) + D)[0]))

    def design_omega(self, command: Command, physics: str = DEFAULT_PHYSICS) -> float:
        """The default design frequency of an input shaper for ``command`` (rad/s): the
        prestressed first frequency at the move's start (:meth:`prestressed_omega1`) with
        ``physics="coupled"``, the linear model's :attr:`omega1` with ``"linear"``."""
        check.choice("physics", physics, PHYSICS)
        if physics == "linear":
            return self.omega1
        return self.prestressed_omega1(float(np.degrees(command.theta(0.0))))

    def physical_load(self, command: Command, t: ArrayLike) -> np.ndarray:
        """Consistent nodal loads on the free DOF at times t, (n_t, n_free)."""
        return load_coefficients(command, t, self.gravity) @ self.fields[self.mesh.free_dofs].T

    def static_coordinates(self, theta: ArrayLike) -> np.ndarray:
        """Modal coordinates of the static sag under the weight at base angle(s) theta (rad)."""
        theta = np.atleast_1d(np.asarray(theta, dtype=float))
        s = np.column_stack([-self.gravity * np.sin(theta), -self.gravity * np.cos(theta)])
        return s @ self.modal_fields[:, :2].T / self.omega**2

    def damping_matrix(self) -> np.ndarray:
        """``C = M Phi diag(2 zeta w) Phi^T M`` on the free DOF (damps the kept modes only)."""
        Mq = self.M @ self.modes[self.mesh.free_dofs]
        return Mq @ np.diag(2 * self.zeta * self.omega) @ Mq.T

    def single_mode_residual(
        self, move_time: ArrayLike, angle_deg: float, mode: int = 0
    ) -> np.ndarray:
        """Closed-form residual amplitude at the end of the arm of one mode, inertia load only.

        The tangential load ``-alpha M r_rot`` drives mode j as ``eta'' + w^2 eta = -G alpha``
        with ``G = phi_j^T M r_rot``; :func:`~flexarm.motion.shapers.cycloidal_residual` gives
        its free vibration and ``|phi_j(tip)|`` turns it into metres (weight and centripetal
        load left out).
        """
        gain = abs(self.modal_fields[mode, 2]) * np.linalg.norm(self.modes[self.tip_dofs, mode])
        return gain * cycloidal_residual(self.omega[mode], move_time, np.radians(angle_deg))

    @property
    def period1(self) -> float:
        """First period T1 = 2 pi / omega1 (s)."""
        return 2 * np.pi / self.omega1

    def default_dt(self, command: Command) -> float:
        """``SAMPLES_PER_PERIOD`` samples per period of mode 1, and at least 200 per move."""
        return min(2 * np.pi / self.omega1 / SAMPLES_PER_PERIOD, command.end_time / 200)

    def max_dt(self) -> float:
        """Largest time step :meth:`simulate` accepts: :data:`MAX_DT_PERIODS` of T1 (s)."""
        return MAX_DT_PERIODS * self.period1

    def simulate(
        self,
        command: Command,
        dt: float | None = None,
        settle: float | None = None,
        *,
        check_dt: bool = True,
        physics: str = DEFAULT_PHYSICS,
        coupling: Coupling | None = None,
    ) -> Response:
        """Integrate the modal equations for the base command (from rest in static equilibrium)
        until ``settle`` s (default four periods of mode 1) after the end of the move.

        The step is shortened so that the move ends on a sample; the integration is exact for the
        load linear between samples. A ``dt`` above T1 / 8 (:meth:`max_dt`) is refused unless
        ``check_dt=False``; the run must fit in :data:`MAX_SAMPLES` samples.
        ``physics="coupled"`` (default) adds the terms of :mod:`~flexarm.motion.coupled` picked by
        ``coupling`` (second order in dt); ``"linear"`` leaves them out. Both warn
        (:class:`SmallDeflectionWarning`) past :data:`SMALL_DEFLECTION` of the robot's length."""
        check.choice("physics", physics, PHYSICS)
        if coupling is not None and not isinstance(coupling, Coupling):
            raise TypeError(f"coupling must be a Coupling, got {type(coupling).__name__}")
        if not isinstance(command, Cycloidal | ShapedCommand):
            raise TypeError(
                "command must be a Cycloidal or ShapedCommand (see command_for and shape), "
                f"got {type(command).__name__}"
            )
        if dt is None:
            dt = self.default_dt(command)
        else:
            dt = check.positive("dt", dt, "s")
            if check_dt and dt > self.max_dt():
                raise ValueError(
                    f"dt must be at most T1/8 = {self.max_dt():.4g} s (T1 = 2 pi / omega1 = "
                    f"{self.period1:.4g} s, the first period): the integration is exact for a "
                    "load linear between samples, but above T1/8 the sampled load and the "
                    f"sampled output alias; got {check.shown(dt)}"
                )
        settle = (
            SETTLE_PERIODS * 2 * np.pi / self.omega1
            if settle is None
            else check.non_negative("settle", settle, "s")
        )
        check_samples(command.end_time, settle, dt, self.max_dt())
        n_move = max(int(np.ceil(command.end_time / dt - 1e-9)), 1)
        dt = command.end_time / n_move
        check_samples(command.end_time, settle, dt, self.max_dt())
        n_total = n_move + int(np.ceil(settle / dt - 1e-9))
        if n_total + 1 > MAX_SAMPLES:
            raise samples_error(n_total + 1, command.end_time, settle, dt, self.max_dt())
        spec.guard_run(n_total + 1, self.n_modes, physics == "coupled", command.end_time + settle)
        self.check_buckling(command)
        t = dt * np.arange(n_total + 1)
        final = None
        if physics == "coupled":
            coupling = Coupling() if coupling is None else coupling
            eta, eta_dot, final = integrate_coupled(self, command, t, coupling)
        else:
            p = load_coefficients(command, t, self.gravity) @ self.modal_fields.T
            x0 = np.column_stack([p[0] / self.omega**2, np.zeros(self.n_modes)])
            eta, eta_dot = integrate_modal(self.omega, self.zeta, dt, p, x0)
        if not (np.isfinite(eta).all() and np.isfinite(eta_dot).all()):
            raise ValueError(
                f"the response is not finite: move_time = {check.shown(command.end_time)} s is "
                "too short for the move to stay within double precision"
            )
        response = Response(self, command, t, n_move, eta, eta_dot, physics, final)
        if response.deflection_ratio > SMALL_DEFLECTION:
            warnings.warn(
                SmallDeflectionWarning(
                    f"the end of the arm deflects by {100 * response.deflection_ratio:.1f} % "
                    f"of the robot's length (more than {100 * SMALL_DEFLECTION:g} %): the "
                    f"{physics} model assumes small deflections; compare with --method exudyn"
                ),
                stacklevel=2,
            )
        return response


def simulate(
    manipulator: Manipulator,
    move: str = "rest-to-rest",
    move_time: float = 1.0,
    angle_deg: float | None = None,
    shaper: str = "none",
    damping: float = 0.0,
    n_modes: int | None = None,
    elements_per_arm: int | None = None,
    nodes: int | None = None,
    start_deg: float = 0.0,
    design_omega: float | None = None,
    gravity: float = STANDARD_GRAVITY,
    dt: float | None = None,
    settle: float | None = None,
    method: str = "eigh",
    physics: str = DEFAULT_PHYSICS,
) -> Response:
    """Rigid vs flexible end of the arm for one base move, optionally input-shaped.

    The shaper ("zv" or "zvd") is designed for ``damping`` and for ``design_omega`` (rad/s,
    only with a shaper) or by default for :meth:`RotatingArm.design_omega`: with
    ``physics="coupled"`` (the default) the first frequency prestressed by the weight at the
    move's start, with ``"linear"`` the linear model's; the summary reports it. ``dt`` is at
    most T1 / 8 (:meth:`RotatingArm.simulate`); ``method`` is the eigen solver of the modes
    (:data:`EIGEN_METHODS`). See :class:`RotatingArm` for the model; ``physics="coupled"``
    adds the floating-frame coupling (:mod:`~flexarm.motion.coupled`).

    >>> import flexarm as fa
    >>> r = simulate(fa.paper_manipulator(joint_angles_deg=(0, 0)), move_time=0.4, nodes=9)
    >>> round(r.arm.omega1, 2), bool(r.residual_amplitude > 1e-4)
    (38.96, True)
    """
    design_omega = check_design(shaper, design_omega)
    if dt is not None:
        dt = spec.check("dt", dt)
    if settle is not None:
        settle = check.non_negative("settle", settle, "s")
    check.choice("method", method, EIGEN_METHODS)
    check.choice("physics", physics, PHYSICS)
    command = command_for(move, move_time, angle_deg, start_deg)
    arm = RotatingArm(
        manipulator, elements_per_arm, nodes, n_modes, damping, gravity, method=method
    )
    arm.check_buckling(command)
    if design_omega is not None:
        spec.check_design_omega(design_omega, arm.omega1)
    w = arm.design_omega(command, physics) if design_omega is None else design_omega
    shaped = shape(command, make_shaper(shaper, w, arm.zeta))
    return arm.simulate(shaped, dt, settle, physics=physics)


# fmt: off
__all__ = ["BUCKLING_SAMPLES", "EIGEN_METHODS", "MAX_DT_PERIODS", "MAX_SAMPLES", "RotatingArm", "SAMPLES_PER_PERIOD", "SETTLE_PERIODS", "simulate"]  # noqa: E501
