"""The base move of :func:`flexarm.motion.simulate` run by Exudyn (flexible multibody dynamics,
:mod:`flexarm.references.exudyn`): the same hub command, the tip measured the same way.

Exudyn's robot is geometrically exact (ANCF cables, large deflection, the weight's and the
centrifugal geometric stiffness, Coriolis and every coupling of the elastic and rigid motion), so
the difference from the linear :class:`~flexarm.motion.RotatingArm` is what the linear model
leaves out. Only the arms and the joint angles after the first are modelled: no damping, no
payload, a clamped hub.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .. import _validate as check
from .. import spec
from ..model import Manipulator
from ..references import exudyn as fx
from ..references.exudyn import (
    ELEMENTS_PER_ARM,
    ExudynResponse,
    exudyn_first_frequency,
    exudyn_response,
)
from ..spec import STANDARD_GRAVITY
from .commands import Command, command_for, shape
from .rotating import SETTLE_PERIODS, RotatingArm
from .samples import run_samples
from .shapers import check_design, make_shaper

#: Default time step of the Exudyn integration (s), ~T1/160 for the paper's robot (its residual
#: ~0.3 % from the dt -> 0 limit, second order).
EXUDYN_DT = 1e-3


@dataclass(frozen=True, eq=False)
class MultibodyResponse:
    """Exudyn's tip history for one base command, with the numbers of
    :meth:`flexarm.motion.Response.summary`.

    ``history`` is Exudyn's :class:`~flexarm.references.exudyn.ExudynResponse`; ``move_index``
    the sample at which the (shaped) move ends; ``static_final`` Exudyn's static tip (x, y) in
    the fixed frame at the final hub angle; ``omega1`` Exudyn's first frequency about the sag
    at the start angle (rad/s).
    """

    history: ExudynResponse
    command: Command
    move_index: int
    static_final: np.ndarray
    omega1: float
    reach: float  # the robot's length, the sum of its arm lengths (m)

    @property
    def t(self) -> np.ndarray:
        """Sample times (s)."""
        return self.history.t

    @property
    def move_end(self) -> float:
        """Time at which the move ends (s)."""
        return float(self.t[self.move_index])

    @property
    def error(self) -> np.ndarray:
        """Flexible minus rigid end-of-arm position in the fixed frame (n_t, 2), sag included."""
        return self.history.tip - self.history.rigid_tip

    @property
    def deflection_ratio(self) -> float:
        """Largest distance of the tip from the rigid tip over the robot's length, u / L (as
        :attr:`flexarm.motion.Response.deflection_ratio`; Exudyn is valid beyond 5 %)."""
        return float(np.linalg.norm(self.error, axis=1).max() / self.reach)

    @property
    def peak_error(self) -> float:
        """Largest distance between the flexible and rigid end of the arm (m), sag included."""
        return float(np.linalg.norm(self.error, axis=1).max())

    def residual(self) -> np.ndarray:
        """Distance of the end of the arm from its final static position after the move (m),
        from the move's end sample on (as :meth:`flexarm.motion.Response.residual`)."""
        after = self.history.tip[self.move_index :]
        return np.linalg.norm(after - self.static_final, axis=1)

    @property
    def residual_amplitude(self) -> float:
        """Largest residual distance over the observation window after the move (m)."""
        return float(self.residual().max())

    def summary(self) -> dict:
        """The keys of :meth:`flexarm.motion.Response.summary` (``n_modes`` None: Exudyn
        integrates every cable coordinate, no modal reduction; ``physics`` "nonlinear": the full
        geometrically exact model) and ``"method": "exudyn"``."""
        shaper = getattr(self.command, "shaper", None)
        return {
            "omega1_rad_s": self.omega1,
            "peak_error_m": self.peak_error,
            "residual_amplitude_m": self.residual_amplitude,
            "shaper": "none" if shaper is None else shaper.name,
            "move_end_s": self.move_end,
            "n_modes": None,
            "physics": "nonlinear",
            "design_omega_rad_s": None if shaper is None else shaper.omega,
            "deflection_ratio": self.deflection_ratio,
            "method": "exudyn",
        }


class ExudynInputs(NamedTuple):
    """What :func:`simulate_exudyn` hands Exudyn for one base move: the (shaped) hub command,
    the step ``dt`` (s), the samples up to the move's end and in all, the gravity (m/s^2) and
    the cables per arm."""

    command: Command
    dt: float
    n_move: int
    n_total: int
    gravity: float
    elements_per_arm: int

    def theta(self, t: float) -> float:
        """The hub angle at ``t`` (rad)."""
        return float(self.command.theta(t))


def exudyn_inputs(
    manipulator: Manipulator,
    move: str = "rest-to-rest",
    move_time: float = 1.0,
    angle_deg: float | None = None,
    shaper: str = "none",
    design_omega: float | None = None,
    start_deg: float = 0.0,
    gravity: float = STANDARD_GRAVITY,
    dt: float | None = None,
    settle: float | None = None,
    elements_per_arm: int | None = None,
) -> ExudynInputs:
    """The inputs of :func:`simulate_exudyn`'s run for these arguments (its parameters), checked
    as it checks them; nothing is integrated."""
    n, gravity = fx._check_robot(  # the refusals of Exudyn's model, written once there
        manipulator, gravity, ELEMENTS_PER_ARM if elements_per_arm is None else elements_per_arm
    )
    design_omega = check_design(shaper, design_omega)
    dt = EXUDYN_DT if dt is None else spec.check("dt", dt)
    base = command_for(move, move_time, angle_deg, start_deg)
    linear = RotatingArm(manipulator, gravity=gravity)
    if design_omega is not None:
        spec.check_design_omega(design_omega, linear.omega1)
    w = linear.design_omega(base) if design_omega is None else design_omega
    command = shape(base, make_shaper(shaper, w, 0.0))
    if dt > linear.max_dt():
        raise ValueError(
            f"dt must be at most T1/8 = {linear.max_dt():.4g} s (T1 = 2 pi / omega1, the first "
            f"period): the tip is sampled every step; got {check.shown(dt)}"
        )
    settle = (
        SETTLE_PERIODS * linear.period1
        if settle is None
        else check.non_negative("settle", settle, "s")
    )
    dt, n_move, n_total = run_samples(command.end_time, dt, settle)
    return ExudynInputs(command, dt, n_move, n_total, gravity, n)


def simulate_exudyn(
    manipulator: Manipulator,
    move: str = "rest-to-rest",
    move_time: float = 1.0,
    angle_deg: float | None = None,
    shaper: str = "none",
    design_omega: float | None = None,
    start_deg: float = 0.0,
    gravity: float = STANDARD_GRAVITY,
    dt: float | None = None,
    settle: float | None = None,
    elements_per_arm: int | None = None,
    runner: Callable[..., ExudynResponse] | None = None,
) -> MultibodyResponse:
    """Rigid vs flexible end of the arm for one base move, computed by Exudyn.

    The hub command is :func:`flexarm.motion.simulate`'s for the same arguments (the shaper
    designed on ``design_omega`` or on :meth:`~flexarm.motion.RotatingArm.design_omega`, the
    coupled omega_1 at the start angle). Exudyn
    (:func:`~flexarm.references.exudyn.exudyn_response`, ``elements_per_arm`` ANCF cables per
    arm) prescribes ``theta1(t)`` from rest in the static sag, for the move and ``settle`` s
    after it (default four periods of mode 1). ``dt`` (default :data:`EXUDYN_DT`, at most T1 / 8
    and :data:`~flexarm.motion.rotating.MAX_SAMPLES` samples) is shortened so that the move ends
    on a sample. The peak error and residual amplitude are as in
    :class:`~flexarm.motion.Response`, the residual measured from Exudyn's own (nonlinear) static
    tip at the final angle; ``omega1`` is Exudyn's about the sag at the start angle. Damping, a
    payload and a pinned or free base are refused. ``runner`` integrates:
    :func:`~flexarm.references.exudyn.exudyn_response` (default) or a function of its first six
    arguments with its result (such as a store of earlier runs).
    """
    inputs = exudyn_inputs(
        manipulator, move, move_time, angle_deg, shaper, design_omega, start_deg, gravity, dt,
        settle, elements_per_arm,
    )  # fmt: skip
    command, dt, _, n_total, gravity, n = inputs
    history = (exudyn_response if runner is None else runner)(
        manipulator, inputs.theta, n_total * dt, dt, gravity, n
    )
    final = np.degrees(float(command.theta(command.end_time)))
    start = np.degrees(float(command.theta(0.0)))
    static_final = fx.exudyn_static_tip(manipulator, final, gravity, n)
    omega1 = exudyn_first_frequency(manipulator, start, gravity, n)
    # the sample at the move's end (Exudyn's sensor writes every step, n_total + 1 samples)
    move_index = int(np.argmin(np.abs(history.t - command.end_time)))
    reach = sum(a.length for a in manipulator.arms)
    return MultibodyResponse(history, command, move_index, static_final, omega1, reach)


__all__ = [
    "EXUDYN_DT",
    "ExudynInputs",
    "MultibodyResponse",
    "exudyn_inputs",
    "simulate_exudyn",
]
