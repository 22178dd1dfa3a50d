"""Payload, hub and joint stiffness (notebook ``12_payload_and_hub``): what the paper's clamped,
payload-free robot leaves out, and how much of it an input shaper designed for the first
frequency tolerates.

* :func:`payload_frequencies`: omega_1, omega_2 (Eq. 11) against the tip mass and rotary inertia.
* :func:`stiffness_sweep`, :func:`base_limits`, :func:`stiffness_for`: the base between pinned
  and clamped, a servo of rotational stiffness k with the hub inertia J on it
  (``base="spring"``); its limits are the pinned base (k -> 0: the rigid rotation becomes the
  oscillator ``omega^2 = k / J_base``, the elastic modes the pinned ones) and the clamped base
  (k -> infinity).
* :func:`payload_robustness`, :func:`tolerated_payload`: the residual vibration of a base move
  (:class:`~flexarm.motion.RotatingArm`) shaped by ZV or ZVD designed at one payload and run
  with another, relative to the unshaped move of that payload, with the closed form of
  :func:`~flexarm.motion.shapers.shaper_residual` at the first frequency beside it.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pandas as pd
import scipy.optimize as so
from numpy.typing import ArrayLike

from flexarm import _validate as check
from flexarm.analysis import modal
from flexarm.assembly import global_matrices
from flexarm.mesh import mesh_model
from flexarm.model import Manipulator
from flexarm.motion.arm_reuse import rotating_arm
from flexarm.motion.commands import Cycloidal, shape
from flexarm.motion.coupled import DEFAULT_PHYSICS, PHYSICS
from flexarm.motion.rotating import RotatingArm
from flexarm.motion.shapers import SHAPERS, make_shaper, shaper_residual

#: Relative residual (shaped over unshaped) counted as tolerated (Singer & Seering's 5 %).
LEVEL = 0.05


def _omegas(robot: Manipulator, nodes, n_modes: int) -> np.ndarray:
    return modal(robot, nodes=nodes, n_modes=n_modes).omega


def payload_frequencies(
    robot: Manipulator,
    masses: ArrayLike,
    inertias: ArrayLike = (0.0,),
    nodes: int | None = None,
    n_modes: int = 2,
) -> pd.DataFrame:
    """The lowest ``n_modes`` frequencies (rad/s) of ``robot`` with each tip mass (kg) and tip
    rotary inertia (kg m^2): one row per pair, columns ``tip_mass_kg``, ``tip_inertia_kg_m2``,
    ``omega1_rad_s``, ... and ``omega1_change`` (relative to the first row)."""
    rows = []
    for m in np.atleast_1d(np.asarray(masses, dtype=float)):
        for j in np.atleast_1d(np.asarray(inertias, dtype=float)):
            loaded = dataclasses.replace(robot, tip_mass=float(m), tip_inertia=float(j))
            rows.append([float(m), float(j), *_omegas(loaded, nodes, n_modes)])
    names = [f"omega{k + 1}_rad_s" for k in range(n_modes)]
    table = pd.DataFrame(rows, columns=["tip_mass_kg", "tip_inertia_kg_m2", *names])
    table["omega1_change"] = table.omega1_rad_s / table.omega1_rad_s.iloc[0] - 1.0
    return table


def spring_base(robot: Manipulator, stiffness: float) -> Manipulator:
    """``robot`` on a spring base of rotational ``stiffness`` (N m/rad), hub inertia kept."""
    return dataclasses.replace(robot, base="spring", base_stiffness=stiffness)


def base_rotary_inertia(robot: Manipulator, nodes: int | None = None) -> float:
    """``J_base = r^T M r`` (kg m^2): the moment of inertia about the base of the robot turning
    rigidly (``r = (-y, x, 1)`` per node; arms, payload and hub inertia), from the consistent M
    of the mesh. A soft spring base k turns it at ``omega^2 = k / J_base``."""
    mesh = mesh_model(dataclasses.replace(robot, base="pinned", base_stiffness=None), nodes=nodes)
    _, M = global_matrices(mesh)
    spin = np.column_stack([-mesh.coords[:, 1], mesh.coords[:, 0], np.ones(mesh.n_nodes)]).ravel()
    return float(spin @ (M @ spin))


def base_limits(robot: Manipulator, nodes: int | None = None, n_modes: int = 2) -> dict:
    """The two limits of the spring base: ``clamped`` (k -> infinity), the lowest ``n_modes``
    frequencies of the clamped robot; ``pinned`` (k -> 0), the lowest ``n_modes`` elastic
    frequencies of the pinned robot (its rigid rotation left out), with the hub inertia; and
    ``J_base`` (:func:`base_rotary_inertia`)."""
    clamped = dataclasses.replace(robot, base="clamped", base_stiffness=None)
    pinned = dataclasses.replace(robot, base="pinned", base_stiffness=None)
    return {
        "clamped": _omegas(clamped, nodes, n_modes),
        "pinned": _omegas(pinned, nodes, n_modes + 1)[1:],
        "J_base": base_rotary_inertia(robot, nodes),
    }


def stiffness_sweep(
    robot: Manipulator, stiffnesses: ArrayLike, nodes: int | None = None, n_modes: int = 2
) -> pd.DataFrame:
    """Frequencies (rad/s) of ``robot`` on a spring base of each stiffness (N m/rad), with the
    rigid-rotation oscillator ``sqrt(k / J_base)`` beside them (:func:`base_rotary_inertia`)."""
    ks = np.atleast_1d(np.asarray(stiffnesses, dtype=float))
    rows = [_omegas(spring_base(robot, float(k)), nodes, n_modes) for k in ks]
    table = pd.DataFrame(rows, columns=[f"omega{k + 1}_rad_s" for k in range(n_modes)])
    table.insert(0, "base_stiffness_Nm_rad", ks)
    table["rigid_oscillator_rad_s"] = np.sqrt(ks / base_rotary_inertia(robot, nodes))
    return table


def stiffness_for(
    robot: Manipulator, fraction: float, nodes: int | None = None, bracket=(10.0, 1e12)
) -> float:
    """The servo stiffness k (N m/rad) at which omega_1 of the spring base is ``fraction`` of
    the clamped robot's (Brent's method on log k; omega_1 increases with k)."""
    fraction = check.positive("fraction", fraction)
    if not fraction < 1.0:
        raise ValueError(f"fraction must lie in (0, 1), got {check.shown(fraction)}")
    target = fraction * base_limits(robot, nodes, 1)["clamped"][0]

    def gap(log_k):
        return _omegas(spring_base(robot, 10.0**log_k), nodes, 1)[0] - target

    lo, hi = np.log10(bracket)
    return float(10.0 ** so.brentq(gap, lo, hi, xtol=1e-6))


def _arm(robot, mass, nodes, n_modes, damping) -> RotatingArm:
    # one arm per payload for every move (notebook 12 runs the 0.1 s and the 1 s moves)
    return rotating_arm(
        dataclasses.replace(robot, tip_mass=float(mass)), nodes=nodes, n_modes=n_modes,
        damping=damping,
    )  # fmt: skip


@functools.lru_cache(maxsize=256)
def _unshaped(robot, mass, command, nodes, n_modes, damping, physics):
    """``(arm, design frequency, unshaped residual)`` of ``robot`` carrying ``mass`` for
    ``command``: computed once per process for the same arguments (notebook 12 tabulates the
    same payloads and move at two design frequencies; the run is deterministic)."""
    arm = _arm(robot, mass, nodes, n_modes, damping)
    w1 = arm.design_omega(command, physics)
    return arm, w1, arm.simulate(command, physics=physics).residual_amplitude


def design_frequency(
    robot: Manipulator,
    mass: float,
    command: Cycloidal,
    nodes: int | None = None,
    physics: str = DEFAULT_PHYSICS,
) -> float:
    """The shaper design frequency (rad/s) of ``robot`` carrying ``mass`` (kg) at the tip for
    ``command``: :meth:`RotatingArm.design_omega` (omega_1, prestressed with "coupled")."""
    check.choice("physics", physics, PHYSICS)
    mass = check.non_negative("mass", mass, "kg")
    return _arm(robot, mass, nodes, 1, 0.0).design_omega(command, physics)


def payload_robustness(
    robot: Manipulator,
    masses: ArrayLike,
    command: Cycloidal,
    design_omega: float,
    shapers=("zv", "zvd"),
    nodes: int | None = None,
    n_modes: int | None = 10,
    damping: float = 0.0,
    physics: str = DEFAULT_PHYSICS,
) -> pd.DataFrame:
    """The residual vibration of ``command`` with each tip mass (kg), shaped by each of
    ``shapers`` designed for ``design_omega`` (rad/s), relative to the unshaped residual of the
    same payload (simulated, ``physics`` explicit); ``<shaper>_closed_form`` is the closed-form
    residual of the first mode alone (:func:`shaper_residual` at the payload's design
    frequency). Columns: ``tip_mass_kg``, ``omega1_rad_s`` (design frequency of the payload),
    ``frequency_ratio`` (``omega1 / design_omega``), ``unshaped_residual_m`` and per shaper
    ``<shaper>_relative`` and ``<shaper>_closed_form``."""
    check.choice("physics", physics, PHYSICS)
    design_omega = check.positive("design_omega", design_omega, "rad/s")
    for s in shapers:
        check.choice("shaper", s, SHAPERS[1:])
    rows = []
    for m in np.atleast_1d(np.asarray(masses, dtype=float)):
        arm, w1, plain = _unshaped(robot, float(m), command, nodes, n_modes, damping, physics)
        row = {
            "tip_mass_kg": float(m),
            "omega1_rad_s": w1,
            "frequency_ratio": w1 / design_omega,
            "unshaped_residual_m": plain,
        }
        for s in shapers:
            shaper = make_shaper(s, design_omega, arm.zeta)
            assert shaper is not None  # "none" is refused above
            shaped = arm.simulate(shape(command, shaper), physics=physics).residual_amplitude
            row[f"{s}_relative"] = shaped / plain
            row[f"{s}_closed_form"] = float(shaper_residual(shaper, w1, arm.zeta))
        rows.append(row)
    return pd.DataFrame(rows)


def tolerated_payload(
    masses: ArrayLike, relative: ArrayLike, start: float = 0.0, level: float = LEVEL
) -> tuple[float, float]:
    """The payload interval around ``start`` (kg) over which the tabulated relative residual
    stays at most ``level``: its ends interpolated linearly between the last grid point inside
    and the first outside (the grid's ends where it never leaves).

    >>> tolerated_payload([0, 1, 2, 3], [0.0, 0.02, 0.08, 0.2])
    (0.0, 1.5)
    """
    m = np.asarray(masses, dtype=float)
    r = np.asarray(relative, dtype=float)
    level = check.positive("level", level)
    i0 = int(np.argmin(np.abs(m - start)))
    if r[i0] > level:
        raise ValueError(f"the residual at {m[i0]:g} kg is already above the level {level:g}")

    def end(step):
        i = i0
        while 0 <= i + step < len(m) and r[i + step] <= level:
            i += step
        j = i + step
        if not 0 <= j < len(m):
            return float(m[i])
        return float(m[i] + (level - r[i]) * (m[j] - m[i]) / (r[j] - r[i]))

    return end(-1), end(1)


def worst_residual(table: pd.DataFrame, column: str) -> tuple[float, float]:
    """The largest relative residual of ``column`` in a :func:`payload_robustness` table and
    the payload (kg) at which it occurs."""
    i = int(np.argmax(table[column].to_numpy()))
    return float(table[column].iloc[i]), float(table.tip_mass_kg.iloc[i])


__all__ = [
    "LEVEL",
    "base_limits",
    "base_rotary_inertia",
    "design_frequency",
    "payload_frequencies",
    "payload_robustness",
    "spring_base",
    "stiffness_for",
    "stiffness_sweep",
    "tolerated_payload",
    "worst_residual",
]
