"""``python -m flexarm simulate``: rigid vs flexible end of the arm during a base move.

python -m flexarm simulate --move rest-to-rest --time 1.0 --angle 90 --shaper zv --json
python -m flexarm simulate --config robot.json --time 1.0

The robot (Table I straight, theta2 = 0, as in Section VI, or ``--config``'s) turns about a
base clamped to the hub, from ``--start``; its theta1 and base are the move's, so ``--theta1``
and ``--base`` are refused here.
"""

from __future__ import annotations

import argparse
import json

from .. import _validate as check
from ..model import Manipulator, paper_manipulator
from ..motion import MOVES, SHAPERS, damping_ratio, simulate
from .options import CLIError, add_model_options, robot_from_args


def straight_robot() -> Manipulator:
    """The default robot of ``simulate``: Table I with both joint angles 0 (Section VI)."""
    return paper_manipulator(joint_angles_deg=(0.0, 0.0))


def add_parser(sub) -> None:
    """Register the ``simulate`` subcommand on the CLI's subparsers."""
    p = sub.add_parser("simulate", help="end of the arm, rigid vs flexible, during a base move")
    p.add_argument("--move", default="rest-to-rest", help=f"base move: {', '.join(MOVES)}")
    p.add_argument("--time", type=float, required=True, help="move time T (s)")
    p.add_argument("--angle", type=float, help="rest-to-rest angle (deg, default 90)")
    p.add_argument("--start", type=float, default=0.0, help="theta1 at the start (deg)")
    p.add_argument("--shaper", default="none", help=f"input shaper: {', '.join(SHAPERS)}")
    p.add_argument("--design-omega", type=float, help="shaper design frequency (rad/s)")
    p.add_argument("--damping", type=float, default=0.0, help="modal damping ratio zeta")
    p.add_argument("--modes", type=int, help="modes kept, k (default all)")
    p.add_argument("--dt", type=float, help="time step (s; default 1/64 of the first period)")
    add_model_options(
        p,
        config="robot.json describing the arms (default: Table I, theta2 = 0)",
        theta1="not here: the move sets theta1 (see --start)",
        theta2="theta2 (deg, default 0 as in VI)",
        base="not here: the base is clamped to the turning hub",
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run one simulation and print the peak and residual error of the end of the arm."""
    check.choice("--move", args.move, MOVES)
    check.choice("--shaper", args.shaper, SHAPERS)
    check.positive("--time", args.time, "s")
    damping_ratio(args.damping)
    if args.modes is not None:
        check.positive_int("--modes", args.modes)
    if args.theta1 is not None:
        raise CLIError("--theta1: simulate turns theta1 from --start (deg) by the move")
    if args.base is not None:
        raise CLIError("--base: simulate clamps the base to the turning hub (Section VI)")
    robot, n = robot_from_args(args, default=straight_robot)
    response = simulate(
        robot,
        move=args.move,
        move_time=args.time,
        angle_deg=args.angle,
        shaper=args.shaper,
        damping=args.damping,
        n_modes=args.modes,
        elements_per_arm=n,
        start_deg=args.start,
        design_omega=args.design_omega,
        dt=args.dt,
    )
    out = response.summary()
    if args.json:
        keys = ("omega1_rad_s", "peak_error_m", "residual_amplitude_m", "shaper")
        print(json.dumps({k: out[k] for k in keys}))
        return 0
    arm = response.arm
    print(
        f"flexarm simulate: {args.move}, T = {args.time:g} s, shaper {out['shaper']}, "
        f"zeta = {arm.zeta:g}, {arm.n_modes} of {arm.n_free} modes, {arm.mesh.n_nodes} nodes"
    )
    angles = robot.joint_angles_deg[1:]
    bends = "".join(f", theta{k} = {a:g}" for k, a in enumerate(angles, start=2))
    print(f"omega1 = {out['omega1_rad_s']:.4f} rad/s (clamped at the hub{bends})")
    print(f"move ends at t = {out['move_end_s']:.4f} s")
    print(f"peak end-of-arm error     = {out['peak_error_m']:.6e} m (static sag included)")
    print(f"residual vibration (peak) = {out['residual_amplitude_m']:.6e} m after the move")
    return 0
