"""The declared inputs: each physical input once, with its unit, allowed range and default.

:data:`INPUTS` is the one table; :func:`check` refuses a value outside its range in one line
naming the input, the value and the range. The budgets of a run (:data:`MAX_RUN_SECONDS`,
:func:`run_seconds`) and the span of a shaper's design frequency about omega1
(:data:`DESIGN_OMEGA_SPAN`) are declared here too.

Gravity has one name, ``gravity`` (m/s^2, along -Y), and one constant,
:data:`STANDARD_GRAVITY`. The rule for its default: a computation *of the weight's effect*
(statics, the prestress field, the arm in motion) defaults to :data:`STANDARD_GRAVITY`;
``fa.modal`` and ``python -m flexarm modal`` default to 0, because their default problem is the
paper's free vibration without prestress (Eq. 1-24), and the weight's prestress is an option.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from . import _validate as v

#: Standard gravity (m/s^2): the value the package uses for the weight (CGPM 1901 gives
#: 9.80665; 9.81 is the paper's and every committed result's).
STANDARD_GRAVITY = 9.81


@dataclass(frozen=True)
class Input:
    """One physical input: ``name`` (the keyword), ``unit``, the range [``low``, ``high``]
    (``low_open`` / ``high_open``: that end excluded), ``default`` and ``doc``."""

    name: str
    unit: str
    low: float
    high: float
    default: float | int | None
    doc: str
    integer: bool = False
    low_open: bool = False
    high_open: bool = False

    def allowed(self) -> str:
        """The range as text, e.g. ``(0, 1e+06] s``."""
        left = "(" if self.low_open else "["
        unit = f" {self.unit}" if self.unit else ""
        right = ")" if self.high_open else "]"
        return f"{left}{self.low:g}, {self.high:g}{right}{unit}"

    def rule(self) -> str:
        """What is allowed, in the words of :mod:`flexarm._validate` where the range is one of
        its rules: ``a positive finite number (s), at most 1e+06``, else ``in [a, b] unit``."""
        unit = f" ({self.unit})" if self.unit else ""
        cap = (
            ""
            if math.isinf(self.high)
            else f", {'below' if self.high_open else 'at most'} {self.high:g}"
        )
        if math.isinf(self.low) and math.isinf(self.high):
            return f"a finite number{unit}"
        if self.unit == "deg" and self.low == -self.high:
            return f"a finite angle within +-{self.high:g} deg"
        if self.low == 0 and self.low_open:
            return f"a positive finite number{unit}{cap}"
        if self.low == 0:
            return f"a non-negative finite number{unit}{cap}"
        if self.low == -self.high:
            return f"a finite number{unit} within +-{self.high:.0e}"
        return f"in {self.allowed()}"

    def bounds(self) -> str:
        """The range in a few characters, for a help text: ``> 0``, ``>= 0``, ``within +-1e+04``,
        ``any finite value``, else :meth:`allowed` without the unit."""
        if math.isinf(self.low) and math.isinf(self.high):
            return "any finite value"
        if math.isinf(self.high):
            return f"{'>' if self.low_open else '>='} {self.low:g}"
        if self.low == -self.high:
            return f"within +-{self.high:g}"
        return self.allowed().removesuffix(f" {self.unit}")

    def help(self, text: str | None = None, default: str | None = None, note: str = "") -> str:
        """A help text: ``text`` (default :attr:`doc`), the unit, the range, the default
        (``default`` words it, e.g. ``"all"``; ``""`` shows none) and a ``note``, e.g.
        ``payload mass at the tip (kg, >= 0; default 0)``."""
        unit = f"{self.unit}, " if self.unit else ""
        shown = f"{self.default:g}" if default is None and self.default is not None else default
        tail = f"; default {shown}" if shown else ""
        return f"{text or self.doc} ({unit}{self.bounds()}{tail}{'; ' + note if note else ''})"

    def check(self, value, label: str | None = None) -> float:
        """``value`` as a float (an int for an integer input) if it is inside the range, else a
        one-line ValueError naming ``label`` (default :attr:`name`); see :func:`check`."""
        label = label or self.name
        if self.integer:
            n = v.positive_int(label, value)
            if not self.contains(n):
                allowed = f">= {self.low:g}" if math.isinf(self.high) else f"in {self.allowed()}"
                raise ValueError(f"{label} must be an integer {allowed}, got {v.shown(n)}")
            return n
        x = v.as_float(value)
        if x is None or not self.contains(x):
            raise ValueError(f"{label} must be {self.rule()}, got {v.shown(value)}")
        return x

    def contains(self, value: float) -> bool:
        """Whether ``value`` is inside the declared range."""
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below


def _inputs(*rows: Input) -> dict[str, Input]:
    return {row.name: row for row in rows}


#: Largest move time (s): about 11 days; T^2 overflows long before 1e308, and a run this long
#: is refused by its sample count anyway.
MAX_MOVE_TIME = 1.0e6
#: Largest rate (rad/s) of a steady base rotation: far beyond any robot (1e4 rad/s ~ 95 000 rpm);
#: omega^2 stays far from overflow.
MAX_BASE_RATE = 1.0e4
#: Largest |gravity| (m/s^2): ten million g, far beyond buckling (refused by its own check);
#: it keeps the loads far from overflow.
MAX_GRAVITY = 1.0e8
#: Largest |component| of a static tip load (N, N m): far beyond buckling (refused by its own
#: check); it keeps the static solution far from overflow.
MAX_TIP_LOAD = 1.0e12
#: The declared inputs of ``Manipulator.tip_load = (fx, fy, moment)``, in that order.
TIP_LOAD = ("tip_load_fx", "tip_load_fy", "tip_load_moment")
#: Largest number of elements per arm (or of nodes): the dense solvers' limit is far below it
#: (the memory guard names what fits); the spec only keeps integers small enough for a float.
MAX_ELEMENTS_PER_ARM = 100_000

INPUTS: dict[str, Input] = _inputs(
    Input("length", "m", 0.0, math.inf, 1.0, "length of an arm", low_open=True),
    Input("area", "m^2", 0.0, math.inf, 0.0012, "cross-section area S", low_open=True),
    Input("inertia", "m^4", 0.0, math.inf, 9e-8, "second moment of area I", low_open=True),
    Input("inertia_out", "m^4", 0.0, math.inf, None, "out-of-plane I (optional)", low_open=True),
    Input(
        "torsion_constant",
        "m^4",
        0.0,
        math.inf,
        None,
        "torsion constant J (optional)",
        low_open=True,
    ),
    Input("E", "Pa", 0.0, math.inf, 71e9, "Young's modulus", low_open=True),
    Input("rho", "kg/m^3", 0.0, math.inf, 2710.0, "density", low_open=True),
    Input(
        "poisson",
        "",
        -1.0,
        0.5,
        0.33,
        "Poisson's ratio (Timoshenko shear)",
        low_open=True,
        high_open=True,
    ),
    Input("shear_coefficient", "", 0.0, math.inf, 5 / 6, "Timoshenko kappa", low_open=True),
    Input(
        "base_stiffness",
        "N m/rad",
        0.0,
        math.inf,
        None,
        "rotational stiffness of a spring base",
        low_open=True,
    ),
    Input("tip_mass", "kg", 0.0, math.inf, 0.0, "payload mass at the tip"),
    Input("tip_inertia", "kg m^2", 0.0, math.inf, 0.0, "payload rotary inertia at the tip"),
    Input("hub_inertia", "kg m^2", 0.0, math.inf, 0.0, "rotary inertia of the hub at the base"),
    Input("tip_load_fx", "N", -MAX_TIP_LOAD, MAX_TIP_LOAD, 0.0, "static tip force along X"),
    Input("tip_load_fy", "N", -MAX_TIP_LOAD, MAX_TIP_LOAD, 0.0, "static tip force along Y"),
    Input("tip_load_moment", "N m", -MAX_TIP_LOAD, MAX_TIP_LOAD, 0.0, "static tip moment"),
    Input(
        "gravity",
        "m/s^2",
        -MAX_GRAVITY,
        MAX_GRAVITY,
        0.0,
        "prestress by the weight, gravity along -Y",
    ),
    Input(
        "base_rate",
        "rad/s",
        -MAX_BASE_RATE,
        MAX_BASE_RATE,
        0.0,
        "prestress by a steady base rate about the base",
    ),
    Input("move_time", "s", 0.0, MAX_MOVE_TIME, 1.0, "move time T", low_open=True),
    Input("dt", "s", 0.0, MAX_MOVE_TIME, None, "time step", low_open=True),
    Input("design_omega", "rad/s", 0.0, math.inf, None, "shaper design frequency", low_open=True),
    Input("elements_per_arm", "", 1, MAX_ELEMENTS_PER_ARM, 10, "elements per arm", integer=True),
    Input("n_modes", "", 1, math.inf, 6, "modes computed or kept", integer=True),
    Input(
        "nodes", "", 2, math.inf, None, "total nodes, n_arms * n + 1 (9, 21, ...)", integer=True
    ),
    Input("joint_angle", "deg", -v.MAX_ANGLE_DEG, v.MAX_ANGLE_DEG, 0.0, "joint angle"),
    Input("move_angle", "deg", -v.MAX_ANGLE_DEG, v.MAX_ANGLE_DEG, 90.0, "rest-to-rest angle"),
    Input("joint_mass", "kg", 0.0, math.inf, 0.0, "mass at a joint between arms"),
    Input("joint_inertia", "kg m^2", 0.0, math.inf, 0.0, "rotary inertia at a joint"),
    Input("damping", "", 0.0, 1.0, 0.0, "modal damping ratio zeta", high_open=True),
    Input("kp", "N m/rad", 0.0, math.inf, None, "PD motor gain kp"),
    Input("kd", "N m s/rad", 0.0, math.inf, 0.0, "PD motor gain kd"),
    Input("torque_limit", "N m", 0.0, math.inf, None, "motor torque saturation", low_open=True),
    Input(
        "strain_rate_gain",
        "N m^2 s",
        -math.inf,
        math.inf,
        0.0,
        "gain ks of the motor torque -ks kappa' on the root curvature rate",
    ),
)


#: Inputs given as one vector (a Manipulator field, a CLI option of several numbers): the
#: declared inputs of its components, in order.
VECTOR_INPUTS: dict[str, tuple[str, ...]] = {
    "tip_load": TIP_LOAD,
    "joint_masses": ("joint_mass", "joint_inertia"),
}


def check(name: str, value, label: str | None = None) -> float:
    """``value`` as a float (an int for an integer input) if it is inside the declared range
    of input ``name``, else a one-line ValueError naming ``label`` (default ``name``).

    >>> check("move_time", 1e308)
    Traceback (most recent call last):
    ...
    ValueError: move_time must be a positive finite number (s), at most 1e+06, got 1e+308
    """
    return INPUTS[name].check(value, label)


#: A shaper's design frequency is accepted within omega1 / SPAN .. omega1 * SPAN: a shaper
#: lasts pi / omega (ZV), so one designed far below omega1 makes the run many periods long
#: for nothing, and one far above it shapes nothing; mode 3 of the Table I robot is ~17 omega1.
DESIGN_OMEGA_SPAN = 30.0


def check_design_omega(design_omega: float, omega1: float, label: str = "design_omega") -> None:
    """Refuse a shaper design frequency outside omega1 / :data:`DESIGN_OMEGA_SPAN` ..
    omega1 * :data:`DESIGN_OMEGA_SPAN` (rad/s), naming the allowed range."""
    low, high = omega1 / DESIGN_OMEGA_SPAN, omega1 * DESIGN_OMEGA_SPAN
    if not low <= design_omega <= high:
        raise ValueError(
            f"{label} must be within [{low:.4g}, {high:.4g}] rad/s "
            f"(omega1 / {DESIGN_OMEGA_SPAN:g} to omega1 x {DESIGN_OMEGA_SPAN:g}, "
            f"omega1 = {omega1:.4g} rad/s), "
            f"got {v.shown(design_omega)}"
        )


#: The longest run a simulation may plan (s, estimated by :func:`run_seconds`): a refusal in
#: one line instead of minutes of integration.
MAX_RUN_SECONDS = 60.0
#: The cost model of one integration step with k modes (s): measured on the development
#: machine (2025, one core of BLAS): linear 67 us (k = 60), 5.1 ms (k = 240); coupled 148 us
#: (k = 6), 0.60 ms (k = 60), 20 ms (k = 120; the 2k x 2k solve leaves the cache).
STEP_SECONDS_LINEAR = (6e-5, 3.5e-10)
STEP_SECONDS_COUPLED = (1.5e-4, 2.2e-9)


def step_seconds(n_modes: int, coupled: bool) -> float:
    """Estimated seconds of one integration step with ``n_modes`` modes."""
    k = float(n_modes)
    if coupled:
        base, per = STEP_SECONDS_COUPLED
        return base + per * k**3 * max(1.0, k / 60.0) ** 2
    base, per = STEP_SECONDS_LINEAR
    return base + per * k**3


def run_seconds(n_samples: float, n_modes: int, coupled: bool) -> float:
    """Estimated seconds of a run of ``n_samples`` steps with ``n_modes`` modes."""
    return float(n_samples) * step_seconds(n_modes, coupled)


def guard_run(n_samples: float, n_modes: int, coupled: bool, span: float | None = None) -> None:
    """Refuse a run estimated longer than :data:`MAX_RUN_SECONDS`, saying what is allowed: the
    least dt for a run of ``span`` s, fewer modes or a coarser mesh."""
    advice = "give fewer n_modes or a coarser mesh"
    if span is not None:
        advice = f"give dt >= {budget_dt(span, n_modes, coupled):.3g} s, " + advice[5:]
    need = run_seconds(n_samples, n_modes, coupled)
    if need > MAX_RUN_SECONDS:
        physics = "coupled" if coupled else "linear"
        raise ValueError(
            f"the run ({n_samples:.3g} steps of {n_modes} modes, {physics} physics) would take "
            f"about {need:.3g} s, more than the budget of {MAX_RUN_SECONDS:g} s "
            f"(at most {math.floor(MAX_RUN_SECONDS / step_seconds(n_modes, coupled)):d} steps of "
            f"{n_modes} modes): {advice}".replace("at most 0 steps", "not one step")
        )


def budget_dt(span: float, n_modes: int, coupled: bool) -> float:
    """The least time step (s) that keeps a run of ``span`` s within :data:`MAX_RUN_SECONDS`."""
    steps = MAX_RUN_SECONDS / step_seconds(n_modes, coupled)
    return span / max(steps - 2, 1.0)


__all__ = [
    "DESIGN_OMEGA_SPAN",
    "INPUTS",
    "MAX_BASE_RATE",
    "MAX_ELEMENTS_PER_ARM",
    "MAX_GRAVITY",
    "MAX_MOVE_TIME",
    "MAX_RUN_SECONDS",
    "MAX_TIP_LOAD",
    "STANDARD_GRAVITY",
    "STEP_SECONDS_COUPLED",
    "STEP_SECONDS_LINEAR",
    "TIP_LOAD",
    "VECTOR_INPUTS",
    "Input",
    "budget_dt",
    "check",
    "check_design_omega",
    "guard_run",
    "run_seconds",
    "step_seconds",
]
