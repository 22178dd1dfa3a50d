"""The explorer notebook's view (``notebooks/00_explore.ipynb``): one mode of the Table I robot
at any joint angles and mesh, with its frequency table.

>>> import matplotlib.pyplot as plt
>>> from flexarm import explorer
>>> fig, table = explorer.mode_view(45.0, -15.0, nodes=9, mode=2)
>>> table["omega_rad_s"].iloc[:2].round(1).tolist(), fig.axes[0].get_title().split(":")[0]
([39.3, 236.5], 'Mode 2, 9 nodes')
>>> plt.close(fig)
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import pandas as pd
from matplotlib.figure import Figure

from .analysis import modal
from .model import paper_manipulator
from .plotting import mode_figure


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
    result = modal(robot, nodes=nodes, n_modes=max(n_modes, mode))
    fig, _, _ = mode_figure(result, mode - 1, figsize=(5.5, 4.2))
    table = result.table().round(4)
    return fig, table


def show(theta1: float = 45.0, theta2: float = -15.0, nodes: int = 21, mode: int = 1) -> None:
    """Display :func:`mode_view`'s table and figure in a notebook (the function the explorer's
    sliders call: its four arguments are the four widgets)."""
    from IPython.display import display  # notebooks only

    _, table = mode_view(theta1, theta2, nodes, mode)
    display(table)
    plt.show()
