"""The readings of Table II (flexarm/paper/readings.py) and the errata checks
(flexarm/paper/errata.py): each variant builder does what its name says, the general QZ solve
reproduces flexarm on the correct model (point masses included), no reading reproduces a
column of the paper's Table II, and every erratum check measures something that could fail."""

import dataclasses

import numpy as np
import pytest
import scipy.linalg as la
from shared import RHO, E, I, S

import flexarm as fa
from flexarm import elements as el
from flexarm.mesh import mesh_model
from flexarm.study.paper import errata as er
from flexarm.study.paper import readings as rd
from flexarm.study.paper.table2 import read_paper_table2

L = 0.25  # one element of the 9-node mesh (m)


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


def test_readings_keep_the_point_masses_of_the_mesh():
    """A payload and a hub inertia (pinned base) are in every reading's M: the general solve
    reproduces fa.modal of the loaded robot, and the mass variants differ from the consistent
    one by the element matrices only."""
    robot = dataclasses.replace(
        fa.paper_manipulator(base="pinned"), tip_mass=0.5, tip_inertia=1e-3, hub_inertia=2e-3
    )
    mesh = mesh_model(robot, nodes=9)
    ours = fa.modal(robot, nodes=9, n_modes=4, method="eigh").omega
    np.testing.assert_allclose(rd.solve(mesh, n_modes=4).omega[1:], ours[1:], rtol=1e-7)
    assert rd.solve(mesh, n_modes=4).omega[0] == ours[0] == 0.0
    np.testing.assert_allclose(rd.solve_model(robot, 9, 4).omega, rd.solve(mesh, n_modes=4).omega)
    free = mesh.free_dofs
    K, M = rd.pencil(mesh, mass="lumped")
    K0, _ = fa.apply_boundary_conditions(*fa.global_matrices(mesh), mesh)
    payload = fa.assembly.point_mass_matrix(mesh).tocsr()[free][:, free].toarray()
    assert np.trace(payload) == pytest.approx(2 * 0.5 + 1e-3 + 2e-3)
    lumped = rd.lumped_mass(mesh.rho, mesh.area, mesh.length)
    bare = fa.assemble(mesh, el.to_global(lumped, mesh.beta))[free][:, free]
    np.testing.assert_allclose((M - bare).toarray(), payload, atol=1e-15)
    assert (K != K0).nnz == 0


def test_frequencies_checks_the_rigid_count_of_the_supports():
    """Given the supports' count, that many least eigenvalues are 0 only if they are zeros."""
    K, M = np.diag([0.0, 4.0, 9.0]), np.eye(3)
    spec = rd.frequencies(K, M, 3, n_rigid=1)
    assert spec.omega.tolist() == [0.0, 2.0, 3.0] and spec.n_zero == 1
    with pytest.raises(fa.SolverCheckError, match="2 rigid-body mode"):
        rd.frequencies(K, M, 3, n_rigid=2)


def test_frequencies_keeps_rigid_modes_as_zero_and_drops_complex_and_infinite_ones():
    rot = np.array([[0.0, -1.0], [1.0, 0.0]])  # eigenvalues +-i
    K = la.block_diag(rot, np.diag([0.0, 4.0, 9.0]))
    M = np.diag([1.0, 1.0, 1.0, 1.0, 0.0])  # the last eigenvalue is infinite
    spec = rd.frequencies(K, M, 5)  # no rigid count: the round-off zero is reported as 0
    np.testing.assert_allclose(spec.omega, [0.0, 2.0])
    assert spec.n_discarded == 3
    assert rd.frequencies(K, M, 5, n_rigid=1).omega.tolist() == spec.omega.tolist()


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


def test_clamped_reading_has_no_rigid_mode_even_below_round_off():
    """I = 9e-16 m^4 puts omega_1^2 ~ 1.5e-5 next to an axial 3e10: below 1e-13 of the largest
    eigenvalue, yet not a rigid-body mode of the clamped robot (the supports leave none), so it
    is reported as computed (QZ round-off ~1e-3 here) and never as 0."""
    ref = by_name()["as described"].compute(21, 3).omega
    spec = by_name()["I in cm^4"].compute(21, 3)
    assert spec.n_zero == 0
    np.testing.assert_allclose(spec.omega, 1e-4 * ref, rtol=1e-2)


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
    [
        (dict(stiffness="wrong"), "stiffness must be"),
        (dict(mass="heavy"), "mass must be"),
        (dict(element_length="node"), "element_length must be"),
    ],
)
def test_solve_rejects_unknown_options(kwargs, match):
    with pytest.raises(ValueError, match=match):
        rd.solve(mesh_model(fa.paper_manipulator(), nodes=9), **kwargs)


def test_every_erratum_check_holds_for_flexarm():
    table = er.errata_table()
    assert len(table) == len(er.ERRATA) >= 11
    assert "eq18" not in table.index  # a convention, not a misprint
    assert set(table["flexarm corrected"]) == {True, "n/a"}
    assert (table["flexarm corrected"] == "n/a").sum() == 1  # the equation numbering


def test_erratum_checks_measure_the_printed_form_too():
    """The Eq. 7 check would fail with T instead of T^T (nodes 1.41 m off), and Eq. 11
    without M gives another first frequency (14.47 instead of 39.26 rad/s)."""
    eq7 = er.ERRATA[[e.key for e in er.ERRATA].index("eq7")].check()
    assert eq7["max |node - (r_1 + T R)| (m)"] == pytest.approx(np.sqrt(2))
    eq11 = er.check_erratum("eq11")
    assert eq11["omega_1 of q'' + K q = 0 (rad/s)"] == "14.475"
    with pytest.raises(ValueError, match="key must be one of"):
        er.check_erratum("eq99")


def _check(key):
    return er.ERRATA[[e.key for e in er.ERRATA].index(key)].check()


def test_eq18_is_a_valid_convention_cholesky_in_reverse_order():
    """K = L^T L with L lower triangular exists: L = J C^T J with J K J = C C^T (issue 11).
    On a random SPD matrix too, and it is not the plain Cholesky factor."""
    eq18 = er.CONVENTIONS[0].check()
    assert eq18["holds"] and eq18["L lower triangular"]
    assert eq18["max |L^T L - K| / max |K|, L lower (reverse order)"] < 1e-15
    rng = np.random.default_rng(11)
    A = rng.standard_normal((7, 7))
    K = A @ A.T + 7 * np.eye(7)
    J = np.eye(7)[::-1]
    L = J @ np.linalg.cholesky(J @ K @ J).T @ J
    assert np.array_equal(L, np.tril(L)) and np.allclose(L.T @ L, K, rtol=1e-13, atol=0)
    assert not np.allclose(L, np.linalg.cholesky(K))  # K = C C^T is another factor


def test_eq10_check_measures_the_mesh_geometry():
    """The element angles come from the node coordinates; with Eq. 10 misread as
    beta_2 = theta_2 (-15 deg instead of 30 deg) the tip would be 2 sin(22.5 deg) m away."""
    eq10 = _check("eq10")
    assert eq10["max |beta - (theta_1, theta_1 + theta_2)| (rad)"] < 1e-15
    assert eq10["|tip - (r_2 + L (cos b_2, sin b_2))| (m)"] < 1e-15
    misread = eq10["|tip - (r_2 + L (cos th_2, sin th_2))| (m)"]
    assert misread == pytest.approx(2 * np.sin(np.radians(22.5)))


def test_modes_ordered_by_frequency_have_ever_more_sign_changes():
    """Modes 1..4 of both Table II meshes: 0, 1, 2, 3 sign changes of the bending deflection;
    a mode swapped out of frequency order would break the sequence."""
    for nodes in (9, 21):
        r = fa.modal(fa.paper_manipulator(), nodes=nodes, n_modes=4)
        changes = [er.bending_sign_changes(r.mesh, r.modes[:, k]) for k in range(4)]
        assert changes == [0, 1, 2, 3]
    assert er.check_erratum("table2")["sign changes of v, flexarm modes 1-3"] == "0, 1, 2"
    flags = [v for k, v in _check("table2").items() if k.startswith("paper")]
    assert flags == [False, False, False]  # no column of Table II is ascending


def test_twenty_node_mesh_of_two_arms_is_refused():
    twenty = _check("twenty")
    assert "2*n + 1" in twenty["mesh_model(nodes=20) refused"]
    assert twenty["elements of the 21-node mesh"] == twenty["nodes the clamp leaves free"] == 20


def test_nearest_values_and_the_chance_yardstick():
    table = rd.table2_readings()
    near = rd.nearest_values(table)
    assert len(near) == 9  # three columns of three modes
    assert np.all(np.isfinite(near.rel))
    rates = [rd.coincidence_rate(table, g) for g in (0.0, 0.01, 0.05, 10.0)]
    assert rates[0] < 1e-3 and rates[-1] == 1.0
    assert rates == sorted(rates)
