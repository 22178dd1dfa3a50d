"""``numpy.linalg.solve`` of one small system per step of a time loop, without its per-call
checks: the same LAPACK gesv gufunc that ``numpy.linalg.solve`` calls (so the same numbers,
bit for bit), its floating-point error state entered once for the whole loop instead of once
per step (which cost half of a 20 x 20 solve)."""

from __future__ import annotations

import numpy as np

try:  # the gufuncs behind numpy.linalg.solve (private: numpy 1.26 to 2.x have it)
    from numpy.linalg import _umath_linalg
except ImportError:  # pragma: no cover - another numpy: numpy.linalg.solve itself
    _umath_linalg = None  # type: ignore[assignment]


def _singular(err: str, flag: int) -> None:
    raise np.linalg.LinAlgError(
        "Singular matrix (or an invalid value) in a step's linear system: the step cannot be "
        "solved"
    )


def solving():
    """The error state of ``numpy.linalg.solve`` for a loop of :func:`solve_vector` calls: a
    singular system (an invalid value, ``nan``) raises ``LinAlgError``; overflow, underflow
    and division flags of LAPACK's pivoting are ignored."""
    return np.errstate(
        call=_singular, invalid="call", over="ignore", divide="ignore", under="ignore"
    )


def solve_vector(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``numpy.linalg.solve(a, b)`` for a float64 square ``a`` and vector ``b``, inside
    :func:`solving`.

    >>> a, b = np.array([[2.0, 1.0], [1.0, 3.0]]), np.array([1.0, 2.0])
    >>> with solving():
    ...     bool(np.array_equal(solve_vector(a, b), np.linalg.solve(a, b)))
    True
    """
    if _umath_linalg is None:  # pragma: no cover
        return np.linalg.solve(a, b)
    return _umath_linalg.solve1(a, b, signature="dd->d")


__all__ = ["solve_vector", "solving"]
