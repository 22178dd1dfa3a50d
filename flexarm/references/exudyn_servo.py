"""Exudyn's robot (:func:`flexarm.references.exudyn.build_robot`) with the hub driven by a PD
motor instead of prescribed: the independent check of :mod:`flexarm.motion.feedback`.

The hub (``ObjectRigidBody2D`` of rotary inertia ``hub_inertia``, x and y held) turns freely;
an ``ObjectConnectorCoordinateSpringDamper`` between the ground and the hub's rotation
coordinate applies the motor torque through its ``springForceUserFunction``
``f = k (q - offset(t)) + d q'``, saturated at ``+-torque_limit``, with q the hub's rotation
coordinate (its angle minus the initial one: coordinate markers measure displacements) and
``offset(t) = theta_ref(t) - theta_ref(0)``. Exudyn applies ``-f`` to the hub, so the torque is
``kp (theta_ref - theta) - kd theta'`` as in :class:`flexarm.motion.feedback.Motor`. The calls
follow the installed ``exudyn`` 1.13.6 (``itemInterface.py``: the user function's arguments
``mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import _validate as check
from ..model import Manipulator
from ..spec import STANDARD_GRAVITY
from .exudyn import ELEMENTS_PER_ARM, _settings, _solve_static, build_robot, integrate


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


__all__ = [
    "ServoGains",
    "ServoHistory",
    "exudyn_servo_response",
    "exudyn_servo_static",
]
