"""The benchmark behind ``python -m flexarm bench``."""

from .suite import *  # noqa: F403
from .suite import FULL, QUICK, TINY, fitted_slope, format_table, machine, run  # noqa: F401
