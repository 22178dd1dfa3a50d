"""The explorer's pictures, each its own small figure rendered to PNG: the mode over the
undeformed robot (:class:`ModeView`, animated by blitting: the axes are drawn once per state,
each frame redraws only the moving line) and omega_1 against theta_1 (:class:`TurnView`, the
paper's Fig. 9). Artists are created once and updated in place (``set_data``).

A mode's amplitude is arbitrary: it is drawn at a chosen visual scale (its largest
displacement a fraction of the robot's size). A rigid-body mode is drawn as the rigid rotation
about the pivot, not as its linearisation (which would stretch the arms). An out-of-plane mode
is drawn as colour along the robot at rest: its w out of the drawing (:mod:`.plane_view`).
"""

from __future__ import annotations

import io
from dataclasses import replace

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import ScalarMappable
from matplotlib.collections import LineCollection
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from PIL import Image

from flexarm._numerics import rotate
from flexarm.shapes import deformed_shape, element_points, mode_scale
from flexarm.study.plotting import DEFORMED, UNDEFORMED, polyline

from .plane_view import segment_values, segments, w_along
from .state import (
    FRACTION,
    FRAMES,
    Spectrum,
    State,
    first_flexible,
    mode_of,
    plane_of,
    solve,
    turn_curve,
)

#: Stations drawn along each element.
POINTS = 11
#: The mode picture's limits snap to this grid (m); rendered axes kept for this many limits.
GRID = 0.25
BACKGROUNDS = 16


def png(canvas: FigureCanvasAgg) -> bytes:
    """The canvas's current buffer as PNG bytes (Pillow, light compression: twice as fast as
    ``savefig``); the caller has drawn it."""
    image = Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba())
    buffer = io.BytesIO()
    image.convert("RGB").save(buffer, format="png", compress_level=1)
    return buffer.getvalue()


def drawn_shape(
    result: Spectrum, mode: int, amplitude: float, fraction: float = FRACTION
) -> tuple[np.ndarray, np.ndarray]:
    """The robot in mode ``mode`` at ``amplitude`` (-1 to 1) of the drawn scale, whose largest
    displacement is ``fraction`` of the robot's size: ``(stations (n_el, POINTS, 2), nodes
    (n, 2))``. A rigid-body mode (index below ``result.n_rigid``) is turned rigidly about the
    pivot by the angle that moves the farthest node that far. In-plane modes only."""
    r, j = mode_of(result, mode)
    assert r.modes is not None  # the explorer's solver returns the vectors
    mesh, q = r.mesh, r.modes[:, j]
    if j < r.n_rigid:
        pivot = mesh.coords[0]
        reach = np.hypot(*(mesh.coords - pivot).T).max()
        size = np.ptp(mesh.coords, axis=0).max()
        chord = min(fraction * size / (2.0 * reach), 1.0)  # the farthest node moves that far
        angle = amplitude * np.sign(q[2] or 1.0) * 2.0 * np.arcsin(chord)
        nodes = pivot + rotate(angle, mesh.coords - pivot)
        return pivot + rotate(angle, element_points(mesh, POINTS) - pivot), nodes
    scale = amplitude * mode_scale(mesh, q, fraction)
    nodes = mesh.coords + scale * q.reshape(-1, 3)[:, :2]
    return deformed_shape(mesh, q, scale, POINTS), nodes


class ModeView:
    """The mode over the undeformed robot; :meth:`draw` renders one frame to PNG."""

    def __init__(self, dpi: int = 80):
        self.fig = Figure(figsize=(5.4, 4.2), dpi=dpi)
        self.fig.subplots_adjust(left=0.14, right=0.92, bottom=0.12, top=0.92)
        self.canvas = FigureCanvasAgg(self.fig)
        self.ax = self.fig.subplots()
        (self.rest,) = self.ax.plot([], [], color=UNDEFORMED, lw=3, solid_capstyle="round",
                                    animated=True)  # fmt: skip
        self.title = self.ax.text(0.5, 1.02, "", transform=self.ax.transAxes, ha="center",
                                  fontsize=10, animated=True)  # fmt: skip
        (self.line,) = self.ax.plot([], [], color=DEFORMED, lw=1.8, animated=True)
        (self.dots,) = self.ax.plot([], [], "o", color=DEFORMED, ms=3.5, animated=True)
        self.norm = Normalize(-1.0, 1.0)
        self.colours = LineCollection([], cmap="coolwarm", norm=self.norm, lw=5, animated=True)
        self.ax.add_collection(self.colours)
        self.bar = self.fig.colorbar(ScalarMappable(self.norm, "coolwarm"), ax=self.ax,
                                     fraction=0.04, pad=0.02, ticks=[-1, 0, 1])  # fmt: skip
        self.bar.ax.tick_params(labelsize=8)
        self.bar.ax.set_title("w", fontsize=9)  # out of the plane, -1..1 of its largest
        self._w: np.ndarray | None = None
        self.ax.set(xlabel="X (m)", ylabel="Y (m)", aspect="equal")
        for axis in (self.ax.xaxis, self.ax.yaxis):
            axis.set_major_locator(MaxNLocator(4))  # few tick labels: no overlap, fast
        self._drawn: tuple | None = None
        self._background = None
        self._backgrounds: dict[tuple, object] = {}

    def _axes_for(self, limits: tuple, out: bool):
        """The rendered axes (frame, ticks, labels) for ``limits`` (x0, x1, y0, y1) and the
        colour bar shown or not: drawn once per key (:data:`BACKGROUNDS` kept)."""
        key = (limits, out)
        self.ax.set(xlim=limits[:2], ylim=limits[2:])
        self.ax.apply_aspect()  # the axes' box for these limits (equal aspect), drawn or not
        if key not in self._backgrounds:
            if len(self._backgrounds) >= BACKGROUNDS:
                self._backgrounds.clear()
            self.bar.ax.set_visible(out)
            self.canvas.draw()
            self._backgrounds[key] = self.canvas.copy_from_bbox(self.fig.bbox)
        return self._backgrounds[key]

    def _setup(self, state: State, fraction: float) -> None:
        """Set what stays during the animation: the robot at rest, the limits (on a
        :data:`GRID` m grid, so that nearby states share the rendered axes), the title."""
        result = solve(state)
        r, j = mode_of(result, state.mode)
        mesh = r.mesh
        self.rest.set_data(*polyline(element_points(mesh, 2)))
        out = plane_of(result, state.mode) == "out"
        if out:  # w as colour on the robot at rest, +-1 at its largest
            stations, w = w_along(r, j, POINTS)
            self.colours.set_segments(list(segments(stations)))
            self._w = segment_values(w) / max(np.abs(w).max(), 1e-300)
            self.line.set_data([], [])
            self.dots.set_data([], [])
            xy = mesh.coords
        else:
            self._w = None
            ends = [drawn_shape(result, state.mode, a, fraction)[0] for a in (1.0, -1.0)]
            xy = np.vstack([mesh.coords, *(e.reshape(-1, 2) for e in ends)])
        lo = GRID * np.floor((xy.min(axis=0) - 0.1) / GRID)
        hi = GRID * np.ceil((xy.max(axis=0) + 0.1) / GRID)
        self._background = self._axes_for((lo[0], hi[0], lo[1], hi[1]), out)
        w = result.omega[state.mode - 1]
        where = " (out of the plane)" if out else ""
        self.title.set_text(f"mode {state.mode}{where}: ω = {w:.2f} rad/s")
        self._drawn = (state, fraction)

    def draw(self, state: State, phase: int = 0, fraction: float = FRACTION) -> bytes:
        """Render ``state`` at animation frame ``phase`` (amplitude cos(2 pi phase / FRAMES))
        with the drawn scale ``fraction``; returns the PNG bytes."""
        if self._drawn != (state, fraction):
            self._setup(state, fraction)
        amplitude = np.cos(2.0 * np.pi * phase / FRAMES)
        self.canvas.restore_region(self._background)
        self.ax.draw_artist(self.rest)
        self.ax.draw_artist(self.title)
        if self._w is not None:
            self.colours.set_array(amplitude * self._w)
            self.ax.draw_artist(self.colours)
            return png(self.canvas)
        stations, nodes = drawn_shape(solve(state), state.mode, amplitude, fraction)
        self.line.set_data(*polyline(stations))
        self.dots.set_data(nodes[:, 0], nodes[:, 1])
        self.ax.draw_artist(self.line)
        self.ax.draw_artist(self.dots)
        return png(self.canvas)


class TurnView:
    """The first flexible omega against theta_1 (Fig. 9), the current theta_1 marked."""

    def __init__(self, dpi: int = 80):
        self.fig = Figure(figsize=(4.6, 4.2), dpi=dpi)
        self.fig.subplots_adjust(left=0.2, right=0.96, bottom=0.12, top=0.92)
        self.canvas = FigureCanvasAgg(self.fig)
        self.ax = self.fig.subplots()
        (self.curve,) = self.ax.plot([], [], ".-", color="C1", lw=1.6, ms=4, animated=True)
        (self.here,) = self.ax.plot([], [], "o", color="C3", ms=6, label="current θ1",
                                    animated=True)  # fmt: skip
        self.title = self.ax.text(0.5, 1.02, "", transform=self.ax.transAxes, ha="center",
                                  fontsize=10, animated=True)  # fmt: skip
        self._backgrounds: dict[tuple, object] = {}
        self.ax.set(xlabel="θ1 (deg)", ylabel="first flexible in-plane ω (rad/s)", xlim=(0, 360))
        self.ax.set_xticks(range(0, 361, 90))
        self.ax.yaxis.set_major_locator(MaxNLocator(5))
        self.ax.legend(loc="lower right", fontsize=8)

    def draw(self, state: State) -> bytes:
        """Render the curve of ``state``'s configuration (in the plane) and its theta_1; PNG
        bytes."""
        state = replace(state, plane="in")
        result, (turn, curve) = solve(state), turn_curve(state)
        here = result.omega[first_flexible(result, state)]
        self.curve.set_data(turn, curve)
        self.here.set_data([state.theta1 % 360.0], [here])
        pad = max(0.15 * np.ptp(curve), 0.005 * curve.max(), 1e-3)
        lo, hi = min(curve.min(), here) - pad, max(curve.max(), here) + pad
        step = 10.0 ** np.floor(np.log10(hi - lo)) / 2.0  # snapped: nearby states share axes
        limits = (step * np.floor(lo / step), step * np.ceil(hi / step))
        self.ax.set_ylim(*limits)
        if limits not in self._backgrounds:
            if len(self._backgrounds) >= BACKGROUNDS:
                self._backgrounds.clear()
            self.canvas.draw()
            self._backgrounds[limits] = self.canvas.copy_from_bbox(self.fig.bbox)
        self.canvas.restore_region(self._backgrounds[limits])
        self.title.set_text(f"Fig. 9: ω against θ1 at θ2 = {state.theta2:g}°")
        for artist in (self.curve, self.here, self.title):
            self.ax.draw_artist(artist)
        return png(self.canvas)


__all__ = ["BACKGROUNDS", "GRID", "ModeView", "POINTS", "TurnView", "drawn_shape", "png"]
