"""``python -m flexarm simulate --control pd``: the base move with the hub driven by a PD motor.

python -m flexarm simulate --control pd --kp 2e4 --kd 300 --hub-inertia 0.1 --time 1 --json

The motor's torque ``kp (theta_ref - theta) - kd theta'`` (saturated at ``--torque-limit``)
drives the hub of inertia ``--hub-inertia`` (> 0: the rotor and hub) to track the (shaped)
command (:func:`flexarm.motion.feedback.simulate_pd`). It prints the settling time of the tip
to 1 mm of its final static position, the peak motor torque, the hub's overshoot and the
residual distance of the tip from its final rest position after the move (the arm's vibration
and, while the hub has not settled, its own swing). ``--method`` other than eigh is refused.
"""

from __future__ import annotations

import argparse

from ..model import Manipulator
from ..motion.feedback import simulate_pd
from ..spec import INPUTS
from .move_options import move_keywords
from .options import CLIError
from .output import check_finite, to_json

#: The choices of ``--control``: the prescribed hub (an ideal servo) or the PD motor.
CONTROLS = ("none", "pd")
#: The fields of ``simulate --control pd --json`` (``settling_time_s`` null: not settled at
#: the end of the run).
PD_KEYS = (
    "control",
    "kp_N_m_rad",
    "kd_N_m_s_rad",
    "torque_limit_N_m",
    "hub_inertia_kg_m2",
    "settling_time_s",
    "settle_tolerance_m",
    "peak_torque_N_m",
    "hub_overshoot_deg",
    "residual_amplitude_m",
    "shaper",
    "design_omega_rad_s",
    "move_end_s",
    "n_modes",
    "physics",
)
_PD_ONLY = ("kp", "kd", "torque_limit")
#: The ``--method`` values the PD motor's run takes (its modes are eigh's).
PD_METHODS = ("eigh",)


def add_options(p: argparse.ArgumentParser) -> None:
    """``--control`` and the motor's options on the ``simulate`` parser."""
    p.add_argument(
        "--control",
        default="none",
        choices=CONTROLS,
        help="none: the hub follows the command exactly; pd: a PD motor drives it",
    )
    p.add_argument(
        "--kp", type=float, help=INPUTS["kp"].help(note="> 0 for a move; with --control pd")
    )
    p.add_argument("--kd", type=float, help=INPUTS["kd"].help())
    p.add_argument("--torque-limit", type=float, help=INPUTS["torque_limit"].help(default="none"))


def check_no_motor(args: argparse.Namespace) -> None:
    """Refuse the motor's options without ``--control pd``."""
    for name in _PD_ONLY:
        if getattr(args, name) is not None:
            option = "--" + name.replace("_", "-")
            raise CLIError(f"{option}: the motor's options need --control pd")


def run_pd(args: argparse.Namespace, robot: Manipulator, n: int, out, rename) -> int:
    """Run :func:`~flexarm.motion.feedback.simulate_pd` and print its summary; ``rename``
    maps the keywords in an error message to the options."""
    if args.method not in PD_METHODS:
        raise CLIError(f"--method: --control pd uses eigh modes only, got {args.method}")
    if args.kp is None:
        raise CLIError("--kp: --control pd needs the motor's gain --kp (N m/rad)")
    try:
        response = simulate_pd(
            robot,
            kp=args.kp,
            kd=0.0 if args.kd is None else args.kd,
            **move_keywords(args),
            torque_limit=args.torque_limit,
            damping=args.damping,
            n_modes=args.modes,
            elements_per_arm=n,
            physics=args.physics,
        )
    except ValueError as exc:
        raise CLIError(rename(str(exc))) from exc
    summary = response.summary()
    data = check_finite({k: summary[k] for k in PD_KEYS})
    if args.json:
        print(to_json(data), file=out)
        return 0
    arm = response.servo.arm
    limit = summary["torque_limit_N_m"]
    print(
        f"flexarm simulate: {args.move}, T = {args.time:g} s, shaper {summary['shaper']}, "
        f"PD motor kp = {summary['kp_N_m_rad']:g} N m/rad, kd = {summary['kd_N_m_s_rad']:g} "
        f"N m s/rad, torque limit {'none' if limit is None else f'{limit:g} N m'}, hub "
        f"inertia {summary['hub_inertia_kg_m2']:g} kg m^2",
        file=out,
    )
    print(
        f"zeta = {arm.zeta:g}, {arm.n_modes} of {arm.n_free} modes, {arm.mesh.n_nodes} nodes, "
        f"{summary['physics']} physics, dt = {response.t[1] - response.t[0]:.4g} s",
        file=out,
    )
    if summary["design_omega_rad_s"] is not None:
        print(f"shaper designed on {summary['design_omega_rad_s']:.4f} rad/s", file=out)
    settle = summary["settling_time_s"]
    print(f"move ends at t = {summary['move_end_s']:.4f} s", file=out)
    print(
        "tip settled to 1 mm at  = "
        + (f"{settle:.4f} s" if settle is not None else f"not by t = {response.t[-1]:.4g} s"),
        file=out,
    )
    print(f"peak motor torque       = {summary['peak_torque_N_m']:.6g} N m", file=out)
    print(f"hub overshoot           = {summary['hub_overshoot_deg']:.6g} deg", file=out)
    print(
        f"residual distance       = {summary['residual_amplitude_m']:.6e} m after the move "
        "(the tip from its final rest position: the hub's own motion included)",
        file=out,
    )
    return 0


__all__ = [
    "CONTROLS",
    "PD_KEYS",
    "add_options",
    "check_no_motor",
    "run_pd",
]
