"""CalculiX (``ccx`` 2.20) as the stand-in for the paper's "Abaqus Software" column of Table II.

The mesh is written as an Abaqus-format deck of 3-D beams: every element becomes ``refine``
quadratic ``B32R`` elements in the plane z = 0 with the arm's rectangle, ``h = sqrt(12 I / S)``
in-plane and ``b = S / h`` along Z (the section's 1-axis). ccx expands each beam into C3D20R
bricks, so its answer is a 3-D elastic body's (shear, rotary inertia, Poisson), with
out-of-plane modes too.

Supports: "clamped" fixes all six DOF; "pinned" leaves the rotation about Z free; "free" fixes
nothing. ``planar=True`` also fixes uz at every node (rotations about X and Y stay free: fixing
them makes ccx tie every section into a rigid knot and stiffens the frame). A mode is
"in-plane" when Z carries less than ``IN_PLANE_Z_FRACTION`` of its ``sum |u|^2``.

Point masses become MASS elements (translation only). Raises ValueError for rotary inertia
(ccx 2.20 has none for point masses), for ``planar=True`` with point masses (ccx rejects the
boundary condition) and, through :func:`flexarm.modal`, for prestress (not modelled).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .. import _validate as check
from ..element_types import ELEMENTS
from ..mesh import Mesh
from .calculix_output import (
    ccx_message,
    equations,
    parse_eigenvalues,
    parse_frd_displacements,
    z_fractions,
)
from .errors import ReferenceSolverError

if TYPE_CHECKING:
    import pandas as pd

CCX = "ccx"
INSTALL_HINT = "install CalculiX: apt-get install calculix-ccx (provides the ccx binary)"
ELEMENT_TYPES = ("B32R", "B32", "B31")
#: Seconds one ccx run may take before it is stopped.
TIMEOUT = 300.0
#: Equations of ccx's expanded 3-D model per beam element (ccx prints "number of
#: equations"; measured on the paper's robot: 36 n + 6 for B32R clamped, 21 n for B31).
EQUATIONS_PER_ELEMENT = {"B32R": 36, "B32": 36, "B31": 21}
#: ccx 2.20's ARPACK returns only zeros (``U^T*M*U=0``) from about equations / 5.2
#: eigenvalues on: more than equations / MIN_EQUATIONS_PER_EIGENVALUE is refused before ccx
#: runs.
MIN_EQUATIONS_PER_EIGENVALUE = 5
#: Below that it may still break down (spurious eigenvalues of either sign), but never at fewer
#: than equations / SAFE_EQUATIONS_PER_EIGENVALUE (the limit the error messages state).
SAFE_EQUATIONS_PER_EIGENVALUE = 16
#: A negative eigenvalue beyond this fraction of the largest |omega^2| is a breakdown, not
#: the round-off of a rigid-body mode (about 1e-13 of it).
NEGATIVE_RTOL = 1e-6
#: Largest share of uz^2 in sum |u|^2 of a mode labelled in-plane.
IN_PLANE_Z_FRACTION = 0.01


@dataclass(frozen=True)
class CalculixResult:
    """One CalculiX frequency analysis: the eigenvalue table, with a label per mode."""

    modes: pd.DataFrame  # mode, eigenvalue (rad^2/s^2), omega_rad_s, freq_hz, kind, z_fraction
    deck: str
    dat: str

    def omega(self, kind: str | None = None) -> np.ndarray:
        """Angular frequencies (rad/s), ascending; ``kind`` "in-plane" or "out-of-plane"."""
        df = self.modes if kind is None else self.modes[self.modes.kind == kind]
        return df.omega_rad_s.to_numpy()


def available() -> bool:
    """True if the ``ccx`` executable is on PATH."""
    return shutil.which(CCX) is not None


def rectangle(area: float, inertia: float) -> tuple[float, float]:
    """In-plane height h and out-of-plane width b of the rectangle with area S and in-plane
    inertia I = b h^3 / 12.

    >>> [round(v, 6) for v in rectangle(0.0012, 9e-8)]
    [0.03, 0.04]
    """
    h = float(np.sqrt(12.0 * inertia / area))
    return h, float(area / h)


def write_deck(
    mesh: Mesh,
    n_modes: int,
    *,
    planar: bool = False,
    refine: int = 1,
    element_type: str = "B32R",
    title: str = "flexarm",
) -> str:
    """The Abaqus/CalculiX input deck of ``mesh`` for a ``*FREQUENCY`` step of ``n_modes``.

    Parameters
    ----------
    mesh : flexarm.Mesh
    n_modes : int
        Number of eigenfrequencies CalculiX computes.
    planar : bool
        Fix uz at every node (no out-of-plane bending; see the module notes).
    refine : int
        Quadratic beam elements per flexarm element.
    element_type : {"B32R", "B32", "B31"}
        Quadratic beams expanded by CalculiX into C3D20R (reduced integration) or C3D20
        bricks, or linear 2-node beams expanded into C3D8I (incompatible modes) bricks.

    >>> import flexarm as fa
    >>> deck = write_deck(fa.mesh_model(fa.paper_manipulator(), nodes=3), 4)
    >>> [line for line in deck.splitlines() if line.startswith("*")][:3]
    ['*HEADING', '*NODE, NSET=NALL', '*ELEMENT, TYPE=B32R, ELSET=E1']
    """
    n_modes = check.positive_int("n_modes", n_modes)
    refine = check.positive_int("refine", refine)
    check.choice("element_type", element_type, ELEMENT_TYPES)
    if np.any(mesh.point_masses[:, 1] > 0):
        raise ValueError(
            "CalculiX 2.20 has no rotary inertia for point masses (no *ROTARY INERTIA): "
            "set tip_inertia, hub_inertia and the joint_masses' J to 0 for a CalculiX model"
        )
    if np.any(mesh.point_springs > 0):
        raise ValueError(
            "the CalculiX reference does not model grounded springs (base='spring'): "
            "use method 'exact', 'opensees' or 'cholesky' for a spring base"
        )
    if planar and np.any(mesh.point_masses[:, 0] > 0):
        raise ValueError(
            "planar=True cannot be combined with point masses: CalculiX 2.20 rejects a "
            "boundary condition on a node with a MASS element; use planar=False and keep "
            "the modes labelled in-plane"
        )
    coords, beams = _beam_nodes(mesh, refine, 2 if element_type == "B31" else 3)
    lines = ["*HEADING", f"{title}: {mesh.n_elements} flexarm elements x {refine} {element_type}"]
    lines.append("*NODE, NSET=NALL")
    lines += [f"{k + 1}, {x:.15g}, {y:.15g}, 0.0" for k, (x, y) in enumerate(coords)]
    groups = _section_groups(mesh)
    for g, elems in enumerate(groups):
        e0 = elems[0]
        lines.append(f"*ELEMENT, TYPE={element_type}, ELSET=E{g + 1}")
        for e in elems:
            for s in range(refine):
                nodes = ", ".join(str(k + 1) for k in beams[e, s])
                lines.append(f"{e * refine + s + 1}, {nodes}")
        h, w = rectangle(mesh.area[e0], mesh.inertia[e0])
        lines += [
            f"*BEAM SECTION, ELSET=E{g + 1}, MATERIAL=M{g + 1}, SECTION=RECT",
            f"{w:.15g}, {h:.15g}",  # thickness along the 1-axis (= Z), then the 2-axis
            "0.0, 0.0, 1.0",
            f"*MATERIAL, NAME=M{g + 1}",
            "*ELASTIC",
            f"{mesh.E[e0]:.15g}, {mesh.poisson[e0]:.15g}",
            "*DENSITY",
            f"{mesh.rho[e0]:.15g}",
        ]
    lines += _point_masses(mesh, first_element=mesh.n_elements * refine + 1)
    lines += _boundary(mesh, len(coords), planar)
    lines += ["*STEP", "*FREQUENCY", f"{n_modes}", "*NODE FILE", "U", "*END STEP"]
    return "\n".join(lines) + "\n"


class TooManyEigenvalues(ValueError):
    """ccx's eigensolver broke down: more eigenvalues were asked than its model resolves."""


def run(deck: str, *, timeout: float = TIMEOUT, jobname: str = "flexarm") -> CalculixResult:
    """Run ``ccx`` on ``deck`` in a temporary directory and parse its eigenvalues and modes.

    ccx's output is captured (nothing reaches the caller's stdout). A failure of ccx, or a run
    longer than ``timeout`` seconds, raises
    :class:`~flexarm.references.errors.ReferenceSolverError` with one line (ccx's last
    ``*ERROR`` message, shortened); an eigensolver breakdown (only zeros, or spurious negative
    eigenvalues: more eigenvalues asked than the model resolves) raises
    :class:`TooManyEigenvalues`.
    """
    exe = shutil.which(CCX)
    if exe is None:
        raise FileNotFoundError(f"CalculiX executable {CCX!r} not found on PATH: {INSTALL_HINT}")
    timeout = check.positive("timeout", timeout, "s")
    with tempfile.TemporaryDirectory(prefix="flexarm_ccx_") as tmp_name:
        tmp = Path(tmp_name)
        (tmp / f"{jobname}.inp").write_text(deck)
        env = dict(os.environ, OMP_NUM_THREADS="1", CCX_NPROC_EQUATION_SOLVER="1")
        try:
            proc = subprocess.run(
                [exe, "-i", jobname],
                cwd=tmp,
                env=env,
                capture_output=True,
                text=True,
                errors="replace",
                timeout=timeout,
                stdin=subprocess.DEVNULL,
            )
        except subprocess.TimeoutExpired:
            raise ReferenceSolverError(
                f"ccx did not finish within {timeout:g} s (calculix.TIMEOUT): use a coarser "
                "mesh, fewer modes or another method"
            ) from None
        dat_path, frd_path = tmp / f"{jobname}.dat", tmp / f"{jobname}.frd"
        dat = dat_path.read_text(errors="replace") if dat_path.is_file() else ""
        failed = proc.returncode != 0 or "*ERROR" in proc.stdout or "EIGENVALUE" not in dat
        if failed or not frd_path.is_file():
            message = ccx_message(proc.stdout, proc.stderr)
            raise ReferenceSolverError(f"ccx failed (exit code {proc.returncode}): {message}")
        frd = frd_path.read_text(errors="replace")
    table = parse_eigenvalues(dat)
    _check_breakdown(table.eigenvalue.to_numpy(), equations(proc.stdout))
    z = z_fractions(parse_frd_displacements(frd))
    if len(z) != len(table):
        raise ReferenceSolverError(f"ccx wrote {len(table)} eigenvalues but {len(z)} mode shapes")
    table["z_fraction"] = z
    table["kind"] = np.where(z < IN_PLANE_Z_FRACTION, "in-plane", "out-of-plane")
    return CalculixResult(table, deck, dat)


def _check_breakdown(eigenvalues: np.ndarray, n_equations: int | None) -> None:
    """Raise TooManyEigenvalues if ccx's eigenvalues are only zeros or spuriously negative."""
    scale = np.abs(eigenvalues).max(initial=0.0)
    negative = int((eigenvalues < -NEGATIVE_RTOL * scale).sum())
    if scale > 0.0 and not negative:
        return
    size = f"its model has {n_equations} equations" if n_equations else "its model is small"
    safe = (n_equations or 0) // SAFE_EQUATIONS_PER_EIGENVALUE
    what = f"{negative} spurious negative eigenvalues" if negative else "only zero eigenvalues"
    raise TooManyEigenvalues(
        f"ccx's eigensolver broke down for {len(eigenvalues)} eigenvalues ({what}; {size}, "
        f"about {safe} eigenvalues are safe): ask for fewer, or refine the mesh"
    )


def modal_calculix(
    mesh: Mesh, n_modes: int, element: str = "euler-bernoulli", refine: int = 1
) -> tuple[np.ndarray, None]:
    """The ``n_modes`` lowest in-plane eigenvalues of the 3-D CalculiX model of ``mesh``.

    Registered as method "calculix" of :func:`flexarm.modal`. ``element`` is accepted for the
    common signature but does not apply: the expanded C3D20R model is a 3-D continuum
    (shear-flexible). CalculiX computes in-plane and out-of-plane modes together, so
    ``2 n_modes + 4`` modes are requested and the in-plane ones kept. A free base has six
    rigid-body modes at omega ~ 0 whose labels would be arbitrary (a degenerate subspace), so
    it is solved with the planar deck. Mode shapes: None.

    Too many modes for the mesh (more than ccx's eigensolver resolves on its model, see
    :func:`max_modes`), or a mesh too coarse for one, raise a ValueError that states the
    limit; a ccx failure raises
    :class:`~flexarm.references.errors.ReferenceSolverError`.
    """
    n_modes = check.positive_int("n_modes", n_modes)
    check.choice("element", element, ELEMENTS)
    refine = check.positive_int("refine", refine)
    n_ask = 2 * n_modes + 4
    n_beams = mesh.n_elements * refine
    estimate = EQUATIONS_PER_ELEMENT["B32R"] * n_beams
    if n_ask > estimate // MIN_EQUATIONS_PER_EIGENVALUE:
        raise ValueError(_limit_message(n_modes, n_beams, estimate, refine))
    planar = not mesh.fixed.any()
    try:
        result = run(write_deck(mesh, n_ask, refine=refine, planar=planar))
    except TooManyEigenvalues:
        raise ValueError(_limit_message(n_modes, n_beams, estimate, refine)) from None
    w = result.omega("in-plane")
    if len(w) < n_modes:
        raise ValueError(
            f"n_modes = {n_modes} is too many for CalculiX on this mesh: it found only "
            f"{len(w)} in-plane modes among its {n_ask} lowest (the others are out of plane); "
            f"ask for at most {len(w)}, or refine the mesh"
        )
    return w[:n_modes] ** 2, None


def max_modes(n_beam_elements: int) -> int:
    """The most in-plane modes :func:`modal_calculix` asks ccx for safely on a model of
    ``n_beam_elements`` B32R elements: ``2 n + 4`` eigenvalues at most equations /
    :data:`SAFE_EQUATIONS_PER_EIGENVALUE` (0: the mesh is too coarse for any).

    >>> max_modes(8), max_modes(20), max_modes(2)
    (7, 20, 0)
    """
    safe = EQUATIONS_PER_ELEMENT["B32R"] * n_beam_elements // SAFE_EQUATIONS_PER_EIGENVALUE
    return max(0, (safe - 4) // 2)


def _limit_message(n_modes: int, n_beams: int, equations: int, refine: int) -> str:
    """One line: n_modes is too many for this mesh; the safe limit, or the minimum mesh."""
    need = -(-(2 * n_modes + 4) * SAFE_EQUATIONS_PER_EIGENVALUE // EQUATIONS_PER_ELEMENT["B32R"])
    model = (
        f"its 3-D model of this mesh ({n_beams} B32R elements, refine={refine}, about "
        f"{equations} equations)"
    )
    limit = max_modes(n_beams)
    if limit < 1:
        return (
            f"the mesh is too coarse for CalculiX: {model} resolves no in-plane mode safely; "
            f"{n_modes} mode(s) need at least {need} B32R elements (more nodes, or refine)"
        )
    return (
        f"n_modes = {n_modes} is too many for CalculiX on this mesh: {model} resolves at most "
        f"{limit} in-plane modes safely; ask for at most {limit}, or use at least {need} "
        "B32R elements (more nodes, or refine)"
    )


def ccx_version() -> str:
    """The version line ``ccx -v`` prints, e.g. "Version 2.20"."""
    exe = shutil.which(CCX)
    if exe is None:
        return "ccx not found"
    try:
        out = subprocess.run(
            [exe, "-v"], capture_output=True, text=True, timeout=30, stdin=subprocess.DEVNULL
        ).stdout
    except subprocess.TimeoutExpired:
        return "ccx -v timed out"
    found = re.search(r"Version\s+\S+", out)
    return found[0] if found else out.strip()


def _beam_nodes(mesh, refine, per_element=3):
    """Coordinates of all beam nodes and the nodes of every beam element, shape
    (n_elements, refine, per_element): (a, mid, b) for B32, (a, b) for B31. flexarm node k
    keeps index k; new nodes follow."""
    coords = [*mesh.coords]
    step = per_element - 1
    beams = np.zeros((mesh.n_elements, refine, per_element), dtype=int)
    for e, (i, j) in enumerate(mesh.connectivity):
        t = np.arange(1, step * refine) / (step * refine)
        new = list(range(len(coords), len(coords) + len(t)))
        coords.extend((1 - t)[:, None] * mesh.coords[i] + t[:, None] * mesh.coords[j])
        chain = [int(i), *new, int(j)]
        beams[e] = [chain[step * s : step * s + per_element] for s in range(refine)]
    return np.array(coords), beams


def _section_groups(mesh):
    """Elements grouped by identical (E, nu, rho, S, I): one section and material per group."""
    keys = np.column_stack([mesh.E, mesh.poisson, mesh.rho, mesh.area, mesh.inertia])
    _, group = np.unique(keys, axis=0, return_inverse=True)
    return [np.flatnonzero(group.ravel() == g) for g in range(group.max() + 1)]


def _point_masses(mesh, first_element):
    lines = []
    for k, m in enumerate(mesh.point_masses[:, 0]):
        if m > 0:
            el = first_element + len(lines) // 4
            lines += [
                f"*ELEMENT, TYPE=MASS, ELSET=PM{el}",
                f"{el}, {k + 1}",
                f"*MASS, ELSET=PM{el}",
                f"{m:.15g}",
            ]
    return lines


def _boundary(mesh, n_nodes, planar):
    """``*BOUNDARY`` lines: the flexarm supports in 3-D, and the planar restraint."""
    lines = []
    for k, (u, v, t) in enumerate(mesh.fixed.reshape(-1, 3)):
        if u and v and t:
            lines.append(f"{k + 1}, 1, 6")
        elif u or v or t:
            lines += [f"{k + 1}, {d}, {d}" for d, f in ((1, u), (2, v)) if f]
            lines += [f"{k + 1}, 3, 5"]  # out-of-plane translation and tilts held
            if t:
                lines.append(f"{k + 1}, 6, 6")
    if planar:
        lines += ["NALL, 3, 3"]
    return ["*BOUNDARY", *lines] if lines else []


# fmt: off
__all__ = ["CCX", "CalculixResult", "ELEMENT_TYPES", "EQUATIONS_PER_ELEMENT", "INSTALL_HINT",
    "IN_PLANE_Z_FRACTION", "MIN_EQUATIONS_PER_EIGENVALUE", "NEGATIVE_RTOL",
    "SAFE_EQUATIONS_PER_EIGENVALUE", "TIMEOUT", "TooManyEigenvalues", "available", "ccx_version",
    "max_modes", "modal_calculix", "rectangle", "run", "write_deck"]
