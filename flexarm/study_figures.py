"""Figures and tables of notebooks 02-09 (assembly, eigenproblem, Table II, Figure 9 static,
convergence, independent codes, errata), in the house style of :mod:`flexarm.plotting`."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from . import plotting, rounding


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
    :func:`flexarm.verification.convergence.convergence_table`: resolved points with the
    fitted ``h^-order`` line over ``fit_range``, and the unresolved range below
    :data:`~flexarm.verification.convergence.RESOLVED_ERROR` as a grey band (no round-off
    value is plotted: it differs from one machine's BLAS to another's)."""
    from .verification.convergence import RESOLVED_ERROR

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
    """Each reading's three values (log scale, one marker per mesh of ``nodes``, rigid modes
    left out) against the band of the printed Table II values ``paper`` (shaded)."""
    fig, ax = plt.subplots(figsize=figsize)
    names = list(dict.fromkeys(table.reading))
    for i, n in enumerate(nodes):
        marker = "oxsd"[i % 4]
        sub = table[table.nodes == n].set_index("reading").loc[names]
        for k in (1, 2, 3):
            v = sub[f"omega{k}"].to_numpy()
            ax.scatter(
                np.where(v > 0, v, np.nan),
                np.arange(len(names)),
                marker=marker,
                s=22,
                color=f"C{k - 1}",
                label=f"mode {k}, {n} nodes",
            )
    band = (paper.min().min(), paper.max().max())
    ax.axvspan(*band, color="0.8", zorder=0, label="Table II values")
    ax.set_xscale("log")
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("printed value under the reading (rad/s)")
    ax.legend(fontsize=7, ncol=3, loc="lower center", bbox_to_anchor=(0.4, 1.0))
    fig.tight_layout()
    return fig
