"""CalculiX's C3D20R solid model of the Table I arms (issue 21): several bricks across the
0.04 x 0.03 m section let it warp freely, so its torsion is St-Venant's, where the B32R beams
(one brick across) twist with the 18 % stiffer bilinear constant. The cached runs
(data/reference/calculix_solid.csv) are checked without ccx; one run is repeated with it."""

import numpy as np
import pytest
from shared import rel

import flexarm as fa
from flexarm.mesh import mesh_model
from flexarm.references import calculix as cx
from flexarm.study.verification import solid_calculix as sc
from flexarm.study.verification.solid_deck import solid_lattice, write_solid_deck

ROBOT = fa.paper_manipulator()
ARM = ROBOT.arms[0]
#: The issue's criterion for agreement with CalculiX's out-of-plane modes.
ISSUE_RTOL = 0.005


def test_mitre_joint_keeps_every_point_at_its_distance_from_both_axes():
    points = np.array([[0.0, 0.0], [1.0, 0.0], [1.0 + np.cos(0.3), np.sin(0.3)]])
    lattice = solid_lattice(points, [0.03, 0.03], [0.04, 0.04], 4, (3, 4))
    joint = lattice[8, :, 0, :2]  # i = 2 * along: the joint section, at z = -b/2
    y = np.linspace(-0.015, 0.015, 7)
    for a, b in ((points[0], points[1]), (points[1], points[2])):
        d = (b - a) / np.linalg.norm(b - a)
        r = joint - a
        distance = d[0] * r[:, 1] - d[1] * r[:, 0]  # signed distance from the axis, to its left
        assert np.abs(distance - y).max() <= 1e-15
    assert np.abs(lattice[0, :, :, 0]).max() == 0.0  # the base face: x = 0


def test_deck_has_the_serendipity_nodes_and_bricks():
    deck = write_solid_deck(mesh_model(ROBOT, nodes=3), 4, along=2, across=(1, 1))
    lines = deck.splitlines()
    nodes = lines[
        lines.index("*NODE, NSET=NALL") + 1 : lines.index("*ELEMENT, TYPE=C3D20R, ELSET=EALL")
    ]
    # 2 members x 2 bricks in a row: 5 corner sections of 4 nodes, 4 mid sections of 4 edge
    # nodes, and 4 edge mid-nodes on each corner section
    assert len(nodes) == 5 * 8 + 4 * 4
    with pytest.raises(ValueError, match="point masses"):
        write_solid_deck(mesh_model(fa.paper_manipulator(tip_mass=1.0), nodes=3), 4)


def test_solid_agrees_where_b32r_does_not():
    # flexarm's exact out-of-plane modes (St-Venant J) against CalculiX: the B32R beams miss
    # mode 2 (13 % torsion) by 0.9 %, the C3D20R solids meet all three within the issue's
    # 0.5 % (mode 3, bending only, is 0.4 % lower in both 3-D bodies: their shear and rotary
    # inertia, which the Euler-Bernoulli grillage omits)
    table = sc.solid_comparison()
    assert abs(table.B32R_dev[2]) > ISSUE_RTOL > abs(table.C3D20R_dev).max()
    # mode 2 moved from B32R to C3D20R by far more than the solid's discretization change
    assert abs(table.B32R_dev[2] - table.C3D20R_dev[2]) > 10 * table.C3D20R_change[2]
    assert rel(table.ccx_B32R[3], table.ccx_C3D20R[3]) < 10 * table.C3D20R_change[3]


def test_solid_straight_bar_twists_with_st_venant_not_the_bilinear_constant():
    # Rao, Vibration of Continuous Systems (2007), Section 5.4: the 2 m clamped-free bar's
    # torsion mode, with St-Venant's J (flexarm) and with CalculiX B32R's 4 I I_out / I_p
    G = ARM.E / (2 * (1 + ARM.poisson))
    Ip = ARM.inertia + ARM.inertia_out

    def torsion(J):
        return np.pi / 2 * np.sqrt(G * J / (ARM.rho * Ip)) / 2.0

    solid = sc.solid_results(False)
    straight = solid[(solid.run == "straight") & (solid.kind == "out-of-plane")]
    twist = straight[straight.z_fraction < 0.5].omega_rad_s.to_numpy()[0]
    change = np.abs(sc.out_of_plane(solid, "long", 3) / sc.out_of_plane(solid, "fine", 3) - 1)
    st_venant = torsion(ARM.torsion_constant)
    bilinear = torsion(4 * ARM.inertia * ARM.inertia_out / Ip)
    # within a few times the solid's own mesh change (and its clamped end's warping restraint)
    assert rel(twist, st_venant) < 10 * change.max() < rel(twist, bilinear)


@pytest.mark.skipif(
    not cx.available(), reason="CalculiX not on PATH: apt-get install calculix-ccx"
)
def test_a_cached_solid_run_is_reproduced_by_ccx():
    fresh = sc.solid_runs(("coarse",))
    cached = sc.solid_results(False)
    cached = cached[cached.run == "coarse"]
    assert np.all(rel(fresh.omega_rad_s.to_numpy(), cached.omega_rad_s.to_numpy()) < 1e-5)
    assert list(fresh.kind) == list(cached.kind)


# --- notebook 08c's spectrum helpers ------------------------------------------------------------


def test_crossings_of_two_straight_branches_are_found_where_they_cross():
    import pandas as pd

    from flexarm.study import out_of_plane_spectrum as oops

    theta = np.array([-10.0, 0.0, 10.0, 20.0])
    sweep = pd.DataFrame({"in 1": 100 + theta, "out 1": 105 - 0.5 * theta}, index=theta)
    found = oops.plane_crossings(sweep)  # 100 + t = 105 - t / 2 at t = 10/3
    assert len(found) == 1 and rel(found.theta2_deg.iloc[0], 10 / 3) < 1e-14


def test_spectrum_is_the_same_for_a_mirrored_second_arm():
    # (45, theta2) and (45, -theta2) are mirror images up to a rigid turn in the plane:
    # the same frequencies in both planes
    from flexarm.study import out_of_plane_spectrum as oops

    sweep = oops.plane_sweep(45.0, [-40.0, 40.0], 21)
    assert np.all(rel(sweep.iloc[0], sweep.iloc[1]) < 1e-9)
