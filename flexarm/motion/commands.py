"""Base-joint commands: the cycloidal rest-to-rest move, a move convolved with an input shaper,
and the named moves of the CLI ("turn", "rest-to-rest")."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .. import _validate as check
from .. import spec
from .shapers import Shaper

MOVES = ("turn", "rest-to-rest")


@dataclass(frozen=True)
class Cycloidal:
    """A rest-to-rest cycloidal move of the base joint through ``angle`` (rad) in ``duration`` (s).

    ``theta(t) = start + angle (t / T - sin(2 pi t / T) / (2 pi))`` for 0 <= t <= T, constant
    outside: velocity and acceleration are zero at both ends, the acceleration is continuous.

    >>> move = Cycloidal(np.pi / 2, 1.0)
    >>> float(move.theta(1.0)), float(move.rate(0.5)), float(move.accel(0.25))
    (1.5707963267948966, 3.141592653589793, 9.869604401089358)
    """

    angle: float
    duration: float
    start: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "angle", check.finite("angle", self.angle, "rad"))
        object.__setattr__(self, "duration", spec.check("move_time", self.duration))
        object.__setattr__(self, "start", check.finite("start", self.start, "rad"))
        square = self.duration**2  # 0 for a subnormal duration
        if not (square > 0 and math.isfinite(2 * math.pi * abs(self.angle) / square)):
            raise ValueError(
                "move_time must be long enough for a finite peak acceleration "
                f"(2 pi angle / T^2), got {check.shown(self.duration)} s"
            )

    @property
    def end_time(self) -> float:
        """Time at which the move ends (s)."""
        return self.duration

    def _phase(self, t):
        t = np.asarray(t, dtype=float)
        return np.clip(t / self.duration, 0.0, 1.0), (t > 0) & (t < self.duration)

    def theta(self, t: ArrayLike) -> np.ndarray:
        """Joint angle (rad) at times ``t`` (s)."""
        s, _ = self._phase(t)
        return self.start + self.angle * (s - np.sin(2 * np.pi * s) / (2 * np.pi))

    def rate(self, t: ArrayLike) -> np.ndarray:
        """Joint rate ``Omega = theta'`` (rad/s) at times ``t``."""
        s, inside = self._phase(t)
        return np.where(inside, self.angle / self.duration * (1 - np.cos(2 * np.pi * s)), 0.0)

    def accel(self, t: ArrayLike) -> np.ndarray:
        """Joint acceleration ``alpha = theta''`` (rad/s^2) at times ``t``."""
        s, inside = self._phase(t)
        a = 2 * np.pi * self.angle / self.duration**2
        return np.where(inside, a * np.sin(2 * np.pi * s), 0.0)


@dataclass(frozen=True, eq=False)
class ShapedCommand:
    """A joint command convolved with a shaper: ``theta_s(t) = sum_i A_i theta(t - t_i)``."""

    command: Cycloidal
    shaper: Shaper

    @property
    def end_time(self) -> float:
        """Time at which the shaped move ends (s): the move plus the shaper's last impulse."""
        return self.command.end_time + self.shaper.duration

    def _sum(self, name, t):
        t = np.asarray(t, dtype=float)
        f = getattr(self.command, name)
        return sum(
            a * f(t - ti) for ti, a in zip(self.shaper.times, self.shaper.amplitudes, strict=True)
        )

    def theta(self, t: ArrayLike) -> np.ndarray:
        """Shaped joint angle (rad) at times ``t`` (s)."""
        return self._sum("theta", t)

    def rate(self, t: ArrayLike) -> np.ndarray:
        """Shaped joint rate (rad/s) at times ``t``."""
        return self._sum("rate", t)

    def accel(self, t: ArrayLike) -> np.ndarray:
        """Shaped joint acceleration (rad/s^2) at times ``t``."""
        return self._sum("accel", t)


#: A base-joint command: ``theta``, ``rate``, ``accel`` of t and an ``end_time``.
Command = Cycloidal | ShapedCommand


def shape(command: Cycloidal, shaper: Shaper | None) -> Command:
    """``command`` convolved with ``shaper`` (the command itself if shaper is None)."""
    return command if shaper is None else ShapedCommand(command, shaper)


def command_for(
    move: str, move_time: float, angle_deg: float | None = None, start_deg: float = 0.0
) -> Cycloidal:
    """The cycloidal base command: a full 360 deg ``"turn"`` or a ``"rest-to-rest"`` move
    through ``angle_deg`` (default 90 deg), starting at ``start_deg``; both angles within
    +-3600 deg (:func:`flexarm._validate.angle`).

    >>> command_for("turn", 2.0).angle == 2 * np.pi
    True
    """
    check.choice("move", move, MOVES)
    if angle_deg is not None:
        angle_deg = spec.check("move_angle", angle_deg, "angle_deg")
    if move == "turn":
        if angle_deg is not None and angle_deg != 360.0:
            raise ValueError(
                f"angle_deg applies to move 'rest-to-rest' (a turn is 360 deg), "
                f"got {check.shown(angle_deg)}"
            )
        angle_deg = 360.0
    elif angle_deg is None:
        angle_deg = 90.0
    angle = np.radians(angle_deg)
    start = np.radians(spec.check("joint_angle", start_deg, "start_deg"))
    return Cycloidal(angle, spec.check("move_time", move_time), start)


__all__ = [
    "Command",
    "Cycloidal",
    "MOVES",
    "ShapedCommand",
    "command_for",
    "shape",
]
