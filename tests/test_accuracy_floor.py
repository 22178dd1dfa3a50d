"""The accuracy floor: fa.modal estimates each frequency's round-off error and warns."""

import warnings

import numpy as np
import pytest

import flexarm as fa
from flexarm.results import ACCURACY_RTOL, energy_omega_squared


def quiet_modal(*args, **kw):
    """fa.modal with AccuracyWarning turned into an error: it must not be raised."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", fa.AccuracyWarning)
        return fa.modal(*args, **kw)


def accurate_omega(robot, n, n_modes=3):
    """fa.sweep's relative coordinates keep ~1e-14 at these sizes (tests/test_sweep.py)."""
    return fa.sweep(robot, [robot.joint_angles_deg], elements_per_arm=n, n_modes=n_modes)[0]


def test_accuracy_warning_is_a_public_user_warning():
    assert issubclass(fa.AccuracyWarning, UserWarning)
    assert "AccuracyWarning" in fa.__all__


@pytest.mark.parametrize("method", ["cholesky", "eigh", "sparse"])
@pytest.mark.parametrize("base", ["clamped", "pinned", "free"])
def test_paper_meshes_are_accurate_and_do_not_warn(method, base):
    r = quiet_modal(fa.paper_manipulator(base=base, tip_mass=0.5), nodes=21, method=method)
    assert r.error_estimate.shape == (6,)
    assert np.all(r.error_estimate < 1e-8)
    assert np.all(r.error_estimate[: r.n_rigid] == 0.0)  # rigid modes: nothing to lose


def test_estimate_matches_the_true_error_of_dense_eigh_at_160_elements_per_arm():
    """scipy's eigh(K, M) loses omega1 to ~3e-5 here (it reduces with the Cholesky factor of
    M, the ill-conditioned direction for the lowest modes); the estimate finds it."""
    robot = fa.paper_manipulator()
    with pytest.warns(fa.AccuracyWarning, match=r"omega1 .*320 elements.*'eigh'.*error \d"):
        r = fa.modal(robot, elements_per_arm=160, n_modes=3, method="eigh")
    true = np.abs(r.omega / accurate_omega(robot, 160) - 1)
    assert true[0] > 1e-6
    np.testing.assert_allclose(r.error_estimate[0], true[0], rtol=0.05)
    assert np.all(np.isfinite(r.omega))


def test_inverse_formulation_keeps_160_elements_per_arm_within_tolerance():
    robot = fa.paper_manipulator()
    r = quiet_modal(robot, elements_per_arm=160, n_modes=3, method="cholesky")
    true = np.abs(r.omega / accurate_omega(robot, 160) - 1)
    assert true[0] < ACCURACY_RTOL
    assert r.error_estimate[0] == pytest.approx(true[0], rel=0.2, abs=1e-11)


def test_sparse_solver_past_the_floor_warns_instead_of_returning_a_wrong_value():
    """At 1000 elements per arm shift-invert Lanczos (scipy eigsh) is ~2e-5 off in omega1."""
    robot = fa.paper_manipulator()
    with pytest.warns(fa.AccuracyWarning, match=r"2000 elements, 6000 free DOF, method 'sparse'"):
        r = fa.modal(robot, elements_per_arm=1000, n_modes=3, method="sparse")
    true = np.abs(r.omega / accurate_omega(robot, 1000) - 1)
    assert np.all(np.isfinite(r.omega)) and r.omega[0] > 0
    np.testing.assert_allclose(r.error_estimate[0], true[0], rtol=0.05)


def test_energy_rayleigh_quotient_is_accurate_where_the_solver_is_not():
    """The quotient of eigh's (inaccurate-eigenvalue) modes is right to ~1e-12: second order
    in the mode error and free of the large-stiffness cancellation."""
    robot = fa.paper_manipulator()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", fa.AccuracyWarning)
        r = fa.modal(robot, elements_per_arm=160, n_modes=3, method="eigh")
    rq = energy_omega_squared(r.mesh, r.element, r.modes, r.M)
    np.testing.assert_allclose(np.sqrt(rq), accurate_omega(robot, 160), rtol=1e-10)


def test_energy_rayleigh_quotient_equals_the_quadratic_form_on_a_small_mesh():
    r = fa.modal(fa.paper_manipulator(), nodes=9, n_modes=4)
    q = r.modes
    quad = np.einsum("im,im->m", q, r.K @ q) / np.einsum("im,im->m", q, r.M @ q)
    np.testing.assert_allclose(energy_omega_squared(r.mesh, r.element, q, r.M), quad, rtol=1e-11)


def test_timoshenko_estimate_is_small_too():
    r = quiet_modal(fa.paper_manipulator(), nodes=21, element="timoshenko")
    assert np.all(r.error_estimate < 1e-8)


def test_exact_is_checked_against_the_fem_upper_bound():
    """Consistent-mass FEM frequencies bound the exact ones from above (Rayleigh-Ritz): the
    check of method "exact" is the excess over them, zero for a correct solution."""
    r = fa.modal(fa.paper_manipulator(), nodes=9, n_modes=4, method="exact")
    fem = fa.modal(fa.paper_manipulator(), nodes=9, n_modes=4).omega
    assert np.all(r.omega <= fem)
    assert np.all(r.error_estimate == 0.0)
