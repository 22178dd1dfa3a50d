"""Notebook 08c: the whole spectrum of the Table I robot, in and out of its plane.

The two problems decouple (:mod:`flexarm.out_of_plane`), so an out-of-plane branch of the
spectrum crosses the in-plane ones as theta2 changes instead of veering away from them:
:func:`plane_sweep` follows the lowest modes of each plane against theta2,
:func:`plane_crossings` finds where the branches cross, :func:`spectrum_figure` draws them and
:func:`out_of_plane_modes_figure` the first out-of-plane modes in 3-D (mplot3d).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import flexarm as fa
from flexarm.mesh import mesh_model
from flexarm.out_of_plane import out_of_plane_mesh


def plane_sweep(theta1: float, theta2_values, nodes: int, n_per_plane: int = 4) -> pd.DataFrame:
    """The ``n_per_plane`` lowest frequencies (rad/s) of each plane of the Table I robot at
    every theta2 (deg): columns "in k" and "out k", index theta2_deg."""
    rows = []
    for theta2 in theta2_values:
        robot = fa.paper_manipulator(joint_angles_deg=(theta1, float(theta2)))
        both = fa.modal(robot, nodes=nodes, plane="both", n_modes=2 * n_per_plane)
        row = {f"in {k + 1}": w for k, w in enumerate(both.in_plane.omega[:n_per_plane])}
        row |= {f"out {k + 1}": w for k, w in enumerate(both.out_of_plane.omega[:n_per_plane])}
        rows.append(row)
    return pd.DataFrame(rows, index=pd.Index(np.asarray(theta2_values, float), name="theta2_deg"))


def plane_crossings(sweep: pd.DataFrame) -> pd.DataFrame:
    """Every crossing of an in-plane branch with an out-of-plane one between two angles of
    ``sweep``: the two modes, theta2 (deg) and omega (rad/s) by linear interpolation."""
    theta = sweep.index.to_numpy()
    rows = []
    for a in (c for c in sweep if c.startswith("in")):
        for b in (c for c in sweep if c.startswith("out")):
            gap = sweep[a].to_numpy() - sweep[b].to_numpy()
            for k in np.flatnonzero(np.sign(gap[:-1]) * np.sign(gap[1:]) < 0):
                t = gap[k] / (gap[k] - gap[k + 1])
                w = sweep[a].iloc[k] + t * (sweep[a].iloc[k + 1] - sweep[a].iloc[k])
                rows.append((a, b, theta[k] + t * (theta[k + 1] - theta[k]), w))
    columns = ["in-plane", "out-of-plane", "theta2_deg", "omega_rad_s"]
    return pd.DataFrame(rows, columns=columns).sort_values(["out-of-plane", "theta2_deg"])


def spectrum_figure(sweep: pd.DataFrame, crossings: pd.DataFrame, theta2: float):
    """The branches of both planes against theta2 (log omega), their crossings marked."""
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    for column in sweep:
        inplane = column.startswith("in ")
        ax.semilogy(sweep.index, sweep[column], "-" if inplane else "--",
                    color="C0" if inplane else "C1", lw=1.4,
                    label=("in-plane" if inplane else "out-of-plane")
                    if column.endswith(" 1") else None)  # fmt: skip
    ax.plot(crossings.theta2_deg, crossings.omega_rad_s, "ko", ms=4, label="crossing")
    ax.axvline(theta2, color="0.6", lw=0.8, label=f"Table I ($\\theta_2$ = {theta2:g}°)")
    ax.set_xlabel(r"$\theta_2$ (deg)")
    ax.set_ylabel(r"$\omega$ (rad/s)")
    ax.legend(loc="upper center", ncol=4, fontsize=8)
    return fig


def out_of_plane_modes_figure(result, n_modes: int = 3, scale: float = 0.25):
    """The first ``n_modes`` out-of-plane modes of ``result`` (an OutOfPlaneResult on a
    Manipulator's mesh) in 3-D: the arms' axes deflected along Z (largest w = ``scale`` m) and
    short bars across them turned by the twist, the undeformed robot in grey."""
    mesh = result.mesh
    xy = mesh.coords
    fig = plt.figure(figsize=(3.2 * n_modes, 3.4))
    for k in range(n_modes):
        ax = fig.add_subplot(1, n_modes, k + 1, projection="3d")
        theta_x, theta_y, w = result.nodal(k).T
        amp = scale / np.abs(w).max()
        for i, j in mesh.connectivity:
            ax.plot(*xy[[i, j]].T, [0, 0], color="0.7", lw=0.8)
            ax.plot(*xy[[i, j]].T, amp * w[[i, j]], color="C1", lw=1.6)
        direction = np.diff(xy[mesh.connectivity], axis=1)[:, 0]
        direction /= np.linalg.norm(direction, axis=1)[:, None]
        for e, (i, _) in enumerate(mesh.connectivity[::2]):
            d = direction[2 * e]
            twist = d[0] * theta_x[i] + d[1] * theta_y[i]  # the rotation about the arm
            half = 0.06 * np.array([-d[1], d[0]])
            ends = np.array([xy[i] - half, xy[i] + half])
            lift = amp * (w[i] + np.array([-1, 1]) * twist * 0.06)
            ax.plot(ends[:, 0], ends[:, 1], lift, color="C3", lw=1.0)
        ax.set_title(f"out-of-plane {k + 1}: {result.omega[k]:.1f} rad/s\n"
                     f"torsion share {result.torsion_share[k]:.2f}", fontsize=9)  # fmt: skip
        ax.set_xlabel("X (m)", fontsize=8)
        ax.set_ylabel("Y (m)", fontsize=8)
        ax.set_zlabel("Z", fontsize=8)
        ax.set_zlim(-scale, scale)
        ax.tick_params(labelsize=7)
        ax.view_init(elev=22, azim=-60)
    fig.tight_layout()
    return fig


def agreement_table(robot: fa.Manipulator, nodes: int, n_modes: int = 6) -> pd.DataFrame:
    """The out-of-plane modes of ``robot``: the grillage FEM on ``nodes`` nodes and on twice
    as many elements (the FEM's error estimate is their change), the exact solution and
    OpenSees' 3-D elasticBeamColumn on the same mesh (rad/s)."""
    from flexarm.study.verification.opensees_out_of_plane import modal_opensees_out_of_plane

    fem = fa.modal(robot, nodes=nodes, plane="out", n_modes=n_modes)
    finer = fa.modal(robot, nodes=2 * nodes - 1, plane="out", n_modes=n_modes)
    exact = fa.modal(robot, nodes=nodes, method="exact", plane="out", n_modes=n_modes)
    w2, _ = modal_opensees_out_of_plane(out_of_plane_mesh(mesh_model(robot, nodes=nodes)), n_modes)
    return pd.DataFrame(
        {
            "mode": np.arange(1, n_modes + 1),
            "torsion_share": getattr(exact, "torsion_share"),  # noqa: B009 (OutOfPlaneResult)
            "exact": exact.omega,
            f"FEM {nodes} nodes": fem.omega,
            "FEM / exact - 1": fem.omega / exact.omega - 1,
            "FEM change (estimate)": np.abs(fem.omega / finer.omega - 1),
            "OpenSees / FEM - 1": np.sqrt(w2) / fem.omega - 1,
        }
    ).set_index("mode")


__all__ = [
    "agreement_table",
    "out_of_plane_modes_figure",
    "plane_crossings",
    "plane_sweep",
    "spectrum_figure",
]
