"""modal(): closed-form cantilever, convergence, rigid modes, invariances, solver agreement."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shared import RHO, E, I, S

import flexarm as fa
from flexarm.eigen import SingularStiffnessError
from flexarm.study.verification import closed_forms


def cantilever_omega(length, n=3):
    return closed_forms.cantilever_omega(n, E, I, RHO, S, length)


def straight_robot(**kw):
    return fa.paper_manipulator(joint_angles_deg=(0.0, 0.0), **kw)


def test_straight_clamped_2m_arm_converges_to_euler_bernoulli_cantilever():
    result = fa.modal(straight_robot(), elements_per_arm=10, n_modes=3)  # 20 elements, 2 m
    exact = cantilever_omega(2.0)
    rel = np.abs(result.omega - exact) / exact
    assert rel[0] < 1e-6
    assert rel.max() < 1e-4
    assert np.all(result.omega >= exact)  # consistent mass: Rayleigh-Ritz upper bounds


def test_frequencies_fall_monotonically_with_refinement_at_order_four():
    exact = cantilever_omega(2.0)
    omegas = np.array(
        [fa.modal(straight_robot(), elements_per_arm=n, n_modes=3).omega for n in (2, 4, 8, 16)]
    )
    assert np.all(np.diff(omegas, axis=0) < 0)
    err = (omegas - exact) / exact
    order = np.log2(err[1:-1, 0] / err[2:, 0])
    assert np.all((order > 3.6) & (order < 4.4))  # Hermite cubics: error O(h^4) in omega


def test_paper_configuration_frequencies():
    """Issue 2's stated values for the 21-node clamped model."""
    w = fa.modal(fa.paper_manipulator(), nodes=21, n_modes=3).omega
    np.testing.assert_allclose(w, [39.26, 236.5, 683.6], rtol=2e-4)


@pytest.mark.parametrize("method", ["cholesky", "eigh", "sparse"])
@pytest.mark.parametrize(("base", "n_rigid"), [("clamped", 0), ("pinned", 1), ("free", 3)])
def test_rigid_body_modes(method, base, n_rigid):
    result = fa.modal(fa.paper_manipulator(base=base), nodes=21, n_modes=6, method=method)
    elastic = result.omega[n_rigid:]
    assert result.n_rigid == n_rigid
    assert np.all(result.omega[:n_rigid] == 0.0)
    assert np.all(np.abs(result.omega_squared[:n_rigid]) < 1e-9 * result.omega_squared[-1])
    assert np.all(elastic > 10.0)
    assert np.all(np.isfinite(result.omega))
    assert (result.shift > 0) == (n_rigid > 0 and method != "eigh")


@pytest.mark.parametrize("base", ["clamped", "pinned", "free"])
def test_solvers_agree_and_modes_are_m_orthonormal(base):
    robot = fa.paper_manipulator(base=base, tip_mass=0.5, tip_inertia=0.002, hub_inertia=0.05)
    results = [
        fa.modal(robot, nodes=21, n_modes=8, method=m) for m in ("cholesky", "eigh", "sparse")
    ]
    ref = results[1].omega
    for r in results:
        elastic = ref > 1.0
        np.testing.assert_allclose(r.omega[elastic], ref[elastic], rtol=1e-8)
        q = r.modes[r.mesh.free_dofs]
        _, M = fa.apply_boundary_conditions(r.K, r.M, r.mesh)
        np.testing.assert_allclose(q.T @ (M @ q), np.eye(r.n_modes), atol=1e-8)
        assert r.residuals().max() < 1e-10


def test_fine_clamped_mesh_has_no_rigid_mode():
    """Rigid modes are counted from the supports, not guessed from a round-off threshold that
    grows with the mesh (at 512 elements per arm omega1^2 = 1541 is tiny next to tr K / tr M)."""
    with warnings.catch_warnings():
        # the Rayleigh check may flag this mesh's round-off (an estimate of 4e-6 under
        # OpenBLAS's Sandybridge kernel, below its threshold under SkylakeX): the tolerance
        # below includes the estimate; the rigid count is what this test is about
        warnings.simplefilter("ignore", fa.AccuracyWarning)
        result = fa.modal(fa.paper_manipulator(), elements_per_arm=512, n_modes=1, method="sparse")
    assert result.n_rigid == 0
    printed = 0.5e-4 / 39.2578  # the reference's last printed digit
    estimate = float(result.error_estimate[0])
    assert result.omega[0] == pytest.approx(39.2578, rel=3 * estimate + printed)


def test_zero_shift_on_singular_k_is_refused_with_a_pointer_to_eq_24():
    with pytest.raises(SingularStiffnessError, match=r"Eq\. 24"):
        fa.modal(fa.paper_manipulator(base="pinned"), nodes=9, shift=0.0)


def test_explicit_shift_gives_the_same_frequencies():
    robot = fa.paper_manipulator(base="free")
    auto = fa.modal(robot, nodes=9)
    manual = fa.modal(robot, nodes=9, shift=1e4)
    np.testing.assert_allclose(manual.omega[3:], auto.omega[3:], rtol=1e-9)


def test_too_many_modes_is_a_clear_error():
    with pytest.raises(ValueError, match=r"n_modes must be at most the number of free DOF \(24\)"):
        fa.modal(fa.paper_manipulator(), nodes=9, n_modes=25)


def test_tip_mass_lowers_the_first_frequency():
    bare = fa.modal(fa.paper_manipulator(), nodes=9).omega[0]
    loaded = fa.modal(fa.paper_manipulator(tip_mass=1.0), nodes=9).omega[0]
    assert loaded < bare


def test_a_manipulator_equals_the_frame_it_builds():
    robot = fa.paper_manipulator(tip_mass=0.3)
    a = fa.modal(robot, elements_per_arm=4).omega
    b = fa.modal(robot.to_frame(4)).omega
    np.testing.assert_array_equal(a, b)


@settings(max_examples=15, deadline=None)
@given(
    st.floats(-180, 180),
    st.floats(-170, 170),
    st.floats(0.3, 2.0),
    st.floats(0.3, 2.0),
    st.sampled_from(["clamped", "pinned", "free"]),
)
def test_frequencies_do_not_depend_on_theta1(theta1, theta2, l1, l2, base):
    """Turning the whole robot about its base changes no frequency (gravity plays no part)."""
    arms = (fa.Arm(l1, E, RHO, S, I), fa.Arm(l2, E, RHO, S, I))
    w0 = fa.modal(fa.Manipulator(arms, (0.0, theta2), base), elements_per_arm=3).omega
    w1 = fa.modal(fa.Manipulator(arms, (theta1, theta2), base), elements_per_arm=3).omega
    elastic = w0 > 1.0
    np.testing.assert_allclose(w1[elastic], w0[elastic], rtol=1e-9)


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(-150, 150), min_size=1, max_size=3), st.floats(0.0, 2.0))
def test_cholesky_reduction_agrees_with_lapack_on_random_robots(theta, payload):
    arms = [fa.Arm(0.4 + 0.5 * k, E, RHO, S * (1 + k), I) for k in range(len(theta))]
    robot = fa.Manipulator(arms, theta, tip_mass=payload)
    a = fa.modal(robot, elements_per_arm=3, n_modes=4, method="cholesky").omega
    b = fa.modal(robot, elements_per_arm=3, n_modes=4, method="sparse").omega
    c = fa.modal(robot, elements_per_arm=3, n_modes=4, method="eigh").omega
    np.testing.assert_allclose(a, b, rtol=1e-10)
    np.testing.assert_allclose(a, c, rtol=1e-7)  # eigh(K, M) loses digits: see the next test


def test_cholesky_reduction_is_accurate_where_eigh_k_m_loses_digits():
    """Against a 40-digit mpmath solution of the same 27-DOF problem: the paper's inverse
    formulation (Eq. 17-22) keeps omega1 to ~1e-14, LAPACK's eigh(K, M) only to ~1e-9."""
    mpmath = pytest.importorskip("mpmath")
    arms = [fa.Arm(0.4 + 0.5 * k, E, RHO, S * (1 + k), I) for k in range(3)]
    robot = fa.Manipulator(arms, [0.0, 0.0, 0.0])
    r = fa.modal(robot, elements_per_arm=3, n_modes=1)
    K, M = fa.apply_boundary_conditions(r.K, r.M, r.mesh)
    mpmath.mp.dps = 40
    A = mpmath.inverse(mpmath.matrix(K.toarray().tolist())) * mpmath.matrix(M.toarray().tolist())
    lam = max(mpmath.re(e) for e in mpmath.eig(A, left=False, right=False))
    exact = float(1 / mpmath.sqrt(lam))
    assert abs(r.omega[0] - exact) / exact < 1e-12
    w_eigh = fa.modal(robot, elements_per_arm=3, n_modes=1, method="eigh").omega[0]
    assert abs(w_eigh - exact) / exact < 1e-7


def test_timoshenko_is_slightly_softer_than_euler_bernoulli():
    eb = fa.modal(fa.paper_manipulator(), nodes=21, n_modes=6).omega
    ti = fa.modal(fa.paper_manipulator(), nodes=21, n_modes=6, element="timoshenko").omega
    rel = (eb - ti) / eb
    assert np.all(rel > 0) and rel[0] < 1e-3 and np.all(np.diff(rel) > 0)
