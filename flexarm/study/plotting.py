"""The house style for figures: one place for sizes, fonts, colours, and a byte-stable save.

Mode shapes are drawn at a physical scale: the largest nodal displacement drawn is
:data:`ARM_FRACTION` of the arm length, and u and v (axial and transverse) share that one
magnification, so the axial component is drawn true to scale relative to the bending one.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np

from flexarm.shapes import deformed_shape, element_displacements, element_points
from flexarm.study.rounding import quantized, quantized_log, stabilize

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
    "savefig.bbox": "tight",  # no clipped labels, no wide margins
    "savefig.pad_inches": 0.05,
}
#: Largest nodal displacement drawn in a mode figure, as a fraction of the arm length.
ARM_FRACTION = 0.10
UNDEFORMED = "0.6"
DEFORMED = "C0"
NODES = "C3"


def mode_color(mode: int) -> str:
    """The colour of mode ``mode`` (0-based) in a figure that tells modes apart by colour."""
    return f"C{mode % 10}"


def use_style() -> None:
    """Apply the house style to matplotlib (call once at the top of a notebook)."""
    mpl.rcParams.update(STYLE)


def save_figure(fig, path, **kwargs) -> None:
    """Save ``fig`` without dates or software metadata, its data rounded by :func:`stabilize`,
    so that regenerating it, on this machine or another, changes no byte.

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
    stabilize(fig)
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
    ``scale`` (default :func:`mode_scale`: largest nodal displacement drawn = 10 % of the arm
    length); returns the axes and the scale used.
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


def arm_length(mesh) -> float:
    """Length of the longest member (arm) of a mesh (m)."""
    return float(np.bincount(mesh.member, weights=mesh.length).max())


def mode_scale(mesh, q: np.ndarray, fraction: float = ARM_FRACTION) -> float:
    """The magnification that draws the largest nodal displacement of ``q`` as ``fraction``
    of the arm length (a mode's amplitude is arbitrary; its drawing needs a stated scale)."""
    disp = float(np.hypot(q[0::3], q[1::3]).max())
    return fraction * arm_length(mesh) / disp if disp > 0 else 1.0


def scale_note(mesh, fraction: float = ARM_FRACTION) -> str:
    """The scale of a mode figure in words (for its title)."""
    return (
        f"largest displacement drawn = {fraction:.0%} of the arm length "
        f"({fraction * arm_length(mesh):.2g} m); u and v to one scale"
    )


def mode_figure(result, mode: int, scale: float | None = None, figsize=(6.4, 4.0), color=DEFORMED):
    """A figure of mode ``mode`` (0-based): omega, f and the physical scale in its title."""
    fig, ax = plt.subplots(figsize=figsize)
    _, scale = plot_mode(result, mode, ax=ax, scale=scale, color=color)
    w, f = result.omega[mode], result.hz[mode]
    drawn = scale * float(np.hypot(*result.modes[:, mode].reshape(-1, 3)[:, :2].T).max())
    fraction = drawn / arm_length(result.mesh)
    ax.set_title(
        f"Mode {mode + 1}, {result.n_nodes} nodes: ω = {w:.2f} rad/s ({f:.2f} Hz)\n"
        f"{scale_note(result.mesh, fraction)}",
        fontsize=9,
    )
    ax.legend(loc="best", fontsize=8)
    return fig, ax, scale


def displacement_along(mesh, q: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Interpolated global (dx, dy) at stations ``step`` apart along the chain, from the base.

    Every element length must be a multiple of ``step``, so that two meshes of the same
    robot give the same stations. Returns (s, d) with s the arc length (m), d shape (n, 2).
    """
    per = np.rint(mesh.length / step).astype(int)
    if not np.allclose(per * step, mesh.length) or len(set(per.tolist())) != 1:
        raise ValueError(f"step must divide every element length, got {step!r}")
    d = element_displacements(mesh, q, int(per[0]) + 1)  # (n_el, points, 2)
    d = np.vstack([d[0, :1], d[:, 1:].reshape(-1, 2)])
    s = np.arange(len(d)) * step
    return s, d


def shape_difference(fine, coarse, mode: int, step: float):
    """Arc length s and |q_coarse - q_fine| / max |q_fine| of mode ``mode`` along the chain.

    Both modes are M-normalised by their own meshes; the coarse one's sign is aligned on the
    fine one's tip (a mode's sign is arbitrary).
    """
    from flexarm.shapes import aligned_sign, tip_displacement

    q_fine = fine.modes[:, mode]
    q_coarse = aligned_sign(
        tip_displacement(fine.mesh, q_fine), coarse.mesh, coarse.modes[:, mode]
    )
    s, d_fine = displacement_along(fine.mesh, q_fine, step)
    _, d_coarse = displacement_along(coarse.mesh, q_coarse, step)
    size = np.hypot(*d_fine.T).max()
    return s, np.hypot(*(d_coarse - d_fine).T) / size


def animate_mode(
    result, mode: int, path, frames: int = 24, fps: int = 12, scale=None, color=DEFORMED
):
    """Write an animated GIF of mode ``mode`` oscillating over the undeformed robot."""
    fig, ax, line, shapes = mode_animation(result, mode, frames, scale, color)
    images = [frame.convert("RGB") for frame in _frames(fig, ax, line, shapes)]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    images[0].save(  # PillowWriter's arguments
        path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0
    )
    plt.close(fig)
    return Path(path)


def mode_animation(result, mode: int, frames: int = 24, scale=None, color=DEFORMED):
    """The figure of :func:`animate_mode` with its moving line, and the line's (x, y) in each
    frame: ``(fig, ax, line, shapes)``."""
    mesh, q = result.mesh, result.modes[:, mode]
    scale = mode_scale(mesh, q) if scale is None else scale
    fig, ax = plt.subplots(figsize=(5.6, 4.6))
    ax.plot(*polyline(element_points(mesh, 2)), color=UNDEFORMED, lw=3, label="undeformed")
    (line,) = ax.plot([], [], color=color, lw=1.8, label=f"mode {mode + 1}, oscillating")
    extent = deformed_shape(mesh, q, scale, 11).reshape(-1, 2)
    lo = np.minimum(extent.min(axis=0), mesh.coords.min(axis=0)) - 0.1
    hi = np.maximum(extent.max(axis=0), mesh.coords.max(axis=0)) + 0.1
    extent = deformed_shape(mesh, -q, scale, 11).reshape(-1, 2)
    lo, hi = np.minimum(lo, extent.min(axis=0) - 0.1), np.maximum(hi, extent.max(axis=0) + 0.1)
    ax.set(
        xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), aspect="equal", xlabel="X (m)", ylabel="Y (m)"
    )
    ax.set_title(
        f"Mode {mode + 1}: ω = {result.omega[mode]:.2f} rad/s\n{scale_note(mesh)}", fontsize=8
    )
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()  # frames are the figure as it is: no bbox="tight"
    shapes = [
        polyline(deformed_shape(mesh, q, scale * np.sin(2 * np.pi * k / frames), 21))
        for k in range(frames)
    ]
    return fig, ax, line, shapes


def _frames(fig, ax, line, shapes):
    """The figure drawn at ``savefig.dpi`` with ``line`` on each (x, y) of ``shapes``, as
    opaque PIL images: the pixels of ``fig.savefig(format="rgba")`` per frame (what
    matplotlib's PillowWriter grabs), but the artists drawn before ``line`` are drawn once and
    restored, and only ``line`` and those after it (spines, title, legend) are redrawn."""
    from PIL import Image

    dpi = mpl.rcParams["savefig.dpi"]
    fig.set_dpi(fig.dpi if dpi == "figure" else dpi)
    artists = sorted((a for a in ax.get_children() if a is not ax.patch), key=lambda a: a.zorder)
    ahead = [a for a in artists[artists.index(line) :] if a.get_visible()]  # Axes.draw's order
    canvas = fig.canvas
    canvas.draw()  # places the titles, which a draw without them would move
    placed = [(a, a.get_position()) for a in ahead if isinstance(a, mpl.text.Text)]
    for a in ahead:
        a.set_visible(False)
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    for a in ahead:
        a.set_visible(True)
    for a, position in placed:
        a.set_position(position)
    for x, y in shapes:
        line.set_data(x, y)
        canvas.restore_region(background)
        for a in ahead:
            ax.draw_artist(a)
        rgba = canvas.buffer_rgba()
        yield Image.frombuffer("RGBA", (rgba.shape[1], rgba.shape[0]), bytes(rgba), "raw")


#: The bottom of a shape-difference plot: differences below it are round-off or nodes where
#: both meshes agree exactly.
DIFFERENCE_FLOOR = 1e-7


def difference_figure(fine, coarse, step: float, figsize=(6.4, 3.4)):
    """|q_coarse - q_fine| / max |q_fine| of every mode along the chain, on a log scale (the
    magnified difference of two meshes' shapes, :func:`shape_difference`); returns the figure
    and the largest difference of each mode (1-based keys)."""
    fig, ax = plt.subplots(figsize=figsize)
    worst = {}
    for k in range(min(fine.n_modes, coarse.n_modes)):
        s, d = shape_difference(fine, coarse, k, step)
        ax.semilogy(
            s, quantized_log(d, DIFFERENCE_FLOOR), color=mode_color(k), label=f"mode {k + 1}"
        )
        worst[k + 1] = float(d.max())
    ax.axvline(
        float(np.bincount(fine.mesh.member, weights=fine.mesh.length)[0]), color="0.6", lw=0.8
    )
    top = 2 * max(worst.values())  # the axis ends just above the data
    ax.set(xlabel="arc length s from the base (m); the joint is the grey line",
           ylim=(DIFFERENCE_FLOOR, top),
           ylabel=f"|q{coarse.n_nodes} − q{fine.n_nodes}| / max |q{fine.n_nodes}|",
           title=f"{coarse.n_nodes}-node mode minus {fine.n_nodes}-node mode")  # fmt: skip
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.0, 0.5))  # off the data
    return fig, worst


def omega_against_theta1(theta1, curves: dict, title: str, figsize=(6.4, 3.6), colors=None):
    """ω1 (rad/s) against θ1 (deg), one line per entry of ``curves`` (label: values);
    ``colors``, one per curve, overrides the default grey-then-:data:`DEFORMED`."""
    fig, ax = plt.subplots(figsize=figsize)
    styles: list[dict[str, Any]] = [{"color": "0.4", "lw": 2}, {"color": DEFORMED}]
    for k, (label, values) in enumerate(curves.items()):
        style = dict(styles[min(k, 1)], **({} if colors is None else {"color": colors[k]}))
        ax.plot(theta1, values, label=label, **style)
    ax.set(xlabel="θ1 (deg)", ylabel="ω1 (rad/s)", xticks=range(0, 361, 90), title=title)
    ax.legend(fontsize=8, loc="best")
    return fig


#: The colour of a sag (the flexible minus the rigid position) in the end-of-arm figure.
SAG = "C1"


def end_of_arm_figure(
    theta1, rigid, sag, magnification: float, title: str, arrows=tuple(range(0, 360, 30))
):
    """The end of the arm, rigid (dashed circle) against flexible (sag × ``magnification``,
    arrows from rigid to flexible at the ``arrows`` angles), and the sag split across the arm
    (positive along the counter-clockwise tangent, the direction of increasing θ1) and along it
    (positive outwards), in mm."""
    theta1 = np.asarray(theta1, dtype=float)
    radial_dir = rigid / np.linalg.norm(rigid, axis=1)[:, None]
    tangent = np.column_stack([-np.sin(np.radians(theta1)), np.cos(np.radians(theta1))])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    ax = axes[0]
    radius = float(np.abs(rigid).max())
    flexible = quantized(rigid + magnification * sag, radius)
    ax.plot(*rigid.T, "--", color="0.4", lw=1.5, label="rigid (Eq. 7, R = 0)")
    ax.plot(
        *flexible.T,
        color=DEFORMED,
        label=f"flexible, sag × {magnification:g}",
    )
    head = dict(arrowstyle="-|>", color=SAG, lw=1.6, mutation_scale=12)
    size = np.linalg.norm(sag, axis=1)
    for t in arrows:
        i = int(np.argmin(np.abs(theta1 - t)))
        if size[i] > 0.01 * size.max():  # no arrowhead where there is no sag to point along
            ax.annotate("", flexible[i], rigid[i], arrowprops=head)
    ax.plot(
        [], [], color=SAG, lw=1.6, marker=">", label=f"sag × {magnification:g}: rigid → flexible"
    )
    ax.set(aspect="equal", xlabel="X (m)", ylabel="Y (m), gravity along −Y",
           title="end of arm 2, θ1 = 0…360°")  # fmt: skip
    ax.legend(fontsize=7, loc="center")
    across = 1e3 * np.einsum("ij,ij->i", sag, tangent)
    along = 1e3 * np.einsum("ij,ij->i", sag, radial_dir)
    span = float(np.abs(across).max())
    axes[1].plot(theta1, quantized(across, span), color=SAG,
                 label="across the arm (+ counter-clockwise)")  # fmt: skip
    axes[1].plot(theta1, quantized(along, span), ":", color=SAG, lw=2,
                 label="along the arm (+ outwards)")  # fmt: skip
    axes[1].set(xlabel="θ1 (deg)", ylabel="r_flexible − r_rigid (mm)", title="static sag",
                xticks=range(0, 361, 90))  # fmt: skip
    axes[1].legend(fontsize=8, loc="lower center")
    fig.suptitle(title, fontsize=10)
    return fig


__all__ = [
    "ARM_FRACTION",
    "DEFORMED",
    "DIFFERENCE_FLOOR",
    "NODES",
    "SAG",
    "STYLE",
    "UNDEFORMED",
    "animate_mode",
    "mode_animation",
    "arm_length",
    "difference_figure",
    "displacement_along",
    "end_of_arm_figure",
    "mode_color",
    "mode_figure",
    "mode_scale",
    "omega_against_theta1",
    "plot_mesh",
    "plot_mode",
    "polyline",
    "save_figure",
    "scale_note",
    "shape_difference",
    "spy",
    "use_style",
]
