"""The exact dynamic stiffness of one member (flexarm.references.dynamic_stiffness): its
low-frequency Taylor terms are the FEM element of Eq. 2-3 (Euler-Bernoulli) and the
interdependent-interpolation element (Timoshenko), and its clamped-clamped counts J0 are the
roots of ``cos(lambda) cosh(lambda) = 1`` and of the bar, counted directly."""

import numpy as np
import pytest
from shared import ARM, RHO, E, I, S

from flexarm import elements as el
from flexarm._numerics import shear_modulus
from flexarm.references import dynamic_stiffness as ds
from flexarm.study.verification.closed_forms import bending_omega, clamped_clamped_roots

C_BAR = np.sqrt(E / RHO)
#: kappa G S of the Table I section (Timoshenko)
SHEAR = ARM.shear_coefficient * shear_modulus(E, ARM.poisson) * S


@pytest.mark.parametrize("omega", [0.0, 1e-3, 1.0])
def test_dynamic_stiffness_at_low_frequency_is_ke_minus_omega2_me(omega):
    """D(omega) = Ke - omega^2 Me + O(omega^4), with the FEM matrices of Eq. 2-3."""
    d = ds.member_dynamic_stiffness(E, RHO, S, I, 0.7, omega)
    k, m = el.stiffness(E, S, I, 0.7), el.consistent_mass(RHO, S, 0.7)
    assert np.allclose(d, d.T, rtol=0, atol=1e-13 * np.abs(d).max())
    assert np.abs(d - (k - omega**2 * m)).max() <= 1e-12 * np.abs(k).max()


def test_consistent_mass_is_minus_the_omega2_derivative_of_the_dynamic_stiffness():
    """The Taylor coefficient of omega^2 in D(omega) is -Me (Eq. 3): (D(w) - Ke) / w^2 at w
    and 2w, with a Richardson step that removes the omega^4 term."""
    k, m = el.stiffness(E, S, I, 0.7), el.consistent_mass(RHO, S, 0.7)
    w = 20.0
    d1, d2 = (ds.member_dynamic_stiffness(E, RHO, S, I, 0.7, x) for x in (w, 2 * w))
    slope = (4 * (d1 - k) / w**2 - (d2 - k) / (2 * w) ** 2) / 3
    np.testing.assert_allclose(slope, -m, rtol=0, atol=1e-6 * np.abs(m).max())


def test_bending_series_and_closed_forms_agree_where_they_meet():
    lam = np.linspace(1.0, 2.5, 16)
    series, closed = ds.bending_series(lam), ds.bending_closed(lam)
    np.testing.assert_allclose(series, closed, rtol=1e-13)


def test_dynamic_stiffness_survives_huge_lambda():
    d = ds.bending_dynamic_stiffness(E, RHO, S, I, 1.0, 1e9)  # lambda ~ 4700: cosh overflows
    assert np.isfinite(d).all()


def test_clamped_bending_count_matches_brute_force_root_counting():
    """The Williams-Wittrick j = i - (1 - (-1)^i sgn(1 - cC)) / 2 against the roots of
    cos cosh = 1 counted directly, on a fine grid of lambda between and near the roots."""
    lam_roots = clamped_clamped_roots(12)
    lam = np.concatenate(
        [np.linspace(0.01, 40.0, 4001), lam_roots * (1 - 1e-9), lam_roots * (1 + 1e-9)]
    )
    omega = bending_omega(lam, E, I, RHO, S, 1.0)
    counted = ds.clamped_bending_count(E, RHO, S, I, 1.0, omega)
    brute = np.searchsorted(lam_roots, lam)  # roots strictly below lambda
    np.testing.assert_array_equal(counted, brute)


def test_clamped_axial_count():
    mu = np.array([0.5, np.pi * (1 - 1e-9), np.pi * (1 + 1e-9), 7.0, 10.0])
    counted = ds.clamped_axial_count(E, RHO, 1.0, mu * C_BAR)
    np.testing.assert_array_equal(counted, [0, 0, 1, 2, 3])


@pytest.mark.parametrize("length", [0.05, 1.0])
def test_timoshenko_dynamic_stiffness_taylor_terms_are_the_fem_element(length):
    """D(0) is the interdependent-interpolation stiffness and -dD/d omega^2 at 0 its consistent
    mass (Friedman and Kosmatka 1993): the element is the exact static solution, so its
    consistent mass is the first Taylor term. A stubby piece (phi = 4.6) and a slender one."""
    G = shear_modulus(E, ARM.poisson)
    ks = SHEAR
    bend = np.ix_([1, 2, 4, 5], [1, 2, 4, 5])
    k = el.timoshenko_stiffness(E, G, S, I, length)[bend]
    m = el.timoshenko_mass(RHO, S, I, length, el.shear_parameter(E, G, S, I, length))[bend]
    d0 = ds.timoshenko_bending_dynamic_stiffness(E, ks, RHO, S, I, length, 0.0)
    np.testing.assert_allclose(d0, k, rtol=0, atol=1e-11 * np.abs(k).max())
    w = 1e-3 * ds.timoshenko_clamped_bound(E, ks, RHO, S, I, length)
    d1, d2 = (
        ds.timoshenko_bending_dynamic_stiffness(E, ks, RHO, S, I, length, x) for x in (w, 2 * w)
    )
    slope = (4 * (d1 - k) / w**2 - (d2 - k) / (2 * w) ** 2) / 3
    np.testing.assert_allclose(slope, -m, rtol=0, atol=1e-6 * np.abs(m).max())
