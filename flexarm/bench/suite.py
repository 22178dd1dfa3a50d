"""The benchmark behind ``python -m flexarm bench``: speed against peers in one process.

Three measurements, each the median of repeated runs (timings vary with machine load; the
accuracy columns do not):

* ``single_solve`` -- one modal solve of the paper's 21-node model, model building included:
  :func:`flexarm.modal` against OpenSeesPy (:mod:`flexarm.references.opensees`) on the same
  mesh;
* ``sweep`` -- omega1..omega3 over 3600 configurations (theta2 from -180 to 180 deg):
  :func:`flexarm.sweep` against a loop of OpenSeesPy and a loop of ``scipy.linalg.eigh`` (each
  timed on an evenly spaced subset and reported in configurations per second);
* ``scaling`` -- the lowest 6 modes on meshes of 10, 100, 1000, 10000 elements per arm: time,
  peak traced memory and the error of omega1 against the exact (dynamic stiffness) solution,
  for ``fa.modal(method="sparse")``, for :func:`flexarm.sweep` and for OpenSeesPy's banded
  ARPACK; with the fitted log-log slope of time against the DOF count;
* ``formulations`` -- omega1 on fine meshes by the dense ``eigh(K, M)``, the paper's inverse
  formulation (Cholesky reduction, Eq. 17-22), shift-invert Lanczos and the sweep's relative
  coordinates, against the exact solution.

Timings are never asserted in tests; ``tests/test_bench.py`` runs a tiny configuration and
checks the JSON's shape only.
"""

from __future__ import annotations

import json
import os
import platform
import sys
import time
import tracemalloc
import warnings

import numpy as np
import scipy
import scipy.linalg as la

from ..analysis import modal
from ..assembly import apply_boundary_conditions, global_matrices
from ..mesh import mesh_model
from ..model import paper_manipulator
from ..results import AccuracyWarning
from ..sweeping import sweep

#: Sizes of the full run and of ``--quick`` (whole run under ~20 s).
FULL = dict(
    repeats=200,
    sweep_configs=3600,
    sweep_repeats=7,
    peer_configs=360,
    scaling=(10, 100, 1000, 10000),
    fine=(10, 40, 160, 640),
)
QUICK = dict(
    repeats=30,
    sweep_configs=3600,
    sweep_repeats=3,
    peer_configs=60,
    scaling=(10, 100, 1000),
    fine=(10, 40, 160),
)
TINY = dict(
    repeats=2, sweep_configs=20, sweep_repeats=1, peer_configs=4, scaling=(4, 8), fine=(4, 8)
)


def median_time(fn, repeats: int) -> float:
    """Median wall time (s) of ``repeats`` calls of ``fn()`` after one warm-up call."""
    fn()
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return float(np.median(times))


def opensees_available() -> bool:
    from ..references import opensees

    return opensees.available()


def _opensees_omega(mesh, n_modes, solver="-fullGenLapack"):
    from ..references.opensees import import_opensees

    ops = import_opensees()
    from ..references.opensees import build_model

    ops.wipe()
    try:
        build_model(ops, mesh)
        w2 = np.asarray(ops.eigen(solver, int(n_modes)), dtype=float)
    finally:
        ops.wipe()
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.sort(w2))  # a negative omega^2 gives NaN, as OpenSees users see it


def single_solve(repeats: int) -> dict:
    """One 21-node solve (mesh, assembly, eigenproblem), flexarm against OpenSeesPy."""
    robot = paper_manipulator()
    ours = lambda: modal(robot, nodes=21, n_modes=3)  # noqa: E731
    theirs = lambda: _opensees_omega(mesh_model(robot, nodes=21), 3)  # noqa: E731
    if not opensees_available():
        flexarm_s = median_time(ours, repeats)
        return {"flexarm_s": flexarm_s, "opensees_s": None, "ratio": None, "repeats": repeats}
    ours(), theirs()
    times = np.empty((repeats, 2))
    for k in range(repeats):  # interleaved, so that both see the same machine load
        for j, fn in enumerate((ours, theirs)):
            t = time.perf_counter()
            fn()
            times[k, j] = time.perf_counter() - t
    flexarm_s, opensees_s = np.median(times, axis=0)
    out = {
        "flexarm_s": float(flexarm_s),
        "opensees_s": float(opensees_s),
        "ratio": float(opensees_s / flexarm_s),
        "repeats": repeats,
    }
    out["max_rel_difference"] = float(np.max(np.abs(theirs() / ours().omega - 1)))
    return out


def sweep_angles(n_configs: int, theta1: float = 45.0) -> np.ndarray:
    """theta2 from -180 to 180 deg at fixed theta1: shape (n_configs, 2)."""
    theta2 = np.linspace(-180.0, 180.0, n_configs)
    return np.column_stack([np.full(n_configs, theta1), theta2])


def _eigh_omega(robot, angles, n_modes=3):
    """One configuration the plain way: mesh, assemble, dense ``scipy.linalg.eigh(K, M)``."""
    mesh = mesh_model(robot.with_angles(tuple(angles)), 10)
    K, M = apply_boundary_conditions(*global_matrices(mesh), mesh)
    w2 = la.eigh(K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[0, n_modes - 1])
    return np.sqrt(w2)


def sweep_benchmark(n_configs: int, repeats: int, peer_configs: int, progress=None) -> dict:
    """omega1..3 over ``n_configs`` theta2 values: fa.sweep against per-configuration loops."""
    robot = paper_manipulator()
    angles = sweep_angles(n_configs)
    flexarm_s = median_time(lambda: sweep(robot, angles), repeats)
    omega = sweep(robot, angles)
    subset = np.unique(np.linspace(0, n_configs - 1, min(peer_configs, n_configs)).astype(int))
    out = {
        "n_configs": n_configs,
        "flexarm_s": flexarm_s,
        "configs_per_s": n_configs / flexarm_s,
        "peer_configs_timed": len(subset),
    }
    peers = {"eigh": lambda a: _eigh_omega(robot, a)}
    if opensees_available():
        peers["opensees"] = lambda a: _opensees_omega(
            mesh_model(robot.with_angles(tuple(a)), 10), 3
        )
    for name, solve in peers.items():
        solve(angles[subset[0]])  # warm-up
        t = time.perf_counter()
        got = []
        for i in subset:
            got.append(solve(angles[i]))
            if progress is not None:
                progress.update(1)
        rate = len(subset) / (time.perf_counter() - t)
        out[f"{name}_configs_per_s"] = rate
        out[f"ratio_vs_{name}"] = out["configs_per_s"] / rate
        out[f"max_rel_difference_vs_{name}"] = float(
            np.max(np.abs(np.array(got) / omega[subset] - 1))
        )
    out.setdefault("ratio_vs_opensees", None)
    return out


def _exact_omega1(robot):
    try:
        from ..references.exact import exact_frequencies
    except ImportError:  # pragma: no cover - the exact reference ships with flexarm
        return None
    return float(exact_frequencies(robot, 1)[0])


def _timed(fn, repeats):
    """(median time, result, captured AccuracyWarnings) of ``fn()``."""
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


def peak_memory(fn) -> int:
    """Peak memory (bytes) that tracemalloc sees during ``fn()`` (NumPy buffers included)."""
    tracemalloc.start()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            fn()
        return int(tracemalloc.get_traced_memory()[1])
    finally:
        tracemalloc.stop()


def scaling(sizes, n_modes: int = 6, progress=None, peers: bool = True) -> dict:
    """The lowest ``n_modes`` modes on growing meshes; time, memory, error of omega1."""
    robot = paper_manipulator()
    exact = _exact_omega1(robot)
    rows = []
    use_opensees = peers and opensees_available()
    for n in sizes:
        repeats = 5 if n <= 100 else 1
        mesh = mesh_model(robot, n)
        row = {"elements_per_arm": n, "n_dof": mesh.n_dof, "n_free_dof": len(mesh.free_dofs)}
        solve = lambda n=n: modal(robot, n, n_modes=n_modes, method="sparse")  # noqa: E731
        t0 = time.perf_counter()
        try:
            t, res, flagged = _timed(solve, repeats)
        except np.linalg.LinAlgError as exc:  # past the floor: ARPACK gives up, flexarm says so
            row.update(
                sparse_s=time.perf_counter() - t0,
                sparse_peak_bytes=None,
                sparse_omega1=None,
                sparse_error_estimate=None,
                sparse_warned=True,
                sparse_failed=str(exc),
            )
        else:
            row.update(
                sparse_s=t,
                sparse_peak_bytes=peak_memory(solve),
                sparse_omega1=float(res.omega[0]),
                sparse_error_estimate=float(res.error_estimate[0]),
                sparse_warned=flagged,
            )
        t, w, _ = _timed(
            lambda n=n: sweep(robot, [[45.0, -15.0]], elements_per_arm=n, n_modes=n_modes), repeats
        )
        row.update(
            sweep_s=t,
            sweep_peak_bytes=peak_memory(
                lambda n=n: sweep(robot, [[45.0, -15.0]], elements_per_arm=n, n_modes=n_modes)
            ),
            sweep_omega1=float(w[0, 0]),
        )
        if use_opensees:
            t, w, _ = _timed(
                lambda mesh=mesh: _opensees_omega(mesh, n_modes, "-genBandArpack"), repeats
            )
            row.update(opensees_s=t, opensees_omega1=float(w[0]))
        for key in ("sparse", "sweep", "opensees"):
            if exact is not None and f"{key}_omega1" in row:
                value = row[f"{key}_omega1"]
                ok = value is not None and np.isfinite(value)
                row[f"{key}_error"] = abs(value / exact - 1) if ok else None
        rows.append(row)
        if progress is not None:
            progress.update(1)
    return {
        "exact_omega1": exact,
        "rows": rows,
        "slope": fitted_slope(rows, "sparse_s", correct_only=True),
        "slope_sweep": fitted_slope(rows, "sweep_s"),
        "slope_opensees": fitted_slope(rows, "opensees_s") if use_opensees else None,
    }


def fitted_slope(rows, key: str, correct_only: bool = False) -> float | None:
    """Least-squares slope of log(time) against log(DOF) (1 = linear cost).

    With ``correct_only``, only meshes whose omega1 error estimate is within the accuracy
    tolerance count ("up to the largest mesh that still gives correct frequencies").
    """
    from ..results import ACCURACY_RTOL

    pts = [
        (r["n_dof"], r[key])
        for r in rows
        if r.get(key)
        and r[key] > 0
        and (not correct_only or (r.get("sparse_error_estimate") or 1.0) <= ACCURACY_RTOL)
    ]
    if len(pts) < 2:
        return None
    x, y = np.log(np.array(pts, dtype=float)).T
    return float(np.polyfit(x, y, 1)[0])


def formulations(sizes) -> dict:
    """omega1 of the paper's robot by each formulation on fine meshes, against the exact one."""
    robot = paper_manipulator()
    exact = _exact_omega1(robot)
    rows = []
    for n in sizes:
        row = {"elements_per_arm": n}
        methods = ["cholesky", "sparse"] + (["eigh"] if n <= 200 else [])
        if n > 200:
            methods.remove("cholesky")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            for m in methods:
                row[m] = float(modal(robot, n, n_modes=1, method=m).omega[0])
        row["sweep"] = float(sweep(robot, [[45.0, -15.0]], elements_per_arm=n, n_modes=1)[0, 0])
        if exact is not None:
            for m in [*methods, "sweep"]:
                row[f"{m}_error"] = abs(row[m] / exact - 1)
        rows.append(row)
    return {"exact_omega1": exact, "rows": rows}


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
    """Run the benchmark: ``mode`` "full", "quick" or "tiny" (tests). Returns the JSON dict."""
    sizes = {"full": FULL, "quick": QUICK, "tiny": TINY}[mode]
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


def format_table(result: dict) -> str:
    """The benchmark's figures as readable text."""
    s, w, sc = result["single_solve"], result["sweep"], result["scaling"]
    m = result["machine"]
    lines = [
        f"flexarm bench ({result['mode']}): {m['nproc']} x {m['cpu']}, numpy {m['numpy']}, "
        f"scipy {m['scipy']}",
        "",
        f"one 21-node modal solve (model building included), median of {s['repeats']} runs",
        f"  flexarm   {s['flexarm_s'] * 1e3:9.3f} ms",
    ]
    if s["opensees_s"] is not None:
        lines += [
            f"  OpenSees  {s['opensees_s'] * 1e3:9.3f} ms",
            f"  flexarm is {s['ratio']:.1f}x faster",
        ]
    lines += [
        "",
        f"sweep of omega1-3 over {w['n_configs']} configurations (theta2 -180..180 deg)",
        f"  fa.sweep  {w['flexarm_s']:9.3f} s  = {w['configs_per_s']:10.0f} configs/s",
    ]
    for peer in ("eigh", "opensees"):
        if f"{peer}_configs_per_s" in w:
            lines.append(
                f"  {peer:<8s} loop {w[f'{peer}_configs_per_s']:10.0f} configs/s "
                f"(timed on {w['peer_configs_timed']}); fa.sweep "
                f"{w[f'ratio_vs_{peer}']:.0f}x faster, max rel. difference "
                f"{w[f'max_rel_difference_vs_{peer}']:.0e}"
            )
    lines += ["", "scaling: lowest 6 modes, time (s) / peak traced memory (MB) / error of omega1"]
    head = f"  {'el/arm':>7} {'DOF':>7}  {'modal sparse':>28}  {'fa.sweep':>28}"
    if sc["slope_opensees"] is not None:
        head += f"  {'OpenSees band ARPACK':>22}"
    lines.append(head)
    for r in sc["rows"]:
        line = (
            f"  {r['elements_per_arm']:>7} {r['n_dof']:>7}  {r['sparse_s']:8.3f} "
            f"{(r['sparse_peak_bytes'] or 0) / 1e6:7.1f} {_err(r.get('sparse_error')):>9}"
            f"{'!' if r['sparse_warned'] else ' '}  {r['sweep_s']:8.3f} "
            f"{r['sweep_peak_bytes'] / 1e6:7.1f} {_err(r.get('sweep_error')):>9}"
        )
        if "opensees_s" in r:
            line += f"   {r['opensees_s']:8.3f} {_err(r.get('opensees_error')):>9}"
        lines.append(line)
    lines.append(
        f"  log-log slope of time vs DOF: sparse {_num(sc['slope'])} (meshes it solves "
        f"correctly), fa.sweep {_num(sc['slope_sweep'])}, OpenSees {_num(sc['slope_opensees'])}"
    )
    lines.append(
        "  ! = fa.modal warned (AccuracyWarning) or refused (LinAlgError, error 'NaN'); "
        "OpenSees 'NaN' = omega1 came out NaN"
    )
    lines += ["", "omega1 error against the exact solution, by formulation"]
    for r in result["formulations"]["rows"]:
        parts = [f"{k[:-6]} {_err(v)}" for k, v in r.items() if k.endswith("_error")]
        lines.append(f"  {r['elements_per_arm']:>5} el/arm: " + ", ".join(parts))
    return "\n".join(lines)


def _err(x):
    return "NaN" if x is None else f"{x:.1e}"


def _num(x):
    return "-" if x is None else f"{x:.2f}"


def add_bench_command(sub) -> None:
    p = sub.add_parser("bench", help="benchmark against OpenSeesPy and scipy (timings vary)")
    p.add_argument("--quick", action="store_true", help="a shorter run (under ~20 s)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("--output", help="also write the JSON to this file")
    p.set_defaults(run=run_bench)


def run_bench(args) -> int:
    result = run("quick" if args.quick else "full", progress=not args.json)
    text = json.dumps(result, indent=1)
    if args.output:
        with open(args.output, "w") as fh:
            fh.write(text + "\n")
    print(text if args.json else format_table(result))
    return 0
