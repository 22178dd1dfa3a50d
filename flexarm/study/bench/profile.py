"""Where the time of one solve and of one sweep goes: the functions that take most of it."""

from __future__ import annotations

import cProfile
import pstats

import pandas as pd

from flexarm.analysis import modal
from flexarm.model import paper_manipulator
from flexarm.study.bench.measurements import sweep_angles
from flexarm.sweeping import sweep


def profile(fn, repeats: int, top: int = 8) -> pd.DataFrame:
    """The ``top`` functions by own time over ``repeats`` calls of ``fn``: their share of the
    total and their time per call (microseconds; profiling inflates the small ones)."""
    fn()
    profiler = cProfile.Profile()
    profiler.enable()
    for _ in range(repeats):
        fn()
    profiler.disable()
    stats = pstats.Stats(profiler).stats  # type: ignore[attr-defined]
    total = sum(v[2] for v in stats.values())
    rows = sorted(stats.items(), key=lambda kv: kv[1][2], reverse=True)[:top]
    return pd.DataFrame(
        {
            "function": [f"{k[0].rsplit('/', 2)[-1]}:{k[2]}" for k, _ in rows],
            "share": [round(v[2] / total, 3) for _, v in rows],
            "us_per_call": [round(1e6 * v[2] / repeats, 1) for _, v in rows],
        }
    )


def single_solve_profile(nodes: int = 21, repeats: int = 200) -> pd.DataFrame:
    """:func:`profile` of ``fa.modal(paper_manipulator(), nodes=nodes, n_modes=3)``."""
    robot = paper_manipulator()
    return profile(lambda: modal(robot, nodes=nodes, n_modes=3), repeats)


def sweep_profile(n_configs: int = 3600) -> pd.DataFrame:
    """:func:`profile` of the bench's sweep (omega1..3 over ``n_configs`` theta2 values)."""
    robot, angles = paper_manipulator(), sweep_angles(n_configs)
    return profile(lambda: sweep(robot, angles), 1)


__all__ = [
    "profile",
    "single_solve_profile",
    "sweep_profile",
]
