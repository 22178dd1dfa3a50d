"""The options every model-building subcommand shares, and the robot they describe.

``--config robot.json`` (see :mod:`flexarm.config`) gives the arms, joint angles, base, payload
and mesh; ``--theta1``, ``--theta2``, ``--base`` (with ``--base-stiffness`` for a spring base),
``--hub-inertia``, ``--tip-mass``, ``--joint-mass`` and (``modal``) ``--tip-load`` override it
(or the Table I robot), and ``--nodes`` or ``--elements-per-arm`` the mesh.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
from collections.abc import Callable

from ..config import load_config, shown_path
from ..model import BASES, Manipulator, paper_manipulator
from ..spec import INPUTS, TIP_LOAD, VECTOR_INPUTS


class CLIError(Exception):
    """A bad command line: reported as one line, exit status 2."""


#: The help text of each shared option (a subcommand may word its own); an option that is a
#: declared input (:data:`flexarm.spec.INPUTS`) shows that input's unit, range and default.
MODEL_HELP = {
    "config": "robot.json describing the arms (default: Table I)",
    "nodes": INPUTS["nodes"].help(default="21"),
    "elements_per_arm": INPUTS["elements_per_arm"].help(),
    "theta1": INPUTS["joint_angle"].help("joint angle theta1", default=""),
    "theta2": INPUTS["joint_angle"].help("joint angle theta2", default=""),
    "base": f"base support: {', '.join(BASES)}",
    "tip_mass": INPUTS["tip_mass"].help(),
    "base_stiffness": INPUTS["base_stiffness"].help(note="with --base spring"),
    "hub_inertia": INPUTS["hub_inertia"].help(),
    "joint_mass": "mass M (kg) and rotary inertia J (kg m^2) at a joint between arms, once per "
    "joint from the base outwards ("
    + ", ".join(INPUTS[name].bounds() for name in VECTOR_INPUTS["joint_masses"][:1])
    + " each; default none)",
    "tip_load": "static dead load at the tip: forces FX, FY (N) along X, Y and moment M (N m); "
    "the modes are those about its static state ("
    + ", ".join(INPUTS[name].bounds() for name in TIP_LOAD[:1])
    + " each; default none)",
}


#: The declared input (:data:`flexarm.spec.INPUTS`, or a vector of them,
#: :data:`flexarm.spec.VECTOR_INPUTS`) behind each numeric option whose name is not the input's.
OPTION_INPUTS = {
    "theta1": "joint_angle",
    "theta2": "joint_angle",
    "start": "joint_angle",
    "angle": "move_angle",
    "time": "move_time",
    "modes": "n_modes",
    "joint_mass": "joint_masses",
}


def output_path(option: str, path: str) -> str:
    """``path`` if a file can be written there, checked before any long work: not empty, not
    a directory, in an existing directory, and opened for writing (an existing file is left
    as it was, a new one removed again); else a one-line CLIError naming ``option``.

    >>> output_path("--output", "")
    Traceback (most recent call last):
    ...
    flexarm.cli.options.CLIError: --output: the path is empty: give the file to write
    """
    if not path:
        raise CLIError(f"{option}: the path is empty: give the file to write")
    shown = shown_path(path)
    if "\x00" in path:
        raise CLIError(f"{option} {shown}: cannot write: a path has no NUL character")
    if os.path.isdir(path):
        raise CLIError(f"{option} {shown}: is a directory: give a file to write")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise CLIError(f"{option} {shown}: no such directory {shown_path(parent)}")
    try:  # the real test (root passes os.access everywhere): open it, leaving no trace
        existed = os.path.exists(path)
        with open(path, "a" if existed else "x"):
            pass
        if not existed:
            os.remove(path)
    except OSError as exc:
        raise CLIError(f"{option} {shown}: cannot write there ({exc.strerror})") from None
    return path


def add_model_options(p: argparse.ArgumentParser, tip_load: bool = False, **helps: str) -> None:
    """Add ``--config``, the mesh, joint angle, base and payload options to ``p``, and with
    ``tip_load`` the static ``--tip-load FX FY M`` (a subcommand that solves the prestress).

    ``helps`` rewords the help of some of them, by destination (``theta2="..."``).
    """
    text = {**MODEL_HELP, **helps}
    p.add_argument("--config", help=text["config"])
    size = p.add_mutually_exclusive_group()
    size.add_argument("--nodes", type=int, help=text["nodes"])
    size.add_argument("--elements-per-arm", type=int, help=text["elements_per_arm"])
    p.add_argument("--theta1", type=float, help=text["theta1"])
    p.add_argument("--theta2", type=float, help=text["theta2"])
    p.add_argument("--base", help=text["base"])
    p.add_argument("--tip-mass", type=float, help=text["tip_mass"])
    p.add_argument("--base-stiffness", type=float, help=text["base_stiffness"])
    p.add_argument("--hub-inertia", type=float, help=text["hub_inertia"])
    p.add_argument(
        "--joint-mass",
        type=float,
        nargs=2,
        action="append",
        metavar=("M", "J"),
        help=text["joint_mass"],
    )
    if tip_load:
        p.add_argument(
            "--tip-load", type=float, nargs=3, metavar=("FX", "FY", "M"), help=text["tip_load"]
        )


def add_prestress_options(p: argparse.ArgumentParser) -> None:
    """Add ``--gravity`` (m/s^2, along -Y) and ``--base-rate`` (rad/s): the prestress of
    ``fa.modal(..., gravity=, base_rate=)`` (:mod:`flexarm.prestress`); both default to 0."""
    for name in ("gravity", "base_rate"):
        item = INPUTS[name]
        p.add_argument(f"--{name.replace('_', '-')}", type=float, default=0.0, help=item.help())


def robot_from_args(
    args: argparse.Namespace, default: Callable[[], Manipulator] = paper_manipulator
) -> tuple[Manipulator, int]:
    """The Manipulator and elements per arm that the :func:`add_model_options` options give.

    The robot is ``--config``'s or ``default()``, with the angles, base and tip mass given on
    the command line; the mesh is ``--nodes`` or ``--elements-per-arm``, else the config's
    ``elements_per_arm``, else 10 (the paper's 21 nodes).
    """
    robot, n_config = (default(), None) if args.config is None else load_config(args.config)
    angles = list(robot.joint_angles_deg)
    for k, value in enumerate((args.theta1, args.theta2)):
        if value is None:
            continue
        if k >= robot.n_arms:
            raise CLIError(f"--theta{k + 1} given, but the robot has {robot.n_arms} arm(s)")
        angles[k] = value
        robot = _replace(robot, f"--theta{k + 1}", joint_angles_deg=tuple(angles))
    base = _base_change(robot, args)
    if base:
        given = (("--base", args.base), ("--base-stiffness", args.base_stiffness))
        option = " with ".join(name for name, value in given if value is not None)
        robot = _replace(robot, option, **base)
    if args.hub_inertia is not None:
        robot = _replace(robot, "--hub-inertia", hub_inertia=args.hub_inertia)
    if args.tip_mass is not None:
        robot = _replace(robot, "--tip-mass", tip_mass=args.tip_mass)
    if args.joint_mass is not None:
        robot = _replace(robot, "--joint-mass", joint_masses=args.joint_mass)
    if getattr(args, "tip_load", None) is not None:
        robot = _replace(robot, "--tip-load", tip_load=tuple(args.tip_load))
    n = args.elements_per_arm
    if n is None and args.nodes is None:
        n = n_config
    return robot, robot.elements_per_arm(n, args.nodes)


def _base_change(robot: Manipulator, args: argparse.Namespace) -> dict:
    """The base fields that ``--base`` and ``--base-stiffness`` change, applied together (a
    spring base needs its stiffness at once; leaving a config's spring base drops its
    stiffness)."""
    change: dict = {}
    if args.base is not None:
        change["base"] = args.base
        if args.base != "spring":
            change["base_stiffness"] = None
    if args.base_stiffness is not None:
        change["base_stiffness"] = args.base_stiffness
    return change


def _replace(robot: Manipulator, option: str, **change) -> Manipulator:
    """``robot`` with ``change`` (validated again by Manipulator); a refusal names ``option``."""
    try:
        return dataclasses.replace(robot, **change)
    except ValueError as exc:
        raise CLIError(f"{option}: {exc}") from None


__all__ = [
    "CLIError",
    "MODEL_HELP",
    "OPTION_INPUTS",
    "add_model_options",
    "add_prestress_options",
    "output_path",
    "robot_from_args",
]
