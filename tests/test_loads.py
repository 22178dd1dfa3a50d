"""Static nodal loads (``Frame.add_load``) in the prestress and joint masses
(``Manipulator(joint_masses=...)``) in M and the weight (issue 20, item 3).

Sources:

- Blevins, *Formulas for Natural Frequency and Mode Shape* (1979), Table 8.20 (beam under
  axial load; case pinned-pinned): ``omega_n = (n pi / L)^2 sqrt(E I / (rho S))
  sqrt(1 + T L^2 / (n^2 pi^2 E I))``, T > 0 tension; with T = -P it falls to 0 at the
  Euler load ``P_E = pi^2 E I / L^2`` (Timoshenko & Gere, *Theory of Elastic Stability*,
  Sec. 2.1), so the buckling factor of a compression P is ``P_E / P``.
- Roark's *Formulas for Stress and Strain*, Table 8.1 case 1a (cantilever, point load W at a
  from the free end): the free end deflects ``W (l - a)^2 (2 l + a) / (6 E I)``; cubic
  Hermite elements are nodally exact for point and uniform loads (Tong 1969), so the FEM
  matches it to round-off.

Discretisation errors are estimated from the meshes themselves (Richardson: for an h^4 method
the error on the finer of two meshes h, h/2 is ``(x_h - x_{h/2}) / 15``) and the tolerances
are k times that estimate.
"""

import json
import warnings

import numpy as np
import pytest
from shared import ARM, EPS_SLACK, RHO, E, I, S, rel

import flexarm as fa
from flexarm.assembly import apply_boundary_conditions, global_matrices
from flexarm.cli import main
from flexarm.mesh import mesh_model
from flexarm.prestress import BucklingWarning, prestress_axial_forces, prestress_matrix
from flexarm.references import opensees
from flexarm.statics import gravity_deflection

L = 1.0
EULER = np.pi**2 * E * I / L**2  # N, pinned-pinned
#: k of the tolerances ``k * (Richardson estimate)``.
K_TOL = 2.0


def pinned_beam(n: int, axial: float) -> fa.Frame:
    """A simply supported Table I beam of length L in n elements, the roller end loaded
    along the axis by ``axial`` (N, > 0 pulls: tension)."""
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(L, 0.0)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=n)
    f.support(a, u=True, v=True, theta=False)
    f.support(b, u=False, v=True, theta=False)
    f.add_load(b, fx=axial)
    return f


def blevins(axial: float, modes: np.ndarray) -> np.ndarray:
    """Blevins Table 8.20, pinned-pinned, axial force ``axial`` (tension positive)."""
    k = modes * np.pi / L
    return k**2 * np.sqrt(E * I / (RHO * S)) * np.sqrt(1 + axial / (k**2 * E * I))


def bending_omegas(frame: fa.Frame, n_modes: int = 3) -> np.ndarray:
    """The lowest ``n_modes`` omega of ``frame`` (no warning allowed), all below the first
    axial mode of the beams here (about 8000 rad/s)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return fa.modal(frame, n_modes=n_modes).omega


def richardson(coarse, fine):
    """The h^4 Richardson estimate of the relative error of ``fine`` (mesh h/2)."""
    return np.abs(np.asarray(coarse) - fine) / (15 * np.abs(fine))


@pytest.mark.parametrize("ratio", [0.25, 1.0, 4.0])
def test_tension_by_add_load_matches_blevins_8_20(ratio):
    """Three bending modes under T = ratio * P_E, with gravity 0 (the loads' prestress
    alone): within K_TOL times the mesh's own Richardson estimate, converging at h^4 from
    above (an upper bound, Rayleigh-Ritz). The unloaded beam is 40 % lower at ratio 1."""
    tension = ratio * EULER
    want = blevins(tension, np.arange(1, 4))
    coarse, fine = (bending_omegas(pinned_beam(n, tension)) for n in (16, 32))
    estimate = richardson(coarse, fine)
    assert np.all(fine >= want * (1 - EPS_SLACK)) and np.all(coarse > fine)
    assert np.all(rel(fine, want) <= K_TOL * estimate + EPS_SLACK), (rel(fine, want), estimate)
    assert np.all(rel(coarse, want) / rel(fine, want) > 12)  # h^4: 16 per halving
    assert np.all(estimate < 1e-5)


def test_the_load_is_the_axial_force_and_nothing_else():
    """A pure end load T makes every element's static force T (the weight is off), to
    round-off of ``E S / h (u2 - u1)``."""
    tension = 0.7 * EULER
    N = prestress_axial_forces(mesh_model(pinned_beam(8, tension)), gravity=0.0)
    assert np.all(rel(N, tension) < 8 * 64 * np.finfo(float).eps)


def test_compression_buckling_factor_is_euler_over_p():
    """lambda_cr = P_E / P for P = P_E / 2: within K_TOL times the Richardson estimate, from
    above (Rayleigh-Ritz), and the first omega follows Blevins 8.20 with T = -P."""
    P = 0.5 * EULER
    results = [fa.modal(pinned_beam(n, -P), n_modes=1) for n in (16, 32)]
    lam = np.array([r.buckling_factor for r in results])
    estimate = richardson(lam[0], lam[1])
    assert lam[0] > lam[1] > 2.0
    assert rel(lam[1], 2.0) <= K_TOL * estimate
    omega = np.array([r.omega[0] for r in results])
    want = blevins(-P, np.array([1]))[0]
    assert rel(omega[1], want) <= K_TOL * richardson(omega[0], omega[1]) + EPS_SLACK


def test_near_the_euler_load_it_warns_and_past_it_refuses():
    """At 0.95 P_E the solve warns with lambda_cr = 1 / 0.95 (1.05) and omega1 is Blevins'
    sqrt(0.05) of the unloaded one; at 1.01 P_E it is refused in one line."""
    with pytest.warns(BucklingWarning, match=r"nodal loads: λ_cr = 1\.05"):
        near = [fa.modal(pinned_beam(n, -0.95 * EULER), n_modes=1) for n in (16, 32)]
    omega = np.array([r.omega[0] for r in near])
    want = blevins(-0.95 * EULER, np.array([1]))[0]
    assert rel(omega[1], want) <= K_TOL * richardson(omega[0], omega[1]) + EPS_SLACK
    with pytest.raises(ValueError, match=r"^loads: the model buckles under its nodal loads: "):
        fa.modal(pinned_beam(16, -1.01 * EULER))


def test_loads_and_weight_form_one_static_state():
    """A standing clamped column with gravity and a top load: the prestress is the sum of
    the weight's and the load's (linear statics), to the round-off of the static solve
    (cond(K) eps)."""
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(0.0, L)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=8)
    f.support(a)
    unloaded = mesh_model(f)
    f.add_load(b, fx=3.0, fy=-200.0, moment=5.0)
    loaded = mesh_model(f)
    both = prestress_matrix(loaded, gravity=9.81).toarray()
    parts = prestress_matrix(unloaded, gravity=9.81) + prestress_matrix(loaded, gravity=0.0)
    tol = 10 * static_roundoff(loaded) * np.abs(both).max()
    assert np.abs(both - parts.toarray()).max() <= tol
    assert np.abs(prestress_matrix(loaded, 0.0)).max() > 1e3 * tol  # the load does count


def test_a_load_is_refused_by_the_methods_without_prestress():
    with pytest.raises(ValueError, match=r"^loads: method 'opensees' has no prestress"):
        fa.modal(pinned_beam(4, 1.0), method="opensees")


# ----------------------------------------------------------------------------- joint masses
JOINT = (1.0, 0.02)  # kg, kg m^2: an elbow motor
ROBOT = fa.paper_manipulator(joint_masses=[JOINT])


def test_joint_masses_default_to_none_and_change_nothing():
    plain, empty = fa.paper_manipulator(), fa.paper_manipulator(joint_masses=())
    a, b = fa.modal(plain, nodes=9), fa.modal(empty, nodes=9)
    assert plain == empty and np.array_equal(a.omega, b.omega)
    assert ROBOT.total_mass == plain.total_mass + JOINT[0]


@pytest.mark.parametrize("gravity", [0.0, 9.81])
def test_a_joint_mass_is_a_frame_point_mass_at_the_joint(gravity):
    """A straight clamped two-arm robot with a joint mass and the same robot built by hand
    as a Frame with add_mass at the middle node: identical omega and modes (prestressed by
    the weight too)."""
    robot = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0), joint_masses=[JOINT])
    f = fa.Frame()
    nodes = [f.add_node(k * L, 0.0) for k in range(3)]
    for k in range(2):
        f.add_member(nodes[k], nodes[k + 1], elements=6, **ARM.section())
    f.support(nodes[0])
    f.add_mass(nodes[1], *JOINT)
    a = fa.modal(robot, elements_per_arm=6, gravity=gravity)
    b = fa.modal(f, gravity=gravity)
    assert np.array_equal(a.omega, b.omega) and np.array_equal(a.modes, b.modes)
    bare = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0))
    assert a.omega[0] < fa.modal(bare, elements_per_arm=6, gravity=gravity).omega[0]


def test_a_joint_mass_weighs_as_roark_says():
    """The extra tip deflection of a horizontal clamped robot (length 2L) from a joint mass m
    at L is Roark's ``W (l - a)^2 (2 l + a) / (6 E I)`` with W = m g, l = 2L, a = L, exact
    at the nodes of cubic elements: to round-off."""
    straight = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0))
    _, q0 = gravity_deflection(straight, elements_per_arm=4)
    mesh, q1 = gravity_deflection(
        fa.paper_manipulator(joint_angles_deg=(0.0, 0.0), joint_masses=[JOINT]),
        elements_per_arm=4,
    )
    W, span, a = JOINT[0] * 9.81, 2 * L, L
    want = -W * (span - a) ** 2 * (2 * span + a) / (6 * E * I)
    tip = 3 * (mesh.n_nodes - 1) + 1
    roundoff = static_roundoff(mesh) * np.abs(q1).max()
    assert abs((q1 - q0)[tip] - want) <= 10 * roundoff
    assert roundoff < 1e-3 * abs(want)


def test_a_joint_mass_compresses_the_arm_below_it():
    """Arm up: the joint mass adds m g of compression to every element of the lower arm and
    none to the upper one (the static forces are nodally exact), to the static solve's
    round-off."""
    up = [
        fa.paper_manipulator(joint_angles_deg=(90.0, 0.0), joint_masses=j) for j in ((), [JOINT])
    ]
    meshes = [mesh_model(r, elements_per_arm=4) for r in up]
    N0, N1 = (prestress_axial_forces(m) for m in meshes)
    want = np.r_[np.full(4, -JOINT[0] * 9.81), np.zeros(4)]
    assert np.abs(N1 - N0 - want).max() <= 10 * static_roundoff(meshes[1]) * np.abs(N1).max()


def static_roundoff(mesh) -> float:
    """Relative round-off of a static solve ``K q = f`` on ``mesh``: cond(K) eps."""
    K, _ = apply_boundary_conditions(*global_matrices(mesh), mesh)
    return float(np.linalg.cond(K.toarray()) * np.finfo(float).eps)


def test_exact_method_with_joint_masses_bounds_the_fem():
    """The exact dynamic stiffness (the joint mass on the joint's DOF, Wittrick-Williams)
    is mesh-independent and the FEM converges to it from above at h^4, within K_TOL times
    the FEM's Richardson estimate."""
    exact = fa.modal(ROBOT, nodes=3, n_modes=4, method="exact").omega
    assert np.array_equal(exact, fa.modal(ROBOT, nodes=17, n_modes=4, method="exact").omega)
    coarse, fine = (fa.modal(ROBOT, elements_per_arm=n, n_modes=4).omega for n in (8, 16))
    estimate = richardson(coarse, fine)
    assert np.all(fine >= exact * (1 - EPS_SLACK)) and np.all(coarse > fine)
    assert np.all(rel(fine, exact) <= K_TOL * estimate), (rel(fine, exact), estimate)
    plain = fa.modal(fa.paper_manipulator(), nodes=3, n_modes=4, method="exact").omega
    assert np.all(rel(exact, plain) > 1e3 * estimate)  # the joint mass is seen


@pytest.mark.skipif(not opensees.available(), reason="no openseespy (pip install openseespy)")
def test_opensees_nodal_mass_at_the_joint_to_round_off():
    """OpenSees (ops.mass at the joint node) on the same mesh: within 10 times the two
    results' Rayleigh estimates (round-off: the same discrete problem)."""
    a = fa.modal(ROBOT, nodes=21, method="opensees")
    b = fa.modal(ROBOT, nodes=21)
    assert np.all(rel(a.omega, b.omega) <= 10 * (a.error_estimate + b.error_estimate) + EPS_SLACK)


def test_calculix_refuses_a_joint_rotary_inertia_in_one_line():
    from flexarm.references import calculix

    with pytest.raises(ValueError, match=r"^CalculiX 2\.20 has no rotary inertia.*joint_masses"):
        calculix.write_deck(mesh_model(ROBOT, nodes=5), 4)


def test_cli_and_robot_json_carry_joint_masses(capsys, tmp_path):
    """--joint-mass M J and robot.json's "joint_masses" give the API's frequencies."""
    want = fa.modal(ROBOT, nodes=21).omega
    assert main(["modal", "--json", "--joint-mass", *map(str, JOINT)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["joint_masses_kg_kg_m2"] == [list(JOINT)]
    robot = {
        "arms": [dict(length=L, E=E, rho=RHO, area=S, inertia=I)] * 2,
        "joint_angles_deg": [45, -15],
        "joint_masses": [list(JOINT)],
    }
    path = tmp_path / "robot.json"
    path.write_text(json.dumps(robot))
    assert main(["modal", "--json", "--config", str(path)]) == 0
    from_file = json.loads(capsys.readouterr().out)
    for got in (data, from_file):
        assert np.allclose(got["omega_rad_s"], want, rtol=1e-9, atol=0)
