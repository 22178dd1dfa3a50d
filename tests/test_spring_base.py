"""The spring base (``base="spring"``): a grounded rotational spring k with the hub inertia J on
the base node, u and v fixed. Its limits (k -> 0 pinned, k -> infinity clamped), the closed-form
frequency equation of a beam on a torsional spring, monotonicity and interlacing in k, the
rigid-arm oscillator ``omega^2 = k / J_total``, the references (exact, OpenSees) and the inputs
(Manipulator, Frame.add_spring, robot.json, CLI)."""

import json

import numpy as np
import pytest
from shared import ARM, EPS_SLACK, RHO, E, I, S, grid_roots, rel, run_cli

import flexarm as fa
from flexarm.assembly import global_matrices
from flexarm.config import ConfigError, load_config
from flexarm.mesh import mesh_model, rigid_body_count
from flexarm.references import opensees


def spring_robot(k, **kw):
    return fa.paper_manipulator(base="spring", base_stiffness=k, **kw)


def omega(robot, n_modes=4, nodes=21, method="cholesky"):
    return fa.modal(robot, nodes=nodes, n_modes=n_modes, method=method).omega


# --- the two limits --------------------------------------------------------------------------


@pytest.mark.filterwarnings("ignore::flexarm.AccuracyWarning")  # the k = 1e-2 slow mode, unused
def test_soft_spring_gives_the_pinned_frequencies():
    """k -> 0: the elastic modes tend to the pinned base's, their distance falling linearly
    with k (below 1e-6 at k = 1e-2 N m/rad), and the pinned rigid rotation becomes the slow
    oscillation ``omega^2 = k / J_base`` (within 1e-4 at k = 1 N m/rad; the soft mode of an
    ill-conditioned K is left to the solvers' own checks below that)."""
    pinned = omega(fa.paper_manipulator(base="pinned"))
    soft, softer = omega(spring_robot(1.0)), omega(spring_robot(1e-2))
    assert pinned[0] == 0.0
    assert rel(softer[1:], pinned[1:]).max() < 1e-6
    ratio = rel(soft[1], pinned[1]) / rel(softer[1], pinned[1])
    assert 80 < ratio < 120  # linear in k: 100 times closer for a 100 times softer spring
    mesh = mesh_model(fa.paper_manipulator(base="pinned"), nodes=21)
    _, M = global_matrices(mesh)
    spin = np.zeros(mesh.n_dof)  # rigid rotation about the base, u = -y, v = x, theta = 1
    spin[0::3], spin[1::3], spin[2::3] = -mesh.coords[:, 1], mesh.coords[:, 0], 1.0
    J_base = spin @ (M @ spin)  # the arms' moment of inertia about the base (kg m^2)
    assert rel(soft[0], np.sqrt(1.0 / J_base)) < 1e-4


def test_stiff_spring_gives_the_clamped_frequencies():
    """k = 1e12 N m/rad (1e8 times the arms' EI / L): the clamped frequencies within 1e-7."""
    clamped = omega(fa.paper_manipulator())
    stiff = omega(spring_robot(1e12))
    assert rel(stiff, clamped).max() < 1e-7
    assert (stiff <= clamped * (1 + 1e-12)).all()  # a spring is a softer support


@pytest.mark.parametrize("k", [10.0, 1e3, 1e5])
def test_spring_lies_between_pinned_and_clamped_and_interlaces(k):
    """Rayleigh: ``omega_pinned_i <= omega_spring_i <= omega_clamped_i <= omega_spring_i+1``
    (the clamp is one constraint added to the spring base)."""
    pinned, spring, clamped = (
        omega(r, 5)
        for r in (fa.paper_manipulator(base="pinned"), spring_robot(k), fa.paper_manipulator())
    )
    assert (pinned <= spring).all() and (spring <= clamped).all()
    assert (clamped[:-1] <= spring[1:]).all()


def test_omega1_increases_with_the_servo_stiffness():
    ks = np.logspace(0, 7, 15)
    w = np.array([omega(spring_robot(k), 2, nodes=9) for k in ks])
    assert (np.diff(w, axis=0) > 0).all()


# --- closed forms ----------------------------------------------------------------------------


def spring_cantilever_roots(kappa, n=3):
    """Roots lambda of the beam pinned on a torsional spring at x = 0 (``EI w'' = k w'``),
    free at x = L; ``kappa = k L / EI`` and ``omega = lambda^2 sqrt(EI / (rho S L^4))``."""

    def det(lam):
        ch, sh, c, s = np.cosh(lam), np.sinh(lam), np.cos(lam), np.sin(lam)
        return np.linalg.det(
            [[1, 0, 1, 0], [lam, -kappa, -lam, -kappa], [ch, sh, -c, -s], [sh, ch, s, -c]]
        ) / np.cosh(lam)

    return grid_roots(det, n, points=2400)


@pytest.mark.parametrize("kappa", [0.3, 3.0, 30.0])
def test_one_beam_on_a_torsional_spring_matches_its_frequency_equation(kappa):
    """A single Table I arm on a spring of ``k = kappa EI / L``: the exact method within 1e-9,
    the FEM (40 elements) within 1e-6 of the frequency equation's roots."""
    k = kappa * E * I / ARM.length
    robot = fa.Manipulator((ARM,), (0.0,), base="spring", base_stiffness=k)
    scale = np.sqrt(E * I / (RHO * S * ARM.length**4))
    closed = spring_cantilever_roots(kappa) ** 2 * scale
    exact = fa.modal(robot, elements_per_arm=4, n_modes=4, method="exact").omega
    bending = exact[exact < 0.5 * np.pi * np.sqrt(E / RHO) / ARM.length]  # below the axial mode
    assert rel(bending[:3], closed).max() < 1e-9
    fem = fa.modal(robot, elements_per_arm=40, n_modes=3).omega
    assert rel(fem, closed).max() < 1e-6


def test_the_limits_of_the_frequency_equation_are_the_textbook_roots():
    """The equation itself: kappa -> infinity gives the cantilever's 1.8751, kappa -> 0 the
    pinned-free beam's tan(lambda) = tanh(lambda), 3.9266."""
    assert abs(spring_cantilever_roots(1e9, 1)[0] - 1.875104069) < 1e-6
    assert abs(spring_cantilever_roots(1e-9, 1)[0] - 3.926602312) < 1e-6  # the slow root
    # lambda = (3 kappa)^(1/4) lies below the grid


def test_rigid_arm_on_a_spring_is_a_torsional_oscillator():
    """A straight arm of length L on a spring k, with a hub inertia J and a payload (m, J_t):
    as the arm stiffens, omega1 tends to the rigid arm's
    ``omega1^2 = k / (J + rho S L^3 / 3 + m L^2 + J_t)``, its flexibility's share falling as 1/E
    (within 5e-5 at 100 times Table I's E, 100 times closer than at Table I's)."""
    k, J, m, Jt = 100.0, 0.05, 0.5, 0.002
    J_total = J + RHO * S * ARM.length**3 / 3 + m * ARM.length**2 + Jt
    gap = []
    for factor in (1.0, 100.0):
        arm = fa.Arm(ARM.length, E * factor, RHO, S, I)
        robot = fa.Manipulator((arm,), (30.0,), "spring", m, Jt, hub_inertia=J, base_stiffness=k)
        gap.append(
            rel(fa.modal(robot, elements_per_arm=8, n_modes=1).omega[0], np.sqrt(k / J_total))
        )
    assert gap[1] < 5e-5
    assert 90 < gap[0] / gap[1] < 110


def test_hub_inertia_lowers_omega1_of_a_spring_base_only():
    """The hub inertia sits on the sprung rotation: it lowers omega1 of a spring base, and
    changes nothing on a clamped one."""
    w_light, w_heavy = (omega(spring_robot(1e4, hub_inertia=J), 2)[0] for J in (0.0, 0.1))
    assert w_heavy < w_light
    clamped = omega(fa.paper_manipulator(), 2)
    assert np.array_equal(omega(fa.paper_manipulator(hub_inertia=0.1), 2), clamped)


# --- the model and the references ------------------------------------------------------------


def test_spring_restrained_rotation_is_not_rigid():
    mesh = mesh_model(spring_robot(1e-6), nodes=9)
    assert rigid_body_count(mesh) == 0
    assert rigid_body_count(mesh_model(fa.paper_manipulator(base="pinned"), nodes=9)) == 1
    assert mesh.point_springs[0].tolist() == [0.0, 0.0, 1e-6]
    assert not mesh.fixed[2] and mesh.fixed[:2].all()  # theta free, held by the spring


def test_the_spring_is_on_the_diagonal_of_k():
    k = 1234.5
    spring, pinned = (
        global_matrices(mesh_model(r, nodes=9))[0]
        for r in (spring_robot(k), fa.paper_manipulator(base="pinned"))
    )
    diff = (spring - pinned).toarray()
    expected = np.zeros_like(diff)
    expected[2, 2] = k
    assert np.array_equal(diff, expected)


def test_frame_add_spring_matches_the_manipulator():
    """A Frame with u, v supported and a theta spring at the base equals base="spring"; springs
    on one DOF add up."""
    robot = fa.Manipulator((ARM,), (20.0,), base="spring", base_stiffness=300.0)
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(np.cos(np.radians(20)), np.sin(np.radians(20)))
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=6)
    f.support(a, True, True, False)
    f.add_spring(a, "theta", 100.0)
    f.add_spring(a, "theta", 200.0)
    assert f.springs[a] == (0.0, 0.0, 300.0)
    w_frame = fa.modal(f, n_modes=3).omega
    w_robot = fa.modal(robot, elements_per_arm=6, n_modes=3).omega
    assert rel(w_frame, w_robot).max() < 1e-12


@pytest.mark.filterwarnings("ignore::flexarm.AccuracyWarning")  # the soft axial mode: 2e-6
def test_translational_springs_hold_a_free_frame():
    """A free beam on grounded springs, one in u and two in v (one at each end): no rigid mode
    is left; soft springs give the rigid oscillations ``omega^2 = k_u / m`` (axial),
    ``2 k_v / m`` (bounce) and ``6 k_v / m`` (rocking, ``2 k_v (L/2)^2 / (m L^2 / 12)``), and
    the free beam's elastic frequencies."""
    f = mesh_free()
    for node in (0, 1):
        f.add_spring(node, "v", 0.1)
    f.add_spring(0, "u", 0.1)
    assert rigid_body_count(fa.mesh_frame(f)) == 0
    w = fa.modal(f, n_modes=4).omega
    assert rel(w[:3] ** 2, np.array([0.1, 0.2, 0.6]) / ARM.mass).max() < 1e-4
    free = fa.modal(mesh_free(), n_modes=4).omega
    assert rel(w[3], free[3]) < 1e-6  # the first elastic mode


def mesh_free():
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(1.0, 0.0)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=10)
    return f


def test_exact_and_fem_agree_on_a_spring_base_with_payload():
    robot = spring_robot(2e3, hub_inertia=0.02, tip_mass=0.5, tip_inertia=0.001)
    exact = omega(robot, 3, nodes=9, method="exact")
    fem = omega(robot, 3, nodes=81)
    assert rel(fem, exact).max() < 1e-6
    # the FEM is an upper bound: asserted on 9 nodes, where the margin (>= 1.8e-7) is over
    # 100x the solve's own round-off estimate; on 81 nodes the two are of one size
    coarse = fa.modal(robot, nodes=9, n_modes=3)
    margin = coarse.omega / exact - 1
    assert np.all(margin > 100 * (coarse.error_estimate + EPS_SLACK))


@pytest.mark.skipif(not opensees.available(), reason="no openseespy")
def test_opensees_zero_length_spring_solves_flexarms_pencil():
    robot = spring_robot(2e3, hub_inertia=0.02, tip_mass=0.5)
    ours = omega(robot, 4, nodes=21)
    theirs = omega(robot, 4, nodes=21, method="opensees")
    assert rel(theirs, ours).max() < 1e-8


def test_references_that_cannot_model_a_spring_refuse_it():
    robot = spring_robot(2e3)
    from flexarm.references.calculix import write_deck

    with pytest.raises(ValueError, match="does not model grounded springs"):
        write_deck(mesh_model(robot, nodes=9), 4)


# --- inputs ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw, message",
    [
        (dict(base="spring"), "base_stiffness is required with base='spring'"),
        (dict(base="spring", base_stiffness=0.0), "base_stiffness must be a positive finite"),
        (dict(base="spring", base_stiffness=-5.0), "base_stiffness must be a positive finite"),
        (dict(base="spring", base_stiffness=float("inf")), "must be a positive finite"),
        (dict(base="spring", base_stiffness=float("nan")), "must be a positive finite"),
        (dict(base="spring", base_stiffness="1e3"), "must be a positive finite"),
        (dict(base="spring", base_stiffness=True), "must be a positive finite"),
        (dict(base="clamped", base_stiffness=1e3), "applies to base='spring' only"),
        (dict(base="pinned", base_stiffness=0.0), "applies to base='spring' only"),
    ],
)
def test_bad_base_stiffness_is_one_value_error_line(kw, message):
    with pytest.raises(ValueError, match=message) as info:
        fa.paper_manipulator(**kw)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    "args, message",
    [
        (("theta", -1.0), "stiffness must be a positive finite"),
        (("theta", float("inf")), "stiffness must be a positive finite"),
        (("w", 1.0), "Frame.add_spring dof must be one of"),
    ],
)
def test_bad_frame_spring_is_refused(args, message):
    f = fa.Frame()
    a = f.add_node(0.0, 0.0)
    with pytest.raises(ValueError, match=message):
        f.add_spring(a, *args)
    with pytest.raises(ValueError, match="node index"):
        f.add_spring(5, "theta", 1.0)


ROBOT = {
    "arms": [{"length": 1.0, "E": 71e9, "rho": 2710, "area": 0.0012, "inertia": 9e-8}] * 2,
    "joint_angles_deg": [45, -15],
    "base": "spring",
    "base_stiffness": 2000.0,
    "hub_inertia": 0.02,
    "elements_per_arm": 4,
}


run = run_cli


def test_robot_json_and_cli_give_the_same_spring_base(capsys, tmp_path):
    path = tmp_path / "robot.json"
    path.write_text(json.dumps(ROBOT))
    robot, n = load_config(path)
    assert (robot.base, robot.base_stiffness, robot.hub_inertia, n) == ("spring", 2000.0, 0.02, 4)
    _, from_file, _ = run(capsys, "modal", "--config", str(path), "--json")
    _, from_cli, _ = run(
        capsys, "modal", "--nodes", "9", "--json",
        "--base", "spring", "--base-stiffness", "2000", "--hub-inertia", "0.02",
    )  # fmt: skip
    w_file, w_cli = (json.loads(t)["omega_rad_s"] for t in (from_file, from_cli))
    assert w_file == w_cli
    assert rel(w_file[:3], omega(robot, 3, nodes=9)).max() < 1e-12
    # the CLI overrides the file's stiffness, and leaving the spring base drops it
    _, stiffer, _ = run(
        capsys, "modal", "--config", str(path), "--json", "--base-stiffness", "4e3"
    )
    assert json.loads(stiffer)["omega_rad_s"][0] > w_file[0]
    _, clamped, _ = run(capsys, "modal", "--config", str(path), "--json", "--base", "clamped")
    assert rel(json.loads(clamped)["omega_rad_s"][0], 39.2578) < 1e-3


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--base", "spring"], "--base: Manipulator.base_stiffness is required"),
        (["--base-stiffness", "5"], "--base-stiffness: Manipulator.base_stiffness applies to"),
        (["--base", "spring", "--base-stiffness", "0"], "must be a positive finite"),
        (["--base", "pinned", "--base-stiffness", "5"], "--base with --base-stiffness"),
        (["--hub-inertia", "-1"], "--hub-inertia: Manipulator.hub_inertia must be"),
    ],
)
def test_bad_spring_options_exit_2_with_one_line(capsys, argv, message):
    code, out, err = run(capsys, "modal", "--nodes", "9", *argv)
    assert code == 2 and out == ""
    assert message in err and err.count("\n") == 1


@pytest.mark.parametrize(
    "change, message",
    [
        (dict(base_stiffness=None), "base_stiffness is required"),
        (dict(base_stiffness=-1), "base_stiffness must be a positive finite"),
        (dict(base="clamped"), "applies to base='spring' only"),
    ],
)
def test_bad_spring_robot_json_names_the_file(tmp_path, change, message):
    data = {**ROBOT, **change}
    data = {k: v for k, v in data.items() if v is not None}
    path = tmp_path / "robot.json"
    path.write_text(json.dumps(data))
    with pytest.raises(ConfigError, match=message) as info:
        load_config(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


def test_the_spring_carries_the_moment_of_the_weight():
    """Statics on a spring base: ``k theta_base`` equals the moment of the weight about the base
    (to round-off), and the tip sags more than on the clamped base."""
    from flexarm.assembly import gravity_load
    from flexarm.statics import static_deflection

    k = 1e4
    mesh = mesh_model(spring_robot(k, hub_inertia=0.1), nodes=21)
    q = static_deflection(mesh)
    f = gravity_load(mesh, global_matrices(mesh)[1])
    x, y = mesh.coords.T
    moment = (x * f[1::3] - y * f[0::3] + f[2::3]).sum()
    assert rel(k * q[2], moment) < 1e-9
    clamped = static_deflection(mesh_model(fa.paper_manipulator(), nodes=21))
    assert abs(q[-2]) > abs(clamped[-2]) and clamped[2] == 0.0
