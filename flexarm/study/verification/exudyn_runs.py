"""Exudyn's runs read from the cache of its histories
(:mod:`~flexarm.study.verification.exudyn_cache`) when the cache holds that very run, else
made live: the ``runner`` that :func:`~flexarm.study.model_comparison.exudyn_run` (notebook
10a) and the closed-loop tests give :func:`~flexarm.motion.multibody.simulate_exudyn` and
:func:`~flexarm.study.verification.exudyn_servo.simulate_pd_exudyn`."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable

from flexarm.model import Manipulator
from flexarm.references import exudyn as fx
from flexarm.spec import STANDARD_GRAVITY
from flexarm.study.verification import exudyn_servo as servo
from flexarm.study.verification.exudyn_cache import (
    HISTORIES,
    KEY_RTOL,
    REGENERATE,
    Run,
    StaleCacheError,
    differences,
    history,
    key,
    stored_keys,
)

#: The entries of a key that come from the code rather than the run (a change means a stale
#: cache, not another run).
CODE_ENTRIES = frozenset({"exudyn", "source", "newton_tolerance"})
#: How this process's runs of :func:`stored_or_live` were obtained: "stored" or "live".
SOURCES: Counter = Counter()


def matching(run: Run) -> str | None:
    """The name of the cached run whose key equals ``run``'s (to :data:`KEY_RTOL`), or None.

    Raises StaleCacheError if a cached run differs from it only in entries of the code
    (:data:`CODE_ENTRIES`): the cache predates the code."""
    current = key(run)
    for name, stored in stored_keys().items():
        changed = differences(stored, current)
        if not changed:
            return name
        if set(changed) <= CODE_ENTRIES:
            raise StaleCacheError(
                f"cached Exudyn run {name!r} is stale ({', '.join(changed)} changed): "
                f"run {REGENERATE}"
            )
    return None


def _stored_or_live(run: Run) -> fx.ExudynResponse | servo.ServoHistory:
    name = matching(run)
    SOURCES["live" if name is None else "stored"] += 1
    return run.live() if name is None else history(name, run)


def stored_or_live(
    robot: Manipulator,
    theta1_of_t: Callable[[float], float],
    t_end: float,
    dt: float,
    gravity: float = 0.0,
    elements_per_arm: int = fx.ELEMENTS_PER_ARM,
) -> fx.ExudynResponse:
    """:func:`~flexarm.references.exudyn.exudyn_response` of these arguments: the cached history
    if the cache holds this very run (:func:`matching`), else Exudyn run now. Counted in
    :data:`SOURCES`."""
    run = Run(robot, theta1_of_t, max(1, round(t_end / dt)), dt, gravity, elements_per_arm)
    response = _stored_or_live(run)
    assert isinstance(response, fx.ExudynResponse)  # a run without gains
    return response


def stored_or_live_servo(
    robot: Manipulator,
    theta_ref: Callable[[float], float],
    gains: servo.ServoGains,
    t_end: float,
    dt: float,
    gravity: float = STANDARD_GRAVITY,
    elements_per_arm: int = fx.ELEMENTS_PER_ARM,
) -> servo.ServoHistory:
    """:func:`~flexarm.study.verification.exudyn_servo.exudyn_servo_response` of these
    arguments, as :func:`stored_or_live`."""
    steps = max(1, round(t_end / dt))
    response = _stored_or_live(Run(robot, theta_ref, steps, dt, gravity, elements_per_arm, gains))
    assert isinstance(response, servo.ServoHistory)  # a run with gains
    return response


def provenance() -> str:
    """Where this process's Exudyn runs came from, in one line (:data:`SOURCES`)."""
    stored, live = SOURCES["stored"], SOURCES["live"]
    return (
        f"Exudyn {fx.EXUDYN_VERSION}: {stored} runs read from {HISTORIES.name} (each run's "
        f"inputs equal to its stored key, numbers to {KEY_RTOL:g}), {live} run live"
    )


__all__ = [
    "CODE_ENTRIES",
    "SOURCES",
    "matching",
    "provenance",
    "stored_or_live",
    "stored_or_live_servo",
]
