"""CalculiX (``ccx`` 2.20) as the stand-in for the paper's "Abaqus Software" column of Table II.

flexarm writes an Abaqus-format deck of its mesh as a 3-D beam model: every flexarm element
becomes ``refine`` quadratic beam elements (``B32R``: three nodes, mid-nodes added) with the
rectangular section of the arm, lying in the plane z = 0. CalculiX does not integrate beams
as beams: it expands every B32(R) element into 20-node brick elements (C3D20(R)) across the
real cross-section and joins them rigidly ("knots") at the beam nodes, so its answer is that
of a 3-D elastic body -- shear deformation, rotary inertia and Poisson coupling included -- and
it has out-of-plane (Z) modes as well as the planar ones flexarm computes.

The rectangle is recovered from the element's area S and in-plane inertia I: in-plane height
``h = sqrt(12 I / S)`` and out-of-plane width ``b = S / h``; for Table I ``h = 0.03 m``,
``b = 0.04 m``, so the in-plane inertia is ``b h^3 / 12 = 9e-8`` and the out-of-plane one
``h b^3 / 12 = 1.6e-7 m^4``. The section's local 1-axis is the global Z axis.

Supports in 3-D: "clamped" fixes all six DOF of the base node; "pinned" fixes the three
translations and the rotations about X and Y, leaving the rotation about Z free (the robot's
revolute base joint has its axis along Z); "free" fixes nothing. ``planar=True`` also fixes
uz at every beam node, which removes the out-of-plane bending modes (torsion of the arms
remains, with zero mean uz; it is labelled out-of-plane). Fixing the rotations about X and Y
as well would be the textbook planar restraint, but CalculiX then ties every section into a
rigid "knot" and the frame stiffens: 43.60 instead of 39.37 rad/s for the first mode (21
nodes, refine=2), so those rotations are left free. CalculiX 2.20 rejects a boundary
condition on a beam node that carries a MASS element ("*ERROR in add_bo_st"), so
``planar=True`` with point masses raises a ValueError.

A mode is labelled "in-plane" when the Z displacements carry less than
``IN_PLANE_Z_FRACTION`` of its ``sum |u|^2`` over the expanded nodes (in-plane modes of the
symmetric section move in Z only through the Poisson thickness change: about 1e-5), else
"out-of-plane" (bending out of the plane about 1, torsion of the 0.03 x 0.04 section 0.36).

Point masses become MASS elements (translational mass only): CalculiX 2.20 has no rotary
inertia for point masses, so a payload or hub inertia raises a ValueError.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .. import _validate as check
from ..elements import ELEMENTS
from ..mesh import Mesh

CCX = "ccx"
INSTALL_HINT = "install CalculiX: apt-get install calculix-ccx (provides the ccx binary)"
ELEMENT_TYPES = ("B32R", "B32", "B31")
#: Seconds one ccx run may take before it is stopped.
TIMEOUT = 300.0
#: Largest share of uz^2 in sum |u|^2 of a mode labelled in-plane.
IN_PLANE_Z_FRACTION = 0.01
_EIGEN_LINE = re.compile(r"^\s*(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$")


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
            "set tip_inertia and hub_inertia to 0 for a CalculiX model"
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


def run(deck: str, *, timeout: float = TIMEOUT, jobname: str = "flexarm") -> CalculixResult:
    """Run ``ccx`` on ``deck`` in a temporary directory and parse its eigenvalues and modes."""
    exe = shutil.which(CCX)
    if exe is None:
        raise FileNotFoundError(f"CalculiX executable {CCX!r} not found on PATH: {INSTALL_HINT}")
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
                timeout=timeout,
            )
        except subprocess.TimeoutExpired:
            raise RuntimeError(f"ccx did not finish within {timeout} s") from None
        dat_path, frd_path = tmp / f"{jobname}.dat", tmp / f"{jobname}.frd"
        dat = dat_path.read_text() if dat_path.is_file() else ""
        failed = proc.returncode != 0 or "*ERROR" in proc.stdout or "EIGENVALUE" not in dat
        if failed or not frd_path.is_file():
            sta = tmp / f"{jobname}.sta"
            tail = "\n".join(
                [
                    *proc.stdout.strip().splitlines()[-15:],
                    *proc.stderr.strip().splitlines()[-5:],
                    *(sta.read_text().splitlines()[-5:] if sta.is_file() else []),
                    *dat.strip().splitlines()[-5:],
                ]
            )
            raise RuntimeError(f"ccx failed (exit code {proc.returncode}); output tail:\n{tail}")
        frd = frd_path.read_text()
    table = parse_eigenvalues(dat)
    z = z_fractions(parse_frd_displacements(frd))
    if len(z) != len(table):
        raise RuntimeError(f"ccx wrote {len(table)} eigenvalues but {len(z)} mode shapes")
    table["z_fraction"] = z
    table["kind"] = np.where(z < IN_PLANE_Z_FRACTION, "in-plane", "out-of-plane")
    return CalculixResult(table, deck, dat)


def parse_eigenvalues(dat: str) -> pd.DataFrame:
    """The ``E I G E N V A L U E   O U T P U T`` table of a CalculiX ``.dat`` file.

    Columns: mode, eigenvalue (omega^2, rad^2/s^2), omega_rad_s, freq_hz. Only the first
    table is read (a frequency step writes one).
    """
    start = dat.find("E I G E N V A L U E   O U T P U T")
    if start < 0:
        raise ValueError("no 'E I G E N V A L U E   O U T P U T' section in the .dat text")
    rows = []
    for line in dat[start:].splitlines()[1:]:
        match = _EIGEN_LINE.match(line)
        if match:
            rows.append([int(match[1]), *map(float, match.group(2, 3, 4))])
        elif rows and line.strip():
            break
    if not rows:
        raise ValueError("the eigenvalue section of the .dat text has no mode lines")
    return pd.DataFrame(rows, columns=["mode", "eigenvalue", "omega_rad_s", "freq_hz"])


def parse_frd_displacements(frd: str) -> list[np.ndarray]:
    """Displacements (n_nodes, 3) of every mode in a CalculiX ``.frd`` file (DISP blocks)."""
    modes: list[np.ndarray] = []
    current: list[list[float]] | None = None
    for line in frd.splitlines():
        if line.startswith(" -4  DISP"):
            current = []
        elif current is not None and line.startswith(" -1"):
            current.append([float(line[13 + 12 * k : 25 + 12 * k]) for k in range(3)])
        elif current is not None and line.startswith(" -3"):
            modes.append(np.array(current))
            current = None
    return modes


def z_fractions(displacements: list[np.ndarray]) -> np.ndarray:
    """Share of ``sum uz^2`` in ``sum |u|^2`` over all (expanded) nodes, per mode: about 0
    for an in-plane mode (only the Poisson thickness change moves in Z), about 1 for an
    out-of-plane mode."""
    return np.array([np.sum(u[:, 2] ** 2) / np.sum(u**2) for u in displacements])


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
    """
    n_modes = check.positive_int("n_modes", n_modes)
    check.choice("element", element, ELEMENTS)
    n_ask = 2 * n_modes + 4
    planar = not mesh.fixed.any()
    result = run(write_deck(mesh, n_ask, refine=refine, planar=planar))
    w = result.omega("in-plane")
    if len(w) < n_modes:
        raise RuntimeError(
            f"CalculiX found {len(w)} in-plane modes among its {n_ask} lowest, "
            f"fewer than the {n_modes} requested"
        )
    return w[:n_modes] ** 2, None


def ccx_version() -> str:
    """The version line ``ccx -v`` prints, e.g. "Version 2.20"."""
    exe = shutil.which(CCX)
    if exe is None:
        return "ccx not found"
    out = subprocess.run([exe, "-v"], capture_output=True, text=True, timeout=30).stdout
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
