"""Figures and tables of notebook 12 (payload, hub and joint stiffness), in the house style of
:mod:`flexarm.plotting`. Each function draws from results already computed by
:mod:`flexarm.motion.payload` and returns the figure."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd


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
        ax.axhline(limits[J]["pinned"][0], color="C2", ls=ls, lw=0.8)
    J0 = next(iter(sweeps))
    s0, lim0 = sweeps[J0], limits[J0]
    label = rf"$\sqrt{{k / J_{{base}}}}$, $J$ = {J0:g}"
    ax.loglog(ks, s0.rigid_oscillator_rad_s, ":", color="0.4", label=label)
    ax.hlines(lim0["clamped"], ks[0], ks[-1], color="k", ls=":", lw=1)
    ax.text(ks[0], lim0["clamped"][0] * 1.05, "clamped", fontsize=8)
    ax.text(ks[0], lim0["pinned"][0] * 1.05, "pinned (first elastic)", fontsize=8, color="C2")
    ax.set(
        ylim=(0.5, 400),
        xlabel="servo stiffness k (N m/rad)",
        ylabel=r"$\omega$ (rad/s)",
        title=f"Spring base between pinned and clamped, {nodes} nodes",
    )
    ax.legend(fontsize=7, loc="lower right")
    return fig


def shaper_payload_figure(designs: dict, angle_deg: float, move_time: float):
    """The simulated relative residual V (%) of each shaper design ``{label: (robustness table,
    shaper)}`` against the payload, with the one-mode closed form dotted and the 5 % level."""
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for label, (t, s) in designs.items():
        ax.plot(t.tip_mass_kg, 100 * t[f"{s}_relative"], label=label)
        ax.plot(t.tip_mass_kg, 100 * t[f"{s}_closed_form"], "k:", lw=1)
    ax.axhline(5, color="0.5", lw=0.8)
    ax.set(
        xlabel="payload mass at the tip (kg)",
        ylabel="residual V (% of unshaped)",
        title=f"Shapers against payload ({angle_deg:g} deg in {move_time:g} s; "
        "dotted: one mode, closed form)",
    )
    ax.legend(fontsize=8)
    return fig


def residual_mm_figure(long: pd.DataFrame, angle_deg: float, move_time: float):
    """The absolute residual (mm, log scale) of a move against the payload, one line per column
    of a ``move_residual_table`` (metres) after ``tip_mass_kg``."""
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for col in long.columns[1:]:
        ax.plot(long.tip_mass_kg, 1e3 * long[col], "o-", ms=3, label=col)
    ax.set(
        yscale="log",
        xlabel="payload mass at the tip (kg)",
        ylabel="residual (mm)",
        title=f"Residual after {angle_deg:g} deg in {move_time:g} s (notebook 10b's move)",
    )
    ax.legend(fontsize=8, ncol=2)
    return fig
