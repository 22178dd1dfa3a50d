"""Helpers for the notebooks and scripts: repository paths, versions, stable tables.

Paths are resolved from the package's own location, so a notebook finds ``data/`` and
``figures/`` whatever its working directory.
"""

from __future__ import annotations

import importlib.metadata
import platform
import re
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


class ClaimError(AssertionError):
    """A sentence of a notebook or the README that its own output contradicts."""


def claim(condition, statement: str) -> None:
    """Assert a notebook's prose: raise :class:`ClaimError` quoting ``statement`` when false.

    ``statement`` is the sentence as the reader sees it (with the numbers that decide it), so a
    failed ``make reproduce`` says which claim broke.

    >>> claim(1 < 2, "one is below two")
    >>> claim(2 < 1, "two is below one (2 vs 1)")
    Traceback (most recent call last):
    ...
    flexarm.report.ClaimError: claim does not hold: two is below one (2 vs 1)
    """
    if not bool(condition):
        raise ClaimError(f"claim does not hold: {statement}")


#: ``<!-- name -->`` ... ``<!-- /name -->``: a README block generated from data/results/<name>.md.
BLOCK = re.compile(r"<!-- ([a-z0-9_]+) -->\n(.*?)<!-- /\1 -->", flags=re.S)


def write_block(name: str, text: str) -> Path:
    """Write the README block ``name`` to ``data/results/<name>.md`` (see :func:`sync_readme`)."""
    path = RESULTS / f"{name}.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text.strip() + "\n")
    return path


def readme_blocks(text: str) -> dict[str, str]:
    """The generated blocks of a README text, by name (their content, stripped)."""
    return {m.group(1): m.group(2).strip() for m in BLOCK.finditer(text)}


def sync_readme(path: Path | None = None) -> list[str]:
    """Replace every generated block of the README by its ``data/results/<name>.md``.

    Returns the names of the blocks that changed; a block without its file raises
    FileNotFoundError naming it.
    """
    path = ROOT / "README.md" if path is None else path
    text = path.read_text()
    changed = []

    def fill(match):
        name = match.group(1)
        source = RESULTS / f"{name}.md"
        if not source.exists():
            raise FileNotFoundError(f"README block {name!r} has no data/results/{name}.md")
        new = source.read_text().strip()
        if new != match.group(2).strip():
            changed.append(name)
        return f"<!-- {name} -->\n{new}\n<!-- /{name} -->"

    new_text = BLOCK.sub(fill, text)
    if new_text != text:
        path.write_text(new_text)
    return changed
