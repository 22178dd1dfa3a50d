"""The paper's printed results (Table II) and flexarm's computation of the same table.

The printed numbers are read from ``flexarm/data/paper_table2.csv`` (transcribed once, with
their source) and shown beside ours; they are never used as inputs.
"""

from __future__ import annotations

from importlib import resources

import pandas as pd

from ..analysis import modal
from ..model import paper_manipulator
from ..sweeping import sweep
from .calculix_cache import paper_results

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
