"""What a notebook shows besides its tables: package versions, a matrix as a table, tidy
numbers, wide pandas display."""

from __future__ import annotations

import importlib.metadata
import platform

import numpy as np
import pandas as pd


def versions(packages=("flexarm", "numpy", "scipy", "matplotlib", "pandas")) -> str:
    """One line of package versions and the BLAS kernel (round-off differs between kernels)
    for a notebook's first code cell (machine-dependent: its output is not compared)."""
    from flexarm._threads import blas_threads

    parts = [f"python {platform.python_version()}"]
    for name in packages:
        try:
            parts.append(f"{name} {importlib.metadata.version(name)}")
        except importlib.metadata.PackageNotFoundError:
            parts.append(f"{name} (not installed)")
    parts += [
        f"{b['internal_api']} {b['version']} kernel {b['architecture'] or 'unknown'}"
        for b in blas_threads()
    ]
    return ", ".join(parts)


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


def wide_display(rows: int = 200, width: int = 200, colwidth: int = 90) -> None:
    """Let pandas show long, wide tables whole (the notebooks' tables of readings)."""
    pd.set_option("display.max_rows", rows)
    pd.set_option("display.width", width)
    pd.set_option("display.max_colwidth", colwidth)


__all__ = [
    "DOF_LABELS",
    "matrix_table",
    "tidy",
    "versions",
    "wide_display",
]
