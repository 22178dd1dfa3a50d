"""The sample budget of a simulation: at most :data:`MAX_SAMPLES` time samples, refused in one
line before any array is made, with the time step or move time that would fit."""

from __future__ import annotations

import numpy as np

#: Largest number of time samples of one simulation (memory: 16 bytes per sample and mode).
MAX_SAMPLES = 400_000


def check_samples(end_time: float, settle: float, dt: float, max_dt: float) -> None:
    """Refuse, before any integer conversion, a run of more than MAX_SAMPLES samples."""
    with np.errstate(over="ignore"):
        n = float(np.float64(end_time) / dt + np.float64(settle) / dt)
    if not n <= MAX_SAMPLES:  # inf and nan included; the exact count is checked after
        raise samples_error(n, end_time, settle, dt, max_dt)


def samples_error(
    n: float, end_time: float, settle: float, dt: float, max_dt: float
) -> ValueError:
    """The refusal of a run of ``n`` samples of ``dt`` s (a move of ``end_time`` s, then
    ``settle`` s), saying which dt (at most ``max_dt``, T1 / 8) or move time would fit."""
    span = end_time + settle
    need = span / (MAX_SAMPLES - 2)
    if need <= min(end_time, max_dt):
        advice = f"give dt >= {need:.3g} s (and dt <= T1/8 = {max_dt:.3g} s)"
    elif need > max_dt:
        advice = (
            f"give a shorter move_time: at dt = T1/8 = {max_dt:.3g} s the run may "
            f"last {MAX_SAMPLES * max_dt:.4g} s"
        )
    else:
        advice = f"give a longer move_time, at least {settle / (MAX_SAMPLES - 2):.3g} s"
    count = f"{n:.3g}" if np.isfinite(n) else "more than 1e308"
    return ValueError(
        f"the run needs {count} samples at a time step of {dt:.3g} s (move and shaper "
        f"{end_time:.4g} s, then {settle:.4g} s of free vibration), more than "
        f"MAX_SAMPLES = {MAX_SAMPLES}: {advice}"
    )


def run_samples(end_time: float, dt: float, settle: float) -> tuple[float, int, int]:
    """The time grid of a run: the step that divides the move into whole steps (at most
    ``dt``), the move's step count and the whole run's (move, then ``settle`` seconds of free
    vibration); a run of more than :data:`MAX_SAMPLES` samples is refused in one line.

    >>> run_samples(1.0, 0.3, 0.5)
    (0.25, 4, 6)
    """
    n_move = max(int(np.ceil(end_time / dt - 1e-9)), 1)
    dt = end_time / n_move
    n_total = n_move + int(np.ceil(settle / dt - 1e-9))
    if n_total + 1 > MAX_SAMPLES:
        raise ValueError(
            f"the run needs {n_total + 1} samples at dt = {dt:.3g} s (move and shaper "
            f"{end_time:.4g} s, then {settle:.4g} s of free vibration), more than "
            f"MAX_SAMPLES = {MAX_SAMPLES}: give a larger dt or a shorter move_time or settle"
        )
    return dt, n_move, n_total


__all__ = ["MAX_SAMPLES", "check_samples", "run_samples", "samples_error"]
