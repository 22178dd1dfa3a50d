"""The mesh layer (flexarm.mesh): node positions by forward kinematics (Eq. 7), element lengths
and angles (Eq. 10), DOF numbering, supports, lumped masses and the rigid-body modes the supports
leave, for chains and for a frame that is not a chain."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flexarm as fa
from flexarm.assembly import global_matrices
from flexarm.diagnosis import free_motion_summary
from flexarm.mesh import (
    element_count,
    mesh_frame,
    mesh_manipulator,
    mesh_model,
    rigid_body_count,
    rigid_body_modes,
)


@settings(max_examples=25, deadline=None)
@given(
    theta1=st.floats(-180, 180),
    theta2=st.floats(-180, 180),
    n=st.integers(1, 12),
)
def test_chain_nodes_lie_on_the_arms_and_elements_split_them_evenly(theta1, theta2, n):
    robot = fa.paper_manipulator(joint_angles_deg=(theta1, theta2))
    mesh = mesh_model(robot, elements_per_arm=n)
    assert mesh.n_nodes == 2 * n + 1 and mesh.n_elements == 2 * n and mesh.n_dof == 3 * (2 * n + 1)
    np.testing.assert_allclose(mesh.length, 1.0 / n, rtol=1e-12)
    b1, b2 = math.radians(theta1), math.radians(theta1 + theta2)
    tip = np.array([math.cos(b1) + math.cos(b2), math.sin(b1) + math.sin(b2)])
    np.testing.assert_allclose(mesh.coords[-1], tip, atol=1e-12)
    beta = np.unwrap(mesh.beta)
    np.testing.assert_allclose(np.cos(beta[:n]), math.cos(b1), atol=1e-12)
    np.testing.assert_allclose(np.sin(beta[n:]), math.sin(b2), atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(
    n_arms=st.integers(1, 4),
    n=st.integers(1, 9),
    base=st.sampled_from(fa.model.BASES),
    seed=st.integers(0, 2**32 - 1),
)
def test_a_chain_is_meshed_directly_into_the_floats_its_frame_gives(n_arms, n, base, seed):
    """mesh_manipulator (array operations) and mesh_frame(robot.to_frame(n)) agree bit for bit
    on every field, payloads, springs, loads and out-of-plane sections included."""
    rng = np.random.default_rng(seed)
    arms = tuple(
        fa.Arm(
            length=rng.uniform(0.1, 3.0),
            E=rng.uniform(1e9, 2e11),
            rho=rng.uniform(1e3, 8e3),
            area=rng.uniform(1e-4, 1e-2),
            inertia=rng.uniform(1e-9, 1e-6),
            inertia_out=rng.choice([None, 2e-7]),
        )
        for _ in range(n_arms)
    )
    robot = fa.Manipulator(
        arms=arms,
        joint_angles_deg=tuple(rng.uniform(-360, 360, n_arms)),
        base=base,
        base_stiffness=rng.uniform(1.0, 1e4) if base == "spring" else None,
        tip_mass=rng.choice([0.0, 1.5]),
        tip_inertia=rng.choice([0.0, 0.02]),
        hub_inertia=rng.choice([0.0, 0.3]),
        joint_masses=tuple((rng.uniform(0, 2), rng.uniform(0, 0.1)) for _ in range(n_arms - 1)),
        tip_load=tuple(rng.choice([0.0, 5.0], 3)),
    )
    direct, framed = mesh_manipulator(robot, n), mesh_frame(robot.to_frame(n))
    for field in dataclasses.fields(direct):
        got, want = getattr(direct, field.name), getattr(framed, field.name)
        assert got.dtype == want.dtype and got.shape == want.shape, field.name
        assert np.array_equal(got, want, equal_nan=True), field.name


def test_element_dofs_are_the_three_of_each_end_node():
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    a, b = mesh.connectivity[3]
    assert mesh.element_dofs[3].tolist() == [
        3 * a,
        3 * a + 1,
        3 * a + 2,
        3 * b,
        3 * b + 1,
        3 * b + 2,
    ]


@pytest.mark.parametrize(
    ("base", "free", "rigid"), [("clamped", 24, 0), ("pinned", 25, 1), ("free", 27, 3)]
)
def test_supports_fix_the_base_dofs_and_leave_the_rigid_modes(base, free, rigid):
    mesh = mesh_model(fa.paper_manipulator(base=base), nodes=9)
    assert len(mesh.free_dofs) == free and rigid_body_count(mesh) == rigid
    R = rigid_body_modes(mesh)
    assert R.shape == (mesh.n_dof, rigid)
    if rigid:  # a rigid field strains no element: K R = 0 to round-off
        K = global_matrices(mesh)[0]
        assert np.abs(K @ R).max() < 1e-9 * abs(K).max() * np.abs(R).max()
        assert np.abs(R[mesh.fixed]).max(initial=0.0) == 0.0


def test_lumped_masses_sit_on_their_nodes():
    robot = fa.paper_manipulator(tip_mass=0.5, joint_masses=((1.0, 0.01),))
    mesh = mesh_model(robot, nodes=9)
    np.testing.assert_array_equal(mesh.point_masses[-1], [0.5, 0.0])
    np.testing.assert_array_equal(mesh.point_masses[4], [1.0, 0.01])  # the elbow
    assert mesh.point_masses.sum(axis=0)[0] == 1.5


def test_a_t_frame_is_meshed_with_its_shared_node_once():
    f = fa.Frame()
    a, b, c, d = (f.add_node(x, y) for x, y in ((0, 0), (1, 0), (2, 0), (1, 1)))
    arm = fa.paper_manipulator().arms[0]
    section = {"E": arm.E, "rho": arm.rho, "area": arm.area, "inertia": arm.inertia}
    for i, j in ((a, b), (b, c), (b, d)):
        f.add_member(i, j, elements=2, **section)
    f.support(a, theta=False)  # pinned at a: the T swings about it
    mesh = mesh_frame(f)
    assert mesh.n_nodes == 4 + 3 and mesh.n_elements == 6
    assert len(set(map(tuple, np.round(mesh.coords, 12)))) == mesh.n_nodes
    assert rigid_body_count(mesh) == 1
    assert (
        free_motion_summary(mesh)
        == "nodes 0-6 keep 1 of their 3 rigid motions (support more DOF there)"
    )


def test_element_count_of_the_paper_meshes():
    robot = fa.paper_manipulator()
    assert element_count(robot, nodes=9) == 8 and element_count(robot, nodes=21) == 20
    with pytest.raises(ValueError, match="nodes"):
        element_count(robot, nodes=10)
