"""flexarm.study.check_parameters: the cell after a notebook's ``parameters`` cell refuses a
bad value with ONE ValueError line naming the parameter and what is allowed (issue 11, item 7),
and every notebook of 01-09 calls it with all of its parameters."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import flexarm as fa
from flexarm import _validate
from flexarm.study import check_parameters

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"

BAD = [
    (dict(nodes=20), r"nodes must be of the form 2\*n \+ 1 .*\(e\.g\. 9 or 21\).*got 20"),
    (dict(nodes=0), "nodes must be an integer >= 1, got 0"),
    (dict(nodes=9.0), "nodes must be an integer >= 1, got 9.0"),
    (dict(nodes=(9, 20)), r"nodes\[1\] must be of the form"),
    (dict(nodes=()), "nodes must be an integer or a non-empty tuple"),
    (dict(theta2="abc"), "theta2 must be a finite angle within .* got 'abc'"),
    (dict(theta1=float("nan")), "theta1 must be a finite angle"),
    (dict(theta1=1e17), "theta1 must be a finite angle within"),
    (dict(theta1=True), "theta1 must be a finite angle"),
    (
        dict(nodes=9, n_modes=25),
        r"n_modes must be an integer from 1 to 24 \(the free DOF of the 9-node",
    ),
    (dict(nodes=9, base="pinned", n_modes=26), "n_modes must be an integer from 1 to 25"),
    (dict(n_modes="3"), "n_modes must be an integer >= 1, got '3'"),
    (dict(n_modes=0), "n_modes must be an integer >= 1"),
    (dict(base="hinged"), "base must be one of 'clamped', 'pinned', 'free'"),
    (dict(E=-71e9), r"E must be a positive finite number \(Pa\)"),
    (dict(rho="2710"), "rho must be a positive finite number"),
    (dict(gravity=-9.81), "gravity must be a non-negative finite number"),
    (dict(zeta=1.0), r"zeta must be a damping ratio in \[0, 1\)"),
    (dict(n_angles=1), "n_angles must be an integer >= 2"),
    (dict(meshes=[4, 16, 8]), "meshes must be strictly increasing"),
    (dict(meshes=[4, -8]), r"meshes\[1\] must be an integer >= 1"),
    (dict(meshes="4, 8"), "meshes must be a non-empty list"),
    (dict(meshes=[4, 8, 16], fit_range=(4, 32)), "fit_range must be meshes of the study"),
    (dict(mode="fast", rules={"mode": ("quick", "full")}), "mode must be one of 'quick', 'full'"),
]


@pytest.mark.parametrize("values, match", BAD, ids=[str(v) for v, _ in BAD])
def test_bad_value_is_one_value_error_line_naming_the_parameter(values, match):
    with pytest.raises(ValueError, match=match) as error:
        check_parameters(**values)
    message = str(error.value)
    assert "\n" not in message and len(message) <= 200
    named = [k for k in values if k != "rules"]
    assert any(message.startswith(k) for k in named), message


def test_nodes_follow_the_robot_arm_count():
    """2 n + 1 nodes for the two-arm robot, 3 n + 1 for a three-arm one."""
    arm = fa.paper_manipulator().arms[0]
    three = fa.Manipulator(arms=(arm, arm, arm), joint_angles_deg=(0, 0, 0))
    assert check_parameters(nodes=10, robot=three) == {"nodes": 10}
    with pytest.raises(ValueError, match=r"3\*n \+ 1 .*\(e\.g\. 13 or 31\)"):
        check_parameters(nodes=9, robot=three)


def test_free_dof_bound_is_the_mesh_free_dof():
    """Clamped: 3 (N - 1) free DOF; pinned: 3 N - 2; free: 3 N (the largest n_modes allowed)."""
    for nodes in (3, 9, 21):
        for base, free in (
            ("clamped", 3 * nodes - 3),
            ("pinned", 3 * nodes - 2),
            ("free", 3 * nodes),
        ):
            assert check_parameters(nodes=nodes, base=base, n_modes=free)["n_modes"] == free
            with pytest.raises(ValueError, match=f"from 1 to {free} "):
                check_parameters(nodes=nodes, base=base, n_modes=free + 1)


def test_good_values_come_back_checked_in_order():
    out = check_parameters(
        theta1=45, theta2=-15, nodes=(9, 21), n_modes=3, base="clamped", gravity=0
    )
    assert out == dict(
        theta1=45.0, theta2=-15.0, nodes=(9, 21), n_modes=3, base="clamped", gravity=0.0
    )
    assert list(out) == ["theta1", "theta2", "nodes", "n_modes", "base", "gravity"]
    assert type(out["theta1"]) is float


def test_a_name_without_a_rule_is_a_notebook_bug():
    with pytest.raises(TypeError, match="no rule for 'colour'"):
        check_parameters(colour="red")
    rule = {"payload": lambda name, v: _validate.non_negative(name, v, "kg")}
    assert check_parameters(payload=0.5, rules=rule) == {"payload": 0.5}
    with pytest.raises(ValueError, match=r"payload must be a non-negative finite number \(kg\)"):
        check_parameters(payload=-1, rules=rule)


def _parameters_and_check(path: Path):
    import nbformat  # here, not at collection: nbformat takes seconds to import

    nb = nbformat.read(path, as_version=4)
    k = next(i for i, c in enumerate(nb.cells) if "parameters" in c.metadata.get("tags", []))
    assigned = {
        n.id
        for n in ast.walk(ast.parse(nb.cells[k].source))
        if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)
    }
    after = nb.cells[k + 1]
    source = after.source if after.cell_type == "code" else ""
    calls = [
        n
        for n in ast.walk(ast.parse(source))
        if isinstance(n, ast.Call)
        and getattr(n.func, "id", getattr(n.func, "attr", "")) == "check_parameters"
    ]
    return assigned, calls


MINE = sorted(p for p in NOTEBOOKS.glob("0[1-9]*_*.ipynb"))


@pytest.mark.parametrize("path", MINE, ids=[p.name for p in MINE])
def test_notebook_checks_every_parameter_right_after_the_parameters_cell(path):
    assigned, calls = _parameters_and_check(path)
    assert len(calls) == 1, f"{path.name}: the cell after 'parameters' must call check_parameters"
    passed = {kw.arg for kw in calls[0].keywords}
    assert assigned <= passed, f"{path.name}: not checked: {sorted(assigned - passed)}"


NUMBERED = sorted(p for p in NOTEBOOKS.glob("[0-9][0-9]*_*.ipynb"))


@pytest.mark.parametrize("path", NUMBERED, ids=[p.name for p in NUMBERED])
def test_papermill_sees_every_parameter_the_notebook_checks(path):
    """Issue 26: a parameters cell that unpacks a tuple (``theta1, theta2 = 45.0, -15.0``) is
    invisible to papermill ("Passed unknown parameter"). Its own inspection (what
    ``papermill --help-notebook`` prints) must list every name that check_parameters accepts,
    and the cell must assign one name per line."""
    import papermill

    seen = set(papermill.inspect_notebook(str(path)))
    assigned, calls = _parameters_and_check(path)
    checked = {
        kw.value.id
        for call in calls
        for kw in call.keywords
        if kw.arg != "rules" and isinstance(kw.value, ast.Name)
    }
    assert checked <= seen, f"{path.name}: papermill does not see {sorted(checked - seen)}"
    assert assigned <= seen, f"{path.name}: papermill does not see {sorted(assigned - seen)}"
