"""Coupled floating-frame dynamics of the rotating arm: the linear model of
:mod:`~flexarm.motion.rotating` plus the terms that couple the elastic motion with the
prescribed rigid one (``physics="coupled"`` of :meth:`~flexarm.motion.RotatingArm.simulate`).

In the frame turning with the hub at ``theta1(t)`` (rate Omega, acceleration alpha), a point at
``r + u`` accelerates as ``u'' + 2 Omega J u' + alpha J (r + u) - Omega^2 (r + u)`` (J the
90-degree rotation of the in-plane translations). With the axial forces of the quasi-static
loads as prestress, the free-DOF equations are

``M u'' + C u' + [K + K_G(N(t)) - Omega^2 M_t + alpha G] u + 2 Omega G u' = f(t)``

* ``f(t)``: the linear model's load (:func:`~flexarm.motion.loads.load_coefficients`);
* ``N(t) = sum_k c_k(t) N_k``: the axial forces of the four rigid load fields ``M e_k``
  (weight along body x and y, tangential and centripetal inertia), solved once,
  ``K u_k = M e_k``; K_G is linear in N (:func:`~flexarm.elements.geometric_stiffness_profile`),
  so ``K_G(N(t)) = sum_k c_k K_G(N_k)``;
* ``-Omega^2 M_t`` the spin softening (:func:`~flexarm.assembly.translational_mass_matrix`);
* ``G = int rho S N^T J N dx`` (+ ``m J`` of point masses, :func:`gyroscopic_matrix`):
  Coriolis ``2 Omega G u'`` and the tangential inertia ``alpha G u``.

Each group switches on and off in :class:`Coupling`. The initial state is the static sag at
``theta1(0)``, ``[K + K_G(N(0))] u = f(0)``. :func:`integrate_coupled` steps each modal
oscillator exactly for a load linear between samples
(:func:`~flexarm.motion.integrators.oscillator_step`) with the coupling force
``h = D(t) eta + E(t) eta'`` trapezoidal (one 2k x 2k solve per step): second order in dt,
and with every term off the linear recursion.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .. import elements as el
from ..assembly import (
    assemble,
    axial_force_profile,
    geometric_stiffness_matrix,
    translational_mass_matrix,
)
from ..mesh import Mesh
from .integrators import oscillator_step
from .loads import load_coefficients
from .small_solve import solve_vector, solving

if TYPE_CHECKING:
    from .commands import Command
    from .rotating import RotatingArm

PHYSICS = ("linear", "coupled")
#: The physics of :meth:`~flexarm.motion.RotatingArm.simulate` and :func:`flexarm.motion.simulate`
#: unless told otherwise.
DEFAULT_PHYSICS = "coupled"

# Gauss-Legendre points on [0, 1] (5 points: exact for the degree-4 products below)
_XI, _WEIGHT = np.polynomial.legendre.leggauss(5)
_XI, _WEIGHT = (_XI + 1) / 2, _WEIGHT / 2


@dataclass(frozen=True)
class Coupling:
    """Which coupling terms of the floating frame are kept (all on: ``physics="coupled"``).

    weight_stiffness : K_G of the weight's axial forces at theta1(t).
    centrifugal : the centrifugal pair ``K_G(N_c Omega^2) - Omega^2 M_t``.
    coriolis : ``2 Omega G u'``.
    tangential : ``alpha G u`` and K_G of the tangential inertia's axial forces (alpha N_a).
    """

    weight_stiffness: bool = True
    centrifugal: bool = True
    coriolis: bool = True
    tangential: bool = True

    @classmethod
    def off(cls) -> Coupling:
        """Every term off: the linear model."""
        return cls(False, False, False, False)

    @property
    def any(self) -> bool:
        """True if some term is on."""
        return any(getattr(self, f.name) for f in fields(self))


def gyroscopic_matrix(mesh: Mesh) -> sp.csr_matrix:
    """Skew gyroscopic matrix ``G = int rho S N^T J N dx`` of the translational mass, all DOF.

    N interpolates the element's axial displacement linearly and the transverse one with the
    Hermite cubics (the shape functions of :func:`~flexarm.elements.consistent_mass`),
    ``J (u, v) = (-v, u)``; J commutes with the element rotation, so the local matrix turns to
    global axes as ``T^T G T``. Point masses add ``m J`` on their node's translations.

    >>> from flexarm.mesh import mesh_model
    >>> from flexarm.model import paper_manipulator
    >>> G = gyroscopic_matrix(mesh_model(paper_manipulator(), nodes=5)).toarray()
    >>> bool(np.allclose(G, -G.T))
    True
    """
    x = _XI
    L = mesh.length[:, None, None]
    lin = np.stack([1 - x, x])  # axial: u1, u2
    herm = np.stack(
        [1 - 3 * x**2 + 2 * x**3, x - 2 * x**2 + x**3, 3 * x**2 - 2 * x**3, x**3 - x**2]
    )
    cross = np.einsum("aq,bq,q->ab", lin, herm, _WEIGHT)  # int N_u^T N_v dxi on [0, 1], (2, 4)
    slope = np.array([1.0, 0.0, 1.0, 0.0]) + np.array([0.0, 1.0, 0.0, 1.0]) * L  # v1 t1 v2 t2
    c = (mesh.rho * mesh.area)[:, None, None] * L * cross[None] * slope  # int rho S N_u^T N_v
    g = np.zeros((len(mesh.length), 6, 6))
    u_idx, v_idx = np.array([0, 3]), np.array([1, 2, 4, 5])
    # G_loc = rho S int (N_v^T N_u - N_u^T N_v)
    g[:, v_idx[:, None], u_idx[None, :]] = np.transpose(c, (0, 2, 1))
    g[:, u_idx[:, None], v_idx[None, :]] = -c
    t = el.rotation(mesh.beta)  # not el.to_global, which symmetrizes
    G = assemble(mesh, np.swapaxes(t, -1, -2) @ g @ t)
    m, _ = mesh.point_masses.T
    rows = 3 * np.arange(mesh.n_nodes)
    point = sp.coo_matrix(
        (
            np.concatenate([-m, m]),
            (np.concatenate([rows, rows + 1]), np.concatenate([rows + 1, rows])),
        ),
        shape=G.shape,
    )
    return (G + point).tocsr()


class CoupledModel:
    """The modal matrices of the coupling terms of one :class:`~flexarm.motion.RotatingArm`.

    ``geometric[k]`` (k x k) is ``Phi^T K_G(N_k) Phi`` for the axial forces N_k (as they vary
    along each element, :func:`~flexarm.assembly.axial_force_profile`) of the load field k of
    :func:`~flexarm.motion.loads.load_fields`; ``mass_t`` is ``Phi^T M_t Phi``
    and ``gyro`` is ``Phi^T G Phi``.
    """

    def __init__(self, arm: RotatingArm) -> None:
        mesh, free = arm.mesh, arm.mesh.free_dofs
        Phi = arm.modes[free]
        q = np.zeros((mesh.n_dof, 4))
        q[free] = spla.splu(sp.csc_matrix(arm.K)).solve(np.asarray(arm.fields[free]))
        rigid = arm.rigid_fields  # the acceleration fields of the loads, for N along elements
        self.axial = np.stack(
            [axial_force_profile(mesh, q[:, k], rigid[:, k]) for k in range(4)]
        )  # (4, n_e, 3)
        self.geometric = np.stack(
            [
                Phi.T @ (geometric_stiffness_matrix(mesh, n)[free][:, free] @ Phi)
                for n in self.axial
            ]
        )
        self.mass_t = Phi.T @ (translational_mass_matrix(mesh)[free][:, free] @ Phi)
        self.gyro = Phi.T @ (gyroscopic_matrix(mesh)[free][:, free] @ Phi)

    def matrices(
        self, coefficients: np.ndarray, rate: float, coupling: Coupling
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(D, E)``: the modal coupling force ``D eta + E eta'`` for the load coefficients
        ``(c_x, c_y, -alpha, Omega^2)`` and the rate Omega at one instant."""
        k = len(self.mass_t)
        D, E = np.zeros((k, k)), np.zeros((k, k))
        c = coefficients
        if coupling.weight_stiffness:
            D += c[0] * self.geometric[0] + c[1] * self.geometric[1]
        if coupling.tangential:
            D += c[2] * self.geometric[2] - c[2] * self.gyro  # alpha G, c[2] = -alpha
        if coupling.centrifugal:
            D += c[3] * (self.geometric[3] - self.mass_t)
        if coupling.coriolis:
            E += 2 * rate * self.gyro
        return D, E

    def stacked(
        self, coefficients: np.ndarray, rate: np.ndarray, coupling: Coupling
    ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`matrices` at n instants at once: ``coefficients`` (n, 4), ``rate`` (n,);
        ``D, E`` (n, k, k), the same numbers (the same elementwise operations)."""
        k, n = len(self.mass_t), len(rate)
        D, E = np.zeros((n, k, k)), np.zeros((n, k, k))
        c = np.asarray(coefficients).T[:, :, None, None]
        if coupling.weight_stiffness:
            D += c[0] * self.geometric[0] + c[1] * self.geometric[1]
        if coupling.tangential:
            D += c[2] * self.geometric[2] - c[2] * self.gyro
        if coupling.centrifugal:
            D += c[3] * (self.geometric[3] - self.mass_t)
        if coupling.coriolis:
            E += 2 * np.asarray(rate)[:, None, None] * self.gyro
        return D, E


#: Entries of the step matrices integrate_coupled stacks at once (512 kB of float64: in cache;
#: 16 MB made the 60-mode model no faster than one step at a time).
STACKED_ENTRIES = 2**16


def integrate_coupled(
    arm: RotatingArm, command: Command, t: np.ndarray, coupling: Coupling
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Modal coordinates of the coupled model at the samples ``t`` (uniform, from 0).

    Returns ``eta, eta_dot`` (n_t, k) and ``eta_final`` (k,), the static sag of the same model
    at the final angle (at rest). See the module docstring for the scheme.
    """

    model = arm.coupled
    w, k = arm.omega, arm.n_modes
    dt = float(t[1] - t[0])
    coef = load_coefficients(command, t, arm.gravity)
    p = coef @ arm.modal_fields.T
    rate = command.rate(t)
    Phi, c0, c1 = oscillator_step(w, arm.zeta, dt)
    A = np.zeros((2 * k, 2 * k))  # the one-step map as a block matrix on (eta, eta')
    idx = np.arange(k)
    A[idx, idx], A[idx, k + idx] = Phi[:, 0, 0], Phi[:, 0, 1]
    A[k + idx, idx], A[k + idx, k + idx] = Phi[:, 1, 0], Phi[:, 1, 1]
    C0, C1 = np.concatenate([c0[:, 0], c0[:, 1]]), np.concatenate([c1[:, 0], c1[:, 1]])
    x = np.empty((len(t), 2 * k))
    x[0] = np.concatenate([_static(model, w, coef[0], p[0], coupling), np.zeros(k)])
    h = _force(model, coef[0], rate[0], coupling, x[0], k)
    eye, twice, rhs = np.eye(2 * k), np.empty(2 * k), np.empty(2 * k)
    steps, coupled = len(t) - 1, coupling.any
    block = max(1, min(steps, STACKED_ENTRIES // (4 * k * k)))
    with solving():  # numpy.linalg.solve's checks once, not per step (the same gesv)
        for start in range(0, steps, block):
            # the step matrices of a block of steps at once; the recursion stays step by step
            new = slice(start + 1, min(start + block, steps) + 1)
            later = C1 * np.tile(p[new], 2)  # C1 (p_{n+1}, p_{n+1})
            if coupled:
                H = np.concatenate(model.stacked(coef[new], rate[new], coupling), axis=2)
                system = eye + C1[:, None] * np.concatenate([H, H], axis=1)  # h = H x_{n+1}
            for j, n in enumerate(range(new.start - 1, new.stop - 1)):
                np.subtract(p[n], h, out=twice[:k])
                twice[k:] = twice[:k]
                np.matmul(A, x[n], out=rhs)
                twice *= C0
                rhs += twice
                rhs += later[j]  # A x_n + C0 (p_n - h, p_n - h) + C1 (p_{n+1}, p_{n+1})
                if coupled:
                    x[n + 1] = solve_vector(system[j], rhs)
                    h = H[j] @ x[n + 1]
                else:
                    x[n + 1], h = rhs, np.zeros(k)
    weight = np.array([coef[-1, 0], coef[-1, 1], 0.0, 0.0])
    eta_final = _static(model, w, weight, weight @ arm.modal_fields.T, coupling)
    return x[:, :k], x[:, k:], eta_final


def _force(model, c, rate, coupling, x, k) -> np.ndarray:
    """The modal coupling force ``D eta + E eta'`` of the state x = (eta, eta')."""
    D, E = model.matrices(c, rate, coupling)
    return D @ x[:k] + E @ x[k:]


def _static(
    model: CoupledModel, w: np.ndarray, c: np.ndarray, p: np.ndarray, coupling
) -> np.ndarray:
    """Static modal coordinates ``(diag(w^2) + D) eta = p`` at rest (Omega = alpha = 0)."""
    if not coupling.any:
        return p / w**2
    D, _ = model.matrices(np.array([c[0], c[1], 0.0, 0.0]), 0.0, coupling)
    return np.linalg.solve(np.diag(w**2) + D, p)


__all__ = [
    "CoupledModel",
    "Coupling",
    "DEFAULT_PHYSICS",
    "PHYSICS",
    "gyroscopic_matrix",
    "integrate_coupled",
]
