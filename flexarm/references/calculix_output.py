"""Reading CalculiX's output: the eigenvalue table of the ``.dat`` file, the mode shapes of
the ``.frd`` file, and the messages and model size ccx prints (used by
:mod:`flexarm.references.calculix`)."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

import numpy as np

from .errors import one_line

if TYPE_CHECKING:
    import pandas as pd

_EIGEN_LINE = re.compile(r"^\s*(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$")


def ccx_message(stdout: str, stderr: str = "") -> str:
    """The last meaningful message of a ccx run, on one line: its last ``*ERROR`` (with the
    indented lines that continue it), else its last line that is not progress chatter.

    >>> ccx_message(" Using up to 1 cpu\\n *ERROR in calinput: no density\\n    was assigned\\n")
    '*ERROR in calinput: no density was assigned'
    """
    lines = (stdout + "\n" + stderr).splitlines()
    errors = [k for k, line in enumerate(lines) if "*ERROR" in line]
    if errors:
        k = errors[-1]
        block = [lines[k]]
        for line in lines[k + 1 :]:
            if not line.strip() or not line.startswith((" ", "\t")) or "*" in line:
                break
            block.append(line)
        return one_line(" ".join(block), 160)
    chatter = ("Using up to", "Job finished", "Total CalculiX Time", "____")
    meaningful = [line for line in lines if line.strip() and not line.strip().startswith(chatter)]
    return one_line(meaningful[-1], 160) if meaningful else "no output"


def equations(stdout: str) -> int | None:
    """The "number of equations" of ccx's model (its free DOF), from its output."""
    found = re.search(r"number of equations\s*\n\s*(\d+)", stdout)
    return int(found[1]) if found else None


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
    import pandas as pd  # on first use: `import flexarm` stays light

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


__all__ = [
    "ccx_message",
    "equations",
    "parse_eigenvalues",
    "parse_frd_displacements",
    "z_fractions",
]
