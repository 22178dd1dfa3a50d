"""The figure and table helpers of notebooks 02-09: each drawn or tabulated value is the input
(or what flexarm computes for it), and each check measures the physics it claims to."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from shared import within_estimates

import flexarm as fa
from flexarm.assembly import element_matrices
from flexarm.references import frame_stiffness
from flexarm.study import DOF_LABELS, plotting, wide_display
from flexarm.study import figures as study_figures
from flexarm.study.paper import figure9, reading_tables, table2
from flexarm.study.verification import (
    assembly_checks,
    convergence,
    eigen_checks,
    modal_assurance,
    peer_codes,
    timoshenko_effects,
)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def robot():
    return fa.paper_manipulator()


@pytest.fixture(scope="module")
def conv(robot):
    return convergence.convergence_table(robot, [2, 4, 8], n_modes=3)


# --- notebook 02: assembly ------------------------------------------------------------------


def test_assembly_checks_hold_on_the_9_node_mesh(robot):
    mesh = fa.mesh_model(robot, nodes=9)
    ke, me = element_matrices(mesh)
    diffs = assembly_checks.boolean_vs_scatter(mesh, ke, me)
    assert list(diffs.index) == ["K: Boolean vs scatter", "M: Boolean vs scatter"]
    assert diffs.max() < 1e-14
    K, M = fa.assemble(mesh, ke), fa.assemble(mesh, me)
    # max |K - 1.01 K| / max |K| = 0.01 by hand; and the measure is relative to its 2nd argument
    assert assembly_checks.relative_difference(1.01 * K, K) == pytest.approx(0.01, rel=1e-12)
    assert assembly_checks.relative_difference(K, 2.0 * K) == pytest.approx(0.5, rel=1e-12)
    rigid = assembly_checks.rigid_body_checks(mesh, K, M, robot.total_mass)
    # a rigid translation carries the whole mass; rigid motions store no energy
    assert rigid["r_x^T M r_x (kg)"] == pytest.approx(robot.total_mass, rel=1e-13)
    assert rigid["r_y^T M r_y (kg)"] == pytest.approx(robot.total_mass, rel=1e-13)
    assert rigid["max |K r| / max |K|"] < 1e-12


def test_support_table_counts_the_rigid_motions_each_base_leaves():
    table = assembly_checks.support_table(45.0, -15.0, 5)
    assert table["free DOF"].tolist() == [12, 13, 15]  # 5 nodes x 3 DOF, less the support
    assert table["zero eigenvalues of K"].tolist() == [0, 1, 3]
    assert (table["min eigenvalue of M"] > 0).all()


# --- notebook 03: eigenproblem --------------------------------------------------------------


def test_reduction_residuals_and_shift_study(robot):
    mesh = fa.mesh_model(robot, nodes=9)
    K, M = (A.toarray() for A in fa.apply_boundary_conditions(*fa.global_matrices(mesh), mesh))
    C, H = fa.eigen.cholesky_reduction(K, M)
    checks = eigen_checks.reduction_residuals(K, C, H)
    assert checks["||C C^T - K|| / ||K||"] < 1e-14
    assert checks["C is lower triangular"] == 0
    assert eigen_checks.small_value(0.0) == "0"
    assert eigen_checks.small_value(1e-15) == "< 1e-14"
    assert eigen_checks.small_value(3e-3) == "3.0e-03"
    pinned = fa.paper_manipulator(base="pinned")
    shifted = eigen_checks.shift_study(pinned, 9, 3, alphas=(1e4,))
    assert list(shifted) == ["auto", "alpha = 1e+04", "eigh (no shift)"]
    elastic = np.array([r.omega[1:] for r in shifted.values()])
    assert np.allclose(elastic, elastic[0], rtol=1e-9)  # Eq. 24: the shift changes nothing
    column = eigen_checks.omega_column(shifted["auto"])
    assert column[0] == "≈ 0"  # the rigid rotation about the pin
    assert column[1] == f"{shifted['auto'].omega[1]:.4f}"


# --- notebook 04: Table II ------------------------------------------------------------------


def test_table2_errors_are_the_relative_errors_to_the_exact_column():
    exact = np.array([10.0, 20.0, 30.0])
    t = pd.DataFrame(
        {
            "flexarm 21 nodes": exact * (1 + np.array([1e-8, 1e-6, 1e-5])),
            "exact": exact,
            "opensees (21 nodes)": exact * (1 + np.array([1e-8, 1e-6, 1e-5])),
            "paper 9 nodes": exact / 3,
        },
        index=pd.RangeIndex(1, 4, name="mode"),
    )
    err = table2.table2_errors(t, ["paper 9 nodes"])
    assert err["21 nodes, mode 1"] == pytest.approx(1e-8, rel=1e-6)
    assert err["21 nodes, mode 3"] == pytest.approx(1e-5, rel=1e-6)
    assert err["opensees"] == 0.0
    assert err["printed"] == pytest.approx(2 / 3)
    assert "calculix" not in err
    text = table2.table2_findings(0.0012, 5.3e-8, 2.5, 39.0, (2.53, 96.7))
    assert "0.12%" in text and "5e-8" in text and "2.5 times" in text and "2.5 to 97 times" in text


def test_table2_errors_leave_a_rigid_mode_out_and_report_it():
    """A pinned base: mode 1 is 0 in every computed column, so it has no relative error."""
    exact = np.array([0.0, 20.0, 30.0])
    t = pd.DataFrame(
        {
            "flexarm 21 nodes": exact * (1 + 1e-6),
            "exact": exact,
            "opensees (21 nodes)": exact * (1 + 1e-6),
            "paper 9 nodes": np.array([15.0, 15.0, 15.0]),
        },
        index=pd.RangeIndex(1, 4, name="mode"),
    )
    err = table2.table2_errors(t, ["paper 9 nodes"])
    assert np.isnan(err["21 nodes, mode 1"]) and err["21 nodes, mode 3"] == pytest.approx(1e-6)
    assert err["opensees"] == 0.0 and err["rigid"] == 0.0
    assert err["printed"] == pytest.approx(0.25)
    t.loc[1, "opensees (21 nodes)"] = 1e-3
    assert table2.table2_errors(t, ["paper 9 nodes"])["rigid"] == 1e-3


# --- notebook 07: Figure 9, static ----------------------------------------------------------


def test_sag_components_split_a_known_sag_across_and_along_the_arm():
    theta1 = np.array([0.0, 90.0])
    rigid = 2.0 * np.column_stack([np.cos(np.radians(theta1)), np.sin(np.radians(theta1))])
    sag = np.array([[0.0, -0.01], [0.0, 0.003]])  # across at 0 deg, along at 90 deg
    radial, across = figure9.sag_components(theta1, rigid, sag)
    assert np.allclose(radial, [0.0, 0.003], atol=1e-15)
    assert np.allclose(across, [-0.01, 0.0], atol=1e-15)
    table = figure9.sag_table(theta1, sag, radial, across)
    assert table.index.name == "theta1 (deg)"
    assert np.allclose(table["sag y (mm)"], [-10.0, 3.0])
    assert np.allclose(table["along the arm (mm)"], [0.0, 3.0])
    text = figure9.figure9_static_summary(
        0.0, 21, 38.96, np.array([-0.0025, 0.0025]), 90, 270, 0.009985, 1e-7, 2.8486e-5
    )
    assert "38.96 rad/s" in text and "-0.25%" in text and "9.985 mm" in text
    assert "0.028 mm shorter" in text


def test_centreline_excess_is_the_cantilevers_foreshortening():
    """The horizontal 2 m cantilever under its weight: the drawn centreline's excess length is
    int w'^2/2 = w^2 L^7 / 112 EI^2 (the slope of Gere and Timoshenko, Appendix G, case 1),
    to the next term of sqrt(1 + w'^2) - 1 (-w'^4/8: relative size w'(L)^2/4) and the
    polyline's own discretization (201 against 801 points)."""
    robot = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0))
    arm = robot.arms[0]
    w, EI = arm.rho * arm.area * 9.81, arm.E * arm.inertia
    want = figure9.cantilever_foreshortening(w, 2.0, EI)
    mesh, q = fa.statics.gravity_deflection(robot, nodes=21, gravity=9.81)
    got, finer = figure9.centreline_excess(mesh, q), figure9.centreline_excess(mesh, q, 801)
    fourth_order = (w * 2.0**3 / (6 * EI)) ** 2 / 4
    assert within_estimates(got, want, fourth_order, abs(got - finer) / want) <= 1


# --- notebook 08a: convergence --------------------------------------------------------------


def test_exact_table_and_wittrick_williams_figure(robot):
    robots = {b: fa.paper_manipulator(base=b) for b in ("clamped", "pinned")}
    exact = convergence.exact_table(robots, 3)
    assert exact["pinned"].iloc[0] < 1e-6 < 1 < exact["pinned"].iloc[1]  # one rigid mode
    assert np.allclose(exact["clamped"], fa.modal(robot, n_modes=3, method="exact").omega)
    frame = frame_stiffness.exact_frame(fa.mesh_model(robot, elements_per_arm=1), split=1)
    w = np.linspace(1.0, 800.0, 50)
    fig = study_figures.wittrick_williams_figure(frame, w, exact["clamped"])
    ax = fig.axes[0]
    J = ax.lines[0].get_ydata()
    assert np.array_equal(ax.lines[0].get_xdata(), w)
    # J(omega) counts the exact roots below omega
    assert np.array_equal(J, [np.sum(exact["clamped"].to_numpy() < x) for x in w])


def test_convergence_tables_and_figure(robot, conv):
    table = convergence.rounded_table(conv)
    assert list(table.columns) == [
        "elements_per_arm",
        "mode",
        "omega_exact",
        "rel_error",
        "regime",
    ]
    resolved = table.regime == "discretization"
    assert (table.rel_error[resolved] > 0).all()  # Rayleigh-Ritz: above the exact frequency
    order = convergence.observed_order(conv, (2, 8))
    fig = study_figures.convergence_figure(conv, order, (2, 8))
    first = fig.axes[0].lines[0]
    mode1 = conv[(conv["mode"] == 1) & (conv.regime == "discretization")]
    assert np.array_equal(first.get_xdata(), mode1.elements_per_arm)
    # drawn to 1e-2 decades (study_figures: round-off-proof pixels), i.e. within 2.3 %
    assert np.allclose(first.get_ydata(), mode1.rel_error.abs(), rtol=0.024, atol=0)
    assert not np.array_equal(first.get_ydata(), mode1.rel_error.abs())
    text = convergence.exact_findings(conv.omega_exact[:6], [1e-9, 1e-6], (2, 8), order, 16, 64)
    assert "order (measured" in text and "16 elements per arm" in text


def test_axial_variants_recover_the_hermite_order(robot):
    variants = convergence.axial_variants(robot, (45.0, -15.0))
    stiff = variants["kinked, axial wave x10"].arms[0]
    arm = robot.arms[0]
    assert stiff.rho * stiff.area == pytest.approx(arm.rho * arm.area)  # same rho S
    assert np.sqrt(stiff.E / stiff.rho) == pytest.approx(10 * np.sqrt(arm.E / arm.rho))
    orders = convergence.variant_orders({"straight": variants["straight arms"]}, (4, 8, 16), 3)
    assert np.allclose(orders.to_numpy(), 4, atol=0.2)


def test_shape_table_and_mode_figure(robot):
    exact = fa.modal(robot, nodes=9, n_modes=3, method="exact")
    fem = fa.modal(robot, nodes=9, n_modes=3)
    mac = modal_assurance.mac(exact.modes, fem.modes, fem.M)
    diff = modal_assurance.max_nodal_difference(exact.modes, fem.modes)
    shown = modal_assurance.shape_table(mac, diff)
    assert shown["max nodal difference"].tolist() == [f"{d:.1e}" for d in diff]
    fig = study_figures.exact_vs_fem_modes(exact, fem)
    assert len(fig.axes) == 3
    assert fig.axes[0].get_title().endswith(f"{exact.omega[0]:.2f} rad/s")
    assert fig.axes[0].get_legend().texts[-1].get_text() == "FEM, 9 nodes"
    # the drawn nodes are the FEM mode's nodal u, v at the exact mode's scale (10 % of the arm)
    for k, ax in enumerate(fig.axes):
        scale = plotting.mode_scale(exact.mesh, exact.modes[:, k])
        want = fem.mesh.coords + scale * fem.nodal(k)[:, :2]
        nodes = ax.lines[-1]
        np.testing.assert_allclose(nodes.get_xdata(), want[:, 0], rtol=0, atol=1e-15)
        np.testing.assert_allclose(nodes.get_ydata(), want[:, 1], rtol=0, atol=1e-15)


# --- notebook 08b: Timoshenko and peer codes ------------------------------------------------


def test_timoshenko_tables_and_figure(robot):
    t = timoshenko_effects.timoshenko_table(robot, 3, 8)
    eb, timo = t["Euler-Bernoulli exact"], t["Timoshenko exact"]
    assert (timo < eb).all()  # shear and rotary inertia soften the arm
    assert (t["rotary inertia only"] < eb).all() and (t["rotary inertia only"] > timo).all()
    assert np.allclose(t["Timoshenko change (%)"], 100 * (timo / eb - 1))
    slender = timoshenko_effects.slenderness_table(robot, [10, 100], 3)
    gap = slender["1 - ratio"]
    assert 0 < gap.loc[100] < gap.loc[10]  # the theories meet as the arms get slender
    fig = study_figures.slenderness_figure(slender, 115.0, anchor_at=100)
    line = fig.axes[0].lines[0]
    assert np.array_equal(line.get_xdata(), slender.index)
    assert np.array_equal(line.get_ydata(), gap)


def test_peer_tables():
    a, b = np.array([1.0, 2.0]), np.array([1.0, 2.0 * (1 + 1e-6)])
    assert peer_codes.agreement(a, b) == ["< 1e-8", "1.0e-06"]
    same_mesh = {"euler-bernoulli": (a, b), "timoshenko": (a, a)}
    table = peer_codes.peer_table(same_mesh)
    assert np.array_equal(table["OpenSees EB"], b) and table.index.name == "mode"
    shown = peer_codes.peer_display(table, same_mesh)
    assert shown["|rel. diff.| Timoshenko"].tolist() == ["< 1e-8", "< 1e-8"]
    ccx = peer_codes.calculix_table(a, a / 2, a, 1.01 * a)
    assert np.allclose(ccx["CalculiX fine / exact EB - 1 (%)"], 1.0)
    assert np.allclose(ccx["CalculiX fine / Timoshenko - 1 (%)"], 102.0)
    text = peer_codes.codes_findings(a, a / 2, 115.0, a, np.array([5.0, 6.0]))
    assert "L/r ≈ 115" in text and "5.0 / 6.0 rad/s" in text


# --- notebook 09: errata --------------------------------------------------------------------


def test_misprint_pairs_and_figure():
    t1 = fa.read_table1()
    pairs = reading_tables.misprint_pairs(t1["E"], t1["rho"], t1["S"], t1["I"], 0.25)
    wrong = [int((~np.isclose(p, c, rtol=1e-12, atol=0)).sum()) for p, c in pairs.values()]
    assert wrong == [1, 5]  # Eq. 2 and Eq. 3: all in the last row
    assert np.array_equal(pairs["Ke (Eq. 2)"][1], fa.stiffness(t1["E"], t1["S"], t1["I"], 0.25))
    fig = study_figures.misprint_figure(pairs, DOF_LABELS)
    image = fig.axes[1].images[0].get_array()
    assert int(image.sum()) == 5 and image[:5].sum() == 0


def test_reading_displays_and_figure():
    table = pd.DataFrame(
        {
            "group": ["model", "model"],
            "reading": ["a", "a"],
            "nodes": [9, 21],
            "description": ["x", "x"],
            "omega1": [10.0, 0.0],
            "omega2": [12.0, 5.0],
            "omega3": [14.0, 7.0],
            "closest": ["paper 9 nodes", None],
            "rel1": [0.5, np.nan],
            "rel2": [-0.25, np.nan],
            "rel3": [0.0, np.nan],
            "mean_abs_log": [np.log(2.0), np.inf],
            "n_discarded": [0, 0],
        }
    )
    shown = reading_tables.readings_display(table)
    assert shown.loc[("a", 9), "factor"] == "2" and shown.loc[("a", 21), "factor"] == "-"
    assert shown.loc[("a", 9), "rel1"] == "+50 %"
    assert shown.loc[("a", 21), "closest"] == "none (omega = 0)"
    factor = np.exp(table.mean_abs_log)
    finite = factor[np.isfinite(factor)]
    summary = reading_tables.factor_summary(table, finite)
    assert summary["finite rows"] == 1 and summary["best factor"] == "2.00"
    assert "15 misprints" in reading_tables.errata_findings(15, 30, finite)
    near = pd.DataFrame({"rel": [0.01], "chance": [0.25], "nearest value": [14.79]})
    assert reading_tables.nearest_display(near).loc[0, "rel"] == "+1.00 %"
    paper = pd.DataFrame({"paper 9 nodes": [7.0, 15.0]})
    fig = study_figures.readings_figure(table, (9, 21), paper)
    ax = fig.axes[0]
    assert ax.get_xscale() == "log"
    first = ax.collections[0].get_offsets()
    assert np.allclose(first[:, 0], [10.0])  # mode 1, 9 nodes
    rigid = ax.collections[3].get_offsets()  # mode 1, 21 nodes: omega = 0 is left out
    assert np.isnan(np.asarray(rigid, dtype=float)[:, 0]).all()
    names = ("display.max_rows", "display.width", "display.max_colwidth")
    before = [pd.get_option(n) for n in names]
    try:
        wide_display(rows=10)
        assert [pd.get_option(n) for n in names] == [10, 200, 90]
    finally:
        for name, value in zip(names, before, strict=True):
            pd.set_option(name, value)
