"""``python -m flexarm modal``: the frequencies of a manipulator (Table I by default).

python -m flexarm modal --nodes 21 --base pinned --modes 3 --json
python -m flexarm modal --kp 1e4 --kd 50 --hub-inertia 0.1 --json

``--kp``/``--kd`` (and ``--strain-rate-gain``) put the base joint on a PD motor
(:func:`flexarm.closed_loop_modes`): the output adds each mode's ``damping_ratio`` (null for the
rigid pole at 0 of kp = 0) and the gains.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from ..analysis import METHOD_REGISTRY, METHODS, modal
from ..control import closed_loop_modes
from ..element_types import ELEMENTS
from ..results import ModalResult
from ..spec import INPUTS
from ..spectrum import PLANES, PlaneSpectrum
from .options import CLIError, add_model_options, add_prestress_options, robot_from_args
from .output import check_finite, to_json


def add_parser(sub) -> None:
    """Register the ``modal`` subcommand on the CLI's subparsers."""
    p = sub.add_parser("modal", help="frequencies of a manipulator (Table I by default)")
    add_model_options(p, tip_load=True)
    add_prestress_options(p)
    p.add_argument("--modes", type=int, default=6, help=INPUTS["n_modes"].help("number of modes"))
    p.add_argument("--method", default="auto", help=f"solver: {', '.join(METHODS)}")
    p.add_argument("--element", default="euler-bernoulli", help=f"element: {', '.join(ELEMENTS)}")
    p.add_argument(
        "--plane",
        default="in",
        help=f"{', '.join(PLANES)}: in-plane modes (default), out-of-plane bending and torsion, "
        "or both merged (each mode labelled)",
    )
    p.add_argument("--kp", type=float, help=INPUTS["kp"].help("PD motor at the base joint: kp"))
    p.add_argument("--kd", type=float, help=INPUTS["kd"].help("PD motor at the base joint: kd"))
    p.add_argument(
        "--strain-rate-gain",
        type=float,
        help=INPUTS["strain_rate_gain"].help(note="with --kp/--kd"),
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Solve the eigenproblem (Eq. 16-24) and print omega and f of the lowest modes."""
    out = getattr(args, "out", None) or sys.stdout
    robot, n = robot_from_args(args)
    if (args.kp, args.kd, args.strain_rate_gain) != (None, None, None):
        if args.plane != "in":
            raise CLIError(
                f"--plane: the closed-loop modes (--kp/--kd) are in-plane, got {args.plane}"
            )
        return run_closed_loop(args, robot, n, out)
    gravity, base_rate = args.gravity, args.base_rate
    result = modal(
        robot,
        elements_per_arm=n,
        n_modes=args.modes,
        method=args.method,
        element=args.element,
        gravity=gravity,
        base_rate=base_rate,
        plane=args.plane,
    )
    data = result_json(result)
    # plane "both": the header of the in-plane part
    head = result.in_plane if isinstance(result, PlaneSpectrum) else result
    lam = head.buckling_factor
    loaded = any(robot.tip_load)
    if gravity or base_rate or loaded:  # the JSON of an unstressed run stays as it was
        # null: no multiple of the load buckles the model (JSON has no infinity)
        buckling = None if lam is None or not np.isfinite(lam) else float(lam)
        data.update(gravity_m_s2=gravity, base_rate_rad_s=base_rate, buckling_factor=buckling)
    if robot.joint_masses:  # the JSON of a robot without them stays as it was
        data.update(joint_masses_kg_kg_m2=[list(pair) for pair in robot.joint_masses])
    if loaded:
        data.update(tip_load_n_n_nm=list(robot.tip_load))
    data = check_finite(data)
    if args.json:
        print(to_json(data), file=out)
        return 0
    print(
        f"flexarm modal: {head.n_nodes} nodes, {head.n_dof} DOF ({head.n_free_dof} free), "
        f"base {robot.base}"
        + (f" (k = {robot.base_stiffness:g} N m/rad)" if robot.base == "spring" else "")
        + (f", joint masses (kg, kg m^2) {list(robot.joint_masses)}" if robot.joint_masses else "")
        + (f", tip load (N, N, N m) {list(robot.tip_load)}" if loaded else "")
        + f", method {head.method}, element {head.element}"
        + (f", plane {args.plane}" if args.plane != "in" else "")
        + (
            f", prestress: gravity {gravity:g} m/s^2, base rate {base_rate:g} rad/s"
            if gravity or base_rate
            else ""
        ),
        file=out,
    )
    if lam is not None:
        digits = METHOD_REGISTRY[args.method].buckling_digits
        print(f"distance to buckling: {_buckling_text(lam, digits)}", file=out)
    if head.shift:
        print(
            f"K is singular (base {robot.base!r}): solved with the shift of Eq. 24, "
            f"alpha = {head.shift:.4g} rad^2/s^2",
            file=out,
        )
    if "plane" in data:
        print(f"{'mode':>4}  {'omega (rad/s)':>14}  {'f (Hz)':>12}  plane  torsion", file=out)
        columns = ("omega_rad_s", "freq_hz", "plane", "torsion_share")
        rows = zip(*(data[c] for c in columns), strict=True)
        for k, (w, f, p, t) in enumerate(rows, start=1):
            shown = "" if t is None else f"{t:.4f}"
            print(f"{k:>4}  {w:>14.4f}  {f:>12.4f}  {p:>5}  {shown:>7}", file=out)
        return 0
    print(f"{'mode':>4}  {'omega (rad/s)':>14}  {'f (Hz)':>12}", file=out)
    for k, (w, f) in enumerate(zip(data["omega_rad_s"], data["freq_hz"], strict=True), start=1):
        print(f"{k:>4}  {w:>14.4f}  {f:>12.4f}", file=out)
    return 0


def result_json(result) -> dict:
    """What ``modal --json`` prints: omega (rad/s), f (Hz), mesh size and method; out of the
    plane (``--plane out|both``) also each mode's ``plane`` and ``torsion_share`` (null for an
    in-plane or rigid mode)."""
    if isinstance(result, ModalResult) and not hasattr(result, "plane"):
        return {
            "omega_rad_s": [float(w) for w in result.omega],
            "freq_hz": [float(f) for f in result.hz],
            "n_nodes": result.n_nodes,
            "n_dof": result.n_dof,
            "method": result.method,
        }
    parts = [result] if isinstance(result, ModalResult) else [result.in_plane, result.out_of_plane]
    share = [None if np.isnan(t) else float(t) for t in result.torsion_share]
    return {
        "omega_rad_s": [float(w) for w in result.omega],
        "freq_hz": [float(f) for f in result.hz],
        "plane": [str(p) for p in result.plane],
        "torsion_share": share,
        "n_nodes": parts[0].n_nodes,
        "n_dof": sum(r.n_dof for r in parts),
        "method": result.method,
    }


def _buckling_text(lam: float, digits: int = 6) -> str:
    """The load factor lambda_cr in words (``digits`` significant), for the text output of a
    prestressed run."""
    if not np.isfinite(lam):
        return "no multiple of the load buckles the model (λ_cr = inf)"
    return f"the load buckles the model at λ_cr = {lam:.{digits}g} times itself"


def run_closed_loop(args: argparse.Namespace, robot, n: int, out) -> int:
    """``--kp``/``--kd``: the closed-loop modes of the robot on a PD motor."""
    for option, value, default in (
        ("--gravity", args.gravity, 0.0),
        ("--base-rate", args.base_rate, 0.0),
        ("--method", args.method, "auto"),
        ("--element", args.element, "euler-bernoulli"),
        ("--tip-load", list(robot.tip_load), [0.0, 0.0, 0.0]),
    ):
        if value != default:
            raise CLIError(
                f"{option}: the closed-loop modes (--kp/--kd) use the unstressed "
                f"Euler-Bernoulli model and its own solver, got {value}"
            )
    if args.kp is None and args.strain_rate_gain is not None and args.kd is None:
        raise CLIError("--strain-rate-gain: give --kp and/or --kd with it")
    result = closed_loop_modes(
        robot,
        kp=0.0 if args.kp is None else args.kp,
        kd=0.0 if args.kd is None else args.kd,
        strain_rate_gain=0.0 if args.strain_rate_gain is None else args.strain_rate_gain,
        n_modes=args.modes,
        elements_per_arm=n,
    )
    zeta = [None if np.isnan(z) else float(z) for z in result.damping_ratio]
    data = check_finite(
        {
            "omega_rad_s": [float(w) for w in result.omega],
            "freq_hz": [float(w / (2 * np.pi)) for w in result.omega],
            "damping_ratio": zeta,
            "n_nodes": result.mesh.n_nodes,
            "n_dof": result.mesh.n_dof,
            "method": "closed-loop",
            "kp_N_m_rad": result.kp,
            "kd_N_m_s_rad": result.kd,
            "strain_rate_gain_N_m2_s": result.strain_rate_gain,
            "hub_inertia_kg_m2": result.hub_inertia,
            "total_inertia_kg_m2": result.total_inertia,
        }
    )
    if args.json:
        print(to_json(data), file=out)
        return 0
    print(
        f"flexarm modal: {result.mesh.n_nodes} nodes, PD motor at the base joint: kp = "
        f"{result.kp:g} N m/rad, kd = {result.kd:g} N m s/rad"
        + (f", ks = {result.strain_rate_gain:g} N m^2 s" if result.strain_rate_gain else "")
        + f", hub inertia {result.hub_inertia:g} kg m^2 (robot {result.total_inertia:.6g} "
        "kg m^2 about the joint)",
        file=out,
    )
    if not result.stable:
        print("the closed loop is UNSTABLE (a pole with a positive real part)", file=out)
    print(f"{'mode':>4}  {'omega (rad/s)':>14}  {'f (Hz)':>12}  {'zeta':>10}", file=out)
    for k, (w, f, z) in enumerate(
        zip(data["omega_rad_s"], data["freq_hz"], zeta, strict=True), start=1
    ):
        shown = "rigid" if z is None else f"{z:.6f}"
        print(f"{k:>4}  {w:>14.4f}  {f:>12.4f}  {shown:>10}", file=out)
    return 0


__all__ = [
    "add_parser",
    "result_json",
    "run",
    "run_closed_loop",
]
