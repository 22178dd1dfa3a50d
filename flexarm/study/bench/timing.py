"""Timing and memory of one callable: medians of repeated runs, peak traced memory."""

from __future__ import annotations

import time
import tracemalloc
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from flexarm.results import AccuracyWarning


def median_time(fn: Callable[[], Any], repeats: int) -> float:
    """Median wall time (s) of ``repeats`` calls of ``fn()`` after one warm-up call."""
    fn()
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return float(np.median(times))


def timed(fn: Callable[[], Any], repeats: int) -> tuple[float, Any, bool]:
    """(median time, result, whether an AccuracyWarning was raised) of ``repeats`` calls.

    The first call counts (no warm-up): on the largest meshes one call is all there is.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", AccuracyWarning)
        t = time.perf_counter()
        result = fn()
        first = time.perf_counter() - t
        times = [first]
        for _ in range(repeats - 1):
            t = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t)
    flagged = any(issubclass(w.category, AccuracyWarning) for w in caught)
    return float(np.median(times)), result, flagged


def peak_memory(fn: Callable[[], Any]) -> int:
    """Peak memory (bytes) that tracemalloc sees during ``fn()`` (NumPy buffers included)."""
    tracemalloc.start()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            fn()
        return int(tracemalloc.get_traced_memory()[1])
    finally:
        tracemalloc.stop()


__all__ = [
    "median_time",
    "peak_memory",
    "timed",
]
