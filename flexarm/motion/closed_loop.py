"""The closed-loop time response of :func:`flexarm.motion.feedback.simulate_pd` and its
figures of merit: the tip's settling time to :data:`SETTLE_TOLERANCE`, the peak motor torque,
the hub's overshoot and the residual distance after the move (the tip from its final rest
position: the arm's vibration and, while the hub has not settled, the hub's own swing)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from .._numerics import rotate
from .commands import Command

#: The tip is settled once it stays within this distance of its final static position (m).
SETTLE_TOLERANCE = 1e-3


class ServoMetrics:
    """The figures of merit of a closed-loop run, from its ``t``, ``move_index``, ``torque``,
    ``theta``, ``theta_final`` (the hub's final static angle), ``command`` and ``distance()``
    (the tip's distance from its final static position at every sample); shared by flexarm's
    run and Exudyn's (:mod:`flexarm.study.verification.exudyn_servo`)."""

    t: np.ndarray
    move_index: int
    torque: np.ndarray
    command: Command
    theta: np.ndarray
    theta_final: float

    def distance(self) -> np.ndarray:  # pragma: no cover - defined by each run
        raise NotImplementedError

    @property
    def residual_amplitude(self) -> float:
        """Largest distance of the tip from its final static position after the move (m)."""
        return float(self.distance()[self.move_index :].max())

    @property
    def settling_time(self) -> float | None:
        """Time (s, from the move's start) after which the tip stays within
        :data:`SETTLE_TOLERANCE` of its final static position; None if it is still outside
        at the end of the run."""
        outside = np.flatnonzero(self.distance() > SETTLE_TOLERANCE)
        if not len(outside):
            return 0.0
        last = int(outside[-1])
        if last == len(self.t) - 1:
            return None
        d = self.distance()  # the crossing interpolated linearly between the two samples
        frac = (d[last] - SETTLE_TOLERANCE) / (d[last] - d[last + 1])
        return float(self.t[last] + frac * (self.t[last + 1] - self.t[last]))

    @property
    def peak_torque(self) -> float:
        return float(np.abs(self.torque).max())

    @property
    def hub_overshoot_deg(self) -> float:
        """Largest excursion of the hub past its final static angle, in the move's direction
        (deg, >= 0)."""
        direction = np.sign(self.command.theta(self.command.end_time) - self.command.theta(0.0))
        return float(max(0.0, np.degrees((direction * (self.theta - self.theta_final)).max())))


@dataclass(frozen=True, eq=False)
class ClosedLoopResponse(ServoMetrics):
    """The closed-loop time response: times, hub angle and rate, modal coordinates, torque."""

    servo: Any  # the ServoArm of flexarm.motion.feedback
    command: Command
    t: np.ndarray
    move_index: int
    y: np.ndarray  # (n_t, 2k + 2): theta, eta, Omega, eta'
    torque: np.ndarray
    final: np.ndarray  # the static state at the final reference angle

    @property
    def theta(self) -> np.ndarray:  # type: ignore[override]
        return self.y[:, 0]

    @property
    def theta_final(self) -> float:  # type: ignore[override]
        return float(self.final[0])

    @property
    def move_end(self) -> float:
        return float(self.t[self.move_index])

    def _tip(self, y: np.ndarray) -> np.ndarray:
        arm = self.servo.arm
        k = self.servo.k
        u = y[..., 1 : 1 + k] @ arm.modes[arm.tip_dofs].T
        body = arm.tip_body + u
        theta = np.atleast_1d(y[..., 0])
        return rotate(theta, np.atleast_2d(body))

    @cached_property
    def tip(self) -> np.ndarray:
        """The end of the arm in the fixed frame (n_t, 2), hub rotation and deflection."""
        return self._tip(self.y)

    @cached_property
    def tip_final(self) -> np.ndarray:
        """The end of the arm at the final static equilibrium (2,)."""
        return self._tip(self.final)[0]

    def distance(self) -> np.ndarray:
        """Distance of the tip from its final static position at every sample (m)."""
        return np.linalg.norm(self.tip - self.tip_final, axis=1)

    def summary(self) -> dict:
        """The numbers ``simulate --control pd`` prints."""
        shaper = getattr(self.command, "shaper", None)
        m = self.servo.motor
        return {
            "control": "pd",
            "kp_N_m_rad": m.kp,
            "kd_N_m_s_rad": m.kd,
            "torque_limit_N_m": m.torque_limit,
            "hub_inertia_kg_m2": float(self.servo.arm.body.hub_inertia),
            "settling_time_s": self.settling_time,
            "settle_tolerance_m": SETTLE_TOLERANCE,
            "peak_torque_N_m": self.peak_torque,
            "hub_overshoot_deg": self.hub_overshoot_deg,
            "residual_amplitude_m": self.residual_amplitude,
            "shaper": "none" if shaper is None else shaper.name,
            "design_omega_rad_s": None if shaper is None else shaper.omega,
            "move_end_s": self.move_end,
            "n_modes": self.servo.k,
            "physics": self.servo.physics,
        }


__all__ = [
    "SETTLE_TOLERANCE",
    "ClosedLoopResponse",
    "ServoMetrics",
]
