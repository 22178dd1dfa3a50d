"""The house style for figures: one place for sizes, fonts, colours, and a byte-stable save."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np

from .shapes import deformed_shape, element_points, mode_scale

STYLE: dict[Any, Any] = {  # matplotlib types rcParams keys as literals
    "figure.figsize": (6.4, 4.4),
    "figure.dpi": 100,
    "savefig.dpi": 110,
    "font.size": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "svg.hashsalt": "flexarm",
}
UNDEFORMED = "0.6"
DEFORMED = "C0"
NODES = "C3"


def use_style() -> None:
    """Apply the house style to matplotlib (call once at the top of a notebook)."""
    mpl.rcParams.update(STYLE)


def save_figure(fig, path, **kwargs) -> None:
    """Save ``fig`` without dates or software metadata, so that regenerating changes no byte.

    Returns nothing, so that a notebook cell ending with it prints nothing.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fmt = path.suffix.lstrip(".").lower()
    metadata = {
        "png": {"Software": None},
        "svg": {"Date": None, "Creator": None},
        "pdf": {"CreationDate": None, "Producer": None, "Creator": None},
    }.get(fmt)
    fig.savefig(path, metadata=metadata, **kwargs)


def plot_mode(
    result,
    mode: int,
    ax=None,
    scale: float | None = None,
    label: str | None = None,
    color=DEFORMED,
    undeformed: bool = True,
    points: int = 21,
):
    """Draw mode ``mode`` (0-based) of a :class:`~flexarm.ModalResult` over the undeformed robot.

    The shape is interpolated inside each element with its shape functions and magnified by
    ``scale`` (default: largest nodal displacement = 15 % of the robot's size); returns the
    axes and the scale used.
    """
    if ax is None:
        _, ax = plt.subplots()
    mesh, q = result.mesh, result.modes[:, mode]
    scale = mode_scale(mesh, q) if scale is None else scale
    if undeformed:
        rest = element_points(mesh, 2)
        ax.plot(
            *polyline(rest), color=UNDEFORMED, lw=3, solid_capstyle="round", label="undeformed"
        )
    shape = deformed_shape(mesh, q, scale, points)
    ax.plot(*polyline(shape), color=color, lw=1.8, label=label or f"mode {mode + 1}")
    node_xy = mesh.coords + scale * q.reshape(-1, 3)[:, :2]
    ax.plot(node_xy[:, 0], node_xy[:, 1], "o", color=color, ms=3.5)
    ax.set_aspect("equal")
    ax.set_xlabel("X (m)")
    ax.set_ylabel("Y (m)")
    return ax, scale


def polyline(stations: np.ndarray):
    """x and y of element station arrays (n_el, points, 2) for ``ax.plot``, with NaN between
    elements so that one line draws them all."""
    gap = np.full((len(stations), 1, 2), np.nan)
    xy = np.concatenate([stations, gap], axis=1).reshape(-1, 2)
    return xy[:, 0], xy[:, 1]


def plot_mesh(mesh, ax=None, numbers: bool = True):
    """Draw the elements and nodes of a mesh, with node numbers (0-based) if ``numbers``."""
    if ax is None:
        _, ax = plt.subplots()
    ax.plot(*polyline(element_points(mesh, 2)), color=UNDEFORMED, lw=3, solid_capstyle="round")
    ax.plot(mesh.coords[:, 0], mesh.coords[:, 1], "o", color=NODES, ms=4)
    if numbers:
        for k, (x, y) in enumerate(mesh.coords):
            ax.annotate(str(k), (x, y), textcoords="offset points", xytext=(4, -10), fontsize=8)
    supported = np.flatnonzero(mesh.fixed.reshape(-1, 3).any(axis=1))
    ax.plot(*mesh.coords[supported].T, "s", color="k", ms=8, label="support")
    ax.set_aspect("equal")
    ax.set_xlabel("X (m)")
    ax.set_ylabel("Y (m)")
    return ax


def spy(matrix, ax=None, title: str = ""):
    """Sparsity pattern of a (sparse or dense) matrix, with its shape and non-zero count."""
    if ax is None:
        _, ax = plt.subplots()
    dense = np.abs(np.asarray(matrix.toarray() if hasattr(matrix, "toarray") else matrix))
    pattern = dense > 1e-12 * dense.max()  # round-off left by cancellations is not an entry
    ax.spy(pattern, markersize=2.5, color=DEFORMED)
    nnz = int(np.count_nonzero(pattern))
    ax.set_title(f"{title} {matrix.shape[0]}×{matrix.shape[1]}, {nnz} non-zeros".strip())
    ax.grid(False)
    return ax


def mode_figure(result, mode: int, scale: float | None = None, figsize=(6.4, 4.4)):
    """A figure of mode ``mode`` (0-based) with omega, f and the magnification in its title."""
    fig, ax = plt.subplots(figsize=figsize)
    _, scale = plot_mode(result, mode, ax=ax, scale=scale)
    w, f = result.omega[mode], result.hz[mode]
    ax.set_title(
        f"Mode {mode + 1}, {result.n_nodes} nodes: ω = {w:.2f} rad/s ({f:.2f} Hz)\n"
        f"displacements × {scale:.3g} (mass-normalized mode)",
        fontsize=10,
    )
    ax.legend(loc="best", fontsize=8)
    return fig, ax, scale


def animate_mode(result, mode: int, path, frames: int = 24, fps: int = 12, scale=None):
    """Write an animated GIF of mode ``mode`` oscillating over the undeformed robot."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    mesh, q = result.mesh, result.modes[:, mode]
    scale = mode_scale(mesh, q) if scale is None else scale
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(*polyline(element_points(mesh, 2)), color=UNDEFORMED, lw=3)
    (line,) = ax.plot([], [], color=DEFORMED, lw=1.8)
    extent = deformed_shape(mesh, q, scale, 11).reshape(-1, 2)
    lo = np.minimum(extent.min(axis=0), mesh.coords.min(axis=0)) - 0.1
    hi = np.maximum(extent.max(axis=0), mesh.coords.max(axis=0)) + 0.1
    extent = deformed_shape(mesh, -q, scale, 11).reshape(-1, 2)
    lo, hi = np.minimum(lo, extent.min(axis=0) - 0.1), np.maximum(hi, extent.max(axis=0) + 0.1)
    ax.set(
        xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), aspect="equal", xlabel="X (m)", ylabel="Y (m)"
    )
    ax.set_title(f"Mode {mode + 1}: ω = {result.omega[mode]:.2f} rad/s (× {scale:.3g})")

    def draw(k):
        line.set_data(
            *polyline(deformed_shape(mesh, q, scale * np.sin(2 * np.pi * k / frames), 21))
        )
        return (line,)

    anim = FuncAnimation(fig, draw, frames=frames, blit=True)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    anim.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return Path(path)
