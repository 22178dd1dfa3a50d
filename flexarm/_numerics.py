"""Small numerical helpers shared by every layer (they import nothing from flexarm).

Each exists once here: the axial and bending DOF of a 2-D frame element, dense conversion,
the sign convention of mode vectors, the plane rotation, the shear modulus and a batched
Taylor-series matrix exponential.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

#: Local DOF (u1 v1 t1 u2 v2 t2) of a 2-D frame element that stretch it (u1, u2)...
AXIAL = np.array([0, 3])
#: ... and that bend it (v1, t1, v2, t2).
BENDING = np.array([1, 2, 4, 5])


def dense(A) -> np.ndarray:
    """``A`` as a dense float array (sparse matrices are expanded)."""
    return A.toarray() if sp.issparse(A) else np.asarray(A, dtype=float)


def normalize_signs(q: np.ndarray) -> np.ndarray:
    """Flip each column of ``q`` so that its entry of largest magnitude is positive: one sign
    convention for mode vectors, whatever solver computed them.

    >>> normalize_signs(np.array([[1.0, 0.5], [-3.0, 0.2]])).tolist()
    [[-1.0, 0.5], [3.0, 0.2]]
    """
    idx = np.argmax(np.abs(q), axis=0)
    sign = np.sign(q[idx, np.arange(q.shape[1])])
    return q * np.where(sign == 0, 1.0, sign)


def rotate(theta, xy: np.ndarray) -> np.ndarray:
    """Turn plane vectors ``xy`` (..., 2) by the angles ``theta`` (rad, counter-clockwise).

    ``theta`` broadcasts against the leading axes of ``xy``: a scalar, or one angle per row
    (shape (n,) for ``xy`` of shape (n, ..., 2)).

    >>> rotate(np.pi / 2, np.array([1.0, 0.0])).round(12).tolist()
    [0.0, 1.0]
    """
    xy = np.asarray(xy, dtype=float)
    theta = np.asarray(theta, dtype=float)
    theta = theta.reshape(theta.shape + (1,) * (xy.ndim - 1 - theta.ndim))
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([c * xy[..., 0] - s * xy[..., 1], s * xy[..., 0] + c * xy[..., 1]], axis=-1)


def shear_modulus(E, poisson):
    """The isotropic shear modulus ``G = E / (2 (1 + nu))`` (Pa)."""
    return E / (2.0 * (1.0 + poisson))


def expm_taylor(a: np.ndarray, squarings: int | None = None, terms: int = 18) -> np.ndarray:
    """Matrix exponential of a stack of small matrices by scaling and squaring.

    ``exp(a) = (T(a / 2^s))^(2^s)`` with ``T`` the Taylor series cut after ``terms`` terms.
    With ``squarings=None`` each matrix gets its own ``s``, the least that scales its
    infinity-norm to at most 1/4 (18 terms then truncate below 1e-24); scipy's Pade
    ``expm`` is about 100 times slower on stacks of 4 x 4 matrices.

    >>> expm_taylor(np.array([[[0.0, 1.0], [-1.0, 0.0]]]))[0].round(12).tolist()
    [[0.540302305868, 0.841470984808], [-0.841470984808, 0.540302305868]]
    """
    a = np.asarray(a, dtype=float)
    flat = a.reshape(-1, *a.shape[-2:])
    if squarings is None:
        norm = np.abs(flat).sum(axis=-1).max(axis=-1)
        steps = np.ceil(np.log2(np.maximum(norm, 1e-300) / 0.25)).clip(0).astype(int)
    else:
        steps = np.full(len(flat), squarings)
    out = np.empty_like(flat)
    eye = np.eye(a.shape[-1])
    for s in np.unique(steps):
        idx = steps == s
        x = flat[idx] / 2.0**s
        term = np.broadcast_to(eye, x.shape).copy()
        total = term.copy()
        for k in range(1, terms + 1):
            term = term @ x / k
            total += term
        for _ in range(s):
            total = total @ total
        out[idx] = total
    return out.reshape(a.shape)
