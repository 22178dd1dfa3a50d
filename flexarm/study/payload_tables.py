"""The tables, grids and README block of notebook ``12_payload_and_hub``, built from the studies
of :mod:`flexarm.study.payload` (payload frequencies, spring base, shaper robustness)."""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from flexarm import _validate as check
from flexarm.model import Manipulator
from flexarm.motion.coupled import PHYSICS
from flexarm.motion.shapers import SHAPERS, make_shaper, shaper_residual, tolerance_band, zv_shaper
from flexarm.study.payload import LEVEL, stiffness_for, tolerated_payload, worst_residual

from .parameters import declared

#: The rules of notebook 12's own parameters (``rules=`` of ``study.check_parameters``): the
#: payloads are tip masses (:data:`flexarm.spec.INPUTS`, here > 0), the quick move a move time.
PARAMETER_RULES: dict = {
    "physics": PHYSICS,
    "max_payload": declared("tip_mass", positive=True),
    "payload_step": declared("tip_mass", positive=True),
    "quick_move_time": declared("move_time"),
    "quick_angle_deg": check.angle,
}


def payload_grid(max_payload: float, step: float) -> np.ndarray:
    """The payload masses 0, step, ... up to ``max_payload`` (kg), rounded to 1e-6 kg so that
    0.5 kg is a grid label."""
    return np.round(np.arange(0.0, max_payload + step / 2, step), 6)


def zv_band(level: float = LEVEL) -> tuple[float, float]:
    """The band of ``omega_1 / omega_d`` in [0.9, 1.1] over which the one-mode residual of a ZV
    shaper, ``|cos(pi omega_1 / 2 omega_d)|``, stays at most ``level``."""
    q = np.linspace(0.9, 1.1, 2001)
    return tolerance_band(q, shaper_residual(zv_shaper(1.0), q), level)


def inertia_change(by_inertia: pd.DataFrame) -> pd.DataFrame:
    """Relative change of omega_1 and omega_2 per tip mass from zero to the largest tip rotary
    inertia of a :func:`~flexarm.study.payload.payload_frequencies` table (columns
    ``omega1_change``, ``omega2_change``, indexed by ``tip_mass_kg``)."""
    cols = ["omega1_rad_s", "omega2_rad_s"]
    j = by_inertia.tip_inertia_kg_m2
    end = by_inertia[j == j.max()].set_index("tip_mass_kg")
    start = by_inertia[j == 0.0].set_index("tip_mass_kg")
    change = end[cols] / start[cols] - 1
    return change.rename(columns=lambda c: c.replace("rad_s", "change"))


def stiffness_table(sweeps: dict) -> pd.DataFrame:
    """The spring-base sweeps ``{J: stiffness_sweep(...)}`` stacked, with ``hub_inertia_kg_m2``."""
    parts = [s.assign(hub_inertia_kg_m2=J) for J, s in sweeps.items()]
    return pd.concat(parts, ignore_index=True)


def limits_table(limits: dict) -> pd.DataFrame:
    """The clamped and pinned limits and J_base of ``{J: base_limits(...)}``, one column per J."""
    return pd.DataFrame(
        {
            f"J = {J:g} kg m^2": {
                "clamped omega1": v["clamped"][0],
                "clamped omega2": v["clamped"][1],
                "pinned omega (first elastic)": v["pinned"][0],
                "J_base (kg m^2)": v["J_base"],
            }
            for J, v in limits.items()
        }
    )


def servo_stiffness_table(
    robot: Manipulator, fractions: ArrayLike, nodes: int | None = None
) -> pd.DataFrame:
    """The servo stiffness k (N m/rad) at which omega_1 reaches each fraction of the clamped
    value (:func:`~flexarm.study.payload.stiffness_for`), and k in units of the first arm's
    bending stiffness ``EI / L``; indexed by the fraction."""
    arm = robot.arms[0]
    ei_over_l = arm.E * arm.inertia / arm.length
    needed = {float(f): stiffness_for(robot, float(f), nodes) for f in np.atleast_1d(fractions)}
    in_ei = {f: k / ei_over_l for f, k in needed.items()}
    table = pd.DataFrame({"k (N m/rad)": needed, "k / (EI / L)": in_ei})
    return table.rename_axis("omega1 / clamped omega1")


def tolerance_table(robust: pd.DataFrame, shapers=("zv", "zvd")) -> pd.DataFrame:
    """Per shaper of a :func:`~flexarm.study.payload.payload_robustness` table: the largest
    payload (kg) tolerated at 5 % from 0 kg (:func:`tolerated_payload`) and ``omega_1 /
    omega_d`` there (interpolated)."""
    tol = {s: tolerated_payload(robust.tip_mass_kg, robust[f"{s}_relative"])[1] for s in shapers}
    ratio = {s: np.interp(tol[s], robust.tip_mass_kg, robust.frequency_ratio) for s in tol}
    return pd.DataFrame({"payload tolerated (kg)": tol, "omega1 / omega_d there": ratio})


def closed_form_gap(robust: pd.DataFrame, shapers=("zv", "zvd")) -> float:
    """The largest distance between the simulated relative residual and the one-mode closed
    form (:func:`shaper_residual`) over the payloads and ``shapers`` of a robustness table."""
    return max((robust[f"{s}_relative"] - robust[f"{s}_closed_form"]).abs().max() for s in shapers)


def payload_at(omega: float, robust: pd.DataFrame) -> float:
    """The payload (kg) whose omega_1 is ``omega`` (rad/s), interpolated in a robustness table
    (omega_1 falls with the payload)."""
    return float(np.interp(omega, robust.omega1_rad_s[::-1], robust.tip_mass_kg[::-1]))


def design_summary(designs: dict, shapers=("zv", "zvd")) -> pd.DataFrame:
    """The worst relative residual over the payload range and the delay (s) of each shaper
    designed at each ``{label: (omega_d, payload_robustness table)}``."""
    rows = []
    for label, (w, table) in designs.items():
        for s in shapers:
            shaper = make_shaper(check.choice("shaper", s, SHAPERS[1:]), w)
            assert shaper is not None  # "none" is refused above
            rows.append(
                {
                    "design": f"{s.upper()} at {label}",
                    "omega_d (rad/s)": w,
                    "worst V over the range": worst_residual(table, f"{s}_relative")[0],
                    "delay (s)": shaper.duration,
                }
            )
    return pd.DataFrame(rows).set_index("design")


def move_residual_table(masses: ArrayLike, zero: pd.DataFrame, mid: pd.DataFrame, m_mid: float):
    """Absolute residual (m) of a move, unshaped and shaped, per payload: ZV and ZVD designed at
    0 kg (``zero``, a robustness table) and ZVD designed at ``m_mid`` kg (``mid``)."""
    return pd.DataFrame(
        {
            "tip_mass_kg": masses,
            "unshaped": zero.unshaped_residual_m,
            "ZV at 0 kg": zero.unshaped_residual_m * zero.zv_relative,
            "ZVD at 0 kg": zero.unshaped_residual_m * zero.zvd_relative,
            f"ZVD at {m_mid:.2f} kg": mid.unshaped_residual_m * mid.zvd_relative,
        }
    )


def readme_block(
    by_mass: pd.DataFrame,
    sweep: pd.DataFrame,
    servo: pd.DataFrame,
    tolerance: pd.DataFrame,
    worst: pd.Series,
    m_mid: float,
    max_payload: float,
) -> str:
    """The README's ``payload`` block (a Markdown table) from the notebook's tables: payload
    frequencies, spring-base sweep (J = 0), servo stiffness for 95 %, tolerated payloads and
    the worst residuals of ZV at 0 kg and ZVD at ``m_mid`` (first and last of ``worst``).
    Each row names its robot: the frequencies are the Table I robot's (theta2 = -15 deg), the
    shaper rows the straight robot's of Section VI (theta2 = 0)."""
    w = by_mass.omega1_rad_s
    half = by_mass.set_index("tip_mass_kg").loc[0.5]
    soft, stiff = sweep.iloc[0], sweep.iloc[-1]
    k95, ei95 = servo.loc[0.95]
    tol = tolerance["payload tolerated (kg)"]
    ks = (soft.base_stiffness_Nm_rad, stiff.base_stiffness_Nm_rad)
    rows = [
        (
            f"Table I robot: omega1 with 0 / 0.5 / {max_payload:g} kg at the tip (rad/s)",
            f"{w.iloc[0]:.2f} / {half.omega1_rad_s:.2f} / {w.iloc[-1]:.2f}",
        ),
        ("Table I robot: omega1 change with 0.5 kg", f"{100 * half.omega1_change:.1f} %"),
        (
            f"Table I robot, spring base: omega1 at k = {ks[0]:g} / {ks[1]:.0e} N m/rad (rad/s)",
            f"{soft.omega1_rad_s:.3f} / {stiff.omega1_rad_s:.2f}",
        ),
        (
            "Table I robot: servo stiffness for 95 % of the clamped omega1",
            f"{k95:.3g} N m/rad ({ei95:.0f} EI/L)",
        ),
        (
            "straight robot (theta2 = 0): payload tolerated at V <= 5 %, ZV / ZVD designed at "
            "0 kg",
            f"{tol['zv']:.2f} / {tol['zvd']:.2f} kg",
        ),
        (
            f"straight robot: worst V over 0-{max_payload:g} kg, ZV at 0 kg / ZVD at "
            f"{m_mid:.2f} kg",
            f"{100 * worst.iloc[0]:.0f} % / {100 * worst.iloc[-1]:.1f} %",
        ),
    ]
    head = "| Payload, hub and shaper robustness (notebook 12) | value |\n|---|---|\n"
    return head + "\n".join(f"| {k} | {v} |" for k, v in rows)


__all__ = [
    "PARAMETER_RULES",
    "closed_form_gap",
    "design_summary",
    "inertia_change",
    "limits_table",
    "move_residual_table",
    "payload_at",
    "payload_grid",
    "readme_block",
    "servo_stiffness_table",
    "stiffness_table",
    "tolerance_table",
    "zv_band",
]
