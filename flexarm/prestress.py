"""Prestress: the axial forces of the weight and of a steady base rate, and the stiffness they
add to a modal analysis (``fa.modal(..., gravity=9.81, base_rate=...)``).

The linearization about the static state keeps the undeformed geometry (small sag) and adds

- ``K_G(N)``, the geometric stiffness of the static axial forces N
  (:func:`~flexarm.elements.geometric_stiffness`), from ``K q = f`` under the weight (gravity
  along -Y of the drawing, in the plane) plus, with a base rate Omega, the centrifugal load
  ``Omega^2 M_t r`` about the base. Along a straight arm of length R turning about its root
  with a tip mass m this gives ``N(s) = rho S Omega^2 (R^2 - s^2) / 2 + m Omega^2 R``, i.e.
  ``rho S Omega^2`` times the integral of the radius beyond s (nodally exact: each element
  carries the mean of N over its length);
- with a base rate, the spin softening ``-Omega^2 M_t`` of the turning frame
  (:func:`~flexarm.assembly.translational_mass_matrix`), the other half of the centrifugal
  pair. The Coriolis coupling (gyroscopic, skew) is left out: it needs a quadratic eigenproblem.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from . import _validate as check
from .assembly import axial_forces, geometric_stiffness_matrix, translational_mass_matrix
from .mesh import Mesh
from .results import AccuracyCheck, ModalResult, energy_omega_squared
from .statics import static_deflection


def prestress_axial_forces(
    mesh: Mesh, gravity: float = 9.81, base_rate: float = 0.0, element: str = "euler-bernoulli"
) -> np.ndarray:
    """Static axial force of each element (N, tension positive) under the weight (gravity
    along -Y) and the centrifugal load of a steady ``base_rate`` (rad/s) about the base.

    >>> from flexarm.mesh import mesh_model
    >>> mesh = mesh_model(paper_manipulator().with_angles((90.0, 0.0)), nodes=9)
    >>> bool(np.all(prestress_axial_forces(mesh) < 0))  # an upright arm is in compression
    True
    """
    q = static_deflection(mesh, gravity, base_rate, element)
    return axial_forces(mesh, q)


def prestress_matrix(
    mesh: Mesh, gravity: float = 9.81, base_rate: float = 0.0, element: str = "euler-bernoulli"
) -> sp.csr_matrix:
    """What the prestress adds to K (global, all DOF): ``K_G(N) - base_rate^2 M_t``."""
    N = prestress_axial_forces(mesh, gravity, base_rate, element)
    P = geometric_stiffness_matrix(mesh, N)
    if base_rate:
        P = (P - base_rate**2 * translational_mass_matrix(mesh)).tocsr()
    return P


def prestress_inputs(gravity, base_rate) -> tuple[float, float]:
    """``gravity`` (m/s^2) and ``base_rate`` (rad/s) checked finite, as floats."""
    return check.finite("gravity", gravity, "m/s^2"), check.finite("base_rate", base_rate, "rad/s")


def prestressed_rayleigh(P) -> AccuracyCheck:
    """The Rayleigh check of a prestressed solve: each omega against
    ``(2 U + q^T P q) / (q^T M q)``, U the elements' strain energy
    (:func:`~flexarm.results.energy_omega_squared`) and P the :func:`prestress_matrix`."""

    def estimate(result: ModalResult) -> np.ndarray:
        if result.modes is None:
            raise ValueError(f"method {result.method!r} gives no mode shapes")
        q = result.modes
        mass = np.einsum("im,im->m", q, result.M @ q)
        # result.K is K + P: the elastic quotient needs the unstressed element energies
        rq = energy_omega_squared(result.mesh, result.element, q, result.M)
        rq = rq + np.einsum("im,im->m", q, P @ q) / mass
        exact = np.sqrt(np.clip(rq, 0.0, None))
        with np.errstate(divide="ignore", invalid="ignore"):
            err = np.abs(result.omega - exact) / exact
        err[: result.n_rigid] = 0.0
        return np.where(np.isfinite(err), err, 1.0)

    return AccuracyCheck("the prestressed element-energy Rayleigh quotient", estimate)
