"""The validation layer: every check of user input, for the API, the CLI and config files.

Every message is one line that names the parameter, the value received (shortened, see
:func:`shown`) and what is allowed, for example
``ValueError: Arm.E must be a positive finite number (Pa), got -71000000000.0``.
Numbers are real numbers (not bools, not strings) whose float is finite: an integer too large
for a float (``10**400``) is refused like infinity, never raised as an OverflowError.
"""

from __future__ import annotations

import math
from numbers import Integral, Real

#: Longest echo of a rejected value in a message (characters).
SHOWN_CHARS = 60
#: Joint angles beyond this many degrees (ten turns) are refused: past ~1e16 deg a float no
#: longer resolves a degree, and no robot needs more than a few turns to state a pose.
MAX_ANGLE_DEG = 3600.0


def shown(value) -> str:
    """``repr(value)`` cut to :data:`SHOWN_CHARS` characters (long lists, huge integers).

    >>> shown(10**400)
    '1000000000000000000000000000000000000000000000000000000... (401 characters)'
    """
    try:
        text = repr(value)
    except ValueError:  # an int too long for repr (sys.int_info.str_digits_check_threshold)
        text = f"<int of about {int(value.bit_length() * 0.30103) + 1} digits>"
    if len(text) <= SHOWN_CHARS:
        return text
    return f"{text[: SHOWN_CHARS - 5]}... ({len(text)} characters)"


def is_real(value) -> bool:
    """Whether ``value`` is a real number in this module's sense: a Python or numpy int or
    float, never a bool (its float may still overflow: see :func:`as_float`)."""
    return isinstance(value, Real) and not isinstance(value, bool)


def as_float(value) -> float | None:
    """``float(value)`` for a real number (not a bool) whose float is finite, else None."""
    if not is_real(value):
        return None
    try:
        x = float(value)
    except (OverflowError, ValueError, TypeError):
        return None
    return x if math.isfinite(x) else None


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float if it is a positive finite real number, else raise."""
    x = as_float(value)
    if x is None or not x > 0:
        raise ValueError(
            f"{name} must be a positive finite number{_unit(unit)}, got {shown(value)}"
        )
    return x


def non_negative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float if it is a finite real number >= 0, else raise."""
    x = as_float(value)
    if x is None or not x >= 0:
        raise ValueError(
            f"{name} must be a non-negative finite number{_unit(unit)}, got {shown(value)}"
        )
    return x


def finite(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float if it is a finite real number, else raise."""
    x = as_float(value)
    if x is None:
        raise ValueError(f"{name} must be a finite number{_unit(unit)}, got {shown(value)}")
    return x


def angle(name: str, value) -> float:
    """Return an angle in degrees, finite and within +-:data:`MAX_ANGLE_DEG`, else raise."""
    x = as_float(value)
    if x is None or abs(x) > MAX_ANGLE_DEG:
        raise ValueError(
            f"{name} must be a finite angle within +-{MAX_ANGLE_DEG:g} deg, got {shown(value)}"
        )
    return x


def positive_int(name: str, value) -> int:
    """Return ``value`` if it is an integer >= 1, else raise."""
    if isinstance(value, bool) or not isinstance(value, Integral) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {shown(value)}")
    return int(value)


def n_modes(value, n_free: int) -> int:
    """Return ``value`` if it is an integer from 1 to ``n_free`` (the free DOF of the mesh)."""
    value = positive_int("n_modes", value)
    if value > n_free:
        raise ValueError(
            f"n_modes must be at most the number of free DOF ({n_free}) of this mesh, "
            f"got {shown(value)}"
        )
    return value


def choice(name: str, value, allowed) -> str:
    """Return ``value`` if it is one of ``allowed``, else raise naming the allowed values."""
    if not any(value is a or (type(value) is type(a) and value == a) for a in allowed):
        options = ", ".join(repr(a) for a in allowed)
        raise ValueError(f"{name} must be one of {options}, got {shown(value)}")
    return value


def _unit(unit):
    return f" ({unit})" if unit else ""
