"""``python -m flexarm simulate``: rigid vs flexible end of the arm during a base move.

python -m flexarm simulate --move rest-to-rest --time 1.0 --angle 90 --shaper zv --json
python -m flexarm simulate --config robot.json --time 1.0

The robot (Table I straight, theta2 = 0, as in Section VI, or ``--config``'s) turns about a
base clamped to the hub, from ``--start``; its theta1 and base are the move's, so ``--theta1``
and ``--base`` are refused here.

``--method exudyn`` runs the same (shaped) command in Exudyn instead
(:func:`flexarm.motion.multibody.simulate_exudyn`: geometrically exact ANCF cables, default
``--dt`` 1e-3 s, the cable mesh ``--nodes``/``--elements-per-arm`` if given, else 8 per arm);
its JSON has the same fields plus ``"method": "exudyn"``. It refuses ``--damping``, ``--modes``
and a payload or a pinned/free base, which it does not model.

``--control pd --kp K [--kd D] [--torque-limit T] --hub-inertia J`` drives the hub by a PD
motor instead of prescribing it (:mod:`flexarm.cli.closed_loop`, its own JSON fields).

Every value is checked by :func:`flexarm.motion.simulate` itself (the API and the CLI refuse
the same things); this module only maps the option names, ``move_time`` to ``--time`` and so
on (:data:`OPTION_NAMES`), in the messages too.
"""

from __future__ import annotations

import argparse
import re
import sys

from ..model import Manipulator, paper_manipulator
from ..motion import DEFAULT_PHYSICS, MOVES, PHYSICS, SHAPERS, simulate
from ..motion.multibody import simulate_exudyn
from ..motion.rotating import EIGEN_METHODS
from ..spec import INPUTS
from . import closed_loop
from .move_options import move_keywords
from .options import CLIError, add_model_options, robot_from_args
from .output import check_finite, to_json

#: The keyword of :func:`flexarm.motion.simulate` behind each option of ``simulate``.
OPTION_NAMES = {
    "move_time": "--time",
    "angle_deg": "--angle",
    "start_deg": "--start",
    "design_omega": "--design-omega",
    "n_modes": "--modes",
    "damping": "--damping",
    "dt": "--dt",
    "elements_per_arm": "--elements-per-arm",
    "hub_inertia": "--hub-inertia",
    "torque_limit": "--torque-limit",
    "kp": "--kp",
    "kd": "--kd",
}
#: The fields of ``--json`` (then ``physics``, and ``method`` for exudyn): ``design_omega_rad_s``
#: is the shaper's design frequency (null without a shaper), ``deflection_ratio`` the largest
#: end-of-arm deflection over the robot's length (small-deflection range: up to 0.05).
SUMMARY_KEYS = (
    "omega1_rad_s",
    "peak_error_m",
    "residual_amplitude_m",
    "shaper",
    "design_omega_rad_s",
    "deflection_ratio",
)
#: The choices of ``--method``: the eigen solvers of flexarm's modes, or Exudyn.
METHODS = (*EIGEN_METHODS, "exudyn")
_KEYWORD = re.compile(r"(?<![\w.-])(" + "|".join(OPTION_NAMES) + r")(?![\w-])")


def straight_robot() -> Manipulator:
    """The default robot of ``simulate``: Table I with both joint angles 0 (Section VI)."""
    return paper_manipulator(joint_angles_deg=(0.0, 0.0))


def add_parser(sub) -> None:
    """Register the ``simulate`` subcommand on the CLI's subparsers."""
    p = sub.add_parser("simulate", help="end of the arm, rigid vs flexible, during a base move")
    p.add_argument("--move", default="rest-to-rest", choices=MOVES, help="base move")
    p.add_argument("--time", type=float, required=True, help=INPUTS["move_time"].help(default=""))
    p.add_argument("--angle", type=float, help=INPUTS["move_angle"].help())
    p.add_argument(
        "--start", type=float, default=0.0, help=INPUTS["joint_angle"].help("theta1 at the start")
    )
    p.add_argument("--shaper", default="none", choices=SHAPERS, help="input shaper")
    p.add_argument(
        "--design-omega", type=float, help=INPUTS["design_omega"].help(note="needs --shaper")
    )
    p.add_argument("--damping", type=float, default=0.0, help=INPUTS["damping"].help())
    p.add_argument("--modes", type=int, help=INPUTS["n_modes"].help("modes kept, k", "all"))
    p.add_argument(
        "--dt",
        type=float,
        help=INPUTS["dt"].help(default="1/64 of the first period T1, at most T1/8"),
    )
    p.add_argument(
        "--physics",
        default=DEFAULT_PHYSICS,
        choices=PHYSICS,
        help="coupled (default: prestress of the weight and of the turn, -Omega^2 M, Coriolis, "
        "alpha x u) or linear (small deflection, no coupling)",
    )
    p.add_argument(
        "--method",
        default="eigh",
        choices=METHODS,
        help="eigen solver of the modes, or exudyn (the move run by Exudyn)",
    )
    add_model_options(
        p,
        config="robot.json describing the arms (default: Table I, theta2 = 0)",
        theta1=INPUTS["joint_angle"].help(
            "not here: the move sets theta1, see --start", default=""
        ),
        theta2=INPUTS["joint_angle"].help("theta2", default="0 as in VI"),
        base="not here: the base is clamped to the turning hub",
    )
    closed_loop.add_options(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run one simulation and print the peak and residual error of the end of the arm."""
    out = getattr(args, "out", None) or sys.stdout
    if args.theta1 is not None:
        raise CLIError("--theta1: simulate turns theta1 from --start (deg) by the move")
    if args.base is not None:
        raise CLIError("--base: simulate clamps the base to the turning hub (Section VI)")
    robot, n = robot_from_args(args, default=straight_robot)
    if any(robot.tip_load):
        raise CLIError(
            f"tip_load: simulate models no static tip load, got {list(robot.tip_load)} (from "
            "--config): remove it, or study its modes with modal"
        )
    if args.control == "pd":
        return closed_loop.run_pd(args, robot, n, out, _option_names)
    closed_loop.check_no_motor(args)
    if args.method in SIMULATORS:
        return SIMULATORS[args.method](args, robot, n, out)
    try:
        response = simulate(
            robot,
            **move_keywords(args),
            damping=args.damping,
            n_modes=args.modes,
            elements_per_arm=n,
            method=args.method,
            physics=args.physics,
        )
    except ValueError as exc:
        raise CLIError(_option_names(str(exc))) from exc
    summary = response.summary()
    keys = (*SUMMARY_KEYS, "physics")
    data = check_finite({k: summary[k] for k in keys})
    if args.json:
        print(to_json(data), file=out)
        return 0
    check_finite(summary)
    arm = response.arm
    print(
        f"flexarm simulate: {args.move}, T = {args.time:g} s, shaper {summary['shaper']}, "
        f"zeta = {arm.zeta:g}, {arm.n_modes} of {arm.n_free} modes, {arm.mesh.n_nodes} nodes, "
        f"{summary['physics']} physics",
        file=out,
    )
    print(
        f"omega1 = {summary['omega1_rad_s']:.4f} rad/s (clamped at the hub{_bends(robot)})",
        file=out,
    )
    _print_result(args, summary, out, prestressed=args.physics == "coupled")
    return 0


def run_exudyn(args: argparse.Namespace, robot: Manipulator, n: int, out) -> int:
    """``--method exudyn``: the move by :func:`flexarm.motion.multibody.simulate_exudyn`."""
    if args.damping:
        raise CLIError(f"--damping: --method exudyn models no damping, got {args.damping:g}")
    if args.modes is not None:
        raise CLIError("--modes: --method exudyn integrates every cable coordinate (no modes)")
    explicit = (args.config, args.nodes, args.elements_per_arm) != (None, None, None)
    try:
        response = simulate_exudyn(
            robot,
            **move_keywords(args),
            elements_per_arm=n if explicit else None,
        )
    except ValueError as exc:
        raise CLIError(_option_names(str(exc))) from exc
    summary = response.summary()
    keys = (*SUMMARY_KEYS, "physics", "method")
    data = check_finite({k: summary[k] for k in keys})
    if args.json:
        print(to_json(data), file=out)
        return 0
    history = response.history
    print(
        f"flexarm simulate (exudyn): {args.move}, T = {args.time:g} s, shaper "
        f"{summary['shaper']}, {len(history.t)} samples, {history.wall_time:.2f} s in Exudyn",
        file=out,
    )
    print(
        f"omega1 = {summary['omega1_rad_s']:.4f} rad/s (about the sag at --start{_bends(robot)})",
        file=out,
    )
    _print_result(args, summary, out, prestressed=True)
    return 0


#: The simulators other than flexarm's modal ones (:data:`EIGEN_METHODS`), by ``--method``.
SIMULATORS = {"exudyn": run_exudyn}


def _bends(robot: Manipulator) -> str:
    """``", theta2 = -15"`` ...: the joint angles after the base's, for the text output."""
    angles = robot.joint_angles_deg[1:]
    return "".join(f", theta{k} = {a:g}" for k, a in enumerate(angles, start=2))


def _print_result(args: argparse.Namespace, summary: dict, out, prestressed: bool) -> None:
    """The lines both methods print after omega1: the design (on the prestressed omega1 if
    ``prestressed``), the move's end, peak, residual."""
    _print_design(args, summary, out, prestressed)
    print(f"move ends at t = {summary['move_end_s']:.4f} s", file=out)
    print(
        f"peak end-of-arm error     = {summary['peak_error_m']:.6e} m (static sag included)",
        file=out,
    )
    print(
        f"residual vibration (peak) = {summary['residual_amplitude_m']:.6e} m after the move",
        file=out,
    )


def _print_design(args: argparse.Namespace, summary: dict, out, prestressed: bool) -> None:
    """Say which frequency the shaper was designed on, and why (nothing without a shaper)."""
    if summary["design_omega_rad_s"] is None:
        return
    if args.design_omega is not None:
        basis = "given by --design-omega"
    elif prestressed:
        basis = "omega1 prestressed by the weight at --start"
    else:
        basis = "omega1 of the linear model"
    print(f"shaper designed on {summary['design_omega_rad_s']:.4f} rad/s ({basis})", file=out)


def _option_names(message: str) -> str:
    """``message`` of :func:`flexarm.motion.simulate` with its keywords as options.

    >>> _option_names("move_time must be a positive finite number (s), got 0.0")
    '--time must be a positive finite number (s), got 0.0'
    """
    return _KEYWORD.sub(lambda m: OPTION_NAMES[m.group(1)], message)


__all__ = [
    "METHODS",
    "OPTION_NAMES",
    "SUMMARY_KEYS",
    "add_parser",
    "run",
    "run_exudyn",
    "straight_robot",
]
