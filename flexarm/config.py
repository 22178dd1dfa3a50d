"""Reading a robot description from JSON (the CLI's ``--config robot.json``).

::

    {"arms": [{"length": 1.0, "E": 71e9, "rho": 2710, "area": 0.0012, "inertia": 9e-8}, ...],
     "joint_angles_deg": [45, -15], "base": "clamped", "tip_mass": 0.0, "tip_inertia": 0.0,
     "hub_inertia": 0.0, "elements_per_arm": 10}

Optional: ``"joint_masses": [[m, J], ...]`` (kg, kg m^2, ``n_arms - 1`` pairs),
``"tip_load": [fx, fy, moment]`` (N, N, N m), ``"base": "spring"`` with ``"base_stiffness"``
(N m/rad). A file is refused in one line if it is not a regular file, larger than
:data:`MAX_CONFIG_BYTES`, not UTF-8 or JSON, nested deeper than :data:`MAX_DEPTH`, repeats a
field, or has a missing or invalid one.
"""

from __future__ import annotations

import dataclasses
import json
import os
import stat
from typing import Any

from . import _validate as check
from .model import Arm, Manipulator


def _required(field: dataclasses.Field) -> bool:
    return field.default is dataclasses.MISSING and field.default_factory is dataclasses.MISSING


#: The fields of an arm object: :class:`~flexarm.structure.Arm`'s, required (no default) or
#: optional; the fields of the top level after ``arms`` and ``joint_angles_deg``: the optional
#: ones of :class:`~flexarm.model.Manipulator`, and the mesh. Every number among them is an
#: input of :data:`flexarm.spec.INPUTS` (tests/test_spec.py checks it).
ARM_FIELDS = tuple(f.name for f in dataclasses.fields(Arm) if _required(f))
ARM_OPTIONAL = tuple(f.name for f in dataclasses.fields(Arm) if not _required(f))
ROBOT_REQUIRED = tuple(f.name for f in dataclasses.fields(Manipulator) if _required(f))
ROBOT_OPTIONAL = (
    *(f.name for f in dataclasses.fields(Manipulator) if not _required(f)),
    "elements_per_arm",
)
#: Largest robot file read (bytes): a robot description is a few hundred bytes.
MAX_CONFIG_BYTES = 1 << 20
#: Deepest nesting of JSON objects and lists accepted (a robot file nests 3 deep).
MAX_DEPTH = 32
#: Longest path echoed in full in a message (characters).
SHOWN_PATH_CHARS = 200
#: Unknown fields listed by name in a message, at most.
SHOWN_FIELDS = 5

_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


class ConfigError(ValueError):
    """A robot file that is missing, unreadable, not JSON, or has a missing or invalid field."""


def load_config(path: str | os.PathLike) -> tuple[Manipulator, int | None]:
    """Read ``path`` and return the Manipulator it describes and its ``elements_per_arm``.

    >>> load_config("")
    Traceback (most recent call last):
    ...
    flexarm.config.ConfigError: config path is empty: give the path of a robot JSON file
    """
    name = shown_path(path)
    data = parse_config(_read_config_text(path), name)
    try:
        return manipulator_from_dict(data)
    except ValueError as exc:
        raise ConfigError(f"{name}: {exc}") from None


def _read_config_text(path: str | os.PathLike) -> str:
    """The text of the robot file ``path``, refused before reading if it is not a regular file
    of at most :data:`MAX_CONFIG_BYTES` (a FIFO would block, ``/dev/zero`` never ends)."""
    try:
        fspath = os.fspath(path)
    except TypeError:
        raise ConfigError(
            f"config path must be a str or a path, got {check.shown(path)}"
        ) from None
    if isinstance(fspath, bytes):
        fspath = os.fsdecode(fspath)
    if fspath == "":
        raise ConfigError("config path is empty: give the path of a robot JSON file")
    name = shown_path(fspath)
    try:
        _check_regular(os.stat(fspath), name)
        # O_NONBLOCK: a FIFO swapped in after the stat must not block the open
        fd = os.open(fspath, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as fh:
            _check_regular(os.fstat(fh.fileno()), name)
            raw = fh.read(MAX_CONFIG_BYTES + 1)
    except ConfigError:
        raise
    except FileNotFoundError:
        raise ConfigError(f"{name}: no such file") from None
    except (OSError, ValueError) as exc:  # ValueError: a NUL byte in the path
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise ConfigError(f"{name}: cannot read ({reason})") from None
    if len(raw) > MAX_CONFIG_BYTES:
        raise ConfigError(f"{name}: larger than {MAX_CONFIG_BYTES} bytes; a robot file is small")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"{name}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start})"
        ) from None


def parse_config(text: str, name: str = "config") -> Any:
    """Parse robot JSON ``text`` (from the file ``name``): strict JSON, at most
    :data:`MAX_DEPTH` levels deep, no repeated field."""
    try:
        data = json.loads(text, parse_constant=_no_constant, object_pairs_hook=_no_repeats)
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{name}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    except RecursionError:
        raise ConfigError(f"{name}: JSON nested too deep (at most {MAX_DEPTH} levels)") from None
    except ValueError as exc:  # a repeated field, NaN, or an integer of > 4300 digits
        raise ConfigError(f"{name}: not valid JSON ({_first_line(exc)})") from None
    depth = nesting_depth(data)
    if depth > MAX_DEPTH:
        raise ConfigError(f"{name}: JSON nested too deep (at most {MAX_DEPTH} levels)")
    return data


def nesting_depth(data: Any, limit: int = MAX_DEPTH) -> int:
    """Levels of nested JSON objects and lists in ``data`` (0 for a number), counted without
    recursion and up to ``limit + 1``.

    >>> nesting_depth({"arms": [{"E": 1}]}), nesting_depth(3.0)
    (3, 0)
    """
    depth, level = 0, [data]
    while depth <= limit:
        containers = [x for x in level if isinstance(x, dict | list)]
        if not containers:
            return depth
        depth += 1
        level = [v for c in containers for v in (c.values() if isinstance(c, dict) else c)]
    return depth


def manipulator_from_dict(data: Any) -> tuple[Manipulator, int | None]:
    """Build a Manipulator from a parsed robot description (see the module docstring)."""
    if not isinstance(data, dict):
        raise ValueError("the top level must be a JSON object with 'arms' and 'joint_angles_deg'")
    _no_unknown(data, (*ROBOT_REQUIRED, *ROBOT_OPTIONAL), "top level")
    for key in ROBOT_REQUIRED:
        if key not in data:
            raise ValueError(f"missing field '{key}'")
    if not isinstance(data["arms"], list) or not data["arms"]:
        raise ValueError(
            "field 'arms' must be a non-empty list of arm objects, "
            f"got {check.shown(data['arms'])}"
        )
    arms = tuple(_arm(k, a) for k, a in enumerate(data["arms"]))
    angles = data["joint_angles_deg"]
    if not isinstance(angles, list):
        raise ValueError(
            f"field 'joint_angles_deg' must be a list of numbers, got {check.shown(angles)}"
        )
    if len(angles) != len(arms):
        raise ValueError(
            f"field 'joint_angles_deg' must have one angle per arm ({len(arms)}), "
            f"got a list of {len(angles)}"
        )
    options = {k: data[k] for k in ROBOT_OPTIONAL if k in data and k != "elements_per_arm"}
    robot = Manipulator(arms, tuple(angles), **options)
    n = data.get("elements_per_arm")
    return robot, (robot.elements_per_arm(n) if n is not None else None)


def shown_path(path) -> str:
    """``path`` as a message shows it: in full up to :data:`SHOWN_PATH_CHARS` printable
    characters, else shortened by :func:`flexarm._validate.shown`."""
    try:
        text = os.fsdecode(os.fspath(path))
    except TypeError:
        return check.shown(path)
    if len(text) <= SHOWN_PATH_CHARS and text.isprintable():
        return text
    return check.shown(text)


def _check_regular(st: os.stat_result, name: str) -> None:
    if stat.S_ISREG(st.st_mode):
        if st.st_size > MAX_CONFIG_BYTES:
            raise ConfigError(
                f"{name}: {st.st_size} bytes, larger than {MAX_CONFIG_BYTES}; "
                "a robot file is small"
            )
        return
    kind = next((k for test, k in _KINDS if test(st.st_mode)), "not a file")
    raise ConfigError(f"{name}: not a regular file ({kind}); give a robot JSON file")


def _no_constant(name: str):
    raise ValueError(f"{name} is not a JSON number")


def _no_repeats(pairs: list[tuple[str, Any]]) -> dict:
    out = dict(pairs)
    if len(out) != len(pairs):
        seen: set[str] = set()
        for key, _ in pairs:
            if key in seen:
                raise ValueError(f"field {check.shown(key)} given twice")
            seen.add(key)
    return out


def _first_line(exc: Exception, chars: int = 120) -> str:
    lines = str(exc).splitlines()
    text = lines[0] if lines else type(exc).__name__
    return text if len(text) <= chars else f"{text[: chars - 3]}..."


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
        names = ", ".join(check.shown(u) for u in unknown[:SHOWN_FIELDS])
        more = f" and {len(unknown) - SHOWN_FIELDS} more" if len(unknown) > SHOWN_FIELDS else ""
        raise ValueError(
            f"unknown field(s) {names}{more} in {where}; allowed: {', '.join(allowed)}"
        )


__all__ = [
    "ARM_FIELDS",
    "ARM_OPTIONAL",
    "ConfigError",
    "MAX_CONFIG_BYTES",
    "MAX_DEPTH",
    "ROBOT_OPTIONAL",
    "ROBOT_REQUIRED",
    "SHOWN_FIELDS",
    "SHOWN_PATH_CHARS",
    "load_config",
    "manipulator_from_dict",
    "nesting_depth",
    "parse_config",
    "shown_path",
]
