"""The explorer's plane control and closed-loop tab, without a browser: the out-of-plane modes
are fa.modal(plane="out")'s, drawn as w along the arms by the element's Hermite shape
functions (w' = -psi); both planes merge like fa.modal(plane="both"); gravity and the hub's
inertia are disabled and cleared out of the plane and come back after; the PD tab is
fa.closed_loop_modes' and its motor-off column the pinned robot's fa.modal."""

from __future__ import annotations

import importlib.util
import re

import numpy as np
import pytest

import flexarm as fa
from flexarm.elements import rotation
from flexarm.study import explorer
from flexarm.study.explorer import App, Gains, State
from flexarm.study.explorer.plane_view import segment_values, w_along
from flexarm.study.explorer.view import POINTS

# find_spec, not importorskip: ipywidgets (and IPython, 0.2 s) is imported by the tests that
# build the live page, not when tests/ is collected
pytestmark = pytest.mark.skipif(
    importlib.util.find_spec("ipywidgets") is None, reason="needs ipywidgets (environment.txt)"
)


def column(html: str, name: str) -> np.ndarray:
    return np.array([float(x) for x in re.findall(rf"<td class='{name}'>([-\d.]+)</td>", html)])


def test_out_of_plane_modes_are_flexarms():
    result = explorer.solve(State(plane="out"))
    robot = fa.paper_manipulator(joint_angles_deg=(45.0, -15.0))
    want = fa.modal(robot, nodes=21, n_modes=explorer.N_MODES, plane="out")
    np.testing.assert_array_equal(result.omega, want.omega)
    both = explorer.solve(State(plane="both"))
    spectrum = fa.modal(robot, nodes=21, n_modes=explorer.N_MODES, plane="both")
    np.testing.assert_array_equal(both.omega, spectrum.omega)
    assert [explorer.plane_of(both, k + 1) for k in range(6)] == list(spectrum.plane)


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_w_along_is_the_elements_hermite_shape(mode):
    result = explorer.solve(State(plane="out"))
    stations, w = w_along(result, mode - 1, 2001)
    mesh, q = result.mesh, result.modes[:, mode - 1]
    nodal = q.reshape(-1, 3)[:, 2]
    np.testing.assert_array_equal(w[:, 0], nodal[mesh.connectivity[:, 0]])  # w at the nodes
    np.testing.assert_array_equal(w[:, -1], nodal[mesh.connectivity[:, 1]])
    assert w[0, 0] == 0.0  # the clamped base holds w
    # the slope at each element's near node is -psi there (local axes): first difference,
    # whose error is w'' h / 2, bounded by the cubic's largest second difference
    local = (rotation(mesh.beta) @ q[mesh.element_dofs][:, :, None])[:, :, 0]
    h = mesh.length / 2000
    slope = (w[:, 1] - w[:, 0]) / h
    curvature = np.abs(np.diff(w, 2, axis=1)).max(axis=1) / h**2
    assert np.all(np.abs(slope + local[:, 1]) <= curvature * h)
    np.testing.assert_array_equal(stations[:, 0], mesh.coords[mesh.connectivity[:, 0]])


def test_the_out_of_plane_view_draws_w_as_colour():
    view = explorer.ModeView()
    view.draw(State(plane="out", mode=2), phase=0)
    values = view.colours.get_array()
    _, w = w_along(explorer.solve(State(plane="out")), 1, POINTS)
    np.testing.assert_array_equal(values, segment_values(w) / np.abs(w).max())  # -1..1
    assert view.bar.ax.get_visible() and not len(view.line.get_xdata())
    view.draw(State(plane="out", mode=2), phase=explorer.FRAMES // 2)  # half a period: -w
    np.testing.assert_allclose(view.colours.get_array(), -values, atol=1e-15)
    view.draw(State(mode=2), phase=0)
    assert not view.bar.ax.get_visible() and len(view.line.get_xdata())


def test_the_plane_control_gates_gravity_and_the_hub_and_gives_them_back():
    app = App()
    c = app.controls
    c["base"].value = "pinned"
    c["hub_inertia"].value = 0.5
    c["plane"].value = "out"
    assert c["hub_inertia"].disabled and c["hub_inertia"].value == 0.0
    assert app.state.hub_inertia == 0.0 and "out-of-plane modes" in app.status.value
    assert "out of the plane" in app.label.value and "colour" in app.label.value
    assert set(re.findall(r"<td class='kind'>([^<]+)</td>", app.table.value)) == {"out of plane"}
    c["plane"].value = "in"
    assert not c["hub_inertia"].disabled and c["hub_inertia"].value == 0.5
    c["base"].value = "clamped"
    c["gravity"].value = True
    c["plane"].value = "both"
    assert c["gravity"].disabled and not c["gravity"].value and not app.state.gravity
    c["plane"].value = "in"
    assert not c["gravity"].disabled and c["gravity"].value and app.state.gravity
    app._reset()
    assert app.state == State() and app.gains == Gains()


def test_the_pd_tab_is_flexarms_closed_loop():
    app = App()
    app.tabs.selected_index = 2
    app.loop["kp"].value = 1e5
    app.loop["kd"].value = 100.0
    robot = fa.paper_manipulator(joint_angles_deg=(45.0, -15.0))
    want = fa.closed_loop_modes(robot, kp=1e5, kd=100.0, hub_inertia=0.1, nodes=21, n_modes=6)
    html = app.loop_table.value
    np.testing.assert_array_equal(column(html, "omega"), want.omega.round(3))
    np.testing.assert_array_equal(column(html, "zeta"), want.damping_ratio.round(4))
    assert "stable" in html and want.stable
    motor_off = fa.paper_manipulator(
        joint_angles_deg=(45.0, -15.0), base="pinned", hub_inertia=0.1
    )
    pinned = fa.modal(motor_off, nodes=21, n_modes=6)
    off = column(html, "pinned")
    assert off[0] == 0.0  # the motor off: the free rigid rotation
    np.testing.assert_allclose(off[1:], pinned.omega[1:], atol=5e-4)  # shown to 3 decimals


@pytest.mark.parametrize("view_type", [explorer.ModeView, explorer.TurnView])
def test_the_kept_axes_draw_like_a_fresh_figure(view_type):
    # the pictures reuse rendered axes between states (blitting): going to another state and
    # back must give the very picture a fresh figure draws
    a, b = State(theta2=-15.0), State(theta2=120.0, mode=3, plane="out", gravity=False)
    b = b if view_type is explorer.ModeView else State(theta2=120.0, gravity=True)
    view = view_type()
    first = view.draw(a)
    other = view.draw(b)
    assert view.draw(a) == first == view_type().draw(a)
    assert other == view_type().draw(b)
