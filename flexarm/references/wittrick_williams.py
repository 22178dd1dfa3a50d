"""Exact natural frequencies of a planar frame by the Wittrick-Williams algorithm.

The frequencies are the roots of the exact dynamic stiffness ``K(omega)``
(:mod:`flexarm.references.frame_stiffness`). Wittrick and Williams (Q. J. Mech. Appl. Math.
24, 1971, 263-284) count those below a trial omega as ``J(omega) = J0(omega) + s{K(omega)}``:
``s{K}`` the negative eigenvalues of ``K(omega)``, ``J0`` the clamped-clamped member
frequencies below omega. Each root is bracketed by bisection on J and converged by Brent's
method on the eigenvalue that changes sign, so none is missed or counted twice; rigid-body
modes come out as ``omega = 0``. Timoshenko members use the transfer matrix of ``(v, psi, Q,
M)`` and are cut into pieces with no clamped-clamped frequency below omega (``J0 = 0``).
Roots are converged to :data:`RTOL`; the problem is conditioned to a few 1e-12 on mode 1.

>>> w = exact_frequencies(paper_manipulator(), n_modes=3)
>>> w.round(4).tolist()
[39.2578, 236.5276, 683.5415]
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np

from .. import _validate as check
from ..element_types import Element, EulerBernoulli, Grillage, Timoshenko, element_type
from ..mesh import Mesh, mesh_model
from ..model import Manipulator
from .errors import ReferenceSolverError
from .frame_stiffness import SPLIT, exact_frame, pole_distance, short_pieces, timoshenko_pieces
from .out_of_plane_exact import out_of_plane_frame, out_of_plane_pieces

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
#: Iteration cap of each root search: bisection steps on J per frequency (halving a bracket
#: through the whole range of floats, 2^-1074 to 2^1024, takes 2098), of the doubling that
#: brackets the highest frequency, and of Brent's method.
MAX_BISECTIONS = 2200
MAX_BRENT = 200
#: Bound on the work of one :func:`natural_frequencies`: the sum over the evaluations of
#: K(omega) of ``n^3`` (n its DOF, the cost of one dense eigenvalue count); about 30 s. The
#: paper's robot needs 5e4 for 6 modes, 200 Timoshenko modes (fine pieces) 8e10.
MAX_WORK = 3e11
#: :func:`exact_count_check` counts at ``omega (1 -+ COUNT_CHECK_RTOL)``.
COUNT_CHECK_RTOL = 1e-9


class _Budget:
    """Counts the work of a root search and raises once it exceeds :data:`MAX_WORK`."""

    def __init__(self, n_modes: int):
        self.n_modes, self.work, self.evaluations = n_modes, 0.0, 0

    def spend(self, frame, k: int) -> None:
        self.evaluations += 1
        self.work += float(frame.n_free) ** 3
        if self.work > MAX_WORK:
            raise ReferenceSolverError(
                f"the exact solver exceeded its work bound ({MAX_WORK:.0e}, "
                f"{self.evaluations} evaluations of K(omega) with up to {frame.n_free} DOF) "
                f"at mode {k} of {self.n_modes}: ask for fewer modes, or use method 'cholesky'"
            )


def natural_frequencies(frame, n_modes: int, rtol: float = RTOL) -> np.ndarray:
    """The ``n_modes`` lowest exact natural frequencies (rad/s) of ``frame``, ascending.

    ``frame`` is an :class:`~flexarm.references.frame_stiffness.ExactFrame`, or a function
    ``omega -> ExactFrame`` giving a frame valid up to omega (the Timoshenko pieces).
    Rigid-body modes (``frame.n_rigid``) are returned as 0; every other frequency is bracketed
    by bisection on the Wittrick-Williams count J and converged with Brent's method to
    ``rtol``. Every search is capped (:data:`MAX_BISECTIONS`, :data:`MAX_BRENT`) and the
    whole bounded (:data:`MAX_WORK`); exceeding a bound, or an overflow in K(omega), raises
    :class:`~flexarm.references.errors.ReferenceSolverError`.
    """
    frame_at = frame if callable(frame) else (lambda omega: frame)
    n_rigid = min(frame_at(0.0).n_rigid, n_modes)
    samples = {0.0: n_rigid}  # omega -> J(omega); J(0+) = number of rigid-body modes
    budget = _Budget(n_modes)

    def J(w, k):
        if w not in samples:
            f = frame_at(w)
            budget.spend(f, k)
            samples[w] = f.count(w)
        return samples[w]

    hi = frame_at(0.0).start_omega()
    for _ in range(MAX_BISECTIONS):
        if J(hi, n_modes) >= n_modes:
            break
        hi *= 2.0
    else:
        raise ReferenceSolverError(
            f"the exact solver found only {J(hi, n_modes)} natural frequencies below "
            f"{hi:.3g} rad/s, fewer than the {n_modes} requested; use method 'cholesky'"
        )
    omega = np.zeros(n_modes)
    for k in range(n_rigid + 1, n_modes + 1):
        omega[k - 1] = _converge(frame_at, k, J, samples, rtol, budget)
    counts = [samples[w] for w in sorted(samples)]
    if np.any(np.diff(counts) < 0):  # J must not decrease: round-off beat a sign count
        raise ReferenceSolverError(
            "the Wittrick-Williams count is not monotone in omega here (round-off near a "
            "pole of K): the exact solver cannot resolve this frame; use method 'cholesky'"
        )
    return omega


def _converge(frame_at, k, J, samples, rtol, budget):
    """The k-th frequency (1-based): bisection on J, then Brent's method where it is safe."""
    for _ in range(MAX_BISECTIONS):
        lo = max(w for w, j in samples.items() if j < k)
        hi = min(w for w, j in samples.items() if j >= k)
        if hi - lo <= rtol * hi:
            return 0.5 * (lo + hi)
        if hi - lo <= BRENT_BRACKET * hi:
            frame = frame_at(hi)  # valid on the whole bracket
            j0 = frame.clamped_count(lo)
            m = k - j0  # the m-th eigenvalue of K(omega) crosses zero at omega_k
            if j0 == frame.clamped_count(hi) and 1 <= m <= frame.n_free:
                root = _brent(frame, m, lo, hi, rtol, partial(budget.spend, frame, k))
                if root is not None:
                    return root
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:  # the bracket is two adjacent floats
            return mid
        J(mid, k)
    raise ReferenceSolverError(
        f"the exact solver's root search for mode {k} did not converge in {MAX_BISECTIONS} "
        f"bisection steps (bracket [{lo:.6g}, {hi:.6g}] rad/s); use method 'cholesky'"
    )


def _brent(frame, m, lo, hi, rtol, spend=lambda: None):
    """Root of the m-th eigenvalue of K(omega) in (lo, hi), or None if it has no sign change
    or Brent's method does not converge in :data:`MAX_BRENT` steps (bisection goes on).

    Between poles the eigenvalues of K(omega) decrease with omega (dK/d omega^2 is minus a
    kinetic-energy matrix), so the sign change in the bracket is the k-th frequency.
    """

    from scipy.optimize import brentq  # on first use: `import flexarm` stays light

    def f(w):
        spend()
        return frame.eigenvalues(w)[m - 1]

    try:
        f_lo, f_hi = f(lo), f(hi)
        if not (f_lo > 0.0 > f_hi):
            return None
        root, info = brentq(
            f,
            lo,
            hi,
            xtol=rtol * lo,
            rtol=max(rtol, 4 * np.finfo(float).eps),
            maxiter=MAX_BRENT,
            full_output=True,
            disp=False,
        )
    except FloatingPointError:  # Brent's step landed on a pole: bisection goes on
        return None
    return root if info.converged else None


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
    return _solution(element).frequencies(_mesh(model), n_modes, rtol)


def _euler_bernoulli_frequencies(
    mesh: Mesh, n_modes: int, rtol: float, build: Callable = exact_frame
) -> np.ndarray:
    """Euler-Bernoulli members cut at :data:`SPLIT_FRACTIONS`, re-solving any root found near
    a pole of the dynamic stiffness with the next cut; ``build(mesh, split)`` makes the frame
    (other members: the out-of-plane ones)."""
    omega, todo = None, np.ones(n_modes, dtype=bool)
    for split in SPLIT_FRACTIONS:
        frame = build(mesh, split)
        w = natural_frequencies(frame, n_modes, rtol)
        omega = w if omega is None else np.where(todo, w, omega)
        todo &= np.array([pole_distance(frame, x) < NEAR_POLE for x in w])
        if not todo.any():
            return omega
    raise ReferenceSolverError(
        f"modes {(np.flatnonzero(todo) + 1).tolist()} lie within {NEAR_POLE} of a pole of the "
        "dynamic stiffness for every cut in SPLIT_FRACTIONS: their values may be inaccurate; "
        "use method 'cholesky'"
    )


def exact_count_check(mesh: Mesh, omega, element: str = "euler-bernoulli") -> np.ndarray:
    """For each computed exact omega (ascending, rigid zeros included): 0.0 if the
    Wittrick-Williams count brackets it, else 1.0.

    The frequency of index k (0-based) must have at most k frequencies below
    ``omega_k (1 - COUNT_CHECK_RTOL)`` and at least k + 1 below ``omega_k (1 +
    COUNT_CHECK_RTOL)``; a zero must be one of the rigid-body modes (k below the count at half
    the lowest positive omega). J is counted independently of the root search, on the cut of
    :data:`SPLIT_FRACTIONS` farthest from a pole of K.

    >>> mesh = mesh_model(paper_manipulator(), nodes=9)
    >>> w = exact_frequencies(mesh, 3)
    >>> exact_count_check(mesh, w).tolist(), exact_count_check(mesh, w * 1.001).tolist()
    ([0.0, 0.0, 0.0], [1.0, 1.0, 1.0])
    """
    J = _solution(element).counter(mesh)
    omega = np.asarray(omega, dtype=float).ravel()
    positive = omega[omega > 0.0]
    # below every computed frequency, where -omega^2 M beats round-off
    probe = 0.5 * positive.min() if positive.size else 1e-3 * exact_frame(mesh, 1).start_omega()
    bad = np.zeros(len(omega))
    for k, w in enumerate(omega):
        if not np.isfinite(w) or w < 0.0:
            bad[k] = 1.0
        elif w == 0.0:
            bad[k] = float(not k < J(probe))
        else:
            below = J(w * (1.0 - COUNT_CHECK_RTOL))
            above = J(w * (1.0 + COUNT_CHECK_RTOL))
            bad[k] = float(not (below <= k < above))
    return bad


def eigenvalue_count(model, omega: float, element: str = "euler-bernoulli") -> int:
    """Wittrick-Williams J(omega): the number of natural frequencies strictly below omega.

    >>> eigenvalue_count(paper_manipulator(), 40.0), eigenvalue_count(paper_manipulator(), 39.0)
    (1, 0)
    >>> eigenvalue_count(paper_manipulator(), 39.255, element="timoshenko")
    1
    """
    omega = check.non_negative("omega", omega, "rad/s")
    return _solution(element).count(_mesh(model), omega)


def _euler_bernoulli_counter(mesh: Mesh, build: Callable = exact_frame):
    """J(omega) on the cut of :data:`SPLIT_FRACTIONS` farthest from a pole at omega."""
    frames = [build(mesh, split) for split in SPLIT_FRACTIONS]
    return lambda w: max(frames, key=lambda f: pole_distance(f, w)).count(w)


def _timoshenko_counter(mesh: Mesh):
    """J(omega) on pieces short enough to have no pole below omega."""
    pieces = timoshenko_pieces(mesh)
    return lambda w: pieces(w).count(w)


@dataclass(frozen=True)
class _ExactSolution:
    """How the exact solution of one kind of element finds and counts frequencies."""

    frequencies: Callable[[Mesh, int, float], np.ndarray]
    counter: Callable[[Mesh], Callable[[float], int]]
    count: Callable[[Mesh, float], int]
    #: ``mesh -> (omega -> frame without poles up to omega)`` for the mode shapes; None:
    #: :func:`~flexarm.references.frame_stiffness.short_pieces`.
    pieces: Callable[[Mesh], Callable] | None = None


#: The exact member solution of each kind of element (:mod:`flexarm.element_types`).
EXACT_SOLUTIONS: dict[type[Element], _ExactSolution] = {
    EulerBernoulli: _ExactSolution(
        _euler_bernoulli_frequencies,
        _euler_bernoulli_counter,
        lambda mesh, w: exact_frame(mesh).count(w),
    ),
    Timoshenko: _ExactSolution(  # short pieces: no poles below the frequencies sought
        lambda mesh, n, rtol: natural_frequencies(timoshenko_pieces(mesh), n, rtol),
        _timoshenko_counter,
        lambda mesh, w: timoshenko_pieces(mesh)(w).count(w),
    ),
    Grillage: _ExactSolution(  # out of the plane: bending and torsion, counted like EB
        partial(_euler_bernoulli_frequencies, build=out_of_plane_frame),
        partial(_euler_bernoulli_counter, build=out_of_plane_frame),
        lambda mesh, w: out_of_plane_frame(mesh).count(w),
        out_of_plane_pieces,
    ),
}


def _solution(element) -> _ExactSolution:
    kind = element_type(element)
    if type(kind) not in EXACT_SOLUTIONS:
        raise ReferenceSolverError(f"method 'exact' has no member solution for element {kind}")
    return EXACT_SOLUTIONS[type(kind)]


def mode_frames(mesh: Mesh, element: str = "euler-bernoulli"):
    """``omega -> frame without poles up to omega`` of ``mesh`` for the exact mode shapes of
    ``element``'s members (:func:`~flexarm.references.exact_modes.mode_shapes`)."""
    pieces = _solution(element).pieces
    return short_pieces(mesh, element) if pieces is None else pieces(mesh)


def _mesh(model) -> Mesh:
    """A Mesh as it is; a Manipulator with one element per arm; a Frame as its members say."""
    if isinstance(model, Mesh):
        return model
    if isinstance(model, Manipulator):
        return mesh_model(model, elements_per_arm=1)
    return mesh_model(model)


__all__ = [
    "BRENT_BRACKET",
    "COUNT_CHECK_RTOL",
    "MAX_BISECTIONS",
    "MAX_BRENT",
    "MAX_WORK",
    "NEAR_POLE",
    "RTOL",
    "SPLIT_FRACTIONS",
    "eigenvalue_count",
    "exact_count_check",
    "exact_frequencies",
    "mode_frames",
    "natural_frequencies",
]
