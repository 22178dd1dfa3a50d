"""Interpolated shapes, end-of-arm kinematics (Eq. 7-8) and the gravity deflection."""

import numpy as np
import pytest

import flexarm as fa
from flexarm.shapes import (
    deformed_shape,
    element_displacements,
    end_of_arm_flexible,
    hermite,
    tip_node,
)
from flexarm.statics import end_of_arm_under_gravity, gravity_deflection

E, RHO, S, I, G = 71e9, 2710.0, 0.0012, 9e-8, 9.81


def test_hermite_functions_interpolate_the_nodal_values():
    H = hermite(np.array([0.0, 1.0]))
    np.testing.assert_allclose(H[:, 0], [1, 0, 0, 0])
    np.testing.assert_allclose(H[:, 1], [0, 0, 1, 0])
    np.testing.assert_allclose(H[0] + H[2], 1.0)


def test_interpolation_reproduces_nodal_displacements_of_a_mode():
    result = fa.modal(fa.paper_manipulator(), nodes=9, n_modes=3)
    q = result.modes[:, 1]
    d = element_displacements(result.mesh, q, points=5)
    nodal = result.nodal(1)[:, :2]
    conn = result.mesh.connectivity
    np.testing.assert_allclose(d[:, 0], nodal[conn[:, 0]], atol=1e-14)
    np.testing.assert_allclose(d[:, -1], nodal[conn[:, 1]], atol=1e-14)


def test_rigid_rotation_is_interpolated_exactly():
    """A small rigid rotation phi about the origin moves each point by phi * (-y, x)."""
    mesh = fa.mesh_model(fa.paper_manipulator(base="free"), nodes=9)
    x, y = mesh.coords.T
    phi = 1e-3
    q = phi * np.column_stack([-y, x, np.ones_like(x)]).ravel()
    shape = deformed_shape(mesh, q, scale=1.0, points=7)
    rest = deformed_shape(mesh, 0 * q, scale=1.0, points=7)
    expected = rest + phi * np.stack([-rest[..., 1], rest[..., 0]], axis=-1)
    np.testing.assert_allclose(shape, expected, atol=1e-15)


def test_cantilever_sag_under_own_weight_is_the_closed_form():
    """Uniform load w = rho S g: tip deflection w L^4 / (8 E I), tip rotation w L^3 / (6 E I)."""
    robot = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0))
    mesh, q = gravity_deflection(robot, nodes=9)
    w, length = RHO * S * G, 2.0
    k = tip_node(mesh)
    assert q[3 * k + 1] == pytest.approx(-w * length**4 / (8 * E * I), rel=1e-12)
    assert q[3 * k + 2] == pytest.approx(-w * length**3 / (6 * E * I), rel=1e-12)


def test_tip_payload_adds_the_point_load_deflection():
    robot = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0), tip_mass=1.5)
    mesh, q = gravity_deflection(robot, nodes=5)
    length = 2.0
    expected = RHO * S * G * length**4 / (8 * E * I) + 1.5 * G * length**3 / (3 * E * I)
    assert -q[3 * tip_node(mesh) + 1] == pytest.approx(expected, rel=1e-12)


def test_end_of_arm_rigid_and_flexible():
    robot = fa.paper_manipulator(joint_angles_deg=(90.0, 0.0))  # pointing straight up
    rigid, flexible = end_of_arm_under_gravity(robot, [90.0], nodes=9)
    np.testing.assert_allclose(rigid[0], [0.0, 2.0], atol=1e-15)
    sag = rigid[0] - flexible[0]
    height = 2.0  # a column shortens by rho g H^2 / (2 E) under its own weight
    assert sag[1] == pytest.approx(RHO * G * height**2 / (2 * E), rel=1e-9)
    assert abs(sag[0]) < 1e-15
    mesh, q = gravity_deflection(robot, nodes=9)
    np.testing.assert_allclose(end_of_arm_flexible(robot, mesh, q), flexible[0])


def test_gravity_deflection_needs_a_clamped_base():
    with pytest.raises(fa.eigen.SingularStiffnessError, match="clamped"):
        gravity_deflection(fa.paper_manipulator(base="pinned"), nodes=9)
