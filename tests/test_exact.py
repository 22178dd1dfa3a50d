"""The exact dynamic-stiffness solution (Wittrick-Williams) and the FEM checked against it.

Closed forms used (Euler-Bernoulli beams and bars, e.g. Blevins, *Formulas for Natural
Frequency and Mode Shape*, 1979, Tables 8-1 and 12-2):

* cantilever bending: ``omega_n = (beta_n L)^2 sqrt(E I / (rho S L^4))``, ``1 + cos cosh = 0``;
* clamped-clamped bending: ``cos(lambda) cosh(lambda) = 1`` (4.7300, 7.8532, 10.9956, ...);
* bars: clamped-free ``(2n - 1) pi c / (2 L)``, clamped-clamped ``n pi c / L``,
  ``c = sqrt(E / rho)``;
* cantilever with a tip mass M and rotary inertia J (Laura, Pombo and Susemihl, J. Sound Vib.
  37, 1974, 161-168; alpha = M / (rho S L), b = J / (rho S L^3)):
  ``1 + cC + lambda alpha (c S - s C) - lambda^3 b (s C + c S) + lambda^4 alpha b (1 - cC) = 0``
  and its bar with a tip mass, ``mu tan(mu) = 1 / alpha``.
"""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

import flexarm as fa
from flexarm import elements as el
from flexarm.cli import main
from flexarm.references import exact as ex

E, RHO, S, I = 71e9, 2710.0, 0.0012, 9e-8
C_BAR = np.sqrt(E / RHO)
ARM = fa.Arm(1.0, E, RHO, S, I)


def roots(f, n, first, period=np.pi, half_width=1.2):
    """n roots of f near ``first + k period`` by brentq (bracket +- half_width)."""
    brackets = [
        (first + k * period - half_width, first + k * period + half_width) for k in range(n)
    ]
    return np.array([brentq(f, a, b, xtol=1e-15, rtol=8.9e-16) for a, b in brackets])


def cantilever_roots(n):
    """beta_n L of the clamped-free beam: 1 + cos cosh = 0, solved as sech + cos = 0 (Blevins
    Table 8-1: 1.87510407, 4.69409113, 7.85475744, then about (n - 1/2) pi)."""
    return roots(lambda x: 1 / np.cosh(x) + np.cos(x), n, 0.5 * np.pi)


def clamped_clamped_roots(n):
    """lambda_n of the clamped-clamped beam: cos cosh = 1 (Blevins: 4.73004074, 7.85320462,
    10.9956078, then about (n + 1/2) pi), solved as sech - cos = 0."""
    return roots(lambda x: 1 / np.cosh(x) - np.cos(x), n, 1.5 * np.pi)


def bending_omega(lam, length):
    return lam**2 * np.sqrt(E * I / (RHO * S * length**4))


def straight(n_arms=2, **kw):
    return fa.Manipulator((ARM,) * n_arms, (0.0,) * n_arms, **kw)


def rel(a, b):
    return np.abs(np.asarray(a) - b) / np.abs(b)


# ----------------------------------------------------------------- the roots used by the tests


def test_root_finders_give_the_tabulated_values():
    np.testing.assert_allclose(
        cantilever_roots(3), [1.875104068711961, 4.694091132974175, 7.854757438237613], rtol=1e-14
    )
    np.testing.assert_allclose(
        clamped_clamped_roots(3),
        [4.730040744862704, 7.853204624095838, 10.99560783800167],
        rtol=1e-14,
    )


# ----------------------------------------------------------------- one member


@pytest.mark.parametrize("omega", [0.0, 1e-3, 1.0])
def test_dynamic_stiffness_at_low_frequency_is_ke_minus_omega2_me(omega):
    """D(omega) = Ke - omega^2 Me + O(omega^4), with the FEM matrices of Eq. 2-3."""
    d = ex.member_dynamic_stiffness(E, RHO, S, I, 0.7, omega)
    k, m = el.stiffness(E, S, I, 0.7), el.consistent_mass(RHO, S, 0.7)
    assert np.allclose(d, d.T, rtol=0, atol=1e-13 * np.abs(d).max())
    assert np.abs(d - (k - omega**2 * m)).max() <= 1e-12 * np.abs(k).max()


def test_consistent_mass_is_minus_the_omega2_derivative_of_the_dynamic_stiffness():
    """The Taylor coefficient of omega^2 in D(omega) is -Me (Eq. 3): (D(w) - Ke) / w^2 at w
    and 2w, with a Richardson step that removes the omega^4 term."""
    k, m = el.stiffness(E, S, I, 0.7), el.consistent_mass(RHO, S, 0.7)
    w = 20.0
    d1, d2 = (ex.member_dynamic_stiffness(E, RHO, S, I, 0.7, x) for x in (w, 2 * w))
    slope = (4 * (d1 - k) / w**2 - (d2 - k) / (2 * w) ** 2) / 3
    np.testing.assert_allclose(slope, -m, rtol=0, atol=1e-6 * np.abs(m).max())


def test_bending_series_and_closed_forms_agree_where_they_meet():
    lam = np.linspace(1.0, 2.5, 16)
    series, closed = ex._bending_series(lam), ex._bending_closed(lam)
    np.testing.assert_allclose(series, closed, rtol=1e-13)


def test_dynamic_stiffness_survives_huge_lambda():
    d = ex.bending_dynamic_stiffness(E, RHO, S, I, 1.0, 1e9)  # lambda ~ 4700: cosh overflows
    assert np.isfinite(d).all()


def test_clamped_bending_count_matches_brute_force_root_counting():
    """The Williams-Wittrick j = i - (1 - (-1)^i sgn(1 - cC)) / 2 against the roots of
    cos cosh = 1 counted directly, on a fine grid of lambda between and near the roots."""
    lam_roots = clamped_clamped_roots(12)
    lam = np.concatenate(
        [np.linspace(0.01, 40.0, 4001), lam_roots * (1 - 1e-9), lam_roots * (1 + 1e-9)]
    )
    omega = bending_omega(lam, 1.0)
    counted = ex.clamped_bending_count(E, RHO, S, I, 1.0, omega)
    brute = np.searchsorted(lam_roots, lam)  # roots strictly below lambda
    np.testing.assert_array_equal(counted, brute)


def test_clamped_axial_count():
    mu = np.array([0.5, np.pi * (1 - 1e-9), np.pi * (1 + 1e-9), 7.0, 10.0])
    counted = ex.clamped_axial_count(E, RHO, 1.0, mu * C_BAR)
    np.testing.assert_array_equal(counted, [0, 0, 1, 2, 3])


# ----------------------------------------------------------------- closed-form structures


@pytest.mark.parametrize(
    "robot", [straight(2), fa.Manipulator((fa.Arm(2.0, E, RHO, S, I),), (37.0,))]
)
def test_straight_cantilever_matches_the_closed_form_to_1e_10(robot):
    """Two collinear 1 m arms (a joint node in the span) or one 2 m arm at 37 deg."""
    omega = ex.exact_frequencies(robot, n_modes=3)
    assert rel(omega, bending_omega(cantilever_roots(3), 2.0)).max() < 1e-10


def test_straight_cantilever_spectrum_is_bending_and_axial_merged():
    """All frequencies of the 2 m cantilever below 13000 rad/s: the bending ones and the axial
    (2n - 1) pi c / (2 L), none missed and none counted twice."""
    bending = bending_omega(cantilever_roots(12), 2.0)
    axial = (2 * np.arange(1, 3) - 1) * np.pi * C_BAR / 4.0
    expected = np.sort(np.concatenate([bending, axial]))
    expected = expected[expected < 13000.0]
    omega = ex.exact_frequencies(straight(2), n_modes=len(expected))
    assert rel(omega, expected).max() < 1e-10
    assert ex.eigenvalue_count(straight(2), 13000.0) == len(expected)


def test_one_member_cantilever_high_modes():
    """30 modes of a single 1 m cantilever member. Its high bending modes come within
    2 sech(lambda) (1e-7 relative and less) of the member's own clamped-clamped frequencies,
    the poles of K: the test of the member splitting in exact_frame."""
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(0.6, 0.8)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I)
    f.support(a)
    bending = bending_omega(cantilever_roots(40), 1.0)
    axial = (2 * np.arange(1, 30) - 1) * np.pi * C_BAR / 2.0
    expected = np.sort(np.concatenate([bending, axial]))[:30]
    assert rel(ex.exact_frequencies(f, 30), expected).max() < 1e-10


@pytest.mark.parametrize("split", [1, 3])
def test_splitting_the_members_changes_no_frequency(split):
    robot = fa.paper_manipulator(base="pinned", tip_mass=0.2)
    mesh = fa.mesh_model(robot, elements_per_arm=1)
    ref = ex.natural_frequencies(ex.exact_frame(mesh, 2), 8)
    other = ex.natural_frequencies(ex.exact_frame(mesh, split=split), 8)
    assert other[0] == ref[0] == 0.0
    assert rel(other[1:], ref[1:]).max() < 1e-10


def clamped_clamped_frame(n_members, clamp_inner=False):
    """n collinear 1 m members, both ends clamped; inner nodes clamped too if asked."""
    f = fa.Frame()
    ids = [f.add_node(float(k), 0.0) for k in range(n_members + 1)]
    for a, b in zip(ids[:-1], ids[1:], strict=True):
        f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I)
    for k in ids if clamp_inner else (ids[0], ids[-1]):
        f.support(k)
    return f


def clamped_clamped_spectrum(length, below, multiplicity=1):
    bending = bending_omega(clamped_clamped_roots(20), length)
    axial = np.arange(1, 10) * np.pi * C_BAR / length
    w = np.sort(np.concatenate([bending, axial] * multiplicity))
    return w[w < below]


def test_clamped_clamped_member_is_all_j0():
    """No free DOF at all: every frequency comes from J0, the clamped-member count."""
    expected = clamped_clamped_spectrum(1.0, 30000.0)
    omega = ex.exact_frequencies(clamped_clamped_frame(1), n_modes=len(expected))
    assert rel(omega, expected).max() < 1e-11


def test_two_members_clamped_at_every_node_give_double_roots():
    expected = clamped_clamped_spectrum(1.0, 20000.0, multiplicity=2)
    omega = ex.exact_frequencies(clamped_clamped_frame(2, clamp_inner=True), len(expected))
    assert rel(omega, expected).max() < 1e-11


def test_two_member_clamped_clamped_beam_equals_the_2m_beam_above_the_member_poles():
    """Its 3rd and higher modes lie above the members' own clamped frequencies, where J0 > 0."""
    expected = clamped_clamped_spectrum(2.0, 12000.0)
    assert expected[-1] > bending_omega(4.730040744862704, 1.0)
    omega = ex.exact_frequencies(clamped_clamped_frame(2), n_modes=len(expected))
    assert rel(omega, expected).max() < 1e-10


def test_clamped_clamped_member_and_cantilever_spectra_merge():
    """Nodes 0 and 1 clamped, node 2 free: the union of a clamped-clamped 1 m member (J0
    only) and a 1 m cantilever (through s{K})."""
    f = fa.Frame()
    n = [f.add_node(x, 0.0) for x in (0.0, 1.0, 2.0)]
    for a, b in ((n[0], n[1]), (n[1], n[2])):
        f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=3)
    f.support(n[0])
    f.support(n[1])
    cantilever = np.concatenate(
        [bending_omega(cantilever_roots(12), 1.0), [np.pi * C_BAR / 2, 3 * np.pi * C_BAR / 2]]
    )
    expected = np.sort(np.concatenate([clamped_clamped_spectrum(1.0, 1e9), cantilever]))
    expected = expected[expected < 20000.0]
    assert rel(ex.exact_frequencies(f, len(expected)), expected).max() < 1e-10


@pytest.mark.parametrize("inertia_ratio", [0.0, 0.05])
@pytest.mark.parametrize("mass_ratio", [0.5, 2.0])
def test_tip_mass_cantilever_matches_the_closed_form(mass_ratio, inertia_ratio):
    """A 2 m straight cantilever with tip mass M = alpha rho S L and rotary inertia
    J = b rho S L^3 (Laura et al. 1974), and its first axial mode (mu tan mu = 1 / alpha)."""
    L = 2.0
    m_beam = RHO * S * L
    robot = straight(2, tip_mass=mass_ratio * m_beam, tip_inertia=inertia_ratio * m_beam * L**2)
    a, b = mass_ratio, inertia_ratio

    def bending(x):
        s, c, sh, ch = np.sin(x), np.cos(x), np.sinh(x), np.cosh(x)
        return (
            1
            + c * ch
            + x * a * (c * sh - s * ch)
            - x**3 * b * (s * ch + c * sh)
            + x**4 * a * b * (1 - c * ch)
        )

    grid = np.linspace(0.05, 12.0, 4000)
    g = bending(grid)
    lam = [brentq(bending, grid[i], grid[i + 1]) for i in np.flatnonzero(g[:-1] * g[1:] < 0)]
    mu = brentq(lambda x: x * np.tan(x) - 1 / a, 1e-9, np.pi / 2 - 1e-12)
    expected = np.sort(np.concatenate([bending_omega(np.array(lam[:4]), L), [mu * C_BAR / L]]))
    expected = expected[expected < bending_omega(lam[3], L) * 1.0001]
    omega = ex.exact_frequencies(robot, n_modes=len(expected))
    assert rel(omega, expected).max() < 1e-10
    assert omega[0] < bending_omega(cantilever_roots(1), L)[0]  # a payload lowers omega_1


# ----------------------------------------------------------------- rigid-body modes


@pytest.mark.parametrize("element", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize(("base", "n_rigid"), [("clamped", 0), ("pinned", 1), ("free", 3)])
def test_rigid_body_modes_are_counted_and_reported_as_zero(base, n_rigid, element):
    robot = fa.paper_manipulator(base=base, tip_mass=0.4, tip_inertia=0.01, hub_inertia=0.02)
    omega = ex.exact_frequencies(robot, n_modes=n_rigid + 3, element=element)
    assert (omega[:n_rigid] == 0.0).all()
    assert (omega[n_rigid:] > 1.0).all()
    assert ex.eigenvalue_count(robot, 1e-3 * omega[n_rigid], element) == n_rigid
    fem = fa.modal(robot, elements_per_arm=40, n_modes=n_rigid + 3, element=element).omega
    assert rel(fem[n_rigid:], omega[n_rigid:]).max() < 1e-5
    assert (fem[n_rigid:] >= omega[n_rigid:] * (1 - 1e-9)).all()


def test_free_robot_frequencies_do_not_depend_on_orientation():
    w1 = ex.exact_frequencies(fa.paper_manipulator(base="free"), 6)
    w2 = ex.exact_frequencies(
        fa.paper_manipulator(base="free", joint_angles_deg=(160.0, -15.0)), 6
    )
    assert (w1[:3] == 0).all() and (w2[:3] == 0).all()
    assert rel(w2[3:], w1[3:]).max() < 1e-11


# ----------------------------------------------------------------- the FEM against the exact


def test_paper_configuration_exact_frequencies():
    """The exact Euler-Bernoulli frequencies of Table I's robot (clamped, 45 / -15 deg), which
    the 21-node FEM (39.2578, 236.528, 683.553 rad/s) overestimates slightly."""
    omega = ex.exact_frequencies(fa.paper_manipulator(), 6)
    fem21 = fa.modal(fa.paper_manipulator(), nodes=21).omega
    np.testing.assert_allclose(
        omega, [39.257823, 236.52765, 683.54150, 1294.9029, 2214.5509, 3125.8900], rtol=2e-7
    )
    assert (fem21 > omega).all()
    assert rel(fem21, omega).max() < 5e-4


def test_fine_fem_agrees_with_the_exact_solution():
    """200 elements per arm: agreement to 5e-7 (not 1e-8). Two limits, both measured in
    notebooks/08_verification.ipynb: round-off in the FEM eigensolution grows like h^-4 (the
    condition number of K) and is ~1e-7 on omega_1 here; and the linear axial interpolation
    of the frame element converges only as h^2, ~7e-8 on omega_6 here."""
    exact = ex.exact_frequencies(fa.paper_manipulator(), 6)
    fem = fa.modal(fa.paper_manipulator(), elements_per_arm=200, n_modes=6).omega
    assert rel(fem, exact).max() < 5e-7


def test_fine_fem_solved_without_round_off_agrees_to_1e_8():
    """The same 200-element FEM solved by fa.sweep (exact Cholesky factors in cantilever
    coordinates, ~1e-12) agrees with the exact solution to 1e-8 on omega_1..5; omega_6 is held
    at 1e-7 by the h^2 axial discretization error, not by round-off."""
    robot = fa.paper_manipulator()
    exact = ex.exact_frequencies(robot, 6)
    fem = fa.sweep(robot, [robot.joint_angles_deg], elements_per_arm=200, n_modes=6)[0]
    err = rel(fem, exact)
    assert (fem > exact).all()
    assert err[:5].max() < 1e-8
    assert err[5] < 1e-7


def test_fem_converges_from_above_at_order_four_then_two():
    """Rayleigh-Ritz: the conforming FEM with consistent mass lies above the exact solution and
    falls with every refinement. On omega_1..3 the error ratio for h -> h/2 is about 16
    (order 4, Hermite cubics); on omega_6, which moves the arms axially, the linear axial
    shape functions (order 2) take over on fine meshes."""
    robot = fa.paper_manipulator()
    exact = ex.exact_frequencies(robot, 6)
    n = [2, 4, 8, 16, 32, 64, 128]
    err = np.array([fa.modal(robot, elements_per_arm=k, method="sparse").omega - exact for k in n])
    rel_err = err / exact
    assert (rel_err[:4] > 0).all()
    assert (np.diff(rel_err[:4], axis=0) < 0).all()
    with np.errstate(invalid="ignore"):  # omega_1 is at round-off by 32 elements
        order = np.log2(rel_err[:-1] / rel_err[1:])
    assert (np.abs(order[1:3, :3] - 4.0) < 0.15).all()  # 4 -> 8 -> 16 elements, modes 1-3
    assert 1.8 < order[-1, 5] < 2.6  # 64 -> 128 elements, mode 6: order 2 appears
    assert order[1, 5] > 3.3  # ... though on coarse meshes it still looked like order 4


def test_straight_cantilever_fem_is_order_four_on_bending():
    """With no kink, bending and axial motion decouple: the bending modes converge at order 4
    all the way to round-off."""
    exact = bending_omega(cantilever_roots(3), 2.0)
    e = [rel(fa.modal(straight(2), elements_per_arm=k, n_modes=3).omega, exact) for k in (4, 8)]
    order = np.log2(e[0] / e[1])
    assert (np.abs(order - 4.0) < 0.25).all()


def test_three_arm_robot_and_portal_frame_against_fine_fem():
    robot = fa.Manipulator((ARM, fa.Arm(0.6, E, RHO, S, 2 * I), ARM), (20.0, 70.0, -110.0))
    f = fa.Frame()
    n = [f.add_node(x, y) for x, y in ((0, 0), (0, 1.5), (2, 1.5), (2, 0))]
    for a, b in zip(n[:-1], n[1:], strict=True):
        f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=30)
    f.support(n[0])
    f.support(n[3], theta=False)  # pinned right column
    f.add_mass(n[2], 1.5, 0.01)
    for model, kw in ((robot, {"elements_per_arm": 30}), (f, {})):
        exact = ex.exact_frequencies(model, 6)
        fem = fa.modal(model, n_modes=6, **kw).omega
        assert rel(fem, exact).max() < 1e-5
        assert (fem >= exact * (1 - 1e-9)).all()


@settings(max_examples=15, deadline=None)
@given(
    theta1=st.floats(-180, 180),
    theta2=st.floats(-170, 170),
    l1=st.floats(0.5, 1.5),
    l2=st.floats(0.5, 1.5),
    element=st.sampled_from(["euler-bernoulli", "timoshenko"]),
)
def test_fine_fem_is_above_and_close_to_exact_for_random_robots(theta1, theta2, l1, l2, element):
    arms = (fa.Arm(l1, E, RHO, S, I), fa.Arm(l2, E, RHO, S, I))
    robot = fa.Manipulator(arms, (theta1, theta2))
    exact = ex.exact_frequencies(robot, 4, element=element)
    fem = fa.modal(robot, elements_per_arm=16, n_modes=4, method="sparse", element=element)
    assert (fem.omega >= exact * (1 - 1e-8)).all()
    assert rel(fem.omega, exact).max() < 2e-4


# ----------------------------------------------------------------- the modal() and CLI entries


def test_modal_method_exact_ignores_the_mesh_size():
    w_coarse = fa.modal(fa.paper_manipulator(), nodes=3, n_modes=6, method="exact")
    w_fine = fa.modal(fa.paper_manipulator(), elements_per_arm=50, n_modes=6, method="exact")
    assert w_coarse.modes.shape == (9, 6) and w_fine.nodal(0).shape == (101, 3)
    np.testing.assert_array_equal(w_coarse.omega, w_fine.omega)  # members from frame nodes


def test_modal_method_exact_timoshenko():
    w = fa.modal(fa.paper_manipulator(), n_modes=4, method="exact", element="timoshenko")
    ref = ex.exact_frequencies(fa.paper_manipulator(), 4, element="timoshenko")
    np.testing.assert_array_equal(w.omega, ref)
    eb = ex.exact_frequencies(fa.paper_manipulator(), 4)
    assert (ref < eb).all() and rel(ref, eb).max() < 0.01  # shear softens, slightly


def test_cli_method_exact_json(capsys):
    assert main(["modal", "--method", "exact", "--json", "--base", "pinned"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "exact"
    assert out["omega_rad_s"][0] == 0.0
    np.testing.assert_allclose(
        out["omega_rad_s"][1:], ex.exact_frequencies(fa.paper_manipulator(base="pinned"), 6)[1:]
    )


def test_convergence_table_labels_regimes_and_measures_order_four():
    """On 4, 8, 16 elements per arm the errors are far above round-off and fall at order ~4;
    on 512 elements per arm omega_1 is lost in round-off (the spread of the shifted solves
    exceeds the error), and the table says so rather than reporting a spurious order."""
    table = ex.convergence_table(fa.paper_manipulator(), [4, 8, 16, 512], n_modes=3)
    coarse = table[table.elements_per_arm <= 16]
    assert (coarse.regime == "discretization").all()
    assert (coarse.rel_error > 0).all()
    order = ex.observed_order(table, (4, 16))
    assert (np.abs(order - 4.0) < 0.15).all()
    fine = table[(table.elements_per_arm == 512) & (table["mode"] == 1)]
    assert (fine.regime == "round-off").all()
    local = ex.local_orders(table)
    assert np.isnan(local.loc["16->512", 1])


def simply_supported_beam(length, elements=1, kappa=5.0 / 6.0):
    """A single member on a pin (u, v fixed) and a roller (v fixed): both rotations free."""
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(0.0, length)  # vertical, to exercise T(beta)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=elements, shear_coefficient=kappa)
    f.support(a, True, True, False)
    f.support(b, True, False, False)  # global u is the transverse direction here
    return f


def test_exact_simply_supported_beam_matches_the_closed_form():
    """(n pi / L)^2 sqrt(E I / (rho S)) in bending and (2n - 1) pi c / (2 L) axially."""
    L = 1.3
    bending = (np.arange(1, 15) * np.pi / L) ** 2 * np.sqrt(E * I / (RHO * S))
    axial = (2 * np.arange(1, 4) - 1) * np.pi * C_BAR / (2 * L)
    expected = np.sort(np.concatenate([bending, axial]))[:15]
    assert rel(ex.exact_frequencies(simply_supported_beam(L), 15), expected).max() < 1e-10


def test_timoshenko_element_converges_to_the_simply_supported_closed_form():
    """A stubby beam, L / r = 10. With rotary inertia only (kappa -> infinity) the FEM
    converges at order 4, like the Hermite cubics; with shear, at order 2: the
    interdependent-interpolation element has a constant shear strain in each element, while
    the shear force of a vibrating beam varies along it."""
    L = 10 * np.sqrt(I / S)
    for kappa, expected_order in ((1e9, 4.0), (5.0 / 6.0, 2.0)):
        closed = ex.simply_supported_timoshenko(E, RHO, S, I, L, 1, 0.33, kappa)
        err = np.array(
            [
                fa.modal(
                    simply_supported_beam(L, n, kappa), n_modes=1, element="timoshenko"
                ).omega[0]
                / closed
                - 1
                for n in (8, 16, 32)
            ]
        )
        assert (err > 0).all()
        order = np.log2(err[:-1] / err[1:])
        assert (np.abs(order - expected_order) < 0.15).all()
        assert err[-1] < 1e-4


def test_roots_near_a_pole_are_re_solved_with_another_cut(monkeypatch):
    """Uncut, a cantilever's high modes sit within 1e-11 of its own clamped-clamped poles;
    exact_frequencies notices (pole_distance) and re-solves them with the next cut."""
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(1.0, 0.0)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I)
    f.support(a)
    uncut = ex.exact_frame(fa.mesh_model(f), split=1)
    w = ex.natural_frequencies(uncut, 12)
    assert min(ex.pole_distance(uncut, x) for x in w) < 1e-9
    monkeypatch.setattr(ex, "SPLIT_FRACTIONS", (1, (2.0 - np.sqrt(2.0),)))
    expected = np.sort(
        np.concatenate(
            [bending_omega(cantilever_roots(12), 1.0), np.array([1, 3]) * np.pi * C_BAR / 2]
        )
    )[:12]
    assert rel(ex.exact_frequencies(f, 12), expected).max() < 1e-10


# ----------------------------------------------------------------- exact Timoshenko


@pytest.mark.parametrize("length", [0.05, 1.0])
def test_timoshenko_dynamic_stiffness_taylor_terms_are_the_fem_element(length):
    """D(0) is the interdependent-interpolation stiffness and -dD/d omega^2 at 0 its consistent
    mass (Friedman and Kosmatka 1993): the element is the exact static solution, so its
    consistent mass is the first Taylor term. A stubby piece (phi = 4.6) and a slender one."""
    G = E / (2 * 1.33)
    ks = 5 / 6 * G * S
    bend = np.ix_([1, 2, 4, 5], [1, 2, 4, 5])
    k = el.timoshenko_stiffness(E, G, S, I, length)[bend]
    m = el.timoshenko_mass(RHO, S, I, length, el.shear_parameter(E, G, S, I, length))[bend]
    d0 = ex.timoshenko_bending_dynamic_stiffness(E, ks, RHO, S, I, length, 0.0)
    np.testing.assert_allclose(d0, k, rtol=0, atol=1e-11 * np.abs(k).max())
    w = 1e-3 * ex.timoshenko_clamped_bound(E, ks, RHO, S, I, length)
    d1, d2 = (
        ex.timoshenko_bending_dynamic_stiffness(E, ks, RHO, S, I, length, x) for x in (w, 2 * w)
    )
    slope = (4 * (d1 - k) / w**2 - (d2 - k) / (2 * w) ** 2) / 3
    np.testing.assert_allclose(slope, -m, rtol=0, atol=1e-6 * np.abs(m).max())


def test_exact_timoshenko_simply_supported_beam_matches_the_closed_form():
    """L / r = 10, every frequency below 3e5 rad/s (under the second spectrum, which starts at
    sqrt(kappa G S / (rho I)) = 3.3e5 rad/s): the flexural closed form and the bar's."""
    L = 10 * np.sqrt(I / S)
    flexural = [ex.simply_supported_timoshenko(E, RHO, S, I, L, n) for n in range(1, 12)]
    axial = (2 * np.arange(1, 6) - 1) * np.pi * C_BAR / (2 * L)
    expected = np.sort(np.concatenate([flexural, axial]))
    expected = expected[expected < 3e5]
    omega = ex.exact_frequencies(simply_supported_beam(L), len(expected), element="timoshenko")
    assert rel(omega, expected).max() < 1e-10


def test_timoshenko_fem_converges_to_the_exact_timoshenko_solution_from_above():
    robot = fa.paper_manipulator()
    exact = ex.exact_frequencies(robot, 6, element="timoshenko")
    err = np.array(
        [
            fa.modal(robot, elements_per_arm=n, element="timoshenko", method="sparse").omega
            / exact
            - 1
            for n in (20, 40, 80)
        ]
    )
    assert (err > 0).all()
    order = np.log2(err[:-1] / err[1:])
    assert (np.abs(order[:, 2:] - 2.1) < 0.15).all()  # modes 3-6: order 2 (shear strain)
    assert err[-1].max() < 1e-5


def test_exact_timoshenko_clamped_clamped_member_and_the_bound():
    """Both ends clamped: the frequencies come from the nodes between the pieces alone.
    A stubby 0.2 m member (L / r = 23); the FEM is above and close, and the bound of
    timoshenko_clamped_bound is indeed below the first frequency."""
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(0.2, 0.0)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=64)
    f.support(a)
    f.support(b)
    exact = ex.exact_frequencies(f, 4, element="timoshenko")
    fem = fa.modal(f, n_modes=4, element="timoshenko", method="sparse").omega
    assert (fem >= exact).all() and rel(fem, exact).max() < 1e-3  # order 2
    bound = ex.timoshenko_clamped_bound(E, 5 / 6 * E / 2.66 * S, RHO, S, I, 0.2)
    assert 0.3 * exact[0] < bound < exact[0]


@settings(max_examples=8, deadline=None)
@given(
    angles=st.lists(st.floats(0, 360), min_size=3, max_size=3),
    lengths=st.lists(st.floats(0.4, 1.2), min_size=3, max_size=3),
    pin=st.booleans(),
    payload=st.floats(0.0, 2.0),
)
def test_star_frames_exact_against_fine_fem(angles, lengths, pin, payload):
    """Three members meeting at one free node (a T or Y junction), the far ends clamped or
    pinned, a payload with rotary inertia at the junction: both theories, the FEM with 24
    elements per member above and close to the exact solution (the tolerances are the FEM's:
    its axial modes converge at order 2, and so do its Timoshenko bending modes)."""
    f = fa.Frame()
    hub = f.add_node(0.0, 0.0)
    for ang, length in zip(angles, lengths, strict=True):
        t = np.radians(ang)
        end = f.add_node(length * np.cos(t), length * np.sin(t))
        f.add_member(hub, end, E=E, rho=RHO, area=S, inertia=I, elements=24)
        f.support(end, True, True, not pin)
    f.add_mass(hub, payload, 0.01 * payload)
    for element, tol in (("euler-bernoulli", 1e-4), ("timoshenko", 1e-3)):
        exact = ex.exact_frequencies(f, 5, element=element)
        fem = fa.modal(f, n_modes=5, element=element, method="sparse").omega
        assert (fem >= exact * (1 - 1e-8)).all()
        assert rel(fem, exact).max() < tol


# ----------------------------------------------------------------- exact mode shapes


def test_exact_mode_shapes_of_the_cantilever_are_the_closed_form():
    """v(x) = cosh bx - cos bx - s (sinh bx - sin bx), s = (cosh bL + cos bL) / (sinh bL +
    sin bL) (Blevins Table 8-1), theta = v', at the 17 nodes of a 2 m arm at 30 deg, and unit
    modal mass rho S int v^2 dx = 1."""
    L, beta = 2.0, np.radians(30.0)
    robot = fa.Manipulator((fa.Arm(L, E, RHO, S, I),), (30.0,))
    result = fa.modal(robot, elements_per_arm=16, n_modes=3, method="exact")
    x = np.linspace(0.0, L, 17)
    for n, bl in enumerate(cantilever_roots(3)):
        b = bl / L
        s = (np.cosh(bl) + np.cos(bl)) / (np.sinh(bl) + np.sin(bl))
        v = np.cosh(b * x) - np.cos(b * x) - s * (np.sinh(b * x) - np.sin(b * x))
        theta = b * (np.sinh(b * x) + np.sin(b * x) - s * (np.cosh(b * x) - np.cos(b * x)))
        nodal = result.nodal(n)
        v_fem = -np.sin(beta) * nodal[:, 0] + np.cos(beta) * nodal[:, 1]
        u_fem = np.cos(beta) * nodal[:, 0] + np.sin(beta) * nodal[:, 1]
        xx = np.linspace(0.0, L, 200001)
        vv = np.cosh(b * xx) - np.cos(b * xx) - s * (np.sinh(b * xx) - np.sin(b * xx))
        scale = 1.0 / np.sqrt(RHO * S * np.trapezoid(vv**2, xx))  # unit modal mass
        scale *= np.sign(v_fem[np.argmax(np.abs(v_fem))] / v[np.argmax(np.abs(v))])
        np.testing.assert_allclose(v_fem, scale * v, rtol=0, atol=1e-7 * np.abs(v_fem).max())
        np.testing.assert_allclose(
            nodal[:, 2], scale * theta, rtol=0, atol=1e-7 * abs(scale) * b * 2
        )
        assert np.abs(u_fem).max() < 1e-12 * np.abs(v_fem).max()


@pytest.mark.parametrize("element", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("base", ["clamped", "pinned", "free"])
def test_exact_mode_shapes_match_the_fine_fem_modes(base, element):
    """Paper's robot with a payload: the exact modes at the nodes of a 40-element-per-arm mesh
    against the FEM's (same signs), orthonormal in the FEM's mass to the FEM's accuracy; the
    rigid-body modes (pinned, free) are annihilated by K."""
    robot = fa.paper_manipulator(base=base, tip_mass=0.3, tip_inertia=0.01, hub_inertia=0.02)
    n_rigid = {"clamped": 0, "pinned": 1, "free": 3}[base]
    ex_res = fa.modal(
        robot, elements_per_arm=40, n_modes=n_rigid + 4, method="exact", element=element
    )
    fem = fa.modal(robot, elements_per_arm=40, n_modes=n_rigid + 4, element=element)
    q, M, K = ex_res.modes, fem.M, fem.K
    assert np.abs(q.T @ M @ q - np.eye(q.shape[1])).max() < 5e-4
    rigid, flexible = q[:, :n_rigid], q[:, n_rigid:]
    if n_rigid:
        assert np.abs(K @ rigid).max() <= 1e-9 * np.abs(K @ flexible).max()
    diff = np.abs(flexible - fem.modes[:, n_rigid:]).max(axis=0) / np.abs(flexible).max(axis=0)
    assert diff.max() < 5e-4


def test_double_roots_get_two_independent_exact_modes():
    """Two collinear members clamped at every node: each member's clamped-clamped modes, twice;
    the two shapes of a double root are mass-orthogonal and each lives on one member."""
    w = ex.exact_frequencies(clamped_clamped_frame(2, clamp_inner=True), 2)
    assert w[0] == pytest.approx(w[1], rel=1e-12)
    f2 = fa.Frame()
    ids = [f2.add_node(x, 0.0) for x in (0.0, 1.0, 2.0)]
    for a, b in zip(ids[:-1], ids[1:], strict=True):
        f2.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=20)
    for k in ids:
        f2.support(k)
    mesh = fa.mesh_model(f2)
    q = ex.mode_shapes(mesh, w)
    fem = fa.modal(f2, n_modes=2)
    gram = q.T @ fem.M @ q
    assert np.abs(gram - np.eye(2)).max() < 1e-4  # two independent, orthonormal shapes
    K, M = fa.apply_boundary_conditions(fem.K, fem.M, mesh)
    free = mesh.free_dofs
    residual = K @ q[free] - w**2 * (M @ q[free])
    assert (np.linalg.norm(residual, axis=0) < 1e-4 * np.linalg.norm(K @ q[free], axis=0)).all()
