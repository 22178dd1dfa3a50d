"""The benchmark behind ``python -m flexarm bench``: speed against peers in one process.

Four measurements (:mod:`.measurements`), each the median of repeated runs (timings vary with
machine load; the accuracy columns do not):

* ``single_solve`` -- one modal solve of the paper's 21-node model, model building included:
  :func:`flexarm.modal` against OpenSeesPy (:mod:`flexarm.references.opensees`) on the same
  mesh;
* ``sweep`` -- omega1..omega3 over 3600 configurations (theta2 from -180 to 180 deg):
  :func:`flexarm.sweep` against a loop of OpenSeesPy and a loop of ``scipy.linalg.eigh`` (each
  timed on an evenly spaced subset and reported in configurations per second);
* ``scaling`` -- the lowest 6 modes on meshes of 10, 100, 1000, 10000 elements per arm: time,
  peak traced memory and the error of omega1 against the exact (dynamic stiffness) solution,
  for ``fa.modal(method="sparse")``, for :func:`flexarm.sweep` and for OpenSeesPy's banded
  ARPACK; with the fitted log-log slope of time against the DOF count;
* ``formulations`` -- omega1 on fine meshes by the dense ``eigh(K, M)``, the paper's inverse
  formulation (Cholesky reduction, Eq. 17-22), shift-invert Lanczos and the sweep's relative
  coordinates, against the exact solution.

:func:`run` makes them all (:mod:`.suite`); :func:`format_table` prints a run and
:func:`scaling_accuracy`, :func:`formulation_accuracy` tabulate its accuracy columns
(:mod:`.table`). Timings are never asserted in tests; ``tests/test_bench.py`` runs a tiny
configuration and checks the JSON's shape only.
"""

from .measurements import fitted_slope, formulations, scaling, single_solve, sweep_benchmark
from .suite import FULL, MODES, QUICK, TINY, machine, run
from .table import (
    discretization,
    format_table,
    formulation_accuracy,
    roundoff,
    scaling_accuracy,
)

__all__ = [
    "FULL",
    "MODES",
    "QUICK",
    "TINY",
    "discretization",
    "fitted_slope",
    "format_table",
    "formulation_accuracy",
    "formulations",
    "machine",
    "roundoff",
    "run",
    "scaling",
    "scaling_accuracy",
    "single_solve",
    "sweep_benchmark",
]
