"""Checks of the assembled global matrices (paper Section II, Eq. 4-6): Eq. 4's Boolean product
against the sparse scatter-add, rigid-body mass and energy, and the supports' null spaces."""

from __future__ import annotations

import numpy as np
import pandas as pd

from flexarm.assembly import (
    apply_boundary_conditions,
    assemble,
    assemble_boolean,
    global_matrices,
    rigid_translation,
)
from flexarm.mesh import Mesh, mesh_model
from flexarm.model import paper_manipulator


def relative_difference(a, b) -> float:
    """``max |a - b| / max |b|`` of two (sparse or dense) matrices."""
    return float(abs(a - b).max() / abs(b).max())


def boolean_vs_scatter(mesh: Mesh, ke: np.ndarray, me: np.ndarray) -> pd.Series:
    """Relative difference of ``B^T K_des B`` (Eq. 4), and of ``M_G``, against the scatter-add."""
    return pd.Series(
        {
            "K: Boolean vs scatter": relative_difference(
                assemble_boolean(mesh, ke), assemble(mesh, ke)
            ),
            "M: Boolean vs scatter": relative_difference(
                assemble_boolean(mesh, me), assemble(mesh, me)
            ),
        }
    )


def rigid_body_checks(mesh: Mesh, K, M, total_mass: float) -> pd.Series:
    """``r^T M r`` of the unit translations (must equal ``sum rho S L``) and
    ``max |K r| / max |K|`` over both translations and the small rotation about the origin
    (must vanish)."""
    x, y = mesh.coords.T
    spin = np.column_stack([-y, x, np.ones_like(x)]).ravel()
    r_x, r_y = rigid_translation(mesh, (1, 0)), rigid_translation(mesh, (0, 1))
    energy = max(abs(K @ v).max() for v in (r_x, r_y, spin)) / abs(K).max()
    return pd.Series(
        {
            "r_x^T M r_x (kg)": r_x @ M @ r_x,
            "r_y^T M r_y (kg)": r_y @ M @ r_y,
            "sum rho S L (kg)": total_mass,
            "max |K r| / max |K|": energy,
        }
    )


def support_table(
    theta1: float, theta2: float, nodes: int, supports=("clamped", "pinned", "free")
):
    """Free DOF, zero eigenvalues of the reduced ``K`` (rigid motions the support leaves, Eq. 6)
    and the smallest eigenvalue of the reduced ``M``, one row per base support."""
    rows = {}
    for support in supports:
        robot = paper_manipulator(joint_angles_deg=(theta1, theta2), base=support)
        m = mesh_model(robot, nodes=nodes)
        K_G, M_G = global_matrices(m)
        K, M = apply_boundary_conditions(K_G, M_G, m)
        eig = np.linalg.eigvalsh(K.toarray())
        rows[support] = {
            "free DOF": K.shape[0],
            "zero eigenvalues of K": int(np.sum(eig < 1e-10 * eig.max())),
            "min eigenvalue of M": np.linalg.eigvalsh(M.toarray()).min(),
        }
    return pd.DataFrame(rows).T


__all__ = [
    "boolean_vs_scatter",
    "relative_difference",
    "rigid_body_checks",
    "support_table",
]
