"""The base moves on which notebook 10a compares flexarm's models with Exudyn (Section VI's
straight robot), shared by :mod:`flexarm.study.model_comparison`, which runs them, and
:mod:`flexarm.study.verification.exudyn_cache`, which stores Exudyn's runs of them."""

from __future__ import annotations

#: The three moves of the comparison: (move, move time in s, angle in deg or None for a turn).
MOVES_COMPARED = (("rest-to-rest", 1.0, 90.0), ("rest-to-rest", 0.37, 90.0), ("turn", 2.0, None))
#: The shapers of the comparison, each move run with each.
SHAPERS_COMPARED = ("none", "zv")
#: Unshaped 90 deg rest-to-rest move times (s) of the deflection range (u/L from 2 % to 16 %).
DEFLECTION_TIMES = (0.2, 0.25, 0.3, 0.33, 0.37, 0.45, 0.6, 1.0)
#: Exudyn's finer step (s) for the ZV turn, a quarter of the default
#: (:data:`~flexarm.motion.multibody.EXUDYN_DT`).
FINE_DT = 2.5e-4

__all__ = ["DEFLECTION_TIMES", "FINE_DT", "MOVES_COMPARED", "SHAPERS_COMPARED"]
