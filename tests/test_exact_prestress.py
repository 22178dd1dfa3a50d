"""The exact prestressed reference (``modal(..., method="exact", gravity=, base_rate=)`` and a
Frame's nodal loads; issue 20, item 4): power-series members
(:mod:`flexarm.references.beam_column`) counted by Wittrick-Williams
(:mod:`flexarm.references.prestressed_frame`), against closed forms and published values.

Sources:

- Livesley and Chandler, *Stability Functions for Structural Frameworks* (1956); Timoshenko and
  Gere, *Theory of Elastic Stability* (1961), Sec. 1.9: the static rotational stiffnesses of a
  beam-column under a compression P, ``phi = L sqrt(P / EI)``, near end ``EI/L phi (sin phi -
  phi cos phi) / D`` and far end ``EI/L phi (phi - sin phi) / D``, ``D = 2 - 2 cos phi - phi
  sin phi``.
- Galef, J. Acoust. Soc. Am. 44 (1968) 643, and Blevins, *Formulas for Natural Frequency and
  Mode Shape* (1979), Table 8.20: the pinned-pinned beam under an axial force T (tension
  positive), ``omega_n^2 = omega_n0^2 (1 + T L^2 / (n^2 pi^2 E I))``, exactly.
- Greenhill (1881); Timoshenko and Gere (1961), Sec. 2.10: the standing column buckles under
  its own weight at ``q L^3 / EI = 7.8373`` (7.837347 by the series of
  tests/series_reference.py).
- Wright, Smith, Thresher and Wang, "Vibration modes of centrifugally stiffened beams", J. Appl.
  Mech. 49 (1982) 197-202, Table 1: the flapwise coefficient of the rotating cantilever,
  ``sqrt(mu) = 3.5160`` at lam = 0 and ``13.1702`` at lam = 12.

The series values of tests/series_reference.py (mpmath, 40 digits) are the 1e-10 references;
the tolerance of the FEM comparison is the rule of tests/shared.within_estimates.
"""

import json
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq
from shared import ARM, RHO, E, I, S, rel, within_estimates

import flexarm as fa
from flexarm.cli import main
from flexarm.mesh import mesh_model
from flexarm.prestress import BucklingWarning
from flexarm.references.beam_column import prestressed_member_stiffness
from flexarm.references.dynamic_stiffness import member_dynamic_stiffness
from flexarm.references.prestressed_exact import member_tension
from flexarm.references.prestressed_frame import prestressed_frame, prestressed_frequencies
from flexarm.references.wittrick_williams import RTOL, exact_frequencies

#: The references' agreement asked of the exact solution (issue 20).
EXACT_RTOL = 1e-10
SCALE = np.sqrt(E * I / (RHO * S * ARM.length**4))  # omega = sqrt(mu) * SCALE
COLUMN = fa.Manipulator((ARM,), (90.0,))  # standing, clamped at the base
LEVEL = fa.Manipulator((ARM,), (0.0,))  # turning about its root in its plane
PROPS = tuple(np.array([v]) for v in (E, RHO, S, I, ARM.length))


def _exact(model, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no AccuracyWarning: count and FEM bound hold
        return fa.modal(model, method="exact", **kw)


def _column_gravity(gamma):
    return gamma * E * I / (RHO * S * ARM.length**3)


# ------------------------------------------------------------------------------ the member
@pytest.mark.parametrize("omega", [0.0, 50.0, 400.0, 1500.0])
def test_unstressed_series_member_is_the_closed_form(omega):
    """N = 0: the series member is the closed-form dynamic stiffness (up to 0.9 of the first
    clamped-clamped frequency, 1760 rad/s), to the round-off of a series whose largest term
    is about cosh(lambda)."""
    want = member_dynamic_stiffness(*(p[0] for p in PROPS), omega)
    got = prestressed_member_stiffness(*PROPS, np.zeros((1, 3)), omega**2)[0]
    lam = ARM.length * (RHO * S * omega**2 / (E * I)) ** 0.25
    assert np.abs(got - want).max() <= 16 * np.cosh(lam) * np.finfo(float).eps * np.abs(want).max()


@pytest.mark.parametrize("ratio", [0.2, 0.6, 0.95])
def test_static_beam_column_is_the_stability_functions(ratio):
    """omega = 0, constant compression P = ratio * 4 pi^2 EI / L^2: the rotational
    stiffnesses are Livesley and Chandler's stability functions."""
    L = ARM.length
    P = ratio * 4 * np.pi**2 * E * I / L**2
    phi = L * np.sqrt(P / (E * I))
    D = 2 - 2 * np.cos(phi) - phi * np.sin(phi)
    near = E * I / L * phi * (np.sin(phi) - phi * np.cos(phi)) / D
    far = E * I / L * phi * (phi - np.sin(phi)) / D
    k = prestressed_member_stiffness(*PROPS, np.array([[-P, 0.0, 0.0]]), 0.0)[0]
    # round-off: both sides cancel as the load nears 4 pi^2 EI / L^2, where D and the series'
    # flexibility vanish together (measured 6e-16, 3e-15, 4e-14 at the three ratios)
    roundoff = np.finfo(float).eps / (1.0 - ratio) ** 2
    assert within_estimates([k[2, 2], k[2, 5], k[5, 5]], [near, far, near], roundoff) <= 1.0


def test_zero_prestress_reproduces_the_unstressed_exact_frame():
    """The prestressed frame with no load gives the Table I robot's exact frequencies of the
    closed-form members, to the solver's tolerance (conditioned to a few 1e-12)."""
    mesh = mesh_model(fa.paper_manipulator(), elements_per_arm=1)
    got, _ = prestressed_frequencies(mesh, np.zeros((2, 3)), 0.0, 6)
    want = exact_frequencies(mesh, 6)
    assert within_estimates(got, want, np.full(6, RTOL), k=100.0) <= 1.0


# ---------------------------------------------------------------------------- Blevins 8.20
def pinned_beam(axial: float, n: int = 4) -> fa.Frame:
    """A simply supported Table I beam, its roller end pulled along the axis by ``axial``."""
    f = fa.Frame()
    a, b = f.add_node(0.0, 0.0), f.add_node(ARM.length, 0.0)
    f.add_member(a, b, E=E, rho=RHO, area=S, inertia=I, elements=n)
    f.support(a, u=True, v=True, theta=False)
    f.support(b, u=False, v=True, theta=False)
    f.add_load(b, fx=axial)
    return f


@pytest.mark.parametrize("ratio", [-0.5, 0.25, 1.0, 4.0])
def test_beam_column_under_a_nodal_load_is_galef_blevins_8_20(ratio):
    """Three bending modes under T = ratio * P_E (a compression for ratio < 0): Blevins 8.20
    to 1e-10 (the first axial mode, 8040 rad/s, lies above them)."""
    euler = np.pi**2 * E * I / ARM.length**2
    r = _exact(pinned_beam(ratio * euler), n_modes=3)
    n = np.arange(1, 4)
    k = n * np.pi / ARM.length
    want = k**2 * np.sqrt(E * I / (RHO * S)) * np.sqrt(1 + ratio * euler / (k**2 * E * I))
    assert rel(r.omega, want).max() < EXACT_RTOL


# ------------------------------------------------------------------------------- Greenhill
@pytest.mark.parametrize("fraction", [4.0 / 7.837347, 0.99])
def test_standing_column_under_its_weight_is_the_series(fraction):
    """omega1 of the standing column at gamma = q L^3 / EI = 4 and at 0.99 of Greenhill's
    critical gamma: the series of tests/series_reference.py to 1e-10."""
    import series_reference as sr

    gamma = fraction * sr.greenhill_gamma()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BucklingWarning)  # 0.99: within 10 % of buckling
        r = fa.modal(COLUMN, method="exact", n_modes=1, gravity=_column_gravity(gamma))
    want = np.sqrt(sr.standing_column_mu(gamma)) * SCALE
    assert rel(r.omega[0], want) < EXACT_RTOL
    assert r.error_estimate[0] == 0.0


def test_greenhill_load_is_where_the_exact_stiffness_turns_singular():
    """The exact K(omega -> 0) of the column loses positive definiteness at Greenhill's
    q L^3 / EI = 7.837347 (series) = 7.8373 (Timoshenko and Gere, Sec. 2.10), to 1e-10: the
    exact omega1 falls to 0 there (omega1^2 ~ the distance to it)."""
    import series_reference as sr

    mesh = mesh_model(COLUMN, elements_per_arm=3)

    def lowest(gamma):
        tension = member_tension(mesh, _column_gravity(gamma))
        return prestressed_frame(mesh, tension, 0.0, 1).eigenvalues(0.0)[0]

    gamma = brentq(lowest, 7.0, 8.5, xtol=1e-14, rtol=1e-15)
    assert rel(gamma, sr.greenhill_gamma()) < EXACT_RTOL
    assert round(gamma, 4) == 7.8373
    w2 = []
    for d in (1e-3, 1e-4):
        g = _column_gravity(gamma * (1 - d))
        w2.append(prestressed_frequencies(mesh, member_tension(mesh, g), 0.0, 1)[0][0] ** 2)
    assert 9.9 < w2[0] / w2[1] < 10.1  # omega1^2 proportional to the distance to buckling


# --------------------------------------------------------------------------- Wright et al.
@pytest.mark.parametrize("lam", [4.0, 12.0])
def test_rotating_cantilever_is_wright_1982(lam):
    """The cantilever turning about its root in its plane at lam = Omega sqrt(rho S L^4 / EI):
    in-plane omega1 (spin softening) and the flapwise coefficient sqrt(omega1^2 + Omega^2)
    against the series to 1e-10, and Wright's printed 13.1702 at lam = 12."""
    import series_reference as sr

    rate = lam * SCALE
    r = _exact(LEVEL, n_modes=1, base_rate=rate)
    flap = np.sqrt(r.omega[0] ** 2 + rate**2) / SCALE
    assert rel(r.omega[0] / SCALE, np.sqrt(sr.rotating_cantilever_mu(lam))) < EXACT_RTOL
    assert rel(flap, np.sqrt(sr.rotating_cantilever_mu(lam, in_plane=False))) < EXACT_RTOL
    if lam == 12.0:
        assert round(flap, 4) == 13.1702
    still = _exact(LEVEL, n_modes=1)
    assert round(still.omega[0] / SCALE, 4) == 3.5160  # Wright's lam = 0


# ------------------------------------------------------------------------ the Table I robot
def _fem(robot, n, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return fa.modal(robot, elements_per_arm=n, **{"n_modes": 3, **kw})


def test_table1_robot_under_gravity_exact_is_the_converged_fem():
    """Issue 20's done-when: Table I robot (default angles, clamped), g = 9.81. The FEM
    converges to the exact omega from above at order 4 (measured on omega1: +5.41e-8 at 10
    elements per arm, +3.30e-9 at 20), and its Richardson extrapolation is within 1e-9 of the
    exact omega1 (measured: -9e-11), within the FEM's own error estimates and the solver's
    tolerance."""
    robot = fa.paper_manipulator()
    exact = _exact(robot, n_modes=3, gravity=9.81)
    coarse, fine = (_fem(robot, n, gravity=9.81) for n in (10, 20))
    err = [c.omega / exact.omega - 1 for c in (coarse, fine)]
    assert np.all(err[0] > 0) and np.all(err[1] > 0)  # Rayleigh-Ritz: from above
    order = np.log2(err[0] / err[1])
    assert np.all((order > 3.8) & (order < 4.3)), order
    extrapolated = fine.omega[0] + (fine.omega[0] - coarse.omega[0]) / 15
    estimates = (coarse.error_estimate[0], fine.error_estimate[0], RTOL)
    assert within_estimates(exact.omega[0], extrapolated, *estimates) <= 1.0
    assert rel(exact.omega[0], extrapolated) < 1e-9
    # the weight lowers omega1 of this configuration (arm up-ish) by 0.15 %
    assert 0.998 < exact.omega[0] / _exact(robot, n_modes=1).omega[0] < 0.999


def test_masses_weight_and_turn_together_converge_at_order_4():
    """A payload, an elbow motor (mass and rotary inertia), gravity and a base rate: the FEM
    converges to the exact frequencies at order 4 (spin softening on the point masses'
    translations, not on their rotary inertia)."""
    robot = fa.Manipulator(
        fa.paper_manipulator().arms, (30.0, 40.0), tip_mass=0.5, joint_masses=[(0.3, 1e-3)]
    )
    kw = dict(gravity=9.81, base_rate=4.0)
    exact = _exact(robot, n_modes=3, **kw)
    err = [_fem(robot, n, **kw).omega / exact.omega - 1 for n in (5, 10)]
    order = np.log2(err[0] / err[1])
    assert np.all(err[1] > 0) and np.all((order > 3.7) & (order < 4.3)), order


def portal(n: int) -> fa.Frame:
    """A clamped portal frame of Table I members (1 m columns, 1.2 m beam, n elements each),
    a 0.4 kg mass at a knee and a nodal load at the other: statically indeterminate."""
    f = fa.Frame()
    a, b, c, d = (f.add_node(x, y) for x, y in ((0, 0), (0, 1), (1.2, 1), (1.2, 0)))
    for p, q in ((a, b), (b, c), (c, d)):
        f.add_member(p, q, E=E, rho=RHO, area=S, inertia=I, elements=n)
    f.support(a)
    f.support(d)
    f.add_mass(b, 0.4)
    f.add_load(c, fx=30.0, fy=-200.0)
    return f


def test_indeterminate_frame_is_exact_on_any_mesh_and_bounds_the_fem():
    """The portal's static axial forces (weight and load) are nodally exact on any mesh, so the
    exact frequencies do not depend on it; the FEM converges to them from above (measured on
    omega1-4 at 8 elements per member: +8.1e-7, +3.1e-5, +6.6e-5, +8.2e-5)."""
    one = _exact(portal(1), n_modes=4, gravity=9.81)
    five = _exact(portal(5), n_modes=4, gravity=9.81)
    assert within_estimates(five.omega, one.omega, np.full(4, RTOL)) <= 1.0
    errors = [_fem(portal(n), None, n_modes=4, gravity=9.81).omega / one.omega - 1 for n in (4, 8)]
    assert np.all(errors[1] > 0) and np.all(errors[1] < errors[0] / 8)


def test_exact_prestressed_modes_are_the_fem_modes():
    """Mode 1 of the robot under its weight: the exact shape at the nodes of a 20-element
    mesh is the FEM's to its discretization (MAC, nodal values), in unit modal mass."""
    robot = fa.paper_manipulator()
    exact = _exact(robot, elements_per_arm=20, n_modes=2, gravity=9.81)
    fem = _fem(robot, 20, gravity=9.81)
    a, b = exact.modes[:, :2], fem.modes[:, :2]
    mac = (a * b).sum(0) ** 2 / ((a * a).sum(0) * (b * b).sum(0))
    assert np.all(1 - mac < 1e-8)
    M = fem.M
    assert np.allclose(np.einsum("im,im->m", a, M @ a), 1.0, rtol=1e-6)


def test_timoshenko_prestress_is_refused_in_one_line():
    with pytest.raises(ValueError, match=r"^element: method 'exact' solves a prestress"):
        fa.modal(fa.paper_manipulator(), method="exact", gravity=9.81, element="timoshenko")


# ----------------------------------------------------------------------------------- CLI
def test_cli_exact_with_gravity_and_base_rate(capsys):
    """``modal --method exact --gravity 9.81`` (text and strict JSON) and ``--base-rate``."""
    assert main(["modal", "--method", "exact", "--gravity", "9.81", "--json"]) == 0
    data = json.loads(capsys.readouterr().out, parse_constant=float)
    api = _exact(fa.paper_manipulator(), gravity=9.81)
    assert data["method"] == "exact" and data["gravity_m_s2"] == 9.81
    assert data["omega_rad_s"] == api.omega.tolist()
    assert main(["modal", "--method", "exact", "--gravity", "9.81"]) == 0
    text = capsys.readouterr().out
    assert "method exact" in text and f"{api.omega[0]:.4f}" in text
    # exact is mesh-independent; on 161 nodes its spin-buckling bracket starts from a tight FEM
    # bound (2.0e6 against 6.7e6 at 21 nodes, exact 1.98e6): 2 s instead of 7 s of CPU
    assert (
        main(["modal", "--method", "exact", "--base-rate", "3", "--nodes", "161", "--json"]) == 0
    )
    turning = json.loads(capsys.readouterr().out)
    assert turning["omega_rad_s"][0] > _exact(fa.paper_manipulator()).omega[0]  # stiffened
    code = main(["modal", "--method", "exact", "--gravity", "9.81", "--element", "timoshenko"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "euler-bernoulli" in err
