"""The readings of Table II (flexarm/references/readings.py): each variant builder does what
its name says, the general QZ solve reproduces flexarm on the correct model, and no reading
reproduces a column of the paper's Table II."""

import numpy as np
import pytest
import scipy.linalg as la

import flexarm as fa
from flexarm import elements as el
from flexarm.mesh import mesh_model
from flexarm.paper import readings as rd
from flexarm.paper.table2 import read_paper_table2

E, RHO, S, I, L = 71e9, 2710.0, 0.0012, 9e-8, 0.25


def by_name():
    return {r.name: r for r in rd.readings()}


def test_printed_stiffness_differs_from_eq2_only_at_row6_col2():
    printed = rd.printed_stiffness(E, S, I, L)[0]
    correct = el.stiffness(E, S, I, L)
    diff = np.argwhere(~np.isclose(printed, correct, rtol=1e-14, atol=0))
    assert diff.tolist() == [[5, 1]]
    assert printed[5, 1] == pytest.approx(6 * L)
    assert correct[5, 1] == pytest.approx(6 * E * I / L**2)


def test_printed_mass_row6_is_the_literal_reading_and_indefinite():
    c = RHO * S * L / 420
    printed = rd.printed_mass(RHO, S, L)[0]
    correct = el.consistent_mass(RHO, S, L)
    np.testing.assert_allclose(printed[:5], correct[:5], rtol=1e-14)
    np.testing.assert_allclose(
        printed[5], c * np.array([0, -13 * L - 3 * L**2, 0, -22 * L, 4 * L**2, 0])
    )
    sym = 0.5 * (printed + printed.T)
    assert la.eigvalsh(sym).min() < 0 < la.eigvalsh(correct).min()


def test_lumped_mass_keeps_the_element_mass_and_has_no_rotary_inertia():
    m = rd.lumped_mass(RHO, S, L)
    assert np.trace(m) == pytest.approx(2 * RHO * S * L)
    assert m[2, 2] == m[5, 5] == 0.0
    assert np.count_nonzero(m - np.diag(np.diag(m))) == 0


def test_general_qz_solve_reproduces_flexarm_on_the_correct_model():
    """QZ ignores the symmetry, so its lowest eigenvalue carries the round-off of the whole
    pencil (axial stiffness ~1e8 times the bending one): measured 2e-9 (21 nodes) and 3e-8
    (arms of 10 m) relative, hence rtol 1e-7 here and below."""
    for nodes in (9, 21):
        ours = fa.modal(fa.paper_manipulator(), nodes=nodes, n_modes=4, method="eigh").omega
        spec = rd.solve(mesh_model(fa.paper_manipulator(), nodes=nodes), n_modes=4)
        np.testing.assert_allclose(spec.omega, ours, rtol=1e-7)
        assert spec.n_discarded == 0


def test_frequencies_keeps_rigid_modes_as_zero_and_drops_complex_and_infinite_ones():
    rot = np.array([[0.0, -1.0], [1.0, 0.0]])  # eigenvalues +-i
    K = la.block_diag(rot, np.diag([0.0, 4.0, 9.0]))
    M = np.diag([1.0, 1.0, 1.0, 1.0, 0.0])  # the last eigenvalue is infinite
    spec = rd.frequencies(K, M, 5)
    np.testing.assert_allclose(spec.omega, [0.0, 2.0])
    assert spec.n_discarded == 3


def test_element_length_equal_to_arm_length_is_a_robot_of_longer_arms():
    """Every element built with L = 1 m is exactly a robot whose arms are n_e metres long
    (the same element matrices, in the same directions)."""
    for n_e in (4, 10):
        spec = by_name()["element length = arm length"].compute(2 * n_e + 1, 3)
        base = fa.paper_manipulator()
        longer = [fa.Arm(float(n_e), a.E, a.rho, a.area, a.inertia) for a in base.arms]
        robot = fa.Manipulator(longer, base.joint_angles_deg)
        ours = fa.modal(robot, elements_per_arm=n_e, n_modes=3, method="eigh").omega
        np.testing.assert_allclose(spec.omega, ours, rtol=1e-7)


@pytest.mark.parametrize(
    ("name", "factor"),
    [
        ("reported in Hz", 1 / (2 * np.pi)),
        ("Hz taken as rad/s", 2 * np.pi),
        ("E in MPa", np.sqrt(1e-6)),  # K scales with E: omega with sqrt(E)
        ("E in GPa", np.sqrt(1e-9)),
        ("density in g/cm^3", np.sqrt(1e3)),  # M scales with rho
        ("density per length", np.sqrt(S)),
    ],
)
def test_exact_scalings(name, factor):
    ref = by_name()["as described"].compute(21, 3).omega
    np.testing.assert_allclose(by_name()[name].compute(21, 3).omega, factor * ref, rtol=1e-8)


def test_inertia_slip_scales_the_bending_modes_with_sqrt_of_inertia():
    """The low modes are bending modes: omega ~ sqrt(E I), the axial stiffness barely enters."""
    ref = by_name()["as described"].compute(21, 3).omega
    np.testing.assert_allclose(by_name()["I = 9e-10"].compute(21, 3).omega, 0.1 * ref, rtol=1e-4)


def test_eq11_without_mass_gives_the_eigenvalues_of_k():
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    K, _ = fa.apply_boundary_conditions(*fa.global_matrices(mesh), mesh)
    expected = np.sqrt(la.eigvalsh(K.toarray())[:3])
    np.testing.assert_allclose(
        by_name()["Eq. 11 without M"].compute(9, 3).omega, expected, rtol=1e-9
    )


def test_out_of_plane_reading_uses_the_other_inertia_of_the_same_rectangle():
    """I_out = h b^3 / 12 = 1.6e-7 m^4: (1.6e-7 / 9e-8)^(1/2) = 4/3 on the bending modes."""
    ref = by_name()["as described"].compute(21, 3).omega
    out = by_name()["out-of-plane (flexarm, I = 1.6e-7)"].compute(21, 3).omega
    np.testing.assert_allclose(out, ref * 4 / 3, rtol=2e-2)


def test_closest_column_of_the_paper_itself():
    paper = read_paper_table2()
    for column in paper.columns:
        found = rd.closest_column(paper[column].to_numpy(), paper)
        assert found["closest"] == column
        assert found["mean_abs_log"] == 0.0


def test_no_reading_reproduces_a_column_of_table2():
    """The conclusion of notebook 09, as a test: the nearest any reading comes to a whole
    column (three modes) is a mean |log ratio| above 0.9, i.e. typically a factor 2.5 off.
    (Single values can coincide: 'arm length in Ke only' gives 7.488 rad/s for mode 2 of the
    21-node mesh, next to the paper's 7.49, while its modes 1 and 3 are 1.24 and 21.7.)"""
    df = rd.table2_readings()
    assert len(df) == 2 * len(rd.readings())
    finite = df[np.isfinite(df.mean_abs_log)]
    assert finite.mean_abs_log.min() > 0.9
    rel = finite[["rel1", "rel2", "rel3"]].abs()
    assert not (rel < 0.05).all(axis=1).any()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [(dict(stiffness="wrong"), "stiffness must be"), (dict(mass="heavy"), "mass must be")],
)
def test_solve_rejects_unknown_options(kwargs, match):
    with pytest.raises(ValueError, match=match):
        rd.solve(mesh_model(fa.paper_manipulator(), nodes=9), **kwargs)


def test_every_erratum_check_holds_for_flexarm():
    table = rd.errata_table()
    assert len(table) == len(rd.ERRATA) >= 12
    assert set(table["flexarm corrected"]) == {True, "n/a"}
    assert (table["flexarm corrected"] == "n/a").sum() == 1  # the equation numbering


def test_erratum_checks_measure_the_printed_form_too():
    """The Eq. 7 check would fail with T instead of T^T (nodes 1.41 m off), and Eq. 11
    without M gives another first frequency (14.47 instead of 39.26 rad/s)."""
    eq7 = rd.ERRATA[[e.key for e in rd.ERRATA].index("eq7")].check()
    assert eq7["max |node - (r_1 + T R)| (m)"] == pytest.approx(np.sqrt(2))
    eq11 = rd.check_erratum("eq11")
    assert eq11["omega_1 of q'' + K q = 0 (rad/s)"] == "14.475"
    with pytest.raises(ValueError, match="key must be one of"):
        rd.check_erratum("eq99")


def test_nearest_values_and_the_chance_yardstick():
    table = rd.table2_readings()
    near = rd.nearest_values(table)
    assert len(near) == 9  # three columns of three modes
    assert np.all(np.isfinite(near.rel))
    rates = [rd.coincidence_rate(table, g) for g in (0.0, 0.01, 0.05, 10.0)]
    assert rates[0] < 1e-3 and rates[-1] == 1.0
    assert rates == sorted(rates)
