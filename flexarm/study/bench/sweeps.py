"""fa.sweep against the floor loop, and the 2-D grid of a 3-arm chain on one and two workers.

The *floor loop* is the least a per-configuration solver can cost: for each configuration,
flexarm's own reduced K and M (the mesh of that configuration built and assembled beforehand,
outside the timer: only the joint rotation differs between them) handed to
``scipy.linalg.eigh(K, M, subset_by_index=[0, n - 1], driver="gvx")``, i.e. LAPACK dsygvx
alone, under one BLAS thread (dsygvx's own best on these sizes). Only the dsygvx calls are
timed (CPU time, ``time.process_time``). :func:`sweep_floor` times :func:`flexarm.sweep`
(``workers=1``, median CPU time of ``repeats`` runs) on the very same configurations and
reports ``ratio`` = floor / sweep (how many times faster than the floor the sweep is) with the
largest relative difference of the elastic omegas (the floor's own round-off, dsygvx's
absolute ``eps * |K|`` error, dominates it). A case ``fa.sweep`` refuses (a spring base,
before it was modelled) is reported with the refusal instead.

:func:`grid_2d` times a theta2 x theta3 grid of the 3-arm chain (``side**2``
configurations) on one worker and on two (wall and CPU time of this process; the workers'
CPU time is not in it).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import scipy.linalg as la

from flexarm._threads import single_blas_thread
from flexarm.dense import dense_system
from flexarm.mesh import mesh_model, rigid_body_count
from flexarm.model import Manipulator, paper_manipulator
from flexarm.sweeping import sweep

#: Elements per arm and modes of every case (the bench's 21-node sweep: 10 per arm, 3 modes).
ELEMENTS_PER_ARM = 10
N_MODES = 3
#: fa.sweep >= this many times the floor loop (issue 25), and the 2-D grid's wall time (s).
FLOOR_TARGET = 3.0
GRID_TARGET_S = 10.0


def three_arms(**fields) -> Manipulator:
    """The paper's arm three times (3 m), clamped unless ``fields`` say otherwise."""
    arm = paper_manipulator().arms[0]
    return Manipulator(arms=(arm, arm, arm), joint_angles_deg=(45.0, 0.0, 0.0), **fields)


def theta2_sweep(n_configs: int) -> np.ndarray:
    """theta2 from -180 to 180 deg at theta1 = 45 deg, shape (n_configs, 2)."""
    theta2 = np.linspace(-180.0, 180.0, n_configs)
    return np.column_stack([np.full(n_configs, 45.0), theta2])


def grid(side: int) -> np.ndarray:
    """theta2 x theta3, each from -180 to 180 deg in ``side`` steps, theta1 = 45 deg."""
    t2, t3 = np.meshgrid(*(np.linspace(-180.0, 180.0, side),) * 2, indexing="ij")
    return np.column_stack([np.full(t2.size, 45.0), t2.ravel(), t3.ravel()])


def cases(n_configs: int) -> dict[str, tuple[Manipulator, np.ndarray]]:
    """The swept robots and their configurations: clamped and pinned 2-arm (theta2 sweep), a
    3-arm chain over theta3 (theta2 = 30 deg) and over a theta2 x theta3 grid of about
    ``n_configs`` configurations, and a spring base (k = 1e4 N m/rad)."""
    side = max(int(round(np.sqrt(n_configs))), 2)
    theta3 = theta2_sweep(n_configs)
    theta3 = np.column_stack([theta3[:, 0], np.full(n_configs, 30.0), theta3[:, 1]])
    return {
        "clamped": (paper_manipulator(), theta2_sweep(n_configs)),
        "pinned": (paper_manipulator(base="pinned"), theta2_sweep(n_configs)),
        "spring": (
            paper_manipulator(base="spring", base_stiffness=1e4),
            theta2_sweep(n_configs),
        ),
        "3 arms, theta3": (three_arms(), theta3),
        "3 arms, theta2 x theta3": (three_arms(), grid(side)),
    }


def floor_loop(robot: Manipulator, angles: np.ndarray, n_modes: int = N_MODES):
    """CPU seconds of dsygvx alone over ``angles`` and the omegas it gives (n_configs, n_modes);
    each configuration's K and M built beforehand, outside the timer."""
    total, omega = 0.0, np.empty((len(angles), n_modes))
    with single_blas_thread():
        for i, a in enumerate(angles):
            system = dense_system(mesh_model(robot.with_angles(tuple(a)), ELEMENTS_PER_ARM))
            K, M = np.array(system.K), np.array(system.M)
            t = time.process_time()
            w2 = la.eigh(K, M, subset_by_index=[0, n_modes - 1], driver="gvx")[0]
            total += time.process_time() - t
            omega[i] = np.sqrt(np.clip(w2, 0.0, None))
    return total, omega


def sweep_cpu(robot, angles, repeats: int, workers: int = 1) -> tuple[float, np.ndarray]:
    """Median CPU time (s) of ``repeats`` sweeps after a warm-up, and the omegas."""
    omega = sweep(robot, angles, n_modes=N_MODES, workers=workers)
    times = []
    for _ in range(repeats):
        t = time.process_time()
        sweep(robot, angles, n_modes=N_MODES, workers=workers)
        times.append(time.process_time() - t)
    return float(np.median(times)), omega


def sweep_floor(n_configs: int, repeats: int) -> dict:
    """:func:`floor_loop` against fa.sweep for each of :func:`cases`."""
    rows: list[dict[str, Any]] = []
    for name, (robot, angles) in cases(n_configs).items():
        row: dict[str, Any] = {"case": name, "base": robot.base, "n_arms": robot.n_arms}
        row["n_configs"] = len(angles)
        floor_s, floor_omega = floor_loop(robot, angles)
        row.update(floor_s=floor_s, floor_configs_per_s=len(angles) / floor_s)
        try:
            sweep_s, omega = sweep_cpu(robot, angles, repeats)
        except ValueError as exc:  # a spring base: fa.sweep says so
            row.update(sweep_s=None, configs_per_s=None, ratio=None, note=str(exc))
            rows.append(row)
            continue
        rigid = rigid_body_count(mesh_model(robot, elements_per_arm=1))
        difference = np.abs(omega[:, rigid:] / floor_omega[:, rigid:] - 1.0)
        row.update(
            sweep_s=sweep_s,
            configs_per_s=len(angles) / sweep_s,
            ratio=floor_s / sweep_s,
            max_rel_difference=float(difference.max()),
            rigid_exactly_zero=bool(np.all(omega[:, :rigid] == 0.0)),
        )
        rows.append(row)
    return {"clock": "cpu", "elements_per_arm": ELEMENTS_PER_ARM, "n_modes": N_MODES,
            "repeats": repeats, "rows": rows}  # fmt: skip


def grid_2d(side: int, workers=(1, 2)) -> dict:
    """The theta2 x theta3 grid of the clamped 3-arm chain (``side**2`` configurations):
    wall and CPU time (this process) of one sweep per worker count, and whether the results
    are identical."""
    robot, angles = three_arms(), grid(side)
    out: dict[str, Any] = {"side": side, "n_configs": len(angles), "rows": []}
    first = None
    for w in workers:
        t, c = time.perf_counter(), time.process_time()
        omega = sweep(robot, angles, n_modes=N_MODES, workers=w, progress=False)
        wall, cpu = time.perf_counter() - t, time.process_time() - c
        first = omega if first is None else first
        out["rows"].append(
            {
                "workers": w,
                "wall_s": wall,
                "cpu_s": cpu,
                "configs_per_s": len(angles) / wall,
                "identical_to_first": bool(np.array_equal(omega, first)),
            }  # fmt: skip
        )
    return out


def sweep_floor_lines(result: dict) -> list[str]:
    """The table's lines of :func:`sweep_floor` and :func:`grid_2d` (if the run has them)."""
    lines = []
    f = result.get("sweep_floor")
    if f is not None:
        lines.append(
            "fa.sweep against the floor loop (dsygvx alone on each configuration's K, M; CPU)"
        )
        for r in f["rows"]:
            if r["ratio"] is None:
                lines.append(f"  {r['case']:<24} floor {r['floor_configs_per_s']:8.0f}/s  "
                             "fa.sweep: not swept (refused)")  # fmt: skip
                continue
            lines.append(
                f"  {r['case']:<24} {r['n_configs']:6d} configs  floor "
                f"{r['floor_configs_per_s']:8.0f}/s  fa.sweep {r['configs_per_s']:8.0f}/s  "
                f"{r['ratio']:5.1f}x  max diff {r['max_rel_difference']:.0e}"
            )
    g = result.get("sweep_grid")
    if g is not None:
        for r in g["rows"]:
            lines.append(
                f"  3-arm theta2 x theta3 grid, {g['n_configs']} configs, {r['workers']} "
                f"worker(s): {r['wall_s']:.2f} s wall, {r['cpu_s']:.2f} s CPU here"
            )
    return lines


def sweep_floor_readme_rows(result: dict, target) -> list[str]:
    """The README table's rows of :func:`sweep_floor` and :func:`grid_2d`; ``target(fragment)``
    is the verdict of the target whose name holds ``fragment``."""
    rows = []
    for r in (result.get("sweep_floor") or {}).get("rows", []):
        if r["ratio"] is not None:
            verdict = target(f"dsygvx alone), {r['case']},")
            rows.append(
                f"| `fa.sweep`, {r['case']} ({r['n_configs']:,} configurations), CPU time "
                f"| {r['configs_per_s']:,.0f}/s | floor loop (dsygvx alone) "
                f"{r['floor_configs_per_s']:,.0f}/s | {r['ratio']:.1f}× "
                f"| {verdict} |"
            )
    g = result.get("sweep_grid") or {"rows": []}
    for r in g["rows"]:
        rows.append(
            f"| `fa.sweep`, 3-arm θ2 × θ3 grid ({g['n_configs']:,} configurations), "
            f"`workers={r['workers']}` | {r['wall_s']:.2g} s wall | | "
            f"| {target('2 workers') if r['workers'] == 2 else ''} |"
        )
    return rows


def sweep_floor_targets(result: dict) -> list[dict]:
    """The sweep targets of issue 25: >= FLOOR_TARGET x the floor loop for each swept case,
    and the 2-D grid on two workers in < GRID_TARGET_S s (wall)."""
    from flexarm.study.bench.targets import _row

    rows = []
    for r in (result.get("sweep_floor") or {}).get("rows", []):
        rows.append(
            _row(
                f"fa.sweep / floor loop (dsygvx alone), {r['case']}, CPU time",
                f">= {FLOOR_TARGET:g}x",
                r["ratio"],
                lambda x: x >= FLOOR_TARGET,
                "{:.1f}x",
            )
        )
    g = result.get("sweep_grid")
    if g is not None:
        two = [r for r in g["rows"] if r["workers"] == 2]
        rows.append(
            _row(
                f"3-arm theta2 x theta3 grid, {g['n_configs']:,} configurations, 2 workers",
                f"< {GRID_TARGET_S:g} s",
                two[0]["wall_s"] if two else None,
                lambda t: t < GRID_TARGET_S,
                "{:.2f} s",
            )
        )
    return rows


__all__ = [
    "ELEMENTS_PER_ARM",
    "FLOOR_TARGET",
    "GRID_TARGET_S",
    "N_MODES",
    "cases",
    "floor_loop",
    "grid",
    "grid_2d",
    "sweep_cpu",
    "sweep_floor",
    "sweep_floor_lines",
    "sweep_floor_readme_rows",
    "sweep_floor_targets",
    "theta2_sweep",
    "three_arms",
]
