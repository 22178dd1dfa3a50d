"""flexarm's linear and coupled models against Exudyn, move by move (notebook
``10a_end_of_arm_dynamics``): the table of peak, residual and ZV reduction, the attribution of
the difference to each coupling term, and the move times where large deflection matters.

Every function runs flexarm's models. Exudyn's run of the same arguments is made once per process
(:func:`exudyn_run`: the attribution and the deflection range repeat 5 of notebook 10a's 18
Exudyn runs), and read from the cache of Exudyn's histories when it holds that very run
(:func:`~flexarm.study.verification.exudyn_runs.stored_or_live`). flexarm runs at its default
step (T1/64, :meth:`~flexarm.motion.RotatingArm.simulate`), Exudyn at
:data:`~flexarm.motion.multibody.EXUDYN_DT`, both as ``python -m flexarm simulate`` does.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable

import numpy as np
import pandas as pd

from flexarm.model import Manipulator
from flexarm.motion.commands import command_for, shape
from flexarm.motion.coupled import Coupling
from flexarm.motion.multibody import MultibodyResponse, simulate_exudyn
from flexarm.motion.response import Response
from flexarm.motion.rotating import RotatingArm
from flexarm.motion.shapers import make_shaper
from flexarm.study.dynamics_moves import (
    DEFLECTION_TIMES,
    FINE_DT,
    MOVES_COMPARED,
    SHAPERS_COMPARED,
)
from flexarm.study.verification.exudyn_runs import stored_or_live

#: The models side by side: flexarm's two physics and Exudyn's geometrically exact cables.
MODELS = ("linear", "coupled", "exudyn")
#: One coupling group at a time on top of the linear model (:class:`Coupling`'s fields).
TERMS = {
    "weight prestress": Coupling(True, False, False, False),
    "centrifugal pair": Coupling(False, True, False, False),
    "Coriolis": Coupling(False, False, True, False),
    "alpha x u": Coupling(False, False, False, True),
}


def _move_label(move: str, move_time: float, angle_deg: float | None) -> str:
    """``"90° in 1 s"`` or ``"turn in 2 s"``.

    >>> _move_label("rest-to-rest", 0.37, 90.0), _move_label("turn", 2.0, None)
    ('90° in 0.37 s', 'turn in 2 s')
    """
    if move == "turn":
        return f"turn in {move_time:g} s"
    return f"{angle_deg:g}° in {move_time:g} s"


@functools.cache
def exudyn_run(
    manipulator: Manipulator,
    move: str,
    move_time: float,
    angle_deg: float | None,
    shaper: str,
    gravity: float,
    dt: float | None = None,
) -> MultibodyResponse:
    """:func:`~flexarm.motion.multibody.simulate_exudyn` of these arguments (at its default step
    or ``dt``), computed once (the same response object for the same arguments: Exudyn's run
    is deterministic), its history read from the cache if the cache holds this run."""
    return simulate_exudyn(
        manipulator,
        move=move,
        move_time=move_time,
        angle_deg=angle_deg,
        shaper=shaper,
        gravity=gravity,
        dt=dt,
        runner=stored_or_live,
    )


def _run_models(
    arm: RotatingArm, move: str, move_time: float, angle_deg: float | None, shaper: str
) -> dict:
    """The responses of the three :data:`MODELS` to one (shaped) move, by model name.

    The shaper is designed as :func:`flexarm.motion.simulate` designs it for each physics
    (:meth:`RotatingArm.design_omega`): on the linear omega1 for "linear", on the prestressed
    omega1 at the start for "coupled" and for Exudyn (which gets the coupled command).
    """
    base = command_for(move, move_time, angle_deg)
    runs: dict[str, Response | MultibodyResponse] = {}
    for physics in ("linear", "coupled"):
        w = arm.design_omega(base, physics)
        runs[physics] = arm.simulate(shape(base, make_shaper(shaper, w, 0.0)), physics=physics)
    runs["exudyn"] = exudyn_run(arm.body, move, move_time, angle_deg, shaper, arm.gravity)
    return runs


def compare_models(
    manipulator: Manipulator,
    moves: Iterable[tuple[str, float, float | None]] = MOVES_COMPARED,
    shapers: Iterable[str] = SHAPERS_COMPARED,
    nodes: int | None = None,
) -> tuple[pd.DataFrame, dict]:
    """Peak error, residual vibration, u/L and ZV reduction of each model for each move.

    Returns ``(table, runs)``: the DataFrame indexed by (move, shaper, model) with
    ``peak_error_m``, ``residual_m``, ``deflection_ratio``, ``design_omega_rad_s`` (NaN
    unshaped), ``vs_exudyn_percent`` (residual relative to Exudyn's) and
    ``reduction_percent`` (1 - shaped / unshaped residual of the same model), and the
    responses by (move, shaper, model).
    """
    arm = RotatingArm(manipulator, nodes=nodes)
    rows, runs = [], {}
    for move, move_time, angle in moves:
        label = _move_label(move, move_time, angle)
        for shaper in shapers:
            for model, r in _run_models(arm, move, move_time, angle, shaper).items():
                runs[label, shaper, model] = r
                design = r.summary()["design_omega_rad_s"]
                rows.append(
                    (label, shaper, model, r.peak_error, r.residual_amplitude,
                     r.deflection_ratio, np.nan if design is None else design)
                )  # fmt: skip
    columns = ["move", "shaper", "model", "peak_error_m", "residual_m", "deflection_ratio"]
    table = pd.DataFrame(rows, columns=[*columns, "design_omega_rad_s"])
    table = table.set_index(["move", "shaper", "model"])
    exudyn = table.residual_m.xs("exudyn", level="model")
    ratio = table.residual_m / exudyn.reindex(table.index.droplevel("model")).to_numpy()
    table["vs_exudyn_percent"] = 100 * (ratio - 1)
    plain = table.residual_m.xs("none", level="shaper")
    unshaped = plain.reindex(table.index.droplevel("shaper")).to_numpy()
    table["reduction_percent"] = 100 * (1 - table.residual_m / unshaped)
    return table, runs


#: Decimals of ``vs_exudyn_percent`` in the published table: a shaped residual is ~1e-3 of
#: the unshaped one and carries ~1e-3 percentage points of round-off (measured between BLAS
#: kernels), so it is published to whole percents; an unshaped one to 0.01 points.
SHAPED_DECIMALS, UNSHAPED_DECIMALS = 0, 2


def published(table):
    """:func:`compare_models`'s table with ``vs_exudyn_percent`` rounded row by row to the
    decimals its residual supports (:data:`SHAPED_DECIMALS`, :data:`UNSHAPED_DECIMALS`)."""
    shaped = table.index.get_level_values("shaper") != "none"
    gap = table.vs_exudyn_percent
    rounded = gap.round(UNSHAPED_DECIMALS).where(~shaped, gap.round(SHAPED_DECIMALS))
    return table.assign(vs_exudyn_percent=rounded + 0.0)


def attribution(arm: RotatingArm, move: str, move_time: float, angle_deg: float | None):
    """The residual of the linear model, of the linear model plus one coupling term at a time
    (:data:`TERMS`), of the coupled model and of Exudyn, with each one's change from linear.

    Returns a DataFrame indexed by the model, columns ``residual_m`` and
    ``change_percent`` (relative to the linear residual).
    """
    command = command_for(move, move_time, angle_deg)
    rows = [("linear", arm.simulate(command, physics="linear").residual_amplitude)]
    for name, coupling in TERMS.items():
        r = arm.simulate(command, physics="coupled", coupling=coupling)
        rows.append((f"linear + {name}", r.residual_amplitude))
    rows.append(("coupled (all terms)", arm.simulate(command).residual_amplitude))
    exudyn = exudyn_run(arm.body, move, move_time, angle_deg, "none", arm.gravity)
    rows.append(("Exudyn (geometrically exact)", exudyn.residual_amplitude))
    table = pd.DataFrame(rows, columns=["model", "residual_m"]).set_index("model")
    table["change_percent"] = 100 * (table.residual_m / rows[0][1] - 1)
    return table


def deflection_range(
    arm: RotatingArm, move_times: Iterable[float] = DEFLECTION_TIMES, angle_deg: float = 90.0
) -> pd.DataFrame:
    """Unshaped rest-to-rest moves of each duration by the three models: residual, u/L (of the
    coupled model) and each flexarm model's residual relative to Exudyn's (DataFrame indexed
    by ``move_time_s``)."""
    rows = []
    for T in move_times:
        runs = _run_models(arm, "rest-to-rest", float(T), angle_deg, "none")
        res = {m: r.residual_amplitude for m, r in runs.items()}
        rows.append((float(T), res["linear"], res["coupled"], res["exudyn"],
                     runs["coupled"].deflection_ratio))  # fmt: skip
    table = pd.DataFrame(
        rows,
        columns=["move_time_s", "linear_m", "coupled_m", "exudyn_m", "deflection_ratio"],
    ).set_index("move_time_s")
    for model in ("linear", "coupled"):
        table[f"{model}_vs_exudyn_percent"] = 100 * (table[f"{model}_m"] / table.exudyn_m - 1)
    return table


def readme_summary(
    table: pd.DataFrame, terms: pd.DataFrame, points: pd.DataFrame, upright: float
) -> str:
    """The README's dynamics paragraph, with the numbers of :func:`compare_models`,
    :func:`attribution` (by move) and :func:`deflection_range`, and ``upright``, the relative
    change of omega1 by the weight's prestress with the arm up (notebook 10a writes it)."""
    moves = list(dict.fromkeys(table.index.get_level_values("move")))
    none = table.xs("none", level="shaper")
    off = none.vs_exudyn_percent.abs().unstack("model")
    first, fast, turn = moves[0], moves[1], moves[2]
    reduction = table.reduction_percent.xs("zv", level="shaper")
    res = table.residual_m
    change = terms.change_percent.unstack("move")
    small = points[points.deflection_ratio <= 0.10].coupled_vs_exudyn_percent.abs().max()
    minor = change.loc[["linear + Coriolis", "linear + alpha x u"]].abs().max().max()
    return (
        f"The weight's prestress changes ω1 by {100 * upright:+.2f} % with the straight arm "
        f"pointing up. A {turn} moves the end of the arm up to "
        f"{1e3 * none.peak_error_m[turn, 'coupled']:.1f} mm off the rigid path and leaves a "
        f"{1e3 * res[turn, 'none', 'coupled']:.2f} mm vibration at ω1. flexarm's coupled model "
        f"(the default) puts the residual vibration after the 90° moves in 1 s and 0.37 s and "
        f"the 2 s turn within {off.coupled.max():.2f} % of the multibody code Exudyn's, where "
        f"the linear model is off by up to {off.linear.max():.1f} %. A ZV input shaper "
        f"designed on the prestressed ω1 cuts the residual of the move of {first} from "
        f"{1e3 * res[first, 'none', 'exudyn']:.2f} mm to "
        f"{1e6 * res[first, 'zv', 'exudyn']:.1f} µm, a reduction of "
        f"{reduction[first, 'exudyn']:.2f} % as Exudyn gives it "
        f"({reduction[first, 'coupled']:.2f} % by the coupled model; the linear model's "
        f"{reduction[first, 'linear']:.2f} % is too optimistic). Of the terms the linear "
        f"model neglects, the weight's prestress changes the residual of {first} by "
        f"{change.loc['linear + weight prestress', first]:+.1f} % (it does not vanish for "
        f"slow moves), the centrifugal pair that of {fast} by "
        f"{change.loc['linear + centrifugal pair', fast]:+.1f} %, Coriolis and α×u each by "
        f"at most {minor:.2g} %; up to deflections of 10 % of the robot's length "
        f"the coupled model stays within {small:.2f} % of Exudyn (large deflection matters "
        f"beyond)."
    )


__all__ = [
    "DEFLECTION_TIMES",
    "FINE_DT",
    "MODELS",
    "MOVES_COMPARED",
    "SHAPERS_COMPARED",
    "TERMS",
    "attribution",
    "compare_models",
    "deflection_range",
    "exudyn_run",
    "published",
    "readme_summary",
]
