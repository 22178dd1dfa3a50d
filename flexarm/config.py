"""Reading a robot description from JSON (the CLI's ``--config robot.json``).

::

    {"arms": [{"length": 1.0, "E": 71e9, "rho": 2710, "area": 0.0012, "inertia": 9e-8}, ...],
     "joint_angles_deg": [45, -15], "base": "clamped", "tip_mass": 0.0, "tip_inertia": 0.0,
     "hub_inertia": 0.0, "elements_per_arm": 10}
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from .model import Arm, Manipulator

ARM_FIELDS = ("length", "E", "rho", "area", "inertia")
ARM_OPTIONAL = ("poisson", "shear_coefficient")
ROBOT_OPTIONAL = ("base", "tip_mass", "tip_inertia", "hub_inertia", "elements_per_arm")


class ConfigError(ValueError):
    """A robot file that is missing, not JSON, or has a missing or invalid field."""


def load_config(path: str | os.PathLike) -> tuple[Manipulator, int | None]:
    """Read ``path`` and return the Manipulator it describes and its ``elements_per_arm``."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot read ({exc})") from None
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    try:
        return manipulator_from_dict(data)
    except ValueError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def manipulator_from_dict(data: Any) -> tuple[Manipulator, int | None]:
    """Build a Manipulator from a parsed robot description (see the module docstring)."""
    if not isinstance(data, dict):
        raise ValueError("the top level must be a JSON object with 'arms' and 'joint_angles_deg'")
    _no_unknown(data, ("arms", "joint_angles_deg", *ROBOT_OPTIONAL), "top level")
    for key in ("arms", "joint_angles_deg"):
        if key not in data:
            raise ValueError(f"missing field '{key}'")
    if not isinstance(data["arms"], list) or not data["arms"]:
        raise ValueError("field 'arms' must be a non-empty list of arm objects")
    arms = tuple(_arm(k, a) for k, a in enumerate(data["arms"]))
    angles = data["joint_angles_deg"]
    if not isinstance(angles, list):
        raise ValueError(f"field 'joint_angles_deg' must be a list of numbers, got {angles!r}")
    options = {k: data[k] for k in ROBOT_OPTIONAL if k in data and k != "elements_per_arm"}
    robot = Manipulator(arms, tuple(angles), **options)
    n = data.get("elements_per_arm")
    return robot, (robot.elements_per_arm(n) if n is not None else None)


def _arm(k, spec) -> Arm:
    where = f"arms[{k}]"
    if not isinstance(spec, dict):
        raise ValueError(f"field '{where}' must be an object with {', '.join(ARM_FIELDS)}")
    _no_unknown(spec, ARM_FIELDS + ARM_OPTIONAL, where)
    missing = [f for f in ARM_FIELDS if f not in spec]
    if missing:
        raise ValueError(f"field '{where}' is missing {', '.join(repr(m) for m in missing)}")
    try:
        return Arm(**spec)
    except ValueError as exc:
        raise ValueError(f"field '{where}': {exc}") from None


def _no_unknown(obj, allowed, where):
    unknown = sorted(set(obj) - set(allowed))
    if unknown:
        raise ValueError(
            f"unknown field(s) {', '.join(repr(u) for u in unknown)} in {where}; "
            f"allowed: {', '.join(allowed)}"
        )
