"""Sweeps over one joint angle: the operator H(theta) exactly from 9 samples.

With one relative joint angle theta (two arms), ``H(theta) = L^-T M L^-1`` (Eq. 20) of a
clamped chain is a trigonometric polynomial of degree 4 in theta: ``L^-1`` is linear in
``(cos theta, sin theta)`` (the rotation at the joint) and M quadratic (Eq. 9, ``T^T Me T``).
So H, or its projection ``Q^T H Q`` on a fixed basis Q, is known exactly (to round-off) at
every angle from 9 equispaced samples by trigonometric interpolation, checked at a tenth
angle. :func:`dense_samples` gives H itself for small meshes (one small matrix product per
configuration and iteration, instead of the O(n) chain products of
:class:`~flexarm.sweeping.chain.Configurations`); :func:`ritz_pairs` gives the Rayleigh-Ritz
pairs on the span of a few configurations' converged blocks, and :func:`settled` the
residual bound that accepts them as they are. Where the interpolation is not exact (a pinned
or free base condenses M, which makes H rational in theta) they return None and the sweep
keeps its general path.

The bound holds for the Ritz value's distance to *an* eigenvalue (with the gap estimated from
the other Ritz values, hence :data:`SETTLE_MARGIN`); that it is the wanted one rests, as for
subspace iteration from a warm start, on the basis holding every wanted direction (the
cold-solved blocks, guard vectors included).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np

from .chain import Chain, Configurations

#: Samples of a degree-4 trigonometric polynomial (2 * 4 + 1).
N_SAMPLES = 9
#: Basis vectors kept: singular values of the sample blocks above this fraction of the largest.
BASIS_RTOL = 1e-7
#: The operator at a tenth angle must match its interpolation to this (relative to its
#: largest entry), else it is not used.
EXACT_RTOL = 1e-12

#: Safety factor on the estimated gap of :func:`settled`.
SETTLE_MARGIN = 0.1
#: Dense H (:func:`dense_samples`) on meshes up to this many element coordinates...
DENSE_MAX_DOF = 120
#: ... whose eigenvalues (1 / omega^2) span at most this ratio: its round-off (a few eps
#: times the largest eigenvalue) then costs at most ~1e-12 relative of the smallest.
DENSE_SPREAD = 1e4

Operator = Callable[[np.ndarray, np.ndarray], np.ndarray]


def sampled(apply_at: Operator, Q: np.ndarray):
    """``H Q`` (N_SAMPLES, n * r) and ``Q^T H Q`` (N_SAMPLES, r * r) at the 9 sample angles,
    for :func:`weights`; None if the interpolation misses either at a tenth, check angle.
    ``apply_at(Z, angles)`` returns ``H(angle) Z``."""
    n, r = Q.shape
    samples = 2.0 * np.pi * np.arange(N_SAMPLES + 1) / N_SAMPLES
    samples[-1] = np.pi / N_SAMPLES  # the check angle, between two samples
    HQ = apply_at(np.broadcast_to(Q, (len(samples), n, r)).copy(), samples)
    G = Q.T[None] @ HQ
    G = 0.5 * (G + np.swapaxes(G, -1, -2))
    check = weights(samples[-1:])
    for values in (HQ, G):
        interpolated = check @ values[:-1].reshape(N_SAMPLES, -1)
        if (
            not np.abs(interpolated - values[-1].ravel()).max()
            <= EXACT_RTOL * np.abs(values[-1]).max()
        ):
            return None
    return HQ[:-1].reshape(N_SAMPLES, -1), G[:-1].reshape(N_SAMPLES, -1)


def _dense_operator(apply_at: Operator, n: int) -> np.ndarray | None:
    """H's samples (N_SAMPLES, n * n) for :func:`weights` (None if H is not such a
    polynomial): ``H(theta) = (weights(theta) @ samples).reshape(-1, n, n)``."""
    both = sampled(apply_at, np.eye(n))
    return None if both is None else both[1]


@dataclass
class Ritz:
    """Rayleigh-Ritz pairs on the basis Q (n, r) at each configuration: values ``mu``
    (n_cfg, p) descending, unit vectors ``Z = Q V`` (n_cfg, n, p), V (n_cfg, r, p), and the
    interpolation samples of ``H Q`` (N_SAMPLES, n * r)."""

    mu: np.ndarray
    Z: np.ndarray
    V: np.ndarray
    HQ: np.ndarray


def span(blocks: np.ndarray, p: int) -> np.ndarray | None:
    """An orthonormal basis (n, r) of the columns of ``blocks`` (m, n, q), singular values
    below :data:`BASIS_RTOL` times the largest dropped; None if it has fewer than p."""
    n = blocks.shape[1]
    U, s, _ = np.linalg.svd(np.swapaxes(blocks, 0, 1).reshape(n, -1), full_matrices=False)
    r = int(np.sum(s > BASIS_RTOL * s[0]))
    return U[:, :r] if r >= p else None


def ritz_pairs(apply_at: Operator, theta: np.ndarray, blocks: np.ndarray, p: int):
    """The p largest Ritz pairs (:class:`Ritz`) of H at the angles ``theta`` (rad,
    (n_cfg,)) on the span Q of ``blocks`` (m, n, q), converged Ritz blocks of some
    configurations (they span the wanted eigenvectors of the whole range to ~1e-9); None if
    Q or the interpolation does not serve."""
    Q = span(blocks, p)
    if Q is None:
        return None
    n, r = Q.shape
    both = sampled(apply_at, Q)
    if both is None:
        return None
    Hr = (weights(theta) @ both[1]).reshape(len(theta), r, r)
    mu, V = np.linalg.eigh(Hr)
    mu, V = mu[:, : -p - 1 : -1], V[:, :, : -p - 1 : -1]  # the p largest, descending
    # Q V for every configuration as one product (n, r) @ (r, n_cfg * p)
    Z = (Q @ np.moveaxis(V, 1, 0).reshape(r, -1)).reshape(n, len(theta), p).swapaxes(0, 1)
    return Ritz(mu, Z, V, both[0])


def settled(ritz: Ritz, theta: np.ndarray, k: int, tol):
    """Which Ritz pairs need no iteration: for unit x with residual ``r = H x - rho x``
    (rho its Rayleigh quotient) the nearest eigenvalue is within ``|r|^2 / gap`` of rho
    (gap: to the rest of the spectrum, estimated by the other Ritz values). Returns ``ok``
    (n_cfg,), true where ``|r|^2 <= SETTLE_MARGIN * gap * tol(rho)`` for each of the k
    wanted pairs, and their Rayleigh quotients (n_cfg, k) and vectors (n_cfg, n, k).
    ``H x = (H Q) v``, H Q interpolated from its samples."""
    m, n, r = len(theta), ritz.Z.shape[1], ritz.V.shape[1]
    X = np.ascontiguousarray(ritz.Z[:, :, :k])
    HX = (weights(theta) @ ritz.HQ).reshape(m, n, r) @ ritz.V[:, :, :k]
    rho = np.einsum("cnp,cnp->cp", X, HX)
    R = HX - X * rho[:, None, :]
    residual = np.einsum("cnp,cnp->cp", R, R)  # |r|^2
    distance = np.abs(ritz.mu[:, :k, None] - ritz.mu[:, None, :])
    distance[:, np.arange(k), np.arange(k)] = np.inf
    gap = distance.min(axis=-1)
    ok = np.all(residual <= SETTLE_MARGIN * gap * tol(rho), axis=1)
    return ok, rho, X


def weights(theta: np.ndarray) -> np.ndarray:
    """Trigonometric interpolation weights (len(theta), N_SAMPLES) at 9 equispaced samples
    ``2 pi j / 9``: the Dirichlet kernel ``(1 + 2 sum_k cos(k x)) / 9``, k = 1..4."""
    x = theta[:, None] - 2.0 * np.pi * np.arange(N_SAMPLES)[None] / N_SAMPLES
    k = np.arange(1, (N_SAMPLES - 1) // 2 + 1)
    return (1.0 + 2.0 * np.cos(k * x[..., None]).sum(axis=-1)) / N_SAMPLES


def operator(batch: Configurations, configs: np.ndarray, theta, samples):
    """``apply(Z, idx)``: H Z for the configurations ``configs[idx]`` of ``batch``, with the
    dense H interpolated from ``samples`` if there are (one_angle.dense_operator)."""
    if samples is None:
        return lambda Z, idx: batch.apply(Z, configs[idx])
    n = batch.chain.n_dof
    H = (weights(theta[configs]) @ samples).reshape(len(configs), n, n)
    return lambda Z, idx: (H if len(idx) == len(H) else H[idx]) @ Z


def dense_samples(chain: Chain, k: int) -> np.ndarray | None:
    """H of a clamped two-arm chain at the 9 sample angles (one_angle.dense_operator), if
    the mesh is small (:data:`DENSE_MAX_DOF`) and the k largest eigenvalues of every sample
    span at most :data:`DENSE_SPREAD`; else None. Computed once per chain."""
    cached = chain.cache.setdefault("dense_samples", {})
    if k not in cached:
        samples = None
        if chain.n_dof <= DENSE_MAX_DOF:
            samples = _dense_operator(partial(apply_at, chain, None), chain.n_dof)
        if samples is not None:
            n = chain.n_dof
            mu = np.linalg.eigvalsh(samples.reshape(-1, n, n))[:, ::-1]
            if not np.all(mu[:, 0] <= DENSE_SPREAD * mu[:, k - 1]):
                samples = None
        cached[k] = samples
    return cached[k]


def apply_at(chain: Chain, samples, Z: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """``H Z`` of a two-arm chain at the relative joint angles ``theta`` (rad): from the
    dense ``samples`` if given, else by :meth:`Configurations.apply`."""
    if samples is not None:
        n = chain.n_dof
        return (weights(theta) @ samples).reshape(len(theta), n, n) @ Z
    angles = np.column_stack([np.zeros(len(theta)), np.degrees(theta)])
    return Configurations(chain, angles).apply(Z, np.arange(len(theta)))


__all__ = [
    "BASIS_RTOL",
    "DENSE_MAX_DOF",
    "DENSE_SPREAD",
    "EXACT_RTOL",
    "N_SAMPLES",
    "Operator",
    "Ritz",
    "SETTLE_MARGIN",
    "apply_at",
    "dense_samples",
    "operator",
    "ritz_pairs",
    "sampled",
    "settled",
    "span",
    "weights",
]
