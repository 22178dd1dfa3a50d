"""The declared input spec (flexarm.spec): every input has a unit, a range holding its default,
and an out-of-range value is refused in one line naming the input, the value and the range."""

from __future__ import annotations

import math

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
