"""The closed-loop move of :func:`flexarm.motion.feedback.simulate_pd` run by Exudyn: the same
command, PD law and hub inertia on Exudyn's geometrically exact robot
(:mod:`flexarm.references.exudyn_servo`), with the same figures of merit
(:class:`~flexarm.motion.closed_loop.ServoMetrics`), the tip compared with Exudyn's own static
tip held by the motor at the final reference angle."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .. import _validate as check
from ..model import Manipulator
from ..references.exudyn import ELEMENTS_PER_ARM
from ..references.exudyn_servo import (
    ServoGains,
    ServoHistory,
    exudyn_servo_response,
    exudyn_servo_static,
)
from ..spec import STANDARD_GRAVITY
from .closed_loop import ServoMetrics
from .commands import Command, command_for, shape
from .feedback import FEEDBACK_SETTLE_PERIODS, Motor, check_hub_inertia
from .multibody import EXUDYN_DT
from .rotating import RotatingArm
from .samples import run_samples
from .shapers import check_design, make_shaper


@dataclass(frozen=True, eq=False)
class ExudynClosedLoop(ServoMetrics):
    """Exudyn's closed-loop run: its history, the command, the move's end sample and the final
    static tip and hub angle."""

    history: ServoHistory
    command: Command
    move_index: int
    tip_final: np.ndarray
    theta_final: float

    @property
    def t(self) -> np.ndarray:  # type: ignore[override]
        return self.history.t

    @property
    def theta(self) -> np.ndarray:  # type: ignore[override]
        return self.history.theta

    @property
    def torque(self) -> np.ndarray:  # type: ignore[override]
        return self.history.torque

    def distance(self) -> np.ndarray:
        """Distance of the tip from its final static position at every sample (m)."""
        return np.linalg.norm(self.history.tip - self.tip_final, axis=1)


def simulate_pd_exudyn(
    manipulator: Manipulator,
    kp: float,
    kd: float = 0.0,
    move: str = "rest-to-rest",
    move_time: float = 1.0,
    angle_deg: float | None = None,
    shaper: str = "none",
    design_omega: float | None = None,
    hub_inertia: float | None = None,
    torque_limit: float | None = None,
    start_deg: float = 0.0,
    gravity: float = STANDARD_GRAVITY,
    dt: float | None = None,
    settle: float | None = None,
    elements_per_arm: int | None = None,
) -> ExudynClosedLoop:
    """:func:`flexarm.motion.feedback.simulate_pd`'s move (same command, shaper designed on the
    same coupled omega_1 of flexarm's default mesh, same default observation time) on Exudyn's
    robot, step ``dt`` (default :data:`~flexarm.motion.multibody.EXUDYN_DT`), shortened so
    that the move ends on a sample. Undamped, no payload (Exudyn's model)."""
    motor = Motor(kp, kd, torque_limit)
    design_omega = check_design(shaper, design_omega)
    if not isinstance(manipulator, Manipulator):
        raise TypeError(f"manipulator must be a Manipulator, got {type(manipulator).__name__}")
    j = check_hub_inertia(manipulator.hub_inertia if hub_inertia is None else hub_inertia)
    manipulator = dataclasses.replace(manipulator, hub_inertia=j)
    base = command_for(move, move_time, angle_deg, start_deg)
    linear = RotatingArm(manipulator, gravity=gravity)
    w = linear.design_omega(base) if design_omega is None else design_omega
    command = shape(base, make_shaper(shaper, w, 0.0))
    dt = EXUDYN_DT if dt is None else check.positive("dt", dt, "s")
    settle = (
        FEEDBACK_SETTLE_PERIODS * linear.period1
        if settle is None
        else check.non_negative("settle", settle, "s")
    )
    dt, n_move, n_total = run_samples(command.end_time, dt, settle)
    gains = ServoGains(motor.kp, motor.kd, j, motor.torque_limit)
    n = ELEMENTS_PER_ARM if elements_per_arm is None else elements_per_arm
    # the robot without its hub inertia: Exudyn's hub body carries it (build_robot)
    arms = dataclasses.replace(manipulator, hub_inertia=0.0)
    history = exudyn_servo_response(
        arms, lambda t: float(command.theta(t)), gains, n_total * dt, dt, gravity, n
    )
    final = float(command.theta(command.end_time))
    tip_final, theta_final = exudyn_servo_static(arms, final, gains, gravity, n)
    move_index = int(np.argmin(np.abs(history.t - command.end_time)))
    return ExudynClosedLoop(history, command, move_index, tip_final, theta_final)


__all__ = [
    "ExudynClosedLoop",
    "simulate_pd_exudyn",
]
