"""The linear model's range of validity: small deflections and small axial strain.

flexarm's modal analysis linearizes about the undeformed geometry with linear strain; under a
prestress (``fa.modal(..., gravity=..., base_rate=...)``) the numbers stay right for that
model however large the static state, but the model stops describing the robot. The same
thresholds serve :func:`flexarm.modal` (:func:`warn_if_outside`) and
:meth:`flexarm.RotatingArm.simulate` (:data:`SMALL_DEFLECTION`).
"""

from __future__ import annotations

import warnings

import numpy as np

from .assembly import axial_forces
from .mesh import Mesh
from .statics import static_deflection

#: The small-deflection range: the elastic deflection (static sag included) at most this
#: fraction of the robot's length (the sum of its arm lengths; of a mesh, of its elements).
SMALL_DEFLECTION = 0.05
#: The small-strain range of the axial forces: ``|N| / (E S)`` at most this (linear strain,
#: and far beyond the elastic range of the metals of Table I).
SMALL_AXIAL_STRAIN = 0.01


class SmallDeflectionWarning(UserWarning):
    """The structure deflects more than :data:`SMALL_DEFLECTION` of its length: the linear
    models (small deflection, linear strain) lose accuracy there; for a move the geometrically
    exact reference is ``simulate --method exudyn``."""


class AxialStrainWarning(UserWarning):
    """A static axial force exceeds :data:`SMALL_AXIAL_STRAIN` of its element's ``E S``: the
    linear (small-strain, elastic) model does not hold there."""


def _static_state(mesh: Mesh, gravity: float, base_rate: float, element: str):
    """The static deflection q (all DOF) under the prestress' loads and each element's axial
    strain ``N / (E S)`` (tension positive)."""
    q = static_deflection(mesh, gravity, base_rate, element)
    return q, axial_forces(mesh, q) / (mesh.E * mesh.area)


def warn_if_outside(mesh: Mesh, gravity: float, base_rate: float, element: str) -> None:
    """Warn, one line each, if the static state of the prestress leaves the linear model: a
    deflection over :data:`SMALL_DEFLECTION` of the length (:class:`SmallDeflectionWarning`)
    or an axial strain over :data:`SMALL_AXIAL_STRAIN` (:class:`AxialStrainWarning`).

    >>> from flexarm.mesh import mesh_model
    >>> mesh = mesh_model(paper_manipulator().with_angles((0.0, 0.0)), nodes=9)
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     warn_if_outside(mesh, 9.81, 0.0, "euler-bernoulli")
    ...     warn_if_outside(mesh, 1e6, 0.0, "euler-bernoulli")
    >>> [type(w.message).__name__ for w in caught]
    ['SmallDeflectionWarning']
    """
    q, strain = _static_state(mesh, gravity, base_rate, element)
    length = float(mesh.length.sum())
    sag = float(np.hypot(q[0::3], q[1::3]).max())
    load = f"gravity {gravity:g} m/s^2, base rate {base_rate:g} rad/s"
    load += ", nodal loads" if mesh.loaded else ""
    if sag > SMALL_DEFLECTION * length:
        warnings.warn(
            SmallDeflectionWarning(
                f"the static deflection under the prestress ({load}) reaches {sag:.3g} m, "
                f"{100 * sag / length:.3g} % of the robot's length {length:g} m (more than "
                f"{100 * SMALL_DEFLECTION:g} %): the linear model assumes small deflections, "
                "its frequencies are those of the undeformed geometry"
            ),
            stacklevel=3,
        )
    worst = int(np.argmax(np.abs(strain)))
    if abs(strain[worst]) > SMALL_AXIAL_STRAIN:
        kind = "tension" if strain[worst] > 0 else "compression"
        warnings.warn(
            AxialStrainWarning(
                f"the static axial force under the prestress ({load}) reaches N / (E S) = "
                f"{abs(strain[worst]):.3g} in {kind} (element {worst}), more than "
                f"{SMALL_AXIAL_STRAIN:g}: beyond the linear, elastic model's small strain"
            ),
            stacklevel=3,
        )


__all__ = [
    "AxialStrainWarning",
    "SMALL_AXIAL_STRAIN",
    "SMALL_DEFLECTION",
    "SmallDeflectionWarning",
    "warn_if_outside",
]
