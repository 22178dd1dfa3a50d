"""flexarm.study.verification: the FEM convergence table, the closed forms of the Timoshenko beam,
the mode-shape comparison (MAC), the crossings of a mode shape and the shear studies of
notebooks 05, 06, 08a and 08b."""

import numpy as np
import pytest
from shared import ARM, RHO, E, I, S, rel

import flexarm as fa
from flexarm.study.verification.closed_forms import (
    cantilever_roots,
    clamped_clamped_roots,
    simply_supported_beam,
    simply_supported_timoshenko,
)
from flexarm.study.verification.convergence import convergence_table, local_orders, observed_order
from flexarm.study.verification.modal_assurance import mac, max_nodal_difference
from flexarm.study.verification.timoshenko_effects import (
    RIGID_SHEAR,
    simply_supported_errors,
    slenderness_ratios,
    with_arms,
)

#: Length of a stubby beam, L / r = 10, r = sqrt(I / S) of the Table I section.
STUBBY = 10 * np.sqrt(I / S)


# ----------------------------------------------------------------- closed forms


def test_root_finders_give_the_tabulated_values():
    np.testing.assert_allclose(
        cantilever_roots(3), [1.875104068711961, 4.694091132974175, 7.854757438237613], rtol=1e-14
    )
    np.testing.assert_allclose(
        clamped_clamped_roots(3),
        [4.730040744862704, 7.853204624095838, 10.99560783800167],
        rtol=1e-14,
    )


# ----------------------------------------------------------------- convergence table


def test_convergence_table_labels_regimes_and_measures_order_four():
    """On 4, 8, 16 elements per arm the errors are far above round-off and fall at order ~4;
    on 512 elements per arm omega_1 is lost in round-off (the spread of the shifted solves
    exceeds the error), and the table says so rather than reporting a spurious order."""
    table = convergence_table(fa.paper_manipulator(), [4, 8, 16, 512], n_modes=3)
    coarse = table[table.elements_per_arm <= 16]
    assert (coarse.regime == "discretization").all()
    assert (coarse.rel_error > 0).all()
    order = observed_order(table, (4, 16))
    assert (np.abs(order - 4.0) < 0.15).all()
    fine = table[(table.elements_per_arm == 512) & (table["mode"] == 1)]
    assert (fine.regime == "round-off").all()
    local = local_orders(table)
    assert np.isnan(local.loc["16->512", 1])


def test_convergence_table_with_a_timoshenko_reference():
    """``reference`` replaces the exact Euler-Bernoulli values: the Timoshenko FEM against the
    exact Timoshenko frequencies converges from above (order 2 on the higher modes)."""
    from flexarm.references.wittrick_williams import exact_frequencies

    robot = fa.paper_manipulator()
    timo = exact_frequencies(robot, 4, element="timoshenko")
    table = convergence_table(robot, [20, 40], n_modes=4, element="timoshenko", reference=timo)
    assert (table.rel_error > 0).all() and (table.rel_error < 1e-4).all()
    np.testing.assert_array_equal(table.omega_exact.to_numpy()[:4], timo)


# ----------------------------------------------------------------- Timoshenko closed forms


def test_simply_supported_timoshenko_tends_to_euler_bernoulli_for_a_slender_beam():
    """Below ``(n pi / L)^2 sqrt(E I / (rho S))`` by Timoshenko's first-order correction
    ``(1 + E / (kappa G)) / 2 (n pi r / L)^2`` (rotary inertia and shear) on a slender 10 m
    beam (L / r = 1150); the stubby one (L / r = 10) is 15 % below."""
    r = np.sqrt(I / S)
    shear_term = 2 * (1 + ARM.poisson) / ARM.shear_coefficient  # E / (kappa G)
    for n in (1, 2, 3):
        eb = (n * np.pi / 10.0) ** 2 * np.sqrt(E * I / (RHO * S))
        gap = 1 - simply_supported_timoshenko(E, RHO, S, I, 10.0, n) / eb
        assert gap / (n * np.pi * r / 10.0) ** 2 == pytest.approx((1 + shear_term) / 2, rel=1e-3)
    eb = (np.pi / STUBBY) ** 2 * np.sqrt(E * I / (RHO * S))
    assert 0.84 < simply_supported_timoshenko(E, RHO, S, I, STUBBY) / eb < 0.86


def test_simply_supported_beam_is_the_closed_forms_beam():
    """Horizontal or vertical (the element rotation T(beta) of Eq. 9), the exact Timoshenko
    solution of the frame is the closed form."""
    closed = simply_supported_timoshenko(E, RHO, S, I, STUBBY, 1, ARM.poisson)
    for vertical in (False, True):
        beam = simply_supported_beam(ARM, STUBBY, vertical=vertical)
        omega = fa.modal(beam, n_modes=1, method="exact", element="timoshenko").omega
        assert rel(omega[0], closed) < 1e-10


def test_timoshenko_element_converges_to_the_simply_supported_closed_form():
    """A stubby beam, L / r = 10. With rotary inertia only (kappa -> infinity) the FEM
    converges at order 4, like the Hermite cubics; with shear, at order 2: the
    interdependent-interpolation element has a constant shear strain in each element, while
    the shear force of a vibrating beam varies along it."""
    err = simply_supported_errors(ARM, STUBBY, elements=(8, 16, 32))
    assert list(err.index) == [8, 16, 32]
    for label, expected_order in (("rotary only", 4.0), ("shear + rotary inertia", 2.0)):
        e = err[label].to_numpy()
        assert (e > 0).all()
        order = np.log2(e[:-1] / e[1:])
        assert (np.abs(order - expected_order) < 0.15).all()
        assert e[-1] < 1e-4


@pytest.mark.parametrize("kappa", [ARM.shear_coefficient, RIGID_SHEAR])
def test_vertical_simply_supported_timoshenko_fem_is_the_horizontal_one(kappa):
    """The same FEM beam laid along Y: the rotation T(beta) changes no frequency."""

    def omega(vertical):
        beam = simply_supported_beam(ARM, STUBBY, 16, kappa, vertical=vertical)
        return fa.modal(beam, n_modes=3, element="timoshenko").omega

    assert rel(omega(True), omega(False)).max() < 1e-10


# ----------------------------------------------------------------- shear studies


def test_with_arms_changes_every_arm_and_keeps_the_rest():
    robot = fa.paper_manipulator(base="pinned", tip_mass=0.3, joint_angles_deg=(10.0, 20.0))
    stiff = with_arms(robot, shear_coefficient=RIGID_SHEAR, length=0.7)
    assert all(a.shear_coefficient == RIGID_SHEAR and a.length == 0.7 for a in stiff.arms)
    assert (stiff.base, stiff.tip_mass, stiff.joint_angles_deg) == (
        robot.base,
        robot.tip_mass,
        robot.joint_angles_deg,
    )
    assert stiff.arms[0].E == robot.arms[0].E


def test_slenderness_ratios_close_like_r_over_l_squared():
    """Timoshenko is below Euler-Bernoulli (shear softens), by about 12 % at L / r = 4 and
    0.02 % at the paper's 115; the gap falls like (r / L)^2."""
    ratio = slenderness_ratios(fa.paper_manipulator(), [4, 40, 400], n_modes=2)
    assert (ratio < 1).all() and (np.diff(ratio) > 0).all()
    assert 0.85 < ratio[0] < 0.9
    gap = 1 - ratio
    assert 70 < gap[1] / gap[2] < 130  # (400 / 40)^2 = 100


# ----------------------------------------------------------------- mode shapes (MAC)


def test_mac_is_one_for_the_same_shape_and_zero_for_mass_orthogonal_ones():
    fem = fa.modal(fa.paper_manipulator(), nodes=9, n_modes=3)
    q, M = fem.modes, fem.M
    np.testing.assert_allclose(mac(q, -2.5 * q, M), 1.0, rtol=1e-12)
    assert mac(q, q[:, [1, 2, 0]], M).max() < 1e-12  # M-orthogonal modes
    # a sign flip is no difference; an offset of 1 % of each column's largest entry is 0.01
    offset = 0.01 * np.abs(q).max(axis=0)
    np.testing.assert_allclose(max_nodal_difference(q, -q), 0.0, atol=0.0)
    np.testing.assert_allclose(max_nodal_difference(q, q + offset), 0.01, rtol=1e-12)


def test_exact_and_fem_mode_shapes_agree_on_the_paper_mesh():
    """The exact modes sampled at the 9 nodes of the paper's mesh against its FEM modes."""
    robot = fa.paper_manipulator()
    exact = fa.modal(robot, nodes=9, n_modes=3, method="exact")
    fem = fa.modal(robot, nodes=9, n_modes=3)
    assert (1 - mac(exact.modes, fem.modes, fem.M) < 1e-6).all()
    assert (max_nodal_difference(exact.modes, fem.modes) < 1e-2).all()


def test_refinement_never_rises_beyond_the_stated_round_off_floor():
    """Rayleigh-Ritz: the frequencies fall with refinement; the Cholesky solve may rise only
    within k = 10 times the two meshes' own round-off estimates (which grow with the mesh),
    the sweep falls strictly (notebook 04)."""
    from flexarm.study.verification.convergence import refinement

    ref = refinement(fa.paper_manipulator(), (1, 2, 4, 10, 50, 200), n_modes=3)
    assert np.all(ref.rise <= 10 * (ref.floor[1:] + ref.floor[:-1]))
    assert np.all(np.diff(ref.swept, axis=0) < 0)
    assert ref.floor[:-1].max() < 1e-8 and ref.floor[-1].max() < 1e-5
    assert ref.floor[-1].max() > 10 * ref.floor[0].max()  # round-off grows with the mesh (h^-4)
    assert np.all(np.abs(ref.omega / ref.swept - 1) <= 10 * ref.floor + 1e-12)
    table = ref.table()
    assert list(table.index) == [3, 5, 9, 21, 101, 401]
    assert "round-off floor" not in table  # machine-dependent: asserted, never printed


def test_refinement_of_a_pinned_base_leaves_its_rigid_mode_out_of_the_relative_changes():
    """A pinned base's rigid rotation is exactly 0 on every mesh (no 0/0 in the comparisons)."""
    from flexarm.study.verification.convergence import refinement

    ref = refinement(fa.paper_manipulator(base="pinned"), (1, 4, 10), n_modes=3)
    assert ref.flexible.tolist() == [False, True, True]
    assert np.all(ref.omega[:, 0] == 0) and np.all(ref.swept[:, 0] == 0)
    assert np.all(np.isnan(ref.rise[:, 0])) and np.all(ref.rise[:, 1:] < 0)


def test_nodal_difference_ignores_the_sign_of_a_mode_but_not_its_shape():
    """A mode is defined up to its sign: the straight robot at theta1 = 45 deg has u = -v at
    every node, and the largest-entry sign convention is then decided by round-off."""
    from flexarm.study.verification.modal_assurance import max_nodal_difference

    r = fa.modal(fa.paper_manipulator(joint_angles_deg=(45.0, 0.0)), nodes=9, n_modes=3)
    q = r.modes
    assert np.all(max_nodal_difference(q, -q) == 0)
    bent = q.copy()
    bent[5] += 0.01 * np.abs(q).max(axis=0)
    assert np.allclose(max_nodal_difference(q, -bent), 0.01)
