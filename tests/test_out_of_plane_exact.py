"""The exact out-of-plane solution (``modal(..., method="exact", plane="out")``, issue 21):
St-Venant torsion and Euler-Bernoulli bending members, assembled and counted by
Wittrick-Williams, against closed forms with their sources, the grillage FEM converging at its
order on a bent frame where bending and torsion couple, and OpenSees' 3-D beam."""

import numpy as np
import pytest
from shared import ARM, RHO, E, S, rel, within_estimates

import flexarm as fa
from flexarm import grillage as gr
from flexarm.mesh import mesh_model
from flexarm.out_of_plane import out_of_plane_mesh
from flexarm.references.out_of_plane_exact import out_of_plane_frame
from flexarm.references.wittrick_williams import (
    exact_count_check,
    exact_frequencies,
    natural_frequencies,
)

#: Blevins, *Formulas for Natural Frequency and Mode Shape* (1979), Table 8-1: roots of the
#: clamped-free beam's cos(l) cosh(l) = -1 and of the clamped-clamped beam's cos(l) cosh(l) = 1.
CLAMPED_FREE = np.array([1.8751040687119611, 4.6940911329741745, 7.8547574382376126])
CLAMPED_CLAMPED = np.array(
    [4.730040744862704, 7.853204624095838, 10.99560783800167, 14.13716549125746]
)
#: The issue's bound on the exact solution against the closed forms.
EXACT_RTOL = 1e-10
ROBOT = fa.paper_manipulator()
IO, J = ROBOT.arms[0].inertia_out, ROBOT.arms[0].torsion_constant
G = E / (2 * (1 + ROBOT.arms[0].poisson))
IP = ROBOT.arms[0].inertia + IO
SECTION = dict(area=S, inertia=ARM.inertia, inertia_out=IO, torsion_constant=J)


def straight_bar(beta_deg=30.0, elements=4, length=2.0, clamp_far=False):
    """A clamped-free (or clamped-clamped) member at ``beta_deg`` to X, Table I section."""
    f = fa.Frame()
    a = f.add_node(0.0, 0.0)
    c, s = np.cos(np.radians(beta_deg)), np.sin(np.radians(beta_deg))
    b = f.add_node(length * c, length * s)
    f.add_member(a, b, E=E, rho=RHO, elements=elements, **SECTION)
    f.support(a)
    if clamp_far:
        f.support(b)
    return f


def l_frame(elements=4, tip_mass=0.0):
    """Two 1 m Table I members at a right angle, clamped at the first node: the bending of
    each twists the other at the kink."""
    f = fa.Frame()
    a, b, c = f.add_node(0.0, 0.0), f.add_node(1.0, 0.0), f.add_node(1.0, 1.0)
    for i, j in ((a, b), (b, c)):
        f.add_member(i, j, E=E, rho=RHO, elements=elements, **SECTION)
    f.support(a)
    if tip_mass:
        f.add_mass(c, tip_mass)
    return f


# --- the member ------------------------------------------------------------------------------


def test_member_dynamic_stiffness_tends_to_the_grillage_element():
    # D(omega) = K - omega^2 M + O(omega^4): at 0 the grillage stiffness, and -dD/d omega^2
    # its consistent mass (a standard property of exact dynamic stiffness; the FEM's element
    # is the first term of the member's series)
    view = out_of_plane_mesh(mesh_model(ROBOT, nodes=3))
    frame = out_of_plane_frame(view, split=1)
    k = gr.grillage_stiffness(E, G, IO, J, 1.0)
    m = gr.grillage_mass(RHO, S, IP, 1.0)
    d0 = frame.local_stiffness(0.0)[0]
    assert np.abs(d0 - k).max() <= 16 * np.finfo(float).eps * np.abs(k).max()
    h = 10.0  # rad/s: far below the member's first clamped-clamped frequency (about 1e3)
    m1 = -(frame.local_stiffness(h)[0] - d0) / h**2
    m2 = -(frame.local_stiffness(2 * h)[0] - d0) / (2 * h) ** 2
    nonzero = m != 0
    trunc = np.abs(m1 - m2)[nonzero] / np.abs(m[nonzero])  # the O(omega^2) term's size
    roundoff = np.finfo(float).eps * np.abs(k).max() / h**2 / np.abs(m[nonzero])
    assert within_estimates(m1[nonzero], m[nonzero], trunc, roundoff) <= 1
    assert np.abs(m1[~nonzero]).max() <= np.finfo(float).eps * np.abs(k).max() / h**2


def test_clamped_clamped_member_is_counted_by_j0_alone():
    # both ends clamped, one piece: no free DOF, every root is a clamped-member frequency of
    # J0 = bending count (Williams and Wittrick 1970) + torsion floor(omega L / (pi c))
    view = out_of_plane_mesh(mesh_model(straight_bar(clamp_far=True, elements=1)))
    frame = out_of_plane_frame(view, split=1)
    assert frame.n_free == 0
    L = 2.0
    bending = CLAMPED_CLAMPED**2 * np.sqrt(E * IO / (RHO * S * L**4))
    torsion = np.pi * np.arange(1, 3) * np.sqrt(G * J / (RHO * IP)) / L  # Rao, Section 5.4
    want = np.sort(np.concatenate([bending, torsion]))[:4]
    got = natural_frequencies(frame, 4)
    assert np.all(rel(got, want) < EXACT_RTOL)


# --- closed forms ----------------------------------------------------------------------------


def test_cantilever_out_of_plane_bending_is_exact():
    # Blevins Table 8-1: omega_n = lambda_n^2 sqrt(E I_out / (rho S L^4)), at 30 degrees to X
    want = CLAMPED_FREE**2 * np.sqrt(E * IO / (RHO * S * 2.0**4))
    r = fa.modal(straight_bar(), method="exact", plane="out", n_modes=3)
    assert np.all(rel(r.omega, want) < EXACT_RTOL)
    assert np.all(r.torsion_share < 1e-12)  # a straight bar: bending and torsion decouple


def test_cantilever_torsion_is_exact():
    # Rao, Vibration of Continuous Systems (Wiley, 2007), Section 5.4, fixed-free shaft:
    # omega_1 = (pi / 2) sqrt(G J / (rho I_p)) / L, between bending modes 4 and 5
    want = np.pi / 2 * np.sqrt(G * J / (RHO * IP)) / 2.0
    r = fa.modal(straight_bar(elements=20), method="exact", plane="out", n_modes=6)
    k = int(np.argmax(r.torsion_share))
    assert r.torsion_share[k] > 1 - 1e-9 and k == 4
    assert rel(r.omega[k], want) < EXACT_RTOL


def test_straight_robot_out_of_plane_is_the_two_metre_cantilever():
    want = CLAMPED_FREE[0] ** 2 * np.sqrt(E * IO / (RHO * S * 2.0**4))
    robot = fa.paper_manipulator(joint_angles_deg=(45.0, 0.0))
    r = fa.modal(robot, nodes=9, method="exact", plane="out", n_modes=1)
    assert rel(r.omega[0], want) < EXACT_RTOL


# --- the bent frame: bending and torsion couple ----------------------------------------------


def test_l_frame_fem_converges_to_the_exact_solution_at_its_order():
    # the grillage FEM is a Rayleigh-Ritz bound (above the exact) converging at O(h^4)
    # (Hermite bending) while its linear torsion's O(h^2) term stays below it; both members
    # carry bending and torsion (shares 0.64 and 0.24 in modes 1 and 2)
    exact = fa.modal(l_frame(), method="exact", plane="out", n_modes=3)
    assert exact.torsion_share[:2].min() > 0.2
    fem = [fa.modal(l_frame(n), plane="out", n_modes=3) for n in (8, 16, 32)]
    errors = np.array([r.omega / exact.omega - 1 for r in fem])
    estimates = np.array([r.error_estimate for r in fem])  # round-off, kernel-dependent
    assert np.all(errors > 0)
    orders = np.log2(errors[:-1] / errors[1:])
    # an order's own uncertainty: the two errors' relative estimates, through log2
    spread = (estimates[:-1] / errors[:-1] + estimates[1:] / errors[1:]) / np.log(2)
    low, high = 3.8 - spread, 4.1 + spread
    assert np.all((orders[:, :2] > low[:, :2]) & (orders[:, :2] < high[:, :2])), (orders, spread)


@pytest.mark.parametrize("tip_mass", [0.0, 0.5])
def test_l_frame_exact_against_opensees_3d(tip_mass):
    ops = pytest.importorskip("flexarm.references.opensees")
    if not ops.available():
        pytest.skip("OpenSeesPy is not importable")
    from flexarm.study.verification.opensees_out_of_plane import modal_opensees_out_of_plane

    exact = fa.modal(l_frame(tip_mass=tip_mass), method="exact", plane="out", n_modes=4)
    omega = []
    for n in (16, 32):
        w2, _ = modal_opensees_out_of_plane(out_of_plane_mesh(mesh_model(l_frame(n, tip_mass))), 4)
        omega.append(np.sqrt(w2))
    disc = np.abs(omega[0] / omega[1] - 1)  # OpenSees' own discretization error estimate
    assert within_estimates(omega[1], exact.omega, disc) <= 1


# --- the Table I robot, supports, counts -------------------------------------------------------


@pytest.mark.parametrize("base", ["clamped", "pinned", "free"])
def test_table1_robot_exact_against_fine_fem(base):
    robot = fa.paper_manipulator(base=base, tip_mass=0.5)
    exact = fa.modal(robot, nodes=9, method="exact", plane="out", n_modes=6)
    coarse = fa.modal(robot, nodes=41, plane="out", n_modes=6)
    fine = fa.modal(robot, nodes=81, plane="out", n_modes=6)
    flex = slice(exact.n_rigid, None)
    assert exact.n_rigid == (3 if base == "free" else 0)  # a pin about Z holds w, theta_X, Y
    disc = np.abs(coarse.omega[flex] / fine.omega[flex] - 1)
    assert within_estimates(fine.omega[flex], exact.omega[flex], disc) <= 1
    assert np.all(exact.error_estimate == 0.0)  # its check: the count and the FEM bound


def test_count_check_flags_a_wrong_root():
    view = out_of_plane_mesh(mesh_model(ROBOT, nodes=9))
    w = exact_frequencies(view, 4, element="grillage")
    assert exact_count_check(view, w, "grillage").tolist() == [0.0] * 4
    assert exact_count_check(view, w * 1.001, "grillage").tolist() == [1.0] * 4


def test_both_planes_exact_merge_the_two_exact_spectra():
    both = fa.modal(ROBOT, nodes=9, method="exact", plane="both", n_modes=6)
    inp = fa.modal(ROBOT, nodes=9, method="exact", n_modes=6)
    out = fa.modal(ROBOT, nodes=9, method="exact", plane="out", n_modes=6)
    assert np.array_equal(both.omega, np.sort(np.concatenate([inp.omega, out.omega]))[:6])
    assert list(both.plane[:3]) == ["in", "out", "in"]


def test_exact_out_of_plane_mode_shapes_match_the_fine_fem():
    exact = fa.modal(l_frame(8), method="exact", plane="out", n_modes=3)
    fem = fa.modal(l_frame(8), plane="out", n_modes=3)
    M = fem.M.toarray()
    mac = (exact.modes.T @ M @ fem.modes) ** 2 / (
        np.diag(exact.modes.T @ M @ exact.modes)[:, None] * np.diag(fem.modes.T @ M @ fem.modes)
    )
    # 1 - MAC is of the order of the eigenvalue error or below (energy-norm convergence):
    # the FEM modes converge to the exact ones sampled at the nodes
    disc = np.abs(fem.omega / exact.omega - 1)
    assert np.all(1 - np.diag(mac) <= 10 * disc)
