"""The arm in motion: joint commands and input shapers, integrators, the rotating arm and its
studies (Section VI of the paper as a time response).

Modules, bottom up: :mod:`~flexarm.motion.integrators` (exact modal oscillators, Newmark),
:mod:`~flexarm.motion.shapers` (ZV, ZVD and closed-form residuals),
:mod:`~flexarm.motion.commands` (cycloidal and shaped base commands),
:mod:`~flexarm.motion.response` (the time response), :mod:`~flexarm.motion.coupled` (the
floating-frame coupling terms), :mod:`~flexarm.motion.rotating` (the robot in the turning
frame, :func:`simulate`). The tables of the motion studies are the study's
(:mod:`flexarm.study.response_studies`).
"""

from .commands import MOVES, Command, Cycloidal, ShapedCommand, command_for, shape
from .coupled import (
    DEFAULT_PHYSICS,
    PHYSICS,
    CoupledModel,
    Coupling,
    gyroscopic_matrix,
    integrate_coupled,
)
from .integrators import (
    SMALL_STEP,
    damping_ratio,
    integrate_modal,
    newmark,
    oscillator_step,
    transition,
)
from .loads import load_coefficients, load_fields
from .response import SMALL_DEFLECTION, Response, SmallDeflectionWarning
from .rotating import RotatingArm, simulate
from .shapers import (
    SHAPERS,
    Shaper,
    cycloidal_residual,
    make_shaper,
    shaper_residual,
    shaper_residual_curve,
    tolerance_band,
    zv_shaper,
    zvd_shaper,
)

__all__ = [
    "DEFAULT_PHYSICS",
    "MOVES",
    "PHYSICS",
    "SHAPERS",
    "SMALL_DEFLECTION",
    "SMALL_STEP",
    "Command",
    "CoupledModel",
    "Coupling",
    "Cycloidal",
    "Response",
    "RotatingArm",
    "ShapedCommand",
    "Shaper",
    "SmallDeflectionWarning",
    "command_for",
    "cycloidal_residual",
    "damping_ratio",
    "gyroscopic_matrix",
    "integrate_coupled",
    "integrate_modal",
    "load_coefficients",
    "load_fields",
    "make_shaper",
    "newmark",
    "oscillator_step",
    "shape",
    "shaper_residual",
    "shaper_residual_curve",
    "simulate",
    "tolerance_band",
    "transition",
    "zv_shaper",
    "zvd_shaper",
]
