"""Names every doctest can use: ``np``, ``fa`` and ``paper_manipulator``; one BLAS thread for
the notebook kernels nbval starts, as when `make reproduce` executed them; the long tests
and notebooks first."""

import ast
import os
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import flexarm as fa  # noqa: E402


@pytest.fixture(autouse=True)
def _doctest_names(doctest_namespace):
    doctest_namespace.update(np=np, fa=fa, paper_manipulator=fa.paper_manipulator)


def _longest_notebooks() -> tuple[str, ...]:
    """tools/reproduce.py's ``LONGEST`` (the notebooks that take longest), read from its source:
    importing it would import papermill in every pytest process."""
    tree = ast.parse((Path(__file__).parent / "tools" / "reproduce.py").read_text())
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "LONGEST" for t in node.targets
        ):
            return tuple(ast.literal_eval(node.value))
    raise LookupError("tools/reproduce.py assigns no LONGEST")


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config, items):
    """Tests marked ``long_running`` (tens of seconds of wall: a Voila server and a browser)
    first, and notebooks under nbval in the order ``make reproduce`` starts them (the longest
    first, each notebook's cells in order), so that xdist starts them at once and the short
    ones fill both cores at the end instead of one worker finishing alone; the rest keep
    their order."""
    longest = _longest_notebooks() if any(i.path.suffix == ".ipynb" for i in items) else ()

    def rank(item) -> int:
        if item.path.suffix != ".ipynb":
            return 0
        stem = item.path.stem
        return longest.index(stem) if stem in longest else len(longest)

    items.sort(key=lambda item: (item.get_closest_marker("long_running") is None, rank(item)))
