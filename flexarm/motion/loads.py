"""The loads of the robot turning with its base joint (Section VI): each is the mass matrix
times a rigid field (:func:`load_fields`) with a time function of the move
(:func:`load_coefficients`). Used by the linear and the coupled models alike.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..assembly import rigid_translation
from ..mesh import Mesh
from ..spec import STANDARD_GRAVITY
from .commands import Command

__all__ = ["load_coefficients", "load_fields"]


def load_fields(mesh: Mesh) -> np.ndarray:
    """Rigid fields behind the loads, full DOF vectors as columns (n_dof, 4):

    unit translation along body x and y (weight), a unit rotation about the hub ``(-y, x, 1)``
    (tangential inertia) and the position field ``(x, y, 0)`` (centripetal inertia).
    """
    xy = mesh.coords
    rotation = np.column_stack([-xy[:, 1], xy[:, 0], np.ones(len(xy))]).ravel()
    position = np.column_stack([xy, np.zeros(len(xy))]).ravel()
    return np.column_stack(
        [
            rigid_translation(mesh, (1.0, 0.0)),
            rigid_translation(mesh, (0.0, 1.0)),
            rotation,
            position,
        ]
    )


def load_coefficients(
    command: Command, t: ArrayLike, gravity: float = STANDARD_GRAVITY
) -> np.ndarray:
    """Time functions multiplying ``M @ load_fields``: (n_t, 4) =
    ``(-g sin theta, -g cos theta, -alpha, Omega^2)`` (weight in the body frame, tangential and
    centripetal inertia of the rigid motion)."""
    theta, rate, accel = command.theta(t), command.rate(t), command.accel(t)
    g = gravity
    return np.column_stack([-g * np.sin(theta), -g * np.cos(theta), -accel, rate**2])
