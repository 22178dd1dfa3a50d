"""OpenSeesPy's 3-D ``elasticBeamColumn`` on the out-of-plane view of a mesh
(:mod:`flexarm.out_of_plane`): a peer code for ``modal(..., plane="out")``.

``ndm=3, ndf=6``; every node keeps only w, theta_X and theta_Y (u, v and theta_Z are fixed,
the in-plane problem decouples), and the view's supports hold the rest. Each element gets
``geomTransf Linear`` with its local z along global Z, so OpenSees' ``Iy`` is the
out-of-plane ``inertia_out`` and ``Iz`` the in-plane ``inertia``, and ``-mass rho*A -cMass``:
OpenSees' consistent mass (``ElasticBeam3d::getMass``) is the Hermite one in bending and
``rho J L / 6 [[2, 1], [1, 2]]`` in torsion, with the torsion constant J as its polar moment.
flexarm's torsional inertia is ``rho I_p``; OpenSees is therefore given ``J' = I_p`` and
``G' = G J / I_p``: the same torsional stiffness ``G' J' = G J`` and inertia.
"""

from __future__ import annotations

import numpy as np

from flexarm._numerics import shear_modulus
from flexarm.out_of_plane import OutOfPlaneMesh
from flexarm.references.opensees import import_opensees


def modal_opensees_out_of_plane(mesh: OutOfPlaneMesh, n_modes: int):
    """The ``n_modes`` lowest omega^2 of the out-of-plane problem and their vectors (n_dof,
    n_modes) on the view's DOF (theta_X, theta_Y, w), from OpenSees (LAPACK's dense
    generalized solver, ``-fullGenLapack``)."""
    ops = import_opensees()
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for k, (x, y) in enumerate(mesh.coords):
        ops.node(k, float(x), float(y), 0.0)
        rx, ry, w = (int(f) for f in mesh.fixed[3 * k : 3 * k + 3])
        ops.fix(k, 1, 1, w, rx, ry, 1)
        if mesh.point_masses[k, 0]:
            ops.mass(k, 0.0, 0.0, float(mesh.point_masses[k, 0]), 0.0, 0.0, 0.0)
    G = shear_modulus(mesh.E, mesh.poisson)
    Io, J = mesh.inertia_out, mesh.torsion_constant
    assert Io is not None and J is not None  # out_of_plane_mesh checked them
    Ip = mesh.inertia + Io
    for e, (i, j) in enumerate(mesh.connectivity):
        ops.geomTransf("Linear", e, 0.0, 0.0, 1.0)
        section = (
            mesh.area[e], mesh.E[e], G[e] * J[e] / Ip[e], Ip[e], Io[e], mesh.inertia[e],
        )  # fmt: skip
        mass = float(mesh.rho[e] * mesh.area[e])
        ops.element("elasticBeamColumn", e, int(i), int(j), *map(float, section), e,
                    "-mass", mass, "-cMass")  # fmt: skip
    w2 = np.array(ops.eigen("-fullGenLapack", int(n_modes)), dtype=float)
    modes = np.array(
        [
            [ops.nodeEigenvector(k, m + 1, dof) for k in range(mesh.n_nodes) for dof in (4, 5, 3)]
            for m in range(len(w2))
        ]
    ).T
    ops.wipe()
    return w2, modes


__all__ = ["modal_opensees_out_of_plane"]
