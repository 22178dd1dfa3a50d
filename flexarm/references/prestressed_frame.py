"""The exact prestressed frame: members under static axial forces, in a frame that may turn.

Every member carries the static axial force N(s) of its loads, a polynomial of degree 2 at
most along it (given per member, from the static solution:
:mod:`~flexarm.references.prestressed_exact`), and the frame may turn steadily at Omega (spin
softening ``-Omega^2`` on every translational inertia). Each member is cut into pieces
solved exactly by their power series (:mod:`~flexarm.references.beam_column`), assembled
like the unstressed frame (:class:`~flexarm.references.frame_stiffness.ExactFrame`), and
its frequencies are counted and converged by the Wittrick-Williams algorithm
(:func:`~flexarm.references.wittrick_williams.natural_frequencies`).

J0, the count of the pieces' own clamped-clamped frequencies below omega, is made 0 by
construction rather than computed: the members are cut into equal pieces short enough that
``omega^2 + Omega^2`` stays below :data:`PIECE_RATIO` of a rigorous lower bound of every
piece's lowest clamped-clamped eigenvalue (Rayleigh's quotient with the piece's least axial
force, :func:`~flexarm.references.beam_column.clamped_bound`), as the Timoshenko solution does.
A Sturm count of a prestressed clamped member would need its own root search; the bound needs
none, keeps K(omega) free of poles on every bracket, and keeps the series short and
well-conditioned. The price is a few more DOF (two pieces per Table I arm at 3000 rad/s).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, fields, replace

import numpy as np

from ..mesh import Mesh
from .beam_column import NU_MAX, clamped_bound, piece_motion, prestressed_member_stiffness
from .errors import ReferenceSolverError
from .frame_stiffness import MAX_FRAME_DOF, ExactFrame, exact_frame
from .wittrick_williams import COUNT_CHECK_RTOL, RTOL, natural_frequencies

#: The pieces are cut so that ``omega^2 + Omega^2`` stays below this fraction of their
#: clamped-clamped bound.
PIECE_RATIO = 0.9


@dataclass(frozen=True, eq=False)
class PrestressedFrame(ExactFrame):
    """An :class:`ExactFrame` whose pieces carry the axial force ``tension @ (1, xi, xi^2)``
    (N, (n_members, 3), xi along each piece) and that turns at ``sqrt(spin2)`` rad/s;
    ``translational`` (n_free,) is the point mass on each free translational DOF."""

    tension: np.ndarray | None = None
    spin2: float = 0.0
    translational: np.ndarray | None = None

    def _props(self) -> tuple:
        return self.E, self.rho, self.area, self.inertia, self.length, self.tension

    def local_stiffness(self, omega: float) -> np.ndarray:
        E, rho, area, inertia, length, tension = self._props()
        lam = omega**2 + self.spin2
        return prestressed_member_stiffness(E, rho, area, inertia, length, tension, lam)

    def point_inertia(self, omega: float) -> np.ndarray:
        trans = self.mass if self.translational is None else self.translational
        return omega**2 * self.mass + self.spin2 * trans

    def bound(self) -> float:
        """Below this ``omega^2 + Omega^2`` no piece has a clamped-clamped mode."""
        E, rho, area, inertia, length, tension = self._props()
        return float(clamped_bound(E, rho, area, inertia, length, tension)[0].min())

    def clamped_count(self, omega: float) -> int:
        """J0 = 0: the pieces are shorter than any clamped-clamped mode at omega."""
        if omega**2 + self.spin2 >= self.bound():
            raise ValueError(f"prestressed pieces too long for omega = {omega!r}")
        return 0

    def piece_field(self, omega: float, p, xi, d):
        """Local (u, v, rotation) at fractions xi of pieces p from their end motions d."""
        E, rho, area, inertia, length, tension = (a[p] for a in self._props())
        lam = omega**2 + self.spin2
        return piece_motion(E, rho, area, inertia, length, tension, lam, xi, d)


def piece_tension(tension: np.ndarray, n: int) -> np.ndarray:
    """The axial force of the n equal pieces of each member, ``(n_members * n, 3)`` in the
    piece's xi, from the members' ``N = c0 + c1 t + c2 t^2`` (t = s / L, (n_members, 3))."""
    c = np.asarray(tension, dtype=float)
    j = np.arange(n, dtype=float)[None, :]
    c0, c1, c2 = (c[:, k : k + 1] for k in range(3))
    out = np.stack(
        [c0 + c1 * j / n + c2 * (j / n) ** 2, c1 / n + 2 * c2 * j / n**2, c2 / n**2 + 0 * j],
        axis=-1,
    )
    return out.reshape(-1, 3)


def prestressed_frame(mesh: Mesh, tension, spin2: float, n: int) -> PrestressedFrame:
    """The frame of ``mesh`` with every member cut into n equal prestressed pieces."""
    base = exact_frame(mesh, split=n)
    pm = mesh.point_masses.copy()
    pm[:, 1] = 0.0  # the same frame with translational point masses only
    trans = exact_frame(replace(mesh, point_masses=pm), split=n).mass
    props = {f.name: getattr(base, f.name) for f in fields(ExactFrame)}
    return PrestressedFrame(
        **props, tension=piece_tension(tension, n), spin2=float(spin2), translational=trans
    )


def prestressed_pieces(mesh: Mesh, tension, spin2: float = 0.0) -> Callable[[float], ExactFrame]:
    """``omega -> PrestressedFrame`` valid up to omega: the fewest equal pieces per member
    (the same for all) with ``omega^2 + Omega^2`` below :data:`PIECE_RATIO` of every piece's
    clamped bound and ``|N| l^2 / EI`` within :data:`~flexarm.references.beam_column.NU_MAX`."""
    frames: dict[int, PrestressedFrame] = {}
    n_members = len(np.unique(mesh.member))
    most = max(1, MAX_FRAME_DOF // (3 * n_members))

    def frame(n):
        if n not in frames:
            frames[n] = prestressed_frame(mesh, tension, spin2, n)
        return frames[n]

    def fits(f, omega):
        bound, nu = clamped_bound(*f._props()[:5], f.tension)
        need = omega**2 + spin2
        return bool(need < PIECE_RATIO * bound.min() and nu.max() <= NU_MAX), bound.min(), need

    def frame_at(omega):
        n = 1
        while True:
            ok, bound, need = fits(frame(n), omega)
            if ok:
                return frames[n]
            grow = n * np.sqrt(need / (PIECE_RATIO * bound)) if bound > 0 else 2 * n
            n = max(n + 1, int(np.ceil(min(grow, 2.0 * most))))
            if n > most:
                raise ReferenceSolverError(
                    f"the exact prestressed solution at omega = {omega:.3g} rad/s needs more "
                    f"than {most} pieces per member ({MAX_FRAME_DOF} DOF): ask for fewer "
                    "modes, or use method 'cholesky'"
                )

    return frame_at


def prestressed_frequencies(
    mesh: Mesh, tension, spin2: float = 0.0, n_modes: int = 6, rtol: float = RTOL
) -> tuple[np.ndarray, Callable[[float], ExactFrame]]:
    """The ``n_modes`` lowest exact frequencies (rad/s) of the prestressed frame, and its
    ``frame_at``. The count just above 0 must be the rigid-body count: an extra negative
    eigenvalue of K(0+) is a buckled (or, turning, a centrifugally unstable) frame."""
    frame_at = prestressed_pieces(mesh, tension, spin2)
    f0 = frame_at(0.0)
    probe = 1e-6 * f0.start_omega()
    if frame_at(probe).count(probe) != f0.n_rigid:
        raise ValueError(
            "gravity/base_rate/loads: the exact prestressed stiffness K(0) is not positive "
            "definite: the prestress buckles the model"
        )
    return natural_frequencies(frame_at, n_modes, rtol), frame_at


def prestressed_count_check(frame_at, omega) -> np.ndarray:
    """For each computed omega (ascending, elastic): 0.0 if the Wittrick-Williams count
    brackets it at ``omega (1 -+ COUNT_CHECK_RTOL)``, else 1.0."""
    omega = np.asarray(omega, dtype=float).ravel()
    bad = np.zeros(len(omega))
    for k, w in enumerate(omega):
        if not (np.isfinite(w) and w > 0.0):
            bad[k] = 1.0
            continue
        lo, hi = w * (1.0 - COUNT_CHECK_RTOL), w * (1.0 + COUNT_CHECK_RTOL)
        f = frame_at(hi)
        bad[k] = float(not (f.count(lo) <= k < f.count(hi)))
    return bad


__all__ = [
    "PIECE_RATIO",
    "PrestressedFrame",
    "piece_tension",
    "prestressed_count_check",
    "prestressed_frame",
    "prestressed_frequencies",
    "prestressed_pieces",
]
