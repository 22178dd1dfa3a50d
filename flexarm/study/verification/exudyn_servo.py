"""Exudyn's robot (:func:`flexarm.references.exudyn.build_robot`) with the hub driven by a PD
motor: the independent check of :func:`flexarm.motion.feedback.simulate_pd`.

An ``ObjectConnectorCoordinateSpringDamper`` between the ground and the hub's rotation
coordinate q applies ``f = k (q - offset(t)) + d q'`` through its ``springForceUserFunction``,
saturated at ``+-torque_limit``, with ``offset(t) = theta_ref(t) - theta_ref(0)``; Exudyn
applies ``-f``, so the torque is ``kp (theta_ref - theta) - kd theta'`` as in
:class:`flexarm.motion.feedback.Motor` (exudyn 1.13.6, ``itemInterface.py``).
:func:`simulate_pd_exudyn` runs ``simulate_pd``'s move on it with the same figures of merit
(:class:`~flexarm.motion.closed_loop.ServoMetrics`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from flexarm import _validate as check
from flexarm.model import Manipulator
from flexarm.motion.closed_loop import ServoMetrics
from flexarm.motion.commands import Command, command_for, shape
from flexarm.motion.feedback import FEEDBACK_SETTLE_PERIODS, Motor, check_hub_inertia
from flexarm.motion.multibody import EXUDYN_DT
from flexarm.motion.rotating import RotatingArm
from flexarm.motion.samples import run_samples
from flexarm.motion.shapers import check_design, make_shaper
from flexarm.references.exudyn import (
    ELEMENTS_PER_ARM,
    _settings,
    _solve_static,
    build_robot,
    integrate,
)
from flexarm.spec import STANDARD_GRAVITY


@dataclass(frozen=True)
class ServoGains:
    """kp (N m/rad), kd (N m s/rad), the hub's inertia (kg m^2), the torque limit (N m or
    None)."""

    kp: float
    kd: float
    hub_inertia: float
    torque_limit: float | None = None

    def torque(self, error: float, rate: float) -> float:
        """The saturated motor torque for the tracking error and the hub rate."""
        tau = self.kp * error - self.kd * rate
        if self.torque_limit is None:
            return tau
        return float(np.clip(tau, -self.torque_limit, self.torque_limit))


@dataclass(frozen=True)
class ServoHistory:
    """Times (s), hub angle (rad) and rate (rad/s), tip (n_t, 2) in the fixed frame, motor
    torque (N m) and the wall time of Exudyn's static and dynamic solves (s)."""

    t: np.ndarray
    theta: np.ndarray
    rate: np.ndarray
    tip: np.ndarray
    torque: np.ndarray
    wall_time: float


def _drive(gains: ServoGains):
    """The ``servo`` argument of :func:`build_robot`: the PD spring-damper on the hub."""

    def add(ii, mbs, ground, coordinate, offset: Callable[[float], float]) -> float:
        def force(mbs, t, item, displacement, velocity, stiffness, damping, off):
            return -gains.torque(offset(t) - displacement, velocity)

        mbs.AddObject(
            ii.ObjectConnectorCoordinateSpringDamper(
                markerNumbers=[ground, coordinate],
                stiffness=gains.kp,
                damping=gains.kd,
                springForceUserFunction=force,
            )
        )
        return gains.hub_inertia

    return add


def exudyn_servo_response(
    robot: Manipulator,
    theta_ref: Callable[[float], float],
    gains: ServoGains,
    t_end: float,
    dt: float,
    gravity: float = STANDARD_GRAVITY,
    elements_per_arm: int = ELEMENTS_PER_ARM,
) -> ServoHistory:
    """The robot on the PD motor tracking ``theta_ref(t)`` (rad), from rest in its static
    equilibrium at ``theta_ref(0)`` (the weight's offset held by kp), integrated by Exudyn's
    generalized-alpha (spectral radius 1: the trapezoidal rule's second order, no numerical
    damping) with the fixed step dt."""
    t_end, dt = check.positive("t_end", t_end, "s"), check.positive("dt", dt, "s")
    steps = max(1, round(t_end / dt))
    model = build_robot(robot, theta_ref, gravity, elements_per_arm, servo=_drive(gains))
    exu, mbs = model.exu, model.mbs
    from exudyn import itemInterface as ii

    sensors = [
        mbs.AddSensor(
            ii.SensorNode(
                nodeNumber=node, storeInternal=True, writeToFile=False, outputVariableType=kind
            )
        )
        for node, kind in (
            (model.tip_node, exu.OutputVariableType.Position),
            (model.hub_node, exu.OutputVariableType.Coordinates),
            (model.hub_node, exu.OutputVariableType.Coordinates_t),
        )
    ]
    wall = integrate(exu, mbs, model, steps, dt, 1.0, gravity)
    tip, hub, hub_t = (np.asarray(mbs.GetSensorStoredData(s), dtype=float) for s in sensors)
    t = tip[:, 0]
    theta, rate = model.theta0 + hub[:, 3], hub_t[:, 3]
    ref = np.array([float(theta_ref(s)) for s in t])
    torque = np.array([gains.torque(e, r) for e, r in zip(ref - theta, rate, strict=True)])
    return ServoHistory(t, theta, rate, tip[:, 1:3], torque, wall)


def exudyn_servo_static(
    robot: Manipulator,
    theta_ref: float,
    gains: ServoGains,
    gravity: float = STANDARD_GRAVITY,
    elements_per_arm: int = ELEMENTS_PER_ARM,
) -> tuple[np.ndarray, float]:
    """The tip (x, y) and the hub angle (rad) of the robot held by the motor at ``theta_ref``
    against its weight: Exudyn's geometrically nonlinear static solution."""
    theta_ref = check.finite("theta_ref", theta_ref, "rad")
    model = build_robot(robot, lambda t: theta_ref, gravity, elements_per_arm, servo=_drive(gains))
    if gravity:
        _solve_static(model, _settings(model.exu))
    mbs, out = model.mbs, model.exu.OutputVariableType
    tip = np.asarray(mbs.GetNodeOutput(model.tip_node, out.Position), dtype=float)[:2]
    hub = np.asarray(mbs.GetNodeOutput(model.hub_node, out.Coordinates), dtype=float)
    return tip, model.theta0 + float(hub[2])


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


@dataclass(frozen=True)
class ServoInputs:
    """What :func:`simulate_pd_exudyn` hands Exudyn: the robot without its hub inertia (Exudyn's
    hub body carries it), the command, the gains, the step (s), the samples up to the move's
    end and in all, the gravity (m/s^2) and the cables per arm."""

    arms: Manipulator
    command: Command
    gains: ServoGains
    dt: float
    n_move: int
    n_total: int
    gravity: float
    elements_per_arm: int

    def theta(self, t: float) -> float:
        """The hub command at ``t`` (rad)."""
        return float(self.command.theta(t))


def pd_exudyn_inputs(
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
) -> ServoInputs:
    """The inputs of :func:`simulate_pd_exudyn`'s run for these arguments (its parameters),
    checked as it checks them; nothing is integrated."""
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
    arms = dataclasses.replace(manipulator, hub_inertia=0.0)
    return ServoInputs(arms, command, gains, dt, n_move, n_total, gravity, n)


def simulate_pd_exudyn(
    manipulator: Manipulator,
    kp: float,
    kd: float = 0.0,
    *args,
    runner: Callable[..., ServoHistory] | None = None,
    **kwargs,
) -> ExudynClosedLoop:
    """:func:`flexarm.motion.feedback.simulate_pd`'s move (same command, shaper designed on the
    same coupled omega_1 of flexarm's default mesh, same default observation time) on Exudyn's
    robot, step ``dt`` (default :data:`~flexarm.motion.multibody.EXUDYN_DT`), shortened so
    that the move ends on a sample. Undamped, no payload (Exudyn's model). The arguments are
    :func:`pd_exudyn_inputs`'s; ``runner`` integrates: :func:`exudyn_servo_response` (default)
    or a function of its arguments with its result (such as a store of earlier runs)."""
    inputs = pd_exudyn_inputs(manipulator, kp, kd, *args, **kwargs)
    arms, command, gains, dt = inputs.arms, inputs.command, inputs.gains, inputs.dt
    gravity, n = inputs.gravity, inputs.elements_per_arm
    history = (exudyn_servo_response if runner is None else runner)(
        arms, inputs.theta, gains, inputs.n_total * dt, dt, gravity, n
    )
    final = float(command.theta(command.end_time))
    tip_final, theta_final = exudyn_servo_static(arms, final, gains, gravity, n)
    move_index = int(np.argmin(np.abs(history.t - command.end_time)))
    return ExudynClosedLoop(history, command, move_index, tip_final, theta_final)


__all__ = [
    "ExudynClosedLoop",
    "ServoGains",
    "ServoHistory",
    "ServoInputs",
    "exudyn_servo_response",
    "exudyn_servo_static",
    "pd_exudyn_inputs",
    "simulate_pd_exudyn",
]
