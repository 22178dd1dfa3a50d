"""The study's figures beyond :mod:`flexarm.study.plotting`'s drawings of a model: convergence, the
Wittrick-Williams count, the paper's readings, the arm in motion (Figure 9 (c)-(g)), payload and
servo stiffness. Each function draws results already computed and returns the figure; the
house style is :func:`flexarm.study.plotting.use_style`'s (the notebooks apply it first)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from flexarm.motion.response import SMALL_DEFLECTION
from flexarm.study import plotting, rounding


def wittrick_williams_figure(frame, w: np.ndarray, roots):
    """The Wittrick-Williams count ``J(omega) = J_0 + s{K(omega)}`` (notebook 08a) of ``frame``
    (:func:`flexarm.references.frame_stiffness.exact_frame`) at the trial frequencies ``w``
    (rad/s), as staircases over grey lines at the exact ``roots``."""
    J = np.array([frame.count(x) for x in w])
    J0 = np.array([frame.clamped_count(x) for x in w])
    fig, ax = plt.subplots()
    ax.step(w, J, where="post", label=r"$J(\omega)$")
    ax.step(w, J0, where="post", ls="--", label=r"$J_0$ (clamped arms)")
    ax.step(w, J - J0, where="post", ls=":", label=r"$s\{K(\omega)\}$")
    for x in roots:
        ax.axvline(x, color="0.8", lw=0.8, zorder=0)
    ax.set_xlabel(r"trial $\omega$ (rad/s)")
    ax.set_ylabel("count of frequencies below")
    ax.legend()
    return fig


def exact_vs_fem_modes(exact, fem, n: int = 3, figsize=(10.5, 3.6)):
    """The first ``n`` exact mode shapes (a fine :class:`~flexarm.ModalResult` of
    ``method="exact"``) with the FEM ones of ``fem`` drawn on them, at one scale per mode."""
    fig, axes = plt.subplots(1, n, figsize=figsize)
    for k, ax in enumerate(axes):
        scale = plotting.mode_scale(exact.mesh, exact.modes[:, k])
        plotting.plot_mode(exact, k, ax=ax, scale=scale, label="exact", color="C0")
        plotting.plot_mode(
            fem,
            k,
            ax=ax,
            scale=scale,
            label=f"FEM, {fem.mesh.n_nodes} nodes",
            color="C3",
            undeformed=False,
        )
        ax.set_title(rf"mode {k + 1}: $\omega$ = {exact.omega[k]:.2f} rad/s", fontsize=9)
        ax.legend(fontsize=7, loc="best")
    fig.suptitle(plotting.scale_note(exact.mesh), fontsize=9)
    return fig


def convergence_figure(conv: pd.DataFrame, order: pd.Series, fit_range, modes=(1, 2, 3)):
    """Relative error of ``modes`` against elements per arm (log-log) from
    :func:`flexarm.study.verification.convergence.convergence_table`: resolved points with the
    fitted ``h^-order`` line over ``fit_range``, and the unresolved range below
    :data:`~flexarm.study.verification.convergence.RESOLVED_ERROR` as a grey band (no round-off
    value is plotted: it differs from one machine's BLAS to another's)."""
    from flexarm.study.verification.convergence import RESOLVED_ERROR

    meshes = sorted(conv.elements_per_arm.unique())
    fig, ax = plt.subplots()
    for k, color in zip(modes, ("C0", "C1", "C2"), strict=True):
        m = conv[conv["mode"] == k]
        ok = (m.regime == "discretization").to_numpy()
        # errors near 1e-9 carry ~1e-3 of round-off: drawn to 1e-2 decades (2 %), well
        # below a marker, so that no machine's BLAS moves a pixel
        n = m.elements_per_arm.to_numpy()
        e = rounding.quantized_log(m.rel_error.abs().to_numpy(), 1e-300, step=1e-2)
        ax.loglog(n[ok], e[ok], "o-", color=color, label=rf"$\omega_{k}$, order {order[k]:.2f}")
        fit = m[m.elements_per_arm.between(*fit_range)]
        c = np.exp(np.mean(np.log(fit.rel_error) + order[k] * np.log(fit.elements_per_arm)))
        nn = np.array([meshes[0], meshes[-1]], dtype=float)
        fitted = rounding.quantized_log(c * nn ** -order[k], 1e-300, step=1e-2)
        ax.loglog(nn, fitted, "-", color=color, lw=0.6, alpha=0.5)
    bottom = RESOLVED_ERROR / 100
    ax.axhspan(bottom, RESOLVED_ERROR, color="0.85", zorder=0)
    ax.set_ylim(bottom=bottom)
    ax.set_xlabel("elements per arm")
    ax.set_ylabel(r"relative error $|\omega_h - \omega| / \omega$")
    ax.set_title("FEM against the exact solution (paper's robot, clamped)")
    ax.fill_between([], [], color="0.85", label=f"not resolved (error < {RESOLVED_ERROR:.0e})")
    fig.set_size_inches(6.4, 5.6)
    ax.legend(fontsize=8, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    fig.subplots_adjust(bottom=0.3)
    return fig


def slenderness_figure(slender: pd.DataFrame, arm_slenderness: float, anchor_at: float = 100.0):
    """``1 - omega1_T / omega1_EB`` against the arms' slenderness ``L/r`` (log-log, notebook
    08b) with the ``(r/L)^2`` line through ``anchor_at`` and the paper's arm marked."""
    fig, ax = plt.subplots()
    ax.loglog(
        slender.index,
        slender["1 - ratio"],
        "o-",
        label=r"$\omega_1$, Timoshenko vs Euler-Bernoulli",
    )
    x = np.array([slender.index[0], slender.index[-1]], dtype=float)
    anchor = slender["1 - ratio"].loc[anchor_at]
    ax.loglog(x, anchor * (x / anchor_at) ** -2, "k--", lw=0.8, label=r"$\propto (r/L)^2$")
    ax.axvline(arm_slenderness, color="0.6", lw=0.8)
    ax.text(arm_slenderness, 0.1, " paper's arm", color="0.4", fontsize=8)
    ax.set_xlabel(r"slenderness $L/r$ of each arm")
    ax.set_ylabel(r"$1 - \omega_{1,\mathrm{T}} / \omega_{1,\mathrm{EB}}$")
    ax.legend()
    return fig


def misprint_figure(pairs: dict, labels, figsize=(8.4, 3.8)):
    """The entries where each printed element matrix differs from the corrected one (red, x),
    one panel per ``{title: (printed, corrected)}`` of ``pairs`` (Eq. 2-3)."""
    fig, axes = plt.subplots(1, len(pairs), figsize=figsize)
    for ax, (title, (printed, correct)) in zip(axes, pairs.items(), strict=True):
        wrong = ~np.isclose(printed, correct, rtol=1e-12, atol=0)
        ax.imshow(wrong, cmap="Reds", vmin=0, vmax=1.5)
        for i, j in zip(*np.nonzero(wrong), strict=True):
            ax.text(j, i, "x", ha="center", va="center", fontsize=12)
        n = len(labels)
        ax.set(
            title=f"{title}: misprinted entries: {wrong.sum()}", xticks=range(n), yticks=range(n)
        )
        ax.set_xticklabels(labels)
        ax.set_yticklabels(labels)
        ax.grid(False)
    fig.tight_layout()
    return fig


def readings_figure(table: pd.DataFrame, nodes, paper: pd.DataFrame, figsize=(7.2, 8.4)):
    """Each reading's three values (log scale, one marker per mesh of ``nodes``) against the
    band of the printed Table II values ``paper`` (shaded); a rigid-body mode (omega = 0) is
    drawn at the left edge of the axis, as an open triangle pointing left."""
    fig, ax = plt.subplots(figsize=figsize)
    names = list(dict.fromkeys(table.reading))
    values = table[["omega1", "omega2", "omega3"]].to_numpy()
    edge = values[values > 0].min() / 4  # omega = 0 has no place on a log axis: its edge
    for i, n in enumerate(nodes):
        marker = "oxsd"[i % 4]
        sub = table[table.nodes == n].set_index("reading").loc[names]
        for k in (1, 2, 3):
            v = sub[f"omega{k}"].to_numpy()
            row = np.arange(len(names)) + 0.12 * (i - (len(nodes) - 1) / 2) * (v <= 0)
            ax.scatter(np.where(v > 0, v, np.nan), row, marker=marker, s=22, color=f"C{k - 1}",
                       label=f"mode {k}, {n} nodes")  # fmt: skip
            ax.scatter(np.where(v > 0, np.nan, edge) * (1 + 0.6 * (k - 1)), row, marker="<",
                       s=26, facecolors="none", edgecolors=f"C{k - 1}")  # fmt: skip
    ax.scatter([], [], marker="<", s=26, facecolors="none", edgecolors="0.3",
               label="omega = 0 (rigid-body mode)")  # fmt: skip
    band = (paper.min().min(), paper.max().max())
    ax.axvspan(*band, color="0.8", zorder=0, label="Table II values")
    ax.set_xscale("log")
    ax.set_xlim(left=edge / 1.5)
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("printed value under the reading (rad/s); omega = 0 at the left edge")
    ax.legend(fontsize=7, ncol=3, loc="lower center", bbox_to_anchor=(0.4, 1.0))
    fig.tight_layout()
    return fig


#: Line colours of the three models compared in notebook 10a.
MODEL_COLORS = {"linear": "C0", "coupled": "C1", "exudyn": "k"}
MODEL_LABELS = {"linear": "flexarm linear", "coupled": "flexarm coupled", "exudyn": "Exudyn"}


def spectrum_figure(response, omega_axis, amplitude, omega1: float, window_end: float):
    """Figure 9 (c): the end-of-arm error of a turn along and across the arm, and the spectrum
    of the across component with omega1 marked."""
    components = 1e3 * response.error_components()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6.4, 5.6))
    show = response.t <= window_end
    ax1.plot(response.t[show], components[show, 1], label="across the arm")
    ax1.plot(response.t[show], components[show, 0], label="along the arm")
    ax1.axvline(response.move_end, color="0.5", ls="--", lw=1)
    ax1.set(xlabel="t (s)", ylabel="end-of-arm error (mm)")
    ax1.legend(fontsize=8)
    # a linear axis: the one sharp peak at omega1 is the finding; a log axis would show the
    # spectrum's floor, whose relative round-off differs from one BLAS to another
    band = (omega_axis > omega1 / 2) & (omega_axis < 4 * omega1)  # the vibration, not the drift
    top = 1.15 * amplitude[band].max()
    ax2.plot(omega_axis, amplitude, lw=1)
    ax2.axvline(omega1, color="C3", ls="--", lw=1)
    ax2.text(omega1, top, rf" $\omega_1$ = {omega1:.2f} rad/s", color="C3", va="top")
    ax2.set(xlim=(0, 4 * omega1), ylim=(0, top))
    ax2.set(xlabel=r"$\omega$ (rad/s)", ylabel="amplitude (mm)")
    fig.tight_layout()
    return fig


def models_figure(runs: dict, moves: list[str], shaper: str = "none"):
    """Figure 9 (g): the residual distance of the end of the arm from its final static
    position after each move, by the three models (one panel per move)."""
    fig, axes = plt.subplots(1, len(moves), figsize=(3.2 * len(moves), 3.4), sharey=False)
    for ax, move in zip(np.atleast_1d(axes), moves, strict=True):
        for model, color in MODEL_COLORS.items():
            r = runs[move, shaper, model]
            after = r.t[r.move_index :] - r.move_end
            ax.plot(after, 1e3 * r.residual(), color=color, lw=1.0, label=MODEL_LABELS[model])
        ax.set(title=move, xlabel="t after the move (s)")
    np.atleast_1d(axes)[0].set_ylabel("distance from the final sag (mm)")
    np.atleast_1d(axes)[0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def residual_vs_move_time_figure(
    sweep: pd.DataFrame, points: pd.DataFrame, period1: float, reach: float
):
    """Figure 9 (d): the linear model's residual against T / T1 (with and without weight and
    the one-mode closed form), the coupled model and Exudyn at a few move times, and the range
    where the end of the arm deflects more than SMALL_DEFLECTION of the robot's length shaded."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    x = sweep.T_over_period1
    ax.semilogy(x, 1e3 * sweep.residual_m, color="C0", lw=2, label="linear")
    ax.semilogy(x, 1e3 * sweep.residual_no_weight_m, color="C2", lw=0.8, label="linear, g = 0")
    closed = 1e3 * np.maximum(sweep.closed_form_mode1_m, 1e-12)
    ax.semilogy(x, closed, "k:", lw=1, label="one mode, closed form")
    for model, marker in (("coupled", "o"), ("exudyn", "x")):
        y = 1e3 * points[f"{model}_m"]
        ax.semilogy(points.index / period1, y, marker, color=MODEL_COLORS[model], ms=5,
                    label=MODEL_LABELS[model])  # fmt: skip
    large = x[sweep.peak_error_m > SMALL_DEFLECTION * reach]
    if len(large):
        ax.axvspan(x.min(), large.max(), color="0.85", zorder=0)
        ax.text(x.min(), 1e-4, f" u/L > {100 * SMALL_DEFLECTION:g} %", fontsize=8)
    for n in range(1, int(x.max()) + 1):
        ax.axvline(n, color="C3", lw=0.5, alpha=0.4)
    ax.set(xlabel=r"move time $T$ / first period $2\pi/\omega_1$", ylim=(1e-5, 1e3 * reach))
    ax.set_ylabel("residual vibration (mm)")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return fig


#: One colour per shaper in every figure of notebooks 10b and 12 (ZV the green of notebook 12's
#: ZV band); in notebook 12 the line style tells the design payload (:func:`design_style`).
SHAPER_COLORS = {"unshaped": "0.3", "ZV": "C2", "ZVD": "C4"}


def shaper_color(name: str) -> str:
    """The colour of shaper ``name`` (``"none"``/``"unshaped"``, ``"zv"``, ``"zvd"``, any case)."""
    key = "unshaped" if name.lower() in ("none", "unshaped") else name.upper()
    return SHAPER_COLORS[key]


def design_style(label: str) -> dict:
    """Colour and line style of a shaper design labelled ``"ZVD at 0.71 kg"`` (or ``"ZV"``,
    ``"unshaped"``): the colour names the shaper (:data:`SHAPER_COLORS`), solid a design for
    the robot without payload, dashed one for a payload.

    >>> design_style("ZVD at 0.71 kg")
    {'color': 'C4', 'ls': '--'}
    """
    shaper, _, payload = label.partition(" at ")
    return {"color": shaper_color(shaper), "ls": "-" if payload in ("", "0 kg") else "--"}


def shaped_moves_figure(runs: dict, move_time: float):
    """Figure 9 (e): the tip deflection across the arm minus the final sag, unshaped and
    shaped."""
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for name, r in runs.items():
        across = 1e3 * r.error_components(about_final=True)[:, 1]
        label = f"{name} (move ends {r.move_end:.3f} s)"
        ax.plot(r.t, across, lw=1.2, color=shaper_color(name), label=label)
    ax.axvline(move_time, color="0.5", ls="--", lw=1)
    ax.set(xlabel="t (s)", ylabel="deflection across the arm\nminus the final sag (mm)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def sensitivity_figure(ratios_fine, closed_form: dict, measured: dict):
    """Figure 9 (f): residual relative to the unshaped one against the design ratio, closed
    form (one oscillator, lines) and the robot (simulated, markers), on a log axis so that the
    notch at the design point and the robot's floor there show."""
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for name, curve in closed_form.items():
        color, shown = shaper_color(name), name.upper()
        ax.plot(ratios_fine, 100 * curve, color=color, lw=1.2, label=f"{shown}, closed form")
        table = measured[name]
        ax.plot(table.design_ratio, 100 * table.relative_residual, "o", color=color, ms=4,
                label=f"{shown}, robot")  # fmt: skip
    ax.axhline(5, color="0.5", ls=":", lw=1, label="5 %")
    ax.set(
        yscale="log",
        ylim=(0.02, 150),
        xlabel=r"$\omega_{design} / \omega_1$",
        ylabel="residual / unshaped residual (%)",
    )
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def payload_frequency_figure(by_mass: pd.DataFrame, band: tuple[float, float], nodes: int):
    """omega_1 and omega_2 relative to the payload-free robot against the tip mass, with the
    band of omega_1 / omega_d a ZV shaper tolerates at 5 % residual."""
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for k, marker in ((1, "o"), (2, "s")):
        rel = by_mass[f"omega{k}_rad_s"] / by_mass[f"omega{k}_rad_s"].iloc[0]
        ax.plot(by_mass.tip_mass_kg, rel, marker + "-", ms=3, label=rf"$\omega_{k}$")
    ax.axhspan(*band, color="C2", alpha=0.2, label="ZV shaper: residual < 5 %")
    ax.set_xlabel("payload mass at the tip (kg)")
    ax.set_ylabel(r"$\omega / \omega$(no payload)")
    ax.set_title(f"Payload: clamped robot of Table I, {nodes} nodes")
    ax.legend()
    return fig


def base_stiffness_figure(ks: np.ndarray, sweeps: dict, limits: dict, nodes: int):
    """omega_1, omega_2 of the spring base against the servo stiffness for each hub inertia
    (``{J: stiffness_sweep}``, solid then dashed), with the pinned and clamped limits and the
    rigid oscillator ``sqrt(k / J_base)`` of the first J."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for (J, s), ls in zip(sweeps.items(), ("-", "--"), strict=True):
        for k in (1, 2):
            label = rf"$\omega_{k}$, $J$ = {J:g} kg m$^2$"
            ax.loglog(ks, s[f"omega{k}_rad_s"], ls, color=f"C{k - 1}", label=label)
        ax.axhline(limits[J]["pinned"][0], color="C1", ls=ls, lw=0.8)  # omega2's k -> 0 limit
    J0 = next(iter(sweeps))
    s0, lim0 = sweeps[J0], limits[J0]
    label = rf"$\sqrt{{k / J_{{base}}}}$, $J$ = {J0:g}"
    ax.loglog(ks, s0.rigid_oscillator_rad_s, ":", color="0.4", label=label)
    ax.hlines(lim0["clamped"], ks[0], ks[-1], color="k", ls=":", lw=1)
    ax.text(ks[0], lim0["clamped"][0] * 1.05, "clamped", fontsize=8)
    ax.text(ks[0], lim0["pinned"][0] * 1.05, "pinned (first elastic)", fontsize=8, color="C1")
    ax.set(
        ylim=(0.5, 400),
        xlabel="servo stiffness k (N m/rad)",
        ylabel=r"$\omega$ (rad/s)",
        title=f"Spring base between pinned and clamped: Table I robot, {nodes} nodes",
    )
    ax.legend(fontsize=7, loc="lower right")
    return fig


def shaper_payload_figure(designs: dict, angle_deg: float, move_time: float):
    """The simulated relative residual V (%) of each shaper design ``{label: (robustness table,
    shaper)}`` against the payload, with the one-mode closed form dotted and the 5 % level."""
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for k, (label, (t, s)) in enumerate(designs.items()):
        ax.plot(t.tip_mass_kg, 100 * t[f"{s}_relative"], label=label, **design_style(label))
        closed = "one mode, closed form" if k == 0 else None
        ax.plot(t.tip_mass_kg, 100 * t[f"{s}_closed_form"], "k:", lw=1, label=closed)
    ax.axhline(5, color="0.5", lw=0.8)
    ax.set(
        xlabel="payload mass at the tip (kg)",
        ylabel="residual V (% of unshaped)",
        title=f"Shapers against payload, straight robot: {angle_deg:g} deg in {move_time:g} s",
    )
    ax.legend(fontsize=8)
    return fig


def residual_mm_figure(long: pd.DataFrame, angle_deg: float, move_time: float):
    """The absolute residual (mm, log scale) of a move against the payload, one line per column
    of a ``move_residual_table`` (metres) after ``tip_mass_kg``, styled by :func:`design_style`."""
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for col in long.columns[1:]:
        style = design_style(col)
        ax.plot(long.tip_mass_kg, 1e3 * long[col], marker="o", ms=3, label=col, **style)
    ax.set(
        yscale="log",
        xlabel="payload mass at the tip (kg)",
        ylabel="residual (mm)",
        title=f"Residual after {angle_deg:g} deg in {move_time:g} s, straight robot (as in 10b)",
    )
    ax.legend(fontsize=8, ncol=2)
    return fig


__all__ = [
    "MODEL_COLORS",
    "MODEL_LABELS",
    "SHAPER_COLORS",
    "base_stiffness_figure",
    "convergence_figure",
    "design_style",
    "exact_vs_fem_modes",
    "misprint_figure",
    "models_figure",
    "payload_frequency_figure",
    "readings_figure",
    "residual_mm_figure",
    "residual_vs_move_time_figure",
    "sensitivity_figure",
    "shaped_moves_figure",
    "shaper_color",
    "shaper_payload_figure",
    "slenderness_figure",
    "spectrum_figure",
    "wittrick_williams_figure",
]
