"""One :class:`~flexarm.motion.rotating.RotatingArm` per robot for a series of runs.

A run's modal reduction, coupling matrices and buckling check depend only on the robot, the
mesh, the modes kept, the damping, gravity (and for the check, the move), and are computed
the same way every time: :func:`flexarm.motion.feedback.simulate_pd` takes them from here, so
notebook 13's 40 closed-loop runs of five robots build five arms, not 40 (each 10 ms, and the
check of each move 16 ms); notebook 12's payload studies (:mod:`flexarm.study.payload`) take
one arm per payload for both of their moves. The arm handed out is shared: read it, never
modify it.
"""

from __future__ import annotations

import functools

from ..spec import STANDARD_GRAVITY
from .commands import Command
from .rotating import RotatingArm

#: Arms kept (least recently used first out): notebook 12's 41 payloads, each for two moves.
ARMS_KEPT = 64


@functools.lru_cache(maxsize=ARMS_KEPT)
def _arm(key: tuple) -> RotatingArm:
    return RotatingArm(*(value for _, value in key))


@functools.lru_cache(maxsize=4 * ARMS_KEPT)
def _checked(arm: RotatingArm, command: Command) -> None:
    arm.check_buckling(command)  # a refusal raises and is not kept


def _key(*values) -> tuple | None:
    key = tuple((type(v), v) for v in values)  # 1 and True, 0 and 0.0 stay apart
    try:
        hash(key)
    except TypeError:  # an unhashable argument: no reuse
        return None
    return key


def rotating_arm(
    manipulator,
    elements_per_arm=None,
    nodes=None,
    n_modes=None,
    damping=0.0,
    gravity=STANDARD_GRAVITY,
) -> RotatingArm:
    """``RotatingArm(manipulator, elements_per_arm, nodes, n_modes, damping, gravity)``, the
    same object again for the same arguments (:data:`ARMS_KEPT` kept).

    >>> import flexarm as fa
    >>> robot = fa.paper_manipulator(joint_angles_deg=(0, 0))
    >>> rotating_arm(robot, nodes=5) is rotating_arm(robot, nodes=5)
    True
    """
    key = _key(manipulator, elements_per_arm, nodes, n_modes, damping, gravity)
    if key is None:
        return RotatingArm(manipulator, elements_per_arm, nodes, n_modes, damping, gravity)
    return _arm(key)


def check_buckling(arm: RotatingArm, command: Command) -> None:
    """:meth:`RotatingArm.check_buckling` of ``command``, done once per arm and move."""
    if _key(command) is None:
        arm.check_buckling(command)
    else:
        _checked(arm, command)


__all__ = ["ARMS_KEPT", "check_buckling", "rotating_arm"]
