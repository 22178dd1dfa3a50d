"""The benchmark behind ``python -m flexarm.study.bench``: speed against peers in one process.

Four measurements (:mod:`.measurements`), each the median of repeated runs (timings vary with
machine load; the accuracy columns do not), run with whatever BLAS variables the environment
has (none, for the saved run): flexarm limits BLAS to one thread itself, and
:func:`machine` records each library's default and in-flexarm thread counts.

* ``single_solve`` (21 nodes) and ``single_solve_9`` -- one modal solve of the paper's model,
  model building included: :func:`flexarm.modal` against OpenSeesPy
  (:mod:`flexarm.references.opensees`) on the same mesh, interleaved; also on a model never
  solved before (caches emptied);
* ``sweep`` -- omega1..omega3 over 3600 configurations (theta2 from -180 to 180 deg):
  :func:`flexarm.sweep` against loops of :func:`flexarm.modal`, OpenSeesPy and
  ``scipy.linalg.eigh`` (each timed on an evenly spaced subset and reported in configurations
  per second, with the largest difference to the sweep);
* ``scaling`` -- the lowest 6 modes on meshes of 10, 100, 1000, 10000 elements per arm: time,
  peak traced memory and the error of omega1 against the exact (dynamic stiffness) solution,
  for ``fa.modal(method="sparse")``, for :func:`flexarm.sweep` and for OpenSeesPy's banded
  ARPACK; with the fitted log-log slope of time against the DOF count;
* ``formulations`` -- omega1 on fine meshes by the dense ``eigh(K, M)``, the paper's inverse
  formulation (Cholesky reduction, Eq. 17-22), shift-invert Lanczos and the sweep's relative
  coordinates, against the exact solution.

:func:`run` makes them all (:mod:`.suite`), with ``pytest --collect-only``'s time, the profiles
of one solve and of the sweep (:mod:`.profile`) and the targets of issue 13 (:mod:`.targets`);
:func:`format_table` prints a run, :func:`readme_block` writes the README's table, and
:func:`scaling_accuracy`, :func:`formulation_accuracy`, :func:`formulation_roundoff` tabulate
its accuracy columns (:mod:`.table`). Timings are never asserted in tests;
``tests/test_bench.py`` runs a tiny configuration and checks the JSON's shape only.
"""

from flexarm.study.bench.measurements import (
    fitted_slope,
    formulations,
    scaling,
    single_solve,
    sweep_benchmark,
)
from flexarm.study.bench.profile import single_solve_profile, sweep_profile
from flexarm.study.bench.suite import FULL, MODES, QUICK, TINY, machine, run
from flexarm.study.bench.table import (
    discretization,
    format_table,
    formulation_accuracy,
    formulation_roundoff,
    readme_block,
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
    "formulation_roundoff",
    "formulations",
    "machine",
    "readme_block",
    "roundoff",
    "run",
    "scaling",
    "scaling_accuracy",
    "single_solve",
    "single_solve_profile",
    "sweep_benchmark",
    "sweep_profile",
]
