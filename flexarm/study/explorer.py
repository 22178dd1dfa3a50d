"""The explorer (``notebooks/00_explore.ipynb``, served as a web page by ``make explore``): one
mode of the Table I robot at any joint angles, payload, base, mesh and gravity prestress, with
its frequency table, an animation of the mode and omega_1 against theta_1 (the paper's Fig. 9).

:class:`App` is the live page (ipywidgets); :func:`mode_view` and :func:`show` draw it headless.

>>> import matplotlib.pyplot as plt
>>> from flexarm.study import explorer
>>> fig, table = explorer.mode_view(45.0, -15.0, nodes=9, mode=2)
>>> table["omega_rad_s"].iloc[:2].round(1).tolist(), fig.axes[0].get_title().split(":")[0]
([39.3, 236.5], 'Mode 2, 9 nodes')
>>> plt.close(fig)
"""

from __future__ import annotations

import contextlib
import io
import os
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from PIL import Image

from flexarm import _validate as check
from flexarm.analysis import modal
from flexarm.model import BASES, Manipulator, paper_manipulator
from flexarm.plotting import DEFORMED, UNDEFORMED, mode_figure, polyline
from flexarm.results import ModalResult
from flexarm.shapes import deformed_shape, element_points, mode_scale
from flexarm.spec import STANDARD_GRAVITY
from flexarm.sweeping import sweep

#: The meshes offered: the paper's 9 and 21 nodes, and two finer ones.
MESHES = (9, 21, 41, 81)
#: The bases offered (the spring base once the model has it).
BASE_CHOICES = tuple(b for b in ("clamped", "pinned", "spring") if b in BASES)
#: Weight's acceleration of the gravity prestress (m/s^2, along -Y).
GRAVITY = STANDARD_GRAVITY
#: Modes in the table, frames of one period of the animation, theta_1 grid of the Fig. 9 panel.
N_MODES, FRAMES = 6, 16
TURN_DEG = np.linspace(0.0, 360.0, 25)
#: Drawn size of the largest nodal displacement, as a fraction of the robot's size.
FRACTION = 0.15


@dataclass(frozen=True)
class State:
    """What the page shows: joint angles (deg), payload (kg), base and its rotational
    stiffness (N m/rad, spring base only), mesh nodes, mode (1-based), gravity prestress."""

    theta1: float = 45.0
    theta2: float = -15.0
    payload: float = 0.0
    base: str = "clamped"
    base_stiffness: float = 1.0e4
    nodes: int = 21
    mode: int = 1
    gravity: bool = False

    def robot(self) -> Manipulator:
        """The Table I robot in this state (payload as a point mass at the tip)."""
        spring = {"base_stiffness": float(self.base_stiffness)} if self.base == "spring" else {}
        return paper_manipulator(
            joint_angles_deg=(self.theta1, self.theta2),
            base=self.base,
            tip_mass=float(self.payload),
            **spring,
        )


def _first(state: State) -> int:
    """Index of the first flexible mode: a pinned base has one rigid mode (omega = 0)."""
    return 1 if state.base == "pinned" else 0


@lru_cache(maxsize=256)
def solve(state: State) -> ModalResult:
    """The lowest :data:`N_MODES` modes (Eq. 16-24; with ``K + K_G`` under the weight if
    ``state.gravity``) of ``state``'s robot; cached, a state is solved once."""
    g = GRAVITY if state.gravity else 0.0
    return modal(state.robot(), nodes=state.nodes, n_modes=N_MODES, gravity=g)


@lru_cache(maxsize=64)
def turn_curve(state: State) -> tuple[np.ndarray, np.ndarray]:
    """theta_1 (deg) from 0 to 360 and the first flexible omega (rad/s) there, for the rest of
    ``state`` (Fig. 9): :func:`~flexarm.sweep` on :data:`TURN_DEG` where it applies (no
    prestress, clamped or pinned base), else :func:`~flexarm.modal` every 30 deg."""
    base = replace(state, theta1=0.0, mode=1)
    if not state.gravity and state.base in ("clamped", "pinned"):
        angles = np.column_stack([TURN_DEG, np.full(len(TURN_DEG), state.theta2)])
        omega = sweep(base.robot(), angles, nodes=state.nodes, n_modes=2)
        return TURN_DEG, omega[:, _first(state)]
    turn = TURN_DEG[::2]
    return turn, np.array([solve(replace(base, theta1=t)).omega[_first(state)] for t in turn])


def _frequency_table(result: ModalResult) -> pd.DataFrame:
    """The frequencies of ``result``, rad/s and Hz, rounded to 4 decimals."""
    return result.table().round(4)


def shape(result: ModalResult, mode: int) -> np.ndarray:
    """The mass-normalized mode ``mode`` (1-based, 1 to ``result.n_modes``) of ``result``,
    DOF vector (Eq. 22)."""
    if result.modes is None:
        raise ValueError(f"method {result.method!r} gives no mode shapes")
    return result.modes[:, _mode_index(result, mode)]


def _mode_index(result: ModalResult, mode) -> int:
    """The 0-based column of the 1-based ``mode``; refuses anything but an int from 1 to
    ``result.n_modes`` in one line (0 would silently be the last mode)."""
    if (
        isinstance(mode, bool)
        or not isinstance(mode, int | np.integer)
        or not (1 <= mode <= result.n_modes)
    ):
        raise ValueError(
            f"mode must be an integer from 1 to {result.n_modes} (1-based), got "
            f"{check.shown(mode)}"
        )
    return int(mode) - 1


def scale_note(result: ModalResult, mode: int, scale: float) -> str:
    """The stated physical scale of a mode drawn at modal amplitude ``scale``: the axes are in
    metres and the displacements are drawn 1:1, so the amplitude is a physical motion."""
    q = shape(result, mode)
    largest = scale * float(np.hypot(q[0::3], q[1::3]).max())
    return f"drawn 1:1: largest nodal displacement {largest:.3f} m (η = {scale:.3g} √kg·m)"


class View:
    """The page's figure: the mode over the undeformed robot (left) and omega_1 against
    theta_1 (right); its artists are kept and updated, and each frame is rendered to PNG."""

    def __init__(self, dpi: int = 80):
        self.fig = Figure(figsize=(10.0, 4.2), dpi=dpi)
        self.fig.subplots_adjust(left=0.07, right=0.98, bottom=0.12, top=0.86, wspace=0.22)
        self.canvas = FigureCanvasAgg(self.fig)
        self.ax, self.turn = self.fig.subplots(1, 2, width_ratios=(1.15, 1.0))
        (self.rest,) = self.ax.plot([], [], color=UNDEFORMED, lw=3, solid_capstyle="round")
        (self.line,) = self.ax.plot([], [], color=DEFORMED, lw=1.8, label="mode")
        (self.dots,) = self.ax.plot([], [], "o", color=DEFORMED, ms=3.5)
        self.ax.set(xlabel="X (m)", ylabel="Y (m)", aspect="equal")
        for axis in (self.ax.xaxis, self.ax.yaxis, self.turn.yaxis):
            axis.set_major_locator(MaxNLocator(5))  # fewer tick labels: a faster redraw
        (self.curve,) = self.turn.plot([], [], ".-", color="C1", lw=1.6, ms=4)
        (self.here,) = self.turn.plot([], [], "o", color="C3", ms=6, label="current θ1")
        self.turn.set(
            xlabel="θ1 (deg)",
            ylabel="first flexible ω (rad/s)",
            xlim=(0, 360),
            xticks=range(0, 361, 90),
        )
        self.turn.legend(loc="lower right", fontsize=8)

    def draw(self, state: State, phase: int = 0) -> bytes:
        """Render ``state`` at animation frame ``phase`` (amplitude cos(2 pi phase / FRAMES))
        and return the PNG bytes."""
        result, (turn, curve) = solve(state), turn_curve(state)
        mesh, q = result.mesh, shape(result, state.mode)
        scale = mode_scale(mesh, q, FRACTION)
        self.rest.set_data(*polyline(element_points(mesh, 2)))
        amplitude = scale * np.cos(2.0 * np.pi * phase / FRAMES)
        self.line.set_data(*polyline(deformed_shape(mesh, q, amplitude, 11)))
        nodes = mesh.coords + amplitude * q.reshape(-1, 3)[:, :2]
        self.dots.set_data(nodes[:, 0], nodes[:, 1])
        ends = [deformed_shape(mesh, q, a, 11).reshape(-1, 2) for a in (scale, -scale)]
        xy = np.vstack([mesh.coords, *ends])
        lo, hi = xy.min(axis=0) - 0.1, xy.max(axis=0) + 0.1
        self.ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]))
        w, f = result.omega[state.mode - 1], result.hz[state.mode - 1]
        self.ax.set_title(
            f"Mode {state.mode}, {result.n_nodes} nodes: ω = {w:.2f} rad/s ({f:.2f} Hz)\n"
            + scale_note(result, state.mode, scale),
            fontsize=10,
        )
        self.curve.set_data(turn, curve)
        first = _first(state)
        self.here.set_data([state.theta1 % 360.0], [result.omega[first]])
        pad = max(0.15 * np.ptp(curve), 0.005 * curve.max(), 1e-3)
        self.turn.set_ylim(
            min(curve.min(), result.omega[first]) - pad,
            max(curve.max(), result.omega[first]) + pad,
        )
        self.turn.set_title(f"Fig. 9: ω1 against θ1 at θ2 = {state.theta2:g}°", fontsize=10)
        return self.png()

    def png(self) -> bytes:
        """The figure as PNG bytes (drawn by Agg, encoded by Pillow with light compression:
        twice as fast as ``savefig``)."""
        self.canvas.draw()
        image = Image.frombuffer("RGBA", self.canvas.get_width_height(), self.canvas.buffer_rgba())
        buffer = io.BytesIO()
        image.convert("RGB").save(buffer, format="png", compress_level=1)
        return buffer.getvalue()


def _table_html(result: ModalResult, mode: int) -> str:
    """The frequency table as HTML, the drawn mode in bold."""
    bold = " style='font-weight:bold'"
    rows = "".join(
        f"<tr{bold if k + 1 == mode else ''}><td>{k + 1}</td>"
        f"<td class='omega'>{w:.4f}</td><td>{f:.4f}</td></tr>"
        for k, (w, f) in enumerate(zip(result.omega, result.hz, strict=True))
    )
    head = "<tr><th>mode</th><th>ω (rad/s)</th><th>f (Hz)</th></tr>"
    return f"<table class='flexarm-frequencies'>{head}{rows}</table>"


class App:
    """The explorer page: widgets for every field of :class:`State` (each labelled with its
    symbol and unit, its value shown), a play control animating the mode, the figure of
    :class:`View` and the frequency table. Display ``app.widget`` (or ``app``) in a notebook.

    Sliders send their value on release (``continuous_update=False``); a change re-solves the
    state (a few ms on 21 nodes) and redraws one PNG; animation frames are cached per state.
    """

    def __init__(self, state: State | None = None):
        import ipywidgets as w  # the live page only

        self.state = state or State()
        s, style = self.state, {"description_width": "9em"}

        def wide():  # one Layout per widget: hiding one must not hide the others
            return w.Layout(width="28em")

        def slider(kind, value, description, **kw):
            return kind(
                value=value,
                description=description,
                continuous_update=False,
                style=style,
                layout=wide(),
                **kw,
            )

        self.controls: dict[str, Any] = {
            "theta1": slider(
                w.FloatSlider,
                s.theta1,
                "θ1 (deg)",
                min=-180,
                max=180,
                step=5,
                readout_format=".0f",
            ),
            "theta2": slider(
                w.FloatSlider,
                s.theta2,
                "θ2 (deg)",
                min=-180,
                max=180,
                step=5,
                readout_format=".0f",
            ),
            "payload": slider(
                w.FloatSlider,
                s.payload,
                "payload m (kg)",
                min=0,
                max=5,
                step=0.1,
                readout_format=".1f",
            ),
            "base": w.Dropdown(
                options=BASE_CHOICES, value=s.base, description="base", style=style, layout=wide()
            ),
            "base_stiffness": slider(
                w.FloatLogSlider,
                s.base_stiffness,
                "base k (N·m/rad)",
                base=10,
                min=1,
                max=7,
                step=0.25,
                readout_format=".3g",
            ),
            "nodes": w.Dropdown(
                options=[(f"{n} nodes", n) for n in MESHES],
                value=s.nodes,
                description="mesh",
                style=style,
                layout=wide(),
            ),
            "mode": slider(w.IntSlider, s.mode, "mode", min=1, max=N_MODES),
            "gravity": w.Checkbox(
                value=s.gravity, description=f"gravity prestress, g = {GRAVITY} m/s²", indent=False
            ),
        }
        self.play = w.Play(
            value=0,
            min=0,
            max=FRAMES - 1,
            interval=90,
            repeat=True,
            description="animate the mode",
        )
        self.phase = w.IntSlider(
            value=0,
            min=0,
            max=FRAMES - 1,
            description="phase",
            readout=False,
            style=style,
            layout=w.Layout(width="16em"),
        )
        w.jslink((self.play, "value"), (self.phase, "value"))
        self.image = w.Image(format="png", layout=w.Layout(width="800px"))
        self.table = w.HTML()
        self.status = w.HTML()
        self.status.add_class("flexarm-status")
        self.table.add_class("flexarm-table")
        self.view, self._frames = View(), dict[tuple[State, int], bytes]()
        for control in self.controls.values():
            control.observe(self._changed, names="value")
        self.phase.observe(self._animate, names="value")
        panel = w.VBox(
            [*self.controls.values(), w.HBox([w.Label("animate"), self.play, self.phase])]
        )
        self.widget = w.VBox([w.HBox([panel, self.table]), self.status, self.image])
        self.widget.add_class("flexarm-explorer")
        self._changed()

    def _read(self) -> State:
        values = {name: c.value for name, c in self.controls.items()}
        values["gravity"] = bool(values["gravity"]) and values["base"] == "clamped"
        return State(**values)

    def _changed(self, _change=None) -> None:
        spring = self.controls["base_stiffness"]
        spring.layout.display = None if self.controls["base"].value == "spring" else "none"
        self.controls["gravity"].disabled = self.controls["base"].value != "clamped"
        self.state = self._read()
        try:
            result = solve(self.state)
            self._draw()
        except ValueError as error:  # e.g. a payload that buckles the arm under its weight
            self.status.value = f"<b>not drawn:</b> {error}"
            self.table.value = ""
            return
        s = self.state
        self.table.value = _table_html(result, s.mode)
        self.status.value = (
            f"θ1 = {s.theta1:g}°, θ2 = {s.theta2:g}°, payload {s.payload:g} kg, {s.base} base, "
            f"{s.nodes} nodes{', gravity prestress' if s.gravity else ''}: "
            f"first flexible ω = <span class='omega1'>{result.omega[_first(s)]:.4f}</span> rad/s"
        )

    def _draw(self) -> None:
        key = (self.state, self.phase.value)
        if key not in self._frames:
            if len(self._frames) > 4 * FRAMES:
                self._frames.clear()
            self._frames[key] = self.view.draw(self.state, self.phase.value)
        self.image.value = self._frames[key]

    def _animate(self, _change=None) -> None:
        with contextlib.suppress(ValueError):  # not drawable: _changed has said why
            self._draw()

    def _repr_mimebundle_(self, **kwargs) -> dict | None:
        """The page's widget view, with a one-line text for a notebook read without a kernel."""
        bundle = self.widget._repr_mimebundle_(**kwargs)
        if bundle is not None:
            bundle["text/plain"] = f"explorer page (live widgets need a kernel): {self.state}"
        return bundle


def served() -> bool:
    """True in a kernel that Voila started (it sets ``SERVER_SOFTWARE=voila/...``)."""
    return os.environ.get("SERVER_SOFTWARE", "").startswith("voila/")


def mode_view(
    theta1: float = 45.0,
    theta2: float = -15.0,
    nodes: int = 21,
    mode: int = 1,
    n_modes: int = 6,
    base: str = "clamped",
) -> tuple[Figure, pd.DataFrame]:
    """Mode ``mode`` (1-based) of the Table I robot at joint angles ``theta1``, ``theta2``
    (deg) on ``nodes`` nodes, and the table of its lowest ``n_modes`` frequencies (Eq. 16-24)
    rounded to 4 decimals. Returns ``(fig, table)``."""
    robot = paper_manipulator(joint_angles_deg=(theta1, theta2), base=base)
    mode = check.positive_int("mode", mode)
    result = modal(robot, nodes=nodes, n_modes=max(n_modes, mode))
    fig, _, _ = mode_figure(result, _mode_index(result, mode), figsize=(5.5, 4.2))
    return fig, _frequency_table(result)


def show(theta1: float = 45.0, theta2: float = -15.0, nodes: int = 21, mode: int = 1) -> None:
    """Display :func:`mode_view`'s table and figure in a notebook: the default view drawn
    without widgets for headless runs. On the served page (:func:`served`) it draws nothing:
    the live :class:`App` above it is the view there."""
    from IPython.display import display  # notebooks only

    if served():
        return
    _, table = mode_view(theta1, theta2, nodes, mode)
    display(table)
    plt.show()


# fmt: off
__all__ = ["App", "BASE_CHOICES", "FRACTION", "GRAVITY", "MESHES", "State", "TURN_DEG", "View",
    "mode_view", "scale_note", "served", "shape", "show", "solve", "turn_curve"]
