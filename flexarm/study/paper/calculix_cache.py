"""The cached CalculiX runs of the paper's robot (``data/reference/``): our stand-in for the
paper's "Abaqus Software" column of Table II.

:func:`paper_results` reruns CalculiX where ``ccx`` is installed and checks the fresh numbers
against the cache, so the notebooks show the same values with or without CalculiX.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd

from flexarm.mesh import mesh_model
from flexarm.model import paper_manipulator
from flexarm.references.calculix import available, ccx_version, run, write_deck
from flexarm.study.outputs import REFERENCE

#: The paper's two meshes (9 and 21 flexarm nodes) are cached, with the fine reference mesh.
PAPER_CACHE = REFERENCE / "calculix_paper.csv"
PAPER_RUNS = (
    # (label, flexarm nodes, B32R elements per flexarm element, planar)
    ("9nodes", 9, 1, False),
    ("9nodes_planar", 9, 1, True),
    ("21nodes", 21, 1, False),
    ("21nodes_planar", 21, 1, True),
    ("fine", 41, 8, False),
    ("fine_planar", 41, 8, True),
)
PAPER_MODES = 12


def _paper_runs(n_modes: int = PAPER_MODES) -> pd.DataFrame:
    """Run CalculiX on the paper's robot (Table I, clamped) for every entry of PAPER_RUNS."""
    tables = []
    for label, nodes, refine, planar in PAPER_RUNS:
        mesh = mesh_model(paper_manipulator(), nodes=nodes)
        res = run(write_deck(mesh, n_modes, planar=planar, refine=refine, title=label))
        table = res.modes.assign(run=label, flexarm_nodes=nodes, refine=refine, planar=planar)
        tables.append(table)
    cols = ["run", "flexarm_nodes", "refine", "planar", "mode", "omega_rad_s", "freq_hz"]
    return pd.concat(tables, ignore_index=True)[[*cols, "kind", "z_fraction"]]


def write_paper_cache(n_modes: int = PAPER_MODES) -> pd.DataFrame:
    """Recompute :func:`_paper_runs` and store under data/reference/: the decks of the paper's
    9- and 21-node meshes (``calculix_paper_<run>.inp``), the raw ``.dat`` of the 9-node run,
    and every run's frequencies with their labels (``calculix_paper.csv`` and ``.json``)."""
    REFERENCE.mkdir(parents=True, exist_ok=True)
    for label, nodes, refine, planar in PAPER_RUNS:
        if label in ("9nodes", "21nodes", "21nodes_planar"):
            mesh = mesh_model(paper_manipulator(), nodes=nodes)
            deck = write_deck(mesh, n_modes, planar=planar, refine=refine, title=label)
            (REFERENCE / f"calculix_paper_{label}.inp").write_text(deck)
            if label == "9nodes":  # a raw .dat sample for the parser's test
                (REFERENCE / "calculix_paper_9nodes.dat").write_text(run(deck).dat)
    df = _paper_runs(n_modes)
    df.to_csv(PAPER_CACHE, index=False, float_format="%.7g", lineterminator="\n")
    meta = {"ccx": ccx_version(), "element": "B32R (expanded to C3D20R)", "n_modes": n_modes}
    PAPER_CACHE.with_suffix(".json").write_text(json.dumps(meta, indent=1) + "\n")
    return df


def paper_results(recompute: bool | None = None, rtol: float = 1e-5) -> pd.DataFrame:
    """CalculiX frequencies of the paper's robot: the cache in data/reference/, checked.

    With ``recompute=None`` CalculiX is rerun when ``ccx`` is on PATH and the fresh numbers
    are compared with the cache (a difference beyond ``rtol`` raises); without ccx the cache
    is returned as stored. ``recompute=False`` always reads the cache.
    """
    cached = pd.read_csv(PAPER_CACHE)
    if recompute is False or (recompute is None and not available()):
        return cached
    fresh = _paper_runs(int(cached["mode"].max()))
    same_kind = (fresh.kind.to_numpy() == cached.kind.to_numpy()).all()
    rel = np.abs(fresh.omega_rad_s.to_numpy() / cached.omega_rad_s.to_numpy() - 1)
    if len(fresh) != len(cached) or not same_kind or rel.max() > rtol:
        raise RuntimeError(
            f"CalculiX results differ from the cache {PAPER_CACHE.name} (max rel. "
            f"difference {rel.max():.2e}); regenerate it with write_paper_cache()"
        )
    return fresh


def run_frequencies(
    results: pd.DataFrame, run: str, n_modes: int | None = None, kind: str = "in-plane"
) -> np.ndarray:
    """The lowest ``n_modes`` (all if None) frequencies (rad/s) of one ``run`` of
    :func:`paper_results` (a label of :data:`PAPER_RUNS`) and one ``kind`` of mode.

    >>> run_frequencies(paper_results(recompute=False), "fine_planar", 2).round(2).tolist()
    [39.28, 236.55]
    """
    of_kind = results[results.kind == kind]
    return of_kind[of_kind.run == run].omega_rad_s.to_numpy()[:n_modes]


def summary(results: pd.DataFrame, n_modes: int = 3) -> pd.DataFrame:
    """The lowest ``n_modes`` in-plane and out-of-plane frequencies (rad/s) of every run of
    :func:`paper_results`, one row per run and kind."""
    rows = []
    for (label, kind), df in results.groupby(["run", "kind"], sort=False):
        omega = df.omega_rad_s.to_numpy()[:n_modes]
        row = {"run": label, "kind": kind}
        row |= {f"omega{k + 1}": omega[k] if k < len(omega) else np.nan for k in range(n_modes)}
        rows.append(row)
    return pd.DataFrame(rows).set_index(["run", "kind"])


__all__ = [
    "PAPER_CACHE",
    "PAPER_MODES",
    "PAPER_RUNS",
    "paper_results",
    "run_frequencies",
    "summary",
    "write_paper_cache",
]
