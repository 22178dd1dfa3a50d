"""The paper's printed results (Table II) and flexarm's computation of the same table.

The printed numbers are read from ``flexarm/data/paper_table2.csv`` (transcribed once, with
their source) and shown beside ours; they are never used as inputs.
"""

from __future__ import annotations

from importlib import resources

import numpy as np
import pandas as pd

from flexarm.analysis import modal
from flexarm.model import paper_manipulator
from flexarm.study.paper.calculix_cache import paper_results
from flexarm.study.readme import paragraph, sci
from flexarm.sweeping import sweep

PAPER_TABLE2_CSV = "paper_table2.csv"
PAPER_COLUMNS = {
    "nodes_9_rad_s": "paper 9 nodes",
    "nodes_21_rad_s": "paper 21 nodes",
    "abaqus_rad_s": "paper Abaqus",
}


def read_paper_table2() -> pd.DataFrame:
    """Table II as printed (rad/s), indexed by mode, in the paper's order.

    >>> read_paper_table2().loc[1].tolist()
    [15.49, 15.15, 14.03]
    """
    with resources.files("flexarm.data").joinpath(PAPER_TABLE2_CSV).open("rb") as fh:
        df = pd.read_csv(fh, index_col="mode")
    return df[list(PAPER_COLUMNS)].rename(columns=PAPER_COLUMNS)


def flexarm_table2(
    robot=None, n_modes: int = 3, reference_elements: int = 200, references=("exact", "opensees")
) -> pd.DataFrame:
    """flexarm's Table II (rad/s): the 9- and 21-node models, a converged mesh of
    ``reference_elements`` per arm, and the named reference methods on the 21-node mesh
    ("exact" needs no mesh: it is the exact solution of the continuous frame)."""
    robot = paper_manipulator() if robot is None else robot
    columns = {
        "flexarm 9 nodes": modal(robot, nodes=9, n_modes=n_modes).omega,
        "flexarm 21 nodes": modal(robot, nodes=21, n_modes=n_modes).omega,
        # the same FEM, solved by fa.sweep: exact Cholesky factors in cantilever coordinates
        # keep ~1e-12 at a mesh this fine, where the assembled solvers are off by ~1e-8
        f"flexarm {reference_elements} el/arm": sweep(
            robot, [robot.joint_angles_deg], elements_per_arm=reference_elements, n_modes=n_modes
        )[0],
    }
    for method in references:
        columns[f"{method} (21 nodes)" if method != "exact" else "exact"] = modal(
            robot, nodes=21, n_modes=n_modes, method=method
        ).omega
    return pd.DataFrame(columns, index=pd.RangeIndex(1, n_modes + 1, name="mode"))


def calculix_columns(n_modes: int = 3) -> pd.DataFrame:
    """The cached CalculiX in-plane frequencies of the paper's robot (data/reference/), our
    stand-in for the paper's "Abaqus Software" column: 21-node mesh and the fine mesh."""
    df = paper_results(recompute=False)
    planar = df[df.planar & (df.kind == "in-plane")]
    cols = {}
    for run, label in (
        ("21nodes_planar", "CalculiX (21 nodes)"),
        ("fine_planar", "CalculiX fine"),
    ):
        cols[label] = planar[planar.run == run].omega_rad_s.to_numpy()[:n_modes]
    return pd.DataFrame(cols, index=pd.RangeIndex(1, n_modes + 1, name="mode"))


def table2_errors(table2: pd.DataFrame, printed_columns) -> dict[str, float]:
    """Relative errors ``|omega / omega_exact - 1|`` behind notebook 04's claims: the 21-node FEM
    for modes 1 and 3, OpenSeesPy against the 21-node FEM, CalculiX's worst (when cached) and the
    paper's printed columns' best. Over the flexible modes only: a rigid-body mode (a pinned or
    free base) is exactly 0 in every computed column and has no relative error (NaN for the
    21-node FEM's mode 1 or 3 when that mode is rigid); ``"rigid"`` is the largest computed
    |omega| of the rigid-body modes (0 when there are none)."""
    flexible = table2["exact"] > 0

    def rel(col):
        return (table2[col] / table2["exact"] - 1).abs()[flexible]

    fem = rel("flexarm 21 nodes")
    opensees = table2["opensees (21 nodes)"] / table2["flexarm 21 nodes"] - 1
    computed = [c for c in table2 if c not in set(printed_columns)]
    errors = {
        "21 nodes, mode 1": fem.get(1, np.nan),
        "21 nodes, mode 3": fem.get(3, np.nan),
        "opensees": opensees.abs()[flexible].max(),
        "printed": min(rel(c).min() for c in printed_columns),
        "rigid": float(table2.loc[~flexible, computed].abs().to_numpy().max(initial=0.0)),
    }
    if "CalculiX fine" in table2:
        errors["calculix"] = max(rel("CalculiX fine").max(), rel("CalculiX (21 nodes)").max())
    return errors


def table2_findings(
    spread9: float, drop9to21: float, factor: float, straight: float, below: tuple[float, float]
) -> str:
    """The README's summary of notebook 04: the computed columns agree; the printed ones do not
    follow from the model (they lie ``below`` = (least, most) times below the exact frequencies;
    9-node ``spread9``; our omega2 changes by ``drop9to21`` from 9 to 21 nodes; ``factor``
    below the straight 2 m cantilever's ``straight`` rad/s)."""
    return paragraph(
        "Every column computed from the stated model — both meshes, a converged mesh, the exact "
        "solution, OpenSeesPy on the same mesh and CalculiX's 3-D model — agrees with the others "
        "to the accuracy of its discretization. **The paper's printed values do not follow from "
        f"its model**: every one lies {below[0]:.1f} to {below[1]:.0f} times *below* the exact "
        "frequency, where a consistent-mass finite-element frequency is an upper bound of it (a "
        "Rayleigh–Ritz bound, on any mesh). Its modes are not in ascending order either, its "
        f"9-node column has three values within {spread9:.2%} of each other, refinement from 9 "
        f"to 21 nodes halves its second frequency (ours changes by {sci(drop9to21)}), and its "
        f"magnitude is {factor:.1f} times below a closed-form lower bound (a straight 2 m "
        f"cantilever: {straight:.2f} rad/s). Notebook 04 shows the evidence; notebook 09 tests "
        "every plausible reading of the printed numbers. Nothing in flexarm is tuned toward them."
    )


__all__ = [
    "PAPER_COLUMNS",
    "PAPER_TABLE2_CSV",
    "calculix_columns",
    "flexarm_table2",
    "read_paper_table2",
    "table2_errors",
    "table2_findings",
]
