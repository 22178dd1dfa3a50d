"""The benchmark's figures as text: the table of ``python -m flexarm.study.bench`` and the accuracy
tables of notebook 11, with the number formatters they share."""

from __future__ import annotations

import numpy as np
import pandas as pd

from flexarm.study.bench.sweeps import sweep_floor_lines, sweep_floor_readme_rows


def format_table(result: dict) -> str:
    """The benchmark's figures (a :func:`flexarm.study.bench.run` dict) as readable text."""
    w, sc = result["sweep"], result["scaling"]
    lines = [f"flexarm bench ({result['mode']}): {_machine_line(result['machine'])}", ""]
    for key in ("single_solve", "single_solve_9"):
        if key in result:
            lines += _single_solve_lines(result[key])
    lines += [
        "",
        f"sweep of omega1-3 over {w['n_configs']} configurations (theta2 -180..180 deg)",
        f"  fa.sweep  {w['flexarm_s']:9.3f} s  = {w['configs_per_s']:10.0f} configs/s",
    ]
    for peer in ("modal", "eigh", "opensees"):
        if f"{peer}_configs_per_s" in w:
            lines.append(
                f"  {peer:<8s} loop {w[f'{peer}_configs_per_s']:10.0f} configs/s "
                f"(timed on {w['peer_configs_timed']}); fa.sweep "
                f"{w[f'ratio_vs_{peer}']:.0f}x faster, max rel. difference "
                f"{w[f'max_rel_difference_vs_{peer}']:.0e}"
            )
    floor = sweep_floor_lines(result)
    lines += ["", *floor] if floor else []
    lines += ["", "scaling: lowest 6 modes, time (s) / peak traced memory (MB) / error of omega1"]
    head = f"  {'el/arm':>7} {'DOF':>7}  {'modal sparse':>28}  {'fa.sweep':>28}"
    if sc["slope_opensees"] is not None:
        head += f"  {'OpenSees band ARPACK':>22}"
    lines.append(head)
    for r in sc["rows"]:
        line = (
            f"  {r['elements_per_arm']:>7} {r['n_dof']:>7}  {r['sparse_s']:8.3f} "
            f"{(r['sparse_peak_bytes'] or 0) / 1e6:7.1f} {_format_error(r.get('sparse_error')):>9}"
            f"{'!' if r['sparse_warned'] else ' '}  {r['sweep_s']:8.3f} "
            f"{r['sweep_peak_bytes'] / 1e6:7.1f} {_format_error(r.get('sweep_error')):>9}"
        )
        if "opensees_s" in r:
            line += f"   {r['opensees_s']:8.3f} {_format_error(r.get('opensees_error')):>9}"
        lines.append(line)
    slopes = [format_slope(sc[k]) for k in ("slope", "slope_sweep", "slope_opensees")]
    lines.append(
        f"  log-log slope of time vs DOF: sparse {slopes[0]} (meshes it solves "
        f"correctly), fa.sweep {slopes[1]}, OpenSees {slopes[2]}"
    )
    lines.append(
        "  ! = fa.modal warned (AccuracyWarning) or refused (LinAlgError, error 'NaN'); "
        "OpenSees 'NaN' = omega1 came out NaN"
    )
    if "default_method" in result:
        lines += ["", *default_method_lines(result["default_method"])]
    lines += ["", "omega1 error against the exact solution, by formulation"]
    for r in result["formulations"]["rows"]:
        parts = [f"{k[:-6]} {_format_error(v)}" for k, v in r.items() if k.endswith("_error")]
        lines.append(f"  {r['elements_per_arm']:>5} el/arm: " + ", ".join(parts))
    if "targets" in result:
        lines += ["", "targets (issue 13)"]
        for t in result["targets"]:
            verdict = {True: "met", False: "MISSED", None: ""}[t["met"]]
            lines.append(
                f"  {t['name']}: {t['shown'] or 'not measured'} (target {t['target']}) {verdict}"
            )
    return "\n".join(lines)


def default_method_lines(d: dict) -> list[str]:
    """The default method's rows: CPU time, method, warning, distance to fa.sweep."""
    lines = [
        f"default fa.modal, lowest {d['n_modes']} modes, CPU time (one call), the method the "
        "size rule picked",
        f"  {'nodes':>7} {'DOF':>7} {'method':>9} {'s':>8} {'vs fa.sweep':>11} "
        f"{'omega1 err':>10} {'fa.sweep s':>10}",
    ]
    for r in d["rows"]:
        lines.append(
            f"  {r['nodes']:>7} {r['n_dof']:>7} {r['method']:>9} {r['cpu_s']:8.3f}"
            f"{'!' if r['warned'] else ' '}{r['max_rel_difference_vs_sweep']:11.1e} "
            f"{_format_error(r['omega1_error']):>10} {r['sweep_cpu_s']:10.3f}"
        )
    lines.append(
        f"  log-log slope of time vs DOF (above 1 000 DOF): {format_slope(d.get('slope'))}; "
        "! = AccuracyWarning"
    )
    return lines


def _machine_line(m: dict) -> str:
    """The machine, NumPy/SciPy and each BLAS library with its default thread count and the
    one flexarm uses, in one line."""
    blas = m.get("blas")
    if isinstance(blas, list):
        libs = "; ".join(
            f"{b['internal_api']} {b['version']}{_kernel(b)} "
            f"({b['num_threads']} threads by default, "
            f"{b.get('threads_in_flexarm', '?')} in flexarm)"
            for b in blas
        )
    else:
        libs = f"{blas.get('name')} {blas.get('version')}" if blas else "BLAS unknown"
    env = m.get("blas_environment") or {}
    shown = ", ".join(f"{k}={v}" for k, v in env.items()) or "no BLAS variables set"
    return (
        f"{m['nproc']} x {m['cpu']}, numpy {m['numpy']}, scipy {m['scipy']}, BLAS: {libs}; {shown}"
    )


def _kernel(blas: dict) -> str:
    """`` kernel Haswell`` for a library that names its CPU kernel, else nothing."""
    return f" kernel {blas['architecture']}" if blas.get("architecture") else ""


def _single_solve_lines(s: dict) -> list[str]:
    nodes = s.get("nodes", 21)
    clock = "CPU time" if s.get("clock") == "cpu" else "wall time"
    lines = [
        f"one {nodes}-node modal solve (model building included), {clock}, median of "
        f"{s['repeats']} runs, interleaved",
        f"  flexarm            {s['flexarm_s'] * 1e3:9.3f} ms",
    ]
    if "flexarm_cold_s" in s:
        lines.append(f"  flexarm, new model {s['flexarm_cold_s'] * 1e3:9.3f} ms")
    if s.get("floor_s") is not None:
        lines += [
            f"  dsygvx alone       {s['floor_s'] * 1e3:9.3f} ms (on flexarm's K and M)",
            f"  flexarm / dsygvx   {s['floor_ratio']:9.2f}x ({s['floor_ratio_cold']:.2f}x on a "
            "new model)",
        ]
    if s["opensees_s"] is not None:
        if "flexarm_with_opensees_s" in s:
            lines.append(
                f"  flexarm            {s['flexarm_with_opensees_s'] * 1e3:9.3f} ms "
                f"({s['flexarm_cold_with_opensees_s'] * 1e3:.3f} ms on a new model), "
                "in rounds with OpenSees"
            )
        lines += [
            f"  OpenSees           {s['opensees_s'] * 1e3:9.3f} ms",
            f"  flexarm is {s['ratio']:.1f}x faster"
            + (f" ({s['ratio_cold']:.1f}x on a new model)" if s.get("ratio_cold") else ""),
        ]
    return [*lines, ""]


def _format_error(x: float | None) -> str:
    """A relative error to 2 digits, "NaN" for a solve that gave none.

    >>> _format_error(5.4e-08), _format_error(None)
    ('5.4e-08', 'NaN')
    """
    return "NaN" if x is None else f"{x:.1e}"


def format_slope(x: float | None) -> str:
    """A fitted log-log slope to 2 decimals, "-" if there was none."""
    return "-" if x is None else f"{x:.2f}"


def discretization(x: float | None) -> str:
    """An error set by the mesh: 2 significant digits (the exact reference is good to ~1e-11).

    >>> discretization(5.4e-08), discretization(3e-12), discretization(None)
    ('5.4e-08', '< 1e-10', 'NaN')
    """
    return "NaN" if x is None else ("< 1e-10" if x < 1e-10 else f"{x:.1e}")


def roundoff(x: float | None, ref: float) -> str:
    """An error that round-off may set, against the mesh's own error ``ref``.

    "as mesh" when it equals ``ref`` to 1e-9 (finer differences are round-off noise that
    varies with the BLAS build), else its order of magnitude.

    >>> roundoff(5.4e-08, 5.4e-08), roundoff(3.2e-5, 2e-12), roundoff(None, 1e-8)
    ('as mesh', '< 1e-4', 'NaN')
    """
    if x is None or not np.isfinite(x):
        return "NaN"
    if abs(x - ref) <= 1e-3 * ref + 1e-9:
        return "as mesh"
    return f"< 1e{int(np.ceil(np.log10(x)))}"


def scaling_accuracy(result: dict) -> pd.DataFrame:
    """The error of omega1 on growing meshes by solver (the ``scaling`` rows of a run).

    fa.sweep's error is the mesh's; the others are shown as "as mesh" or by their order of
    magnitude, "!" where ``fa.modal`` warned (AccuracyWarning) or refused.
    """
    rows = []
    for r in result["scaling"]["rows"]:
        rows.append(
            {
                "elements/arm": r["elements_per_arm"],
                "DOF": r["n_dof"],
                "fa.sweep": discretization(r["sweep_error"]),
                "fa.modal sparse": roundoff(r["sparse_error"], r["sweep_error"])
                + (" !" if r["sparse_warned"] else ""),
                "OpenSees band ARPACK": roundoff(r.get("opensees_error"), r["sweep_error"]),
            }
        )
    return pd.DataFrame(rows).set_index("elements/arm")


FORMULATIONS = {
    "cholesky": "inverse formulation, Eq. 17-22 (cholesky)",
    "sparse": "shift-invert Lanczos (sparse)",
    "eigh": "eigh(K, M)",
}


def formulation_accuracy(result: dict) -> pd.DataFrame:
    """The error of omega1 on fine meshes by formulation (the ``formulations`` rows of a run),
    relative coordinates (fa.sweep) first, the others against it as in :func:`roundoff`."""
    rows = []
    for r in result["formulations"]["rows"]:
        ref = r["sweep_error"]
        row = {
            "elements/arm": r["elements_per_arm"],
            "relative coordinates (fa.sweep)": discretization(ref),
        }
        for method, label in FORMULATIONS.items():
            row[label] = roundoff(r.get(f"{method}_error"), ref)
        rows.append(row)
    return pd.DataFrame(rows).set_index("elements/arm")


def readme_block(result: dict) -> str:
    """The README's performance block (``<!-- bench -->``), from one saved run: the machine,
    its BLAS and thread counts, each timing against its peer, each target met or missed."""
    w, sc = result["sweep"], result["scaling"]
    m = result["machine"]
    lines = [
        f"From one `python -m flexarm.study.bench` run ({result['mode']}, "
        "`data/results/bench.json`), "
        f"on {_machine_line(m)}. Medians over repetitions, flexarm and its peer interleaved in "
        "one process.",
        "",
        "| measurement | flexarm | peer | ratio | target |",
        "| --- | ---: | ---: | ---: | --- |",
    ]
    verdict = {t["name"]: t for t in result.get("targets", [])}

    def target(fragment: str) -> str:
        t = next((v for k, v in verdict.items() if fragment in k), None)
        if t is None:
            return ""
        met = {True: "met", False: "**missed**", None: ""}[t["met"]]
        return f"{t['target']} {met}".strip()

    for key in ("single_solve", "single_solve_9"):
        r = result.get(key)
        if r is None or r["opensees_s"] is None:
            continue
        ours = r.get("flexarm_with_opensees_s", r["flexarm_s"])  # the rounds with OpenSees
        ours_cold = r.get("flexarm_cold_with_opensees_s", r["flexarm_cold_s"])
        lines.append(
            f"| one {r['nodes']}-node modal solve, model building included "
            f"(a model never solved before) | {_ms(ours)} ({_ms(ours_cold)}) "
            f"| OpenSeesPy {_ms(r['opensees_s'])} | {r['ratio']:.1f}× ({r['ratio_cold']:.1f}×) "
            f"| {target('21-node') if r['nodes'] == 21 else ''} |"
        )
    s = result.get("single_solve", {})
    if s.get("floor_s") is not None:
        lines.append(
            f"| the 21-node solve against LAPACK dsygvx alone on its K and M, CPU time (a new "
            f"model) | {_ms(s['flexarm_s'])} ({_ms(s['flexarm_cold_s'])}) | dsygvx "
            f"{_ms(s['floor_s'])} | {s['floor_ratio']:.2f}× ({s['floor_ratio_cold']:.2f}×) "
            f"| {target('cached model, / dsygvx')} ({target('new model, / dsygvx')}) |"
        )
    for r in result.get("default_method", {}).get("rows", []):
        if r["nodes"] in (5121, 81921):
            where = f"{r['nodes']:,} nodes"
            lines.append(
                f"| default `fa.modal`, 6 modes, {r['nodes']:,} nodes ({r['method']}), CPU time "
                f"| {r['cpu_s']:.2g} s{', warned' if r['warned'] else ''} | `fa.sweep` "
                f"{r['sweep_cpu_s']:.2g} s | difference {r['max_rel_difference_vs_sweep']:.0e} "
                f"| {target(where)} |"
            )
    peers = ", ".join(
        f"{label} loop {_rate(w[f'{p}_configs_per_s'])}/s"
        for p, label in (("modal", "`fa.modal`"), ("opensees", "OpenSeesPy"), ("eigh", "eigh"))
        if f"{p}_configs_per_s" in w
    )
    ratios = ", ".join(
        f"{w[f'ratio_vs_{p}']:.0f}×"
        for p in ("modal", "opensees", "eigh")
        if w.get(f"ratio_vs_{p}") is not None
    )
    lines.append(
        f"| ω1–ω3 of {w['n_configs']:,} configurations (θ2 from −180° to 180°), one core "
        f"| {w['flexarm_s']:.2g} s ({_rate(w['configs_per_s'])}/s) | {peers} | {ratios} "
        f"| {target('one core')} |"
    )
    if "max_rel_difference_vs_modal" in w:
        lines.append(
            "| the same, largest relative difference to `fa.modal` "
            f"| {w['max_rel_difference_vs_modal']:.0e} | | | {target('equals fa.modal')} |"
        )
    lines += sweep_floor_readme_rows(result, target)
    big = sc["rows"][-1]
    if "opensees_s" in big:
        lines.append(
            f"| lowest 6 modes, {big['elements_per_arm']:,} elements per arm "
            f"({big['n_dof']:,} DOF) | `fa.sweep` {big['sweep_s']:.2g} s, error of ω1 "
            f"{_format_error(big['sweep_error'])} | OpenSeesPy {big['opensees_s']:.2g} s, error "
            f"{_format_error(big.get('opensees_error'))} | | |"
        )
    if result.get("collect_only_s") is not None:
        lines.append(
            f"| `pytest --collect-only` | {result['collect_only_s']:.1f} s | | "
            f"| {target('collect-only')} |"
        )
    lines += ["", _accuracy_sentence(result)]
    return "\n".join(lines)


def _accuracy_sentence(result: dict) -> str:
    """Where round-off takes omega1 from each assembled solver, from the formulations rows."""
    rows = result["formulations"]["rows"]
    finest = {}
    for r in rows:
        for method in ("eigh", "cholesky", "sparse"):
            if f"{method}_error" in r:
                finest[method] = r
    parts = [
        f"{FORMULATIONS[mth]} is off the mesh's own value by "
        f"{abs(r[mth] / r['sweep'] - 1):.1e} at {r['elements_per_arm']} elements per arm"
        for mth, r in finest.items()
    ]
    return (
        "`fa.sweep` (relative coordinates) keeps ω1 to the mesh's own discretization error "
        "at every size; " + "; ".join(parts) + " (round-off, the distance to `fa.sweep` on "
        f"the same mesh). The slope of log time against log DOF is "
        f"{format_slope(result['scaling']['slope_sweep'])} for `fa.sweep`."
    )


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.2g} ms"


def _rate(x: float) -> str:
    """A rate to 2 significant digits with a thousands separator: 6347.7 -> '6,300'."""
    return f"{float(f'{x:.2g}'):,.0f}"


def formulation_roundoff(result: dict) -> pd.DataFrame:
    """Each formulation's distance to the mesh's own omega1 (fa.sweep on the same mesh):
    round-off, not discretization, by its order of magnitude (the formulations rows)."""
    rows = []
    for r in result["formulations"]["rows"]:
        row: dict = {"elements/arm": r["elements_per_arm"]}
        for method, label in FORMULATIONS.items():
            if method in r:
                off = abs(r[method] / r["sweep"] - 1)
                row[label] = "< 1e-11" if off < 1e-11 else f"< 1e{int(np.ceil(np.log10(off)))}"
            else:
                row[label] = "-"
        rows.append(row)
    return pd.DataFrame(rows).set_index("elements/arm")


__all__ = [
    "FORMULATIONS",
    "default_method_lines",
    "discretization",
    "format_slope",
    "format_table",
    "formulation_accuracy",
    "formulation_roundoff",
    "readme_block",
    "roundoff",
    "scaling_accuracy",
]
