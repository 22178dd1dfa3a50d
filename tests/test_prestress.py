"""Geometric stiffness and prestressed modal analysis against closed forms: Euler buckling,
the tensioned simply supported beam, the rotating cantilever's Southwell coefficients, and the
weight's effect on the paper robot's omega1 (issue 12)."""

import json
import warnings

import numpy as np
import pytest
import scipy.linalg as la
from shared import ARM, RHO, E, I, S, rel

import flexarm as fa
from flexarm import elements as el
from flexarm.assembly import (
    apply_boundary_conditions,
    geometric_stiffness_matrix,
    global_matrices,
)
from flexarm.cli import main
from flexarm.mesh import mesh_model
from flexarm.prestress import BucklingWarning, prestress_axial_forces

G = 9.81


def _modal(robot, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no AccuracyWarning from the prestressed check
        return fa.modal(robot, **kw)


def test_geometric_stiffness_is_the_shape_functions_integral():
    """K_G = N * integral of (dN/dx)^T (dN/dx) over Hermite cubics (v) and linear (u)."""
    N, L = -350.0, 0.3
    x, w = np.polynomial.legendre.leggauss(6)
    s = (x + 1) / 2  # xi in [0, 1]
    dh = np.stack(
        [(-6 * s + 6 * s**2) / L, 1 - 4 * s + 3 * s**2, (6 * s - 6 * s**2) / L, -2 * s + 3 * s**2]
    )  # d/dx of the Hermite cubics (v1, t1, v2, t2)
    du = np.stack([-np.ones_like(s), np.ones_like(s)]) / L
    kg = np.zeros((6, 6))
    kg[np.ix_([1, 2, 4, 5], [1, 2, 4, 5])] = N * (dh * w * L / 2) @ dh.T
    kg[np.ix_([0, 3], [0, 3])] = N * (du * w * L / 2) @ du.T
    assert np.allclose(el.geometric_stiffness(N, L), kg, rtol=1e-13, atol=1e-9)
    no_axial = el.geometric_stiffness(N, L, axial=False)
    assert np.all(no_axial[[0, 3]] == 0.0) and np.allclose(no_axial[1:3], kg[1:3])
    stack = el.geometric_stiffness([N, 2 * N], [L, L])
    assert stack.shape == (2, 6, 6) and np.allclose(stack[1], 2 * kg)


def test_geometric_stiffness_is_isotropic_in_global_axes():
    """With the axial string term, a rigid translation carries no geometric energy in any
    direction, and a rigid rotation carries N L theta^2 (the exact second variation)."""
    N, L, beta = 120.0, 0.4, 0.7
    kg = el.to_global(el.geometric_stiffness(N, L), beta)
    for d in ((1.0, 0.0), (0.0, 1.0), (0.6, -0.8)):
        t = np.array([d[0], d[1], 0.0] * 2)
        assert abs(t @ kg @ t) < 1e-10
    c, s = np.cos(beta), np.sin(beta)
    rot = np.array([0.0, 0.0, 1.0, -L * s, L * c, 1.0])  # about node 1
    assert rot @ kg @ rot == pytest.approx(N * L, rel=1e-12)


def _critical_load(n):
    """Lowest P with det(K + K_G(-P)) = 0 for the clamped-free Table I arm on n elements."""
    mesh = mesh_model(fa.Manipulator((ARM,), (90.0,)), elements_per_arm=n)
    K_full, M_full = global_matrices(mesh)
    K, _ = apply_boundary_conditions(K_full, M_full, mesh)
    G1, _ = apply_boundary_conditions(
        geometric_stiffness_matrix(mesh, np.ones(mesh.n_elements)), M_full, mesh
    )
    lam = la.eigh(G1.toarray(), K.toarray(), eigvals_only=True)  # 1 / P
    return 1.0 / lam.max(), K.toarray(), G1.toarray()


def test_euler_buckling_of_the_clamped_free_column():
    """P_cr = pi^2 E I / (4 L^2), from above (Rayleigh-Ritz), converging as h^4."""
    p_euler = np.pi**2 * E * I / (4 * ARM.length**2)
    errors = []
    for n in (1, 2, 4, 8):
        p, K, G1 = _critical_load(n)
        errors.append(p / p_euler - 1)
    assert all(e > 0 for e in errors)
    assert errors[-1] < 3e-6  # 2.06e-6 at 8 elements
    assert errors[0] < 0.01  # one element: 0.75 % (the classical 2.486 E I / L^2)
    assert all(errors[k + 1] < errors[k] / 14 for k in range(3))  # h^4: ratios 14.7-15.9
    # det(K + K_G(-P)) changes sign at P_cr: K + K_G(-P) is positive definite just below only
    p, K, G1 = _critical_load(8)
    assert np.linalg.eigvalsh(K - 0.999 * p * G1).min() > 0
    assert np.linalg.eigvalsh(K - 1.001 * p * G1).min() < 0


def _simply_supported(n, length=2.0):
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(length, 0.0)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=n)
    f.support(a, u=True, v=True, theta=False)
    f.support(b, u=False, v=True, theta=False)
    return mesh_model(f)


@pytest.mark.parametrize("tension", [0.0, 50.0, 500.0])
def test_tensioned_simply_supported_beam(tension):
    """omega1^2 = (pi/L)^4 E I / (rho S) + (pi/L)^2 N / (rho S), converging from above."""
    length = 2.0
    k = np.pi / length
    exact = np.sqrt((k**4 * E * I + k**2 * tension) / (RHO * S))
    errors = []
    for n in (4, 8, 16):
        mesh = _simply_supported(n, length)
        K_full, M_full = global_matrices(mesh)
        K_full = K_full + geometric_stiffness_matrix(mesh, np.full(mesh.n_elements, tension))
        K, M = apply_boundary_conditions(K_full, M_full, mesh)
        w2 = la.eigh(K.toarray(), M.toarray(), eigvals_only=True)
        errors.append(np.sqrt(w2.min()) / exact - 1)
    assert all(e > -1e-12 for e in errors)
    assert errors[-1] < 2e-6
    assert errors[2] < errors[1] < errors[0]


def test_centrifugal_axial_force_along_a_straight_arm():
    """N(s) = rho S Omega^2 (R^2 - s^2) / 2 + m Omega^2 R, each element its mean (exact)."""
    omega, tip = 6.0, 0.4
    robot = fa.Manipulator((ARM,), (30.0,), tip_mass=tip)
    mesh = mesh_model(robot, elements_per_arm=8)
    N = prestress_axial_forces(mesh, gravity=0.0, base_rate=omega)
    R = ARM.length
    s = np.linspace(0.0, R, 9)
    # mean over each element of the closed form (a quadratic: Simpson's rule is exact)
    closed = lambda x: RHO * S * omega**2 * (R**2 - x**2) / 2 + tip * omega**2 * R  # noqa: E731
    mean = (closed(s[:-1]) + 4 * closed((s[:-1] + s[1:]) / 2) + closed(s[1:])) / 6
    assert np.allclose(N, mean, rtol=1e-9)


def test_rotating_cantilever_southwell_coefficients():
    """In-plane modes of a cantilever turning about its root: omega^2 = omega0^2 +
    (K_n - 1) Omega^2, Southwell's K1 = 1.1935 and K2 = 6.4814 (zero hub radius), the -1
    being the spin softening of the in-plane motion."""
    robot = fa.Manipulator((ARM,), (0.0,))
    w0 = _modal(robot, elements_per_arm=40, n_modes=2).omega
    w = _modal(robot, elements_per_arm=40, n_modes=2, base_rate=5.0).omega
    coefficient = (w**2 - w0**2) / 5.0**2 + 1.0
    assert coefficient == pytest.approx([1.1935, 6.4814], rel=2e-3)


def test_gravity_on_the_paper_robot():
    """The weight's prestress on omega1: -0.250 % with the arm up (theta1 = 90, theta2 = -15;
    Exudyn: -0.25 %), +0.035 % horizontal (theta1 = 0, theta2 = -15), none when both arms
    are horizontal (no axial force in linear statics)."""
    up = fa.paper_manipulator().with_angles((90.0, -15.0))
    change = _modal(up, gravity=G).omega[0] / _modal(up).omega[0] - 1
    assert change == pytest.approx(-2.4974e-3, rel=2e-3)
    level = fa.paper_manipulator().with_angles((0.0, -15.0))
    change = _modal(level, gravity=G).omega[0] / _modal(level).omega[0] - 1
    assert change == pytest.approx(3.479e-4, rel=2e-3)
    flat = fa.paper_manipulator().with_angles((0.0, 0.0))
    assert _modal(flat, gravity=G).omega[0] == _modal(flat).omega[0]


def test_omega1_depends_on_theta1_only_with_gravity():
    """Without the weight omega1 is the same at every theta1; with it, it is periodic in
    360 deg, lowest with the arms up and highest with them hanging down."""
    angles = [-90.0, 0.0, 90.0, 270.0, 450.0]

    def omega1(theta1, g):
        robot = fa.paper_manipulator().with_angles((theta1, -15.0))
        return _modal(robot, n_modes=1, gravity=g).omega[0]

    plain = np.array([omega1(t, 0.0) for t in angles])
    assert np.all(rel(plain, plain[0]) < 1e-10)
    heavy = np.array([omega1(t, G) for t in angles])
    assert rel(heavy[0], heavy[3]) < 1e-10 and rel(heavy[2], heavy[4]) < 1e-10
    assert heavy[2] < heavy[1] < heavy[0]
    assert rel(heavy[0], heavy[2]) > 4e-3


def test_methods_agree_and_defaults_are_unchanged():
    robot = fa.paper_manipulator().with_angles((90.0, -15.0))
    ref = _modal(robot, gravity=G).omega
    for method in ("eigh", "sparse"):
        assert np.all(rel(_modal(robot, gravity=G, method=method).omega, ref) < 1e-7)
    base = fa.modal(robot)
    zero = fa.modal(robot, gravity=0.0, base_rate=0.0)
    assert np.array_equal(base.omega, zero.omega) and np.array_equal(base.modes, zero.modes)
    assert _modal(robot, gravity=G).K.nnz == base.K.nnz


def test_refusals():
    robot = fa.paper_manipulator()
    with pytest.raises(ValueError, match="method 'opensees' has no prestress"):
        fa.modal(robot, gravity=G, method="opensees")
    with pytest.raises(ValueError, match="clamped"):
        fa.modal(fa.paper_manipulator(base="pinned"), gravity=G)
    with pytest.raises(ValueError, match="gravity must be a finite number"):
        fa.modal(robot, gravity=float("nan"))
    with pytest.raises(ValueError, match="base_rate"):
        fa.modal(robot, base_rate="fast")
    with pytest.raises(ValueError, match=r"buckles under its own weight: λ_cr = 0\.0\d+ < 1 "):
        fa.modal(robot.with_angles((90.0, 0.0)), gravity=1e5)


def test_cli_gravity(capsys):
    assert main(["modal", "--gravity", "9.81", "--theta1", "90", "--theta2", "-15", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    robot = fa.paper_manipulator().with_angles((90.0, -15.0))
    assert data["omega_rad_s"][0] == _modal(robot, gravity=G).omega[0]
    assert data["gravity_m_s2"] == G and data["base_rate_rad_s"] == 0.0
    assert main(["modal", "--json"]) == 0
    assert "gravity_m_s2" not in json.loads(capsys.readouterr().out)
    assert main(["modal", "--base-rate", "3", "--modes", "2"]) == 0
    assert "base rate 3 rad/s" in capsys.readouterr().out


# --- issue 20: the axial force as it varies along each element, and the distance to buckling ---

SCALE = np.sqrt(E * I / (RHO * S * ARM.length**4))  # omega = sqrt(mu) * SCALE
COLUMN = fa.Manipulator((ARM,), (90.0,))  # standing, clamped at the base
LEVEL = fa.Manipulator((ARM,), (0.0,))  # turning about its root in its plane
GAMMA = 4.0  # q L^3 / (E I) of the standing column
LAM = 12.0  # Omega sqrt(rho S L^4 / (E I)) of the rotating cantilever
G_COLUMN = GAMMA * E * I / (RHO * S * ARM.length**3)


def test_series_reference_reproduces_the_published_values():
    """The power series of tests/series_reference.py against print: Greenhill's 7.837
    (Timoshenko and Gere 1961, sec. 2.10), Wright et al. (1982) Table 1 flapwise
    sqrt(mu) = 3.5160 (lam = 0) and 13.1702 (lam = 12), to the digits printed."""
    import series_reference as sr

    assert round(sr.greenhill_gamma(), 3) == 7.837
    assert round(np.sqrt(sr.rotating_cantilever_mu(0.0, in_plane=False)), 4) == 3.5160
    assert round(np.sqrt(sr.rotating_cantilever_mu(LAM, in_plane=False)), 4) == 13.1702
    # more terms change nothing at double precision: the series has converged
    more = sr.TERMS
    try:
        sr.TERMS = 2 * more
        assert sr.standing_column_mu(GAMMA) == pytest.approx(sr.standing_column_mu(4.0), 0)
    finally:
        sr.TERMS = more


def test_geometric_stiffness_profile_is_the_shape_functions_integral():
    """K_G of a quadratic N(xi) through (N0, Nh, N1) = integral N (dH/dx)^T (dH/dx) dx, by
    6-point Gauss (exact for the degree-6 integrand); the string term takes the mean."""
    n0, nh, n1, L = -350.0, 120.0, 40.0, 0.3
    x, w = np.polynomial.legendre.leggauss(6)
    s = (x + 1) / 2
    N = n0 * (1 - s) * (1 - 2 * s) + nh * 4 * s * (1 - s) + n1 * s * (2 * s - 1)
    dh = np.stack(
        [(-6 * s + 6 * s**2) / L, 1 - 4 * s + 3 * s**2, (6 * s - 6 * s**2) / L, -2 * s + 3 * s**2]
    )
    kg = np.zeros((6, 6))
    kg[np.ix_([1, 2, 4, 5], [1, 2, 4, 5])] = (dh * N * w * L / 2) @ dh.T
    mean = float(N @ w) / 2
    kg[np.ix_([0, 3], [0, 3])] = mean / L * np.array([[1, -1], [-1, 1]])
    got = el.geometric_stiffness_profile([n0, nh, n1], L)
    assert np.allclose(got, kg, rtol=1e-13, atol=1e-9 * np.abs(kg).max())
    stack = el.geometric_stiffness_profile([[n0, nh, n1], [1.0, 1.0, 1.0]], [L, 2 * L])
    assert np.allclose(stack[1], el.geometric_stiffness(1.0, 2 * L))
    with pytest.raises(ValueError, match="profile must have a last axis of 3"):
        el.geometric_stiffness_profile([1.0, 2.0], L)


def test_axial_force_profile_is_the_closed_form():
    """Standing column: N(s) = -q (L - s), q = rho S g; turning arm with a tip mass m:
    N(s) = rho S Omega^2 (R^2 - s^2) / 2 + m Omega^2 R, at both ends and the middle of every
    element (the static solution is nodally exact, N' = -p within the element)."""
    from flexarm.prestress import prestress_axial_profile

    mesh = mesh_model(COLUMN, elements_per_arm=7)
    got = prestress_axial_profile(mesh, gravity=G)
    s = np.linspace(0.0, ARM.length, 8)
    at = np.column_stack([s[:-1], (s[:-1] + s[1:]) / 2, s[1:]])
    want = -RHO * S * G * (ARM.length - at)
    assert np.allclose(got, want, rtol=1e-9, atol=1e-12 * RHO * S * G)
    omega, tip = 6.0, 0.4
    mesh = mesh_model(fa.Manipulator((ARM,), (30.0,), tip_mass=tip), elements_per_arm=7)
    got = prestress_axial_profile(mesh, gravity=0.0, base_rate=omega)
    R = ARM.length
    want = RHO * S * omega**2 * (R**2 - at**2) / 2 + tip * omega**2 * R
    assert np.allclose(got, want, rtol=1e-9)


def _prestressed_errors(n):
    """Relative errors on n elements: omega1 of the standing column (gamma = 4), the flapwise
    omega of the rotating cantilever (lam = 12, sqrt(omega^2 + Omega^2): the Euler-Bernoulli
    M_t is M, so the spin softening is exact) and its in-plane omega1, and Greenhill's
    critical load from the column's buckling factor; with the results' own estimates."""
    import series_reference as sr

    col = _modal(COLUMN, elements_per_arm=n, n_modes=1, gravity=G_COLUMN)
    rate = LAM * SCALE
    rot = _modal(LEVEL, elements_per_arm=n, n_modes=1, base_rate=rate)
    flap = np.sqrt(rot.omega[0] ** 2 + rate**2)
    errors = np.array(
        [
            col.omega[0] / (np.sqrt(sr.standing_column_mu(GAMMA)) * SCALE) - 1,
            flap / (np.sqrt(sr.rotating_cantilever_mu(LAM, in_plane=False)) * SCALE) - 1,
            rot.omega[0] / (np.sqrt(sr.rotating_cantilever_mu(LAM)) * SCALE) - 1,
            GAMMA * col.buckling_factor / sr.greenhill_gamma() - 1,
        ]
    )
    estimates = np.array([col.error_estimate[0], rot.error_estimate[0], rot.error_estimate[0], 0])
    return errors, estimates


def test_prestressed_frequencies_converge_as_h4():
    """Relative errors (issue 20; series of tests/series_reference.py), measured:

    ========  ========  =========  ========  =========
    elements  column    flapwise   in-plane  Greenhill
    ========  ========  =========  ========  =========
    10        +2.8e-06  +3.3e-05   +1.9e-04  +5.5e-06
    20        +1.7e-07  +2.1e-06   +1.3e-05  +3.4e-07
    25        +7.2e-08  +8.8e-07   +5.2e-06  +1.4e-07
    40        +1.1e-08  +1.4e-07   +8.0e-07  +2.1e-08
    ========  ========  =========  ========  =========

    (one mean force per element, before: -3.4e-4 / +3.4e-4 in-plane at 25 elements, order 2).
    At 25 elements the column, the flapwise coefficient and Greenhill are within 1e-6 of the
    series; the in-plane omega1 of the turn carries the flapwise error times
    omega_flap^2 / omega_in^2 = 5.9. The order on 10 / 20 / 40 elements is 4 (3.8 to 4.2);
    every error is far above the results' own round-off estimates.
    """
    errors = {n: _prestressed_errors(n) for n in (10, 20, 25, 40)}
    e25, est25 = errors[25]
    assert np.all(np.abs(e25[[0, 1, 3]]) < 1e-6)
    assert np.all(np.abs(e25) > 100 * est25)  # discretization, not round-off
    assert np.all(e25 > 0)  # Rayleigh-Ritz: from above
    order = np.log2(
        np.abs(np.stack([errors[10][0] / errors[20][0], errors[20][0] / errors[40][0]]))
    )
    assert np.all((order > 3.8) & (order < 4.2)), order


def _upright_gamma_factor():
    """lambda_cr of the Table I robot straight up under g = 9.81: a standing column of
    length 2L, Greenhill's gamma_cr E I / (rho S (2L)^3 g) (series_reference)."""
    import series_reference as sr

    return sr.greenhill_gamma() * E * I / (RHO * S * (2 * ARM.length) ** 3 * G)


def test_buckling_factor_of_the_paper_robot():
    """The straight robot arm up (theta = 90, 0) is Greenhill's column of length 2 L:
    lambda_cr = 196.23, from above and as h^4 (21 nodes: +5.5e-6, 41: +3.4e-7); bent at the
    elbow (90, -15) it is 199.92. Without prestress there is no factor."""
    want = _upright_gamma_factor()
    up = fa.paper_manipulator(joint_angles_deg=(90.0, 0.0))
    errors = [_modal(up, nodes=n, gravity=G).buckling_factor / want - 1 for n in (21, 41)]
    assert 0 < errors[1] < errors[0] < 1e-5
    assert 3.8 < np.log2(errors[0] / errors[1]) < 4.2
    bent = _modal(fa.paper_manipulator(joint_angles_deg=(90.0, -15.0)), gravity=G)
    assert bent.buckling_factor == pytest.approx(199.92, abs=0.01)
    assert fa.modal(up).buckling_factor is None
    # tension everywhere (arm hanging down): no multiple of the weight buckles it
    assert _modal(up.with_angles((-90.0, 0.0)), gravity=G).buckling_factor == float("inf")


def test_near_buckling_warns_and_past_it_refuses_with_the_factor():
    """At 0.95 of the buckling weight the solve warns with lambda_cr = 1.05; at 1.03 times
    it refuses in one line with lambda_cr = 0.971 (issue 20); eigh and sparse alike."""
    up = fa.paper_manipulator(joint_angles_deg=(90.0, 0.0))
    g_cr = G * _modal(up, gravity=G).buckling_factor  # this mesh's own critical g
    with pytest.warns(BucklingWarning, match=r"λ_cr = 1\.05 "):
        r = fa.modal(up, gravity=0.95 * g_cr)
    assert r.buckling_factor == pytest.approx(1 / 0.95, rel=1e-9)
    for method in ("cholesky", "eigh", "sparse"):
        with pytest.raises(ValueError, match=r"buckles under its own weight: λ_cr = 0\.971 < 1 "):
            fa.modal(up, gravity=1.03 * g_cr, method=method)


def test_cli_reports_the_buckling_factor(capsys):
    args = ["modal", "--gravity", "9.81", "--theta1", "90", "--theta2", "0", "--modes", "1"]
    assert main([*args, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    up = fa.paper_manipulator(joint_angles_deg=(90.0, 0.0))
    assert data["buckling_factor"] == _modal(up, gravity=G).buckling_factor
    assert main(args) == 0
    assert "distance to buckling: the load buckles the model at λ_cr = 196.2" in (
        capsys.readouterr().out
    )
    assert main(["modal", "--gravity", "9.81", "--theta1", "-90", "--theta2", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["buckling_factor"] is None  # inf: never
