"""Model construction: Table I, kinematics (Eq. 7, 10), mesh sizes and input validation."""

import math

import numpy as np
import pytest

import flexarm as fa

GOOD = dict(length=1.0, E=71e9, rho=2710.0, area=0.0012, inertia=9e-8)


def test_paper_manipulator_is_table_1():
    robot = fa.paper_manipulator()
    arm = robot.arms[0]
    assert (arm.E, arm.rho, arm.area, arm.length, arm.inertia) == (71e9, 2710, 0.0012, 1, 9e-8)
    assert robot.joint_angles_deg == (45.0, -15.0)
    assert robot.n_arms == 2 and robot.base == "clamped"


def test_beta_is_the_cumulative_joint_angle_eq_10():
    robot = fa.Manipulator([fa.Arm(**GOOD)] * 3, [30, 20, -90])
    np.testing.assert_allclose(np.degrees(robot.beta), [30, 50, -40])


def test_joints_follow_rigid_forward_kinematics_eq_7():
    robot = fa.paper_manipulator()
    b1, b2 = math.radians(45), math.radians(30)
    tip = [math.cos(b1) + math.cos(b2), math.sin(b1) + math.sin(b2)]
    np.testing.assert_allclose(robot.joints[-1], tip, rtol=1e-15)


@pytest.mark.parametrize(("nodes", "n"), [(9, 4), (21, 10), (3, 1)])
def test_nodes_map_to_elements_per_arm(nodes, n):
    assert fa.paper_manipulator().elements_per_arm(nodes=nodes) == n
    assert fa.mesh_model(fa.paper_manipulator(), nodes=nodes).n_nodes == nodes


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("E", -71e9),
        ("E", 0.0),
        ("rho", math.nan),
        ("area", math.inf),
        ("inertia", "9e-8"),
        ("length", 0.0),
        ("length", True),
    ],
)
def test_bad_arm_property_names_the_parameter(field, value):
    with pytest.raises(ValueError, match=rf"Arm\.{field} must be a positive finite number"):
        fa.Arm(**{**GOOD, field: value})


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(joint_angles_deg=[45]), "one angle per arm"),
        (dict(joint_angles_deg=[45, 1, 2]), "one angle per arm"),
        (dict(joint_angles_deg=[45, math.nan]), r"joint_angles_deg\[1\] must be a finite"),
        (dict(base="hinged"), "Manipulator.base must be one of"),
        (dict(tip_mass=-1.0), "tip_mass must be a non-negative"),
        (dict(hub_inertia=math.inf), "hub_inertia must be a non-negative"),
    ],
)
def test_bad_manipulator_input_is_a_clear_error(kwargs, message):
    with pytest.raises(ValueError, match=message):
        fa.paper_manipulator(**kwargs)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(nodes=20), r"nodes must be of the form 2\*n \+ 1"),
        (dict(nodes=1), r"nodes must be of the form"),
        (dict(elements_per_arm=0), "elements_per_arm must be an integer >= 1"),
        (dict(elements_per_arm=2.5), "elements_per_arm must be an integer"),
        (dict(nodes=9, elements_per_arm=4), "either nodes or elements_per_arm"),
    ],
)
def test_bad_mesh_size_is_a_clear_error(kwargs, message):
    with pytest.raises(ValueError, match=message):
        fa.modal(fa.paper_manipulator(), **kwargs)


def test_frame_validates_its_input():
    f = fa.Frame()
    a = f.add_node(0, 0)
    with pytest.raises(ValueError, match="node index in"):
        f.add_member(a, 5, E=1.0, rho=1.0, area=1.0, inertia=1.0)
    b = f.add_node(0, 0)
    with pytest.raises(ValueError, match="coincide"):
        f.add_member(a, b, E=1.0, rho=1.0, area=1.0, inertia=1.0)
    with pytest.raises(ValueError, match="mass must be a non-negative"):
        f.add_mass(a, -2.0)
    with pytest.raises(ValueError, match="at least one"):
        fa.modal(f)
    with pytest.raises(ValueError, match="apply to a Manipulator"):
        fa.modal(f, nodes=9)
    with pytest.raises(TypeError, match="Manipulator or Frame"):
        fa.modal("robot")
