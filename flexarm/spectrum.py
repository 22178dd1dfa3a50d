"""The whole spectrum of a planar frame: its in-plane and out-of-plane modes, merged.

``modal(model, plane="both")`` solves the two decoupled problems (:mod:`flexarm.out_of_plane`)
and returns a :class:`PlaneSpectrum`: the lowest ``n_modes`` of the union, ascending, each
labelled with its plane and, out of the plane, its share of torsion. The two results it came
from stay available (``in_plane``, ``out_of_plane``) with their mode shapes on their own DOF.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from .results import ModalResult

if TYPE_CHECKING:  # pandas is imported by table() only
    import pandas as pd

#: The values ``modal(..., plane=...)`` accepts.
PLANES = ("in", "out", "both")


@dataclass(frozen=True, eq=False)
class PlaneSpectrum:
    """The lowest ``n_modes`` modes of both planes, ascending in omega (an in-plane mode
    first where two are equal)."""

    in_plane: ModalResult
    out_of_plane: ModalResult
    n_modes: int

    @cached_property
    def _order(self) -> tuple[np.ndarray, np.ndarray]:
        omega = np.concatenate([self.in_plane.omega, self.out_of_plane.omega])
        plane = np.repeat([0, 1], [self.in_plane.n_modes, self.out_of_plane.n_modes])
        order = np.argsort(omega, kind="stable")[: self.n_modes]
        index = np.concatenate(
            [np.arange(self.in_plane.n_modes), np.arange(self.out_of_plane.n_modes)]
        )
        return plane[order], index[order]

    def _merged(self, in_values, out_values) -> np.ndarray:
        which, index = self._order
        values = np.concatenate(
            [np.asarray(in_values, dtype=float), np.asarray(out_values, dtype=float)]
        )
        offset = np.where(which == 1, self.in_plane.n_modes, 0)
        return values[offset + index]

    @property
    def omega(self) -> np.ndarray:
        """Angular frequencies (rad/s), ascending, of both planes."""
        return self._merged(self.in_plane.omega, self.out_of_plane.omega)

    @property
    def hz(self) -> np.ndarray:
        return self.omega / (2.0 * np.pi)

    @property
    def plane(self) -> np.ndarray:
        """ "in" or "out" for each mode."""
        return np.array(["in", "out"])[self._order[0]]

    @property
    def index(self) -> np.ndarray:
        """Each mode's index (0-based) in its own plane's result."""
        return self._order[1].copy()

    @property
    def torsion_share(self) -> np.ndarray:
        """Share of each out-of-plane mode's strain energy in torsion; NaN in the plane."""
        share = getattr(self.out_of_plane, "torsion_share")  # noqa: B009  (an OutOfPlaneResult)
        return self._merged(np.full(self.in_plane.n_modes, np.nan), share)

    @property
    def error_estimate(self) -> np.ndarray | None:
        """Each omega's estimated relative error, from its plane's accuracy check."""
        a, b = self.in_plane.error_estimate, self.out_of_plane.error_estimate
        return None if a is None or b is None else self._merged(a, b)

    @property
    def method(self) -> str:
        return self.in_plane.method

    def mode(self, k: int) -> tuple[ModalResult, int]:
        """The result holding mode ``k`` (0-based, of the merged spectrum) and its index there."""
        if isinstance(k, bool) or not isinstance(k, int | np.integer) or not 0 <= k < self.n_modes:
            raise ValueError(f"mode must be an int in [0, {self.n_modes - 1}], got {k!r}")
        which, index = self._order
        return (self.out_of_plane if which[k] else self.in_plane), int(index[k])

    def table(self) -> pd.DataFrame:
        """mode (1-based), omega (rad/s), f (Hz), plane and torsion share."""
        import pandas as pd

        return pd.DataFrame(
            {
                "mode": np.arange(1, self.n_modes + 1),
                "omega_rad_s": self.omega,
                "freq_hz": self.hz,
                "plane": self.plane,
                "torsion_share": self.torsion_share,
            }
        ).set_index("mode")


__all__ = ["PLANES", "PlaneSpectrum"]
