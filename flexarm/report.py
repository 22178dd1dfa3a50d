"""Helpers for the notebooks and scripts: repository paths, versions, stable tables.

Paths are resolved from the package's own location, so a notebook finds ``data/`` and
``figures/`` whatever its working directory.
"""

from __future__ import annotations

import importlib.metadata
import platform
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data"
RESULTS = DATA / "results"
REFERENCE = DATA / "reference"
FIGURES = ROOT / "figures"

#: Significant digits of numbers written to data/results: stable across BLAS builds.
CSV_FLOAT_FORMAT = "%.7g"


def versions(packages=("flexarm", "numpy", "scipy", "matplotlib", "pandas")) -> str:
    """One line of package versions for a notebook's first code cell (its output not compared)."""
    parts = [f"python {platform.python_version()}"]
    for name in packages:
        try:
            parts.append(f"{name} {importlib.metadata.version(name)}")
        except importlib.metadata.PackageNotFoundError:
            parts.append(f"{name} (not installed)")
    return ", ".join(parts)


def write_table(df: pd.DataFrame, name: str, index: bool = True) -> Path:
    """Write ``df`` to ``data/results/<name>.csv`` with a fixed number of significant digits."""
    path = RESULTS / f"{name}.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(path, index=index, float_format=CSV_FLOAT_FORMAT, lineterminator="\n")
    return path


def write_markdown(df: pd.DataFrame, name: str, floatfmt: str = ".2f") -> Path:
    """Write ``df`` as a Markdown table to ``data/results/<name>.md`` (for the README)."""
    path = RESULTS / f"{name}.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(_markdown(df, floatfmt) + "\n")
    return path


def _markdown(df: pd.DataFrame, floatfmt: str) -> str:
    """A pipe table without the optional ``tabulate`` dependency."""
    df = df.reset_index()
    cells = [[_fmt(v, floatfmt) for v in row] for row in df.itertuples(index=False)]
    header = [str(c) for c in df.columns]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(" ---: " for _ in header) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in cells]
    return "\n".join(lines)


def _fmt(value, floatfmt):
    if isinstance(value, float):
        return "" if value != value else format(value, floatfmt)
    return str(value)


DOF_LABELS = ("u1", "v1", "θ1", "u2", "v2", "θ2")


def matrix_table(matrix, labels=DOF_LABELS, digits: int = 6) -> pd.DataFrame:
    """A matrix as a labelled table of strings with ``digits`` significant digits (stable in
    print across BLAS builds; exact zeros shown as 0).

    >>> matrix_table(np.eye(2) * 1e8 / 3, labels=("a", "b"), digits=3)
              a         b
    a  3.33e+07         0
    b         0  3.33e+07
    """
    data = [[f"{float(v):.{digits}g}" if v else "0" for v in row] for row in np.asarray(matrix)]
    return pd.DataFrame(data, index=list(labels), columns=list(labels))


def tidy(df: pd.DataFrame, decimals: int = 4) -> pd.DataFrame:
    """``df`` rounded to ``decimals``, with -0.0 turned into 0.0 so that a value at round-off
    level prints the same on every machine.

    >>> tidy(pd.DataFrame({"x": [-1e-19, 1.23456]}), 2)["x"].tolist()
    [0.0, 1.23]
    """
    return df.round(decimals) + 0.0
