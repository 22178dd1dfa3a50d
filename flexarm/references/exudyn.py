"""Exudyn (flexible multibody dynamics, C++ with Python bindings) as an independent reference
for the moving, sagging robot.

The robot is rebuilt in Exudyn, not handed flexarm's mesh: each arm is ``elements_per_arm``
geometrically exact ANCF cable elements (``ObjectANCFCable2D``: Euler-Bernoulli bending and
axial strain, position and slope nodes ``NodePoint2DSlope1`` with coordinates ``[x, y, x', y']``,
no rotary inertia), the rigid elbow at ``theta2`` is a ``GenericJoint`` fixing the relative
position and rotation of the two slope nodes that meet there (an Exudyn slope node's rotation
is the absolute angle of its slope vector), and arm 1 is clamped by another ``GenericJoint`` to
a hub (``ObjectRigidBody2D``) whose x, y are held and whose angle is prescribed by a
``CoordinateConstraint`` with an ``offsetUserFunction`` returning ``theta1(t) - theta1(0)``.
The weight is a ``LoadMassProportional`` of every element along -Y. The calls follow the
installed ``exudyn`` 1.13.6 (``itemInterface.py``, ``solver.py``) and Exudyn's
``Examples/ANCFrotatingCable2D.py`` (a cable clamped to a hub driven by a coordinate offset).

Only the arms of the robot and its ``theta2`` are used (no payload, no joint flexibility); the
hub angle comes from the caller, as in :class:`flexarm.motion.RotatingArm`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _validate as check
from .. import spec
from .._numerics import rotate
from ..model import Manipulator
from ..spec import STANDARD_GRAVITY
from .errors import ReferenceSolverError, one_line

#: The version pinned in environment.txt, named in the install hint.
EXUDYN_VERSION = "1.13.6"
#: Default mesh: ANCF cable elements per arm. The first frequency of the paper's robot then
#: agrees with flexarm's converged Hermite frame to ~2e-7 (8 elements: 39.257829 rad/s).
ELEMENTS_PER_ARM = 8
FRAMES = ("fixed", "hub")
#: Absolute goal of the dynamic Newton iteration (N); see :func:`_settings`.
NEWTON_TOLERANCE = 1e-5

_INSTALL_HINT = f"Exudyn is not importable: pip install exudyn=={EXUDYN_VERSION}"


def import_exudyn():
    """Import ``exudyn`` or raise ImportError with the install hint."""
    try:
        import exudyn
    except Exception as exc:  # a broken wheel raises OSError/RuntimeError, not ImportError
        raise ImportError(f"{_INSTALL_HINT} ({type(exc).__name__}: {exc})") from exc
    return exudyn


def available() -> bool:
    """True if Exudyn can be imported here."""
    try:
        import_exudyn()
    except ImportError:
        return False
    return True


@dataclass
class ExudynRobot:
    """An assembled Exudyn model of the robot (see the module docstring).

    ``SC`` and ``mbs`` are Exudyn's system container and main system; ``tip_node`` is the last
    slope node of the last arm; ``static`` is True while the hub must stay at ``theta1(0)``
    (the static solver runs its load steps over a pseudo-time 0..1, which must not move it).
    """

    SC: Any
    mbs: Any
    tip_node: int
    theta0: float
    static: bool = True
    exu: Any = field(default=None, repr=False)
    hub_node: int = -1


def build_robot(
    robot: Manipulator,
    theta1_of_t: Callable[[float], float],
    gravity: float = 0.0,
    elements_per_arm: int = ELEMENTS_PER_ARM,
    servo: Callable | None = None,
) -> ExudynRobot:
    """Build and assemble the Exudyn model of ``robot`` with the hub angle ``theta1_of_t(t)``
    (rad, absolute; the robot's own ``theta1`` is not used) and the weight ``gravity`` (m/s^2)
    along -Y.

    ``servo(ii, mbs, ground, coordinate, offset) -> hub inertia`` replaces the prescribed hub
    angle: it adds the drive between the ground's and the hub's rotation coordinate markers
    (:mod:`flexarm.references.exudyn_servo`), ``offset(t)`` being the hub command minus its
    initial value (0 while the model is static), and returns the hub's rotary inertia."""
    n, g = _check_robot(robot, gravity, elements_per_arm)  # before the import: no Exudyn needed
    exu = import_exudyn()
    from exudyn import itemInterface as ii
    from exudyn.rigidBodyUtilities import RotationMatrixZ

    theta0 = check.finite("theta1_of_t(0)", theta1_of_t(0.0), "rad")
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    model = ExudynRobot(SC, mbs, -1, theta0, exu=exu)

    def hub_offset(mbs, t, item, offset):
        return 0.0 if model.static else float(theta1_of_t(t)) - theta0

    ground = mbs.AddMarker(
        ii.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(ii.NodePointGround()), coordinate=0)
    )
    hub_node = mbs.AddNode(ii.NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, theta0]))
    model.hub_node = hub_node
    # the hub is held on x and y (its mass only enters the constraint forces); its rotation
    # is prescribed, or driven by the servo (then the inertia is the servo's hub's)
    markers = [
        mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=hub_node, coordinate=k)) for k in range(3)
    ]
    inertia = 1.0
    if servo is not None:
        inertia = servo(ii, mbs, ground, markers[2], lambda t: hub_offset(mbs, t, 0, 0.0))
    hub = mbs.AddObject(ii.ObjectRigidBody2D(nodeNumber=hub_node, mass=1.0, inertia=inertia))
    for k, coordinate in enumerate(markers if servo is None else markers[:2]):
        offset = dict(offsetUserFunction=hub_offset) if k == 2 else {}
        mbs.AddObject(ii.CoordinateConstraint(markerNumbers=[ground, coordinate], **offset))
    previous = mbs.AddMarker(ii.MarkerBodyRigid(bodyNumber=hub, localPosition=[0.0, 0.0, 0.0]))

    start, beta = np.zeros(2), theta0
    for k, arm in enumerate(robot.arms):
        beta += np.radians(robot.joint_angles_deg[k]) if k else 0.0
        d = np.array([np.cos(beta), np.sin(beta)])
        h = arm.length / n
        nodes = [
            mbs.AddNode(ii.NodePoint2DSlope1(referenceCoordinates=[*(start + j * h * d), *d]))
            for j in range(n + 1)
        ]
        for j in range(n):
            element = mbs.AddObject(
                ii.ObjectANCFCable2D(
                    nodeNumbers=[nodes[j], nodes[j + 1]],
                    length=h,
                    massPerLength=arm.rho * arm.area,
                    bendingStiffness=arm.E * arm.inertia,
                    axialStiffness=arm.E * arm.area,
                )
            )
            if g:
                mass = mbs.AddMarker(ii.MarkerBodyMass(bodyNumber=element))
                mbs.AddLoad(ii.LoadMassProportional(markerNumber=mass, loadVector=[0.0, -g, 0.0]))
        first = mbs.AddMarker(ii.MarkerNodeRigid(nodeNumber=nodes[0]))
        # clamp (k = 0) or rigid elbow: x, y and the rotation about z held, the elbow turned
        # by theta_k in the frame of the previous arm's end
        mbs.AddObject(
            ii.GenericJoint(markerNumbers=[previous, first], constrainedAxes=[1, 1, 0, 0, 0, 1])
        )
        if k + 1 < robot.n_arms:
            turn = RotationMatrixZ(np.radians(robot.joint_angles_deg[k + 1]))
            previous = mbs.AddMarker(
                ii.MarkerNodeRigid(
                    nodeNumber=nodes[-1], localHT=exu.HT(rotation=turn, translation=[0.0] * 3)
                )
            )
        start = start + arm.length * d
        model.tip_node = nodes[-1]
    mbs.Assemble()
    return model


def _check_robot(robot, gravity, elements_per_arm):
    if not isinstance(robot, Manipulator):
        raise TypeError(f"robot must be a Manipulator, got {type(robot).__name__}")
    if robot.base != "clamped" or robot.tip_mass or robot.tip_inertia:
        raise ValueError(
            "the Exudyn reference models a robot clamped to the hub, no payload: got "
            f"base={robot.base!r}, tip_mass={robot.tip_mass:g}, tip_inertia={robot.tip_inertia:g}"
        )
    if any(m or j for m, j in robot.joint_masses):
        raise ValueError(
            "the Exudyn reference models no joint masses, got joint_masses="
            f"{list(robot.joint_masses)}"
        )
    if any(robot.tip_load):
        raise ValueError(
            f"the Exudyn reference models no static tip load, got tip_load={list(robot.tip_load)}"
        )
    n = check.positive_int("elements_per_arm", elements_per_arm)
    return n, check.non_negative("gravity", gravity, "m/s^2")


def _settings(exu):
    settings = exu.SimulationSettings()
    settings.solution.file.write = False
    settings.staticSolver.verboseMode = 0
    settings.timeIntegration.verboseMode = 0
    # Newton's residual (N) stalls near 1e-6 in round-off of the stiff axial terms (EA ~ 1e8
    # N), far above relTol times the small initial residual of a slow move: an absolute
    # goal of 1e-5 N (a tip error ~1e-9 m) ends the iteration instead
    settings.timeIntegration.newton.absoluteTolerance = NEWTON_TOLERANCE
    settings.staticSolver.newton.absoluteTolerance = NEWTON_TOLERANCE  # arm vertical: the same
    return settings


def _solve_static(model: ExudynRobot, settings) -> None:
    """The static sag under the weight, made the initial state (``updateInitialValues``)."""
    try:
        model.mbs.SolveStatic(settings, updateInitialValues=True)
    except Exception as exc:  # exudyn.SolverError
        raise ReferenceSolverError(
            f"Exudyn's static solver failed: {one_line(str(exc), 100)}"
        ) from exc


def exudyn_frequencies(
    robot: Manipulator,
    theta1_deg: float | None = None,
    gravity: float = 0.0,
    elements_per_arm: int = ELEMENTS_PER_ARM,
    n_modes: int = 3,
) -> np.ndarray:
    """Lowest ``n_modes`` natural frequencies (rad/s) of the linearisation about the static
    (sagged) state, by ``mbs.ComputeODE2Eigenvalues`` (dense ``eigh`` of the ODE2 jacobian and
    mass matrix, projected onto the null space of the constraint jacobian).

    ``theta1_deg`` is the hub angle (default the robot's ``theta1``); with ``gravity`` the
    tangent stiffness holds the weight's geometric stiffness of the sagged arms.
    """
    theta1 = robot.joint_angles_deg[0] if theta1_deg is None else theta1_deg
    theta1 = np.radians(spec.check("joint_angle", theta1, "theta1_deg"))
    n_modes = check.positive_int("n_modes", n_modes)
    model = build_robot(robot, lambda t: theta1, gravity, elements_per_arm)
    settings = _settings(model.exu)
    if gravity:
        _solve_static(model, settings)
    w2, _ = model.mbs.ComputeODE2Eigenvalues(settings, useAbsoluteValues=False)
    w2 = np.sort(np.asarray(w2, dtype=float))[:n_modes]
    if not np.all(w2 > 0):
        raise ReferenceSolverError(
            f"Exudyn's linearisation has a non-positive eigenvalue ({w2[0]:.3g}); use gravity=0"
        )
    return np.sqrt(w2)


def exudyn_first_frequency(
    robot: Manipulator,
    theta1_deg: float | None = None,
    gravity: float = 0.0,
    elements_per_arm: int = ELEMENTS_PER_ARM,
) -> float:
    """The first natural frequency (rad/s) of the robot about its static sag
    (:func:`exudyn_frequencies`).

    >>> from flexarm.model import paper_manipulator
    >>> round(exudyn_first_frequency(paper_manipulator()), 4)  # doctest: +SKIP
    39.2578
    """
    return float(exudyn_frequencies(robot, theta1_deg, gravity, elements_per_arm, 1)[0])


def exudyn_static_tip(
    robot: Manipulator,
    theta1_deg: float | None = None,
    gravity: float = STANDARD_GRAVITY,
    elements_per_arm: int = ELEMENTS_PER_ARM,
) -> np.ndarray:
    """The tip (x, y) in metres, fixed frame, of the robot sagging under its weight at the hub
    angle ``theta1_deg`` (default the robot's ``theta1``): Exudyn's geometrically nonlinear
    static solution."""
    theta1 = robot.joint_angles_deg[0] if theta1_deg is None else theta1_deg
    theta1 = np.radians(spec.check("joint_angle", theta1, "theta1_deg"))
    model = build_robot(robot, lambda t: theta1, gravity, elements_per_arm)
    if gravity:
        _solve_static(model, _settings(model.exu))
    position = model.mbs.GetNodeOutput(model.tip_node, model.exu.OutputVariableType.Position)
    return np.asarray(position, dtype=float)[:2]


@dataclass(frozen=True)
class ExudynResponse:
    """Tip history of an Exudyn simulation: times ``t`` (s), hub angle ``theta`` (rad), tip
    position ``tip`` (n_t, 2) in the fixed frame, the rigid robot's tip ``rigid_tip`` (n_t, 2)
    in the fixed frame, and the wall time of the static and dynamic solves (s)."""

    t: np.ndarray
    theta: np.ndarray
    tip: np.ndarray
    rigid_tip: np.ndarray
    wall_time: float

    def deflection(self, frame: str = "hub") -> np.ndarray:
        """Tip minus rigid tip (n_t, 2), in the fixed frame or in the frame turning with the hub
        (components along and across the rigid robot at theta1 = 0)."""
        check.choice("frame", frame, FRAMES)
        d = self.tip - self.rigid_tip
        return d if frame == "fixed" else rotate(-self.theta, d)


def exudyn_response(
    robot: Manipulator,
    theta1_of_t: Callable[[float], float],
    t_end: float,
    dt: float,
    gravity: float = 0.0,
    elements_per_arm: int = ELEMENTS_PER_ARM,
    spectral_radius: float = 1.0,
) -> ExudynResponse:
    """The tip history of the robot with the hub angle ``theta1_of_t(t)`` (rad) prescribed,
    starting at rest in the static sag at ``theta1_of_t(0)``.

    Exudyn's implicit generalized-alpha integrator (index-3 constraints, fixed step ``dt``,
    ``spectral_radius`` 1: no numerical damping, the trapezoidal rule's second order), the tip
    sampled every step by a ``SensorNode`` of its position. ``theta1_of_t`` should start with
    zero rate and acceleration (Exudyn does not use the user function for the initial
    accelerations).
    """
    t_end = check.positive("t_end", t_end, "s")
    dt = check.positive("dt", dt, "s")
    steps = max(1, round(t_end / dt))
    rho = check.finite("spectral_radius", spectral_radius)
    if not 0.0 <= rho <= 1.0:
        raise ValueError(f"spectral_radius must lie in [0, 1], got {check.shown(spectral_radius)}")
    model = build_robot(robot, theta1_of_t, gravity, elements_per_arm)
    exu, mbs = model.exu, model.mbs
    from exudyn import itemInterface as ii

    sensor = mbs.AddSensor(
        ii.SensorNode(
            nodeNumber=model.tip_node,
            storeInternal=True,
            writeToFile=False,
            outputVariableType=exu.OutputVariableType.Position,
        )
    )
    wall = integrate(exu, mbs, model, steps, dt, rho, gravity)
    data = np.asarray(mbs.GetSensorStoredData(sensor), dtype=float)
    t, tip = data[:, 0], data[:, 1:3]
    theta = np.array([float(theta1_of_t(s)) for s in t])
    return ExudynResponse(t, theta, tip, _rigid_tip(robot, theta), wall)


def _rigid_tip(robot: Manipulator, theta: np.ndarray) -> np.ndarray:
    """The rigid robot's tip (n_t, 2) for hub angles ``theta`` (rad)."""
    body = robot.with_angles((0.0, *robot.joint_angles_deg[1:])).joints[-1]
    return rotate(theta, np.broadcast_to(body, (len(theta), 2)))


def integrate(exu, mbs, model, steps: int, dt: float, rho: float, gravity: float) -> float:
    """Assemble ``mbs`` and integrate ``steps`` steps of ``dt`` (generalized-alpha with
    spectral radius ``rho``), from the static equilibrium under the weight if ``gravity``;
    returns the wall time (s). A failed integration is a one-line ReferenceSolverError."""
    mbs.Assemble()
    settings = _settings(exu)
    settings.timeIntegration.numberOfSteps = steps
    settings.timeIntegration.endTime = steps * dt
    settings.timeIntegration.generalizedAlpha.spectralRadius = rho
    settings.solution.sensors.writePeriod = dt
    start = time.perf_counter()
    if gravity:
        _solve_static(model, settings)
    model.static = False
    try:
        mbs.SolveDynamic(settings)
    except Exception as exc:  # exudyn.SolverError
        raise ReferenceSolverError(
            f"Exudyn's time integration failed: {one_line(str(exc), 100)}; use a smaller dt"
        ) from exc
    return time.perf_counter() - start


__all__ = [
    "integrate",
    "ELEMENTS_PER_ARM",
    "EXUDYN_VERSION",
    "ExudynResponse",
    "ExudynRobot",
    "FRAMES",
    "NEWTON_TOLERANCE",
    "available",
    "build_robot",
    "exudyn_first_frequency",
    "exudyn_frequencies",
    "exudyn_response",
    "exudyn_static_tip",
    "import_exudyn",
]
