"""flexarm against the peer codes of notebook 08b: OpenSeesPy on the same mesh (must agree to
round-off) and CalculiX's 3-D body against the exact beams, and the README's summary."""

from __future__ import annotations

import numpy as np
import pandas as pd

from flexarm.study.readme import paragraph


def agreement(a, b) -> list[str]:
    """``|a / b - 1|`` per mode as text, ``"< 1e-8"`` at round-off."""
    d = np.abs(a / b - 1)
    return ["< 1e-8" if x < 1e-8 else f"{x:.1e}" for x in d]


def peer_table(same_mesh: dict) -> pd.DataFrame:
    """flexarm and OpenSeesPy frequencies (rad/s) by mode, from ``same_mesh``: element name
    ("euler-bernoulli", "timoshenko") -> (flexarm omega, OpenSees omega)."""
    eb, timo = same_mesh["euler-bernoulli"], same_mesh["timoshenko"]
    return pd.DataFrame(
        {
            "flexarm EB": eb[0],
            "OpenSees EB": eb[1],
            "flexarm Timoshenko": timo[0],
            "OpenSees Timoshenko": timo[1],
        },
        index=pd.RangeIndex(1, len(eb[0]) + 1, name="mode"),
    )


def peer_display(table: pd.DataFrame, same_mesh: dict) -> pd.DataFrame:
    """:func:`peer_table` to 4 decimals with the :func:`agreement` of each element."""
    shown = table.round(4).astype(object)
    shown["|rel. diff.| EB"] = agreement(*same_mesh["euler-bernoulli"])
    shown["|rel. diff.| Timoshenko"] = agreement(*same_mesh["timoshenko"])
    return shown


def calculix_table(eb_exact, timo, ccx_21, ccx_fine) -> pd.DataFrame:
    """Exact Euler-Bernoulli and Timoshenko frequencies beside CalculiX's 21-node and fine runs
    (rad/s), with the fine run's relative difference (%) to each beam, by mode."""
    table = pd.DataFrame(
        {
            "exact EB": eb_exact,
            "exact Timoshenko": timo,
            "CalculiX 21 nodes": ccx_21,
            "CalculiX fine": ccx_fine,
        },
        index=pd.RangeIndex(1, len(eb_exact) + 1, name="mode"),
    )
    table["CalculiX fine / Timoshenko - 1 (%)"] = 100 * (
        table["CalculiX fine"] / table["exact Timoshenko"] - 1
    )
    table["CalculiX fine / exact EB - 1 (%)"] = 100 * (
        table["CalculiX fine"] / table["exact EB"] - 1
    )
    return table


def codes_findings(eb_exact, timo, slender_arm: float, ccx_fine, out_of_plane) -> str:
    """The README's summary of notebook 08b: Timoshenko's lowering of omega1 and omega6 for the
    ``slender_arm`` (L/r), OpenSeesPy's round-off agreement, CalculiX's fine in-plane
    frequencies ``ccx_fine`` and out-of-plane ones ``out_of_plane`` (rad/s)."""
    items = [
        "- **Timoshenko** (`element='timoshenko'`, exact and FEM): shear and rotary inertia "
        "lower ω1 by "
        f"{100 * (1 - timo[0] / eb_exact[0]):.2f} % and ω6 by "
        f"{100 * (1 - timo[-1] / eb_exact[-1]):.1f} % for this "
        f"slender arm (L/r ≈ {slender_arm:.0f}); exact Timoshenko: {timo[0]:.6g} … "
        f"{timo[-1]:.6g} rad/s (notebook 08b).",
        "- **OpenSeesPy** (`method='opensees'`) runs the same mesh with `elasticBeamColumn "
        "-cMass`, whose "
        "consistent mass is Eq. 3's element: it agrees to round-off (better than 1e-8 on six "
        "modes, with either element).",
        "- **CalculiX 2.20** (`method='calculix'`, decks and results cached in "
        "`data/reference/`) is our "
        "stand-in for the paper's Abaqus column: an Abaqus-format deck (B32R beams, the 0.04 m "
        "× 0.03 m rectangle "
        "of Table I's S and I) solved as a 3-D body by a code nobody here wrote. Its in-plane "
        "modes converge to "
        f"{' / '.join(f'{w:.2f}' for w in ccx_fine[:3])} rad/s (exact "
        "Timoshenko: "
        f"{' / '.join(f'{w:.2f}' for w in timo[:3])}); it also finds the out-of-plane modes, "
        f"{' / '.join(f'{w:.1f}' for w in out_of_plane[:3])} rad/s.",
    ]
    return "\n".join(paragraph(t, indent="  ") for t in items)


__all__ = [
    "agreement",
    "calculix_table",
    "codes_findings",
    "peer_display",
    "peer_table",
]
