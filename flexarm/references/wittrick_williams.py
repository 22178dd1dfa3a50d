"""Exact natural frequencies of a planar frame by the Wittrick-Williams algorithm.

The frequencies are the roots of the exact dynamic stiffness ``K(omega)`` of the frame
(:mod:`flexarm.references.frame_stiffness`). The Wittrick-Williams algorithm (Wittrick and
Williams, Q. J. Mech. Appl. Math. 24, 1971, 263-284) counts them: the number of natural
frequencies below a trial omega is

    J(omega) = J0(omega) + s{K(omega)},

with ``s{K}`` the number of negative eigenvalues of the assembled ``K(omega)`` and ``J0`` the
number of natural frequencies below omega of the members with both ends clamped (the modes the
nodal DOF cannot see). Each frequency is bracketed by bisection on J, then converged with
Brent's method on the eigenvalue of ``K(omega)`` that changes sign there. No root is missed or
counted twice, multiple roots and roots at clamped-member frequencies included. Rigid-body
modes (pinned or free base, :func:`flexarm.mesh.rigid_body_count`) come out as ``omega = 0``.

Timoshenko members (``element="timoshenko"``) are solved exactly too, by the transfer matrix
of their state ``(v, psi, Q, M)``; each member is then cut into pieces short enough that none
has a clamped-clamped frequency below the trial omega (a rigorous bound), so that ``J0 = 0``
and no Timoshenko clamped-member count is needed.

Accuracy: the roots are converged to :data:`RTOL`, but the problem itself is conditioned to a
few 1e-12 on the lowest mode of the paper's robot (the axial entries of K are 1e4 times its
bending ones): two orientations of the same robot agree to 3e-12.

>>> w = exact_frequencies(paper_manipulator(), n_modes=3)
>>> w.round(4).tolist()
[39.2578, 236.5276, 683.5415]
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from .. import _validate as check
from ..elements import ELEMENTS
from ..mesh import Mesh, mesh_model
from ..model import Manipulator
from .frame_stiffness import SPLIT, exact_frame, pole_distance, timoshenko_pieces

#: Relative tolerance of the converged frequencies. The problem itself is conditioned to about
#: ``eps * (E A / L) / (omega^2 m)``: a few 1e-12 for the first mode of the paper's robot.
RTOL = 1e-13
#: Bisection on J stops and Brent's method takes over when the bracket is this narrow.
BRENT_BRACKET = 1e-2
#: Where each frame member is cut into exact pieces (fractions of its length), first choice
#: and fallbacks for roots that fall near a pole (see :func:`exact_frame`).
SPLIT_FRACTIONS = (SPLIT, (1.0 / np.pi,), (np.sqrt(5.0) - 2.0,))
#: A root whose lambda (or mu) lies within this relative distance of a piece's
#: clamped-clamped value is re-solved with the next cut.
NEAR_POLE = 1e-4


def natural_frequencies(frame, n_modes: int, rtol: float = RTOL) -> np.ndarray:
    """The ``n_modes`` lowest exact natural frequencies (rad/s) of ``frame``, ascending.

    ``frame`` is an :class:`~flexarm.references.frame_stiffness.ExactFrame`, or a function
    ``omega -> ExactFrame`` giving a frame valid up to omega (the Timoshenko pieces).
    Rigid-body modes (``frame.n_rigid``) are returned as 0; every other frequency is bracketed
    by bisection on the Wittrick-Williams count J and converged with Brent's method to
    ``rtol``.
    """
    frame_at = frame if callable(frame) else (lambda omega: frame)
    n_rigid = min(frame_at(0.0).n_rigid, n_modes)
    samples = {0.0: n_rigid}  # omega -> J(omega); J(0+) = number of rigid-body modes

    def J(w):
        if w not in samples:
            samples[w] = frame_at(w).count(w)
        return samples[w]

    hi = frame_at(0.0).start_omega()
    while J(hi) < n_modes:
        hi *= 2.0
    omega = np.zeros(n_modes)
    for k in range(n_rigid + 1, n_modes + 1):
        omega[k - 1] = _converge(frame_at, k, J, samples, rtol)
    counts = [samples[w] for w in sorted(samples)]
    if np.any(np.diff(counts) < 0):  # J must not decrease: round-off beat a sign count
        raise FloatingPointError(
            "the Wittrick-Williams count is not monotone in omega here (round-off near a pole "
            "of K); try another exact_frame(mesh, split=...)"
        )
    return omega


def _converge(frame_at, k, J, samples, rtol):
    """The k-th frequency (1-based): bisection on J, then Brent's method where it is safe."""
    while True:
        lo = max(w for w, j in samples.items() if j < k)
        hi = min(w for w, j in samples.items() if j >= k)
        if hi - lo <= rtol * hi:
            return 0.5 * (lo + hi)
        if hi - lo <= BRENT_BRACKET * hi:
            frame = frame_at(hi)  # valid on the whole bracket
            j0 = frame.clamped_count(lo)
            m = k - j0  # the m-th eigenvalue of K(omega) crosses zero at omega_k
            if j0 == frame.clamped_count(hi) and 1 <= m <= frame.n_free:
                root = _brent(frame, m, lo, hi, rtol)
                if root is not None:
                    return root
        J(0.5 * (lo + hi))


def _brent(frame, m, lo, hi, rtol):
    """Root of the m-th eigenvalue of K(omega) in (lo, hi), or None if it has no sign change.

    Between poles the eigenvalues of K(omega) decrease with omega (dK/d omega^2 is minus a
    kinetic-energy matrix), so the sign change in the bracket is the k-th frequency.
    """

    def f(w):
        return frame.eigenvalues(w)[m - 1]

    f_lo, f_hi = f(lo), f(hi)
    if not (f_lo > 0.0 > f_hi):
        return None
    return brentq(f, lo, hi, xtol=rtol * lo, rtol=max(rtol, 4 * np.finfo(float).eps), maxiter=200)


def exact_frequencies(
    model, n_modes: int = 6, rtol: float = RTOL, element: str = "euler-bernoulli"
) -> np.ndarray:
    """Exact natural frequencies (rad/s) of a Manipulator, Frame or Mesh.

    ``element`` "euler-bernoulli" (the default) or "timoshenko" (shear and rotary inertia,
    with each arm's ``poisson`` and ``shear_coefficient``).

    >>> robot = paper_manipulator(base="free")
    >>> w = exact_frequencies(robot, n_modes=4)
    >>> w[:3].tolist(), bool(w[3] > 0)
    ([0.0, 0.0, 0.0], True)
    >>> exact_frequencies(paper_manipulator(), 2, element="timoshenko").round(4).tolist()
    [39.2506, 236.2319]
    """
    n_modes = check.positive_int("n_modes", n_modes)
    check.choice("element", element, ELEMENTS)
    mesh = _mesh(model)
    if element == "timoshenko":  # short pieces: no poles below the frequencies sought
        return natural_frequencies(timoshenko_pieces(mesh), n_modes, rtol)
    omega, todo = None, np.ones(n_modes, dtype=bool)
    for split in SPLIT_FRACTIONS:
        frame = exact_frame(mesh, split)
        w = natural_frequencies(frame, n_modes, rtol)
        omega = w if omega is None else np.where(todo, w, omega)
        todo &= np.array([pole_distance(frame, x) < NEAR_POLE for x in w])
        if not todo.any():
            return omega
    raise FloatingPointError(
        f"modes {np.flatnonzero(todo) + 1} lie within {NEAR_POLE} of a pole of the dynamic "
        "stiffness for every cut in SPLIT_FRACTIONS: their values may be inaccurate"
    )


def eigenvalue_count(model, omega: float, element: str = "euler-bernoulli") -> int:
    """Wittrick-Williams J(omega): the number of natural frequencies strictly below omega.

    >>> eigenvalue_count(paper_manipulator(), 40.0), eigenvalue_count(paper_manipulator(), 39.0)
    (1, 0)
    >>> eigenvalue_count(paper_manipulator(), 39.255, element="timoshenko")
    1
    """
    omega = check.non_negative("omega", omega, "rad/s")
    check.choice("element", element, ELEMENTS)
    if element == "timoshenko":
        return timoshenko_pieces(_mesh(model))(omega).count(omega)
    return exact_frame(_mesh(model)).count(omega)


def _mesh(model) -> Mesh:
    """A Mesh as it is; a Manipulator with one element per arm; a Frame as its members say."""
    if isinstance(model, Mesh):
        return model
    if isinstance(model, Manipulator):
        return mesh_model(model, elements_per_arm=1)
    return mesh_model(model)
