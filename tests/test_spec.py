"""The declared input spec (flexarm.spec): every input has a unit, a range holding its default,
and an out-of-range value is refused in one line naming the input, the value and the range."""

from __future__ import annotations

import math
import re
from dataclasses import MISSING, fields

import pytest

from flexarm import spec


@pytest.mark.parametrize("name", sorted(spec.INPUTS))
def test_each_input_has_a_unit_doc_and_a_range_holding_its_default(name):
    item = spec.INPUTS[name]
    assert item.name == name and item.doc
    assert item.low < item.high
    if item.default is not None:
        assert item.contains(item.default), (name, item.default, item.allowed())
        assert spec.check(name, item.default) == item.default


@pytest.mark.parametrize("name", sorted(spec.INPUTS))
def test_a_value_beyond_the_range_is_refused_in_one_line_naming_it(name):
    item = spec.INPUTS[name]
    outside = item.high * 10 if math.isfinite(item.high) else -abs(item.low) - 1
    if item.integer:
        outside = int(item.high) + 1 if math.isfinite(item.high) else 0
    with pytest.raises(ValueError) as info:
        spec.check(name, outside, label=f"--{name}")
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"--{name} must be ")
    assert "got" in message


def test_the_run_budget_refuses_what_exceeds_it_and_names_what_fits():
    steps = spec.MAX_RUN_SECONDS / spec.step_seconds(60, coupled=True)
    spec.guard_run(0.9 * steps, 60, True, span=1.0)  # inside the budget: no error
    with pytest.raises(ValueError, match=r"budget of 60 s \(at most \d+ steps of 60 modes\)"):
        spec.guard_run(1.1 * steps, 60, True, span=1.0)


def test_the_design_frequency_span_is_about_omega1():
    spec.check_design_omega(40.0, 38.96)
    with pytest.raises(ValueError, match=r"within \[1\.299, 1169\] rad/s"):
        spec.check_design_omega(1e-2, 38.96)


# --- one declaration feeds the CLI, robot.json and the notebooks' rules ----------------------

#: Non-numeric robot.json fields (a choice, the arms, the angles, pairs of masses).
NON_NUMERIC_FIELDS = {"arms", "joint_angles_deg", "base", "joint_masses"}


def _numeric_options():
    """{(subcommand, dest): action} of every option of type int or float."""
    from flexarm.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.choices and isinstance(a.choices, dict))
    return {
        (name, action.dest): action
        for name, command in sub.choices.items()
        for action in command._actions
        if action.type in (int, float)
    }


def _input_of(dest: str) -> str:
    from flexarm.cli.options import OPTION_INPUTS

    return OPTION_INPUTS.get(dest, dest)


def test_every_numeric_cli_option_is_a_declared_input_whose_help_shows_its_range():
    options = _numeric_options()
    assert options
    for (command, dest), action in options.items():
        name = _input_of(dest)
        for part in spec.VECTOR_INPUTS.get(name, (name,)):  # a vector: each component
            assert part in spec.INPUTS, f"{command} --{dest} is not declared in spec.INPUTS"
            item = spec.INPUTS[part]
            assert item.bounds() in action.help and (item.unit or "") in action.help, action.help
            assert (action.type is int) == item.integer, (command, dest)
    from flexarm.cli.options import OPTION_INPUTS

    assert {d for _, d in options} >= set(OPTION_INPUTS), "a stale name in OPTION_INPUTS"


def _robot_fields():
    from flexarm import config

    return (
        *config.ARM_FIELDS,
        *config.ARM_OPTIONAL,
        *config.ROBOT_REQUIRED,
        *config.ROBOT_OPTIONAL,
    )


def test_the_robot_file_fields_are_the_dataclass_fields_and_each_number_is_declared():
    from flexarm import config
    from flexarm.model import Arm, Manipulator

    assert set(config.ARM_FIELDS + config.ARM_OPTIONAL) == {f.name for f in fields(Arm)}
    assert set(config.ROBOT_REQUIRED + config.ROBOT_OPTIONAL) == {
        f.name for f in fields(Manipulator)
    } | {"elements_per_arm"}
    numeric = set(_robot_fields()) - NON_NUMERIC_FIELDS
    assert numeric - set(spec.INPUTS) - set(spec.VECTOR_INPUTS) == set()
    defaults = {f.name: f.default for f in (*fields(Arm), *fields(Manipulator))}
    for name in numeric & set(defaults):
        if defaults[name] is not MISSING:
            parts = spec.VECTOR_INPUTS.get(name)
            want = tuple(spec.INPUTS[p].default for p in parts) if parts else None
            assert defaults[name] == (want if parts else spec.INPUTS[name].default), name


def test_every_declared_input_is_a_cli_option_or_a_robot_file_field():
    options = {_input_of(d) for _, d in _numeric_options()}
    given = options | set(_robot_fields())
    given |= {p for name in given for p in spec.VECTOR_INPUTS.get(name, ())}
    assert set(spec.INPUTS) - given == set()


def _robot_json(name, value):
    arm = {"length": 1.0, "E": 71e9, "rho": 2710.0, "area": 0.0012, "inertia": 9e-8}
    data = {"arms": [dict(arm), dict(arm)], "joint_angles_deg": [45, -15]}
    if name in arm or name in ("poisson", "shear_coefficient", "inertia_out", "torsion_constant"):
        data["arms"][0][name] = value
    else:
        data[name] = value
        if name == "base_stiffness":
            data["base"] = "spring"
    return data


@pytest.mark.parametrize(
    "name", sorted(set(spec.INPUTS) & (set(_robot_fields()) - NON_NUMERIC_FIELDS))
)
def test_a_robot_file_accepts_and_refuses_at_the_declared_ends(name):
    from flexarm.config import manipulator_from_dict

    item = spec.INPUTS[name]
    step = 1 if item.integer else max(abs(item.low), 1.0) * 1e-6
    inside = [item.low + step if item.low_open else item.low]
    outside = [item.low if item.low_open else item.low - step]
    if math.isfinite(item.high):
        inside.append(item.high - step if item.high_open else item.high)
        outside.append(item.high if item.high_open else item.high + step)
    for value in inside:
        if item.integer and value > 1000:
            continue  # a mesh this fine is refused by the memory guard, not by the spec
        manipulator_from_dict(_robot_json(name, value))
    for value in outside:
        with pytest.raises(ValueError, match=name):
            manipulator_from_dict(_robot_json(name, value))


def test_the_notebook_rules_of_physical_parameters_are_the_declared_ranges():
    from flexarm.study.parameters import check_parameters

    for parameter, name in (("S", "area"), ("arm_length", "length"), ("turn_time", "move_time")):
        item = spec.INPUTS[name]
        with pytest.raises(ValueError, match=f"^{parameter} must be {re.escape(item.rule())}"):
            check_parameters(**{parameter: item.low})
    with pytest.raises(ValueError, match=r"at most 1e\+06"):
        check_parameters(move_time=2 * spec.MAX_MOVE_TIME)


def test_gravity_has_one_name():
    """``gravity`` everywhere: the former keyword ``g`` is refused (no silent alias is left,
    the notebooks pass ``gravity=``), and the notebooks' rules know ``gravity`` only."""
    import flexarm as fa
    from flexarm.motion import RotatingArm
    from flexarm.statics import end_of_arm_under_gravity
    from flexarm.study import check_parameters

    robot = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0))
    assert RotatingArm(robot, nodes=5, n_modes=2, gravity=3.0).gravity == 3.0
    assert not hasattr(RotatingArm(robot, nodes=5, n_modes=2), "g")
    with pytest.raises(TypeError, match="'g'"):
        RotatingArm(robot, nodes=5, g=3.0)
    with pytest.raises(TypeError, match="'g'"):
        end_of_arm_under_gravity(robot, [30.0], nodes=5, g=3.0)
    with pytest.raises(TypeError, match="no rule for 'g'"):
        check_parameters(g=9.81)
    assert check_parameters(gravity=9.81) == {"gravity": 9.81}
