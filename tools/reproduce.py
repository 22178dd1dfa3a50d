"""The main job: re-execute every notebook in order with papermill, outputs kept in place.

    python tools/reproduce.py                 # all notebooks/NN_*.ipynb (and NNa_*.ipynb), sorted
    python tools/reproduce.py notebooks/04_table2_eigenfrequencies.ipynb -p theta2 0

``-p NAME VALUE`` must name a variable that the notebook's ``parameters`` cell assigns (else
one error line, exit 2); VALUE is read as a Python literal (``9``, ``-15.0``, ``"(9, 21)"``)
or else kept as a string. Each notebook is executed into a temporary file next to it, which
replaces it only when the run succeeds: a failed run (a false claim, a bad parameter) leaves
the committed notebook untouched. Papermill's timing metadata is removed, so that re-running
on the same machine changes no committed byte. Figures go to figures/ and tables to
data/results/ (the notebooks write them).
"""

from __future__ import annotations

import argparse
import ast
import os
import re
import sys
import tempfile
from pathlib import Path

import nbformat
import papermill

from flexarm.report import sync_readme

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
#: The notebooks of the main job: two digits, an optional letter of a split notebook, "_".
NOTEBOOK_NAME = re.compile(r"\d\d[a-z]?_.+\.ipynb")

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


class ParameterError(ValueError):
    """A ``-p NAME`` that the notebook's parameters cell does not define."""


def notebooks(folder: Path = NOTEBOOKS) -> list[Path]:
    """The notebooks of ``folder`` in run order (``08a_`` after ``08_``, before ``09_``)."""
    return sorted(p for p in folder.iterdir() if NOTEBOOK_NAME.fullmatch(p.name))


def parameter_names(path: Path) -> list[str]:
    """The names assigned in the notebook's cell tagged ``parameters`` (tuple unpacking too)."""
    nb = nbformat.read(path, as_version=4)
    cells = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
    names: list[str] = []
    for cell in cells:
        for node in ast.walk(ast.parse(cell.source)):
            if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                names.append(node.id)
    return list(dict.fromkeys(names))


def check_names(path: Path, parameters: dict) -> None:
    """Refuse parameters that ``path``'s parameters cell does not define (one line)."""
    known = parameter_names(path)
    unknown = [name for name in parameters if name not in known]
    if unknown:
        allowed = ", ".join(known) if known else "none (no cell tagged 'parameters')"
        raise ParameterError(
            f"{path.name} has no parameter {', '.join(unknown)}; its parameters: {allowed}"
        )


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
    """Execute ``path`` into a temporary file beside it; replace ``path`` only on success."""
    print(f"running {_shown(path)}", flush=True)
    check_names(path, parameters)
    handle, name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".ipynb", dir=path.parent)
    os.close(handle)
    temporary = Path(name)
    try:
        papermill.execute_notebook(
            str(path),
            str(temporary),
            parameters=parameters,
            cwd=str(path.parent),
            kernel_name="python3",
            progress_bar=False,
        )
        clean(temporary)
        os.replace(temporary, path)
    finally:
        temporary.unlink(missing_ok=True)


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
    paths = [p.resolve() for p in args.notebooks] or notebooks()
    parameters = {name: _value(v) for name, v in args.p}
    if parameters and len(paths) != 1:
        parser.error("-p needs exactly one notebook")
    try:
        for path in paths:
            check_names(path, parameters)
    except (ParameterError, OSError) as error:
        print(f"reproduce.py: error: {error}", file=sys.stderr)
        return 2
    for path in paths:
        try:
            run(path, parameters)
        except papermill.PapermillExecutionError as error:  # a false claim, a bad parameter
            print(
                f"reproduce.py: error: {path.name}: {error.ename}: {error.evalue}", file=sys.stderr
            )
            print(f"  ({path.name} left as it was)", file=sys.stderr)
            return 1
    changed = sync_readme()
    if changed:
        print("README blocks regenerated: " + ", ".join(changed), flush=True)
    return 0


def _value(text: str):
    """A Python literal (int, float, tuple, quoted string, ...) or else the text itself."""
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        return text


def _shown(path: Path) -> str:
    try:
        return str(path.relative_to(ROOT))
    except ValueError:
        return str(path)


if __name__ == "__main__":
    sys.exit(main())
