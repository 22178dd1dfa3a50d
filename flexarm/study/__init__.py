"""The study: this repository's own use of the :mod:`flexarm` library.

Everything here exists for the notebooks, the README and the benchmark, never for a user's
model: the house style of figures (:mod:`.plotting`, imported on first use as
``study.plotting``), figures (:mod:`.figures`), tables and README blocks (:mod:`.outputs`,
:mod:`.readme`), the notebooks' prose as assertions (:mod:`.claims`) and their parameter
checks (:mod:`.parameters`), the paper's readings (:mod:`.paper`), the verification tables
(:mod:`.verification`), the motion studies (:mod:`.response_studies`, :mod:`.model_comparison`,
:mod:`.payload`, :mod:`.payload_tables`), the benchmark (:mod:`.bench`) and the explorer's view
(:mod:`.explorer`). The study imports the library; the library never imports the study
(``tests/test_layout.py`` and the import-linter contract check it).

The names a notebook needs most are here: ``from flexarm import study``, then
``study.claim(...)``, ``study.write_table(...)``, ``study.FIGURES``, ``study.plotting``.
"""

from flexarm.study.claims import ClaimError, changed_parameters, claim
from flexarm.study.display import DOF_LABELS, matrix_table, tidy, versions, wide_display
from flexarm.study.outputs import (
    CSV_DIGITS,
    DATA,
    FIGURES,
    OUTPUT,
    REFERENCE,
    RESULTS,
    ROOT,
    SAVED_RESULTS,
    stable_digits,
    stable_number,
    write_markdown,
    write_table,
)
from flexarm.study.parameters import PARAMETER_RULES, check_parameters
from flexarm.study.readme import paragraph, sci, sync_readme, write_block


def __getattr__(name: str):
    """Import :mod:`.plotting` (matplotlib) on first use: ``study.plotting.use_style()``."""
    if name == "plotting":
        from importlib import import_module

        return import_module(f".{name}", __name__)
    raise AttributeError(f"module 'flexarm.study' has no attribute {name!r}")


__all__ = [
    "CSV_DIGITS",
    "DATA",
    "DOF_LABELS",
    "FIGURES",
    "OUTPUT",
    "PARAMETER_RULES",
    "REFERENCE",
    "RESULTS",
    "ROOT",
    "SAVED_RESULTS",
    "ClaimError",
    "changed_parameters",
    "check_parameters",
    "claim",
    "matrix_table",
    "paragraph",
    "sci",
    "stable_digits",
    "stable_number",
    "sync_readme",
    "tidy",
    "versions",
    "wide_display",
    "write_block",
    "write_markdown",
    "write_table",
]
