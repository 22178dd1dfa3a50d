"""The one error of the reference solvers: an input they cannot solve trustworthily.

:class:`ReferenceSolverError` is raised, with a one-line message that names the cause and a
method to use instead, when a reference solver (``exact``, ``opensees``, ``calculix``) cannot
give a trustworthy answer: floating-point overflow in the exact dynamic stiffness, a root
search that exceeds its iteration cap, an external program that fails or times out. Input it
cannot accept at all (too many modes for the mesh, too coarse a mesh) is a ValueError.
"""

from __future__ import annotations


class ReferenceSolverError(RuntimeError):
    """A reference solver failed on this input; the message (one line) says why and what to
    use instead."""


def one_line(text: str, limit: int = 200) -> str:
    """``text`` on one line (whitespace runs collapsed), cut to ``limit`` characters.

    >>> one_line("  *ERROR in   e_c3d:\\n nonpositive jacobian  ")
    '*ERROR in e_c3d: nonpositive jacobian'
    """
    flat = " ".join(str(text).split())
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."


__all__ = [
    "ReferenceSolverError",
    "one_line",
]
