"""Out-of-plane bending and torsion (``modal(..., plane="out" | "both")``, issue 21): the grillage
element against its symbolic derivation, closed forms with their sources, the FEM's order of
convergence, CalculiX's 3-D model of the Table I robot, and the merged spectrum."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from shared import ARM, RHO, E, S, rel, run_cli, within_estimates

import flexarm as fa
from flexarm import grillage as gr
from flexarm import sections
from flexarm.mesh import mesh_model
from flexarm.study.verification.symbolic_grillage import grillage_functions

#: Blevins, *Formulas for Natural Frequency and Mode Shape* (1979), Table 8-1: the first root
#: of the clamped-free beam's cos(l) cosh(l) = -1.
LAMBDA1 = 1.8751040687119611
ROBOT = fa.paper_manipulator()
IO, J = ROBOT.arms[0].inertia_out, ROBOT.arms[0].torsion_constant
G = E / (2 * (1 + ROBOT.arms[0].poisson))
IP = ROBOT.arms[0].inertia + IO
CALCULIX = Path(__file__).parents[1] / "data" / "reference" / "calculix_paper.csv"


def straight_bar(beta_deg=30.0, elements=20, length=2.0, **section):
    """A clamped-free straight member at ``beta_deg`` to X, with the Table I section."""
    section = {"inertia_out": IO, "torsion_constant": J, **section}
    f = fa.Frame()
    a = f.add_node(0.0, 0.0)
    c, s = np.cos(np.radians(beta_deg)), np.sin(np.radians(beta_deg))
    b = f.add_node(length * c, length * s)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=ARM.inertia, elements=elements, **section)
    f.support(a)
    return f


def richardson(frame_of, n, k=0, **kw):
    """omega_k on n and 2n elements, and the relative change between them (the error
    estimate of the coarser one, the FEM's discretization error)."""
    coarse = fa.modal(frame_of(elements=n), plane="out", **kw)
    fine = fa.modal(frame_of(elements=2 * n), plane="out", **kw)
    return fine, abs(coarse.omega[k] / fine.omega[k] - 1.0)


# --- section constants ---------------------------------------------------------------------


def test_table1_rectangle_gives_both_inertias():
    width, height = sections.rectangle_of(S, ARM.inertia)  # 0.04 across, 0.03 in the plane
    assert rel(width, 0.04) < 1e-14 and rel(height, 0.03) < 1e-14
    s = sections.rectangle_section(0.04, 0.03)
    assert rel(s["inertia"], 9e-8) < 1e-14  # Table I: b h^3 / 12
    assert rel(s["inertia_out"], 1.6e-7) < 1e-14  # h b^3 / 12
    assert rel(IO, 1.6e-7) < 1e-14 and pytest.approx(s["torsion_constant"], rel=1e-14) == J


@pytest.mark.parametrize("ratio, beta", [(1.0, 0.141), (2.0, 0.229), (10.0, 0.312)])
def test_saint_venant_series_matches_timoshenko_goodier_table(ratio, beta):
    # Timoshenko and Goodier, Theory of Elasticity, 3rd ed., Section 109, table: J = k1 a b^3
    # (printed to three digits)
    assert round(sections.saint_venant_torsion_constant(ratio, 1.0) / ratio, 3) == beta


def test_thin_rectangle_and_tube_limits():
    # a thin strip: J -> a b^3 / 3 (1 - 0.630 b / a) (Timoshenko and Goodier, Section 109)
    got = sections.saint_venant_torsion_constant(100.0, 1.0)
    assert rel(got, 100.0 / 3 * (1 - 0.63025 / 100)) < 1e-6
    tube = sections.tube_section(0.05, 0.002)
    assert tube["torsion_constant"] == 2 * tube["inertia"] == 2 * tube["inertia_out"]


def test_arm_without_out_of_plane_section_is_refused_in_one_line():
    robot = fa.Manipulator((ARM, ARM), (45.0, -15.0))
    with pytest.raises(ValueError, match=r"Arm.inertia_out") as info:
        fa.modal(robot, plane="out")
    assert "\n" not in str(info.value)
    with pytest.raises(ValueError, match="Arm.torsion_constant"):
        fa.Arm(1.0, E, RHO, S, ARM.inertia, torsion_constant=-1.0)


# --- the element -----------------------------------------------------------------------------


@pytest.mark.parametrize("length", [0.05, 0.3, 2.0])
def test_grillage_matrices_equal_symbolic_derivation(length):
    k_sym, m_sym = grillage_functions()
    k = gr.grillage_stiffness(E, G, IO, J, length)
    m = gr.grillage_mass(RHO, S, IP, length)
    assert np.abs(k - np.array(k_sym(E, G, IO, J, length))).max() <= 1e-14 * np.abs(k).max()
    assert np.abs(m - np.array(m_sym(RHO, S, IP, length))).max() <= 1e-14 * np.abs(m).max()


def test_rigid_motions_have_no_strain_energy():
    view = fa.out_of_plane.out_of_plane_mesh(
        mesh_model(fa.paper_manipulator(base="free"), nodes=9)
    )
    R = fa.mesh.rigid_body_modes(view)
    assert R.shape[1] == 3  # rotations about X and Y, translation along Z
    K, _ = fa.assembly.global_matrices(view, "grillage")
    assert np.abs(K @ R).max() <= 1e-9 * abs(K).max() * np.abs(R).max()


# --- closed forms ----------------------------------------------------------------------------


def test_cantilever_out_of_plane_bending_closed_form():
    # Blevins Table 8-1: omega1 = lambda1^2 sqrt(E I_out / (rho S L^4))
    want = LAMBDA1**2 * np.sqrt(E * IO / (RHO * S * 2.0**4))
    fine, disc = richardson(straight_bar, 10, n_modes=2)
    assert within_estimates(fine.omega[0], want, fine.error_estimate[0], disc) <= 1
    assert fine.torsion_share[0] < 1e-20  # a straight bar: bending and torsion decouple


def test_clamped_free_torsion_closed_form():
    # Rao, Vibration of Continuous Systems (Wiley, 2007), Section 5.4 (torsional vibration of
    # shafts), fixed-free: omega1 = (pi / 2) sqrt(G J / (rho I_p)) / L
    want = np.pi / 2 * np.sqrt(G * J / (RHO * IP)) / 2.0
    fine, _ = richardson(straight_bar, 100, n_modes=6)
    k = int(np.argmax(fine.torsion_share))
    coarse = fa.modal(straight_bar(elements=100), plane="out", n_modes=6)
    disc = abs(coarse.omega[k] / fine.omega[k] - 1.0)
    assert fine.torsion_share[k] > 1 - 1e-12
    assert within_estimates(fine.omega[k], want, fine.error_estimate[k], disc) <= 1


def test_bending_frequencies_converge_at_fourth_order():
    want = LAMBDA1**2 * np.sqrt(E * IO / (RHO * S * 2.0**4))
    errors = [rel(fa.modal(straight_bar(elements=n), plane="out", n_modes=1).omega[0], want)
              for n in (2, 4, 8)]  # fmt: skip
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((orders > 3.8) & (orders < 4.2)), orders  # Hermite cubics: O(h^4)


def test_straight_robot_is_a_two_metre_cantilever():
    # theta2 = 0: two identical 1 m arms in line, the cantilever of Blevins Table 8-1 with
    # L = 2 m: 51.952286 rad/s (the "51.952" rounded)
    want = LAMBDA1**2 * np.sqrt(E * IO / (RHO * S * 2.0**4))
    robot = fa.paper_manipulator(joint_angles_deg=(45.0, 0.0))
    r = fa.modal(robot, elements_per_arm=200, plane="out", n_modes=1)
    assert rel(r.omega[0], want) < 1e-6
    assert within_estimates(r.omega[0], want, r.error_estimate[0]) <= 1


def test_out_of_plane_spectrum_is_invariant_to_a_rigid_turn_in_the_plane():
    a = fa.modal(fa.paper_manipulator(joint_angles_deg=(0.0, -15.0)), nodes=21, plane="out")
    b = fa.modal(fa.paper_manipulator(joint_angles_deg=(73.0, -15.0)), nodes=21, plane="out")
    assert within_estimates(a.omega, b.omega, a.error_estimate, b.error_estimate) <= 1


def test_pinned_base_is_a_hinge_about_z_clamped_out_of_plane():
    clamped = fa.modal(ROBOT, nodes=21, plane="out")
    pinned = fa.modal(fa.paper_manipulator(base="pinned"), nodes=21, plane="out")
    assert within_estimates(pinned.omega, clamped.omega, clamped.error_estimate) <= 1


# --- CalculiX (B32R expanded to C3D20R, data/reference/calculix_paper.csv) -------------------


def calculix_out_of_plane():
    table = pd.read_csv(CALCULIX)
    fine = table[(table.run == "fine") & (table.kind == "out-of-plane")]
    return fine.omega_rad_s.to_numpy()


def test_table1_robot_against_calculix_bending_dominated_modes():
    # the done-when: 52.0 / 306.7 / 907.5 rad/s within 0.5 %. Modes 1 and 3 (torsion
    # shares 3 % and 0.02 %) meet it with St-Venant's J.
    r = fa.modal(ROBOT, nodes=81, plane="out", n_modes=3)
    ccx = calculix_out_of_plane()[:3]
    assert r.torsion_share[[0, 2]].max() < 0.05
    assert np.all(rel(r.omega[[0, 2]], ccx[[0, 2]]) < 0.005)


def test_calculix_torsion_is_that_of_bilinear_warping():
    # Mode 2 (13 % torsion) lies 0.9 % below CalculiX: its expanded beam (one 20-node brick
    # across the section) twists with the warping w = c x y only, whose torsion constant is
    # 4 I I_out / I_p (the Rayleigh-Ritz bound of St-Venant's, 18 % above it for 0.04 x 0.03).
    # With that J the first three modes agree within the 0.5 % of the issue.
    bilinear = 4 * ROBOT.arms[0].inertia * IO / IP
    arm = fa.Arm(1.0, E, RHO, S, ARM.inertia, inertia_out=IO, torsion_constant=bilinear)
    r = fa.modal(fa.paper_manipulator(arms=(arm, arm)), nodes=81, plane="out", n_modes=3)
    st_venant = fa.modal(ROBOT, nodes=81, plane="out", n_modes=3)
    ccx = calculix_out_of_plane()[:3]
    assert rel(st_venant.omega[1], ccx[1]) > 0.005 > rel(r.omega[1], ccx[1])
    assert np.all(rel(r.omega, ccx) < 0.005)


def test_calculix_straight_bar_twists_with_the_bilinear_constant():
    calculix = pytest.importorskip("flexarm.references.calculix")
    if not calculix.available():
        pytest.skip("CalculiX (ccx) is not installed")
    robot = fa.paper_manipulator(joint_angles_deg=(45.0, 0.0))
    bilinear = 4 * ROBOT.arms[0].inertia * IO / IP
    want = np.pi / 2 * np.sqrt(G * bilinear / (RHO * IP)) / 2.0  # Rao Section 5.4, J of ccx
    omega = []
    for refine in (2, 4):
        deck = calculix.write_deck(mesh_model(robot, nodes=41), 12, refine=refine, title="bar")
        modes = calculix.run(deck).modes
        twist = modes[(modes.kind == "out-of-plane") & (modes.z_fraction < 0.5)]
        omega.append(float(twist.omega_rad_s.iloc[0]))
    disc = abs(omega[0] / omega[1] - 1.0)  # CalculiX's own discretization error estimate
    assert within_estimates(omega[1], want, disc, 1e-4) <= 1  # 1e-4: its printed digits


# --- both planes, and the CLI ------------------------------------------------------------------


def test_both_planes_merge_sorted_and_labelled():
    both = fa.modal(ROBOT, nodes=21, n_modes=8, plane="both")
    inp = fa.modal(ROBOT, nodes=21, n_modes=8)
    out = fa.modal(ROBOT, nodes=21, n_modes=8, plane="out")
    assert np.all(np.diff(both.omega) >= 0)
    assert list(both.plane) == ["in", "out", "in", "out", "in", "out", "in", "out"]
    assert np.array_equal(both.omega[both.plane == "in"], inp.omega[:4])
    assert np.array_equal(both.omega[both.plane == "out"], out.omega[:4])
    assert np.all(np.isnan(both.torsion_share[both.plane == "in"]))
    assert np.all(both.torsion_share[both.plane == "out"] >= 0)
    result, k = both.mode(1)
    assert result is both.out_of_plane and k == 0


def test_out_of_plane_methods_agree_and_others_are_refused():
    ref = fa.modal(ROBOT, nodes=21, plane="out", n_modes=4)
    for method in ("eigh", "sparse"):
        r = fa.modal(ROBOT, nodes=21, plane="out", n_modes=4, method=method)
        assert within_estimates(r.omega, ref.omega, r.error_estimate, ref.error_estimate) <= 1
    for kw in ({"method": "opensees"}, {"element": "timoshenko"}, {"gravity": 9.81}):
        with pytest.raises(ValueError) as info:
            fa.modal(ROBOT, nodes=9, plane="out", **kw)
        assert "\n" not in str(info.value) and "plane='out'" in str(info.value)
    with pytest.raises(ValueError, match="plane must be one of"):
        fa.modal(ROBOT, plane="sideways")


def test_cli_plane_both_json(capsys):
    code, out, _ = run_cli(capsys, "modal", "--plane", "both", "--json")
    data = json.loads(out)
    assert code == 0 and len(data["plane"]) == len(data["omega_rad_s"]) == 6
    assert data["omega_rad_s"] == sorted(data["omega_rad_s"])
    assert set(data["plane"]) == {"in", "out"}
    code, out, _ = run_cli(capsys, "modal", "--json")
    assert "plane" not in json.loads(out)  # the in-plane JSON stays as it was
    code, _, err = run_cli(capsys, "modal", "--plane", "out", "--method", "opensees")
    assert code == 2 and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("base, nodes", [("clamped", 21), ("pinned", 41)])
def test_opensees_3d_elastic_beam_agrees_to_round_off(base, nodes):
    ops = pytest.importorskip("flexarm.references.opensees")
    if not ops.available():
        pytest.skip("OpenSeesPy is not importable")
    from test_opensees import eigenvalue_bound

    from flexarm.out_of_plane import out_of_plane_mesh
    from flexarm.study.verification.opensees_out_of_plane import modal_opensees_out_of_plane

    robot = fa.paper_manipulator(base=base, tip_mass=0.5)
    view = out_of_plane_mesh(mesh_model(robot, nodes=nodes))
    w2, modes = modal_opensees_out_of_plane(view, 6)
    K, M = fa.assembly.apply_boundary_conditions(
        *fa.assembly.global_matrices(view, "grillage"), view
    )
    bound = eigenvalue_bound(K.toarray(), M.toarray(), w2, modes[view.free_dofs])
    # flexarm's own estimate plus OpenSees's residual bound (relative on omega: half of it)
    r = fa.modal(robot, nodes=nodes, plane="out", n_modes=6)
    assert within_estimates(np.sqrt(w2), r.omega, r.error_estimate, bound / (2 * w2)) <= 1
