"""The figures of the arm in motion (Figure 9 (c)-(g), notebooks ``10a_end_of_arm_dynamics``
and ``10b_input_shaping``), in the house style of :mod:`flexarm.plotting`. Each function draws
from results already computed by :mod:`flexarm.motion` and returns the figure."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .motion.response import SMALL_DEFLECTION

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


def shaped_moves_figure(runs: dict, move_time: float):
    """Figure 9 (e): the tip deflection across the arm minus the final sag, unshaped and
    shaped."""
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for name, r in runs.items():
        across = 1e3 * r.error_components(about_final=True)[:, 1]
        ax.plot(r.t, across, lw=1.2, label=f"{name} (move ends {r.move_end:.3f} s)")
    ax.axvline(move_time, color="0.5", ls="--", lw=1)
    ax.set(xlabel="t (s)", ylabel="deflection across the arm\nminus the final sag (mm)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def sensitivity_figure(ratios_fine, closed_form: dict, measured: dict):
    """Figure 9 (f): residual relative to the unshaped one against the design ratio, closed
    form (one oscillator, lines) and the robot (simulated, markers)."""
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for k, (name, curve) in enumerate(closed_form.items()):
        ax.plot(
            ratios_fine, 100 * curve, color=f"C{k}", lw=1.2, label=f"{name.upper()}, closed form"
        )
        table = measured[name]
        ax.plot(table.design_ratio, 100 * table.relative_residual, "o", color=f"C{k}", ms=4,
                label=f"{name.upper()}, robot")  # fmt: skip
    ax.axhline(5, color="0.5", ls=":", lw=1)
    ax.set(xlabel=r"$\omega_{design} / \omega_1$", ylabel="residual / unshaped residual (%)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig
