"""The notebooks' ``parameters`` cells checked: one ValueError line naming the parameter."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from flexarm import _validate as check
from flexarm.spec import INPUTS

#: A rule checks one parameter: ``rule(name, value)`` returns the value (as a float, int, ...)
#: or raises ONE ValueError line naming ``name`` and what is allowed (flexarm._validate).
Rule = Callable[[str, Any], Any]


def declared(input_name: str, positive: bool = False, non_negative: bool = False) -> Rule:
    """The rule of the declared input ``input_name`` (:data:`flexarm.spec.INPUTS`: its unit and
    range), for a parameter of any name; ``positive`` / ``non_negative`` narrow its low end to
    0 (excluded / included)."""
    item = INPUTS[input_name]
    if positive or non_negative:
        item = dataclasses.replace(item, low=0.0, low_open=positive)
    return lambda name, value: item.check(value, name)


def _positive_number(unit: str = "") -> Rule:
    return lambda name, value: check.positive(name, value, unit)


def _integer_at_least(low: int) -> Rule:
    def rule(name, value):
        n = check.positive_int(name, value)
        if n < low:
            raise ValueError(f"{name} must be an integer >= {low}, got {check.shown(value)}")
        return n

    return rule


def _damping_ratio(name, value):
    x = check.non_negative(name, value)
    if not x < 1.0:
        raise ValueError(f"{name} must be a damping ratio in [0, 1), got {check.shown(value)}")
    return x


def _sequence_of(rule: Rule, increasing: bool = False) -> Rule:
    """A non-empty list or tuple, each entry checked by ``rule`` as ``name[k]``."""

    def check_all(name, value):
        if isinstance(value, str) or not isinstance(value, Sequence) or not value:
            raise ValueError(f"{name} must be a non-empty list, got {check.shown(value)}")
        items = [rule(f"{name}[{k}]", v) for k, v in enumerate(value)]
        if increasing and any(b <= a for a, b in zip(items, items[1:], strict=False)):
            raise ValueError(f"{name} must be strictly increasing, got {check.shown(value)}")
        return type(value)(items) if isinstance(value, tuple) else items

    return check_all


def _text(name, value):
    if not isinstance(value, str) or not value:
        raise ValueError(f"{name} must be a non-empty string, got {check.shown(value)}")
    return value


#: The rules of the parameter names used by the notebooks (pass ``rules=`` for others): a
#: physical input's rule is its declaration in :data:`flexarm.spec.INPUTS` (:func:`declared`;
#: the notebooks' weight points down, so ``gravity`` >= 0; ``g`` is its former name).
#: ``nodes``, ``n_modes``, ``n_modes_kept``, ``mode`` and ``base`` are checked against the
#: robot by :func:`check_parameters` itself.
PARAMETER_RULES: dict[str, Rule] = {
    **{
        name: check.angle
        for name in ("theta1", "theta2", "theta1_elbow", "theta2_turn", "beta_deg", "angle_deg")
    },
    "E": declared("E"),
    "rho": declared("rho"),
    "S": declared("area"),
    "I": declared("inertia"),
    "arm_length": declared("length"),
    "gravity": declared("gravity", non_negative=True),
    "magnification": _positive_number(),
    "zeta": _damping_ratio,
    "turn_time": declared("move_time"),
    "move_time": declared("move_time"),
    **{name: declared(name) for name in ("tip_mass", "tip_inertia", "hub_inertia")},
    "base_stiffness": declared("base_stiffness"),
    **{
        name: declared("elements_per_arm")
        for name in ("elements_per_arm", "reference_elements", "fine_elements")
    },
    "n_angles": _integer_at_least(2),
    "meshes": _sequence_of(check.positive_int, increasing=True),
    "fit_range": _sequence_of(check.positive_int, increasing=True),
    "slenderness": _sequence_of(_positive_number(), increasing=True),
    "saved_run": _text,
}
#: Names checked against the robot's mesh (they need ``nodes`` and ``base``).
_MESH_NAMES = ("nodes", "base", "n_modes", "n_modes_kept", "mode")
#: Meshes up to this many nodes are built to count their free DOF (bound of ``n_modes``).
_COUNT_DOF_UP_TO = 20001


def check_parameters(
    *, robot: Any = None, rules: Mapping[str, Rule | tuple] | None = None, **values
) -> dict[str, Any]:
    """Check a notebook's ``parameters`` cell: the first bad value raises ONE ValueError line
    that names the parameter and what is allowed; returns the checked values (floats, ints).

    Angles (``theta1``, ``theta2``, ...) go through :func:`flexarm._validate.angle`; ``nodes``
    (an int or a tuple of ints) must fit ``robot`` (default: the paper's two-arm robot, so
    ``nodes = 2 n + 1``); ``n_modes``, ``n_modes_kept`` and ``mode`` are integers from 1 to
    the free DOF of that mesh; ``base`` is one of the model's bases. ``rules`` adds or
    replaces rules: a callable ``rule(name, value)`` or a tuple of the allowed values. A name
    without a rule is a TypeError (a notebook bug, not a bad value).

    >>> check_parameters(theta1=45, nodes=9, n_modes=3)
    {'theta1': 45.0, 'nodes': 9, 'n_modes': 3}
    >>> check_parameters(nodes=20)
    Traceback (most recent call last):
    ...
    ValueError: nodes must be of the form 2*n + 1 with n >= 1 (e.g. 9 or 21) for 2 arm(s), got 20
    >>> check_parameters(mode="fast", rules={"mode": ("quick", "full")})
    Traceback (most recent call last):
    ...
    ValueError: mode must be one of 'quick', 'full', got 'fast'
    """
    from flexarm.mesh import mesh_model
    from flexarm.model import BASES, Manipulator, paper_manipulator

    own = {k: v for k, v in (rules or {}).items()}
    table = {**PARAMETER_RULES, **own}
    unknown = [k for k in values if k not in table and (k not in _MESH_NAMES or k in own)]
    if unknown:
        raise TypeError(
            f"check_parameters has no rule for {', '.join(map(repr, unknown))}: "
            "pass rules={name: rule or (allowed values)}"
        )
    checked: dict[str, Any] = {}
    for name, value in values.items():
        rule = table.get(name)
        if isinstance(rule, tuple):
            checked[name] = check.choice(name, value, rule)
        elif rule is not None:
            checked[name] = rule(name, value)
    fits = set(checked.get("fit_range", ())) <= set(
        checked.get("meshes", checked.get("fit_range", ()))
    )
    if not fits:
        raise ValueError(
            f"fit_range must be meshes of the study {checked['meshes']}, "
            f"got {check.shown(values['fit_range'])}"
        )
    if "base" in values and "base" not in own:
        checked["base"] = check.choice("base", values["base"], BASES)
    robot = paper_manipulator() if robot is None else robot
    if not isinstance(robot, Manipulator):
        raise TypeError(f"robot must be a flexarm Manipulator, got {type(robot).__name__}")
    meshes = []
    if "nodes" in values and "nodes" not in own:
        nodes = values["nodes"]
        many = isinstance(nodes, tuple | list)
        items = list(nodes) if many else [nodes]
        if not items:
            raise ValueError(f"nodes must be an integer or a non-empty tuple, got {nodes!r}")
        for k, n in enumerate(items):
            label = f"nodes[{k}]" if many else "nodes"
            try:
                robot.elements_per_arm(nodes=n)
            except ValueError as error:
                raise ValueError(str(error).replace("nodes", label, 1)) from None
        checked["nodes"] = type(nodes)(int(n) for n in items) if many else int(nodes)
        meshes = items
    for name in ("n_modes", "n_modes_kept", "mode"):
        if name in values and name not in own:
            n = check.positive_int(name, values[name])
            for nodes in meshes:
                if nodes <= _COUNT_DOF_UP_TO:
                    model = _with_base(robot, checked.get("base", robot.base))
                    n_free = mesh_model(model, nodes=nodes).free_dofs.size
                    if n > n_free:
                        raise ValueError(
                            f"{name} must be an integer from 1 to {n_free} (the free DOF of "
                            f"the {nodes}-node mesh), got {check.shown(values[name])}"
                        )
            checked[name] = n
    return {name: checked[name] for name in values}


def _with_base(robot, base: str):
    """``robot`` on another base, for counting free DOF (a spring's stiffness does not matter)."""
    if base == robot.base:
        return robot
    stiffness = 1.0 if base == "spring" else None
    return dataclasses.replace(robot, base=base, base_stiffness=stiffness)


__all__ = [
    "PARAMETER_RULES",
    "Rule",
    "check_parameters",
    "declared",
]
