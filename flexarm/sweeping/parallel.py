"""The chunks of :func:`~flexarm.sweeping.sweep` on several processes, with a progress bar.

:func:`solve_chunks` solves the same chunks (one ``np.array_split`` of the configurations,
whatever the number of workers) by the same function, each under one BLAS thread, in this
process (``workers=1``) or in a pool of ``workers`` processes (``concurrent.futures``, the
platform's default start method, :data:`START_METHOD`). Nothing relies on a fork: each worker
builds its own chain from picklable inputs, so ``spawn`` and ``forkserver`` work as well (the
default on macOS, Windows and Python >= 3.14, where a script must call :func:`flexarm.sweep`
under ``if __name__ == "__main__":``, as for any process pool). A chunk's result depends only
on the chunk (fixed random starts) and each runs under one BLAS thread, so the frequencies are
bit for bit those of ``workers=1`` on the same machine (``tests/test_sweep_parallel.py``).
A pool costs about a second to start (each worker imports NumPy, SciPy and flexarm): it is
used only for sweeps of at least :data:`PARALLEL_MIN_NODES` configuration-nodes.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from numbers import Integral
from typing import Any

import numpy as np

from .. import _validate as check
from .._threads import single_blas_thread

#: Configurations times nodes below which a sweep runs in this process whatever ``workers``
#: says (about 0.5 s of work at 10 000 configuration-nodes per ms: a pool's start would cost
#: more than it saves).
PARALLEL_MIN_NODES = 500_000
#: The default progress bar (``progress=None``) is shown for sweeps of at least this many
#: configuration-nodes (a few seconds), and only on a terminal.
PROGRESS_MIN_NODES = 2_000_000

#: The pool's start method: None for the platform's default (multiprocessing.get_context()).
START_METHOD: str | None = None

_WORKER: dict[str, Any] = {}


def cpu_cores() -> int:
    """The cores this process may run on (``os.sched_getaffinity``, else ``os.cpu_count``)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1


def worker_count(workers) -> int:
    """``workers`` checked: an integer >= 1, or -1 or None for every core (:func:`cpu_cores`)."""
    if workers is None or (
        isinstance(workers, Integral) and not isinstance(workers, bool) and workers == -1
    ):
        return cpu_cores()
    if isinstance(workers, bool) or not isinstance(workers, Integral) or workers < 1:
        raise ValueError(
            f"workers must be an integer >= 1, or -1 or None (all {cpu_cores()} cores), got "
            f"{check.shown(workers)}"
        )
    return int(workers)


def show_progress(progress, size: int) -> bool:
    """``progress`` checked (True, False or None): None shows the bar for sweeps of at least
    :data:`PROGRESS_MIN_NODES` configuration-nodes when stderr is a terminal (never in a
    notebook, whose stderr is not)."""
    if progress is None:
        isatty = getattr(sys.stderr, "isatty", None)
        return size >= PROGRESS_MIN_NODES and bool(isatty and isatty())
    if not isinstance(progress, bool):
        raise ValueError(
            f"progress must be True, False or None (auto), got {check.shown(progress)}"
        )
    return progress


def _start(make_chain: Callable, args: tuple, solve: Callable) -> None:
    """A worker's initializer: its own chain (what every chunk shares), built once."""
    _WORKER["chain"], _WORKER["solve"] = make_chain(*args), solve


def _solve(task: tuple[np.ndarray, int]):
    angles, n_modes = task
    with single_blas_thread():
        return _WORKER["solve"](_WORKER["chain"], angles, n_modes)


def solve_chunks(make_chain, args, solve, chain, angles, n_modes, chunks, workers, bar):
    """``solve(chain, angles[idx], n_modes)`` for each index array of ``chunks``, in order:
    returns omega^2 and the error estimates (len(angles), n_modes). With ``workers`` > 1
    the chunks go to a pool whose workers build their chain as ``make_chain(*args)``; ``bar``
    (a tqdm bar or None) advances by one per chunk."""
    w2, error = np.empty((len(angles), n_modes)), np.empty((len(angles), n_modes))
    workers = min(workers, len(chunks))
    if workers <= 1:
        with single_blas_thread():  # stacks of tiny matrices: BLAS threads only contend
            for idx in chunks:
                w2[idx], error[idx] = solve(chain, angles[idx], n_modes)
                if bar is not None:
                    bar.update(1)
        return w2, error
    context = multiprocessing.get_context(START_METHOD)
    with ProcessPoolExecutor(
        workers, mp_context=context, initializer=_start, initargs=(make_chain, args, solve)
    ) as pool:
        tasks = ((angles[idx], n_modes) for idx in chunks)
        for idx, (w, e) in zip(chunks, pool.map(_solve, tasks), strict=True):
            w2[idx], error[idx] = w, e
            if bar is not None:
                bar.update(1)
    return w2, error


def progress_bar(enabled: bool, total: int):
    """A tqdm bar of ``total`` chunks on stderr, or None."""
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, desc="fa.sweep", unit="chunk", file=sys.stderr, leave=False)


__all__ = [
    "PARALLEL_MIN_NODES",
    "PROGRESS_MIN_NODES",
    "START_METHOD",
    "cpu_cores",
    "progress_bar",
    "show_progress",
    "solve_chunks",
    "worker_count",
]
