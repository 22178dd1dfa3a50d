"""Rayleigh-Ritz on a few configurations' converged blocks, for any chain: the fast path of
pinned and free bases and of chains of three or more arms.

Over one joint angle of a clamped chain H is interpolated exactly
(:mod:`~flexarm.sweeping.one_angle`); elsewhere (a pinned or free base condenses M, which
makes H rational in the angles; two or more joint angles) :func:`settle` applies H itself:
one product ``H Q`` per configuration with the basis Q (the span of the cold-solved
configurations' wanted Ritz vectors and first guard vector, :data:`~.one_angle.BASIS_RTOL`),
the Ritz pairs of ``Q^T H Q``, and the residual bound of :func:`~.one_angle.settled` on the
exact residual ``H x - rho x``. A configuration whose pairs meet it is not iterated; the
others start the subspace iteration from their Ritz block. One product of r (~10-25) vectors
replaces the ~5 iterations of a warm start (each a product of k + 3 vectors, a QR and an
eigh). No frequency is interpolated, and every one is still checked by its Rayleigh quotient
(:func:`flexarm.sweeping.rayleigh_error`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .chain import Configurations
from .one_angle import SETTLE_MARGIN, ritz_pairs, settled, span
from .subspace import LOCK_RATIO

Apply = Callable[[np.ndarray, np.ndarray], np.ndarray]

#: Where the configurations of a chunk that share every joint angle but the last are fewer
#: than :data:`ROW_MIN` on average (a coarse 2-D grid), every BASIS_STRIDE-th one is solved
#: cold for the basis (:data:`~flexarm.sweeping.RITZ_STRIDE` otherwise): a 2-D patch needs
#: more of them. Measured on a 3-arm chain: a 60 x 60 grid (6 deg apart) 3 900 configs/s
#: at 32 against 2 900 at 64; a theta2 sweep of the pinned robot 6 000 at 32 against 7 900
#: at 64 (one CPU under load, medians of 3).
BASIS_STRIDE = 32
ROW_MIN = 128


def basis_stride(angles_deg: np.ndarray) -> int | None:
    """:data:`BASIS_STRIDE` for configurations (deg, (n_cfg, n_arms)) whose rows (equal
    joint angles but the last) hold fewer than :data:`ROW_MIN` on average, else None."""
    if angles_deg.shape[1] < 3:
        return None
    rows = len(np.unique(angles_deg[:, 1:-1], axis=0))
    return BASIS_STRIDE if rows > 1 and len(angles_deg) < ROW_MIN * rows else None


def settle(apply: Apply, n_cfg: int, blocks: np.ndarray, p: int, k: int, tol):
    """Rayleigh-Ritz pairs of the ``n_cfg`` configurations on the span of ``blocks``.

    ``apply(Z, idx)`` is H Z for configurations ``idx`` (Z: (len(idx), n, r)); ``blocks``
    (m, n, q) are converged Ritz blocks. Returns ``(ok, rho, X, start)``: ``ok`` (n_cfg,)
    where every one of the k wanted pairs meets ``|r|^2 <= SETTLE_MARGIN * gap * tol(rho)``
    (eigenvalue error below the iteration's own tolerance) and the wanted eigenvalues span at
    most :data:`~.subspace.LOCK_RATIO` (else locking is needed, and the iteration does it);
    their Rayleigh quotients ``rho`` (n_cfg, k) and unit vectors X (n_cfg, n, k); and the p
    largest Ritz vectors (n_cfg, n, p), a start for the others. None if the basis has fewer
    than p directions.
    """
    Q = span(blocks, p)
    if Q is None:
        return None
    n, r = Q.shape
    HQ = apply(np.broadcast_to(Q, (n_cfg, n, r)).copy(), np.arange(n_cfg))
    G = Q.T[None] @ HQ
    mu, V = np.linalg.eigh(0.5 * (G + np.swapaxes(G, -1, -2)))
    mu, V = mu[:, : -p - 1 : -1], V[:, :, : -p - 1 : -1]  # the p largest, descending
    Z = (Q @ np.moveaxis(V, 1, 0).reshape(r, -1)).reshape(n, n_cfg, p).swapaxes(0, 1)
    X = np.ascontiguousarray(Z[:, :, :k])
    HX = HQ @ V[:, :, :k]
    rho = np.einsum("cnp,cnp->cp", X, HX)
    R = HX - X * rho[:, None, :]
    residual = np.einsum("cnp,cnp->cp", R, R)  # |r|^2
    distance = np.abs(mu[:, :k, None] - mu[:, None, :])
    distance[:, np.arange(k), np.arange(k)] = np.inf
    gap = distance.min(axis=-1)
    ok = np.all(residual <= SETTLE_MARGIN * gap * tol(rho), axis=1)
    ok &= rho[:, 0] <= LOCK_RATIO * rho[:, -1]
    return ok, rho, X, Z


#: Configurations sharing every joint angle but the last, at least this many, take the
#: interpolated H Q of :func:`~.one_angle.ritz_pairs` (9 products for the group instead of
#: one per configuration).
GROUP_MIN = 32


def settle_grouped(batch, rest: np.ndarray, blocks: np.ndarray, p: int, k: int, tol):
    """:func:`settle` for the configurations ``rest`` of ``batch`` (a
    :class:`~.chain.Configurations`), with those of a clamped chain that share every joint
    angle but the last, :data:`GROUP_MIN` or more, by the exact interpolation in that angle
    (H is a trigonometric polynomial of degree 4 in it, :mod:`~.one_angle`, checked at a
    tenth angle; where the check fails, H is applied itself). Same returns as :func:`settle`.
    """
    n = blocks.shape[1]
    ok = np.zeros(len(rest), dtype=bool)
    rho, X, Z = np.zeros((len(rest), k)), np.zeros((len(rest), n, k)), np.zeros((len(rest), n, p))
    angles = batch.angles_deg[rest]
    direct = np.ones(len(rest), dtype=bool)
    if batch.chain.n_rigid == 0:
        _, group = np.unique(angles[:, 1:-1], axis=0, return_inverse=True)
        group = group.ravel()
        for g in np.flatnonzero(np.bincount(group) >= GROUP_MIN):
            sel = np.flatnonzero(group == g)
            found = _interpolated(batch.chain, angles[sel[0]], angles[sel, -1], blocks, p, k, tol)
            if found is not None:
                ok[sel], rho[sel], X[sel], Z[sel] = found
                direct[sel] = False
    if direct.any():
        sel = np.flatnonzero(direct)
        found = settle(lambda W, idx: batch.apply(W, rest[sel[idx]]), len(sel), blocks, p, k, tol)
        if found is None:
            return None
        ok[sel], rho[sel], X[sel], Z[sel] = found
    return ok, rho, X, Z


def _interpolated(chain, angles, last_deg, blocks, p: int, k: int, tol):
    """:func:`~.one_angle.ritz_pairs` and :func:`~.one_angle.settled` over the last joint
    angle ``last_deg`` (deg) with the others those of ``angles``; None where not exact."""

    def apply_at(W: np.ndarray, theta: np.ndarray) -> np.ndarray:
        rows = np.repeat(angles[None], len(theta), axis=0)
        rows[:, -1] = np.degrees(theta)
        return Configurations(chain, rows).apply(W, np.arange(len(theta)))

    theta = np.radians(last_deg)
    pairs = ritz_pairs(apply_at, theta, blocks, p)
    if pairs is None:
        return None
    ok, rho, X = settled(pairs, theta, k, tol)
    ok &= rho[:, 0] <= LOCK_RATIO * rho[:, -1]
    return ok, rho, X, pairs.Z


__all__ = [
    "BASIS_STRIDE",
    "GROUP_MIN",
    "ROW_MIN",
    "Apply",
    "basis_stride",
    "settle",
    "settle_grouped",
]
