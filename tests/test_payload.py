"""The payload and hub studies of notebook 12 (:mod:`flexarm.motion.payload`): the cantilever
with a tip mass and rotary inertia against its frequency equation, the base's moment of
inertia, the spring base's limits and inverse, and the shaper's payload robustness against the
one-mode closed form."""

import numpy as np
import pandas as pd
import pytest
import scipy.optimize as so
from shared import ARM, RHO, E, I, S, rel

import flexarm as fa
from flexarm import motion as dyn
from flexarm.motion import payload as pl


def tip_mass_roots(mu, j=0.0, n=3):
    """Roots lambda of the clamped-free beam with a tip mass ``mu = m / (rho S L)`` and a tip
    rotary inertia ``j = J / (rho S L^3)``; ``omega = lambda^2 sqrt(EI / (rho S L^4))``. The
    4x4 determinant of the boundary conditions (w = w' = 0 at the root; at the tip
    ``EI w'' = omega^2 J w'`` and ``EI w''' = -omega^2 m w``)."""

    def det(lam):
        ch, sh, c, s = np.cosh(lam), np.sinh(lam), np.cos(lam), np.sin(lam)
        a, b = j * lam**3, mu * lam  # omega^2 J L / EI and omega^2 m L^3 / EI over lam^n
        rows = [
            [1, 0, 1, 0],
            [0, 1, 0, 1],
            [ch - a * sh, sh - a * ch, -c + a * s, -s - a * c],
            [sh + b * ch, ch + b * sh, s + b * c, -c + b * s],
        ]
        return np.linalg.det(rows) / np.cosh(lam)

    grid = np.linspace(0.05, 12.0, 4000)
    values = [det(x) for x in grid]
    roots = [
        so.brentq(det, a, b, xtol=1e-14)
        for a, b, fa_, fb in zip(grid[:-1], grid[1:], values[:-1], values[1:], strict=True)
        if fa_ * fb < 0
    ]
    return np.array(roots[:n])


def test_tip_mass_frequency_equation_reduces_to_the_textbook_cantilever():
    assert abs(tip_mass_roots(0.0)[0] - 1.875104069) < 1e-8
    # a tip mass equal to the beam's: lambda_1 = 1.24792 (Blevins, Table 8-8)
    assert abs(tip_mass_roots(1.0)[0] - 1.24792) < 1e-4


@pytest.mark.parametrize("m, J", [(0.5, 0.0), (2.0, 0.0), (0.5, 0.01), (0.0, 0.02)])
def test_cantilever_with_payload_matches_its_frequency_equation(m, J):
    """One Table I arm, clamped, with (m, J) at the tip: the exact method within 1e-9, the FEM
    (40 elements) within 1e-6 of the roots of the frequency equation."""
    robot = fa.Manipulator((ARM,), (0.0,), tip_mass=m, tip_inertia=J)
    scale = np.sqrt(E * I / (RHO * S * ARM.length**4))
    closed = tip_mass_roots(m / ARM.mass, J / (ARM.mass * ARM.length**2)) ** 2 * scale
    exact = fa.modal(robot, elements_per_arm=4, n_modes=4, method="exact").omega
    bending = exact[exact < 0.5 * np.pi * np.sqrt(E / RHO) / ARM.length]  # below the axial mode
    assert rel(bending[:3], closed).max() < 1e-9
    table = pl.payload_frequencies(robot, [m], [J], nodes=41, n_modes=3)
    fem = table[["omega1_rad_s", "omega2_rad_s", "omega3_rad_s"]].to_numpy()[0]
    assert rel(fem, closed).max() < 1e-6


def test_payload_frequencies_fall_with_mass_and_inertia():
    table = pl.payload_frequencies(fa.paper_manipulator(), [0, 0.5, 1, 2], [0, 0.01], nodes=9)
    assert table.omega1_change.iloc[0] == 0.0
    for _, rows in table.groupby("tip_inertia_kg_m2"):
        assert (np.diff(rows.omega1_rad_s) < 0).all() and (np.diff(rows.omega2_rad_s) < 0).all()
    for _, rows in table.groupby("tip_mass_kg"):
        assert (np.diff(rows.omega1_rad_s) < 0).all()
    half = table[(table.tip_mass_kg == 0.5) & (table.tip_inertia_kg_m2 == 0)]
    assert rel(half.omega1_rad_s.iloc[0], 34.30) < 1e-3  # the number, 9 nodes


def test_base_rotary_inertia_of_a_straight_arm():
    """``J_base = J_hub + rho S L^3 / 3 + m L^2 + J_t``: exact, the consistent mass integrates
    the rigid rotation's kinetic energy exactly."""
    J, m, Jt = 0.3, 0.5, 0.002
    robot = fa.Manipulator((ARM,), (25.0,), hub_inertia=J, tip_mass=m, tip_inertia=Jt)
    expected = J + RHO * S * ARM.length**3 / 3 + m * ARM.length**2 + Jt
    assert rel(pl.base_rotary_inertia(robot, nodes=5), expected) < 1e-13


def test_base_limits_and_the_stiffness_inverse():
    robot = fa.paper_manipulator(hub_inertia=0.5)
    limits = pl.base_limits(robot, nodes=9)
    pinned = fa.modal(fa.paper_manipulator(base="pinned", hub_inertia=0.5), nodes=9, n_modes=3)
    assert rel(limits["pinned"], pinned.omega[1:]).max() < 1e-12
    clamped = fa.modal(fa.paper_manipulator(), nodes=9, n_modes=2).omega
    assert rel(limits["clamped"], clamped).max() < 1e-12
    k = pl.stiffness_for(robot, 0.9, nodes=9)
    w1 = fa.modal(pl.spring_base(robot, k), nodes=9, n_modes=1).omega[0]
    assert rel(w1, 0.9 * limits["clamped"][0]) < 1e-5
    sweep = pl.stiffness_sweep(robot, [10.0, k], nodes=9)
    assert rel(sweep.omega1_rad_s.iloc[1], w1) < 1e-12
    assert rel(sweep.omega1_rad_s.iloc[0], sweep.rigid_oscillator_rad_s.iloc[0]) < 1e-3


@pytest.fixture(scope="module")
def quick():
    return dyn.command_for("rest-to-rest", 0.1, 1.0)


def test_shaped_residual_follows_the_one_mode_closed_form(quick):
    """Linear physics, one mode: the shaped residual over the unshaped is the shaper's
    ``V(omega1 / omega_d)`` (the weight and centripetal loads of a 1 deg move leave < 1e-3)."""
    straight = fa.paper_manipulator(joint_angles_deg=(0.0, 0.0))
    w_d = pl.design_frequency(straight, 0.0, quick, nodes=9, physics="linear")
    table = pl.payload_robustness(
        straight, [0.0, 0.3, 1.0], quick, w_d, nodes=9, n_modes=1, physics="linear"
    )
    for s in ("zv", "zvd"):
        assert (table[f"{s}_relative"] - table[f"{s}_closed_form"]).abs().max() < 1e-3
    assert table.zv_relative.iloc[0] < 1e-3 and table.zvd_relative.iloc[0] < 1e-3
    assert (table.zvd_relative.iloc[1:] < table.zv_relative.iloc[1:]).all()
    assert table.frequency_ratio.iloc[0] == 1.0 and (np.diff(table.frequency_ratio) < 0).all()


def test_tolerated_payload_interpolates_both_ends():
    masses = [0.0, 0.5, 1.0, 1.5, 2.0]
    assert pl.tolerated_payload(masses, [0.2, 0.04, 0.0, 0.04, 0.2], start=1.0) == (
        pytest.approx(0.5 - 0.5 * 0.01 / 0.16),
        pytest.approx(1.5 + 0.5 * 0.01 / 0.16),
    )
    assert pl.tolerated_payload(masses, [0.0] * 5) == (0.0, 2.0)
    with pytest.raises(ValueError, match="already above the level"):
        pl.tolerated_payload(masses, [0.2] * 5)
    table = pd.DataFrame({"tip_mass_kg": masses, "zv_relative": [0.0, 0.1, 0.3, 0.2, 0.1]})
    assert pl.worst_residual(table, "zv_relative") == (0.3, 1.0)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda c: pl.stiffness_for(fa.paper_manipulator(), 1.0), "fraction must lie in"),
        (lambda c: pl.stiffness_for(fa.paper_manipulator(), -0.5), "fraction must be a positive"),
        (
            lambda c: pl.design_frequency(fa.paper_manipulator(), -1.0, c),
            "mass must be a non-negative",
        ),
        (
            lambda c: pl.payload_robustness(fa.paper_manipulator(), [0.0], c, 30.0, ("none",)),
            "shaper must be one of",
        ),
        (
            lambda c: pl.payload_robustness(fa.paper_manipulator(), [0.0], c, 0.0),
            "design_omega must be a positive",
        ),
        (
            lambda c: pl.payload_robustness(fa.paper_manipulator(), [0.0], c, 30.0, physics="x"),
            "physics must be one of",
        ),
    ],
)
def test_bad_inputs_are_one_line(quick, call, message):
    with pytest.raises(ValueError, match=message) as info:
        call(quick)
    assert "\n" not in str(info.value)
