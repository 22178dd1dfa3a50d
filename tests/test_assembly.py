"""Assembly (Eq. 4): Boolean and sparse agree; symmetry, definiteness, mass and rigid motion."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flexarm as fa
from flexarm.assembly import apply_boundary_conditions, global_matrices, rigid_translation

angles = st.lists(st.floats(-180, 180), min_size=1, max_size=4)


def _robot(theta, **kw):
    arms = [fa.Arm(0.5 + 0.3 * k, 71e9 * (1 + k), 2710.0, 0.0012, 9e-8) for k in range(len(theta))]
    return fa.Manipulator(arms, theta, **kw)


@settings(max_examples=20, deadline=None)
@given(angles, st.integers(1, 6))
def test_boolean_and_sparse_assembly_agree(theta, n):
    mesh = fa.mesh_model(_robot(theta, tip_mass=0.7, tip_inertia=0.01), elements_per_arm=n)
    K1, M1 = global_matrices(mesh)
    K2, M2 = global_matrices(mesh, boolean=True)
    assert abs(K1 - K2).max() <= 1e-12 * abs(K1).max()
    assert abs(M1 - M2).max() <= 1e-12 * abs(M1).max()


@settings(max_examples=20, deadline=None)
@given(angles, st.floats(0.0, 5.0))
def test_total_translational_mass_is_rho_s_l_plus_payload(theta, payload):
    robot = _robot(theta, tip_mass=payload)
    mesh = fa.mesh_model(robot, elements_per_arm=3)
    _, M = global_matrices(mesh)
    for direction in ((1, 0), (0, 1), (0.6, 0.8)):
        r = rigid_translation(mesh, direction)
        assert r @ M @ r == pytest.approx(robot.total_mass, rel=1e-12)


@settings(max_examples=20, deadline=None)
@given(angles)
def test_unsupported_stiffness_has_exactly_the_three_rigid_motions(theta):
    mesh = fa.mesh_model(_robot(theta, base="free"), elements_per_arm=2)
    K, M = global_matrices(mesh)
    K = K.toarray()
    x, y = mesh.coords.T
    spin = np.column_stack([-y, x, np.ones_like(x)]).ravel()  # small rotation about the origin
    for r in (rigid_translation(mesh, (1, 0)), rigid_translation(mesh, (0, 1)), spin):
        assert np.abs(K @ r).max() < 1e-8 * np.abs(K).max()
    w = np.linalg.eigvalsh(K)
    assert np.sum(np.abs(w) < 1e-9 * w.max()) == 3
    assert np.linalg.eigvalsh(M.toarray()).min() > 0


def test_supports_remove_rows_and_columns():
    mesh = fa.mesh_model(fa.paper_manipulator(), nodes=9)
    K, M = apply_boundary_conditions(*global_matrices(mesh), mesh)
    assert K.shape == M.shape == (24, 24)
    np.testing.assert_array_equal(mesh.free_dofs, np.arange(3, 27))
    assert abs(K - K.T).max() == 0 and abs(M - M.T).max() == 0
    assert np.linalg.eigvalsh(K.toarray()).min() > 0  # clamped: positive definite


def test_boolean_matrix_localizes_every_element():
    mesh = fa.mesh_model(fa.paper_manipulator(), nodes=9)
    B = fa.boolean_matrix(mesh)
    assert B.shape == (48, 27)
    np.testing.assert_array_equal(B.sum(axis=1).A1, 1)
    np.testing.assert_array_equal(B.sum(axis=0).A1, [3 * 0 + 1] * 3 + [2] * 21 + [1] * 3)
