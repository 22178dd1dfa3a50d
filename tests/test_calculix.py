"""CalculiX (ccx 2.20) as the 3-D stand-in for the paper's "Abaqus Software" column.

Without ccx the deck writer, the parsers and the cache are still checked; the runs are skipped.

Tolerance of the ccx comparisons, measured (see the numbers in the test docstrings): the coarse
test mesh (20 flexarm elements, 2 B32R per element, 0.1 s per run) is 0.2-0.3 % stiffer than a
4x finer CalculiX mesh, and the converged 3-D model (C3D20R bricks joined by rigid knots at the
clamp and the joint, with Poisson coupling) is 0.06-0.2 % stiffer than flexarm's converged
Timoshenko beam. CalculiX must therefore lie ABOVE flexarm and within 0.6 % of it; Euler-
Bernoulli vs Timoshenko (0.02 % for mode 1) is below what this comparison can resolve.
"""

import shutil

import numpy as np
import pandas as pd
import pytest

import flexarm as fa
from flexarm import study
from flexarm.mesh import mesh_model
from flexarm.references import calculix as cx
from flexarm.study.paper import calculix_cache as cc
from flexarm.study.verification.timoshenko_effects import with_arms

needs_ccx = pytest.mark.skipif(
    not cx.available(), reason="CalculiX not on PATH: apt-get install calculix-ccx"
)
TOL = 0.006  # relative, see the module docstring


def keyword_block(deck, keyword):
    """Data lines following the first line that starts with ``keyword``."""
    lines = deck.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith(keyword))
    block = []
    for line in lines[start + 1 :]:
        if line.startswith("*"):
            break
        block.append(line)
    return block


def flexarm_reference(robot, n_modes=4):
    """flexarm's converged Timoshenko frequencies (40 elements per arm)."""
    return fa.modal(robot, elements_per_arm=40, n_modes=n_modes, element="timoshenko").omega


def out_of_plane(robot):
    """The same robot with the out-of-plane inertia h b^3 / 12 in place of I."""
    h, b = cx.rectangle(robot.arms[0].area, robot.arms[0].inertia)
    return with_arms(robot, inertia=h * b**3 / 12)


# --- deck structure -------------------------------------------------------------------------


def test_rectangle_has_table1_area_and_both_inertias():
    h, b = cx.rectangle(0.0012, 9e-8)
    assert b * h == pytest.approx(0.0012)
    assert b * h**3 / 12 == pytest.approx(9e-8)  # in-plane (X-Y) bending
    assert h * b**3 / 12 == pytest.approx(1.6e-7)  # out-of-plane bending


@pytest.mark.parametrize("refine", [1, 3])
def test_deck_has_one_node_per_beam_node_and_three_nodes_per_b32_element(refine):
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    deck = cx.write_deck(mesh, 6, refine=refine)
    nodes = keyword_block(deck, "*NODE")
    assert len(nodes) == mesh.n_nodes + (2 * refine - 1) * mesh.n_elements
    xyz = np.array([[float(v) for v in line.split(",")[1:]] for line in nodes])
    np.testing.assert_allclose(xyz[: mesh.n_nodes, :2], mesh.coords, rtol=1e-14)
    assert np.all(xyz[:, 2] == 0.0)
    elements = np.array(
        [[int(v) for v in line.split(",")] for line in keyword_block(deck, "*ELEMENT")]
    )
    assert elements.shape == (mesh.n_elements * refine, 4)
    a, m, b = (xyz[elements[:, k] - 1] for k in (1, 2, 3))
    np.testing.assert_allclose(m, (a + b) / 2, atol=1e-14)  # mid-nodes in the middle
    lengths = np.linalg.norm(b - a, axis=1)
    np.testing.assert_allclose(lengths, 0.25 / refine)


def test_deck_section_material_and_frequency_step():
    deck = cx.write_deck(mesh_model(fa.paper_manipulator(), nodes=9), 7)
    assert "*BEAM SECTION, ELSET=E1, MATERIAL=M1, SECTION=RECT" in deck
    width, height = map(float, keyword_block(deck, "*BEAM SECTION")[0].split(","))
    assert (width, height) == pytest.approx((0.04, 0.03))  # 1-axis = Z: out-of-plane width
    assert keyword_block(deck, "*BEAM SECTION")[1] == "0.0, 0.0, 1.0"
    assert keyword_block(deck, "*ELASTIC") == ["71000000000, 0.33"]
    assert keyword_block(deck, "*DENSITY") == ["2710"]
    assert keyword_block(deck, "*FREQUENCY") == ["7"]
    assert keyword_block(deck, "*NODE FILE") == ["U"]
    assert deck.rstrip().endswith("*END STEP")


@pytest.mark.parametrize(
    ("base", "planar", "expected"),
    [
        ("clamped", False, ["1, 1, 6"]),
        ("clamped", True, ["1, 1, 6", "NALL, 3, 3"]),
        ("pinned", False, ["1, 1, 1", "1, 2, 2", "1, 3, 5"]),  # rotation about Z free
        ("free", True, ["NALL, 3, 3"]),
    ],
)
def test_deck_supports(base, planar, expected):
    deck = cx.write_deck(mesh_model(fa.paper_manipulator(base=base), nodes=9), 4, planar=planar)
    assert keyword_block(deck, "*BOUNDARY") == expected


def test_free_non_planar_deck_has_no_boundary():
    deck = cx.write_deck(mesh_model(fa.paper_manipulator(base="free"), nodes=9), 4)
    assert "*BOUNDARY" not in deck


def test_point_mass_becomes_a_mass_element_and_rotary_inertia_is_refused():
    mesh = mesh_model(fa.paper_manipulator(tip_mass=0.5), nodes=9)
    deck = cx.write_deck(mesh, 4)
    assert keyword_block(deck, "*ELEMENT, TYPE=MASS") == [f"9, {mesh.n_nodes}"]
    assert keyword_block(deck, "*MASS") == ["0.5"]
    with pytest.raises(ValueError, match="no rotary inertia"):
        cx.write_deck(mesh_model(fa.paper_manipulator(tip_mass=0.5, tip_inertia=1e-3), nodes=9), 4)
    with pytest.raises(ValueError, match="planar=True cannot be combined with point masses"):
        cx.write_deck(mesh, 4, planar=True)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(n_modes=0), "n_modes must be"),
        (dict(refine=0), "refine must be"),
        (dict(element_type="B33"), "element_type must be one of"),
    ],
)
def test_deck_arguments_are_validated(kwargs, match):
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    with pytest.raises(ValueError, match=match):
        cx.write_deck(mesh, **(dict(n_modes=4) | kwargs))


# --- parsers and the cache -----------------------------------------------------------------


def test_parser_reads_the_stored_dat_sample_and_matches_the_cache():
    dat = (study.REFERENCE / "calculix_paper_9nodes.dat").read_text()
    table = cx.parse_eigenvalues(dat)
    assert table["mode"].tolist() == list(range(1, cc.PAPER_MODES + 1))
    np.testing.assert_allclose(table.omega_rad_s**2, table.eigenvalue, rtol=2e-6)
    np.testing.assert_allclose(table.freq_hz * 2 * np.pi, table.omega_rad_s, rtol=2e-6)
    assert np.all(np.diff(table.eigenvalue) > 0)
    cached = pd.read_csv(cc.PAPER_CACHE)
    cached = cached[cached.run == "9nodes"]
    np.testing.assert_allclose(cached.omega_rad_s, table.omega_rad_s, rtol=1e-6)


def test_parser_rejects_text_without_eigenvalues():
    with pytest.raises(ValueError, match="no 'E I G E N V A L U E"):
        cx.parse_eigenvalues("nothing here\n")


def test_frd_parser_reads_fixed_width_fields_and_z_fractions():
    frd = "\n".join(
        [
            " -4  DISP        4    1",
            " -1         1 1.00000E+00-2.00000E+00 0.00000E+00",
            " -1         2 3.00000E+00 0.00000E+00 1.00000E-03",
            " -3",
            " -4  DISP        4    1",
            " -1         1 0.00000E+00 0.00000E+00-4.00000E+00",
            " -1         2 0.00000E+00 1.00000E+00 2.00000E+00",
            " -3",
        ]
    )
    modes = cx.parse_frd_displacements(frd)
    np.testing.assert_array_equal(modes[0], [[1, -2, 0], [3, 0, 1e-3]])
    np.testing.assert_allclose(cx.z_fractions(modes), [1e-6 / 14.000001, 20 / 21])


def test_cache_labels_and_the_paper_numbers_are_not_in_it():
    """The cache holds the 3-D model's in- and out-of-plane modes. Its lowest frequencies are
    39.8 (in-plane) and 52.5 rad/s (out-of-plane) for the 9-node mesh, 39.3 for the finest:
    every one is more than 2.7 times the largest of Table II's Abaqus column (14.03, 7.74,
    7.10 rad/s)."""
    df = cc.paper_results(recompute=False)
    assert set(df.run) == {label for label, *_ in cc.PAPER_RUNS}
    for label, sub in df.groupby("run"):
        assert np.all(np.diff(sub.omega_rad_s) > 0), label
        kinds = set(sub.kind)
        assert kinds == {"in-plane", "out-of-plane"}, label
    planar = df[df.planar]
    assert planar[planar.kind == "out-of-plane"].z_fraction.between(0.3, 0.4).all()  # torsion
    assert df.omega_rad_s.min() > 2.7 * 14.03


# --- runs (need ccx) -----------------------------------------------------------------------


@needs_ccx
def test_in_plane_modes_of_the_paper_robot_agree_with_flexarm_timoshenko():
    """Measured (21 nodes, refine=2): 39.366, 237.03, 683.67 rad/s against flexarm's converged
    Timoshenko 39.251, 236.23, 681.48: +0.29, +0.34, +0.32 %."""
    robot = fa.paper_manipulator()
    res = cx.run(cx.write_deck(mesh_model(robot, nodes=21), 8, refine=2))
    ours = flexarm_reference(robot, 3)
    rel = res.omega("in-plane")[:3] / ours - 1
    assert np.all(rel > 0)
    assert np.all(rel < TOL)


@needs_ccx
def test_planar_restraint_keeps_the_in_plane_modes_and_removes_out_of_plane_bending():
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    full = cx.run(cx.write_deck(mesh, 8))
    planar = cx.run(cx.write_deck(mesh, 4, planar=True))
    assert planar.modes.kind.tolist() == ["in-plane"] * 4
    np.testing.assert_allclose(planar.omega(), full.omega("in-plane")[:4], rtol=1e-6)
    assert full.modes.kind.tolist()[:4] == ["in-plane", "out-of-plane"] * 2


@needs_ccx
def test_refining_the_calculix_mesh_moves_it_towards_flexarm():
    robot = fa.paper_manipulator()
    coarse, fine = (
        cx.run(cx.write_deck(mesh_model(robot, nodes=9), 3, planar=True, refine=r)).omega()
        for r in (1, 2)
    )
    ours = flexarm_reference(robot, 3)
    assert np.all(coarse > fine)
    assert np.all(fine > ours)


@needs_ccx
def test_out_of_plane_bending_of_a_straight_robot_matches_flexarm_with_the_other_inertia():
    """theta2 = 0: a straight 2 m cantilever, whose out-of-plane bending is uncoupled from
    torsion, so flexarm with I = h b^3 / 12 = 1.6e-7 m^4 is the right beam model. Measured
    (21 nodes, refine=2): 52.048, 325.63, 909.30 rad/s against 51.935, 324.85, 906.76."""
    robot = fa.paper_manipulator(joint_angles_deg=(45.0, 0.0))
    res = cx.run(cx.write_deck(mesh_model(robot, nodes=21), 10, refine=2))
    bending = res.modes[res.modes.z_fraction > 0.9].omega_rad_s.to_numpy()[:3]
    ours = flexarm_reference(out_of_plane(robot), 3)
    rel = bending / ours - 1
    assert np.all(rel > 0)
    assert np.all(rel < TOL)
    torsion = res.modes[res.modes.z_fraction.between(0.3, 0.4)]
    assert len(torsion) >= 1  # the section's torsion mode is found and not mistaken


@needs_ccx
def test_kinked_robot_out_of_plane_modes_are_not_plain_bending():
    """At theta2 = -15 deg bending couples with torsion at the joint, so flexarm's planar model
    with the out-of-plane inertia is NOT a valid reference there: its second out-of-plane
    frequency (converged 314.65 rad/s) is 2.6 % above CalculiX's (converged 306.66), far
    outside the 0.6 % of the straight robot."""
    robot = fa.paper_manipulator()
    res = cx.run(cx.write_deck(mesh_model(robot, nodes=21), 8, refine=2))
    ours = flexarm_reference(out_of_plane(robot), 2)
    rel = res.omega("out-of-plane")[:2] / ours - 1
    assert rel[1] < -0.02


@needs_ccx
@pytest.mark.parametrize(
    "overrides", [dict(base="pinned"), dict(tip_mass=0.5)], ids=["pinned", "tip_mass"]
)
def test_method_calculix_through_modal(overrides):
    """Pinned: one rigid rotation about Z, then the flexible modes; a tip mass: translational
    MASS element. Both within the tolerance of flexarm's Timoshenko model."""
    robot = fa.paper_manipulator(**overrides)
    r = fa.modal(robot, nodes=21, n_modes=4, method="calculix")
    assert r.modes is None
    ours = flexarm_reference(robot, 4)
    flexible = ours > 1.0
    assert np.all(r.omega[~flexible] < 0.05)
    rel = r.omega[flexible][:2] / ours[flexible][:2] - 1
    assert np.all((rel > 0) & (rel < 2 * TOL))  # refine=1 (the "calculix" default): coarser


@needs_ccx
def test_fresh_runs_reproduce_the_cache():
    cached = cc.paper_results(recompute=False)
    for label, nodes, refine, planar in cc.PAPER_RUNS[:2]:
        mesh = mesh_model(fa.paper_manipulator(), nodes=nodes)
        fresh = cx.run(cx.write_deck(mesh, cc.PAPER_MODES, planar=planar, refine=refine))
        old = cached[cached.run == label]
        np.testing.assert_allclose(fresh.omega(), old.omega_rad_s, rtol=1e-6)
        assert fresh.modes.kind.tolist() == old.kind.tolist()


@needs_ccx
def test_a_failing_deck_reports_the_ccx_output():
    with pytest.raises(RuntimeError, match="ccx failed"):
        cx.run("*HEADING\nbroken\n*STEP\n*FREQUENCY\n3\n*END STEP\n")


def test_missing_ccx_names_the_package(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert not cx.available()
    with pytest.raises(FileNotFoundError, match="apt-get install calculix-ccx"):
        cx.run("*HEADING\n")
    cached = cc.paper_results()  # without ccx: the cache, as stored
    assert len(cached) == len(cc.PAPER_RUNS) * cc.PAPER_MODES


def test_summary_lists_the_lowest_modes_of_each_run_and_kind():
    table = cc.summary(cc.paper_results(recompute=False), 3)
    assert len(table) == 2 * len(cc.PAPER_RUNS)
    first = table.loc[("21nodes", "in-plane")]
    assert first.omega1 == pytest.approx(39.48, abs=0.01)
    assert table.loc[("21nodes", "out-of-plane")].omega1 == pytest.approx(52.20, abs=0.01)


def test_b31_deck_has_two_nodes_per_element_and_no_mid_nodes():
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    deck = cx.write_deck(mesh, 4, refine=2, element_type="B31")
    assert len(keyword_block(deck, "*NODE")) == mesh.n_nodes + mesh.n_elements
    rows = [line.split(",") for line in keyword_block(deck, "*ELEMENT, TYPE=B31")]
    assert len(rows) == 2 * mesh.n_elements and {len(r) for r in rows} == {3}


@needs_ccx
def test_linear_b31_beams_converge_to_the_same_in_plane_modes():
    """B31 (expanded to C3D8I bricks), 20 elements per arm. Measured: 39.260, 236.62, 683.59
    rad/s against flexarm's Timoshenko 39.251, 236.23, 681.48 (+0.02, +0.16, +0.31 %); at 40
    per arm +0.003, +0.04, +0.12 %: B31 converges closer to beam theory than B32R (whose
    4x-refined limit stays about 0.1 % above), so part of the B32R gap is its 3-D expansion,
    not physics."""
    robot = fa.paper_manipulator()
    res = cx.run(cx.write_deck(mesh_model(robot, nodes=41), 6, planar=True, element_type="B31"))
    rel = res.omega()[:3] / flexarm_reference(robot, 3) - 1
    assert np.all((rel > 0) & (rel < 0.005))
