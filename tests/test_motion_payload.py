"""The payload and hub studies of notebook 12 (:mod:`flexarm.study.payload`): the cantilever
with a tip mass and rotary inertia against its frequency equation, the base's moment of
inertia, the spring base's limits and inverse, and the shaper's payload robustness against the
one-mode closed form."""

import numpy as np
import pandas as pd
import pytest
from shared import ARM, RHO, E, I, S, grid_roots, rel

import flexarm as fa
from flexarm import motion as dyn
from flexarm import study
from flexarm.study import payload as pl
from flexarm.study import payload_tables as pt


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

    return grid_roots(det, n)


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


# --- the tables and README block of notebook 12 (flexarm.study.payload_tables) ---

#: The ZV band at 5 %: |cos(pi q / 2)| <= 0.05 for |q - 1| <= 2 arcsin(0.05) / pi.
ZV_HALF_WIDTH = 2 * np.arcsin(0.05) / np.pi


def synthetic_robustness(masses, w0=40.0, m_eff=3.0, design=None):
    """A robustness table of the one-mode closed form: omega1 = w0 / sqrt(1 + m / m_eff) (a
    point mass on a spring), V_ZV = |cos(pi r / 2)|, V_ZVD = V_ZV^2 at r = omega1 / omega_d."""
    m = np.asarray(masses, dtype=float)
    w1 = w0 / np.sqrt(1 + m / m_eff)
    r = w1 / (w0 if design is None else design)
    zv = np.abs(np.cos(0.5 * np.pi * r))
    return pd.DataFrame(
        {
            "tip_mass_kg": m,
            "omega1_rad_s": w1,
            "frequency_ratio": r,
            "unshaped_residual_m": 1e-3 * (1 + m),
            "zv_relative": zv + 1e-4,
            "zv_closed_form": zv,
            "zvd_relative": zv**2,
            "zvd_closed_form": zv**2,
        }
    )


def test_payload_grid_and_the_zv_band():
    grid = pt.payload_grid(2.0, 0.05)
    assert len(grid) == 41 and grid[0] == 0.0 and grid[-1] == 2.0 and 0.5 in grid
    lo, hi = pt.zv_band()
    assert abs(1 - lo - ZV_HALF_WIDTH) < 2e-4 and abs(hi - 1 - ZV_HALF_WIDTH) < 2e-4


def test_inertia_change_lowers_omega2_more_than_omega1():
    """The tip turns in mode 2, hardly in mode 1 (the notebook's claim, on 9 nodes)."""
    table = pl.payload_frequencies(fa.paper_manipulator(), (0.0, 0.5), (0.0, 0.01), nodes=9)
    change = pt.inertia_change(table)
    assert list(change.index) == [0.0, 0.5]
    assert list(change.columns) == ["omega1_change", "omega2_change"]
    assert (change.to_numpy() < 0).all()
    assert (-change.omega2_change > -5 * change.omega1_change).all()


def test_spring_base_tables():
    ks = [10.0, 1e3, 1e6]
    hubs = {J: fa.paper_manipulator(hub_inertia=J) for J in (0.0, 1.0)}
    sweeps = {J: pl.stiffness_sweep(r, ks, nodes=9) for J, r in hubs.items()}
    stacked = pt.stiffness_table(sweeps)
    assert len(stacked) == 6 and list(stacked.hub_inertia_kg_m2) == [0.0] * 3 + [1.0] * 3
    limits = pt.limits_table({J: pl.base_limits(r, nodes=9) for J, r in hubs.items()})
    a, b = limits["J = 0 kg m^2"], limits["J = 1 kg m^2"]
    assert a["clamped omega1"] == b["clamped omega1"]  # J does not move in a clamped base
    assert rel(b["J_base (kg m^2)"] - a["J_base (kg m^2)"], 1.0) < 1e-12
    assert (
        a["clamped omega1"] < b["pinned omega (first elastic)"] < a["pinned omega (first elastic)"]
    )


def test_servo_stiffness_table_reaches_its_fractions():
    robot = fa.paper_manipulator()
    servo = pt.servo_stiffness_table(robot, (0.5, 0.9), nodes=9)
    arm = robot.arms[0]
    k = servo["k (N m/rad)"]
    assert (np.diff(k) > 0).all()
    assert rel(servo["k / (EI / L)"] * arm.E * arm.inertia / arm.length, k).max() < 1e-12
    clamped = fa.modal(robot, nodes=9, n_modes=1).omega[0]
    w1 = fa.modal(pl.spring_base(robot, k.loc[0.9]), nodes=9, n_modes=1).omega[0]
    assert rel(w1, 0.9 * clamped) < 1e-5


def test_tolerance_and_design_tables_of_the_closed_form():
    table = synthetic_robustness(np.linspace(0.0, 2.0, 201))
    tol = pt.tolerance_table(table)
    assert 1 - tol.loc["zv", "omega1 / omega_d there"] == pytest.approx(ZV_HALF_WIDTH, abs=2e-3)
    # V_ZVD = V_ZV^2 <= 0.05 reaches |cos| = sqrt(0.05): a wider band
    wide = 2 * np.arccos(np.sqrt(0.05)) / np.pi
    assert tol.loc["zvd", "omega1 / omega_d there"] == pytest.approx(wide, abs=2e-3)
    assert tol.loc["zvd", "payload tolerated (kg)"] > tol.loc["zv", "payload tolerated (kg)"]
    assert pt.closed_form_gap(table) == pytest.approx(1e-4)
    w = table.omega1_rad_s.iloc[50]
    assert pt.payload_at(w, table) == pytest.approx(table.tip_mass_kg.iloc[50])
    mid = synthetic_robustness(table.tip_mass_kg, design=w)
    summary = pt.design_summary({"0 kg": (40.0, table), "0.5 kg": (w, mid)})
    assert list(summary.index) == ["ZV at 0 kg", "ZVD at 0 kg", "ZV at 0.5 kg", "ZVD at 0.5 kg"]
    delay = summary["delay (s)"]
    assert delay.iloc[0] == pytest.approx(np.pi / 40.0) and delay.iloc[1] == 2 * delay.iloc[0]
    worst = summary["worst V over the range"]
    assert worst.iloc[3] < worst.iloc[1]  # designed mid-range, ZVD's worst case is smaller
    with pytest.raises(ValueError, match="shaper must be one of"):
        pt.design_summary({"0 kg": (40.0, table)}, shapers=("none",))


def test_move_residual_table_and_readme_block():
    masses = [0.0, 0.5, 1.0]
    zero, mid = synthetic_robustness(masses), synthetic_robustness(masses, design=35.0)
    moves = pt.move_residual_table(masses, zero, mid, 0.5)
    assert list(moves.columns[1:]) == ["unshaped", "ZV at 0 kg", "ZVD at 0 kg", "ZVD at 0.50 kg"]
    assert np.allclose(moves["ZVD at 0 kg"], zero.unshaped_residual_m * zero.zvd_relative)
    by_mass = pl.payload_frequencies(fa.paper_manipulator(), masses, nodes=9)
    sweep = pl.stiffness_sweep(fa.paper_manipulator(), [10.0, 1e6], nodes=9)
    servo = pd.DataFrame({"k (N m/rad)": [1e5], "k / (EI / L)": [20.0]}, index=[0.95])
    tolerance = pd.DataFrame({"payload tolerated (kg)": {"zv": 0.1, "zvd": 0.6}})
    worst = pd.Series([0.4, 0.2, 0.3, 0.08])
    text = pt.readme_block(by_mass, sweep, servo, tolerance, worst, 0.5, 1.0)
    lines = text.splitlines()
    assert len(lines) == 8 and all(line.startswith("|") and line.endswith("|") for line in lines)
    assert f"{by_mass.omega1_rad_s.iloc[0]:.2f} / " in text and "0.10 / 0.60 kg" in text
    assert "40 % / 8.0 %" in text and "1e+05 N m/rad (20 EI/L)" in text


@pytest.mark.parametrize("name", ["max_payload", "payload_step", "quick_move_time"])
def test_notebook_parameter_rules_refuse_non_positive(name):
    with pytest.raises(ValueError, match=f"{name} must be a positive") as info:
        study.check_parameters(**{name: 0.0}, rules=pt.PARAMETER_RULES)
    assert "\n" not in str(info.value)
