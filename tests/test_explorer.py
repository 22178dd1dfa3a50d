"""The explorer page without a browser (flexarm.study.explorer.App driven through its widgets): it
shows flexarm's numbers for the state its widgets show, draws the mode at the chosen visual
scale (a rigid-body mode as a rigid rotation), names rigid, spring-swing and repeated modes,
animates the mode, its Fig. 9 panel is omega_1 against theta_1, and its motion tab is
flexarm.simulate's coupled model.
(tests/test_explorer_browser.py drives the served page in chromium.)"""

from __future__ import annotations

import importlib.util
import re
import statistics
import time

import numpy as np
import pytest
from shared import within_estimates

import flexarm as fa
from flexarm.study import explorer
from flexarm.study.explorer import FRAMES, App, State
from flexarm.sweeping.assembled import sweep_assembled

# find_spec, not importorskip: ipywidgets (and IPython, 0.2 s) is imported by the tests that
# build the live page, not when tests/ is collected
pytestmark = pytest.mark.skipif(
    importlib.util.find_spec("ipywidgets") is None, reason="needs ipywidgets (environment.txt)"
)


@pytest.fixture(scope="module")
def app():
    return App()


def shown_omegas(app: App) -> np.ndarray:
    return np.array(
        [float(w) for w in re.findall(r"<td class='omega'>([\d.]+)</td>", app.table.value)]
    )


def test_every_control_is_labelled_with_its_unit(app):
    labels = {c.description for c in app.controls.values()}
    expected = {"θ1 (deg)", "θ2 (deg)", "payload m (kg)", "base k (N·m/rad)", "mesh", "mode"}
    assert expected | {"hub J (kg·m²)", "drawn scale (%)"} <= labels
    assert any("gravity" in x and "m/s²" in x for x in labels)
    assert all(getattr(c, "readout", True) for c in app.controls.values())
    assert set(app.controls["base"].options) >= {"clamped", "pinned"}
    assert [v for _, v in app.controls["nodes"].options][:2] == [9, 21]
    theta1 = app.controls["theta1"]
    assert (theta1.min, theta1.max) == (0, 360)  # the range of the Fig. 9 panel


def test_a_slider_change_shows_flexarms_frequencies(app):
    app.controls["theta2"].value = 35.0
    robot = fa.paper_manipulator(joint_angles_deg=(45.0, 35.0))
    result = fa.modal(robot, nodes=21, n_modes=6)
    np.testing.assert_array_equal(shown_omegas(app), result.omega.round(4))
    hz = [float(f) for f in re.findall(r"<td class='hz'>([\d.]+)</td>", app.table.value)]
    np.testing.assert_allclose(hz, result.omega / (2 * np.pi), atol=1e-4)
    assert f"{result.omega[0]:.4f}" in app.status.value and "θ2 = 35°" in app.status.value
    app.controls["theta2"].value = -15.0


def test_a_payload_lowers_every_frequency(app):
    bare = shown_omegas(app)
    app.controls["payload"].value = 1.0
    loaded = shown_omegas(app)
    app.controls["payload"].value = 0.0
    assert np.all(loaded < bare)  # Rayleigh: added mass, same stiffness


def test_the_spring_base_lies_below_the_clamped_one(app):
    if "spring" not in explorer.BASE_CHOICES:
        pytest.skip("the model has no spring base")
    clamped = shown_omegas(app)[0]
    spring = app.controls["base_stiffness"]
    assert spring.layout.display == "none"
    app.controls["base"].value = "spring"
    assert spring.layout.display is None and app.controls["gravity"].disabled
    omegas = []
    for k in (1e2, 1e4, 1e7):
        spring.value = k
        omegas.append(shown_omegas(app)[0])
    app.controls["base"].value = "clamped"
    assert omegas[0] < omegas[1] < omegas[2] < clamped
    assert omegas[2] == pytest.approx(clamped, rel=1e-3)


def test_gravity_is_offered_for_the_clamped_base_only_and_comes_back(app):
    gravity, hub = app.controls["gravity"], app.controls["hub_inertia"]
    assert hub.disabled and hub.value == 0.0  # a clamped hub does not turn
    gravity.value = True
    assert app.state.gravity and "gravity prestress" in app.status.value
    app.controls["base"].value = "pinned"
    assert gravity.disabled and not gravity.value and not app.state.gravity  # greyed, unticked
    assert not hub.disabled
    assert shown_omegas(app)[0] == 0.0  # the pinned base's rigid mode
    hub.value = 1.0
    app.controls["base"].value = "clamped"
    assert gravity.value and not gravity.disabled and app.state.gravity  # the reader's setting
    assert hub.disabled and hub.value == 0.0 and app.state.hub_inertia == 0.0
    app.controls["base"].value = "pinned"
    assert hub.value == 1.0 and app.state.hub_inertia == 1.0
    app.controls["base"].value = "clamped"
    gravity.value = False


def test_hub_inertia_lowers_the_pinned_robots_flexible_frequencies(app):
    app.controls["base"].value = "pinned"
    app.controls["hub_inertia"].value = 0.0
    free = shown_omegas(app)
    app.controls["hub_inertia"].value = 1.0
    held = shown_omegas(app)
    app.controls["hub_inertia"].value = 0.0
    app.controls["base"].value = "clamped"
    clamped = shown_omegas(app)
    # a hub inertia between 0 and infinity puts the pinned robot's flexible modes between the
    # free hub's and the clamped robot's (an infinite inertia holds the base still: clamped)
    assert np.all(clamped[:5] < held[1:] + 1e-9) and np.all(held[1:] < free[1:])


def test_rigid_body_mode_is_named_and_drawn_as_a_rigid_rotation():
    state = State(base="pinned", mode=1)
    result = explorer.solve(state)
    assert "rigid-body rotation" in explorer.mode_label(result, state, 0.15)
    assert explorer.first_flexible(result, state) == 1
    _, nodes = explorer.drawn_shape(result, 1, 1.0, 0.2)
    pivot = result.mesh.coords[0]
    rest = np.hypot(*(result.mesh.coords - pivot).T)
    np.testing.assert_allclose(np.hypot(*(nodes - pivot).T), rest, atol=1e-12)  # no stretch
    moved = np.hypot(*(nodes - result.mesh.coords).T).max()
    assert moved == pytest.approx(0.2 * np.ptp(result.mesh.coords, axis=0).max())


def test_a_soft_base_spring_swing_is_not_the_first_flexible_mode():
    """k = 10 N m/rad: mode 1 is the rigid robot swinging on the spring. Rayleigh: the rigid
    rotation (no strain) bounds omega_1 from above by sqrt(k / J), J the rigid robot's rotary
    inertia about the base (arm 1: m L^2 / 3; arm 2: m (L^2 / 12 + d^2), d to its centre)."""
    state = State(base="spring", base_stiffness=10.0)
    result = explorer.solve(state)
    share = explorer.strain_share(result, state)
    assert share[0] < 0.01 and share[1] > 0.99
    assert explorer.first_flexible(result, state) == 1
    robot = state.robot()
    m, L = robot.arms[0].rho * robot.arms[0].area, robot.arms[0].length
    centre = (robot.joints[1] + robot.joints[2]) / 2
    rigid = np.sqrt(10.0 / (m * L**2 / 3 + m * (L**2 / 12 + centre @ centre)))
    assert result.omega[0] <= rigid
    free = fa.modal(fa.paper_manipulator(base="pinned"), nodes=21)  # the spring's limit k -> 0
    assert result.omega[1] == pytest.approx(free.omega[1], rel=1e-3)
    assert "swinging on its base spring" in explorer.mode_label(result, state, 0.15)


def test_a_folded_robot_flags_its_repeated_frequencies():
    state = State(theta2=180.0, mode=1)
    result = explorer.solve(state)
    assert explorer.repeated_with(result, 1) == 2
    assert "one of many" in explorer.mode_label(result, state, 0.15)
    assert explorer.repeated_with(explorer.solve(State()), 1) is None


@pytest.mark.parametrize("percent", [5, 15, 40])
def test_the_scale_control_sets_the_drawn_amplitude_and_says_it_is_arbitrary(app, percent):
    app.controls["mode"].value = 2
    app.controls["scale"].value = percent
    mesh = explorer.solve(app.state).mesh
    view = explorer.ModeView()  # the page's frames are cached: draw the one it shows afresh
    assert view.draw(app.state, 0, app.fraction) == app.image.value
    drawn = np.column_stack(view.dots.get_data()) - mesh.coords
    size = np.ptp(mesh.coords, axis=0).max()
    assert np.hypot(*drawn.T).max() == pytest.approx(percent / 100 * size, rel=1e-12)
    assert f"{percent} % of the robot's size" in app.label.value
    assert "amplitude is arbitrary" in app.label.value
    app.controls["mode"].value = 1
    app.controls["scale"].value = round(100 * explorer.FRACTION)


def test_the_figure_animates_the_mode():
    view, state = explorer.ModeView(), State(mode=2)
    view.draw(state, 0)
    mesh = explorer.solve(state).mesh
    drawn = np.column_stack(view.dots.get_data()) - mesh.coords
    view.draw(state, FRAMES // 2)  # half a period: the mirror image
    np.testing.assert_allclose(np.column_stack(view.dots.get_data()) - mesh.coords, -drawn)
    view.draw(state, FRAMES // 4)  # a quarter period: at rest
    np.testing.assert_allclose(np.column_stack(view.dots.get_data()), mesh.coords, atol=1e-12)


@pytest.mark.parametrize("base", ["clamped", "pinned"])
def test_fig9_panel_turning_theta1_changes_nothing_without_gravity(base):
    turn, omega = explorer.turn_curve(State(theta2=20.0, base=base))
    assert turn[0] == 0.0 and turn[-1] == 360.0
    first = fa.modal(fa.paper_manipulator(joint_angles_deg=(0.0, 20.0), base=base), nodes=21)
    np.testing.assert_allclose(omega, first.omega[1 if base == "pinned" else 0], rtol=1e-9)


def test_fig9_panel_under_gravity_is_flexarms_at_each_angle():
    # one prestressed sweep (fa.sweep(..., gravity=)): the prestressed fa.modal at each angle,
    # within k x the two results' own error estimates
    turn, omega = explorer.turn_curve(State(gravity=True))
    assert np.ptp(omega) > 1e-3 * omega.mean()  # the weight's direction matters
    robot = fa.paper_manipulator()
    angles = np.column_stack([turn, np.full(len(turn), -15.0)])
    _, error = sweep_assembled(
        robot, angles, 10, 2, "euler-bernoulli", explorer.GRAVITY, errors=True
    )
    for t, w, e in zip(turn, omega, error[:, 0], strict=True):
        want = fa.modal(robot.with_angles((t, -15.0)), nodes=21, gravity=explorer.GRAVITY)
        assert within_estimates(w, want.omega[0], want.error_estimate[0], e) <= 1.0, t
    assert within_estimates(omega[-1], omega[0], error[0, 0]) <= 1.0  # 0 and 360 deg: one pose


def test_reset_goes_back_to_table_1(app):
    for name, value in (("theta2", 60.0), ("payload", 2.0), ("base", "pinned"), ("mode", 3)):
        app.controls[name].value = value
    app.motion["shaper"].value = "zvd"
    app.reset.click()
    assert app.state == State() and app.move == explorer.Move()
    assert app.controls["hub_inertia"].disabled and not app.controls["gravity"].disabled
    np.testing.assert_array_equal(shown_omegas(app), explorer.solve(State()).omega.round(4))
    printed = explorer.paper_column(State())  # Table II beside ours at the Table I robot
    assert printed is not None and f"{printed[1]:.2f}" in app.table.value


def test_the_motion_tab_shows_flexarms_coupled_residual(app):
    app.tabs.selected_index = 1
    residual = {}
    for shaper in ("none", "zv", "zvd"):
        app.motion["shaper"].value = shaper
        match = re.search(r"residual ([\d.e+-]+) mm", app.motion_summary.value)
        residual[shaper] = float(match.group(1))
    app.motion["shaper"].value = "none"
    app.tabs.selected_index = 0
    robot = fa.paper_manipulator(joint_angles_deg=(0.0, -15.0))
    expected = fa.simulate(robot, move_time=1.0, angle_deg=90.0, nodes=21, n_modes=6,
                           start_deg=45.0)  # fmt: skip
    assert residual["none"] == float(f"{1e3 * expected.residual_amplitude:.3g}")
    # a shaper designed on omega_1 cancels most of the first mode's residual (Singer-Seering)
    assert residual["zvd"] < residual["zv"] < 0.1 * residual["none"]
    assert app.motion_image.value


def test_show_draws_nothing_on_the_served_page(monkeypatch, capsys):
    monkeypatch.setenv("SERVER_SOFTWARE", "voila/0.5.13")
    assert explorer.served()
    explorer.show()
    assert capsys.readouterr().out == ""
    monkeypatch.setenv("SERVER_SOFTWARE", "")
    assert not explorer.served()


def test_mirror_symmetry_in_theta2_and_redraw_time(app, record_property):
    """omega(theta2) = omega(-theta2) (the folded robot mirrored about its first arm) with the
    straight arm the lowest; and the kernel's side of a slider change (solve, Fig. 9 panel,
    PNG) is timed: reported, not asserted (a loaded machine must not fail it); the browser
    test measures the whole keypress-to-page time."""
    times, first = [], []
    for theta2 in (-10.0, -5.0, 0.0, 5.0, 10.0):
        t0 = time.perf_counter()
        app.controls["theta2"].value = theta2
        times.append(1e3 * (time.perf_counter() - t0))
        first.append(shown_omegas(app)[0])
    app.controls["theta2"].value = -15.0
    record_property("kernel_redraw_median_ms", round(statistics.median(times), 1))
    assert first == first[::-1] and min(first) == first[2] < first[1] < first[0]
