"""Fast modal sweeps over joint configurations: :func:`sweep`.

Figure 9 of the paper sweeps theta1, a designer sweeps theta2, materials or payloads: the same
free-vibration problem (Eq. 14) solved for thousands of joint configurations. :func:`sweep`
solves all of them at once, exactly (not by interpolation or model reduction):

* each node's DOF are taken in the local axes of its arm (an orthogonal change of basis, node
  by node, that keeps the eigenvalues). There every element matrix is its local Ke, Me (Eq. 2-3),
  the same for all configurations, except the first element of each outer arm, turned by the
  relative joint angle (Eq. 9). theta1 turns the whole robot and changes no frequency: it is
  not used at all, and configurations with the same theta2.. are solved once.
* a chain of arms numbered from the base to the tip is block tridiagonal (3x3 node blocks), so
  ``(K + alpha M)^-1`` is applied by a block LDL^T factorization vectorized over configurations.
* the lowest modes come from subspace iteration in the paper's inverse formulation: the largest
  eigenvalues ``lambda = 1 / (omega^2 + alpha)`` of ``(K + alpha M)^-1 M`` (Eq. 17-22, with the
  shift of Eq. 24 when the base leaves rigid-body motion free), with a Rayleigh-Ritz step on
  ``Y^T K Y`` and ``Y^T M Y`` (Bathe's subspace iteration), ``Y^T K Y`` summed as element strain
  energies in local axes so that the large axial stiffness does not swamp the bending modes in
  round-off. Each configuration stops when its eigenvalues no longer change; any that has not
  converged (or a problem too small for the iteration) is solved by :func:`flexarm.modal`.

The result equals ``flexarm.modal(robot.with_angles(a), ...).omega`` configuration by
configuration to round-off (``tests/test_sweep.py``), except that rigid-body modes are reported
as exactly 0.
"""

from __future__ import annotations

import numpy as np

from . import _validate as check
from .analysis import modal
from .assembly import local_element_matrices
from .elements import ELEMENTS
from .mesh import mesh_model, rigid_body_count
from .model import Manipulator

#: Configurations times nodes solved together (bounds the memory: ~1.5 kB per node and
#: configuration).
CHUNK_NODES = 40_000
#: Subspace iteration stops when no wanted eigenvalue changes by more than this (relative)...
RTOL = 1e-12
#: ... or by more than this many ulps of the largest one (the round-off floor).
FLOOR_ULPS = 64
MAX_ITERATIONS = 200


def sweep(
    manipulator: Manipulator,
    joint_angles_deg,
    nodes: int | None = None,
    elements_per_arm: int | None = None,
    n_modes: int = 3,
    element: str = "euler-bernoulli",
) -> np.ndarray:
    """Lowest angular frequencies (rad/s) of ``manipulator`` at many joint configurations.

    Parameters
    ----------
    manipulator : Manipulator
        Arms, base and payload; its own joint angles are not used.
    joint_angles_deg : array_like, shape (n_configs, n_arms)
        Relative joint angles theta_i (deg) of each configuration, one row per configuration.
    nodes, elements_per_arm : int, optional
        Mesh size, as in :func:`flexarm.modal` (default 10 elements per arm).
    n_modes : int
        Number of lowest modes.
    element : {"euler-bernoulli", "timoshenko"}

    Returns
    -------
    omega : ndarray, shape (n_configs, n_modes)
        Ascending frequencies in rad/s, equal to :func:`flexarm.modal`'s per configuration;
        rigid-body modes (1 for a pinned base, 3 for a free one) are exactly 0.

    >>> theta2 = np.linspace(-180.0, 180.0, 5)
    >>> angles = np.column_stack([np.full(5, 45.0), theta2])
    >>> sweep(paper_manipulator(), angles).shape
    (5, 3)
    >>> sweep(paper_manipulator(), [[45.0, -15.0]]).round(1).tolist()
    [[39.3, 236.5, 683.6]]
    """
    if not isinstance(manipulator, Manipulator):
        raise TypeError(
            f"manipulator must be a flexarm Manipulator, got {type(manipulator).__name__}"
        )
    angles = joint_angles(joint_angles_deg, manipulator.n_arms)
    check.choice("element", element, ELEMENTS)
    n = manipulator.elements_per_arm(elements_per_arm, nodes)
    chain = Chain(manipulator, n, element)
    n_modes = check.n_modes(n_modes, chain.n_free)
    # theta1 turns the whole robot: only the relative angles theta2.. change the frequencies
    relative, inverse = np.unique(angles[:, 1:], axis=0, return_inverse=True)
    unique = np.column_stack([np.zeros(len(relative)), relative])
    w2 = np.empty((len(unique), n_modes))
    n_chunks = -(-len(unique) * chain.n_nodes // CHUNK_NODES)
    for idx in np.array_split(np.arange(len(unique)), max(n_chunks, 1)):
        if len(idx):
            w2[idx] = chain.omega_squared(unique[idx], n_modes)
    return np.sqrt(w2)[inverse.ravel()].reshape(len(angles), n_modes)


def joint_angles(joint_angles_deg, n_arms: int) -> np.ndarray:
    """Validate the configurations: a finite float array of shape (n_configs, n_arms)."""
    try:
        angles = np.array(joint_angles_deg, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"joint_angles_deg must be an array of numbers of shape (n_configs, {n_arms}), "
            f"got {joint_angles_deg!r}"
        ) from None
    if angles.ndim != 2 or angles.shape[1] != n_arms:
        raise ValueError(
            f"joint_angles_deg must have shape (n_configs, {n_arms}) (one angle per arm in "
            f"each row), got shape {angles.shape}"
        )
    if not np.isfinite(angles).all():
        bad = angles[~np.isfinite(angles)][0]
        raise ValueError(f"joint_angles_deg must be finite numbers (deg), got {bad!r}")
    return angles


class Chain:
    """A chain manipulator in relative (cantilever) coordinates, for all configurations.

    Node DOF are taken in the local axes of their arm (the joint node in those of the arm on the
    base side). Element e, from node e to e + 1, has the coordinates
    ``d_e = q_{e+1} - A q_e`` (its far node's motion relative to the rigid motion of its near
    node, ``A q = (u, v + L theta, theta)``), in which its strain energy is
    ``d_e^T Ke[3:, 3:] d_e / 2`` exactly (Ke annihilates rigid motion). So ``K = L^T L`` with
    ``L = C B^-1`` (Eq. 18), C the Cholesky factors of the element blocks ``Ke[3:, 3:]`` (the
    same for every configuration) and B the map ``q = B d``: prefix sums along the chain, with
    the joint angles in the rotations at the joints. The eigenvalues of
    ``H = L^-T M L^-1`` (Eq. 20) are ``lambda = 1 / omega^2`` (Eq. 22) and H is applied in
    O(n) without any ill-conditioned solve. A pinned or free base adds 1 or 3 rigid
    coordinates r of the base node; they carry no stiffness, so the elastic modes solve the
    problem with M condensed on them exactly, ``M_dd - M_dr M_rr^-1 M_rd``, and the rigid
    modes are omega = 0 exactly.
    """

    def __init__(self, manipulator: Manipulator, elements_per_arm: int, element: str):
        mesh = mesh_model(manipulator, elements_per_arm)
        n_el = mesh.n_elements
        chain = np.column_stack([np.arange(n_el), np.arange(1, n_el + 1)])
        if not np.array_equal(mesh.connectivity, chain):  # pragma: no cover - by construction
            raise ValueError("sweep needs a chain mesh numbered from the base to the tip")
        self.manipulator = manipulator
        self.n = elements_per_arm
        self.element = element
        self.n_arms = manipulator.n_arms
        self.n_nodes = mesh.n_nodes
        # the base node's free DOF (none, theta, or u v theta) are the rigid coordinates
        self.n_rigid = rigid_body_count(mesh)
        self.n_free = len(mesh.free_dofs)
        k, m = local_element_matrices(mesh, element)
        first = elements_per_arm * np.arange(self.n_arms)
        # one matrix per arm: its elements are equal (their lengths differ by round-off only)
        self.k_arm, self.m_arm = k[first], m[first]
        self.joint_elements = first[1:]
        self.x = np.array([a.length for a in manipulator.arms]) / elements_per_arm
        self.x = self.x[:, None] * np.arange(1, elements_per_arm + 1)  # far nodes, from start
        C = np.linalg.cholesky(self.k_arm[:, 3:, 3:])  # lower: Ke[3:, 3:] = C C^T
        self.Cinv = np.linalg.inv(C)[np.repeat(np.arange(self.n_arms), elements_per_arm)]
        self.MD, self.MU = self._constant_mass(m[mesh.member * elements_per_arm])
        mass, inertia = mesh.point_masses.T
        self.MD[:, 0, 0] += mass
        self.MD[:, 1, 1] += mass
        self.MD[:, 2, 2] += inertia

    def _constant_mass(self, local: np.ndarray):
        """Assembled mass node blocks (Eq. 4) of the elements no joint angle turns."""
        n_el = len(local)
        D = np.zeros((self.n_nodes, 3, 3))
        U = np.zeros((n_el, 3, 3))
        inner = np.setdiff1d(np.arange(n_el), self.joint_elements)
        D[inner] += local[inner, :3, :3]
        D[inner + 1] += local[inner, 3:, 3:]
        U[inner] = local[inner, :3, 3:]
        return D, U

    def mass_blocks(self, cs: np.ndarray):
        """M in node blocks for configurations with joint (cos, sin) ``cs`` (n_cfg, n_arms-1, 2).

        Diagonal blocks (n_cfg, n_nodes, 3, 3) and blocks coupling node i to i + 1
        (n_cfg, n_elements, 3, 3); the first element of each outer arm is turned by its
        relative joint angle (Eq. 9 with ``T = diag(R(theta), I)``).
        """
        n_cfg = len(cs)
        D = np.repeat(self.MD[None], n_cfg, axis=0)
        U = np.repeat(self.MU[None], n_cfg, axis=0)
        for a, e in enumerate(self.joint_elements, start=1):
            t = joint_rotation(cs[:, a - 1, 0], cs[:, a - 1, 1])
            turned = np.swapaxes(t, -1, -2) @ self.m_arm[a] @ t
            D[:, e] += turned[:, :3, :3]
            D[:, e + 1] += turned[:, 3:, 3:]
            U[:, e] = turned[:, :3, 3:]
        return D, U

    def positions(self, d: np.ndarray, r: np.ndarray, cs: np.ndarray) -> np.ndarray:
        """``q = B d + R r``: node DOF (n_cfg, n_nodes, 3, p) from element coordinates d
        (n_cfg, n_el, 3, p) and the base node's motion r (n_cfg, 3, p)."""
        n = self.n
        q = np.empty((d.shape[0], self.n_nodes, 3, d.shape[-1]))
        q[:, 0] = r
        start = r
        for a in range(self.n_arms):
            if a:
                start = _turn(start, cs[:, a - 1, 0], cs[:, a - 1, 1])
            U, V, T = start[:, None, 0], start[:, None, 1], start[:, None, 2]
            D = d[:, a * n : (a + 1) * n]
            x = self.x[a][None, :, None]
            Su = np.cumsum(D[:, :, 0], axis=1)
            Sv = np.cumsum(D[:, :, 1], axis=1)
            St = np.cumsum(D[:, :, 2], axis=1)
            Sxt = np.cumsum(x * D[:, :, 2], axis=1)
            arm = q[:, a * n + 1 : (a + 1) * n + 1]
            arm[:, :, 0] = U + Su
            arm[:, :, 1] = V + x * T + Sv + (x * St - Sxt)
            arm[:, :, 2] = T + St
            start = arm[:, -1]
        return q

    def adjoint(self, f: np.ndarray, cs: np.ndarray):
        """``B^T f`` (n_cfg, n_el, 3, p) and ``R^T f`` (n_cfg, 3, p): the transpose of
        :meth:`positions`, by suffix sums from the tip to the base."""
        n = self.n
        g = np.empty((f.shape[0], self.n_arms * n, 3, f.shape[-1]))
        carry = np.zeros_like(f[:, 0])
        for a in range(self.n_arms - 1, -1, -1):
            F = f[:, a * n + 1 : (a + 1) * n + 1].copy()
            F[:, -1] += carry
            x = self.x[a][None, :, None]
            Ru = _suffix_sum(F[:, :, 0])
            Rv = _suffix_sum(F[:, :, 1])
            Rt = _suffix_sum(F[:, :, 2])
            Rxv = _suffix_sum(x * F[:, :, 1])
            arm = g[:, a * n : (a + 1) * n]
            arm[:, :, 0] = Ru
            arm[:, :, 1] = Rv
            arm[:, :, 2] = Rt + (Rxv - x * Rv)
            carry = np.stack([Ru[:, 0], Rv[:, 0], Rt[:, 0] + Rxv[:, 0]], axis=1)
            if a:
                carry = _turn(carry, cs[:, a - 1, 0], -cs[:, a - 1, 1])  # R(theta)^T
        return g, carry + f[:, 0]

    def omega_squared(self, angles_deg: np.ndarray, n_modes: int) -> np.ndarray:
        """omega^2 of the ``n_modes`` lowest modes of each configuration, (n_cfg, n_modes)."""
        theta = np.radians(angles_deg[:, 1:])
        cs = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        n_cfg = len(angles_deg)
        w2 = np.zeros((n_cfg, n_modes))
        n_elastic = n_modes - self.n_rigid
        if n_elastic <= 0:
            return w2
        MD, MU = self.mass_blocks(cs)
        rigid = self._rigid_condensation(MD, MU, cs)
        n_dof_d = 3 * self.n_arms * self.n

        def apply(Z, idx):
            p = Z.shape[-1]
            z = Z.reshape(len(idx), -1, 3, p)
            d = np.swapaxes(self.Cinv, -1, -2)[None] @ z  # d = C^-T z  (K_d = C C^T)
            c = cs[idx]
            q = self.positions(d, np.zeros((len(idx), 3, p)), c)
            f = block_matvec(MD[idx], MU[idx], q)
            if rigid is not None:
                MR, Mrr_inv = rigid[0][idx], rigid[1][idx]
                MRf = MR.reshape(len(idx), -1, MR.shape[-1])
                coef = Mrr_inv @ (np.swapaxes(MRf, -1, -2) @ q.reshape(len(idx), -1, p))
                f = f - (MRf @ coef).reshape(f.shape)
            g, _ = self.adjoint(f, c)
            return (self.Cinv[None] @ g).reshape(len(idx), n_dof_d, p)  # C^-1 B^T M B C^-T

        lam, converged = largest_eigenvalues(apply, n_cfg, n_dof_d, n_elastic)
        w2[:, self.n_rigid :] = 1.0 / lam
        for i in np.flatnonzero(~converged):  # rare: a cluster at the subspace's edge
            robot = self.manipulator.with_angles(tuple(angles_deg[i]))
            w2[i] = _modal(robot, self.n, n_modes, self.element)
        return w2

    def _rigid_condensation(self, MD, MU, cs):
        """``M R`` and ``(R^T M R)^-1`` for the rigid coordinates of a pinned or free base."""
        if not self.n_rigid:
            return None
        n_cfg = len(cs)
        r = np.zeros((n_cfg, 3, self.n_rigid))
        dofs = [2] if self.n_rigid == 1 else [0, 1, 2]
        r[:, dofs, np.arange(self.n_rigid)] = 1.0
        d = np.zeros((n_cfg, self.n_arms * self.n, 3, self.n_rigid))
        R = self.positions(d, r, cs)
        MR = block_matvec(MD, MU, R)
        Mrr = np.swapaxes(R.reshape(n_cfg, -1, self.n_rigid), -1, -2) @ MR.reshape(
            n_cfg, -1, self.n_rigid
        )
        return MR, np.linalg.inv(Mrr)


def _turn(v: np.ndarray, c, s) -> np.ndarray:
    """Node DOF (n_cfg, 3, p) into axes turned by theta: ``(c u + s v, -s u + c v, t)``."""
    c, s = c[:, None], s[:, None]
    u, w = v[:, 0], v[:, 1]
    return np.stack([c * u + s * w, -s * u + c * w, v[:, 2]], axis=1)


def _suffix_sum(a: np.ndarray) -> np.ndarray:
    """``out[:, j] = a[:, j:].sum(axis=1)``."""
    return np.cumsum(a[:, ::-1], axis=1)[:, ::-1]


def joint_rotation(c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``T = diag(R(theta), I3)`` (Eq. 9 on the first node only), shape (n, 6, 6)."""
    t = np.zeros((len(c), 6, 6))
    t[:, 0, 0] = t[:, 1, 1] = c
    t[:, 0, 1] = s
    t[:, 1, 0] = -s
    t[:, 2, 2] = t[:, 3, 3] = t[:, 4, 4] = t[:, 5, 5] = 1.0
    return t


def _modal(robot, elements_per_arm, n_modes, element):
    """omega^2 from :func:`flexarm.modal` (its rigid-body modes verified, reported as 0)."""
    return modal(robot, elements_per_arm, n_modes=n_modes, element=element).omega ** 2


def block_matvec(D: np.ndarray, U: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``A X`` for block-tridiagonal symmetric A: diagonal blocks D (n_cfg, n, 3, 3), blocks
    (i, i + 1) U (n_cfg, n - 1, 3, 3); X is (n_cfg, n, 3, p)."""
    Y = D @ X
    Y[:, :-1] += U @ X[:, 1:]
    Y[:, 1:] += np.swapaxes(U, -1, -2) @ X[:, :-1]
    return Y


def largest_eigenvalues(apply, n_cfg: int, n: int, n_wanted: int):
    """The ``n_wanted`` largest eigenvalues of symmetric positive H, per configuration.

    Subspace iteration with Rayleigh-Ritz (``Hp = Z^T H Z``) on ``p = n_wanted + 3`` vectors;
    ``apply(Z, idx)`` returns ``H Z`` for the configurations ``idx``. A configuration stops
    when no wanted eigenvalue changes by more than ``RTOL`` (relative) or the round-off floor.
    Returns ``lam`` (n_cfg, n_wanted) descending and a bool array ``converged``.
    """
    p = min(n, n_wanted + 3)
    rng = np.random.default_rng(0)  # a fixed start block: deterministic results
    Z = np.linalg.qr(rng.standard_normal((n, p)))[0]
    Z = np.broadcast_to(Z, (n_cfg, n, p))
    lam = np.zeros((n_cfg, n_wanted))
    done = np.zeros(n_cfg, dtype=bool)
    active = np.arange(n_cfg)
    previous = np.full((n_cfg, n_wanted), np.inf)
    for _ in range(MAX_ITERATIONS):
        W = apply(Z, active)
        Hp = np.swapaxes(Z, -1, -2) @ W
        mu, V = np.linalg.eigh(0.5 * (Hp + np.swapaxes(Hp, -1, -2)))
        mu, V = mu[:, ::-1], V[:, :, ::-1]
        wanted = mu[:, :n_wanted]
        floor = FLOOR_ULPS * np.finfo(float).eps * wanted[:, :1]
        ok = np.all(np.abs(wanted - previous) <= RTOL * wanted + floor, axis=1)
        lam[active[ok]] = wanted[ok]
        done[active[ok]] = True
        keep = ~ok
        if not keep.any():
            break
        Z = np.linalg.qr(W[keep] @ V[keep])[0]  # H times the Ritz vectors, orthonormalized
        active, previous = active[keep], wanted[keep]
    return lam, done
