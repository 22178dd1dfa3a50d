"""Element matrices (Eq. 1-3, 9) against their derivation from the shape functions."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from flexarm import elements as el

x, L, E, A, I, rho, G, k = sp.symbols("x L E A I rho G kappa", positive=True)


def _euler_bernoulli_symbolic():
    """Ke, Me from linear axial and Hermite cubic bending shape functions, exact integration."""
    xi = x / L
    axial = [1 - xi, 0, 0, xi, 0, 0]
    bend = [
        0,
        1 - 3 * xi**2 + 2 * xi**3,
        L * (xi - 2 * xi**2 + xi**3),
        0,
        3 * xi**2 - 2 * xi**3,
        L * (xi**3 - xi**2),
    ]
    Nu, Nv = sp.Matrix([axial]), sp.Matrix([bend])
    Ke = sp.integrate(
        E * A * Nu.diff(x).T * Nu.diff(x) + E * I * Nv.diff(x, 2).T * Nv.diff(x, 2), (x, 0, L)
    )
    Me = sp.integrate(rho * A * (Nu.T * Nu + Nv.T * Nv), (x, 0, L))
    return sp.lambdify((E, A, I, L), Ke), sp.lambdify((rho, A, L), Me)


def _timoshenko_symbolic():
    """Timoshenko element from the exact homogeneous solution (v cubic, psi quadratic).

    With no distributed load, kappa G A (v'' - psi') = 0 and E I psi'' + kappa G A (v' - psi) = 0
    give psi = v' + 6 E I a3 / (kappa G A) for v = a0 + a1 x + a2 x^2 + a3 x^3; the four
    coefficients follow from the nodal values (v1, psi1, v2, psi2).
    """
    a = sp.symbols("a0:4")
    v = a[0] + a[1] * x + a[2] * x**2 + a[3] * x**3
    psi = v.diff(x) + 6 * E * I * a[3] / (k * G * A)
    nodal = sp.Matrix([v.subs(x, 0), psi.subs(x, 0), v.subs(x, L), psi.subs(x, L)])
    C = nodal.jacobian(a)
    basis = sp.Matrix([[f.diff(ai) for ai in a] for f in (v, psi)]) * C.inv()  # rows: v, psi
    Nv, Npsi = basis[0, :], basis[1, :]
    gamma = Nv.diff(x) - Npsi
    Kb = sp.integrate(
        E * I * Npsi.diff(x).T * Npsi.diff(x) + k * G * A * gamma.T * gamma, (x, 0, L)
    )
    Mb = sp.integrate(rho * A * Nv.T * Nv + rho * I * Npsi.T * Npsi, (x, 0, L))
    Kb, Mb = sp.simplify(Kb), sp.simplify(Mb)
    args = (E, G, A, I, L, k, rho)
    return sp.lambdify(args, Kb), sp.lambdify(args, Mb)


EB_K, EB_M = _euler_bernoulli_symbolic()
TIMO_K, TIMO_M = _timoshenko_symbolic()
BENDING = np.ix_([1, 2, 4, 5], [1, 2, 4, 5])

props = st.fixed_dictionaries(
    {
        "E": st.floats(1e9, 3e11),
        "area": st.floats(1e-5, 1e-2),
        "inertia": st.floats(1e-10, 1e-5),
        "length": st.floats(0.01, 5.0),
        "rho": st.floats(500.0, 9000.0),
    }
)


def _rel(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(b).max()


@settings(max_examples=25, deadline=None)
@given(props)
def test_euler_bernoulli_matrices_equal_shape_function_derivation(p):
    K = el.stiffness(p["E"], p["area"], p["inertia"], p["length"])
    M = el.consistent_mass(p["rho"], p["area"], p["length"])
    assert _rel(K, EB_K(p["E"], p["area"], p["inertia"], p["length"])) < 1e-12
    assert _rel(M, EB_M(p["rho"], p["area"], p["length"])) < 1e-12


@settings(max_examples=25, deadline=None)
@given(props, st.floats(0.1, 1.0), st.floats(0.5, 1.0))
def test_timoshenko_matrices_equal_shape_function_derivation(p, g_ratio, kappa):
    G_ = g_ratio * p["E"]
    args = (p["E"], G_, p["area"], p["inertia"], p["length"], kappa, p["rho"])
    K = el.timoshenko_stiffness(p["E"], G_, p["area"], p["inertia"], p["length"], kappa)
    phi = el.shear_parameter(p["E"], G_, p["area"], p["inertia"], p["length"], kappa)
    M = el.timoshenko_mass(p["rho"], p["area"], p["inertia"], p["length"], phi)
    assert _rel(K[BENDING], TIMO_K(*args)) < 1e-10
    assert _rel(M[BENDING], TIMO_M(*args)) < 1e-10
    axial = np.ix_([0, 3], [0, 3])
    eb = EB_K(p["E"], p["area"], p["inertia"], p["length"])
    assert _rel(K[axial], eb[axial]) < 1e-12


def test_timoshenko_tends_to_euler_bernoulli_for_slender_elements():
    E_, A_, I_, rho_ = 71e9, 0.0012, 9e-8, 2710.0
    G_ = E_ / 2.66
    diffs = []
    for length in (0.1, 1.0, 10.0):
        phi = el.shear_parameter(E_, G_, A_, I_, length)
        kt = el.timoshenko_stiffness(E_, G_, A_, I_, length)
        mt = el.timoshenko_mass(rho_, A_, 0.0, length, phi)
        diffs.append(_rel(kt, el.stiffness(E_, A_, I_, length)))
        assert _rel(mt, el.consistent_mass(rho_, A_, length)) < 10 * phi
    assert diffs[0] > diffs[1] > diffs[2]
    assert diffs[2] < 1e-5  # phi = 12 E I / (kappa G A L^2) ~ 3e-6 at L = 10 m


def test_printed_misprints_are_corrected():
    """Eq. 2 prints Ke[5, 1] = 6L (not 6aL); Eq. 3 loses Me[5, 1] = -13L; both are symmetric."""
    K = el.stiffness(71e9, 0.0012, 9e-8, 0.25)
    M = el.consistent_mass(2710.0, 0.0012, 0.25)
    a, Lh = 71e9 * 9e-8 / 0.25**3, 0.25
    assert K[5, 1] == pytest.approx(6 * a * Lh)
    assert M[5, 1] == pytest.approx(-13 * Lh * 2710.0 * 0.0012 * Lh / 420)
    np.testing.assert_array_equal(K, K.T)
    np.testing.assert_array_equal(M, M.T)


@settings(max_examples=30, deadline=None)
@given(props, st.floats(-2 * np.pi, 2 * np.pi))
def test_global_element_has_three_rigid_body_modes(p, beta):
    """A free element in any orientation: K has rank 3, with translations and rotation null."""
    K = el.to_global(el.stiffness(p["E"], p["area"], p["inertia"], p["length"]), beta)
    M = el.to_global(el.consistent_mass(p["rho"], p["area"], p["length"]), beta)
    c, s, Lh = np.cos(beta), np.sin(beta), p["length"]
    rigid = np.array([[1, 0, 0, 1, 0, 0], [0, 1, 0, 0, 1, 0], [0, 0, 1, -s * Lh, c * Lh, 1]]).T
    assert np.abs(K @ rigid).max() < 1e-9 * np.abs(K).max()
    eig_k = np.linalg.eigvalsh(K)
    assert np.sum(eig_k > 1e-9 * eig_k.max()) == 3
    assert np.linalg.eigvalsh(M).min() > 0
    mass = rigid[:, 0] @ M @ rigid[:, 0]
    assert mass == pytest.approx(p["rho"] * p["area"] * Lh, rel=1e-12)


def test_rotation_is_equation_9_on_both_nodes():
    b = 0.3
    T3 = np.array([[np.cos(b), np.sin(b), 0], [-np.sin(b), np.cos(b), 0], [0, 0, 1]])
    T = el.rotation(b)
    np.testing.assert_allclose(T[:3, :3], T3)
    np.testing.assert_allclose(T[3:, 3:], T3)
    np.testing.assert_array_equal(T[:3, 3:], 0)
    # a global displacement along the element's axis is a pure local axial displacement
    np.testing.assert_allclose(
        T @ [np.cos(b), np.sin(b), 0, 0, 0, 0], [1, 0, 0, 0, 0, 0], atol=1e-15
    )


def test_vectorized_stack_equals_one_by_one():
    lengths = np.array([0.1, 0.5, 2.0])
    stack = el.stiffness(71e9, 0.0012, 9e-8, lengths)
    assert stack.shape == (3, 6, 6)
    for k_, Lh in enumerate(lengths):
        np.testing.assert_array_equal(stack[k_], el.stiffness(71e9, 0.0012, 9e-8, Lh))
