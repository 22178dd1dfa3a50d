"""Counting what a mode shape looks like: where it crosses the undeformed robot.

A mode's bending is the displacement across each element (the local v of Eq. 9), sampled
inside every element with the element's shape functions. A sign change of it along the chain
is a point where the deflected line crosses the undeformed one (a "node" of the mode shape).
"""

from __future__ import annotations

import numpy as np

from flexarm.mesh import Mesh
from flexarm.shapes import element_displacements


def transverse_along(mesh: Mesh, q: np.ndarray, points: int = 41) -> tuple[np.ndarray, np.ndarray]:
    """Arc length s (m) from the base and the displacement across the element (local v, Eq. 9)
    at ``points`` stations inside every element, in chain order."""
    d = element_displacements(mesh, q, points)  # global (dx, dy)
    c, s = np.cos(mesh.beta)[:, None], np.sin(mesh.beta)[:, None]
    v = -s * d[..., 0] + c * d[..., 1]
    start = np.r_[0.0, np.cumsum(mesh.length)[:-1]][:, None]
    arc = start + mesh.length[:, None] * np.linspace(0.0, 1.0, points)
    return arc.ravel(), v.ravel()


def crossings(mesh: Mesh, q: np.ndarray, points: int = 41, rtol: float = 1e-6) -> np.ndarray:
    """Arc lengths (m) where mode ``q`` crosses the undeformed robot (sign changes of the local
    transverse displacement; values below ``rtol`` of its largest are not counted as a sign,
    so the clamped base, where v = 0, is no crossing)."""
    s, v = transverse_along(mesh, q, points)
    keep = np.abs(v) > rtol * np.abs(v).max()
    s, v = s[keep], v[keep]
    change = np.flatnonzero(np.sign(v[1:]) != np.sign(v[:-1]))
    return 0.5 * (s[change] + s[change + 1])


__all__ = ["crossings", "transverse_along"]
