"""Cached Exudyn tip histories (``data/reference/exudyn_histories.*``), keyed by their inputs, as
CalculiX's runs are cached: the tests compare flexarm with Exudyn's numbers without rerunning
Exudyn's time integration (minutes of CPU) every time.

A :class:`Run` is one integration: the hub prescribed
(:func:`flexarm.references.exudyn.exudyn_response`; the cache holds its sample times and tip)
or driven by the PD motor
(:func:`~flexarm.study.verification.exudyn_servo.exudyn_servo_response`; also the hub's angle
and rate). Its *key* (:func:`key`) holds every input that Exudyn sees: the arms, the elbow
angles, the weight, the step and the step count, the cable mesh, the hub command sampled at 65
times, the motor's gains and hub inertia, the Exudyn version, the Newton tolerance and a hash
of the source of the functions that build and integrate Exudyn's model. :func:`history`
returns the cached history of a run only if its key equals the stored one (numbers to 1e-9
relative: round-off of flexarm's own design frequency on another BLAS kernel is ~1e-15), and
otherwise raises :class:`StaleCacheError`, which names
the differing inputs and the command that regenerates the cache (``make references``, i.e.
``python -m flexarm.study.verification.exudyn_cache``). :data:`CASES` lists the cached runs;
``tests/test_exudyn_cache.py`` checks every stored key against the current code and runs one
case of each kind live. :mod:`~flexarm.study.verification.exudyn_runs` reads a run from the
cache when it holds it.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import inspect
import io
import json
import warnings
import zipfile
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from flexarm.model import Manipulator, paper_manipulator
from flexarm.motion import RotatingArm, SmallDeflectionWarning, command_for, make_shaper, shape
from flexarm.motion.multibody import EXUDYN_DT, exudyn_inputs
from flexarm.references import exudyn as fx
from flexarm.spec import STANDARD_GRAVITY
from flexarm.study import dynamics_moves as moves
from flexarm.study.outputs import REFERENCE
from flexarm.study.verification import exudyn_servo as servo

#: The index (keys, JSON) and the histories (per sample: t, tip x, y and, on the PD motor, the
#: hub angle and rate; compressed npz).
INDEX = REFERENCE / "exudyn_histories.json"
HISTORIES = REFERENCE / "exudyn_histories.npz"
#: Relative tolerance of a number of the key (round-off of a computed input is ~1e-15).
KEY_RTOL = 1e-9
#: Samples of the hub command in the key.
COMMAND_SAMPLES = 65
REGENERATE = "make references (python -m flexarm.study.verification.exudyn_cache)"


class StaleCacheError(RuntimeError):
    """A run whose inputs differ from the cached run's, or that is not cached."""


@dataclass(frozen=True)
class Run:
    """One Exudyn integration for ``steps`` steps of ``dt`` (s) from the static sag under
    ``gravity`` (m/s^2): the hub angle ``theta(t)`` (rad) prescribed, or with ``gains`` the
    hub driven by the PD motor tracking it (:mod:`~flexarm.study.verification.exudyn_servo`)."""

    robot: Manipulator
    theta: Callable[[float], float]
    steps: int
    dt: float
    gravity: float
    elements_per_arm: int = fx.ELEMENTS_PER_ARM
    gains: servo.ServoGains | None = None

    @property
    def t_end(self) -> float:
        """End time of the run (s)."""
        return self.steps * self.dt

    def live(self) -> fx.ExudynResponse | servo.ServoHistory:
        """Run Exudyn now."""
        if self.gains is None:
            return fx.exudyn_response(
                self.robot, self.theta, self.t_end, self.dt, self.gravity, self.elements_per_arm
            )
        return servo.exudyn_servo_response(
            self.robot, self.theta, self.gains, self.t_end, self.dt, self.gravity,
            self.elements_per_arm,
        )  # fmt: skip


@functools.cache
def _source_hash(driven: bool = False) -> str:
    """SHA-256 (16 hex digits) of the source of what builds and integrates Exudyn's model (and
    its PD motor if ``driven``)."""
    parts: tuple[Callable | type, ...] = (
        fx.build_robot, fx._settings, fx._solve_static, fx.exudyn_response, fx.integrate
    )  # fmt: skip
    if driven:
        parts += (servo.ServoGains, servo._drive, servo.exudyn_servo_response)
    text = "".join(inspect.getsource(f) for f in parts)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def key(run: Run) -> dict:
    """Every input of ``run`` that Exudyn sees, as JSON-ready values."""
    times = np.linspace(0.0, run.t_end, COMMAND_SAMPLES)
    arms = [[a.length, a.E, a.rho, a.area, a.inertia] for a in run.robot.arms]
    motor = {} if run.gains is None else dataclasses.asdict(run.gains)
    return {
        **motor,
        "exudyn": fx.EXUDYN_VERSION,
        "source": _source_hash(run.gains is not None),
        "newton_tolerance": fx.NEWTON_TOLERANCE,
        "elements_per_arm": int(run.elements_per_arm),
        "steps": int(run.steps),
        "arms": arms,
        "elbows_deg": list(run.robot.joint_angles_deg[1:]),
        "gravity": float(run.gravity),
        "dt": float(run.dt),
        "theta": [float(run.theta(float(t))) for t in times],
    }


def differences(stored: dict, current: dict) -> list[str]:
    """The names of the entries of two keys that differ (numbers beyond :data:`KEY_RTOL`)."""
    names = []
    for name in sorted(set(stored) | set(current)):
        a, b = stored.get(name), current.get(name)
        if isinstance(a, str | int) or isinstance(b, str | int) or a is None or b is None:
            same = a == b
        else:
            x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
            same = x.shape == y.shape and bool(np.allclose(x, y, rtol=KEY_RTOL, atol=0.0))
        if not same:
            names.append(name)
    return names


# ------------------------------------------------------------------ the cached runs
def coupled_run(theta2: float, move: str, move_time: float, shaper: str, div: int) -> Run:
    """tests/test_motion_coupled.py's Exudyn run: the paper's arms at ``theta2`` (deg), the base
    move shaped as :func:`flexarm.motion.simulate` does by default (on the prestressed omega1),
    under 9.81 m/s^2, on flexarm's time grid at dt = T1 / (64 div)."""
    robot = paper_manipulator(joint_angles_deg=(0.0, theta2))
    arm = RotatingArm(robot)
    angle = None if move == "turn" else 90.0
    base = command_for(move, move_time, angle)
    command = shape(base, make_shaper(shaper, arm.design_omega(base), 0.0))
    with warnings.catch_warnings():  # the 0.37 s move deflects 9.5 %: Exudyn's range
        warnings.simplefilter("ignore", SmallDeflectionWarning)
        r = arm.simulate(command, arm.period1 / 64 / div, physics="linear")
    return Run(robot, lambda s: float(command.theta(np.array([s]))[0]), len(r.t) - 1, r.dt, 9.81)


def _coupled_cases() -> dict[str, Callable[[], Run]]:
    grid = [(move, time, "none") for move, time in COUPLED_MOVES]
    grid += [(move, time, "zv") for move, time in COUPLED_MOVES if move != "turn"]
    cases = {}
    for theta2 in (-15.0, 0.0):
        for move, time, shaper in grid:
            for div in (4, 8):
                name = coupled_name(theta2, move, time, shaper, div)
                cases[name] = _bind(coupled_run, theta2, move, time, shaper, div)
    return cases


def _bind(f, *args) -> Callable[[], Run]:
    return lambda: f(*args)


def coupled_name(theta2: float, move: str, move_time: float, shaper: str, div: int) -> str:
    """The name of :func:`coupled_run`'s case in the cache."""
    return f"coupled theta2={theta2:g} {move} {move_time:g}s {shaper} dt=T1:{64 * div}"


#: The base moves of tests/test_motion_coupled.py (ZV on the rest-to-rest ones).
COUPLED_MOVES = (("rest-to-rest", 1.0), ("rest-to-rest", 0.37), ("turn", 2.0))


def notebook_run(
    theta2: float,
    move: str,
    move_time: float,
    angle_deg: float | None,
    shaper: str,
    dt: float | None = None,
) -> Run:
    """Notebook 10a's Exudyn run (:func:`flexarm.study.model_comparison.exudyn_run`): the
    paper's arms at ``theta2`` (deg) under 9.81 m/s^2, the move as
    :func:`~flexarm.motion.multibody.simulate_exudyn` makes it, at its default step or ``dt``."""
    robot = paper_manipulator(joint_angles_deg=(0.0, theta2))
    inputs = exudyn_inputs(
        robot, move, move_time, angle_deg, shaper, gravity=STANDARD_GRAVITY, dt=dt
    )
    i = inputs
    return Run(robot, i.theta, i.n_total, i.dt, i.gravity, i.elements_per_arm)


def _notebook_cases() -> dict[str, Callable[[], Run]]:
    """Notebook 10a's runs, at its theta2 = 0 (Section VI) and at -15 deg (Table I, its re-run
    in tests/test_reruns.py): each compared move with each shaper, the ZV turn at the finer
    step, the unshaped moves of the deflection range."""
    calls = [(*m, s, None) for m in moves.MOVES_COMPARED for s in moves.SHAPERS_COMPARED]
    calls.append(("turn", 2.0, None, "zv", moves.FINE_DT))
    calls += [("rest-to-rest", t, 90.0, "none", None) for t in moves.DEFLECTION_TIMES]
    cases = {}
    for theta2 in (0.0, -15.0):
        for move, time, angle, shaper, dt in calls:
            step = EXUDYN_DT if dt is None else dt
            name = f"10a theta2={theta2:g} {move} {time:g}s {shaper} dt={step:g}"
            cases[name] = _bind(notebook_run, theta2, move, time, angle, shaper, dt)
    return cases


#: tests/test_motion_feedback_exudyn.py's robot on its PD motor: Section VI's straight arms,
#: a 0.1 kg m^2 hub, a stiff well-damped motor (kp in N m/rad, kd in N m s/rad).
SERVO_ROBOT = paper_manipulator(joint_angles_deg=(0.0, 0.0), hub_inertia=0.1)
SERVO_KP, SERVO_KD = 2e4, 300.0
#: Its closed-loop runs: (move, move time in s, angle, start angle in deg, settle in s), the
#: three moves of the comparison with 2 s to settle and the weight held arm down.
SERVO_MOVES = (
    *((move, time, angle, 0.0, 2.0) for move, time, angle in moves.MOVES_COMPARED),
    ("rest-to-rest", 0.37, -90.0, 90.0, 0.0),
)


def servo_run(
    move: str, move_time: float, angle_deg: float | None, start_deg: float, settle: float
) -> Run:
    """The closed-loop Exudyn run of
    :func:`~flexarm.study.verification.exudyn_servo.simulate_pd_exudyn` for
    :data:`SERVO_ROBOT` and these arguments."""
    i = servo.pd_exudyn_inputs(
        SERVO_ROBOT, SERVO_KP, SERVO_KD, move, move_time, angle_deg, start_deg=start_deg,
        settle=settle,
    )  # fmt: skip
    return Run(i.arms, i.theta, i.n_total, i.dt, i.gravity, i.elements_per_arm, i.gains)


def _servo_cases() -> dict[str, Callable[[], Run]]:
    return {
        f"servo {move} {time:g}s to {angle} from {start:g} settle {settle:g}s": _bind(
            servo_run, move, time, angle, start, settle
        )
        for move, time, angle, start, settle in SERVO_MOVES
    }


#: Every cached run, by name: a function that builds it from the current code.
CASES: dict[str, Callable[[], Run]] = {
    **_coupled_cases(),
    **_notebook_cases(),
    **_servo_cases(),
}


# ------------------------------------------------------------------ reading and writing
def stored_keys() -> dict[str, dict]:
    """The keys of the cached runs, by name (empty without a cache)."""
    return json.loads(INDEX.read_text()) if INDEX.is_file() else {}


def history(name: str, run: Run | None = None) -> fx.ExudynResponse | servo.ServoHistory:
    """The cached Exudyn response of case ``name`` (built by :data:`CASES`, or ``run``): the
    stored tip history, with the hub angle and the rigid tip of the current command.

    Raises StaleCacheError if the case is not cached or its inputs changed."""
    run = CASES[name]() if run is None else run
    stored = stored_keys().get(name)
    if stored is None:
        raise StaleCacheError(f"Exudyn run {name!r} is not cached: run {REGENERATE}")
    changed = differences(stored, key(run))
    if changed:
        raise StaleCacheError(
            f"cached Exudyn run {name!r} is stale ({', '.join(changed)} changed): run {REGENERATE}"
        )
    with np.load(HISTORIES) as data:
        t, tip, hub = data[name][:, 0], data[name][:, 1:3], data[name][:, 3:]
    ref = np.array([run.theta(float(s)) for s in t])
    if run.gains is None:
        return fx.ExudynResponse(t, ref, tip, fx._rigid_tip(run.robot, ref), float("nan"))
    theta, rate = hub[:, 0], hub[:, 1]  # as exudyn_servo_response makes the torque
    torque = np.array([run.gains.torque(e, r) for e, r in zip(ref - theta, rate, strict=True)])
    return servo.ServoHistory(t, theta, rate, tip, torque, float("nan"))


def _columns(response: fx.ExudynResponse | servo.ServoHistory) -> np.ndarray:
    """What the cache keeps of a response: t, the tip (x, y) and, driven, the hub's angle and
    rate."""
    if isinstance(response, servo.ServoHistory):
        return np.column_stack([response.t, response.tip, response.theta, response.rate])
    return np.column_stack([response.t, response.tip])


def write_cache(names=None) -> dict[str, dict]:
    """Run Exudyn for every case of :data:`CASES` (or ``names``) and store the tip histories
    and keys under data/reference/ (cases not rerun keep their stored entries)."""
    keys = stored_keys()
    arrays = dict(np.load(HISTORIES)) if HISTORIES.is_file() else {}
    for name in CASES if names is None else names:
        run = CASES[name]()
        response = run.live()
        if len(response.t) != run.steps + 1:
            raise RuntimeError(f"{name}: Exudyn returned {len(response.t)} samples")
        arrays[name] = _columns(response)
        keys[name] = key(run)
        print(f"{name}: {len(response.t)} samples, {response.wall_time:.1f} s", flush=True)
    arrays = {k: arrays[k] for k in CASES if k in arrays}
    keys = {k: keys[k] for k in CASES if k in keys}
    REFERENCE.mkdir(parents=True, exist_ok=True)
    _write_npz(HISTORIES, arrays)
    INDEX.write_text(json.dumps(keys, indent=1) + "\n")
    return keys


def _write_npz(path, arrays: dict) -> None:
    """``np.savez_compressed`` with a fixed date in the zip entries: the same histories give
    the same bytes."""
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, array in arrays.items():
            buffer = io.BytesIO()
            np.lib.format.write_array(buffer, np.ascontiguousarray(array), allow_pickle=False)
            archive.writestr(
                zipfile.ZipInfo(f"{name}.npy", (1980, 1, 1, 0, 0, 0)),
                buffer.getvalue(),
                zipfile.ZIP_DEFLATED,
            )


if __name__ == "__main__":
    write_cache()


__all__ = [
    "CASES",
    "COUPLED_MOVES",
    "HISTORIES",
    "INDEX",
    "KEY_RTOL",
    "Run",
    "StaleCacheError",
    "coupled_name",
    "coupled_run",
    "differences",
    "history",
    "key",
    "notebook_run",
    "stored_keys",
    "servo_run",
    "SERVO_KD",
    "SERVO_KP",
    "SERVO_MOVES",
    "SERVO_ROBOT",
    "write_cache",
]
