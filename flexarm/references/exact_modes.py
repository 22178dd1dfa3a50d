"""Exact mode shapes of a planar frame, sampled at the nodes of a mesh.

At an exact natural frequency (:mod:`flexarm.references.wittrick_williams`) the null vector of
the frame's dynamic stiffness ``K(omega)`` gives the motion of its nodes, and the closed-form
bar solution and the beam's transfer matrix the motion inside each member.
"""

from __future__ import annotations

import numpy as np

from .._numerics import expm_taylor, normalize_signs
from ..elements import rotation
from ..mesh import Mesh
from .dynamic_stiffness import (
    bending_dynamic_stiffness,
    state_matrix,
    timoshenko_bending_dynamic_stiffness,
)
from .errors import ReferenceSolverError
from .frame_stiffness import ExactFrame, short_pieces

#: Frequencies within this relative distance of each other are one multiple root: their modes
#: are a basis of one null space.
MULTIPLE_ROOT_RTOL = 1e-9


def mode_shapes(mesh: Mesh, omega, element: str = "euler-bernoulli", frame_at=None) -> np.ndarray:
    """Exact mode shapes at the nodes of ``mesh`` for the exact frequencies ``omega`` (rad/s).

    Returns an (n_dof, n_modes) array in global DOF order (theta is the section rotation psi for
    Timoshenko), zeros at the supports, largest entry of each mode positive. On
    :func:`~flexarm.references.frame_stiffness.short_pieces` valid at each omega, the nodal shape
    is the null vector (or null-space basis) of K(omega), and each piece's interior follows from
    its end motion (:func:`~flexarm.references.dynamic_stiffness.state_matrix`). Modes are
    normalized to ``-q^T dK/d omega^2 q = 1``, the exact counterpart of ``q^T M q = 1``.
    ``frame_at`` (omega -> frame without poles up to omega) replaces the short pieces (the
    prestressed frame gives its own).

    >>> from flexarm.references.wittrick_williams import exact_frequencies
    >>> robot = paper_manipulator()
    >>> mesh = fa.mesh_model(robot, elements_per_arm=4)
    >>> q = mode_shapes(mesh, exact_frequencies(robot, 2))
    >>> q.shape, bool(np.abs(q[:3]).max() == 0.0)  # clamped base node
    ((27, 2), True)"""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    frame_at = short_pieces(mesh, element) if frame_at is None else frame_at
    modes = np.zeros((mesh.n_dof, len(omega)))
    k = 0
    while k < len(omega):
        group = np.flatnonzero(
            np.abs(omega - omega[k]) <= MULTIPLE_ROOT_RTOL * max(omega[k], 1e-300)
        )
        group = group[group >= k]
        w = float(omega[k])
        frame = frame_at(w)
        z = _null_vectors(frame, w, len(group))
        modes[:, group] = _mesh_displacements(mesh, frame, w, frame.scaling(w)[:, None] * z)
        k = group[-1] + 1
    return normalize_signs(modes)


def _null_vectors(frame: ExactFrame, omega: float, r: int) -> np.ndarray:
    """r mass-orthonormal vectors (scaled DOF) spanning the (near) null space of K(omega)."""
    ks = frame.stiffness(omega)
    ev, vec = np.linalg.eigh(ks)
    order = np.argsort(np.abs(ev))  # the null space: rigid-body modes at omega = 0
    z = vec[:, order[:r]]
    mass = _scaled_mass(frame, omega)
    g = z.T @ mass @ z  # mass-orthonormalize the r vectors
    val, rot = np.linalg.eigh(0.5 * (g + g.T))
    if not (np.isfinite(val).all() and val.min(initial=1.0) > 0.0):
        raise ReferenceSolverError(
            f"the exact mode at omega = {omega:.6g} rad/s has no positive kinetic energy "
            "(round-off in -dK/d omega^2: the frame is too ill-conditioned for exact mode "
            "shapes); use method 'cholesky'"
        )
    return z @ rot / np.sqrt(val)


def _scaled_mass(frame: ExactFrame, omega: float) -> np.ndarray:
    """``-dK/d omega^2`` of the scaled K (S of :meth:`ExactFrame.scaling` at omega, held
    fixed) by central differences (one-sided at omega = 0)."""
    s = frame.scaling(omega)
    if omega > 0.0:
        d = 1e-4 * omega**2
        hi = frame.stiffness(np.sqrt(omega**2 + d), s)
        lo = frame.stiffness(np.sqrt(omega**2 - d), s)
        return -(hi - lo) / (2.0 * d)
    d = (1e-4 * frame.start_omega()) ** 2
    return -(frame.stiffness(np.sqrt(d), s) - frame.stiffness(0.0, s)) / d


def _mesh_displacements(mesh: Mesh, frame: ExactFrame, omega: float, q: np.ndarray):
    """Global (u, v, theta) at every mesh node of the pieces' motions ``q`` (free DOF, one
    column per mode), as an (n_dof, n_modes) array."""
    n_members = len(np.unique(mesh.member))
    n_pieces = frame.n_members // n_members
    padded = np.vstack([q, np.zeros((1, q.shape[1]))])
    ends = padded[np.where(frame.dofs < 0, frame.n_free, frame.dofs)]  # (pieces, 6, modes)
    t = rotation(np.asarray(frame.beta))  # T(beta) of Eq. 9 for each piece
    local = t @ ends  # (pieces, 6, modes)
    out = np.zeros((mesh.n_nodes, 3, q.shape[1]))
    for m, member in enumerate(np.unique(mesh.member)):
        idx = np.flatnonzero(mesh.member == member)
        chain = np.concatenate([mesh.connectivity[idx, 0], mesh.connectivity[idx[-1:], 1]])
        frac = np.concatenate([[0.0], np.cumsum(mesh.length[idx])]) / mesh.length[idx].sum()
        piece = np.minimum((frac * n_pieces).astype(int), n_pieces - 1)
        xi = frac * n_pieces - piece
        p = m * n_pieces + piece
        field = getattr(frame, "piece_field", None)  # a prestressed frame's own solution
        if field is None:
            u, v, psi = _piece_field(frame, omega, p, xi, local[p])
        else:
            u, v, psi = field(omega, p, xi, local[p])
        c, s = np.cos(frame.beta[p])[:, None], np.sin(frame.beta[p])[:, None]
        out[chain, 0] = c * u - s * v
        out[chain, 1] = s * u + c * v
        out[chain, 2] = psi
        # the member's end nodes are frame nodes: their motion is the null vector itself,
        # not its transfer along the piece (whose round-off a heavy payload would magnify)
        out[chain[0]] = ends[m * n_pieces, :3]
        out[chain[-1]] = ends[(m + 1) * n_pieces - 1, 3:]
    if np.setdiff1d(np.arange(mesh.n_nodes), mesh.connectivity.ravel()).size:
        raise ValueError("mode shapes of nodes that no member touches are not supported")
    return out.reshape(mesh.n_dof, -1) * ~mesh.fixed[:, None]


def _piece_field(frame: ExactFrame, omega: float, p, xi, d):
    """Local axial u, transverse v and rotation psi at fraction xi of pieces p, from their
    local end displacements d (n, 6, modes)."""
    E, rho, A, I = frame.E[p], frame.rho[p], frame.area[p], frame.inertia[p]
    L = frame.length[p]
    mu = (omega * L * np.sqrt(rho / E))[:, None]
    x = xi[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        base = np.sinc(mu / np.pi)
        u = (
            d[:, 0] * (1 - x) * np.sinc(mu * (1 - x) / np.pi)
            + d[:, 3] * x * np.sinc(mu * x / np.pi)
        ) / base
    timoshenko = frame.shear is not None
    if frame.shear is not None:
        shear = frame.shear[p]
        local = timoshenko_bending_dynamic_stiffness(E, shear, rho, A, I, L, omega)
    else:
        shear = np.full(len(p), np.inf)
        local = bending_dynamic_stiffness(E, rho, A, I, L, omega)
    db = d[:, [1, 2, 4, 5]]  # (n, 4, modes)
    f = local @ db  # (Q1 M1 Q2 M2) = (-Q(0), -M(0), Q(L), M(L))
    ei = E * I
    y0 = np.stack(
        [
            db[:, 0] / L[:, None],
            db[:, 1],
            -f[:, 0] * (L**2 / ei)[:, None],
            -f[:, 1] * (L / ei)[:, None],
        ],
        axis=1,
    )  # scaled state (v / L, psi, Q L^2 / EI, M L / EI) at x = 0
    a = state_matrix(ei, shear, rho, A, I, L, omega, rotary=timoshenko)
    y = expm_taylor(a * xi[:, None, None]) @ y0
    return u, L[:, None] * y[:, 0], y[:, 1]


__all__ = [
    "MULTIPLE_ROOT_RTOL",
    "mode_shapes",
]
