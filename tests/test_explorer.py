"""The explorer page without a browser (flexarm.study.explorer.App driven through its widgets): it
shows flexarm's numbers for the state its widgets show, its figure states a physical scale and
animates the mode, and its Fig. 9 panel is omega_1 against theta_1.
(tests/test_explorer_browser.py drives the served page in chromium.)"""

from __future__ import annotations

import re
import statistics
import time

import numpy as np
import pytest

import flexarm as fa
from flexarm.study import explorer
from flexarm.study.explorer import FRAMES, App, State

pytest.importorskip("ipywidgets")


@pytest.fixture(scope="module")
def app():
    return App()


def shown_omegas(app: App) -> np.ndarray:
    return np.array(
        [float(w) for w in re.findall(r"<td class='omega'>([\d.]+)</td>", app.table.value)]
    )


def test_every_control_is_labelled_with_its_unit(app):
    labels = {c.description for c in app.controls.values()}
    assert {"θ1 (deg)", "θ2 (deg)", "payload m (kg)", "base k (N·m/rad)", "mesh", "mode"} <= labels
    assert any("gravity" in x and "m/s²" in x for x in labels)
    assert all(getattr(c, "readout", True) for c in app.controls.values())
    assert set(app.controls["base"].options) >= {"clamped", "pinned"}
    assert [v for _, v in app.controls["nodes"].options][:2] == [9, 21]


def test_a_slider_change_shows_flexarms_frequencies(app):
    app.controls["theta2"].value = 35.0
    robot = fa.paper_manipulator(joint_angles_deg=(45.0, 35.0))
    result = fa.modal(robot, nodes=21, n_modes=6)
    np.testing.assert_array_equal(shown_omegas(app), result.omega.round(4))
    hz = [float(f) for f in re.findall(r"</td><td>([\d.]+)</td></tr>", app.table.value)]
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


def test_gravity_is_offered_for_the_clamped_base_only(app):
    app.controls["gravity"].value = True
    assert app.state.gravity and "gravity prestress" in app.status.value
    app.controls["base"].value = "pinned"
    assert app.controls["gravity"].disabled and not app.state.gravity
    assert shown_omegas(app)[0] == 0.0  # the pinned base's rigid mode
    app.controls["base"].value = "clamped"
    app.controls["gravity"].value = False


def test_the_figure_states_its_physical_scale_and_animates_the_mode():
    view, state = explorer.View(), State(mode=2)
    view.draw(state, 0)
    mesh = explorer.solve(state).mesh
    drawn = np.column_stack(view.dots.get_data()) - mesh.coords
    stated = float(re.search(r"displacement ([\d.]+) m", view.ax.get_title()).group(1))
    assert np.hypot(*drawn.T).max() == pytest.approx(stated, abs=5e-4)
    size = np.ptp(mesh.coords, axis=0).max()
    assert stated == pytest.approx(explorer.FRACTION * size, abs=5e-4)  # drawn 1:1, in metres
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
    turn, omega = explorer.turn_curve(State(gravity=True))
    assert np.ptp(omega) > 1e-3 * omega.mean()  # the weight's direction matters
    k = int(np.flatnonzero(turn == 60.0)[0])
    robot = fa.paper_manipulator(joint_angles_deg=(60.0, -15.0))
    assert omega[k] == fa.modal(robot, nodes=21, gravity=explorer.GRAVITY).omega[0]
    np.testing.assert_allclose(omega[0], omega[-1], rtol=1e-9)  # 0 and 360 deg: one pose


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
