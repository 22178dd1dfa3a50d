"""Subspace iteration for the largest eigenvalues of many small symmetric problems at once.

Bathe's subspace iteration with a Rayleigh-Ritz step, vectorized over configurations, as
:func:`flexarm.sweep` uses it on ``H = L^-T M L^-1`` (Eq. 20, ``lambda = 1 / omega^2``).

Round-off limits every wanted eigenvalue to an absolute error of about ``eps * lambda_1``,
the largest: harmless while the wanted ones span a few decades, fatal when a heavy payload
puts ``lambda_1 / lambda_k`` near ``1 / eps`` (a tip mass 1e16 kg gives ~1e18: omega3 then
came out 1 % off, omega4 20 %). So eigenvalues more than :data:`LOCK_RATIO` above the
smallest wanted one are *locked* once converged: the rest are iterated again in the
orthogonal complement of their vectors, where the large ones no longer set the round-off.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

#: Subspace iteration stops when no wanted eigenvalue changes by more than this (relative)...
RTOL = 1e-12
#: ... or by more than this many ulps of the largest one (the round-off floor).
FLOOR_ULPS = 64
MAX_ITERATIONS = 200
#: Converged eigenvalues above this multiple of the smallest wanted one are locked and the
#: others iterated in their complement: round-off then costs at most ~eps * LOCK_RATIO.
LOCK_RATIO = 1e4

Apply = Callable[[np.ndarray, np.ndarray], np.ndarray]


def block_size(n: int, n_wanted: int) -> int:
    """Vectors iterated for ``n_wanted`` eigenpairs of an n x n problem (3 guard vectors)."""
    return min(n, n_wanted + 3)


def largest_eigenvalues(apply: Apply, n_cfg: int, n: int, n_wanted: int, start=None):
    """The ``n_wanted`` largest eigenpairs of symmetric positive H, per configuration.

    ``apply(Z, idx)`` returns ``H Z`` for the configurations ``idx`` (Z: (len(idx), n, p)).
    ``start`` (n_cfg, n, :func:`block_size`), optional, is each configuration's start block
    (a warm start: the converged block of a neighbouring configuration); by default a fixed
    random one. Returns ``lam`` (n_cfg, n_wanted) descending, the unit Ritz vectors ``X``
    (n_cfg, n, n_wanted), a bool array ``converged`` and the whole final Ritz block of the
    first pass (n_cfg, n, p), a warm start for neighbours; eigenvalues far above the others
    are locked (:data:`LOCK_RATIO`) and the others solved again without them.
    """
    lam = np.zeros((n_cfg, n_wanted))
    X = np.zeros((n_cfg, n, n_wanted))
    converged = np.ones(n_cfg, dtype=bool)
    pending = [(0, np.arange(n_cfg), start)]  # (locked, configurations, start block)
    blocks = None
    while pending:
        n_locked, idx, start = pending.pop()
        k = n_wanted - n_locked
        mu, V, ok = _iterate(apply, idx, n, k, X[idx, :, :n_locked], start)
        if blocks is None:
            blocks = V
        lam[idx, n_locked:], X[idx, :, n_locked:] = mu[:, :k], V[:, :, :k]
        converged[idx] &= ok
        heavy = np.where(ok, np.sum(mu[:, :k] > LOCK_RATIO * mu[:, k - 1 : k], axis=1), 0)
        for n_heavy in np.unique(heavy[heavy > 0]):
            sel = heavy == n_heavy
            pending.append((n_locked + int(n_heavy), idx[sel], V[sel][:, :, n_heavy:]))
    return lam, X, converged, blocks


def _iterate(apply: Apply, idx, n: int, k: int, locked: np.ndarray, start):
    """Subspace iteration on ``P H P`` (P: the complement of the ``locked`` vectors) for its
    ``k`` largest eigenvalues; returns all p Ritz values and vectors and ``converged``.

    A configuration stops when no wanted eigenvalue changes by more than ``RTOL`` (relative)
    or by the round-off floor, ``FLOOR_ULPS`` ulps of the largest one.
    """
    m, n_locked = len(idx), locked.shape[-1]
    p = block_size(n - n_locked, k)
    if start is None:
        rng = np.random.default_rng(0)  # a fixed start block: deterministic results
        Z = np.broadcast_to(np.linalg.qr(rng.standard_normal((n, p)))[0], (m, n, p))
    else:
        Z = np.linalg.qr(_deflate(start[:, :, :p], locked))[0]
    mu_out = np.zeros((m, p))
    V_out = np.zeros((m, n, p))
    done = np.zeros(m, dtype=bool)
    active = np.arange(m)
    previous = np.full((m, k), np.inf)
    for iteration in range(MAX_ITERATIONS):
        if n_locked:  # both sides: a locked component eps would come back times lambda_1
            Z = _deflate(Z, locked[active])
            W = _deflate(apply(Z, idx[active]), locked[active])
        else:
            W = apply(Z, idx[active])
        Hp = np.swapaxes(Z, -1, -2) @ W
        mu, V = np.linalg.eigh(0.5 * (Hp + np.swapaxes(Hp, -1, -2)))
        mu, V = mu[:, ::-1], V[:, :, ::-1]
        wanted = mu[:, :k]
        ok = np.all(np.abs(wanted - previous) <= tolerance(wanted), axis=1)
        mu_out[active[ok]] = mu[ok]
        V_out[active[ok]] = Z[ok] @ V[ok]
        done[active[ok]] = True
        keep = ~ok
        if not keep.any():
            break
        if iteration == MAX_ITERATIONS - 1:  # not converged: the last Ritz pairs
            mu_out[active[keep]], V_out[active[keep]] = mu[keep], Z[keep] @ V[keep]
            break
        Z = np.linalg.qr(W[keep] @ V[keep])[0]  # H times the Ritz vectors, orthonormalized
        active, previous = active[keep], wanted[keep]
    return mu_out, V_out, done


def tolerance(wanted: np.ndarray) -> np.ndarray:
    """Accepted change of each wanted eigenvalue (n_cfg, k), descending: ``RTOL`` relative
    or ``FLOOR_ULPS`` ulps of the largest, whichever is more."""
    return RTOL * wanted + FLOOR_ULPS * np.finfo(float).eps * wanted[:, :1]


def _deflate(Y: np.ndarray, locked: np.ndarray) -> np.ndarray:
    """``(I - L L^T) Y``: Y without its components along the locked vectors L."""
    if not locked.shape[-1]:
        return Y
    return Y - locked @ (np.swapaxes(locked, -1, -2) @ Y)


__all__ = [
    "Apply",
    "FLOOR_ULPS",
    "LOCK_RATIO",
    "MAX_ITERATIONS",
    "RTOL",
    "block_size",
    "largest_eigenvalues",
    "tolerance",
]
