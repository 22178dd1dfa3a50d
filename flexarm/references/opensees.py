"""OpenSeesPy as a peer finite-element code on flexarm's own mesh.

The mesh is handed to OpenSees unchanged (``ndm=2, ndf=3``, ``geomTransf Linear``,
``elasticBeamColumn`` or ``ElasticTimoshenkoBeam`` with ``-mass rho*A -cMass``, ``fix``,
``mass m m J``). Both elements build flexarm's consistent mass (``ElasticBeam2d::getMass``), so
the frequencies agree to round-off; only the eigen solver differs. There is no prestress:
OpenSees's PDelta gives the chord's ``N / L``, not flexarm's consistent K_G, so a prestressed
model is refused.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from .. import _validate as check
from .._numerics import dense, normalize_signs
from ..assembly import global_matrices, point_mass_matrix
from ..element_types import ELEMENTS, element_type
from ..mesh import Mesh
from .console import captured_output, last_line, quiet_exit
from .errors import ReferenceSolverError, one_line

#: The OpenSees eigen solver used by default: dense generalized LAPACK. It returns all
#: eigenvalues of (K, M) without factorizing K, so a singular K (pinned or free base) is
#: fine: its rigid-body modes come out as omega^2 ~ 0 (round-off, either sign).
SOLVER = "-fullGenLapack"
SOLVERS = ("-fullGenLapack", "-genBandArpack")
MASSES = ("consistent", "lumped")

_INSTALL_HINT = (
    "OpenSeesPy is not importable: pip install openseespy (it needs the system BLAS/LAPACK: "
    "apt-get install libblas3 liblapack3)"
)


def import_opensees():
    """Import ``openseespy.opensees`` or raise ImportError with the install hint."""
    try:
        import openseespy.opensees as ops
    except Exception as exc:  # a missing libblas raises OSError/RuntimeError, not ImportError
        raise ImportError(f"{_INSTALL_HINT} ({type(exc).__name__}: {exc})") from exc
    # OpenSees echoes advice ("the 'fullGenLapack' eigen solver is VERY SLOW") to the console;
    # failures still reach us as return values and exceptions, so the echo goes to a null log
    # (modal_opensees logs to a file of its own), and its farewell at exit is dropped.
    ops.logFile(os.devnull, "-noEcho")
    quiet_exit()
    return ops


def available() -> bool:
    """True if OpenSeesPy can be imported here."""
    try:
        import_opensees()
    except ImportError:
        return False
    return True


def modal_opensees(
    mesh: Mesh,
    n_modes: int,
    element: str = "euler-bernoulli",
    solver: str = SOLVER,
    mass: str = "consistent",
) -> tuple[np.ndarray, np.ndarray]:
    """Lowest ``n_modes`` eigenvalues of ``mesh`` computed by OpenSees.

    Parameters
    ----------
    mesh : flexarm.Mesh
    n_modes : int
    element : {"euler-bernoulli", "timoshenko"}
        ``elasticBeamColumn`` or ``ElasticTimoshenkoBeam`` (shear area ``kappa A``,
        ``G = E / (2 (1 + nu))``), both with consistent mass.
    solver : {"-fullGenLapack", "-genBandArpack"}
        OpenSees's eigen solver. ``-genBandArpack`` (shift-invert ARPACK on K) needs a
        regular K and at most ``n_free - 1`` modes.
    mass : {"consistent", "lumped"}
        With or without ``-cMass``: OpenSees's lumped mass puts ``rho A L / 2`` on the two
        translations of each end node and nothing on the rotations.

    Returns
    -------
    omega_squared : ndarray, ascending
    modes : ndarray (n_dof, n_modes)
        OpenSees's eigenvectors in flexarm's global DOF order (zeros at supports), scaled to
        ``q^T M q = 1`` with the matching mass matrix (flexarm's assembled consistent M, or the
        lumped diagonal) -- a normalization only -- and signed so that the largest entry is
        positive.

    >>> from flexarm.mesh import mesh_model
    >>> w2, _ = modal_opensees(mesh_model(paper_manipulator(), nodes=21), 3)
    >>> np.sqrt(w2).round(1).tolist()
    [39.3, 236.5, 683.6]
    """
    check.choice("element", element, ELEMENTS)
    check.choice("solver", solver, SOLVERS)
    check.choice("mass", mass, MASSES)
    n_modes = check.n_modes(n_modes, len(mesh.free_dofs))
    ops = import_opensees()
    with tempfile.TemporaryDirectory(prefix="flexarm_ops_") as tmp:
        log = Path(tmp) / "opensees.log"
        with captured_output() as console:
            try:
                w2, vectors = _solve(ops, mesh, n_modes, element, solver, mass, log)
                failure = None
            except Exception as exc:  # OpenSeesError and its kin: reported below
                failure = exc
        if failure is not None:
            log_text = log.read_text(errors="replace") if log.is_file() else ""
            said = _last_message(log_text) or _last_message(console[0] if console else "")
            if not said or str(failure) != "See log file":
                said = f"{one_line(str(failure), 100)}{f' ({said})' if said else ''}"
            raise ReferenceSolverError(
                f"OpenSees eigen {solver} failed on this mesh: {said.rstrip('.')}; "
                "use method 'cholesky'"
            ) from failure
    order = np.argsort(w2, kind="stable")
    return w2[order], _normalize(mesh, vectors[order].T, element, mass)


def _last_message(text: str) -> str:
    """OpenSees's last line that is not a WARNING (its cause), else its last line."""
    causes = [line for line in text.splitlines() if line.strip()]
    plain = [line for line in causes if not line.lstrip().startswith(("WARNING", "WANRING"))]
    return last_line("\n".join(plain or causes))


def _solve(ops, mesh, n_modes, element, solver, mass, log):
    """Build, solve and read OpenSees's eigenpairs (its messages go to ``log``)."""
    ops.wipe()
    ops.logFile(str(log), "-noEcho")
    try:
        build_model(ops, mesh, element, mass)
        w2 = np.asarray(ops.eigen(solver, int(n_modes)), dtype=float)
        if len(w2) != n_modes or not np.all(np.isfinite(w2)):
            raise RuntimeError(
                f"it returned {len(w2)} eigenvalues for {n_modes} requested, "
                f"{int((~np.isfinite(w2)).sum())} of them not finite"
            )
        vectors = np.array(
            [
                [ops.nodeEigenvector(k + 1, mode + 1) for k in range(mesh.n_nodes)]
                for mode in range(n_modes)
            ],
            dtype=float,
        ).reshape(n_modes, -1)
    finally:
        ops.wipe()
        ops.logFile(os.devnull, "-noEcho")
    return w2, vectors


def build_model(
    ops, mesh: Mesh, element: str = "euler-bernoulli", mass: str = "consistent"
) -> None:
    """Define ``mesh`` in the (wiped) OpenSees domain ``ops``: tags are flexarm index + 1."""
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    for k, (x, y) in enumerate(mesh.coords):
        ops.node(k + 1, float(x), float(y))
    for k, dofs in enumerate(mesh.fixed.reshape(-1, 3)):
        if dofs.any():
            ops.fix(k + 1, *(int(d) for d in dofs))
    for k, (m, j) in enumerate(mesh.point_masses):
        if m or j:
            ops.mass(k + 1, float(m), float(m), float(j))
    _springs(ops, mesh)
    kind = element_type(element)
    for e, (i, j) in enumerate(mesh.connectivity):
        ops.geomTransf("Linear", e + 1)
        line_mass: tuple[str | float, ...] = ("-mass", float(mesh.rho[e] * mesh.area[e]))
        line_mass += ("-cMass",) if mass == "consistent" else ()
        properties = kind.opensees_properties(mesh, e)
        ops.element(kind.opensees, e + 1, int(i) + 1, int(j) + 1, *properties, e + 1, *line_mass)


def _springs(ops, mesh: Mesh) -> None:
    """Each grounded spring as a ``zeroLength`` element (an ``Elastic`` material of stiffness k
    in direction 1, 2 or 3: u, v, theta) from its node to a fixed ground node at the same
    place; ground nodes, materials and elements are tagged after the mesh's."""
    base = mesh.n_nodes + mesh.n_elements + 1
    for tag, (node, dof) in enumerate(np.argwhere(mesh.point_springs > 0.0), start=base):
        x, y = mesh.coords[node]
        ops.node(tag, float(x), float(y))
        ops.fix(tag, 1, 1, 1)
        ops.uniaxialMaterial("Elastic", tag, float(mesh.point_springs[node, dof]))
        ops.element("zeroLength", tag, tag, int(node) + 1, "-mat", tag, "-dir", int(dof) + 1)


def _normalize(mesh, modes, element, mass):
    """Scale each column to unit modal mass and make its largest entry positive."""
    modes = np.where(mesh.fixed[:, None], 0.0, modes)
    if mass == "consistent":
        _, M = global_matrices(mesh, element)
    else:
        half = 0.5 * mesh.rho * mesh.area * mesh.length
        nodal = np.bincount(mesh.connectivity.ravel(), np.repeat(half, 2), mesh.n_nodes)
        M = np.diag(np.column_stack([nodal, nodal, 0 * nodal]).ravel()) + dense(
            point_mass_matrix(mesh)
        )
    modal_mass = np.einsum("ij,ij->j", modes, M @ modes)
    return normalize_signs(modes / np.sqrt(modal_mass))


__all__ = [
    "MASSES",
    "SOLVER",
    "SOLVERS",
    "available",
    "build_model",
    "import_opensees",
    "modal_opensees",
]
