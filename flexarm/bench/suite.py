"""One benchmark run: the sizes of the full, quick and tiny runs, the machine, and ``run``."""

from __future__ import annotations

import os
import platform
import sys
from typing import Any

import numpy as np
import scipy

from .. import _validate as check
from .measurements import formulations, scaling, single_solve, sweep_benchmark

#: Sizes of the full run and of ``--quick`` (whole run under ~20 s).
FULL: dict[str, Any] = dict(
    repeats=200,
    sweep_configs=3600,
    sweep_repeats=7,
    peer_configs=360,
    scaling=(10, 100, 1000, 10000),
    fine=(10, 40, 160, 640),
)
QUICK: dict[str, Any] = dict(
    repeats=30,
    sweep_configs=3600,
    sweep_repeats=3,
    peer_configs=60,
    scaling=(10, 100, 1000),
    fine=(10, 40, 160),
)
TINY: dict[str, Any] = dict(
    repeats=2, sweep_configs=20, sweep_repeats=1, peer_configs=4, scaling=(4, 8), fine=(4, 8)
)
#: The sizes of each ``mode`` of :func:`run` (looked up when it runs).
MODES: dict[str, dict[str, Any]] = {"full": FULL, "quick": QUICK, "tiny": TINY}


def machine() -> dict:
    """nproc, CPU model, Python, NumPy, SciPy and BLAS (threadpoolctl if installed)."""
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
    }
    try:
        from threadpoolctl import threadpool_info

        info["blas"] = [
            {k: d.get(k) for k in ("internal_api", "version", "num_threads", "architecture")}
            for d in threadpool_info()
        ]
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
    bar = _progress(progress, total=2 * sizes["peer_configs"] + len(sizes["scaling"]))
    try:
        result = {
            "mode": mode,
            "machine": machine(),
            "single_solve": single_solve(sizes["repeats"]),
            "sweep": sweep_benchmark(
                sizes["sweep_configs"], sizes["sweep_repeats"], sizes["peer_configs"], bar
            ),
            "scaling": scaling(sizes["scaling"], progress=bar),
            "formulations": formulations(sizes["fine"]),
        }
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
