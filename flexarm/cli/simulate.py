"""``python -m flexarm simulate``: rigid vs flexible end of the arm during a base move.

python -m flexarm simulate --move rest-to-rest --time 1.0 --angle 90 --shaper zv --json
"""

from __future__ import annotations

import json

from .. import _validate as check
from ..model import paper_manipulator
from ..motion.rotating import MOVES, SHAPERS, damping_ratio, simulate


def add_simulate_command(sub) -> None:
    """Register the ``simulate`` subcommand on the CLI's subparsers."""
    p = sub.add_parser("simulate", help="end of the arm, rigid vs flexible, during a base move")
    p.add_argument("--move", default="rest-to-rest", help=f"base move: {', '.join(MOVES)}")
    p.add_argument("--time", type=float, required=True, help="move time T (s)")
    p.add_argument("--angle", type=float, help="rest-to-rest angle (deg, default 90)")
    p.add_argument("--start", type=float, default=0.0, help="theta1 at the start (deg)")
    p.add_argument("--theta2", type=float, default=0.0, help="theta2 (deg, default 0 as in VI)")
    p.add_argument("--shaper", default="none", help=f"input shaper: {', '.join(SHAPERS)}")
    p.add_argument("--design-omega", type=float, help="shaper design frequency (rad/s)")
    p.add_argument("--damping", type=float, default=0.0, help="modal damping ratio zeta")
    p.add_argument("--modes", type=int, help="modes kept, k (default all)")
    p.add_argument("--dt", type=float, help="time step (s; default 1/64 of the first period)")
    size = p.add_mutually_exclusive_group()
    size.add_argument("--nodes", type=int, help="total nodes, n_arms * n + 1 (9, 21, ...)")
    size.add_argument("--elements-per-arm", type=int, help="elements per arm")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(run=run_simulate)


def run_simulate(args) -> int:
    """Run one simulation of the Table I robot and print its peak and residual error."""
    check.choice("--move", args.move, MOVES)
    check.choice("--shaper", args.shaper, SHAPERS)
    check.positive("--time", args.time, "s")
    damping_ratio(args.damping)
    if args.modes is not None:
        check.positive_int("--modes", args.modes)
    robot = paper_manipulator(joint_angles_deg=(0.0, args.theta2))
    response = simulate(
        robot,
        move=args.move,
        move_time=args.time,
        angle_deg=args.angle,
        shaper=args.shaper,
        damping=args.damping,
        n_modes=args.modes,
        elements_per_arm=args.elements_per_arm,
        nodes=args.nodes,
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
    print(
        f"omega1 = {out['omega1_rad_s']:.4f} rad/s (clamped at the hub, theta2 = {args.theta2:g})"
    )
    print(f"move ends at t = {out['move_end_s']:.4f} s")
    print(f"peak end-of-arm error     = {out['peak_error_m']:.6e} m (static sag included)")
    print(f"residual vibration (peak) = {out['residual_amplitude_m']:.6e} m after the move")
    return 0
