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
from flexarm.prestress import prestress_axial_forces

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
    with pytest.raises(ValueError, match="method 'exact' has no prestress"):
        fa.modal(robot, gravity=G, method="exact")
    with pytest.raises(ValueError, match="clamped"):
        fa.modal(fa.paper_manipulator(base="pinned"), gravity=G)
    with pytest.raises(ValueError, match="gravity must be a finite number"):
        fa.modal(robot, gravity=float("nan"))
    with pytest.raises(ValueError, match="base_rate"):
        fa.modal(robot, base_rate="fast")
    with pytest.raises(ValueError, match="buckling"):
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
