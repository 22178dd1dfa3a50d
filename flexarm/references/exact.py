"""Exact natural frequencies of a planar frame: dynamic stiffness and Wittrick-Williams.

Every frame member is solved exactly, whatever the mesh (one member, or a few exact pieces of
it, see :func:`exact_frame`, never the mesh's elements): the axial bar
(``E A u'' = -rho A omega^2 u``) and the Bernoulli-Euler beam (``E I v'''' = rho A omega^2 v``)
are solved in closed form, which gives the member's dynamic stiffness ``D(omega)``: the end
forces of a harmonic motion of amplitude q, ``f = D(omega) q``, transcendental in omega. It is
rotated to global axes with ``T(beta)`` (Eq. 9) and assembled over the frame nodes like the FEM
(Eq. 4); point masses and rotary inertias add ``-omega^2 m`` on the diagonal, supports remove
their DOF. Its natural frequencies are the roots of ``K(omega) q = 0``.

They are found by the Wittrick-Williams algorithm (Wittrick and Williams, Q. J. Mech. Appl.
Math. 24, 1971, 263-284): the number of natural frequencies below a trial omega is

    J(omega) = J0(omega) + s{K(omega)},

with ``s{K}`` the number of negative eigenvalues of the assembled ``K(omega)`` and ``J0`` the
number of natural frequencies below omega of the members with both ends clamped (the modes the
nodal DOF cannot see). Each frequency is bracketed by bisection on J, then converged with
Brent's method on the eigenvalue of ``K(omega)`` that changes sign there. No root is missed or
counted twice, multiple roots and roots at clamped-member frequencies included. Rigid-body
modes (pinned or free base) are the null space of the static ``K(0)`` and come out as
``omega = 0``.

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

import warnings
from dataclasses import dataclass
from math import factorial

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from .. import _validate as check
from ..elements import rotation, to_global
from ..mesh import Mesh, mesh_model
from ..model import Manipulator

#: Relative tolerance of the converged frequencies. The problem itself is conditioned to about
#: ``eps * (E A / L) / (omega^2 m)``: a few 1e-12 for the first mode of the paper's robot.
RTOL = 1e-13
#: Below this lambda = beta L the bending functions use their power series (no cancellation).
SERIES_BELOW = 1.5
#: A scaled static stiffness eigenvalue below this fraction of the largest is a rigid-body mode.
RIGID_RTOL = 1e-10
#: Bisection on J stops and Brent's method takes over when the bracket is this narrow.
BRENT_BRACKET = 1e-2

#: Where each frame member is cut into exact pieces (fractions of its length), first choice
#: and fallbacks for roots that fall near a pole (see :func:`exact_frame`).
SPLIT_FRACTIONS = ((2.0 - np.sqrt(2.0),), (1.0 / np.pi,), (np.sqrt(5.0) - 2.0,))
SPLIT = SPLIT_FRACTIONS[0]
#: A root whose lambda (or mu) lies within this relative distance of a piece's
#: clamped-clamped value is re-solved with the next cut.
NEAR_POLE = 1e-4
_CC_ROOTS = np.array(
    [4.730040744862704, 7.853204624095838, 10.99560783800167, 14.13716549125746]
)  # cos(lambda) cosh(lambda) = 1; beyond, (n + 1/2) pi to within 1e-9

_TERMS = 12
_AX, _BEND = np.array([0, 3]), np.array([1, 2, 4, 5])
_K = np.arange(_TERMS)
_A = (-4.0) ** _K  # alternating coefficients of the products cos cosh, sin cosh, ...
_F = np.array([1.0 / factorial(n) for n in range(4 * _TERMS + 8)])


# --------------------------------------------------------------------------- one member


def axial_dynamic_stiffness(E, rho, area, length, omega):
    """Exact dynamic stiffness of the axial bar, shape (..., 2, 2) on (u1, u2).

    With ``mu = omega L sqrt(rho / E)``: ``(E A / L) mu / sin(mu) [[cos mu, -1], [-1, cos mu]]``;
    it tends to the static ``E A / L [[1, -1], [-1, 1]]`` as omega -> 0 and has poles at the
    clamped-clamped bar frequencies ``mu = n pi``.

    >>> d = axial_dynamic_stiffness(71e9, 2710.0, 0.0012, 1.0, 0.0)
    >>> bool(np.allclose(d, 71e9 * 0.0012 * np.array([[1, -1], [-1, 1]])))
    True
    """
    E, rho, area, length, omega = np.broadcast_arrays(
        *map(np.asarray, (E, rho, area, length, omega))
    )
    mu = omega * length * np.sqrt(rho / E)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = 1.0 / np.sinc(mu / np.pi)  # mu / sin(mu), 1 at mu = 0
    k = E * area / length
    d = np.empty((*mu.shape, 2, 2))
    d[..., 0, 0] = d[..., 1, 1] = k * ratio * np.cos(mu)
    d[..., 0, 1] = d[..., 1, 0] = -k * ratio
    return d


def bending_dynamic_stiffness(E, rho, area, inertia, length, omega):
    """Exact dynamic stiffness of the Bernoulli-Euler beam, shape (..., 4, 4) on (v1 t1 v2 t2).

    With ``lambda = L (rho A omega^2 / (E I))^(1/4)``, ``c, s = cos, sin(lambda)``,
    ``C, S = cosh, sinh(lambda)`` and ``Delta = 1 - c C`` (e.g. Banerjee, J. Sound Vib. 1997;
    Howson, Comput. Struct. 1979), in the sign convention of Eq. 2::

        F1 = EI/L^3 lambda^3 (s C + c S) / Delta     F2 = EI/L^2 lambda^2 s S / Delta
        F3 = -EI/L^3 lambda^3 (s + S) / Delta        F4 = EI/L^2 lambda^2 (C - c) / Delta
        F5 = EI/L lambda (s C - c S) / Delta         F6 = EI/L lambda (S - s) / Delta

        D = [[F1, F2, F3, F4], [F2, F5, -F4, F6], [F3, -F4, F1, -F2], [F4, F6, -F2, F5]]

    Small lambda uses the power series of the six functions (no cancellation in Delta), large
    lambda their forms divided by cosh (no overflow). At omega = 0 this is the bending block of
    Eq. 2 (12, 6L, 4L^2, 2L^2 times EI/L^3).

    >>> d = bending_dynamic_stiffness(71e9, 2710.0, 0.0012, 9e-8, 1.0, 0.0)
    >>> (d / (71e9 * 9e-8)).round(9)[0].tolist()
    [12.0, 6.0, -12.0, 6.0]
    """
    E, rho, area, inertia, length, omega = np.broadcast_arrays(
        *map(np.asarray, (E, rho, area, inertia, length, omega))
    )
    lam = length * np.sqrt(np.sqrt(rho * area * omega**2 / (E * inertia)))
    flat = lam.ravel()
    small = flat < SERIES_BELOW
    f = np.empty((6, flat.size))
    f[:, small] = _bending_series(flat[small])
    f[:, ~small] = _bending_closed(flat[~small])
    f = f.reshape(6, *lam.shape)
    ei = E * inertia
    F1, F3 = ei / length**3 * f[0], ei / length**3 * f[2]
    F2, F4 = ei / length**2 * f[1], ei / length**2 * f[3]
    F5, F6 = ei / length * f[4], ei / length * f[5]
    rows = [[F1, F2, F3, F4], [F2, F5, -F4, F6], [F3, -F4, F1, -F2], [F4, F6, -F2, F5]]
    return np.moveaxis(np.array(rows), (0, 1), (-2, -1))


def _bending_series(lam):
    """The six ``F * L^k / EI`` of :func:`bending_dynamic_stiffness` from power series.

    In ``y = lambda^4``: ``1 - cC = lambda^4 4 sum (-4)^k y^k / (4k + 4)!``,
    ``sC + cS = 2 lambda sum (-4)^k y^k / (4k + 1)!``, ``sS = lambda^2 2 sum (-4)^k y^k /
    (4k + 2)!``, ``s + S = 2 lambda sum y^k / (4k + 1)!``, ``C - c = 2 lambda^2 sum y^k /
    (4k + 2)!``, ``sC - cS = 4 lambda^3 sum (-4)^k y^k / (4k + 3)!``, ``S - s = 2 lambda^3 sum
    y^k / (4k + 3)!``; the powers of lambda cancel in the ratios.
    """
    y = lam[..., None] ** 4
    powers = y**_K
    fac = lambda n: _F[4 * _K + n]  # noqa: E731  1 / (4k + n)!
    d = 4.0 * (powers * _A * fac(4)).sum(-1)
    p1 = 2.0 * (powers * _A * fac(1)).sum(-1)
    p2 = 2.0 * (powers * _A * fac(2)).sum(-1)
    p3 = 2.0 * (powers * fac(1)).sum(-1)
    p4 = 2.0 * (powers * fac(2)).sum(-1)
    p5 = 4.0 * (powers * _A * fac(3)).sum(-1)
    p6 = 2.0 * (powers * fac(3)).sum(-1)
    return np.array([p1, p2, -p3, p4, p5, p6]) / d


def _bending_closed(lam):
    """The six ``F * L^k / EI`` from the closed forms divided by cosh (t = tanh, e = sech)."""
    s, c = np.sin(lam), np.cos(lam)
    x = np.exp(-lam)
    t = (1.0 - x * x) / (1.0 + x * x)
    e = 2.0 * x / (1.0 + x * x)
    with np.errstate(divide="ignore", invalid="ignore"):
        den = 1.0 / (e - c)  # (1 - c C) / C
    return np.array(
        [
            lam**3 * (s + c * t) * den,
            lam**2 * s * t * den,
            -(lam**3) * (s * e + t) * den,
            lam**2 * (1.0 - c * e) * den,
            lam * (s - c * t) * den,
            lam * (t - s * e) * den,
        ]
    )


def member_dynamic_stiffness(E, rho, area, inertia, length, omega):
    """Exact dynamic stiffness of the Euler-Bernoulli frame member in local axes, (..., 6, 6).

    Local DOF order ``(u1, v1, theta1, u2, v2, theta2)`` as in Eq. 2; for small omega it is
    ``Ke - omega^2 Me + O(omega^4)`` with the Ke, Me of Eq. 2-3.

    >>> d = member_dynamic_stiffness(71e9, 2710.0, 0.0012, 9e-8, 1.0, 100.0)
    >>> d.shape, bool(np.allclose(d, d.T))
    ((6, 6), True)
    """
    a = axial_dynamic_stiffness(E, rho, area, length, omega)
    b = bending_dynamic_stiffness(E, rho, area, inertia, length, omega)
    d = np.zeros((*a.shape[:-2], 6, 6))
    ax, bend = np.array([0, 3]), np.array([1, 2, 4, 5])
    d[..., ax[:, None], ax[None, :]] = a
    d[..., bend[:, None], bend[None, :]] = b
    return d


def timoshenko_bending_dynamic_stiffness(E, shear, rho, area, inertia, length, omega):
    """Exact dynamic stiffness of the Timoshenko beam, shape (..., 4, 4) on (v1 psi1 v2 psi2).

    ``shear`` is kappa G S. The state ``(v, psi, Q, M)`` with ``Q = kappa G S (v' - psi)`` and
    ``M = E I psi'`` obeys ``v' = psi + Q / (kappa G S)``, ``psi' = M / (E I)``,
    ``Q' = -rho S omega^2 v``, ``M' = -Q - rho I omega^2 psi``; in units of the member
    (``v / L``, ``Q L^2 / EI``, ``M L / EI``) its coefficients are ``phi / 12``,
    ``lambda^4`` and ``rho I omega^2 L^2 / (E I)``, and the transfer matrix over the member is
    their matrix exponential, accurate for the short pieces this module uses (lambda below
    the clamped-clamped value). The end forces are ``(-Q, -M)`` at x = 0 and ``(Q, M)`` at L.
    At omega = 0 this is the element of :func:`flexarm.elements.timoshenko_stiffness`, and
    ``-dD/d omega^2`` there is its consistent mass (tests check both).
    """
    E, shear, rho, area, inertia, length, omega = np.broadcast_arrays(
        *map(np.asarray, (E, shear, rho, area, inertia, length, omega))
    )
    ei, L = E * inertia, length
    a = np.zeros((*L.shape, 4, 4))
    a[..., 0, 1] = 1.0
    a[..., 0, 2] = ei / (shear * L**2)  # phi / 12
    a[..., 1, 3] = 1.0
    a[..., 2, 0] = -rho * area * omega**2 * L**4 / ei  # -lambda^4
    a[..., 3, 1] = -rho * inertia * omega**2 * L**2 / ei
    a[..., 3, 2] = -1.0
    t = _expm(a)
    t_dd, t_ds, t_sd, t_ss = t[..., :2, :2], t[..., :2, 2:], t[..., 2:, :2], t[..., 2:, 2:]
    eye = np.broadcast_to(np.eye(2), t_dd.shape)
    x = np.linalg.solve(t_ds, np.concatenate([-t_dd, eye], axis=-1))  # s(0) from (d0, dL)
    y = np.concatenate([t_sd, np.zeros_like(t_sd)], axis=-1) + t_ss @ x  # s(L)
    d = np.concatenate([-x, y], axis=-2)  # rows (Q1 M1 Q2 M2), columns (v1 psi1 v2 psi2)
    force = np.stack([ei / L**2, ei / L, ei / L**2, ei / L], axis=-1)
    disp = np.stack([1.0 / L, np.ones_like(L), 1.0 / L, np.ones_like(L)], axis=-1)
    return force[..., :, None] * d * disp[..., None, :]


def _expm(a: np.ndarray) -> np.ndarray:
    """Matrix exponential of a stack of small matrices: scaling to norm 1/4, an 18-term Taylor
    series (truncation below 1e-24) and squaring, each matrix with its own number of
    squarings (scipy's Pade version is ~100 times slower on stacks of 4 x 4)."""
    a = np.asarray(a, dtype=float)
    flat = a.reshape(-1, *a.shape[-2:])
    norm = np.abs(flat).sum(axis=-1).max(axis=-1)
    squarings = np.ceil(np.log2(np.maximum(norm, 1e-300) / 0.25)).clip(0).astype(int)
    out = np.empty_like(flat)
    eye = np.eye(a.shape[-1])
    for s in np.unique(squarings):
        idx = squarings == s
        x = flat[idx] / 2.0**s
        term = np.broadcast_to(eye, x.shape).copy()
        total = term.copy()
        for k in range(1, 19):
            term = term @ x / k
            total += term
        for _ in range(s):
            total = total @ total
        out[idx] = total
    return out.reshape(a.shape)


def timoshenko_clamped_bound(E, shear, rho, area, inertia, length):
    """A lower bound (rad/s) on the first clamped-clamped frequency of a Timoshenko member.

    With both ends fixed, ``int v^2 <= (L/pi)^2 int v'^2`` (Wirtinger) and ``v' = gamma + psi``
    bound the kinetic by the strain energy term by term:
    ``omega_1^2 >= min(kappa G S pi^2 / (2 rho S L^2), E I pi^4 / (2 rho S L^4 + rho I pi^2
    L^2))``, and the bar's is ``pi sqrt(E / rho) / L``. Below it the member contributes
    nothing to J0, which this module's Timoshenko solution relies on.
    """
    L2 = np.asarray(length) ** 2
    shear_bound = shear * np.pi**2 / (2.0 * rho * area * L2)
    bend_bound = (
        E * inertia * np.pi**4 / (2.0 * rho * area * L2**2 + rho * inertia * np.pi**2 * L2)
    )
    axial = np.pi**2 * E / (rho * L2)
    return np.sqrt(np.minimum(np.minimum(shear_bound, bend_bound), axial))


def clamped_axial_count(E, rho, length, omega):
    """Number of natural frequencies of the clamped-clamped bar below omega.

    Its frequencies are ``n pi sqrt(E / rho) / L`` (n = 1, 2, ...), so the count is
    ``floor(mu / pi)`` with ``mu = omega L sqrt(rho / E)``.

    >>> int(clamped_axial_count(71e9, 2710.0, 1.0, 2.0 * np.pi * np.sqrt(71e9 / 2710.0) + 1))
    2
    """
    mu = np.asarray(omega) * np.asarray(length) * np.sqrt(np.asarray(rho) / np.asarray(E))
    return np.floor(mu / np.pi).astype(int)


def clamped_bending_count(E, rho, area, inertia, length, omega):
    """Number of natural frequencies of the clamped-clamped Bernoulli-Euler beam below omega.

    Williams and Wittrick (Int. J. Mech. Sci. 12, 1970, 781-791):
    ``j = i - (1 - (-1)^i sgn(1 - cos(lambda) cosh(lambda))) / 2`` with ``i = floor(lambda /
    pi)``; the roots of ``cos(lambda) cosh(lambda) = 1`` are 4.7300, 7.8532, 10.9956, ...

    >>> [int(clamped_bending_count(1.0, 1.0, 1.0, 1.0, 1.0, x**2)) for x in (4.7, 4.8, 7.9)]
    [0, 1, 2]
    """
    E, rho, area, inertia, length, omega = np.broadcast_arrays(
        *map(np.asarray, (E, rho, area, inertia, length, omega))
    )
    lam = length * np.sqrt(np.sqrt(rho * area * omega**2 / (E * inertia)))
    i = np.floor(lam / np.pi).astype(int)
    # sign of 1 - c C, i.e. of sech(lambda) - cos(lambda); positive for small lambda
    x = np.exp(-lam)
    sign = np.where((lam < SERIES_BELOW) | (2.0 * x / (1.0 + x * x) - np.cos(lam) > 0), 1, -1)
    return i - (1 - (1 - 2 * (i % 2)) * sign) // 2


# --------------------------------------------------------------------------- the frame


@dataclass(frozen=True, eq=False)
class ExactFrame:
    """The frame of a mesh with one exact member per frame member.

    Nodes are the mesh nodes that end a member or belong to none; ``dofs`` (n_members, 6) are
    the member DOF in the numbering of the free DOF (-1 where a support fixes the DOF).
    """

    E: np.ndarray
    rho: np.ndarray
    area: np.ndarray
    inertia: np.ndarray
    length: np.ndarray
    beta: np.ndarray
    dofs: np.ndarray
    mass: np.ndarray  # (n_free,) point mass or rotary inertia on each free DOF
    scale: np.ndarray  # (n_free,) 1 / sqrt(static diagonal): inertia-preserving scaling
    shear: np.ndarray | None = None  # kappa G S of each piece (Timoshenko), None: Euler-Bernoulli

    @property
    def n_free(self) -> int:
        return len(self.mass)

    @property
    def n_members(self) -> int:
        return len(self.length)

    def stiffness(self, omega: float) -> np.ndarray:
        """The assembled, scaled dynamic stiffness ``S K(omega) S`` of the free DOF (dense).

        The constant positive diagonal scaling S changes no eigenvalue sign (Sylvester's law of
        inertia) and balances translations against rotations.
        """
        if self.shear is None:
            local = member_dynamic_stiffness(
                self.E, self.rho, self.area, self.inertia, self.length, omega
            )
        else:
            local = np.zeros((self.n_members, 6, 6))
            local[:, _AX[:, None], _AX[None, :]] = axial_dynamic_stiffness(
                self.E, self.rho, self.area, self.length, omega
            )
            local[:, _BEND[:, None], _BEND[None, :]] = timoshenko_bending_dynamic_stiffness(
                self.E, self.shear, self.rho, self.area, self.inertia, self.length, omega
            )
        d = to_global(local, self.beta)
        K = np.zeros((self.n_free + 1, self.n_free + 1))  # the last row/column collects fixed DOF
        idx = np.where(self.dofs < 0, self.n_free, self.dofs)
        np.add.at(K, (idx[:, :, None], idx[:, None, :]), d)
        K = K[:-1, :-1]
        K[np.diag_indices(self.n_free)] -= omega**2 * self.mass
        return self.scale[:, None] * K * self.scale[None, :]

    def clamped_count(self, omega: float) -> int:
        """J0: natural frequencies below omega of all members with both ends clamped."""
        if self.shear is not None:  # Timoshenko pieces are cut short enough for J0 = 0
            bound = timoshenko_clamped_bound(
                self.E, self.shear, self.rho, self.area, self.inertia, self.length
            )
            if omega >= bound.min():
                raise ValueError(f"Timoshenko pieces too long for omega = {omega!r}")
            return 0
        axial = clamped_axial_count(self.E, self.rho, self.length, omega)
        bending = clamped_bending_count(
            self.E, self.rho, self.area, self.inertia, self.length, omega
        )
        return int(axial.sum() + bending.sum())

    def eigenvalues(self, omega: float) -> np.ndarray:
        """Ascending eigenvalues of the scaled ``K(omega)``."""
        if self.n_free == 0:
            return np.zeros(0)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            K = self.stiffness(omega)
        if not np.isfinite(K).all():
            raise FloatingPointError(f"omega = {omega!r} is a pole of the dynamic stiffness")
        return np.linalg.eigvalsh(K)

    def count(self, omega: float) -> int:
        """Wittrick-Williams ``J(omega) = J0(omega) + s{K(omega)}``: frequencies below omega.

        At a pole of K (a clamped-member frequency, where ``K`` is not finite) both terms are
        taken at the next representable omega above it.
        """
        if omega <= 0.0:
            return 0
        while True:
            try:
                negative = int((self.eigenvalues(omega) < 0.0).sum())
            except FloatingPointError:
                omega = np.nextafter(omega, np.inf)
                continue
            return self.clamped_count(omega) + negative

    def rigid_modes(self) -> int:
        """Number of zero frequencies: the dimension of the null space of the static K(0)."""
        if self.n_free == 0:
            return 0
        ev = np.linalg.eigvalsh(self.stiffness(0.0))
        return int((ev <= RIGID_RTOL * max(ev.max(), 1.0)).sum())


def exact_frame(mesh: Mesh, split=SPLIT, element: str = "euler-bernoulli") -> ExactFrame:
    """Group the elements of ``mesh`` into its frame members, each cut into exact pieces.

    ``element`` "timoshenko" gives Timoshenko pieces (shear ``kappa G S`` with
    ``G = E / (2 (1 + nu))`` and the rotary inertia ``rho I``), which must then be cut short
    enough for the frequencies sought (see :func:`timoshenko_pieces`).

    ``split`` is the number of equal pieces per member (int), or the fractions of the member
    length at which to cut it (a sequence in (0, 1)). Cutting changes no frequency (the dynamic
    stiffness is exact) but moves the poles of K(omega), the pieces' clamped-clamped
    frequencies. A root very close to a pole is computed inaccurately, because the huge entries
    of K near the pole drown the small eigenvalue that counts the root, and the close calls are
    structural: the high modes of a member with a free or clamped far end come within about
    ``2 sech(lambda)`` of its own clamped-clamped frequencies (cantilever ``(n - 1/2) pi``,
    clamped beam ``(n + 1/2) pi``), and a pinned-pinned member's ``n pi`` hits the poles of its
    halves. :data:`SPLIT_FRACTIONS` cut at irrational fractions, and
    :func:`exact_frequencies` re-solves any root found near a pole with the next one.
    """
    cuts = _cuts(split)
    split = len(cuts) - 1  # pieces per member
    members = np.unique(mesh.member)
    first, last = [], []
    for k in members:
        idx = np.flatnonzero(mesh.member == k)
        chain = mesh.connectivity[idx]
        if not np.array_equal(chain[1:, 0], chain[:-1, 1]):
            raise ValueError(f"the elements of member {k} do not form a chain from end to end")
        first.append(idx[0])
        last.append(idx[-1])
    first, last = np.array(first), np.array(last)
    ends = np.column_stack([mesh.connectivity[first, 0], mesh.connectivity[last, 1]])
    span = mesh.coords[ends[:, 1]] - mesh.coords[ends[:, 0]]  # from the frame nodes: the
    # member's length and angle do not depend on how finely the mesh divides it
    in_element = np.zeros(mesh.n_nodes, dtype=bool)
    in_element[mesh.connectivity.ravel()] = True
    keep = np.zeros(mesh.n_nodes, dtype=bool)
    keep[ends.ravel()] = True
    keep |= ~in_element
    interior = np.flatnonzero(~keep)
    fixed = mesh.fixed.reshape(-1, 3)
    if fixed[interior].any() or mesh.point_masses[interior].any():
        raise ValueError("supports and point masses must sit on frame nodes (member ends)")

    kept_dofs = (3 * np.flatnonzero(keep)[:, None] + np.arange(3)).ravel()
    free = ~mesh.fixed[kept_dofs]
    n_node_free = int(free.sum())
    number = np.full(mesh.n_dof, -1)
    number[kept_dofs[free]] = np.arange(n_node_free)
    end_dofs = number[3 * ends[:, :, None] + np.arange(3)]  # (n_members, 2, 3)
    # split - 1 new free nodes inside every member, numbered after the frame nodes' DOF
    n_m = len(members)
    inner = n_node_free + 3 * np.arange(n_m * (split - 1)).reshape(n_m, split - 1, 1)
    chain = np.concatenate([end_dofs[:, :1], inner + np.arange(3), end_dofs[:, 1:]], axis=1)
    dofs = np.concatenate([chain[:, :-1], chain[:, 1:]], axis=2).reshape(-1, 6)
    pm = mesh.point_masses
    mass = np.column_stack([pm[:, 0], pm[:, 0], pm[:, 1]]).ravel()[kept_dofs[free]]
    mass = np.concatenate([mass, np.zeros(3 * n_m * (split - 1))])

    def each(a):
        return np.repeat(a, split)

    length = np.hypot(span[:, 0], span[:, 1])
    props = dict(
        E=each(mesh.E[first]),
        rho=each(mesh.rho[first]),
        area=each(mesh.area[first]),
        inertia=each(mesh.inertia[first]),
        length=(length[:, None] * np.diff(cuts)[None, :]).ravel(),
        beta=each(np.arctan2(span[:, 1], span[:, 0])),
        dofs=dofs,
        mass=mass,
    )
    check.choice("element", element, ("euler-bernoulli", "timoshenko"))
    if element == "timoshenko":
        G = mesh.E[first] / (2.0 * (1.0 + mesh.poisson[first]))
        props["shear"] = each(mesh.kappa[first] * G * mesh.area[first])
    unscaled = ExactFrame(**props, scale=np.ones(len(mass)))
    diag = np.diag(unscaled.stiffness(0.0))
    if ((diag <= 0.0) & (mass <= 0.0)).any():
        raise ValueError("a free DOF has neither stiffness nor mass: the frame is degenerate")
    scale = np.where(diag > 0.0, 1.0 / np.sqrt(np.where(diag > 0.0, diag, 1.0)), 1.0)
    return ExactFrame(**props, scale=scale)


def _cuts(split) -> np.ndarray:
    """Cut points 0 < ... < 1 of a member, from a number of equal pieces or fractions."""
    if isinstance(split, int | np.integer) and not isinstance(split, bool):
        n = check.positive_int("split", split)
        return np.linspace(0.0, 1.0, n + 1)
    f = np.sort(np.asarray(split, dtype=float).ravel())
    if f.size and not ((f > 0.0) & (f < 1.0)).all():
        raise ValueError(f"split fractions must lie in (0, 1), got {split!r}")
    return np.concatenate([[0.0], f, [1.0]])


def pole_distance(frame: ExactFrame, omega: float) -> float:
    """Smallest relative distance, in lambda (bending) or mu (axial), from omega to a
    clamped-clamped frequency of one of the frame's pieces (the poles of K)."""
    if omega <= 0.0:
        return np.inf
    lam = frame.length * np.sqrt(
        np.sqrt(frame.rho * frame.area * omega**2 / (frame.E * frame.inertia))
    )
    mu = omega * frame.length * np.sqrt(frame.rho / frame.E)
    high = (np.floor(lam / np.pi - 0.5) + 0.5) * np.pi
    poles = np.concatenate(
        [np.broadcast_to(_CC_ROOTS, (len(lam), 4)), high[:, None], high[:, None] + np.pi], axis=1
    )
    d_bend = np.min(np.abs(poles - lam[:, None]), axis=1) / lam
    m = np.maximum(np.round(mu / np.pi), 1.0) * np.pi
    d_axial = np.abs(mu - m) / m
    return float(min(d_bend.min(), d_axial.min()))


# --------------------------------------------------------------------------- the roots


def natural_frequencies(frame, n_modes: int, rtol: float = RTOL) -> np.ndarray:
    """The ``n_modes`` lowest exact natural frequencies (rad/s) of ``frame``, ascending.

    ``frame`` is an :class:`ExactFrame`, or a function ``omega -> ExactFrame`` giving a frame
    valid up to omega (the Timoshenko pieces). Rigid-body modes are returned as 0; every other
    frequency is bracketed by bisection on the Wittrick-Williams count J and converged with
    Brent's method to ``rtol``.
    """
    frame_at = frame if callable(frame) else (lambda omega: frame)
    n_rigid = min(frame_at(0.0).rigid_modes(), n_modes)
    samples = {0.0: n_rigid}  # omega -> J(omega); J(0+) = number of rigid-body modes

    def J(w):
        if w not in samples:
            samples[w] = frame_at(w).count(w)
        return samples[w]

    hi = _start_omega(frame_at(0.0))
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


def short_pieces(mesh: Mesh, element: str = "euler-bernoulli"):
    """``omega -> ExactFrame``, every member cut into equal pieces short enough that
    ``omega / 0.9`` stays below the first clamped-clamped frequency of every piece (exact for
    Euler-Bernoulli, :func:`timoshenko_clamped_bound` for Timoshenko): then J0 = 0 and K(omega)
    has no pole up to omega. The Timoshenko solution relies on it (no Timoshenko clamped-member
    count is needed), the mode shapes use it for both theories."""
    base = exact_frame(mesh, split=1, element=element)
    frames = {}

    def bound(n):
        L = base.length / n
        if base.shear is not None:
            b = timoshenko_clamped_bound(base.E, base.shear, base.rho, base.area, base.inertia, L)
        else:
            bend = (_CC_ROOTS[0] / L) ** 2 * np.sqrt(
                base.E * base.inertia / (base.rho * base.area)
            )
            b = np.minimum(bend, np.pi * np.sqrt(base.E / base.rho) / L)
        return 0.9 * b.min()

    def frame_at(omega):
        n = 1
        while omega >= bound(n):  # pieces per member, the same for all members
            n = max(n + 1, int(np.ceil(n * np.sqrt(omega / bound(n)))))
        if n not in frames:
            frames[n] = exact_frame(mesh, split=n, element=element)
        return frames[n]

    return frame_at


def timoshenko_pieces(mesh: Mesh):
    """:func:`short_pieces` of Timoshenko members."""
    return short_pieces(mesh, "timoshenko")


def _start_omega(frame: ExactFrame) -> float:
    """A first trial omega: a fraction of the lowest clamped-clamped bending frequency of the
    members (a fraction that keeps it and its doublings off that pole)."""
    lam1 = 0.6 * 4.730040744862704
    w = (lam1 / frame.length) ** 2 * np.sqrt(frame.E * frame.inertia / (frame.rho * frame.area))
    return float(w.min())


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


# --------------------------------------------------------------------------- entry points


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
    check.choice("element", element, ("euler-bernoulli", "timoshenko"))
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
    check.choice("element", element, ("euler-bernoulli", "timoshenko"))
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


def modal_exact(mesh: Mesh, n_modes: int, element: str = "euler-bernoulli"):
    """``REFERENCE_METHODS["exact"]``: exact omega^2 of the frame members of ``mesh`` and the
    exact mode shapes at its nodes (:func:`mode_shapes`, unit modal mass).

    Euler-Bernoulli or Timoshenko members; the mesh's subdivision of the members does not
    change the frequencies: each member is solved exactly, the mesh only says where the mode
    shapes are sampled.
    """
    omega = exact_frequencies(mesh, n_modes, element=element)
    return omega**2, mode_shapes(mesh, omega, element)


# --------------------------------------------------------------------------- mode shapes


def mode_shapes(mesh: Mesh, omega, element: str = "euler-bernoulli") -> np.ndarray:
    """Exact mode shapes at the nodes of ``mesh`` for the exact frequencies ``omega`` (rad/s).

        Returns an (n_dof, n_modes) array in global DOF order (u, v, theta per node; theta is the
        section rotation psi for Timoshenko), zeros at the supports, largest entry of each mode
        positive. The frame is cut into :func:`short_pieces` valid at each omega, so K(omega) has
        no pole there and every mode moves some node: the nodal shape is the null vector of
        K(omega) (a basis of the null space for a multiple root or the rigid-body modes), and each
        piece's interior follows from its end motion through the closed-form bar solution and the
        transfer matrix of the beam (:func:`timoshenko_bending_dynamic_stiffness`; Euler-Bernoulli
        is its limit without shear and rotary inertia). Each mode is normalized to unit modal
        mass ``-q^T dK/d omega^2 q``: the kinetic-energy integral of the continuous members plus
        the point masses, the exact counterpart of ``q^T M q = 1`` (a standard property of exact
    dynamic stiffness matrices; at omega -> 0 it is the consistent mass of Eq. 3).

        >>> robot = paper_manipulator()
        >>> mesh = fa.mesh_model(robot, elements_per_arm=4)
        >>> w = exact_frequencies(robot, 2)
        >>> q = mode_shapes(mesh, w)
        >>> q.shape, bool(np.abs(q[:3]).max() == 0.0)  # clamped base node
        ((27, 2), True)
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    frame_at = short_pieces(mesh, element)
    modes = np.zeros((mesh.n_dof, len(omega)))
    k = 0
    while k < len(omega):
        group = np.flatnonzero(np.abs(omega - omega[k]) <= 1e-9 * max(omega[k], 1e-300))
        group = group[group >= k]
        w = float(omega[k])
        frame = frame_at(w)
        z = _null_vectors(frame, w, len(group))
        modes[:, group] = _mesh_displacements(mesh, frame, w, frame.scale[:, None] * z)
        k = group[-1] + 1
    idx = np.argmax(np.abs(modes), axis=0)
    return modes * np.sign(modes[idx, np.arange(modes.shape[1])])


def _null_vectors(frame: ExactFrame, omega: float, r: int) -> np.ndarray:
    """r mass-orthonormal vectors (scaled DOF) spanning the (near) null space of K(omega)."""
    ks = frame.stiffness(omega)
    ev, vec = np.linalg.eigh(ks)
    order = np.argsort(np.abs(ev))  # the null space: rigid-body modes at omega = 0
    z = vec[:, order[:r]]
    mass = _scaled_mass(frame, omega)
    g = z.T @ mass @ z  # mass-orthonormalize the r vectors
    val, rot = np.linalg.eigh(0.5 * (g + g.T))
    return z @ rot / np.sqrt(val)


def _scaled_mass(frame: ExactFrame, omega: float) -> np.ndarray:
    """``-dK/d omega^2`` of the scaled K by central differences (one-sided at omega = 0)."""
    if omega > 0.0:
        d = 1e-4 * omega**2
        hi, lo = frame.stiffness(np.sqrt(omega**2 + d)), frame.stiffness(np.sqrt(omega**2 - d))
        return -(hi - lo) / (2.0 * d)
    d = (1e-4 * _start_omega(frame)) ** 2
    return -(frame.stiffness(np.sqrt(d)) - frame.stiffness(0.0)) / d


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
        u, v, psi = _piece_field(frame, omega, p, xi, local[p])
        c, s = np.cos(frame.beta[p])[:, None], np.sin(frame.beta[p])[:, None]
        out[chain, 0] = c * u - s * v
        out[chain, 1] = s * u + c * v
        out[chain, 2] = psi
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
    shear = np.full(len(p), np.inf) if frame.shear is None else frame.shear[p]
    if frame.shear is None:
        local = bending_dynamic_stiffness(E, rho, A, I, L, omega)
    else:
        local = timoshenko_bending_dynamic_stiffness(E, shear, rho, A, I, L, omega)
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
    a = np.zeros((len(p), 4, 4))
    a[:, 0, 1] = 1.0
    a[:, 0, 2] = np.where(np.isinf(shear), 0.0, ei / (shear * L**2))
    a[:, 1, 3] = 1.0
    a[:, 2, 0] = -rho * A * omega**2 * L**4 / ei
    a[:, 3, 1] = 0.0 if frame.shear is None else -rho * I * omega**2 * L**2 / ei
    a[:, 3, 2] = -1.0
    y = _expm(a * xi[:, None, None]) @ y0
    return u, L[:, None] * y[:, 0], y[:, 1]


# --------------------------------------------------------------------------- FEM verification


#: Shifts (rad^2/s^2) of the repeated solves whose spread measures the FEM's round-off.
ROUNDOFF_SHIFTS = (1e4, 1e6)
#: A FEM error is "round-off" when the shifted solves spread by more than this share of it.
ROUNDOFF_SHARE = 0.1


def convergence_table(
    model,
    elements_per_arm,
    n_modes: int = 6,
    method: str = "sparse",
    element: str = "euler-bernoulli",
    reference=None,
) -> pd.DataFrame:
    """FEM frequencies against the exact ones, mesh by mesh, with their round-off level.

    For each mesh the FEM is solved three times, without shift and with the
    :data:`ROUNDOFF_SHIFTS` of Eq. 24: in exact arithmetic the three agree, so their spread
    measures the round-off of the solve. An error that the spread does not dwarf (spread above
    :data:`ROUNDOFF_SHARE` of it) or that is negative (below the exact value, which Rayleigh-Ritz
    forbids) is labelled "round-off", else "discretization". ``reference`` (rad/s) replaces
    the exact Euler-Bernoulli values, e.g. for a Timoshenko element.

    Returns one row per mesh and mode: elements_per_arm, mode (1-based), omega_exact,
    omega_fem, rel_error, roundoff_spread, regime.
    """
    from ..analysis import modal  # moves to flexarm.verification
    from ..results import AccuracyWarning as quiet

    # this table measures round-off on purpose: modal()'s accuracy warning would only repeat it

    exact = exact_frequencies(model, n_modes) if reference is None else np.asarray(reference)
    rows = []
    for n in elements_per_arm:
        kw = dict(elements_per_arm=n, n_modes=n_modes, method=method, element=element)
        with warnings.catch_warnings():
            if quiet is not None:
                warnings.simplefilter("ignore", quiet)
            runs = [modal(model, **kw)] + [modal(model, **kw, shift=s) for s in ROUNDOFF_SHIFTS]
        # raw omega^2: ModalResult.omega reports |omega^2| below its rigid-body tolerance
        # (~ 1e-12 tr K / tr M, which grows like h^-4) as 0, which past ~450 elements per arm
        # would hide the first flexible mode of this study
        w = np.sqrt(np.clip([r.omega_squared for r in runs], 0.0, None))
        err = (w[0] - exact) / exact
        spread = np.ptp(w, axis=0) / exact
        ok = (err > 0) & (spread <= ROUNDOFF_SHARE * np.abs(err))
        for k in range(n_modes):
            rows.append(
                dict(
                    elements_per_arm=int(n),
                    mode=k + 1,
                    omega_exact=float(exact[k]),
                    omega_fem=float(w[0, k]),
                    rel_error=float(err[k]),
                    roundoff_spread=float(spread[k]),
                    regime="discretization" if ok[k] else "round-off",
                )
            )
    return pd.DataFrame(rows)


def observed_order(table: pd.DataFrame, elements_range=None) -> pd.Series:
    """Least-squares slope of log(rel_error) on log(elements_per_arm), per mode, over the
    "discretization" rows of :func:`convergence_table` within ``elements_range`` (lo, hi):
    the observed order p of ``error ~ h^p``."""
    t = table[table.regime == "discretization"]
    if elements_range is not None:
        lo, hi = elements_range
        t = t[(t.elements_per_arm >= lo) & (t.elements_per_arm <= hi)]
    return t.groupby("mode").apply(
        lambda g: (
            -np.polyfit(np.log(g.elements_per_arm), np.log(g.rel_error), 1)[0]
            if len(g) >= 2
            else np.nan
        ),
        include_groups=False,
    )


def local_orders(table: pd.DataFrame) -> pd.DataFrame:
    """Order between successive meshes, ``log(e_a / e_b) / log(n_b / n_a)``, per mode (columns);
    NaN where either error is in the "round-off" regime."""
    e = table.pivot(index="elements_per_arm", columns="mode", values="rel_error")
    ok = table.pivot(index="elements_per_arm", columns="mode", values="regime") == "discretization"
    n = e.index.to_numpy(dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = np.log(e.to_numpy()[:-1] / e.to_numpy()[1:]) / np.log(n[1:] / n[:-1])[:, None]
    p[~(ok.to_numpy()[:-1] & ok.to_numpy()[1:])] = np.nan
    labels = [f"{a}->{b}" for a, b in zip(e.index[:-1], e.index[1:], strict=True)]
    return pd.DataFrame(p, index=pd.Index(labels, name="elements_per_arm"), columns=e.columns)


# --------------------------------------------------------------------------- Timoshenko check


def simply_supported_timoshenko(
    E, rho, area, inertia, length, n=1, poisson=0.33, shear_coefficient=5.0 / 6.0
):
    """Flexural frequency (rad/s) of mode ``n`` of a simply supported Timoshenko beam.

    With ``v = A sin(k x)``, ``psi = B cos(k x)``, ``k = n pi / L`` the equations of motion
    ``kappa G S (v'' - psi') = -rho S omega^2 v`` and ``E I psi'' + kappa G S (v' - psi) =
    -rho I omega^2 psi`` give (Timoshenko 1921; e.g. Han, Benaroya and Wei, J. Sound Vib. 225,
    1999, Eq. 52) the quadratic in omega^2

        (rho S w^2 - kGS k^2)(rho I w^2 - E I k^2 - kGS) - (kGS k)^2 = 0,   kGS = kappa G S,

    whose lower root is the flexural frequency (the upper one belongs to the second, shear,
    spectrum). ``G = E / (2 (1 + poisson))``; a huge ``shear_coefficient`` leaves Rayleigh's
    beam (rotary inertia only), and small ``inertia`` Euler-Bernoulli's ``(n pi / L)^2
    sqrt(E I / (rho S))``.

    >>> w = simply_supported_timoshenko(71e9, 2710.0, 0.0012, 9e-8, 1.0)
    >>> eb = np.pi**2 * np.sqrt(71e9 * 9e-8 / (2710.0 * 0.0012))
    >>> round(float(w / eb), 4)  # shear and rotary inertia: 0.15 % lower
    0.9985
    """
    G = E / (2.0 * (1.0 + poisson))
    ks = shear_coefficient * G * area
    k = n * np.pi / length
    a = rho * area * rho * inertia
    b = -(rho * area * (E * inertia * k**2 + ks) + ks * k**2 * rho * inertia)
    c = ks * k**2 * E * inertia * k**2  # = kGS k^2 (E I k^2 + kGS) - (kGS k)^2
    return np.sqrt(2.0 * c / (-b + np.sqrt(b * b - 4.0 * a * c)))  # the smaller root, stably
