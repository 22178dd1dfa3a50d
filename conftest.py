"""Names every doctest can use: ``np``, ``fa`` and ``paper_manipulator``; one BLAS thread for
the notebook kernels nbval starts, as when `make reproduce` executed them."""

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
