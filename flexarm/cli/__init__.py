"""The command-line interface: ``python -m flexarm modal ...``.

Every error exits with status 2 and one line on stderr, ``flexarm: error: ...``, naming the
parameter and what is allowed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys

import numpy as np

from ..analysis import METHODS, modal
from ..bench import add_bench_command
from ..config import load_config
from ..elements import ELEMENTS
from ..model import BASES, paper_manipulator
from .simulate import add_simulate_command


class CLIError(Exception):
    """A bad command line: reported as one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        raise CLIError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="flexarm", description="Modal analysis of flexible manipulators.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    add_modal_command(sub)
    add_simulate_command(sub)
    add_bench_command(sub)
    return parser


def add_modal_command(sub) -> None:
    p = sub.add_parser("modal", help="frequencies of a manipulator (Table I by default)")
    p.add_argument("--config", help="robot.json describing the arms (default: Table I)")
    size = p.add_mutually_exclusive_group()
    size.add_argument("--nodes", type=int, help="total nodes, n_arms * n + 1 (9, 21, ...)")
    size.add_argument("--elements-per-arm", type=int, help="elements per arm")
    p.add_argument("--theta1", type=float, help="joint angle theta1 (deg)")
    p.add_argument("--theta2", type=float, help="joint angle theta2 (deg)")
    p.add_argument("--base", help=f"base support: {', '.join(BASES)}")
    p.add_argument("--tip-mass", type=float, help="payload mass at the tip (kg)")
    p.add_argument("--modes", type=int, default=6, help="number of modes (default 6)")
    p.add_argument("--method", default="cholesky", help=f"solver: {', '.join(METHODS)}")
    p.add_argument("--element", default="euler-bernoulli", help=f"element: {', '.join(ELEMENTS)}")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(run=run_modal)


def robot_from_args(args):
    """The Manipulator and mesh size the ``modal``-style options describe."""
    robot, n_config = load_config(args.config) if args.config else (paper_manipulator(), None)
    angles = list(robot.joint_angles_deg)
    for k, value in enumerate((args.theta1, args.theta2)):
        if value is None:
            continue
        if k >= robot.n_arms:
            raise CLIError(f"--theta{k + 1} given, but the robot has {robot.n_arms} arm(s)")
        angles[k] = value
    changes = {"joint_angles_deg": tuple(angles)}
    if args.base is not None:
        changes["base"] = args.base
    if args.tip_mass is not None:
        changes["tip_mass"] = args.tip_mass
    robot = dataclasses.replace(robot, **changes)  # validates again
    n = args.elements_per_arm
    if n is None and args.nodes is None:
        n = n_config
    return robot, robot.elements_per_arm(n, args.nodes)


def run_modal(args) -> int:
    robot, n = robot_from_args(args)
    result = modal(
        robot, elements_per_arm=n, n_modes=args.modes, method=args.method, element=args.element
    )
    if args.json:
        print(json.dumps(modal_json(result)))
        return 0
    print(
        f"flexarm modal: {result.n_nodes} nodes, {result.n_dof} DOF ({result.n_free_dof} free), "
        f"base {robot.base}, method {result.method}, element {result.element}"
    )
    if result.shift:
        print(
            f"K is singular (base {robot.base!r}): solved with the shift of Eq. 24, "
            f"alpha = {result.shift:.4g} rad^2/s^2"
        )
    print(f"{'mode':>4}  {'omega (rad/s)':>14}  {'f (Hz)':>12}")
    for k, (w, f) in enumerate(zip(result.omega, result.hz, strict=True), start=1):
        print(f"{k:>4}  {w:>14.4f}  {f:>12.4f}")
    return 0


def modal_json(result) -> dict:
    return {
        "omega_rad_s": [float(w) for w in result.omega],
        "freq_hz": [float(f) for f in result.hz],
        "n_nodes": result.n_nodes,
        "n_dof": result.n_dof,
        "method": result.method,
    }


def main(argv=None) -> int:
    """Run the CLI; return the exit status."""
    try:
        args = build_parser().parse_args(argv)
        return args.run(args)
    except (CLIError, ValueError, TypeError, np.linalg.LinAlgError, OSError) as exc:
        print(f"flexarm: error: {exc}", file=sys.stderr)
        return 2
