"""Notebook 13's studies of the PD motor at the base joint (issue 22): the closed-loop root
locus against kp, the kd that maximises the first flexible mode's damping, the closed-loop
moves with and without a ZV shaper, their payload robustness and the fastest control within a
torque limit. The library computes (:func:`flexarm.closed_loop_modes`,
:func:`flexarm.motion.feedback.simulate_pd`); this module only tabulates and draws.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pandas as pd
from scipy.optimize import minimize_scalar

import flexarm as fa
from flexarm import _validate as check
from flexarm._threads import single_blas_thread
from flexarm.motion.feedback import simulate_pd
from flexarm.study.parameters import PARAMETER_RULES

#: The three moves of notebook 10a: (move, move time s, angle deg or None for a full turn).
MOVES_10A = (("rest-to-rest", 1.0, 90.0), ("rest-to-rest", 0.37, 90.0), ("turn", 2.0, None))


def _masses(name, value):
    items = [check.non_negative(f"{name}[{k}]", v, "kg") for k, v in enumerate(value)]
    if not items or any(b <= a for a, b in zip(items, items[1:], strict=False)):
        raise ValueError(f"{name} must be a non-empty increasing list of masses (kg), got {value}")
    return items


def _move_times(name, value):
    items = [check.positive(f"{name}[{k}]", v, "s") for k, v in enumerate(value)]
    if not items or any(b <= a for a, b in zip(items, items[1:], strict=False)):
        raise ValueError(f"{name} must be a non-empty increasing list of times (s), got {value}")
    return items


def _decades(name, value):
    lo, hi = (check.finite(f"{name}[{k}]", v) for k, v in enumerate(value))
    if not hi > lo:
        raise ValueError(
            f"{name} must be (low, high) exponents of 10 with low < high, got {value}"
        )
    return (lo, hi)


#: The rules of notebook 13's parameters (on top of the study's own).
CONTROL_RULES = {
    **PARAMETER_RULES,
    "kp": lambda n, v: check.positive(n, v, "N m/rad"),
    "kd": lambda n, v: check.positive(n, v, "N m s/rad"),
    "hub_inertia": lambda n, v: check.positive(n, v, "kg m^2"),
    "torque_limit": lambda n, v: check.positive(n, v, "N m"),
    "payloads": _masses,
    "move_times": _move_times,
    "kp_decades": _decades,
    "kd_decades": _decades,
}


def _modes(robot, kp, kd, nodes, n_modes=4):
    """The closed-loop modes, once per process for the same arguments (notebook 13 asks for
    some twice or three times: the ZV design frequency, the kd search's last point)."""
    key = (robot, kp, kd, nodes, n_modes)
    try:
        hash(key)
    except TypeError:  # an unhashable argument: no reuse
        return _closed_loop(*key)
    return _modes_kept(*key)


def _closed_loop(robot, kp, kd, nodes, n_modes):
    # one BLAS thread: the eigenproblem is small (2 x 120), threads only contend (measured
    # 0.05 s instead of 0.4-1.2 s per call on two cores)
    with single_blas_thread():
        return fa.closed_loop_modes(robot, kp=kp, kd=kd, nodes=nodes, n_modes=n_modes)


_modes_kept = functools.lru_cache(maxsize=512)(_closed_loop)


def first_oscillation(result) -> int:
    """Index of the lowest oscillatory mode (complex pole) of a :class:`ClosedLoopModes`: the
    first flexible mode; a real pole (the rigid rotation overdamped by kd) is skipped."""
    osc = np.flatnonzero(np.abs(result.poles.imag) > 0)
    if not len(osc):
        raise ValueError("no oscillatory closed-loop mode among those computed: give more n_modes")
    return int(osc[0])


def base_limits(robot, nodes: int) -> dict[str, np.ndarray]:
    """The first two frequencies of the clamped robot and the pinned one with its hub (rad/s;
    the pinned robot's first is its rigid rotation, 0), with their relative error estimates."""
    out = {}
    for base in ("clamped", "pinned"):
        r = fa.modal(dataclasses.replace(robot, base=base), nodes=nodes, n_modes=3)
        skip = 0 if base == "clamped" else 1
        out[base] = np.concatenate([[0.0] if skip else [], r.omega[skip : skip + 2]])[:2]
        est = np.zeros(3) if r.error_estimate is None else np.asarray(r.error_estimate)
        out[f"{base}_estimate"] = est[:2]
    return out


def root_locus(robot, kps, kd: float, nodes: int) -> pd.DataFrame:
    """Per kp: the two lowest closed-loop natural frequencies and their error estimates at
    kd = 0, and the first oscillatory mode's frequency and damping ratio at ``kd``."""
    rows = []
    for kp in kps:
        undamped = _modes(robot, kp, 0.0, nodes, 2)
        damped = _modes(robot, kp, kd, nodes, 4)
        i = first_oscillation(damped)
        rows.append(
            {
                "kp_N_m_rad": float(kp),
                "omega1_rad_s": undamped.omega[0],
                "omega2_rad_s": undamped.omega[1],
                "omega1_estimate": undamped.error_estimate[0],
                "omega2_estimate": undamped.error_estimate[1],
                "damped_omega1_rad_s": damped.omega[i],
                "zeta1": damped.damping_ratio[i],
            }
        )
    return pd.DataFrame(rows)


def rises_within_estimates(values, estimates) -> bool:
    """True if ``values`` never fall by more than the sum of the two neighbours' absolute error
    estimates (``estimates`` relative): monotonic increase within the solver's own errors."""
    v = np.asarray(values, float)
    e = np.asarray(estimates, float) * np.abs(v)
    return bool(np.all(np.diff(v) >= -(e[1:] + e[:-1])))


def zeta1(robot, kp: float, kd: float, nodes: int) -> float:
    """The damping ratio of the first oscillatory closed-loop mode."""
    r = _modes(robot, kp, kd, nodes)
    return float(r.damping_ratio[first_oscillation(r)])


def best_kd(robot, kp: float, nodes: int, bounds=(1.0, 1e4), grid: int = 25) -> dict:
    """The kd maximising :func:`zeta1` at ``kp``: a log grid over ``bounds`` brackets the
    maximum, then a bounded scalar search (Brent, on log10 kd) between the grid's neighbours.
    Returns kd, zeta1, the grid's best zeta1 and whether the optimum is inside the bracket."""
    lo, hi = np.log10(bounds[0]), np.log10(bounds[1])
    xs = np.linspace(lo, hi, grid)
    zs = np.array([zeta1(robot, kp, 10**x, nodes) for x in xs])
    k = int(np.argmax(zs))
    a, b = xs[max(k - 1, 0)], xs[min(k + 1, grid - 1)]
    found = minimize_scalar(
        lambda x: -zeta1(robot, kp, 10**x, nodes),
        bounds=(a, b),
        method="bounded",
        options={"xatol": 1e-5},
    )
    r = _modes(robot, kp, 10**found.x, nodes)
    i = first_oscillation(r)
    return {
        "kd": float(10**found.x),
        "zeta1": float(-found.fun),
        "grid_best": float(zs[k]),
        "interior": bool(0 < k < grid - 1),
        "omega_n": float(r.omega[i]),
        "omega_d": float(r.poles[i].imag),
        "grid": pd.DataFrame({"kd_N_m_s_rad": 10**xs, "zeta1": zs}),
    }


def run(robot, control: dict, move, move_time, angle, **kwargs):
    """One closed-loop run's figures of merit (``control``: kp, kd, shaper, design_omega).

    A run with the same arguments is made once per process (the moves table, the payload
    table at 0 kg and the torque study share 12 of notebook 13's 52 runs; ``simulate_pd`` is
    deterministic): each call returns a new dict of the same numbers."""
    key = (robot, move, move_time, angle, *(tuple(sorted(d.items())) for d in (control, kwargs)))
    return dict(_run(*key))


@functools.cache
def _run(robot, move, move_time, angle, control: tuple, kwargs: tuple) -> dict:
    s = simulate_pd(
        robot, move=move, move_time=move_time, angle_deg=angle, **dict(control), **dict(kwargs)
    ).summary()
    return {
        "settling_time_s": np.nan if s["settling_time_s"] is None else s["settling_time_s"],
        "peak_torque_N_m": s["peak_torque_N_m"],
        "residual_mm": 1e3 * s["residual_amplitude_m"],
        "hub_overshoot_deg": s["hub_overshoot_deg"],
    }


def moves_table(robot, controls: dict, moves=MOVES_10A, settle: float = 2.0) -> pd.DataFrame:
    """Every control on every move: settling time to 1 mm, peak torque, residual."""
    rows = []
    for move, T, angle in moves:
        for name, control in controls.items():
            label = f"{move} {T:g} s" + ("" if angle is None else f" {angle:g} deg")
            rows.append(
                {
                    "move": label,
                    "control": name,
                    **run(robot, control, move, T, angle, settle=settle),
                }
            )
    return pd.DataFrame(rows)


def payload_table(robot, controls: dict, masses, move, settle: float = 2.0) -> pd.DataFrame:
    """Every control (designed without payload) on ``move`` = (move, T, angle) with each tip
    mass (kg)."""
    rows = []
    for m in masses:
        loaded = dataclasses.replace(robot, tip_mass=float(m))
        for name, control in controls.items():
            rows.append(
                {
                    "tip_mass_kg": float(m),
                    "control": name,
                    **run(loaded, control, *move, settle=settle),
                }
            )
    return pd.DataFrame(rows)


def torque_study(robot, controls: dict, move_times, angle: float, limit: float, **kwargs):
    """Every control on the rest-to-rest move of ``angle`` at each move time, unsaturated:
    settling time (from the move's start), peak torque and whether it stays within ``limit``
    (``kwargs``: :func:`~flexarm.motion.feedback.simulate_pd`'s, ``settle`` 2 s by default)."""
    kwargs.setdefault("settle", 2.0)
    rows = []
    for T in move_times:
        for name, control in controls.items():
            res = run(robot, control, "rest-to-rest", T, angle, **kwargs)
            rows.append({"move_time_s": float(T), "control": name, **res})
    table = pd.DataFrame(rows)
    table["within_limit"] = table.peak_torque_N_m <= limit
    return table


def fastest_within(table: pd.DataFrame) -> pd.DataFrame:
    """Per control, the run of :func:`torque_study` within the torque limit that settles
    first (rows of ``table``, ascending settling time)."""
    ok = table[table.within_limit & table.settling_time_s.notna()]
    best = ok.loc[ok.groupby("control", sort=False).settling_time_s.idxmin()]
    return best.sort_values("settling_time_s").reset_index(drop=True)


def locus_figure(locus: pd.DataFrame, limits: dict, kd: float):
    """(a) the two lowest closed-loop frequencies against kp (kd = 0) between the pinned and
    clamped limits; (b) the first oscillatory mode's damping ratio at ``kd``."""
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10.0, 3.8))
    kp = locus.kp_N_m_rad
    for k, c in ((1, "C0"), (2, "C1")):
        a.semilogx(kp, locus[f"omega{k}_rad_s"], color=c, label=f"closed loop, mode {k} (kd = 0)")
        a.axhline(limits["clamped"][k - 1], color=c, ls="--", lw=1, label=f"clamped, mode {k}")
        a.axhline(limits["pinned"][k - 1], color=c, ls=":", lw=1, label=f"pinned, mode {k}")
    a.set(xlabel="kp (N m/rad)", ylabel="ω (rad/s)", title="(a) root locus: natural frequencies")
    a.legend(fontsize=7)
    b.semilogx(kp, locus.zeta1, color="C2")
    b.set(
        xlabel="kp (N m/rad)",
        ylabel="ζ1",
        title=f"(b) first flexible mode's damping, kd = {kd:g} N m s/rad",
    )
    fig.tight_layout()
    return fig


def comparison_figure(table: pd.DataFrame, x: str, xlabel: str):
    """Settling time and peak torque of each control against ``x`` (a column of ``table``)."""
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10.0, 3.6))
    for name, group in table.groupby("control", sort=False):
        a.plot(group[x], group.settling_time_s, "o-", label=name)
        b.plot(group[x], group.peak_torque_N_m, "o-", label=name)
    a.set(xlabel=xlabel, ylabel="settling time to 1 mm (s)")
    b.set(xlabel=xlabel, ylabel="peak motor torque (N m)")
    a.legend(fontsize=7)
    fig.tight_layout()
    return fig


__all__ = [
    "CONTROL_RULES",
    "MOVES_10A",
    "base_limits",
    "best_kd",
    "comparison_figure",
    "fastest_within",
    "first_oscillation",
    "locus_figure",
    "moves_table",
    "payload_table",
    "rises_within_estimates",
    "root_locus",
    "run",
    "torque_study",
    "zeta1",
]
