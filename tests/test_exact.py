"""The exact frequencies of frames (Wittrick-Williams) and the FEM checked against them (the
member's dynamic stiffness: test_dynamic_stiffness.py; the exact mode shapes:
test_exact_modes.py).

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
from shared import ARM, RHO, E, I, S, grid_roots, rel

import flexarm as fa
from flexarm._numerics import shear_modulus
from flexarm.cli import main
from flexarm.references import dynamic_stiffness as ds
from flexarm.references import frame_stiffness as fs
from flexarm.references import wittrick_williams as ww
from flexarm.study.verification.closed_forms import (
    bending_omega,
    cantilever_roots,
    clamped_clamped_roots,
    simply_supported_beam,
    simply_supported_timoshenko,
)

C_BAR = np.sqrt(E / RHO)
#: kappa G S of the Table I section (Timoshenko)
SHEAR = ARM.shear_coefficient * shear_modulus(E, ARM.poisson) * S


def omega_of(lam, length):
    """Euler-Bernoulli ``omega = lambda^2 sqrt(E I / (rho S L^4))`` of the Table I section."""
    return bending_omega(lam, E, I, RHO, S, length)


def straight(n_arms=2, **kw):
    return fa.Manipulator((ARM,) * n_arms, (0.0,) * n_arms, **kw)


# ----------------------------------------------------------------- closed-form structures


@pytest.mark.parametrize(
    "robot", [straight(2), fa.Manipulator((fa.Arm(2.0, E, RHO, S, I),), (37.0,))]
)
def test_straight_cantilever_matches_the_closed_form_to_1e_10(robot):
    """Two collinear 1 m arms (a joint node in the span) or one 2 m arm at 37 deg."""
    omega = ww.exact_frequencies(robot, n_modes=3)
    assert rel(omega, omega_of(cantilever_roots(3), 2.0)).max() < 1e-10


def test_straight_cantilever_spectrum_is_bending_and_axial_merged():
    """All frequencies of the 2 m cantilever below 13000 rad/s: the bending ones and the axial
    (2n - 1) pi c / (2 L), none missed and none counted twice."""
    bending = omega_of(cantilever_roots(12), 2.0)
    axial = (2 * np.arange(1, 3) - 1) * np.pi * C_BAR / 4.0
    expected = np.sort(np.concatenate([bending, axial]))
    expected = expected[expected < 13000.0]
    omega = ww.exact_frequencies(straight(2), n_modes=len(expected))
    assert rel(omega, expected).max() < 1e-10
    assert ww.eigenvalue_count(straight(2), 13000.0) == len(expected)


def test_one_member_cantilever_high_modes():
    """30 modes of a single 1 m cantilever member. Its high bending modes come within
    2 sech(lambda) (1e-7 relative and less) of the member's own clamped-clamped frequencies,
    the poles of K: the test of the member splitting in exact_frame."""
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(0.6, 0.8)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I)
    f.support(a)
    bending = omega_of(cantilever_roots(40), 1.0)
    axial = (2 * np.arange(1, 30) - 1) * np.pi * C_BAR / 2.0
    expected = np.sort(np.concatenate([bending, axial]))[:30]
    assert rel(ww.exact_frequencies(f, 30), expected).max() < 1e-10


@pytest.mark.parametrize("split", [1, 3])
def test_splitting_the_members_changes_no_frequency(split):
    robot = fa.paper_manipulator(base="pinned", tip_mass=0.2)
    mesh = fa.mesh_model(robot, elements_per_arm=1)
    ref = ww.natural_frequencies(fs.exact_frame(mesh, 2), 8)
    other = ww.natural_frequencies(fs.exact_frame(mesh, split=split), 8)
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
    bending = omega_of(clamped_clamped_roots(20), length)
    axial = np.arange(1, 10) * np.pi * C_BAR / length
    w = np.sort(np.concatenate([bending, axial] * multiplicity))
    return w[w < below]


def test_clamped_clamped_member_is_all_j0():
    """No free DOF at all: every frequency comes from J0, the clamped-member count."""
    expected = clamped_clamped_spectrum(1.0, 30000.0)
    omega = ww.exact_frequencies(clamped_clamped_frame(1), n_modes=len(expected))
    assert rel(omega, expected).max() < 1e-11


def test_two_members_clamped_at_every_node_give_double_roots():
    expected = clamped_clamped_spectrum(1.0, 20000.0, multiplicity=2)
    omega = ww.exact_frequencies(clamped_clamped_frame(2, clamp_inner=True), len(expected))
    assert rel(omega, expected).max() < 1e-11


def test_two_member_clamped_clamped_beam_equals_the_2m_beam_above_the_member_poles():
    """Its 3rd and higher modes lie above the members' own clamped frequencies, where J0 > 0."""
    expected = clamped_clamped_spectrum(2.0, 12000.0)
    assert expected[-1] > omega_of(clamped_clamped_roots(1)[0], 1.0)
    omega = ww.exact_frequencies(clamped_clamped_frame(2), n_modes=len(expected))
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
        [omega_of(cantilever_roots(12), 1.0), [np.pi * C_BAR / 2, 3 * np.pi * C_BAR / 2]]
    )
    expected = np.sort(np.concatenate([clamped_clamped_spectrum(1.0, 1e9), cantilever]))
    expected = expected[expected < 20000.0]
    assert rel(ww.exact_frequencies(f, len(expected)), expected).max() < 1e-10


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

    lam = grid_roots(bending, 4)
    mu = brentq(lambda x: x * np.tan(x) - 1 / a, 1e-9, np.pi / 2 - 1e-12)
    expected = np.sort(np.concatenate([omega_of(np.array(lam[:4]), L), [mu * C_BAR / L]]))
    expected = expected[expected < omega_of(lam[3], L) * 1.0001]
    omega = ww.exact_frequencies(robot, n_modes=len(expected))
    assert rel(omega, expected).max() < 1e-10
    assert omega[0] < omega_of(cantilever_roots(1), L)[0]  # a payload lowers omega_1


# ----------------------------------------------------------------- rigid-body modes


@pytest.mark.parametrize("element", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize(("base", "n_rigid"), [("clamped", 0), ("pinned", 1), ("free", 3)])
def test_rigid_body_modes_are_counted_and_reported_as_zero(base, n_rigid, element):
    robot = fa.paper_manipulator(base=base, tip_mass=0.4, tip_inertia=0.01, hub_inertia=0.02)
    omega = ww.exact_frequencies(robot, n_modes=n_rigid + 3, element=element)
    assert (omega[:n_rigid] == 0.0).all()
    assert (omega[n_rigid:] > 1.0).all()
    assert ww.eigenvalue_count(robot, 1e-3 * omega[n_rigid], element) == n_rigid
    fem = fa.modal(robot, elements_per_arm=40, n_modes=n_rigid + 3, element=element).omega
    assert rel(fem[n_rigid:], omega[n_rigid:]).max() < 1e-5
    assert (fem[n_rigid:] >= omega[n_rigid:] * (1 - 1e-9)).all()


def test_free_robot_frequencies_do_not_depend_on_orientation():
    w1 = ww.exact_frequencies(fa.paper_manipulator(base="free"), 6)
    w2 = ww.exact_frequencies(
        fa.paper_manipulator(base="free", joint_angles_deg=(160.0, -15.0)), 6
    )
    assert (w1[:3] == 0).all() and (w2[:3] == 0).all()
    assert rel(w2[3:], w1[3:]).max() < 1e-11


# ----------------------------------------------------------------- the FEM against the exact


def test_paper_configuration_exact_frequencies():
    """The exact Euler-Bernoulli frequencies of Table I's robot (clamped, 45 / -15 deg), which
    the 21-node FEM (39.2578, 236.528, 683.553 rad/s) overestimates slightly."""
    omega = ww.exact_frequencies(fa.paper_manipulator(), 6)
    fem21 = fa.modal(fa.paper_manipulator(), nodes=21).omega
    np.testing.assert_allclose(
        omega, [39.257823, 236.52765, 683.54150, 1294.9029, 2214.5509, 3125.8900], rtol=2e-7
    )
    assert (fem21 > omega).all()
    assert rel(fem21, omega).max() < 5e-4


def test_fine_fem_agrees_with_the_exact_solution():
    """200 elements per arm: agreement to 5e-7 (not 1e-8). Two limits, both measured in
    notebooks/08a_convergence.ipynb: round-off in the FEM eigensolution grows like h^-4 (the
    condition number of K) and is ~1e-7 on omega_1 here; and the linear axial interpolation
    of the frame element converges only as h^2, ~7e-8 on omega_6 here."""
    exact = ww.exact_frequencies(fa.paper_manipulator(), 6)
    fem = fa.modal(fa.paper_manipulator(), elements_per_arm=200, n_modes=6).omega
    assert rel(fem, exact).max() < 5e-7


def test_fine_fem_solved_without_round_off_agrees_to_1e_8():
    """The same 200-element FEM solved by fa.sweep (exact Cholesky factors in cantilever
    coordinates, ~1e-12) agrees with the exact solution to 1e-8 on omega_1..5; omega_6 is held
    at 1e-7 by the h^2 axial discretization error, not by round-off."""
    robot = fa.paper_manipulator()
    exact = ww.exact_frequencies(robot, 6)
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
    exact = ww.exact_frequencies(robot, 6)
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
    """With no kink, bending and axial motion decouple: the bending modes converge to the
    exact solution at order 4 all the way to round-off."""
    exact = ww.exact_frequencies(straight(2), n_modes=3)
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
        exact = ww.exact_frequencies(model, 6)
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
    exact = ww.exact_frequencies(robot, 4, element=element)
    fem = fa.modal(robot, elements_per_arm=16, n_modes=4, method="sparse", element=element)
    assert (fem.omega >= exact * (1 - 1e-8)).all()
    assert rel(fem.omega, exact).max() < 2e-4


# ----------------------------------------------------------------- the modal() and CLI entries


def test_modal_method_exact_ignores_the_mesh_size():
    w_coarse = fa.modal(fa.paper_manipulator(), nodes=3, n_modes=6, method="exact")
    w_fine = fa.modal(fa.paper_manipulator(), elements_per_arm=50, n_modes=6, method="exact")
    assert w_coarse.modes.shape == (9, 6) and w_fine.nodal(0).shape == (101, 3)
    np.testing.assert_array_equal(w_coarse.omega, w_fine.omega)  # members from frame nodes


@pytest.mark.parametrize("nodes", [3, 5, 9])
def test_exact_method_on_a_coarse_mesh_gives_the_free_free_closed_form(nodes):
    """Issue 27: ``modal --base free --method exact --nodes 3`` was refused (the sampled modes'
    rigid share in the coarse mesh's M was taken for a missing rigid mode). The straight free
    robot is a 2 m free-free beam: bending ``cos cosh = 1`` and axial ``n pi c / (2 L)``."""
    result = fa.modal(straight(2, base="free"), nodes=nodes, n_modes=7, method="exact")
    bending = omega_of(clamped_clamped_roots(4), 2.0)  # free-free = clamped-clamped roots
    axial = np.arange(1, 3) * np.pi * C_BAR / 2.0
    expected = np.sort(np.concatenate([bending, axial]))[:4]
    assert result.n_rigid == 3 and (result.omega[:3] == 0.0).all()
    # the root finder's own tolerance (ww.RTOL), a few times over
    assert rel(result.omega[3:], expected).max() < 100 * ww.RTOL


@pytest.mark.parametrize("base", ["pinned", "free"])
def test_exact_method_is_mesh_independent_at_3_5_and_9_nodes(base):
    """The values the issue quotes (free base: omega_4 = 244.87 rad/s), at every mesh, and
    bracketed by the FEM from above (converging as h^4, or h^2 where axial: 40 elements are
    closer than the step from 20 to 40)."""
    robot = fa.paper_manipulator(base=base)
    omega = [fa.modal(robot, nodes=n, n_modes=6, method="exact").omega for n in (3, 5, 9)]
    np.testing.assert_array_equal(omega[0], omega[1])
    np.testing.assert_array_equal(omega[0], omega[2])
    n_rigid = {"pinned": 1, "free": 3}[base]
    fem20, fem40 = (fa.modal(robot, elements_per_arm=n, n_modes=6).omega for n in (20, 40))
    elastic = slice(n_rigid, None)
    assert (omega[0][elastic] < fem40[elastic]).all()
    assert ((fem40 - omega[0])[elastic] < (fem20 - fem40)[elastic]).all()
    if base == "free":
        assert round(float(omega[0][3]), 2) == 244.87


def test_modal_method_exact_timoshenko():
    w = fa.modal(fa.paper_manipulator(), n_modes=4, method="exact", element="timoshenko")
    ref = ww.exact_frequencies(fa.paper_manipulator(), 4, element="timoshenko")
    np.testing.assert_array_equal(w.omega, ref)
    eb = ww.exact_frequencies(fa.paper_manipulator(), 4)
    assert (ref < eb).all() and rel(ref, eb).max() < 0.01  # shear softens, slightly


def test_cli_method_exact_json(capsys):
    assert main(["modal", "--method", "exact", "--json", "--base", "pinned"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "exact"
    assert out["omega_rad_s"][0] == 0.0
    np.testing.assert_allclose(
        out["omega_rad_s"][1:], ww.exact_frequencies(fa.paper_manipulator(base="pinned"), 6)[1:]
    )


def test_exact_simply_supported_beam_matches_the_closed_form():
    """(n pi / L)^2 sqrt(E I / (rho S)) in bending and (2n - 1) pi c / (2 L) axially."""
    L = 1.3
    bending = (np.arange(1, 15) * np.pi / L) ** 2 * np.sqrt(E * I / (RHO * S))
    axial = (2 * np.arange(1, 4) - 1) * np.pi * C_BAR / (2 * L)
    expected = np.sort(np.concatenate([bending, axial]))[:15]
    assert (
        rel(ww.exact_frequencies(simply_supported_beam(ARM, L, vertical=True), 15), expected).max()
        < 1e-10
    )


def test_roots_near_a_pole_are_re_solved_with_another_cut(monkeypatch):
    """Uncut, a cantilever's high modes sit within 1e-11 of its own clamped-clamped poles;
    exact_frequencies notices (pole_distance) and re-solves them with the next cut."""
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(1.0, 0.0)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I)
    f.support(a)
    uncut = fs.exact_frame(fa.mesh_model(f), split=1)
    w = ww.natural_frequencies(uncut, 12)
    assert min(fs.pole_distance(uncut, x) for x in w) < 1e-9
    monkeypatch.setattr(ww, "SPLIT_FRACTIONS", (1, (2.0 - np.sqrt(2.0),)))
    expected = np.sort(
        np.concatenate([omega_of(cantilever_roots(12), 1.0), np.array([1, 3]) * np.pi * C_BAR / 2])
    )[:12]
    assert rel(ww.exact_frequencies(f, 12), expected).max() < 1e-10


# ----------------------------------------------------------------- exact Timoshenko


def test_exact_timoshenko_simply_supported_beam_matches_the_closed_form():
    """L / r = 10, every frequency below 3e5 rad/s (under the second spectrum, which starts at
    sqrt(kappa G S / (rho I)) = 3.3e5 rad/s): the flexural closed form and the bar's."""
    L = 10 * np.sqrt(I / S)
    flexural = [simply_supported_timoshenko(E, RHO, S, I, L, n) for n in range(1, 12)]
    axial = (2 * np.arange(1, 6) - 1) * np.pi * C_BAR / (2 * L)
    expected = np.sort(np.concatenate([flexural, axial]))
    expected = expected[expected < 3e5]
    omega = ww.exact_frequencies(
        simply_supported_beam(ARM, L, vertical=True), len(expected), element="timoshenko"
    )
    assert rel(omega, expected).max() < 1e-10


def test_timoshenko_fem_converges_to_the_exact_timoshenko_solution_from_above():
    robot = fa.paper_manipulator()
    exact = ww.exact_frequencies(robot, 6, element="timoshenko")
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
    exact = ww.exact_frequencies(f, 4, element="timoshenko")
    fem = fa.modal(f, n_modes=4, element="timoshenko", method="sparse").omega
    assert (fem >= exact).all() and rel(fem, exact).max() < 1e-3  # order 2
    bound = ds.timoshenko_clamped_bound(E, SHEAR, RHO, S, I, 0.2)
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
        exact = ww.exact_frequencies(f, 5, element=element)
        fem = fa.modal(f, n_modes=5, element=element, method="sparse").omega
        assert (fem >= exact * (1 - 1e-8)).all()
        assert rel(fem, exact).max() < tol
