"""Small validators used at the package boundary (constructors, CLI, config files).

Every message names the parameter, the value received and what is allowed, for example
``ValueError: Arm.E must be a positive finite number (Pa), got -71000000000.0``.
"""

from __future__ import annotations

import math
from numbers import Integral, Real


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float if it is a positive finite real number, else raise."""
    return _real(name, value, unit, allow_zero=False)


def non_negative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float if it is a finite real number >= 0, else raise."""
    return _real(name, value, unit, allow_zero=True)


def finite(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float if it is a finite real number, else raise."""
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number{_unit(unit)}, got {value!r}")
    return float(value)


def positive_int(name: str, value) -> int:
    """Return ``value`` if it is an integer >= 1, else raise."""
    if isinstance(value, bool) or not isinstance(value, Integral) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def n_modes(value, n_free: int) -> int:
    """Return ``value`` if it is an integer from 1 to ``n_free`` (the free DOF of the mesh)."""
    value = positive_int("n_modes", value)
    if value > n_free:
        raise ValueError(
            f"n_modes must be at most the number of free DOF ({n_free}) of this mesh, got {value}"
        )
    return value


def choice(name: str, value, allowed) -> str:
    """Return ``value`` if it is one of ``allowed``, else raise naming the allowed values."""
    if value not in allowed:
        options = ", ".join(repr(a) for a in allowed)
        raise ValueError(f"{name} must be one of {options}, got {value!r}")
    return value


def _real(name, value, unit, allow_zero):
    kind = "a non-negative" if allow_zero else "a positive"
    ok = (
        not isinstance(value, bool)
        and isinstance(value, Real)
        and math.isfinite(value)
        and (value >= 0 if allow_zero else value > 0)
    )
    if not ok:
        raise ValueError(f"{name} must be {kind} finite number{_unit(unit)}, got {value!r}")
    return float(value)


def _unit(unit):
    return f" ({unit})" if unit else ""
