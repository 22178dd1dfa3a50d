"""CalculiX on the Table I robot's arms as solid C3D20R bodies (``data/reference/``): the
evidence for where the -0.9 % of out-of-plane mode 2 against CalculiX's B32R beams comes from.

B32R expands into one brick across the section, whose bilinear warping stiffens torsion by
18 % (:mod:`flexarm.references.calculix`); the solid model of
:mod:`flexarm.study.verification.solid_deck` has several bricks across the 0.04 x 0.03 m
rectangle, so its section warps freely. :func:`solid_results` reads the cached runs (and
reruns ccx, checking them, where it is installed); :func:`solid_comparison` puts them beside
flexarm's exact out-of-plane modes and the B32R model.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd

import flexarm as fa
from flexarm.mesh import mesh_model
from flexarm.references.calculix import available, ccx_version, run
from flexarm.study.outputs import REFERENCE
from flexarm.study.paper.calculix_cache import paper_results, run_frequencies
from flexarm.study.verification.solid_deck import write_solid_deck

SOLID_CACHE = REFERENCE / "calculix_solid.csv"
#: (label, theta2 (deg), bricks along each arm, bricks across (in the plane, along Z), modes)
SOLID_RUNS = (
    ("coarse", -15.0, 20, (3, 4), 8),
    ("long", -15.0, 40, (3, 4), 8),
    ("fine", -15.0, 40, (6, 8), 8),
    ("straight", 0.0, 40, (6, 8), 12),
)


def _robot(theta2: float) -> fa.Manipulator:
    return fa.paper_manipulator(joint_angles_deg=(45.0, theta2))


def solid_runs(labels=None) -> pd.DataFrame:
    """Run ccx on the :data:`SOLID_RUNS` named ``labels`` (all by default)."""
    tables = []
    for label, theta2, along, (ny, nz), n_modes in SOLID_RUNS:
        if labels is not None and label not in labels:
            continue
        deck = write_solid_deck(mesh_model(_robot(theta2), nodes=3), n_modes, along=along,
                                across=(ny, nz), title=label)  # fmt: skip
        table = run(deck).modes.assign(run=label, theta2_deg=theta2, along=along, ny=ny, nz=nz)
        tables.append(table)
    cols = ["run", "theta2_deg", "along", "ny", "nz", "mode", "omega_rad_s", "freq_hz"]
    return pd.concat(tables, ignore_index=True)[[*cols, "kind", "z_fraction"]]


def write_solid_cache() -> pd.DataFrame:
    """Run every :data:`SOLID_RUNS` entry (about a minute of ccx) and store the frequencies
    with their labels in ``data/reference/calculix_solid.csv`` (and ``.json``)."""
    df = solid_runs()
    df.to_csv(SOLID_CACHE, index=False, float_format="%.7g", lineterminator="\n")
    meta = {"ccx": ccx_version(), "element": "C3D20R solid", "runs": [r[0] for r in SOLID_RUNS]}
    SOLID_CACHE.with_suffix(".json").write_text(json.dumps(meta, indent=1) + "\n")
    return df


def solid_results(recompute: bool | None = None, rtol: float = 1e-5) -> pd.DataFrame:
    """The cached solid runs; with ``recompute=None`` rerun and checked against the cache
    where ccx is installed (a difference beyond ``rtol`` raises), ``False``: the cache.

    >>> solid_results(False).query("run == 'fine'").omega_rad_s.round(1).tolist()[:2]
    [39.3, 51.9]
    """
    cached = pd.read_csv(SOLID_CACHE)
    if recompute is False or (recompute is None and not available()):
        return cached
    fresh = solid_runs()
    rel = np.abs(fresh.omega_rad_s.to_numpy() / cached.omega_rad_s.to_numpy() - 1)
    if len(fresh) != len(cached) or rel.max() > rtol:
        raise RuntimeError(
            f"CalculiX solid results differ from {SOLID_CACHE.name} (max rel. difference "
            f"{rel.max():.2e}); regenerate it with write_solid_cache()"
        )
    return fresh


def out_of_plane(results: pd.DataFrame, label: str, n_modes: int = 3) -> np.ndarray:
    """The lowest out-of-plane frequencies (rad/s) of one solid run."""
    df = results[(results.run == label) & (results.kind == "out-of-plane")]
    return df.omega_rad_s.to_numpy()[:n_modes]


def solid_comparison(n_modes: int = 3, recompute: bool | None = False) -> pd.DataFrame:
    """Out-of-plane modes of the Table I robot: flexarm's exact solution (St-Venant J),
    CalculiX's B32R beams (fine run) and its C3D20R solids (fine run, and the change from the
    coarser ones: the solid model's discretization estimate), rad/s, with the deviations
    from flexarm (relative) and flexarm's torsion share."""
    exact = fa.modal(_robot(-15.0), nodes=21, method="exact", plane="out", n_modes=n_modes)
    b32r = run_frequencies(paper_results(recompute=False), "fine", n_modes, "out-of-plane")
    solid = solid_results(recompute)
    fine = out_of_plane(solid, "fine", n_modes)
    change = np.max(
        [np.abs(out_of_plane(solid, r, n_modes) / fine - 1) for r in ("coarse", "long")], axis=0
    )
    return pd.DataFrame(
        {
            "mode": np.arange(1, n_modes + 1),
            "torsion_share": getattr(exact, "torsion_share"),  # noqa: B009 (OutOfPlaneResult)
            "flexarm_exact": exact.omega,
            "ccx_B32R": b32r,
            "ccx_C3D20R": fine,
            "B32R_dev": b32r / exact.omega - 1,
            "C3D20R_dev": fine / exact.omega - 1,
            "C3D20R_change": change,
        }
    ).set_index("mode")


__all__ = [
    "SOLID_CACHE",
    "SOLID_RUNS",
    "out_of_plane",
    "solid_comparison",
    "solid_results",
    "solid_runs",
    "write_solid_cache",
]
