"""What the explorer shows and its numbers: the :class:`State` of the page, its modes
(:func:`solve`, cached), what kind each mode is (rigid-body rotation, the robot swinging on its
base spring, or flexible), near-repeated frequencies and the Fig. 9 curve (:func:`turn_curve`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
import pandas as pd

from flexarm import _validate as check
from flexarm.analysis import modal
from flexarm.model import BASES, Manipulator, paper_manipulator
from flexarm.results import ModalResult
from flexarm.spec import STANDARD_GRAVITY
from flexarm.sweeping import sweep

#: The meshes offered: the paper's 9 and 21 nodes, and two finer ones.
MESHES = (9, 21, 41, 81)
#: The bases offered (the spring base once the model has it).
BASE_CHOICES = tuple(b for b in ("clamped", "pinned", "spring") if b in BASES)
#: Weight's acceleration of the gravity prestress (m/s^2, along -Y).
GRAVITY = STANDARD_GRAVITY
#: Modes in the table, frames of one period of the animation, theta_1 grid of the Fig. 9 panel.
N_MODES, FRAMES = 6, 16
TURN_DEG = np.linspace(0.0, 360.0, 25)
#: Default drawn size of the largest displacement, as a fraction of the robot's size.
FRACTION = 0.15
#: A mode is flexible when at least this share of its potential energy is strain in the arms
#: (the rest is the base spring's): below it the robot swings on the spring, nearly rigid.
FLEXIBLE_SHARE = 0.5
#: Two frequencies closer than this relative gap are flagged as a (near-)double root: any
#: combination of their shapes is then (nearly) a mode, so the drawn shape is one of many.
REPEATED_GAP = 1e-4


@dataclass(frozen=True)
class State:
    """What the page shows: joint angles (deg), payload (kg), base and its rotational
    stiffness (N m/rad, spring base only), mesh nodes, mode (1-based), gravity prestress and
    the hub's rotary inertia (kg m^2, pinned and spring bases only)."""

    theta1: float = 45.0
    theta2: float = -15.0
    payload: float = 0.0
    base: str = "clamped"
    base_stiffness: float = 1.0e4
    nodes: int = 21
    mode: int = 1
    gravity: bool = False
    hub_inertia: float = 0.0

    def robot(self) -> Manipulator:
        """The Table I robot in this state (payload as a point mass at the tip)."""
        extra: dict[str, float] = {}
        if self.base == "spring":
            extra["base_stiffness"] = float(self.base_stiffness)
        if self.base != "clamped":  # a clamped hub does not turn: its inertia does nothing
            extra["hub_inertia"] = float(self.hub_inertia)
        return paper_manipulator(
            joint_angles_deg=(self.theta1, self.theta2),
            base=self.base,
            tip_mass=float(self.payload),
            **extra,
        )

    @property
    def is_table1(self) -> bool:
        """The paper's Table I robot (any theta1: without gravity it changes nothing)."""
        return (self.theta2, self.payload, self.base, self.gravity) == (
            -15.0,
            0.0,
            "clamped",
            False,
        )


@lru_cache(maxsize=256)
def solve(state: State) -> ModalResult:
    """The lowest :data:`N_MODES` modes (Eq. 16-24; with ``K + K_G`` under the weight if
    ``state.gravity``) of ``state``'s robot; cached, a state is solved once."""
    g = GRAVITY if state.gravity else 0.0
    return modal(state.robot(), nodes=state.nodes, n_modes=N_MODES, gravity=g)


def strain_share(result: ModalResult, state: State) -> np.ndarray:
    """Share of each mode's potential energy that is elastic strain in the arms, 0 to 1.

    A mass-normalized mode stores ``q^T K q / 2 = omega^2 / 2``; the base spring holds
    ``k theta_0^2 / 2`` of it (theta_0 the base node's rotation), the arms the rest. A
    rigid-body mode (omega = 0) stores none."""
    share = np.ones(result.n_modes)
    if state.base == "spring" and result.modes is not None:
        theta0 = result.modes[2, :]  # the base node's rotation DOF
        w2 = np.maximum(result.omega_squared, np.finfo(float).tiny)
        share = 1.0 - state.base_stiffness * theta0**2 / w2
    share[: result.n_rigid] = 0.0
    return np.clip(share, 0.0, 1.0)


def first_flexible(result: ModalResult, state: State) -> int:
    """0-based index of the first flexible mode: at least :data:`FLEXIBLE_SHARE` of its
    potential energy is strain (not a rigid-body rotation, not the robot on its spring)."""
    flexible = np.flatnonzero(strain_share(result, state) >= FLEXIBLE_SHARE)
    return int(flexible[0]) if len(flexible) else result.n_modes - 1


def repeated_with(result: ModalResult, mode: int) -> int | None:
    """The 1-based mode whose frequency is within :data:`REPEATED_GAP` (relative) of mode
    ``mode``'s, or None: the pair is a (near-)double root."""
    k = mode_index(result, mode)
    w = result.omega
    for j in (k - 1, k + 1):
        if 0 <= j < len(w) and w[k] > 0 and abs(w[j] - w[k]) <= REPEATED_GAP * w[k]:
            return j + 1
    return None


def mode_kind(result: ModalResult, state: State, mode: int) -> str:
    """What mode ``mode`` is, in words: "rigid-body rotation", "swing on the base spring" or
    "flexible", with the strain share where there is a spring."""
    k = mode_index(result, mode)
    if k < result.n_rigid:
        return "rigid-body rotation about the pivot (ω = 0)"
    share = strain_share(result, state)[k]
    where = f" ({100 * share:.1f} % of its energy is strain in the arms)"
    if share < FLEXIBLE_SHARE:
        return "the robot swinging on its base spring, nearly rigid" + where
    return "flexible" + (where if state.base == "spring" else "")


@lru_cache(maxsize=64)
def turn_curve(state: State) -> tuple[np.ndarray, np.ndarray]:
    """theta_1 (deg) from 0 to 360 and the first flexible omega (rad/s) there, for the rest of
    ``state`` (Fig. 9): :func:`~flexarm.sweep` on :data:`TURN_DEG` where it applies (no
    prestress, clamped or pinned base), else :func:`~flexarm.modal` every
    30 deg. Cached per configuration (theta_1 and the mode drawn do not enter)."""
    base = replace(state, theta1=0.0, mode=1)
    if base != state:
        return turn_curve(base)
    if not state.gravity and state.base in ("clamped", "pinned"):
        angles = np.column_stack([TURN_DEG, np.full(len(TURN_DEG), state.theta2)])
        omega = sweep(state.robot(), angles, nodes=state.nodes, n_modes=2)
        return TURN_DEG, omega[:, 1 if state.base == "pinned" else 0]
    turn = TURN_DEG[::2]
    first = []
    for t in turn:
        here = replace(state, theta1=float(t))
        first.append(solve(here).omega[first_flexible(solve(here), here)])
    return turn, np.array(first)


def frequency_table(result: ModalResult) -> pd.DataFrame:
    """The frequencies of ``result``, rad/s and Hz, rounded to 4 decimals."""
    return result.table().round(4)


def shape(result: ModalResult, mode: int) -> np.ndarray:
    """The mass-normalized mode ``mode`` (1-based, 1 to ``result.n_modes``) of ``result``,
    DOF vector (Eq. 22)."""
    if result.modes is None:
        raise ValueError(f"method {result.method!r} gives no mode shapes")
    return result.modes[:, mode_index(result, mode)]


def mode_index(result: ModalResult, mode) -> int:
    """The 0-based column of the 1-based ``mode``; refuses anything but an int from 1 to
    ``result.n_modes`` in one line (0 would silently be the last mode)."""
    if (
        isinstance(mode, bool)
        or not isinstance(mode, int | np.integer)
        or not (1 <= mode <= result.n_modes)
    ):
        raise ValueError(
            f"mode must be an integer from 1 to {result.n_modes} (1-based), got "
            f"{check.shown(mode)}"
        )
    return int(mode) - 1


# fmt: off
__all__ = ["BASE_CHOICES", "FLEXIBLE_SHARE", "FRACTION", "FRAMES", "GRAVITY", "MESHES", "N_MODES",
    "REPEATED_GAP", "State", "TURN_DEG", "first_flexible", "frequency_table", "mode_index",
    "mode_kind", "repeated_with", "shape", "solve", "strain_share", "turn_curve"]
