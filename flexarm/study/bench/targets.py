"""The speed targets of the benchmark (issue 13), each against what one run measured.

Every target is a dict ``{"name", "target", "measured", "met"}`` (``met`` is None where the
run could not measure it); :func:`targets` derives them from a :func:`~flexarm.study.bench.run`
result, and :func:`collect_time` times ``pytest --collect-only`` in a source checkout.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

#: One 21-node modal solve, model building included, against OpenSeesPy (x faster).
SINGLE_SOLVE_RATIO = 10.0
#: fa.sweep, 21-node model, one core (configurations per second).
SWEEP_RATE = 20_000.0
#: fa.sweep against fa.modal, relative, per configuration.
SWEEP_EQUALITY = 1e-9
#: pytest --collect-only, seconds.
COLLECT_S = 3.0
#: 21-node fa.modal against LAPACK dsygvx on its own K and M (CPU time, x slower): a cached
#: model and a new one (issue 25).
FLOOR_RATIO = 1.5
FLOOR_RATIO_COLD = 3.0
#: The default method: CPU seconds at 5 121 and 81 921 nodes, and the log-log slope.
DEFAULT_5121_S = 1.0
DEFAULT_81921_S = 10.0
DEFAULT_SLOPE = 1.2


def collect_time(root: Path | None = None) -> float | None:
    """Wall time (s) of ``python -m pytest --collect-only -q`` in the source checkout, or
    None outside one (an installed wheel has no tests)."""
    root = Path(__file__).resolve().parents[3] if root is None else root
    if not (root / "tests").is_dir() or not (root / "pyproject.toml").is_file():
        return None
    env = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    command = [sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider"]
    t = time.perf_counter()
    done = subprocess.run(command, cwd=root, env=env, capture_output=True, timeout=120)
    elapsed = time.perf_counter() - t
    return elapsed if done.returncode == 0 else None


def targets(result: dict) -> list[dict]:
    """The targets of issue 13 with what ``result`` measured."""
    s, s9, w = result["single_solve"], result.get("single_solve_9"), result["sweep"]
    rows = [
        _row(
            "one 21-node modal solve, model building included, vs OpenSeesPy",
            f">= {SINGLE_SOLVE_RATIO:g}x",
            s["ratio"],
            lambda r: r >= SINGLE_SOLVE_RATIO,
            "{:.1f}x",
        ),
        _row(
            "the same, a model never solved before (caches emptied)",
            "(reported)",
            s.get("ratio_cold"),
            None,
            "{:.1f}x",
        ),
    ]
    if s.get("floor_ratio") is not None:
        rows += [
            _row(
                "21-node fa.modal, cached model, / dsygvx on its own K and M (CPU time)",
                f"<= {FLOOR_RATIO:g}x",
                s["floor_ratio"],
                lambda r: r <= FLOOR_RATIO,
                "{:.2f}x",
            ),
            _row(
                "21-node fa.modal, new model, / dsygvx on its own K and M (CPU time)",
                f"<= {FLOOR_RATIO_COLD:g}x",
                s["floor_ratio_cold"],
                lambda r: r <= FLOOR_RATIO_COLD,
                "{:.2f}x",
            ),
        ]
    if s9 is not None:
        rows.append(_row("one 9-node modal solve vs OpenSeesPy", "(reported)", s9["ratio"], None))
    rows += _default_rows(result.get("default_method"))
    rows += [
        _row(
            f"fa.sweep, {w['n_configs']} configurations of the 21-node model, one core",
            f">= {SWEEP_RATE:,.0f} configs/s",
            w["configs_per_s"],
            lambda r: r >= SWEEP_RATE,
            "{:,.0f} configs/s",
        ),
        _row(
            "fa.sweep equals fa.modal (max relative difference)",
            f"<= {SWEEP_EQUALITY:g}",
            w.get("max_rel_difference_vs_modal"),
            lambda d: d <= SWEEP_EQUALITY,
            "{:.1e}",
        ),
        _row(
            "pytest --collect-only",
            f"< {COLLECT_S:g} s",
            result.get("collect_only_s"),
            lambda t: t < COLLECT_S,
            "{:.2f} s",
        ),
    ]
    from flexarm.study.bench.sweeps import sweep_floor_targets  # it uses _row

    return rows + sweep_floor_targets(result)


def _default_rows(d: dict | None) -> list[dict]:
    """The default method's targets: seconds and no warning at 5 121 and 81 921 nodes, slope."""
    if d is None:
        return []
    by_nodes = {r["nodes"]: r for r in d["rows"]}
    rows = []
    for nodes, limit in ((5121, DEFAULT_5121_S), (81921, DEFAULT_81921_S)):
        r = by_nodes.get(nodes)
        rows.append(
            _row(
                f"default fa.modal at {nodes:,} nodes, CPU time, no AccuracyWarning",
                f"< {limit:g} s",
                None if r is None else r["cpu_s"],
                lambda t, r=r, limit=limit: t < limit and not r["warned"],
                "{:.2f} s",
            )
        )
    rows.append(
        _row(
            "default fa.modal, log-log slope of time vs DOF (above 1 000 DOF)",
            f"<= {DEFAULT_SLOPE:g}",
            d.get("slope"),
            lambda x: x <= DEFAULT_SLOPE,
            "{:.2f}",
        )
    )
    return rows


def _row(name, target, measured, test, fmt="{:.1f}x") -> dict:
    shown = None if measured is None else fmt.format(measured)
    met = None if measured is None or test is None else bool(test(measured))
    return {"name": name, "target": target, "measured": measured, "shown": shown, "met": met}


__all__ = [
    "COLLECT_S",
    "DEFAULT_5121_S",
    "DEFAULT_81921_S",
    "DEFAULT_SLOPE",
    "FLOOR_RATIO",
    "FLOOR_RATIO_COLD",
    "SINGLE_SOLVE_RATIO",
    "SWEEP_EQUALITY",
    "SWEEP_RATE",
    "collect_time",
    "targets",
]
