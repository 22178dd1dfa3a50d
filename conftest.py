"""Names every doctest can use: ``np``, ``fa`` and ``paper_manipulator``; one BLAS thread for
the notebook kernels nbval starts, as when `make reproduce` executed them; the long tests
first."""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import flexarm as fa  # noqa: E402


@pytest.fixture(autouse=True)
def _doctest_names(doctest_namespace):
    doctest_namespace.update(np=np, fa=fa, paper_manipulator=fa.paper_manipulator)


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config, items):
    """Tests marked ``long_running`` (tens of seconds of wall: a Voila server and a browser)
    first, so that xdist starts them at once and the many short tests fill both cores at the
    end instead of one worker finishing alone; the rest keep their order."""
    items.sort(key=lambda item: item.get_closest_marker("long_running") is None)
