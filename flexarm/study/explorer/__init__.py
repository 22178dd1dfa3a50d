"""The explorer (``notebooks/00_explore.ipynb``, served as a web page by ``make explore``): the
modes of the Table I robot at any joint angles, payload, base, hub inertia, mesh and gravity
prestress, with the frequency table (the paper's Table II beside it), an animation of the mode,
omega_1 against theta_1 (the paper's Fig. 9), the modes out of the plane, the arm in motion (a
move, input shapers and the tip's residual vibration) and under PD control (closed-loop
frequencies and damping).

Modules: :mod:`.state` (what is shown and its numbers), :mod:`.view` (the pictures),
:mod:`.plane_view` (an out-of-plane mode as colour), :mod:`.motion` (the second tab),
:mod:`.motor` (the third), :mod:`.labels` (the words), :mod:`.page` (:class:`App`, the
live page). :func:`mode_view` and :func:`show` draw the default view headless.

>>> import matplotlib.pyplot as plt
>>> from flexarm.study import explorer
>>> fig, table = explorer.mode_view(45.0, -15.0, nodes=9, mode=2)
>>> table["omega_rad_s"].iloc[:2].round(1).tolist(), fig.axes[0].get_title().split(":")[0]
([39.3, 236.5], 'Mode 2, 9 nodes')
>>> plt.close(fig)
"""

from __future__ import annotations

import os

import matplotlib.pyplot as plt
import pandas as pd
from matplotlib.figure import Figure

from flexarm import _validate as check
from flexarm.analysis import modal
from flexarm.model import paper_manipulator
from flexarm.study.plotting import mode_figure

from .labels import mode_label, paper_column, status_line, table_html
from .motion import SHAPER_CHOICES, MotionView, Move, run_move, summary_html
from .motor import Gains, closed_loop, closed_loop_html, open_loop
from .page import App
from .state import (
    BASE_CHOICES,
    FLEXIBLE_SHARE,
    FRACTION,
    FRAMES,
    GRAVITY,
    MESHES,
    N_MODES,
    PLANE_CHOICES,
    REPEATED_GAP,
    TURN_DEG,
    State,
    first_flexible,
    frequency_table,
    mode_index,
    mode_kind,
    mode_of,
    plane_of,
    repeated_with,
    shape,
    solve,
    strain_share,
    turn_curve,
)
from .view import ModeView, TurnView, drawn_shape


def served() -> bool:
    """True in a kernel that Voila started (it sets ``SERVER_SOFTWARE=voila/...``)."""
    return os.environ.get("SERVER_SOFTWARE", "").startswith("voila/")


def mode_view(
    theta1: float = 45.0,
    theta2: float = -15.0,
    nodes: int = 21,
    mode: int = 1,
    n_modes: int = 6,
    base: str = "clamped",
) -> tuple[Figure, pd.DataFrame]:
    """Mode ``mode`` (1-based) of the Table I robot at joint angles ``theta1``, ``theta2``
    (deg) on ``nodes`` nodes, and the table of its lowest ``n_modes`` frequencies (Eq. 16-24)
    rounded to 4 decimals. Returns ``(fig, table)``."""
    robot = paper_manipulator(joint_angles_deg=(theta1, theta2), base=base)
    mode = check.positive_int("mode", mode)
    result = modal(robot, nodes=nodes, n_modes=max(n_modes, mode))
    fig, _, _ = mode_figure(result, mode_index(result, mode), figsize=(5.5, 4.2))
    return fig, frequency_table(result)


def show(theta1: float = 45.0, theta2: float = -15.0, nodes: int = 21, mode: int = 1) -> None:
    """Display :func:`mode_view`'s table and figure in a notebook: the default view drawn
    without widgets for headless runs. On the served page (:func:`served`) it draws nothing:
    the live :class:`App` above it is the view there."""
    from IPython.display import display  # notebooks only

    if served():
        return
    _, table = mode_view(theta1, theta2, nodes, mode)
    display(table)
    plt.show()


# fmt: off
__all__ = ["App", "BASE_CHOICES", "FLEXIBLE_SHARE", "FRACTION", "FRAMES", "GRAVITY", "Gains",
    "MESHES", "ModeView", "MotionView", "Move", "N_MODES", "PLANE_CHOICES", "REPEATED_GAP",
    "SHAPER_CHOICES", "State", "TURN_DEG", "TurnView", "closed_loop", "closed_loop_html",
    "drawn_shape", "first_flexible", "frequency_table", "mode_index", "mode_kind", "mode_label",
    "mode_of", "mode_view", "open_loop", "paper_column", "plane_of", "repeated_with", "run_move",
    "served", "shape", "show", "solve", "status_line", "strain_share", "summary_html",
    "table_html", "turn_curve"]
