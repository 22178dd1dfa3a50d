"""The main job: re-execute every notebook in order with papermill, outputs kept in place.

    python tools/reproduce.py                 # all notebooks/NN_*.ipynb
    python tools/reproduce.py notebooks/04_table2_eigenfrequencies.ipynb -p theta2 0

Papermill's timing metadata is removed afterwards, so that re-running on the same machine
changes no committed byte. Figures go to figures/ and tables to data/results/ (the notebooks
write them).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import nbformat
import papermill

from flexarm.report import sync_readme

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"


WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def clean(path: Path) -> None:
    """Strip run-dependent data from a notebook: papermill's times and durations, and the
    random model ids of ipywidgets (live widgets need a kernel anyway; their text stays)."""
    nb = nbformat.read(path, as_version=4)
    nb.metadata.pop("papermill", None)
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        cell.metadata.pop("papermill", None)
        cell.metadata.pop("execution", None)
        for output in cell.get("outputs", []):
            output.get("data", {}).pop(WIDGET_VIEW, None)
    nbformat.write(nb, path)


def run(path: Path, parameters: dict) -> None:
    print(f"running {path.relative_to(ROOT)}", flush=True)
    papermill.execute_notebook(
        str(path),
        str(path),
        parameters=parameters,
        cwd=str(path.parent),
        kernel_name="python3",
        progress_bar=False,
    )
    clean(path)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="*", type=Path, help="default: all, in order")
    parser.add_argument(
        "-p",
        nargs=2,
        action="append",
        default=[],
        metavar=("NAME", "VALUE"),
        help="a parameter for papermill (with one notebook)",
    )
    args = parser.parse_args(argv)
    os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"  # figures inline
    os.environ["OPENBLAS_NUM_THREADS"] = "1"  # as in `make test`: displayed round-off matches
    paths = [p.resolve() for p in args.notebooks] or sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))
    parameters = {name: _value(v) for name, v in args.p}
    if parameters and len(paths) != 1:
        parser.error("-p needs exactly one notebook")
    for path in paths:
        run(path, parameters)
    changed = sync_readme()
    if changed:
        print("README blocks regenerated: " + ", ".join(changed), flush=True)
    return 0


def _value(text):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


if __name__ == "__main__":
    sys.exit(main())
