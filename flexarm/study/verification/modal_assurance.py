"""Mode-shape comparison: the modal assurance criterion (MAC) and the nodal difference.

The MAC of two mode vectors ``a``, ``b`` in the mass inner product,
``(a^T M b)^2 / ((a^T M a)(b^T M b))``, is 1 when they are the same shape whatever their
scaling and sign (Allemang and Brown, 1982, with the mass matrix as weight).
"""

from __future__ import annotations

import numpy as np
import pandas as pd


def mac(a: np.ndarray, b: np.ndarray, mass) -> np.ndarray:
    """MAC of the paired columns of ``a`` and ``b`` (n_dof, n_modes), weighted by ``mass``
    (dense or sparse, n_dof x n_dof): one value in [0, 1] per mode.

    >>> M = np.diag([1.0, 2.0])
    >>> mac(np.array([[1.0], [0.0]]), np.array([[-3.0], [0.0]]), M).tolist()
    [1.0]
    """
    return np.array(
        [
            float((x @ mass @ y) ** 2 / ((x @ mass @ x) * (y @ mass @ y)))
            for x, y in zip(np.asarray(a).T, np.asarray(b).T, strict=True)
        ]
    )


def max_nodal_difference(reference: np.ndarray, other: np.ndarray) -> np.ndarray:
    """Largest nodal difference of the paired columns, relative to each reference column's
    largest entry: ``max |ref - s other| / max |ref|`` per mode (same scaling), with ``s`` the
    sign that aligns the two (a mode is defined up to its sign, and where two entries of a
    mode tie in magnitude, as u and v of a straight arm at 45 deg, the largest-entry sign
    convention is decided by round-off).

    >>> max_nodal_difference(np.array([[1.0], [-2.0]]), np.array([[-1.0], [2.1]])).round(3)
    array([0.05])
    """
    sign = np.where(np.einsum("ij,ij->j", reference, other) < 0, -1.0, 1.0)
    return np.abs(reference - sign * other).max(axis=0) / np.abs(reference).max(axis=0)


def shape_table(mac_values: np.ndarray, difference: np.ndarray) -> pd.DataFrame:
    """``1 - MAC`` and the largest nodal difference of each mode, as rounded text by mode."""
    return pd.DataFrame(
        {
            "1 - MAC": [f"{1 - m:.1e}" if 1 - m > 1e-10 else "< 1e-10" for m in mac_values],
            "max nodal difference": [f"{d:.1e}" for d in difference],
        },
        index=pd.RangeIndex(1, len(difference) + 1, name="mode"),
    )


__all__ = [
    "mac",
    "max_nodal_difference",
    "shape_table",
]
