"""The benchmark's figures as text: the table of ``python -m flexarm bench`` and the accuracy
tables of notebook 11, with the number formatters they share."""

from __future__ import annotations

import numpy as np
import pandas as pd


def format_table(result: dict) -> str:
    """The benchmark's figures (a :func:`flexarm.bench.run` dict) as readable text."""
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
            f"{(r['sparse_peak_bytes'] or 0) / 1e6:7.1f} {format_error(r.get('sparse_error')):>9}"
            f"{'!' if r['sparse_warned'] else ' '}  {r['sweep_s']:8.3f} "
            f"{r['sweep_peak_bytes'] / 1e6:7.1f} {format_error(r.get('sweep_error')):>9}"
        )
        if "opensees_s" in r:
            line += f"   {r['opensees_s']:8.3f} {format_error(r.get('opensees_error')):>9}"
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
    lines += ["", "omega1 error against the exact solution, by formulation"]
    for r in result["formulations"]["rows"]:
        parts = [f"{k[:-6]} {format_error(v)}" for k, v in r.items() if k.endswith("_error")]
        lines.append(f"  {r['elements_per_arm']:>5} el/arm: " + ", ".join(parts))
    return "\n".join(lines)


def format_error(x: float | None) -> str:
    """A relative error to 2 digits, "NaN" for a solve that gave none.

    >>> format_error(5.4e-08), format_error(None)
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
