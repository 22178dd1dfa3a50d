"""``python -m flexarm modal``: the frequencies of a manipulator (Table I by default).

python -m flexarm modal --nodes 21 --base pinned --modes 3 --json
"""

from __future__ import annotations

import argparse
import json

from ..analysis import METHODS, modal
from ..elements import ELEMENTS
from ..results import ModalResult
from .options import add_model_options, robot_from_args


def add_parser(sub) -> None:
    """Register the ``modal`` subcommand on the CLI's subparsers."""
    p = sub.add_parser("modal", help="frequencies of a manipulator (Table I by default)")
    add_model_options(p)
    p.add_argument("--modes", type=int, default=6, help="number of modes (default 6)")
    p.add_argument("--method", default="cholesky", help=f"solver: {', '.join(METHODS)}")
    p.add_argument("--element", default="euler-bernoulli", help=f"element: {', '.join(ELEMENTS)}")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Solve the eigenproblem (Eq. 16-24) and print omega and f of the lowest modes."""
    robot, n = robot_from_args(args)
    result = modal(
        robot, elements_per_arm=n, n_modes=args.modes, method=args.method, element=args.element
    )
    if args.json:
        print(json.dumps(result_json(result)))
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


def result_json(result: ModalResult) -> dict:
    """What ``modal --json`` prints: omega (rad/s), f (Hz), mesh size and method."""
    return {
        "omega_rad_s": [float(w) for w in result.omega],
        "freq_hz": [float(f) for f in result.hz],
        "n_nodes": result.n_nodes,
        "n_dof": result.n_dof,
        "method": result.method,
    }
