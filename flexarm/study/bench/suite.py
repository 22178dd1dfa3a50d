"""One benchmark run: the sizes of the full, quick and tiny runs, the machine, and ``run``."""

from __future__ import annotations

import os
import platform
import sys
from typing import Any

import numpy as np
import scipy

from flexarm import _validate as check
from flexarm._threads import blas_threads, single_blas_thread
from flexarm.study.bench.default_method import default_scaling
from flexarm.study.bench.measurements import formulations, scaling, single_solve, sweep_benchmark
from flexarm.study.bench.profile import single_solve_profile, sweep_profile
from flexarm.study.bench.sweeps import grid_2d, sweep_floor
from flexarm.study.bench.targets import collect_time, targets

#: Sizes of the full run and of ``--quick`` (whole run under ~20 s).
FULL: dict[str, Any] = dict(
    repeats=200,
    sweep_configs=3600,
    sweep_repeats=7,
    peer_configs=360,
    scaling=(10, 100, 1000, 10000),
    fine=(10, 20, 40, 80, 160, 320, 640),
    default_nodes=(321, 1281, 5121, 20481, 81921, 100001),
    collect=True,
    floor_configs=3600,
    floor_repeats=5,
    grid_side=316,
)
QUICK: dict[str, Any] = dict(
    repeats=30,
    sweep_configs=3600,
    sweep_repeats=3,
    peer_configs=60,
    scaling=(10, 100, 1000),
    fine=(10, 20, 40, 80, 160),
    default_nodes=(321, 1281, 5121),
    collect=True,
    floor_configs=900,
    floor_repeats=3,
    grid_side=100,
)
TINY: dict[str, Any] = dict(
    repeats=2,
    sweep_configs=20,
    sweep_repeats=1,
    peer_configs=4,
    scaling=(4, 8),
    fine=(4, 8),
    default_nodes=(321, 641),
    collect=False,
    floor_configs=20,
    floor_repeats=1,
    grid_side=6,
)
#: The sizes of each ``mode`` of :func:`run` (looked up when it runs).
MODES: dict[str, dict[str, Any]] = {"full": FULL, "quick": QUICK, "tiny": TINY}


def machine() -> dict:
    """nproc, CPU model, Python, NumPy, SciPy, the BLAS variables of the environment, and each
    BLAS library (threadpoolctl): its default thread count and the one flexarm's solves use
    (:func:`flexarm._threads.single_blas_thread`, read inside it)."""
    cpu = None
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    info = {
        "nproc": os.cpu_count(),
        "cpu": cpu or platform.processor(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
        "blas_environment": {k: v for k, v in os.environ.items() if k.endswith("_NUM_THREADS")},
    }
    try:
        with single_blas_thread():
            inside = [lib["num_threads"] for lib in blas_threads()]
        info["blas"] = [
            lib | {"threads_in_flexarm": n} for lib, n in zip(blas_threads(), inside, strict=True)
        ]
        if not info["blas"]:
            raise ImportError
    except ImportError:
        blas = np.__config__.CONFIG.get("Build Dependencies", {}).get("blas", {})
        info["blas"] = {k: blas.get(k) for k in ("name", "version")} | {
            "note": "threadpoolctl not installed: NumPy's build-time BLAS"
        }
    return info


def run(mode: str = "quick", progress: bool = False) -> dict:
    """Run the benchmark: ``mode`` "full", "quick" or "tiny" (tests). Returns the JSON dict.

    ``progress`` shows a tqdm bar on stderr (if tqdm is installed).
    """
    sizes = MODES[check.choice("mode", mode, tuple(MODES))]
    total = 3 * sizes["peer_configs"] + len(sizes["scaling"]) + len(sizes["default_nodes"])
    bar = _progress(progress, total=total)
    try:
        result: dict[str, Any] = {
            "mode": mode,
            "machine": machine(),
            "single_solve": single_solve(sizes["repeats"]),
            "single_solve_9": single_solve(sizes["repeats"], nodes=9),
            "sweep": sweep_benchmark(
                sizes["sweep_configs"], sizes["sweep_repeats"], sizes["peer_configs"], bar
            ),
            "scaling": scaling(sizes["scaling"], progress=bar),
            "default_method": default_scaling(sizes["default_nodes"], progress=bar),
            "sweep_floor": sweep_floor(sizes["floor_configs"], sizes["floor_repeats"]),
            "sweep_grid": grid_2d(sizes["grid_side"]),
            "formulations": formulations(sizes["fine"]),
            "collect_only_s": collect_time() if sizes["collect"] else None,
            "profile": {
                "single_solve": single_solve_profile(repeats=sizes["repeats"]).to_dict("list"),
                "sweep": sweep_profile(sizes["sweep_configs"]).to_dict("list"),
            },
        }
        result["targets"] = targets(result)
    finally:
        if bar is not None:
            bar.close()
    return result


def _progress(enabled, total):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm is in environment.txt
        return None
    return tqdm(total=total, file=sys.stderr, desc="flexarm bench", leave=False)


__all__ = [
    "FULL",
    "MODES",
    "QUICK",
    "TINY",
    "machine",
    "run",
]
