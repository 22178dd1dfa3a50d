"""A chain manipulator in relative (cantilever) coordinates: the operator of :func:`sweep`.

:class:`Chain` holds what every configuration shares (Cholesky factors of the element
stiffness, the mass blocks no joint turns); :class:`Configurations` holds one batch of joint
configurations and applies ``H = L^-T M L^-1`` (Eq. 20) to blocks of vectors, and gives the
kinetic energy of the final Ritz vectors for the accuracy check.
"""

from __future__ import annotations

import numpy as np

from ..assembly import local_element_matrices
from ..mesh import mesh_model, rigid_body_count
from ..model import Manipulator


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
        springs = mesh.point_springs.copy()
        #: a spring base's rotational stiffness (N m/rad), or None
        self.spring = float(springs[0, 2]) if springs[0, 2] > 0.0 else None
        springs[0, 2] = 0.0
        if springs.any():  # pragma: no cover - a Manipulator has springs at its base only
            raise ValueError("sweep models a rotational spring at the base only")
        n_el = mesh.n_elements
        chain = np.column_stack([np.arange(n_el), np.arange(1, n_el + 1)])
        if not np.array_equal(mesh.connectivity, chain):  # pragma: no cover - by construction
            raise ValueError("sweep needs a chain mesh numbered from the base to the tip")
        self.manipulator = manipulator
        #: what a sweep derives once per chain (sweeping._dense_samples)
        self.cache: dict = {}
        self.n = elements_per_arm
        self.element = element
        self.n_arms = manipulator.n_arms
        self.n_nodes = mesh.n_nodes
        # the base node's free DOF (none, theta, or u v theta) are the rigid coordinates
        self.n_rigid = rigid_body_count(mesh)
        self.n_free = len(mesh.free_dofs)
        # element coordinates d (or z), and a spring base's rotation (z0 = sqrt(k) theta)
        self.n_dof = 3 * self.n_arms * elements_per_arm + (self.spring is not None)
        k, m = local_element_matrices(mesh, element)
        first = elements_per_arm * np.arange(self.n_arms)
        # one matrix per arm: its elements are equal (their lengths differ by round-off only)
        self.k_arm, self.m_arm = k[first], m[first]
        self.joint_elements = first[1:]
        self.x = np.array([a.length for a in manipulator.arms]) / elements_per_arm
        self.x = self.x[:, None] * np.arange(1, elements_per_arm + 1)  # far nodes, from start
        C = np.linalg.cholesky(self.k_arm[:, 3:, 3:])  # lower: Ke[3:, 3:] = C C^T
        self.Cinv = np.linalg.inv(C)[np.repeat(np.arange(self.n_arms), elements_per_arm)]
        D, self.MU = self._constant_mass(m[mesh.member * elements_per_arm])
        mass, inertia = mesh.point_masses.T
        # M0: without the payload's point mass, which a pinned or free base condenses apart
        self.tip = np.array([mass[-1], mass[-1], inertia[-1]])
        self.MD0 = D.copy()
        self.MD0[:-1, 0, 0] += mass[:-1]
        self.MD0[:-1, 1, 1] += mass[:-1]
        self.MD0[:-1, 2, 2] += inertia[:-1]
        self.MD = D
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

    def mass_blocks(self, cs: np.ndarray, payload: bool = True):
        """M in node blocks for configurations with joint (cos, sin) ``cs`` (n_cfg, n_arms-1, 2).

        Diagonal blocks (n_cfg, n_nodes, 3, 3) and blocks coupling node i to i + 1
        (n_cfg, n_elements, 3, 3); the first element of each outer arm is turned by its
        relative joint angle (Eq. 9 with ``T = diag(R(theta), I)``). ``payload=False`` leaves
        out the tip's point mass.
        """
        n_cfg = len(cs)
        D = np.repeat((self.MD if payload else self.MD0)[None], n_cfg, axis=0)
        U = np.repeat(self.MU[None], n_cfg, axis=0)
        for a, e in enumerate(self.joint_elements, start=1):
            t = _joint_rotation(cs[:, a - 1, 0], cs[:, a - 1, 1])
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

    def split(self, Z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Element coordinates ``d = C^-T z`` (n_cfg, n_el, 3, p) and the base node's motion
        r (n_cfg, 3, p) of vectors Z (n_cfg, n_dof, p): a spring base's rotation is
        ``z0 / sqrt(k)`` (strain energy ``k theta^2 / 2 = z0^2 / 2``), else r is 0."""
        n_cfg, p = Z.shape[0], Z.shape[-1]
        r = np.zeros((n_cfg, 3, p))
        if self.spring is not None:
            r[:, 2] = Z[:, -1] / np.sqrt(self.spring)
            Z = Z[:, :-1]
        d = np.swapaxes(self.Cinv, -1, -2)[None] @ Z.reshape(n_cfg, -1, 3, p)
        return d, r

    def joined(self, g: np.ndarray, base: np.ndarray) -> np.ndarray:
        """The transpose of :meth:`split`: ``C^-1 g`` and a spring base's ``theta`` force
        over ``sqrt(k)``, as vectors (n_cfg, n_dof, p)."""
        n_cfg, p = g.shape[0], g.shape[-1]
        out = (self.Cinv[None] @ g).reshape(n_cfg, -1, p)
        if self.spring is None:
            return out
        return np.concatenate([out, base[:, 2:3] / np.sqrt(self.spring)], axis=1)

    def rigid_motions(self, cs: np.ndarray) -> np.ndarray:
        """The rigid coordinates' motions R (n_cfg, n_nodes, 3, n_rigid) of the whole chain."""
        n_cfg = len(cs)
        r = np.zeros((n_cfg, 3, self.n_rigid))
        dofs = [2] if self.n_rigid == 1 else [0, 1, 2]
        r[:, dofs, np.arange(self.n_rigid)] = 1.0
        d = np.zeros((n_cfg, self.n_arms * self.n, 3, self.n_rigid))
        return self.positions(d, r, cs)


class Configurations:
    """One batch of joint configurations of a :class:`Chain`: ``H = L^-T M L^-1`` (Eq. 20,
    with M condensed on the rigid coordinates of a pinned or free base) applied to vectors
    in the whitened element coordinates ``z = C^T d``, where ``K = I``.

    The condensation keeps a heavy payload exact: with the payload's point mass S at the tip
    apart from the rest M0, ``A = R^T M0 R``, ``T`` the tip's rigid motions and
    ``W = S - S T (A + T^T S T)^-1 T^T S = (S^-1 + T A^-1 T^T)^-1`` (Woodbury), every term of
    ``M - M R (R^T M R)^-1 R^T M`` is formed from bounded pieces. Formed directly, the
    payload's mass enters twice and cancels: omega was then off by 1e-5 on a pinned base with
    a payload 1e9 times the arms' mass, and by 10-50 % at 1e15 times.
    """

    def __init__(self, chain: Chain, angles_deg: np.ndarray):
        self.chain = chain
        self.angles_deg = angles_deg
        theta = np.radians(angles_deg[:, 1:])
        self.cs = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        self.MD, self.MU = chain.mass_blocks(self.cs)
        self.heavy_tip = bool(chain.n_rigid and chain.tip.any())
        self.MD0 = chain.mass_blocks(self.cs, payload=False)[0] if self.heavy_tip else self.MD
        self.rigid = self._condensation() if chain.n_rigid else None

    def _condensation(self):
        """``M0 R``, ``N^-1 = (R^T M R)^-1``, ``X = N^-1 T^T S`` and W's factors."""
        self.R = R = self.chain.rigid_motions(self.cs)
        n_cfg, k = len(self.cs), R.shape[-1]
        M0R = block_matvec(self.MD0, self.MU, R).reshape(n_cfg, -1, k)
        A_inv = np.linalg.inv(np.swapaxes(R.reshape(n_cfg, -1, k), -1, -2) @ M0R)
        if not self.heavy_tip:
            return M0R, A_inv, None, None
        # all three from the SVD of U = s T L (s = S^1/2, T the tip's DOF in each rigid motion,
        # L L^T = A^-1), each a product of bounded factors: N^-1 = L (I + U^T U)^-1 L^T,
        # X = L (I + U^T U)^-1 U^T s, W = s (I + U U^T)^-1 s, with (I + U U^T)^-1 exactly
        # 1 / (1 + sigma^2) on U's range and 1 off it (no I - U (..)^-1 U^T left to cancel)
        s = np.sqrt(self.chain.tip)
        L = np.linalg.cholesky(A_inv)
        P, sigma, Qt = np.linalg.svd(s[:, None] * R[:, -1] @ L)  # sigma: (n_cfg, k), k <= 3
        LQ = L @ np.swapaxes(Qt, -1, -2)
        N_inv = (LQ / (1.0 + sigma**2)[:, None, :]) @ np.swapaxes(LQ, -1, -2)
        sP = s[:, None] * P
        X = (LQ * (sigma / (1.0 + sigma**2))[:, None, :]) @ np.swapaxes(sP[:, :, :k], -1, -2)
        d = np.ones((n_cfg, 3, 1))
        d[:, :k, 0] = 1.0 / (1.0 + sigma**2)
        return M0R, N_inv, X, (sP, d)  # W = sP diag(d) sP^T, applied in this order: its
        # huge part (a payload the base cannot move) then leaves round-off along itself only

    def apply(self, Z: np.ndarray, idx: np.ndarray) -> np.ndarray:
        """``H Z`` for the configurations ``idx``: Z is (len(idx), n_dof, p)."""
        chain, c = self.chain, self.cs[idx]
        p = Z.shape[-1]
        q = chain.positions(*chain.split(Z), c)
        f = block_matvec(self.MD0[idx], self.MU[idx], q)
        if self.rigid is not None:
            M0R, N_inv, X, W = self.rigid
            M0R = M0R[idx]
            M0Rq = np.swapaxes(M0R, -1, -2) @ q.reshape(len(idx), -1, p)
            coef = N_inv[idx] @ M0Rq
            if X is not None:
                coef += X[idx] @ q[:, -1]
            f = f - (M0R @ coef).reshape(f.shape)
            if W is not None:
                sP, dW = W[0][idx], W[1][idx]
                Wq = sP @ (dW * (np.swapaxes(sP, -1, -2) @ q[:, -1]))
                f[:, -1] += Wq - np.swapaxes(X[idx], -1, -2) @ M0Rq
        return chain.joined(*chain.adjoint(f, c))  # C^-1 B^T M B C^-T

    def kinetic(self, X: np.ndarray) -> np.ndarray:
        """``q^T M q`` of each vector of X (n_cfg, n_dof, p), q the whole motion: the elastic
        one plus the rigid one of the condensation, with the full M (payload included)."""
        chain, n_cfg, p = self.chain, len(self.cs), X.shape[-1]
        q = chain.positions(*chain.split(X), self.cs)
        if self.rigid is not None:  # plus the rigid motion that keeps q M-orthogonal to R
            M0R, N_inv, Xc, _ = self.rigid
            coef = N_inv @ (np.swapaxes(M0R, -1, -2) @ q.reshape(n_cfg, -1, p))
            if Xc is not None:
                coef += Xc @ q[:, -1]
            q -= (self.R.reshape(n_cfg, -1, coef.shape[1]) @ coef).reshape(q.shape)
        return block_quadratic(self.MD, self.MU, q)


def _turn(v: np.ndarray, c, s) -> np.ndarray:
    """Node DOF (n_cfg, 3, p) into axes turned by theta: ``(c u + s v, -s u + c v, t)``."""
    c, s = c[:, None], s[:, None]
    u, w = v[:, 0], v[:, 1]
    return np.stack([c * u + s * w, -s * u + c * w, v[:, 2]], axis=1)


def _suffix_sum(a: np.ndarray) -> np.ndarray:
    """``out[:, j] = a[:, j:].sum(axis=1)``."""
    return np.cumsum(a[:, ::-1], axis=1)[:, ::-1]


def _joint_rotation(c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``T = diag(R(theta), I3)`` (Eq. 9 on the first node only), shape (n, 6, 6)."""
    t = np.zeros((len(c), 6, 6))
    t[:, 0, 0] = t[:, 1, 1] = c
    t[:, 0, 1] = s
    t[:, 1, 0] = -s
    t[:, 2, 2] = t[:, 3, 3] = t[:, 4, 4] = t[:, 5, 5] = 1.0
    return t


def block_quadratic(D: np.ndarray, U: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``x^T A x`` of each column of X for A as in :func:`block_matvec`: (n_cfg, p)."""
    diagonal = np.einsum("cnip,cnip->cp", X, D @ X)
    return diagonal + 2.0 * np.einsum("cnip,cnip->cp", X[:, :-1], U @ X[:, 1:])


def block_matvec(D: np.ndarray, U: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``A X`` for block-tridiagonal symmetric A: diagonal blocks D (n_cfg, n, 3, 3), blocks
    (i, i + 1) U (n_cfg, n - 1, 3, 3); X is (n_cfg, n, 3, p)."""
    Y = D @ X
    Y[:, :-1] += U @ X[:, 1:]
    Y[:, 1:] += np.swapaxes(U, -1, -2) @ X[:, :-1]
    return Y


__all__ = [
    "Chain",
    "Configurations",
    "block_matvec",
    "block_quadratic",
]
