"""The robot in the frame turning with the base joint (Section VI, Figure 9): its loads, its
modal reduction, and the one-call :func:`simulate` of a (shaped) base move.

The model, stated once (the notebook ``10_end_of_arm_dynamics`` repeats it with numbers):

* The base joint follows a prescribed angle ``theta1(t)``; every other joint is held rigid at its
  angle. The elastic deflection ``u`` is measured in the *body frame* that turns with the base
  joint, in which the robot is the ``base="clamped"`` structure of the modal analysis drawn at
  ``theta1 = 0`` (Eq. 7-10 with the elastic joint rotations ``psi`` zero).
* Linear elasticity, small deflection: ``M u'' + C u' + K u = f(t)`` with the consistent M, K of
  Eq. 1-4 and modal damping ``zeta`` (C = 0 by default). No geometric stiffening (neither the
  centrifugal tension nor the axial weight changes K) and no coupling of the elastic motion with
  the rigid one: the Coriolis load ``-2 M (Omega x u')`` and the loads ``-M (alpha x u)``,
  ``+M Omega^2 u`` on the *deflected* position are dropped (they are smaller than the retained
  ones by ``(Omega / omega_1)^2`` and ``Omega / omega_1``).
* Loads, consistent through the mass matrix like :func:`flexarm.assembly.gravity_load`: the
  weight, whose direction turns in the body frame, ``g_body = R(theta1)^T (0, -g)``; the
  tangential inertia of the rigid motion, ``-M (alpha x r)``; and the centripetal one,
  ``+M Omega^2 r`` (r: undeformed node positions, Omega = theta1', alpha = theta1''). Rigid
  translations and rotations are exact in the element's shape functions, so each load is M times
  a rigid field (:func:`load_fields`).
* The robot starts at rest in static equilibrium under its weight at ``theta1(0)``.
* Modal superposition of the lowest k modes, each modal oscillator integrated *exactly* for a
  load that is linear between samples (:func:`~flexarm.motion.integrators.integrate_modal`);
  :func:`~flexarm.motion.integrators.newmark` integrates the full M, K system directly as an
  independent check.
* End of the arm (Eq. 7-8): rigid ``r(t) = R(theta1) r_tip``, flexible ``r(t) + R(theta1) u_tip``;
  the error is their difference.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .. import _validate as check
from ..analysis import modal
from ..assembly import apply_boundary_conditions, rigid_translation
from ..mesh import Mesh, mesh_model
from ..model import Manipulator
from ..shapes import tip_node
from .commands import Command, command_for, shape
from .integrators import damping_ratio, integrate_modal
from .response import Response
from .shapers import SHAPERS, cycloidal_residual, make_shaper

#: Samples per period of the first mode for the default time step.
SAMPLES_PER_PERIOD = 64
#: Default observation time after the move, in periods of the first mode.
SETTLE_PERIODS = 4.0
#: Largest number of time samples of one simulation (memory: 16 bytes per sample and mode).
MAX_SAMPLES = 400_000


def load_fields(mesh: Mesh) -> np.ndarray:
    """Rigid fields behind the loads, full DOF vectors as columns (n_dof, 4):

    unit translation along body x and y (weight), a unit rotation about the hub ``(-y, x, 1)``
    (tangential inertia) and the position field ``(x, y, 0)`` (centripetal inertia).
    """
    xy = mesh.coords
    rotation = np.column_stack([-xy[:, 1], xy[:, 0], np.ones(len(xy))]).ravel()
    position = np.column_stack([xy, np.zeros(len(xy))]).ravel()
    return np.column_stack(
        [
            rigid_translation(mesh, (1.0, 0.0)),
            rigid_translation(mesh, (0.0, 1.0)),
            rotation,
            position,
        ]
    )


def load_coefficients(command: Command, t: ArrayLike, g: float = 9.81) -> np.ndarray:
    """Time functions multiplying ``M @ load_fields``: (n_t, 4) =
    ``(-g sin theta, -g cos theta, -alpha, Omega^2)`` (weight in the body frame, tangential and
    centripetal inertia of the rigid motion)."""
    theta, rate, accel = command.theta(t), command.rate(t), command.accel(t)
    return np.column_stack([-g * np.sin(theta), -g * np.cos(theta), -accel, rate**2])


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
    g : float
        Gravity (m/s^2), along -Y of the fixed frame (the robot moves in a vertical plane).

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
        g: float = 9.81,
        element: str = "euler-bernoulli",
    ) -> None:
        if not isinstance(manipulator, Manipulator):
            raise TypeError(f"manipulator must be a Manipulator, got {type(manipulator).__name__}")
        self.body = manipulator.with_angles((0.0, *manipulator.joint_angles_deg[1:]))
        if manipulator.base != "clamped":
            self.body = Manipulator(
                self.body.arms,
                self.body.joint_angles_deg,
                "clamped",
                self.body.tip_mass,
                self.body.tip_inertia,
                self.body.hub_inertia,
            )
        n = self.body.elements_per_arm(elements_per_arm, nodes)
        self.zeta = damping_ratio(damping)
        self.g = check.finite("g", g, "m/s^2")
        n_free = len(mesh_model(self.body, n).free_dofs)
        k = n_free if n_modes is None else check.n_modes(n_modes, n_free)
        result = modal(self.body, elements_per_arm=n, n_modes=k, method="eigh", element=element)
        self.modal = result
        self.mesh = result.mesh
        self.omega = result.omega
        assert result.modes is not None  # method "eigh" returns the vectors
        self.modes: np.ndarray = result.modes  # (n_dof, k), M-orthonormal
        self.n_free = n_free
        self.K, self.M = apply_boundary_conditions(result.K, result.M, self.mesh)
        self.fields = result.M @ load_fields(self.mesh)  # (n_dof, 4): M times the rigid fields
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

    def physical_load(self, command: Command, t: ArrayLike) -> np.ndarray:
        """Consistent nodal loads on the free DOF at times t, (n_t, n_free)."""
        return load_coefficients(command, t, self.g) @ self.fields[self.mesh.free_dofs].T

    def static_coordinates(self, theta: ArrayLike) -> np.ndarray:
        """Modal coordinates of the static sag under the weight at base angle(s) theta (rad)."""
        theta = np.atleast_1d(np.asarray(theta, dtype=float))
        s = np.column_stack([-self.g * np.sin(theta), -self.g * np.cos(theta)])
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

    def default_dt(self, command: Command) -> float:
        """``SAMPLES_PER_PERIOD`` samples per period of mode 1, and at least 200 per move."""
        return min(2 * np.pi / self.omega1 / SAMPLES_PER_PERIOD, command.end_time / 200)

    def simulate(
        self, command: Command, dt: float | None = None, settle: float | None = None
    ) -> Response:
        """Integrate the modal equations for the base command (from rest in static equilibrium)
        until ``settle`` s (default four periods of mode 1) after the end of the move.

        The step is shortened so that the end of the move falls on a sample. The integration
        is exact for the load interpolated linearly between samples; its difference from the
        smooth load, ``O(dt^2 f'')``, is what remains, and a mode with ``omega dt`` near a
        multiple of 2 pi can pick it up (aliasing). The default step resolves mode 1.
        """
        dt = self.default_dt(command) if dt is None else check.positive("dt", dt, "s")
        settle = (
            SETTLE_PERIODS * 2 * np.pi / self.omega1
            if settle is None
            else check.non_negative("settle", settle, "s")
        )
        n_move = max(int(np.ceil(command.end_time / dt - 1e-9)), 1)
        dt = command.end_time / n_move
        n_total = n_move + int(np.ceil(settle / dt - 1e-9))
        if n_total + 1 > MAX_SAMPLES:
            raise ValueError(
                f"the move needs {n_total + 1} samples at dt = {dt:.3g} s, more than "
                f"{MAX_SAMPLES}: give a larger dt (the integration is exact for any dt; "
                f"dt < {2 * np.pi / self.omega1 / 8:.3g} s resolves the first mode)"
            )
        t = dt * np.arange(n_total + 1)
        p = load_coefficients(command, t, self.g) @ self.modal_fields.T
        x0 = np.column_stack([p[0] / self.omega**2, np.zeros(self.n_modes)])
        eta, eta_dot = integrate_modal(self.omega, self.zeta, dt, p, x0)
        return Response(self, command, t, n_move, eta, eta_dot)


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
    g: float = 9.81,
    dt: float | None = None,
    settle: float | None = None,
) -> Response:
    """Rigid vs flexible end of the arm for one base move, optionally input-shaped.

    The shaper ("zv" or "zvd") is designed for the computed first frequency and ``damping``,
    unless ``design_omega`` (rad/s) is given. See :class:`RotatingArm` for the model.

    >>> import flexarm as fa
    >>> r = simulate(fa.paper_manipulator(joint_angles_deg=(0, 0)), move_time=0.4, nodes=9)
    >>> round(r.arm.omega1, 2), bool(r.residual_amplitude > 1e-4)
    (38.96, True)
    """
    check.choice("shaper", shaper, SHAPERS)
    command = command_for(move, move_time, angle_deg, start_deg)
    arm = RotatingArm(manipulator, elements_per_arm, nodes, n_modes, damping, g)
    w = arm.omega1 if design_omega is None else check.positive("design_omega", design_omega)
    return arm.simulate(shape(command, make_shaper(shaper, w, arm.zeta)), dt, settle)
