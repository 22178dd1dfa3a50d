"""Euler-Bernoulli against Timoshenko: the shear and rotary-inertia studies of notebook 08.

The paper says it models each arm "based on Timoshenko beam theory" but prints Euler-Bernoulli
matrices (Eq. 2-3). These studies measure what shear and rotary inertia change: the Timoshenko
element against the closed form of a simply supported beam
(:func:`~flexarm.study.verification.closed_forms.simply_supported_timoshenko`), and the exact
Timoshenko against the exact Euler-Bernoulli frequency of the robot as its arms get stubby.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from flexarm.analysis import modal
from flexarm.model import Arm, Manipulator
from flexarm.study.verification.closed_forms import (
    simply_supported_beam,
    simply_supported_timoshenko,
)

#: kappa of Rayleigh's beam: shear made rigid, rotary inertia kept.
RIGID_SHEAR = 1e9


def with_arms(model: Manipulator, **changes) -> Manipulator:
    """``model`` with the same ``changes`` (Arm fields: ``length=...``,
    ``shear_coefficient=...``) applied to every arm; every other field of the robot is kept.

    >>> robot = with_arms(paper_manipulator(tip_mass=0.5), length=0.5)
    >>> [a.length for a in robot.arms], robot.tip_mass
    ([0.5, 0.5], 0.5)
    """
    arms = tuple(dataclasses.replace(a, **changes) for a in model.arms)
    return dataclasses.replace(model, arms=arms)


def simply_supported_errors(
    arm: Arm, length: float, elements=(4, 8, 16, 32, 64), cases=None
) -> pd.DataFrame:
    """Relative error ``omega_1(FEM) / omega_1(closed form) - 1`` of the Timoshenko element on
    the simply supported beam of ``arm``'s section, ``length`` long, one row per number of
    elements and one column per shear coefficient of ``cases`` (label -> kappa; by default
    the arm's own, "shear + rotary inertia", and :data:`RIGID_SHEAR`, "rotary only")."""
    if cases is None:
        cases = {"shear + rotary inertia": arm.shear_coefficient, "rotary only": RIGID_SHEAR}
    rows = {}
    for label, kappa in cases.items():
        closed = simply_supported_timoshenko(
            arm.E, arm.rho, arm.area, arm.inertia, length, 1, arm.poisson, kappa
        )
        rows[label] = [
            modal(
                simply_supported_beam(arm, length, n, kappa), n_modes=1, element="timoshenko"
            ).omega[0]
            / closed
            - 1
            for n in elements
        ]
    return pd.DataFrame(rows, index=pd.Index(list(elements), name="elements"))


def slenderness_ratios(robot: Manipulator, slenderness, n_modes: int = 6) -> np.ndarray:
    """Exact ``omega_1`` Timoshenko over exact ``omega_1`` Euler-Bernoulli of ``robot`` with
    every arm ``L = (L/r) r`` long (section unchanged, ``r = sqrt(I / S)`` of the first arm),
    one value per ``slenderness`` L/r. Each exact solve asks for ``n_modes`` modes."""
    arm = robot.arms[0]
    r_gyr = np.sqrt(arm.inertia / arm.area)

    def omega1(model, element):
        return modal(model, n_modes=n_modes, method="exact", element=element).omega[0]

    return np.array(
        [
            omega1(with_arms(robot, length=sl * r_gyr), "timoshenko")
            / omega1(with_arms(robot, length=sl * r_gyr), "euler-bernoulli")
            for sl in slenderness
        ]
    )


def timoshenko_table(
    robot: Manipulator, n_modes: int = 6, fine_elements: int = 80
) -> pd.DataFrame:
    """Exact Euler-Bernoulli and Timoshenko frequencies (rad/s) of ``robot``, the Timoshenko
    FEM at ``fine_elements`` per arm, the exact Rayleigh beam (rotary inertia only,
    ``kappa = 1e9``) and the two relative changes (%) against Euler-Bernoulli, by mode."""

    def exact_omega(model, element="euler-bernoulli"):
        return modal(model, n_modes=n_modes, method="exact", element=element).omega

    eb_exact = exact_omega(robot)
    timo = exact_omega(robot, "timoshenko")
    timo_fem = modal(
        robot,
        elements_per_arm=fine_elements,
        n_modes=n_modes,
        method="sparse",
        element="timoshenko",
    ).omega
    rotary_only = exact_omega(with_arms(robot, shear_coefficient=RIGID_SHEAR), "timoshenko")
    return pd.DataFrame(
        {
            "Euler-Bernoulli exact": eb_exact,
            "Timoshenko exact": timo,
            "Timoshenko FEM": timo_fem,
            "rotary inertia only": rotary_only,
            "Timoshenko change (%)": 100 * (timo / eb_exact - 1),
            "of which rotary inertia (%)": 100 * (rotary_only / eb_exact - 1),
        },
        index=pd.RangeIndex(1, n_modes + 1, name="mode"),
    )


def slenderness_table(robot: Manipulator, slenderness, n_modes: int = 6) -> pd.DataFrame:
    """:func:`slenderness_ratios` and ``1 - ratio``, indexed by the slenderness ``L/r``."""
    ratio = slenderness_ratios(robot, slenderness, n_modes)
    return pd.DataFrame(
        {"omega1_T / omega1_EB": ratio, "1 - ratio": 1 - ratio},
        index=pd.Index(slenderness, name="L/r"),
    )


__all__ = [
    "RIGID_SHEAR",
    "simply_supported_errors",
    "slenderness_ratios",
    "slenderness_table",
    "timoshenko_table",
    "with_arms",
]
