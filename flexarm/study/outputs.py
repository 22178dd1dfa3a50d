"""What the study writes, where, and at which digits: paths of the repository's outputs and
tables written with the digits every BLAS kernel reproduces (issue 18).

A notebook writes its figures and tables under :data:`OUTPUT`: the repository, or the staging
folder of ``tools/reproduce.py`` (``FLEXARM_OUTPUT``), published only when the run succeeds.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "data"
REFERENCE = DATA / "reference"
#: The committed results (read, e.g. the saved bench run).
SAVED_RESULTS = DATA / "results"
#: Where a notebook writes its figures and tables: the repository, or the staging folder that
#: tools/reproduce.py names in ``FLEXARM_OUTPUT`` (published only when the run succeeds).
OUTPUT = Path(os.environ.get("FLEXARM_OUTPUT") or ROOT)
RESULTS = OUTPUT / "data" / "results"
FIGURES = OUTPUT / "figures"

#: Significant digits of a float column of data/results, unless the table says otherwise: a
#: well-conditioned frequency repeats to about 1e-10 on every BLAS kernel (measured under
#: SkylakeX, Haswell, Sandybridge and Nehalem), so seven digits leave a margin of 1e3.
CSV_DIGITS = 7
#: Columns named like this hold percentages or differences of nearby numbers: they carry
#: ``PERCENT_DECIMALS`` decimals of a percentage point, not significant digits (a difference
#: of two results keeps the absolute, not the relative, accuracy of the results).
PERCENT_COLUMN = re.compile(r"percent")
PERCENT_DECIMALS = 3
#: A value below this fraction of its column's largest magnitude is round-off: written as 0.
ZERO_RTOL = 1e-12


def stable_number(value: float, digits: int | None = None, decimals: int | None = None) -> str:
    """``value`` as text with ``digits`` significant digits or ``decimals`` decimals (one of
    the two), ``-0`` written as ``0``: the digits a result keeps on every machine.

    >>> stable_number(39.2578221, digits=5), stable_number(-12.49233, decimals=2)
    ('39.258', '-12.49')
    >>> stable_number(-1e-19, decimals=3), stable_number(float("nan"), digits=3)
    ('0', '')
    """
    if value != value:
        return ""
    if decimals is not None:
        text = f"{float(value):.{decimals}f}"
        text = text.rstrip("0").rstrip(".") if "." in text else text
        return "0" if float(text) == 0 else text
    text = f"{float(value):.{digits or CSV_DIGITS}g}"
    return "0" if float(text) == 0 else text


def stable_digits(
    df: pd.DataFrame,
    digits: int | Mapping[str, int] = CSV_DIGITS,
    decimals: Mapping[str, int] | None = None,
    zero_below: Mapping[str, float] | None = None,
) -> pd.DataFrame:
    """``df`` with its float columns as text at the precision each one supports.

    ``digits``: significant digits, for all float columns or per column (default
    :data:`CSV_DIGITS`); ``decimals``: fixed decimals per column (columns matching
    :data:`PERCENT_COLUMN` get :data:`PERCENT_DECIMALS` unless named here or in ``digits``);
    ``zero_below``: per column, the magnitude under which a value is round-off and written as
    0 (default :data:`ZERO_RTOL` times the column's largest magnitude).

    >>> df = pd.DataFrame({"x_m": [0.0123456789, 3e-17], "gap_percent": [-12.492331, 1e-6]})
    >>> stable_digits(df, digits=5).to_dict("list")
    {'x_m': ['0.012346', '0'], 'gap_percent': ['-12.492', '0']}
    """
    decimals, zero_below = dict(decimals or {}), dict(zero_below or {})
    per_column = digits if isinstance(digits, Mapping) else {}
    out = df.copy()
    for column in df.columns:
        values = df[column]
        if not pd.api.types.is_float_dtype(values):
            continue
        name = str(column)
        places = decimals.get(name)
        if places is None and name not in per_column and PERCENT_COLUMN.search(name):
            places = PERCENT_DECIMALS
        sig = per_column.get(name, CSV_DIGITS) if per_column else int(digits)  # type: ignore[arg-type]
        scale = float(np.nanmax(np.abs(values))) if values.notna().any() else 0.0
        floor = zero_below.get(name, ZERO_RTOL * scale)
        shown = values.where(~(values.abs() < floor), 0.0)
        out[column] = [stable_number(v, digits=sig, decimals=places) for v in shown]
    if pd.api.types.is_float_dtype(out.index):  # an input grid (theta1, move time): as %g
        out.index = pd.Index([stable_number(v) for v in out.index], name=out.index.name)
    return out


def write_table(
    df: pd.DataFrame,
    name: str,
    index: bool = True,
    digits: int | Mapping[str, int] = CSV_DIGITS,
    decimals: Mapping[str, int] | None = None,
    zero_below: Mapping[str, float] | None = None,
) -> Path:
    """Write ``df`` to ``data/results/<name>.csv`` at the precision of :func:`stable_digits`
    (same options), so that every BLAS kernel writes the same bytes."""
    path = RESULTS / f"{name}.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    table = stable_digits(df, digits, decimals, zero_below)
    table.to_csv(path, index=index, lineterminator="\n")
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


__all__ = [
    "CSV_DIGITS",
    "DATA",
    "FIGURES",
    "OUTPUT",
    "PERCENT_COLUMN",
    "PERCENT_DECIMALS",
    "REFERENCE",
    "RESULTS",
    "ROOT",
    "SAVED_RESULTS",
    "ZERO_RTOL",
    "stable_digits",
    "stable_number",
    "write_markdown",
    "write_table",
]
