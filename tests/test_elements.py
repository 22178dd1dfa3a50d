"""Element matrices (Eq. 1-3, 9) against their derivation from the shape functions.

The sympy derivations (flexarm.study.verification.symbolic) are integrated on first use, inside the
tests, and cached: collecting this module costs no integration.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shared import ARM, RHO, E, I, S

from flexarm import elements as el
from flexarm._numerics import AXIAL, BENDING, shear_modulus
from flexarm.study.verification import symbolic

BENDING_BLOCK = np.ix_(BENDING, BENDING)
AXIAL_BLOCK = np.ix_(AXIAL, AXIAL)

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
    eb_k, eb_m = symbolic.euler_bernoulli_functions()
    K = el.stiffness(p["E"], p["area"], p["inertia"], p["length"])
    M = el.consistent_mass(p["rho"], p["area"], p["length"])
    assert _rel(K, eb_k(p["E"], p["area"], p["inertia"], p["length"])) < 1e-12
    assert _rel(M, eb_m(p["rho"], p["area"], p["length"])) < 1e-12


@settings(max_examples=25, deadline=None)
@given(props, st.floats(0.1, 1.0), st.floats(0.5, 1.0))
def test_timoshenko_matrices_equal_shape_function_derivation(p, g_ratio, kappa):
    timo_k, timo_m = symbolic.timoshenko_functions()
    eb_k, _ = symbolic.euler_bernoulli_functions()
    G_ = g_ratio * p["E"]
    args = (p["E"], G_, p["area"], p["inertia"], p["length"], kappa, p["rho"])
    K = el.timoshenko_stiffness(p["E"], G_, p["area"], p["inertia"], p["length"], kappa)
    phi = el.shear_parameter(p["E"], G_, p["area"], p["inertia"], p["length"], kappa)
    M = el.timoshenko_mass(p["rho"], p["area"], p["inertia"], p["length"], phi)
    assert _rel(K[BENDING_BLOCK], timo_k(*args)) < 1e-10
    assert _rel(M[BENDING_BLOCK], timo_m(*args)) < 1e-10
    eb = np.asarray(eb_k(p["E"], p["area"], p["inertia"], p["length"]))
    assert _rel(K[AXIAL_BLOCK], eb[AXIAL_BLOCK]) < 1e-12


def test_timoshenko_tends_to_euler_bernoulli_for_slender_elements():
    G_ = shear_modulus(E, ARM.poisson)  # Table I aluminium, nu = 0.33
    diffs = []
    for length in (0.1, 1.0, 10.0):
        phi = el.shear_parameter(E, G_, S, I, length)
        kt = el.timoshenko_stiffness(E, G_, S, I, length)
        mt = el.timoshenko_mass(RHO, S, 0.0, length, phi)
        diffs.append(_rel(kt, el.stiffness(E, S, I, length)))
        assert _rel(mt, el.consistent_mass(RHO, S, length)) < 10 * phi
    assert diffs[0] > diffs[1] > diffs[2]
    assert diffs[2] < 1e-5  # phi = 12 E I / (kappa G S L^2) ~ 3e-6 at L = 10 m


def test_printed_misprints_are_corrected():
    """Eq. 2 prints Ke[5, 1] = 6L (not 6aL); Eq. 3 loses Me[5, 1] = -13L; both are symmetric."""
    Lh = 0.25  # one element of the 9-node mesh
    K = el.stiffness(E, S, I, Lh)
    M = el.consistent_mass(RHO, S, Lh)
    a = E * I / Lh**3
    assert K[5, 1] == pytest.approx(6 * a * Lh)
    assert M[5, 1] == pytest.approx(-13 * Lh * RHO * S * Lh / 420)
    np.testing.assert_array_equal(K, K.T)
    np.testing.assert_array_equal(M, M.T)


def test_symbolic_derivation_finds_the_printed_misprints():
    """The paper's printed Eq. 2 differs from the derivation in Ke[5, 1] only; the printed
    row 6 of Eq. 3 from column 2 on."""
    K = symbolic.in_paper_notation(symbolic.derived_stiffness())
    assert [e[0] for e in symbolic.misprints(symbolic.printed_stiffness(), K)] == [(5, 1)]
    M = symbolic.derived_mass() / (symbolic.rho * symbolic.S * symbolic.L / 420)
    wrong = [e[0] for e in symbolic.misprints(symbolic.printed_mass(), M)]
    assert wrong == [(5, j) for j in range(1, 6)]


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
    stack = el.stiffness(E, S, I, lengths)
    assert stack.shape == (3, 6, 6)
    for k_, Lh in enumerate(lengths):
        np.testing.assert_array_equal(stack[k_], el.stiffness(E, S, I, Lh))
