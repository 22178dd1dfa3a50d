"""Exudyn (ANCF cable elements, geometrically exact) as an independent reference for the paper's
robot: natural frequencies about the static sag, the sag itself, and a prescribed hub move."""

import sys

import numpy as np
import pytest
from shared import rel

import flexarm as fa
from flexarm._numerics import rotate
from flexarm.motion.commands import Cycloidal
from flexarm.statics import end_of_arm_under_gravity

exudyn = pytest.importorskip(
    "exudyn", reason="Exudyn is not installed (pip install exudyn==1.13.6, see environment.txt)"
)
fx = pytest.importorskip("flexarm.references.exudyn")

ROBOT = fa.paper_manipulator()  # Table I, theta1 = 45 deg, theta2 = -15 deg, clamped hub


def test_pinned_version_is_the_one_installed():
    assert exudyn.__version__ == fx.EXUDYN_VERSION


def test_missing_exudyn_names_the_pip_command(monkeypatch):
    monkeypatch.setitem(sys.modules, "exudyn", None)  # makes `import exudyn` fail
    with pytest.raises(ImportError, match=r"pip install exudyn==1\.13\.6"):
        fx.import_exudyn()
    assert not fx.available()


def test_first_frequency_without_gravity_equals_flexarm():
    # The cable element is not flexarm's frame element (Hermite cubics for both x and y,
    # no rotary inertia either), but both converge to the same Euler-Bernoulli frame:
    # measured 39.2578286 (8 cables per arm) vs 39.2578256 (flexarm, 10 per arm), 7.7e-8.
    flexarm_w1 = fa.modal(ROBOT.with_angles((45.0, -15.0)), n_modes=1).omega[0]
    exudyn_w1 = fx.exudyn_first_frequency(ROBOT, 45.0, gravity=0.0, elements_per_arm=8)
    assert rel(exudyn_w1, flexarm_w1) < 1e-6


def test_cable_mesh_converges_from_above_to_flexarm():
    # conforming cubic elements: Rayleigh-Ritz upper bounds, falling with the mesh
    w = [fx.exudyn_frequencies(ROBOT, elements_per_arm=n, n_modes=3) for n in (2, 4, 8)]
    converged = fa.modal(ROBOT, elements_per_arm=40, n_modes=3).omega
    assert np.all(w[0] > w[1]) and np.all(w[1] > w[2]) and np.all(w[2] > converged)
    assert np.all(w[2] / converged - 1 < 5e-5)  # third mode 4.0e-5 at 8 per arm


def test_without_gravity_the_hub_angle_does_not_matter():
    w = [fx.exudyn_first_frequency(ROBOT, th) for th in (0.0, 90.0, 200.0)]
    assert max(w) / min(w) - 1 < 1e-8  # measured 1.1e-9: round-off


def test_the_weight_lowers_w1_with_the_arm_up_and_raises_it_horizontal():
    # the numbers: -0.25 % with the arm up, +0.05 % horizontal (theta2 = -15 deg)
    w0 = fx.exudyn_first_frequency(ROBOT, 90.0, gravity=0.0)
    up = fx.exudyn_first_frequency(ROBOT, 90.0, gravity=9.81)
    flat = fx.exudyn_first_frequency(ROBOT, 0.0, gravity=9.81)
    assert -0.0026 < up / w0 - 1 < -0.0024
    assert 0.0004 < flat / w0 - 1 < 0.0006
    # flexarm's prestressed modal analysis (K + K_G of the static axial forces): within 0.03 %
    # of the linearisation about the sagged state, arm up (measured 2.2e-5)
    prestressed = fa.modal(ROBOT.with_angles((90.0, -15.0)), n_modes=1, gravity=9.81).omega[0]
    assert rel(prestressed, up) < 3e-4


@pytest.mark.parametrize("theta1", [0.0, 90.0])
def test_static_sag_equals_flexarm_linear_statics(theta1):
    # 9.7 mm (horizontal) and 1.1 mm (arm up) of sag on 2 m: the geometrically exact and the
    # linear sag agree to ~1 %
    rigid, flexible = end_of_arm_under_gravity(ROBOT, [theta1], elements_per_arm=10)
    tip = fx.exudyn_static_tip(ROBOT, theta1, gravity=9.81)
    sag_flexarm, sag_exudyn = flexible[0] - rigid[0], tip - rigid[0]
    assert np.linalg.norm(sag_flexarm) > 1e-3
    assert np.linalg.norm(sag_exudyn - sag_flexarm) < 0.02 * np.linalg.norm(sag_flexarm)


def test_slow_turn_follows_the_rigid_path_plus_the_static_sag():
    # 90 deg cycloidal in 2 s with gravity: the tip starts in the static sag at theta1 = 0,
    # stays within a few mm of the rigid path plus the sag, and ends vibrating about the
    # static sag at theta1 = 90 deg
    move = Cycloidal(np.pi / 2, 2.0)
    r = fx.exudyn_response(ROBOT, lambda t: float(move.theta(t)), 2.5, 2e-3, gravity=9.81)
    assert len(r.t) == 1251 and r.t[-1] == pytest.approx(2.5)
    assert np.allclose(r.theta[[0, -1]], [0.0, np.pi / 2])
    angles = np.linspace(0.0, 90.0, 10)
    rigid = fx._rigid_tip(ROBOT, np.radians(angles))
    sags = np.array([fx.exudyn_static_tip(ROBOT, a) for a in angles]) - rigid
    sag = np.column_stack([np.interp(np.degrees(r.theta), angles, c) for c in sags.T])
    d = r.deflection("fixed")
    assert np.linalg.norm(d[0] - sags[0]) < 1e-6
    dynamic = d - sag  # what the hub's acceleration adds: 3.9 mm at most (the move's peak
    assert 1e-3 < np.abs(dynamic).max() < 5e-3  # tip acceleration is 4.9 m/s^2, half of g)
    # the tip lags behind the accelerating hub and runs ahead while it brakes
    across = rotate(-r.theta, dynamic)[:, 1]  # hub frame, across the unbent robot at theta1 = 0
    assert across[np.argmin(abs(r.t - 0.5))] < -1e-3 < 1e-3 < across[np.argmin(abs(r.t - 1.5))]
    sag90 = sags[-1]
    after = r.t > 2.0
    assert np.linalg.norm(d[after].mean(axis=0) - sag90) < 5e-4
    assert 1e-5 < np.abs(d[after] - sag90).max() < 2e-3  # the residual vibration
    # the hub frame: the same deflection turned back by theta1
    assert np.allclose(np.hypot(*r.deflection("hub").T), np.hypot(*d.T))
