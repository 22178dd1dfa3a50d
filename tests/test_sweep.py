"""fa.sweep: equal to fa.modal configuration by configuration, shapes, input errors."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flexarm as fa
from flexarm.mesh import mesh_model, rigid_body_count
from flexarm.sweeping import sweep

RTOL = 1e-10  # both sides are accurate to a few 1e-11 on the 21-node model (see sweep.py)


def modal_omega(robot, angles, **kw):
    return np.array([fa.modal(robot.with_angles(tuple(a)), **kw).omega for a in angles])


def assert_matches_modal(robot, angles, n_modes, **mesh):
    got = sweep(robot, angles, n_modes=n_modes, **mesh)
    want = modal_omega(robot, angles, n_modes=n_modes, **mesh)
    n_rigid = rigid_body_count(mesh_model(robot, elements_per_arm=1))
    assert got.shape == (len(angles), n_modes)
    assert np.all(got[:, :n_rigid] == 0.0)  # rigid-body modes are exactly 0 in the sweep...
    assert np.all(want[:, :n_rigid] < 1e-3 * want[:, n_rigid:].min())  # ... and ~0 in modal
    np.testing.assert_allclose(got[:, n_rigid:], want[:, n_rigid:], rtol=RTOL, atol=0)


def configurations(n, n_arms=2, seed=0):
    rng = np.random.default_rng(seed)
    special = np.array([[45.0, -15.0], [0.0, 0.0], [30.0, 180.0], [-90.0, -180.0], [10, 90]])
    angles = rng.uniform(-180.0, 180.0, size=(n, n_arms))
    return np.vstack([special[:, :n_arms], angles]) if n_arms == 2 else angles


def test_paper_configuration_gives_the_reference_frequencies():
    got = sweep(fa.paper_manipulator(), [[45.0, -15.0]], n_modes=6)[0]
    np.testing.assert_allclose(
        got, [39.2578, 236.528, 683.553, 1294.98, 2214.93, 3126.84], rtol=5e-6
    )


def test_clamped_sweep_equals_modal_per_configuration():
    assert_matches_modal(fa.paper_manipulator(), configurations(40), n_modes=3)


def test_theta2_sweep_over_the_full_circle_equals_modal():
    theta2 = np.linspace(-180.0, 180.0, 61)
    angles = np.column_stack([np.full_like(theta2, 45.0), theta2])
    assert_matches_modal(fa.paper_manipulator(), angles, n_modes=6)


@pytest.mark.parametrize(
    "base, payload",
    [
        ("pinned", {}),
        ("pinned", {"tip_mass": 0.5, "tip_inertia": 0.01, "hub_inertia": 0.02}),
        ("free", {}),
        ("free", {"tip_mass": 2.0, "tip_inertia": 0.05}),
        ("clamped", {"tip_mass": 1.0, "tip_inertia": 0.02, "hub_inertia": 0.1}),
    ],
)
def test_bases_and_payloads_equal_modal(base, payload):
    robot = fa.paper_manipulator(base=base, **payload)
    assert_matches_modal(robot, configurations(8, seed=1), n_modes=6)


@pytest.mark.parametrize("mesh", [{"nodes": 9}, {"elements_per_arm": 1}, {"nodes": 13}])
def test_mesh_sizes_equal_modal(mesh):
    assert_matches_modal(fa.paper_manipulator(), configurations(6, seed=2), n_modes=4, **mesh)


def test_finer_meshes_agree_with_modal_within_its_round_off():
    """fa.modal's dense Cholesky reduction loses digits as the mesh is refined (about 3e-10
    at 40 elements per arm, 1e-8 at 160, see the benchmark); the sweep does not."""
    robot, angles = fa.paper_manipulator(), configurations(4, seed=5)
    got = sweep(robot, angles, n_modes=3, elements_per_arm=40)
    want = modal_omega(robot, angles, n_modes=3, elements_per_arm=40)
    np.testing.assert_allclose(got, want, rtol=3e-9)


def test_sweep_keeps_fourth_order_convergence_down_to_1e_13():
    """Hermite beam elements converge as h^4 in omega (Strang & Fix, An Analysis of the Finite
    Element Method, Sec. 6.3): on the straight robot (theta2 = 0, pure bending in mode 1)
    omega(n) - omega(2n) shrinks 16-fold per halving. From 80 to 320 elements per arm these
    differences are ~1e-11 to ~8e-13 relative: the ratio stays 16 only if the solver is
    accurate to ~1e-14. (fa.modal's dense reduction gives 13, 1.9, -0.05 on the same meshes.)
    """
    robot = fa.paper_manipulator()
    ns = (20, 40, 80, 160, 320)
    w = np.array([sweep(robot, [[45.0, 0.0]], elements_per_arm=n)[0, 0] for n in ns])
    diff = -np.diff(w)
    assert np.all(diff > 0)  # conforming elements converge from above
    np.testing.assert_allclose(diff[:-1] / diff[1:], 16.0, rtol=0.02)


def test_timoshenko_element_equals_modal():
    robot = fa.paper_manipulator()
    angles = configurations(6, seed=3)
    got = sweep(robot, angles, n_modes=4, element="timoshenko")
    want = modal_omega(robot, angles, n_modes=4, element="timoshenko")
    np.testing.assert_allclose(got, want, rtol=RTOL)


def test_three_unequal_arms_equal_modal():
    arms = (
        fa.Arm(1.0, 71e9, 2710.0, 0.0012, 9e-8),
        fa.Arm(0.7, 200e9, 7850.0, 0.0008, 4e-8),
        fa.Arm(0.4, 71e9, 2710.0, 0.0005, 1e-8),
    )
    robot = fa.Manipulator(arms, (0.0, 0.0, 0.0), tip_mass=0.3)
    assert_matches_modal(robot, configurations(10, n_arms=3, seed=4), n_modes=5, nodes=25)


def test_one_arm_robot_has_the_frequencies_of_its_cantilever():
    robot = fa.Manipulator((fa.Arm(1.0, 71e9, 2710.0, 0.0012, 9e-8),), (0.0,))
    got = sweep(robot, [[0.0], [33.0], [-120.0]], n_modes=3)
    np.testing.assert_allclose(got, np.repeat(got[:1], 3, axis=0), rtol=1e-12)
    np.testing.assert_allclose(got[0], fa.modal(robot, n_modes=3).omega, rtol=RTOL)


def test_theta1_turns_the_whole_robot_and_changes_nothing():
    theta1 = np.linspace(-180.0, 180.0, 7)
    angles = np.column_stack([theta1, np.full_like(theta1, -15.0)])
    got = sweep(fa.paper_manipulator(), angles)
    assert np.all(got == got[0])
    np.testing.assert_allclose(got, modal_omega(fa.paper_manipulator(), angles, n_modes=3), 1e-10)


@settings(max_examples=15, deadline=None)
@given(
    st.lists(st.floats(-360.0, 360.0), min_size=2, max_size=2),
    st.sampled_from(["clamped", "pinned", "free"]),
    st.floats(0.0, 5.0),
)
def test_random_configuration_equals_modal(angles, base, tip_mass):
    robot = fa.paper_manipulator(base=base, tip_mass=tip_mass)
    assert_matches_modal(robot, np.array([angles]), n_modes=5)


def test_shapes_and_list_input():
    robot = fa.paper_manipulator()
    assert sweep(robot, [[45.0, -15.0], [45.0, 0.0]], n_modes=2).shape == (2, 2)
    assert sweep(robot, np.empty((0, 2))).shape == (0, 3)
    out = sweep(robot, [[45.0, -15.0]] * 3)
    assert out.dtype == float and np.all(np.diff(out, axis=1) > 0)


@pytest.mark.parametrize(
    "angles, match",
    [
        ([45.0, -15.0], r"shape \(n_configs, 2\).*got shape \(2,\)"),
        ([[45.0, -15.0, 3.0]], r"shape \(n_configs, 2\).*got shape \(1, 3\)"),
        (np.zeros((2, 2, 1)), r"got shape \(2, 2, 1\)"),
        ([[45.0, np.nan]], "finite"),
        ([[45.0, np.inf]], "finite"),
        ([["a", 1.0]], "array of numbers"),
        ([[1.0], [1.0, 2.0]], "array of numbers"),
    ],
)
def test_bad_angle_arrays_are_rejected(angles, match):
    with pytest.raises(ValueError, match=match):
        sweep(fa.paper_manipulator(), angles)


def test_bad_arguments_are_rejected():
    robot, angles = fa.paper_manipulator(), [[45.0, -15.0]]
    with pytest.raises(TypeError, match="Manipulator"):
        sweep(fa.Frame(), angles)
    with pytest.raises(ValueError, match="n_modes must be an integer >= 1"):
        sweep(robot, angles, n_modes=0)
    with pytest.raises(ValueError, match=r"at most the number of free DOF \(60\)"):
        sweep(robot, angles, n_modes=61)
    with pytest.raises(ValueError, match="element must be one of"):
        sweep(robot, angles, element="shell")
    with pytest.raises(ValueError, match="nodes must be of the form"):
        sweep(robot, angles, nodes=20)
    with pytest.raises(ValueError, match="either nodes or elements_per_arm"):
        sweep(robot, angles, nodes=21, elements_per_arm=10)


def test_all_modes_of_a_tiny_mesh():
    robot = fa.paper_manipulator()
    angles = configurations(3)
    assert_matches_modal(robot, angles, n_modes=6, elements_per_arm=1)  # all 6 free DOF
