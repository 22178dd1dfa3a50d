"""Bad input, table-driven, through the CLI and the API: each case ends in one clean line.

* CLI (``flexarm.cli.main`` in process): exit status 2, nothing on stdout, exactly one line on
  stderr, ``flexarm: error: ...``, naming the option or field.
* API: a ValueError or TypeError whose message is one line of at most :data:`MAX_CHARS`
  characters and names the parameter.

The reproducers of issue 10 about input are here: huge integers, strings, bools, NaN and
infinities where numbers are meant, 1e17 deg joint angles, 4-million-entry angle lists (the
message stays short), ``--config ""``, a FIFO, a directory or a device as ``--config``, JSON
nested 100 000 deep, ``--design-omega`` without a shaper, ``simulate --time 1e-321`` /
``--time 5e-324`` / ``--dt 5e-324`` and ``--dt`` coarser than T1/8 (``--time 1 --dt 0.5``
gave a 0.27 mm residual for 2.90 mm). Memory and solver-accuracy cases are in other files.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest
from shared import run_cli

import flexarm as fa
from flexarm.config import MAX_CONFIG_BYTES, manipulator_from_dict, parse_config
from flexarm.references import exudyn, opensees
from flexarm.study import explorer

#: Longest API message accepted (characters).
MAX_CHARS = 300
BIG = 10**400  # no float holds it
ARM = {"length": 1.0, "E": 71e9, "rho": 2710, "area": 0.0012, "inertia": 9e-8}
ROBOT = {"arms": [ARM, ARM], "joint_angles_deg": [45, -15]}
SIM = ["simulate", "--time", "1", "--nodes", "5"]


def robot_with(**fields):
    return json.dumps({**ROBOT, **fields})


def robot_with_zeros(n):
    """``robot_with(joint_angles_deg=[0] * n)``, the same text, without json.dumps walking the
    list (0.6 s at collection for the 4-million and 300 000 entry files)."""
    return robot_with(joint_angles_deg="ZEROS").replace('"ZEROS"', "[" + "0, " * (n - 1) + "0]")


def arm_with(**fields):
    return json.dumps({**ROBOT, "arms": [{**ARM, **fields}, ARM]})


# ------------------------------------------------------------------------------------ CLI
CLI = [
    # the command line itself
    ([], "required: command"),
    (["wobble"], "invalid choice"),
    (["modal", "--colour", "red"], "--colour"),
    # mesh and modes of modal
    (["modal", "--nodes", "x"], "--nodes"),
    (["modal", "--nodes", "1e3"], "--nodes"),
    (["modal", "--nodes", "0"], "nodes must be an integer >= 1"),
    (["modal", "--nodes", "-9"], "nodes must be an integer >= 1"),
    (["modal", "--nodes", "20"], "nodes must be of the form"),
    (["modal", "--nodes", "9" * 5000], "--nodes"),  # > 4300 digits: not even an int
    pytest.param(
        ["modal", "--nodes", "1" + "0" * 399 + "1"],
        "nodes",
    ),
    (["modal", "--elements-per-arm", "0"], "elements_per_arm"),
    (["modal", "--elements-per-arm", "1.5"], "--elements-per-arm"),
    (["modal", "--nodes", "9", "--elements-per-arm", "4"], "not allowed with"),
    (["modal", "--modes", "0"], "n_modes"),
    (["modal", "--modes", "-1"], "n_modes"),
    (["modal", "--modes", "three"], "--modes"),
    (["modal", "--modes", "100", "--nodes", "9"], "n_modes must be at most"),
    (["modal", "--method", "magic"], "method must be one of"),
    (["modal", "--method", ""], "method must be one of"),
    (["modal", "--element", "shell"], "element must be one of"),
    # the robot on the command line: NaN, infinities, 1e17 deg, huge, strings
    (["modal", "--theta1", "nan"], "--theta1: Manipulator.joint_angles_deg[0]"),
    (["modal", "--theta1", "inf"], "--theta1"),
    (["modal", "--theta1=-inf"], "--theta1"),
    (["modal", "--theta2", "1e17"], "--theta2: Manipulator.joint_angles_deg[1]"),
    (["modal", "--theta2", "3601"], "--theta2"),
    (["modal", "--theta2", "1e400"], "--theta2"),
    (["modal", "--theta1", "45deg"], "--theta1"),
    (["modal", "--tip-mass", "-1"], "--tip-mass: Manipulator.tip_mass"),
    (["modal", "--tip-mass", "nan"], "--tip-mass"),
    (["modal", "--tip-mass", "inf"], "--tip-mass"),
    (["modal", "--tip-mass", "1" + "0" * 400], "--tip-mass"),  # float() of it is inf
    (["modal", "--tip-mass", "heavy"], "--tip-mass"),
    (["modal", "--base", "hinge"], "--base: Manipulator.base must be one of"),
    (["modal", "--joint-mass", "-1", "0"], "--joint-mass: Manipulator.joint_masses must be"),
    (["modal", "--joint-mass", "1", "nan"], "--joint-mass: Manipulator.joint_masses"),
    (["modal", "--joint-mass", "1", "0", "--joint-mass", "1", "0"], "--joint-mass: Manipul"),
    (["modal", "--joint-mass", "1"], "--joint-mass"),
    (["modal", "--tip-load", "0", "nan", "0"], "--tip-load: Manipulator.tip_load[1] (fy)"),
    (["modal", "--tip-load", "0", "0", "-10000000000000"], "--tip-load: Manipulator.tip_load[2]"),
    (["modal", "--tip-load", "1", "2"], "--tip-load"),
    (["simulate", "--time", "1", "--tip-load", "1", "0", "0"], "--tip-load"),
    (["modal", "--base", ""], "--base"),
    (["modal", "--base", "CLAMPED"], "--base"),
    # simulate: the move, its duration and time step
    ([*SIM[:1], "--nodes", "5"], "--time"),
    (["simulate", "--time", "abc"], "--time"),
    ([*SIM[:1], "--time", "0"], "--time must be a positive"),
    ([*SIM[:1], "--time", "-1"], "--time must be a positive"),
    ([*SIM[:1], "--time", "nan"], "--time"),
    ([*SIM[:1], "--time", "inf"], "--time"),
    ([*SIM[:1], "--time", "1e-321"], "--time must be long enough"),
    ([*SIM[:1], "--time", "5e-324"], "--time must be long enough"),
    ([*SIM[:1], "--time", "1e-100", "--nodes", "5"], "--time"),
    ([*SIM[:1], "--time", "1e-7", "--nodes", "5"], "--time"),
    ([*SIM[:1], "--time", "1e5", "--nodes", "5"], "shorter --time"),
    ([*SIM[:1], "--time", "5000", "--nodes", "5"], "--dt >= "),
    ([*SIM, "--dt", "0"], "--dt must be a positive"),
    ([*SIM, "--dt", "-0.01"], "--dt must be a positive"),
    ([*SIM, "--dt", "nan"], "--dt"),
    ([*SIM, "--dt", "inf"], "--dt"),
    ([*SIM, "--dt", "5e-324"], "--dt >= "),
    ([*SIM, "--dt", "1e-300"], "--dt >= "),
    (["simulate", "--time", "1", "--dt", "0.5"], "--dt must be at most T1/8"),
    ([*SIM, "--dt", "1"], "--dt must be at most T1/8"),
    ([*SIM, "--angle", "1e300", "--json"], "--angle must be a finite angle"),
    ([*SIM, "--angle", "1e100"], "--angle"),
    ([*SIM, "--angle", "nan"], "--angle"),
    ([*SIM, "--angle=-inf"], "--angle must be a finite angle"),
    ([*SIM, "--angle", "-3601"], "--angle"),
    ([*SIM, "--move", "turn", "--angle", "90"], "--angle applies to move"),
    ([*SIM, "--start", "1e100"], "--start must be a finite angle"),
    ([*SIM, "--start", "nan"], "--start"),
    ([*SIM, "--move", "spin"], "--move"),
    ([*SIM, "--shaper", "zvdd"], "--shaper"),
    ([*SIM, "--design-omega", "30"], "--design-omega"),
    ([*SIM, "--design-omega", "30", "--shaper", "none"], "shaper 'zv' or 'zvd'"),
    ([*SIM, "--shaper", "zv", "--design-omega", "-3"], "--design-omega must be a positive"),
    ([*SIM, "--shaper", "zv", "--design-omega", "0"], "--design-omega"),
    ([*SIM, "--shaper", "zv", "--design-omega", "nan"], "--design-omega"),
    ([*SIM, "--shaper", "zvd", "--design-omega", "inf"], "--design-omega"),
    ([*SIM, "--damping", "1"], "--damping (zeta) must be a non-negative finite number, below 1"),
    ([*SIM, "--damping", "-0.1"], "--damping"),
    ([*SIM, "--damping", "nan"], "--damping"),
    ([*SIM, "--damping", "inf"], "--damping"),
    ([*SIM, "--modes", "0"], "--modes"),
    ([*SIM, "--modes", "13"], "--modes must be at most"),
    ([*SIM, "--method", "lu"], "--method"),
    ([*SIM, "--theta1", "10"], "--theta1"),
    ([*SIM, "--base", "pinned"], "--base"),
    ([*SIM, "--theta2", "nan"], "--theta2"),
    ([*SIM, "--theta2", "1e17"], "--theta2"),
    ([*SIM, "--tip-mass", "-1"], "--tip-mass"),
    (["simulate", "--time", "1", "--nodes", "10"], "nodes must be of the form"),
    # --config paths refused before reading
    (["modal", "--config", ""], "config path is empty"),
    (["simulate", "--time", "1", "--config", ""], "config path is empty"),
    (["modal", "--config", "missing.json"], "missing.json: no such file"),
    (["modal", "--config", "/"], "not a regular file (a directory)"),
    (["modal", "--config", "/dev/zero"], "not a regular file (a character device)"),
    (["modal", "--config", "/dev/null"], "not a regular file (a character device)"),
    (["modal", "--config", "x" * 5000], "cannot read"),
    (["modal", "--config", "robot\x00.json"], "cannot read"),
    # issue 27: a near-zero spring is named, an estimate above 1 is an error
    (["modal", "--base", "spring", "--base-stiffness", "1e-20"], "the spring on theta of node 0"),
    # (its round-off decides, machine by machine, between an error above 1 and a negative
    # omega^2: both name the spring)
    (
        ["modal", "--base", "spring", "--base-stiffness", "1e-20", "--method", "sparse"],
        "cause: the spring on theta of node 0 (1e-20 N m/rad)",
    ),
    # issue 27: bench's --output checked before the 20-45 s run
    (["bench", "--output", "/nonexistent/x.json"], "--output /nonexistent/x.json: no such dir"),
    (["bench", "--output", ""], "--output: the path is empty"),
    (["bench", "--quick", "--output", "/"], "--output /: is a directory"),
    (["bench", "--output", "/proc/x.json"], "--output /proc/x.json: cannot write there"),
    # issue 27 item 1: buckling is named as buckling, by every method and by simulate
    *[
        (
            ["modal", "--gravity", "2000", "--theta1", "90", "--theta2", "0", "--method", m],
            "buckles under its own weight: λ_cr = 0.962 < 1",
        )
        for m in ("cholesky", "eigh", "sparse")
    ],
    ([*SIM, "--start", "90", "--tip-mass", "500"], "buckles under its own weight at theta1 = 90"),
    (
        [*SIM, "--start", "90", "--tip-mass", "500", "--shaper", "zv"],
        "buckles under its own weight at theta1 = 90",
    ),
]
#: The adversarial probes of issue 19: each ran 60-90 s, hung, or ended in "internal error:
#: OverflowError"; each is refused by a range or budget of flexarm.spec, naming what is allowed.
PROBES = [
    (["simulate", "--time", "1e-3"], "budget of 60 s"),
    (["simulate", "--time", "1", "--dt", "1e-5"], "give --dt >= "),
    (["simulate", "--time", "1", "--elements-per-arm", "400"], "a coarser mesh"),
    (
        ["simulate", "--time", "1", "--method", "exudyn", "--shaper", "zv", "--design-omega"]
        + ["1e-2"],
        "--design-omega must be within [1.299, 1169] rad/s",
    ),
    (["modal", "--base-rate", "1e200"], "base_rate must be a finite number (rad/s) within +-1e"),
    (
        ["simulate", "--time", "1e308"],
        "--time must be a positive finite number (s), at most 1e+06",
    ),
    (["simulate", "--time", "1", "--design-omega", "1e5", "--shaper", "zv"], "--design-omega"),
]
CLI += PROBES

#: Robot files (their text or bytes) and the words of the refusal, for modal and simulate.
CONFIG_FILES = [
    ("", "not valid JSON"),
    ("{not json", "not valid JSON"),
    (b"\xff\xfe{}", "not UTF-8"),
    (b'{"arms": "\xe9"}', "not UTF-8"),
    ("[" * 100_000 + "]" * 100_000, "nested too deep"),
    ("[" * 40 + "]" * 40, "nested too deep (at most 32 levels)"),
    (" " * (MAX_CONFIG_BYTES + 1), f"larger than {MAX_CONFIG_BYTES}"),
    (robot_with_zeros(4_000_000), f"larger than {MAX_CONFIG_BYTES}"),
    (robot_with_zeros(300_000), "one angle per arm (2), got a list of 300000"),
    (arm_with(E=float("nan")), "NaN is not a JSON number"),
    (arm_with(E=float("inf")), "Infinity is not a JSON number"),
    (arm_with(E=BIG), "arms[0]': Arm.E must be a positive finite number"),
    (arm_with(E=-(10**400)), "Arm.E"),
    ('{"arms": [{"E": ' + "7" * 5000 + "}]}", "not valid JSON"),
    (arm_with(E="71e9"), "Arm.E must be a positive finite number (Pa), got '71e9'"),
    (arm_with(E=True), "Arm.E must be a positive finite number (Pa), got True"),
    (arm_with(E=None), "Arm.E"),
    (arm_with(E=[71e9]), "Arm.E"),
    (arm_with(length=0), "Arm.length"),
    (arm_with(rho=2710).replace("2710", "1e400", 1), "Arm.rho"),  # the float is inf
    (arm_with(poisson=0.5), "Arm.poisson"),
    (robot_with(joint_angles_deg=[1e17, 0]), "Manipulator.joint_angles_deg[0]"),
    (robot_with(joint_angles_deg=[45, "-15"]), "Manipulator.joint_angles_deg[1]"),
    (robot_with(joint_angles_deg=[True, 0]), "Manipulator.joint_angles_deg[0]"),
    (robot_with(joint_angles_deg=[[45], 0]), "Manipulator.joint_angles_deg[0]"),
    (robot_with(joint_angles_deg=45), "'joint_angles_deg' must be a list of numbers"),
    (robot_with(tip_mass=-1), "Manipulator.tip_mass"),
    (robot_with(tip_mass=BIG), "Manipulator.tip_mass"),
    (robot_with(hub_inertia="heavy"), "Manipulator.hub_inertia"),
    (robot_with(joint_masses=[[1, 0], [1, 0]]), "Manipulator.joint_masses must be 1 pair"),
    (robot_with(joint_masses=[[-1, 0]]), "Manipulator.joint_masses"),
    (robot_with(joint_masses=[[1, "0"]]), "Manipulator.joint_masses"),
    (robot_with(joint_masses=[1, 0]), "Manipulator.joint_masses"),
    (robot_with(joint_masses=[[1, 0]]).replace("[[1,", "[[1e400,"), "Manipulator.joint_masses"),
    (robot_with(base="glued"), "Manipulator.base"),
    (robot_with(base=None), "Manipulator.base"),
    (robot_with(elements_per_arm=0), "elements_per_arm must be an integer >= 1"),
    (robot_with(elements_per_arm=True), "elements_per_arm must be an integer >= 1"),
    (robot_with(elements_per_arm=2.5), "elements_per_arm must be an integer >= 1"),
    (robot_with(elements_per_arm="10"), "elements_per_arm must be an integer >= 1"),
    (robot_with(arms=[]), "field 'arms' must be a non-empty list"),
    (robot_with(arms={"a": ARM}), "field 'arms' must be a non-empty list"),
    (robot_with(arms=[1, 2]), "field 'arms[0]' must be an object"),
    (robot_with(arms=[{"length": 1.0}] * 2), "field 'arms[0]' is missing 'E'"),
    (robot_with(**{f"extra{k}": k for k in range(100)}), "and 95 more in top level"),
    ('{"arms": [], "arms": []}', "field 'arms' given twice"),
    ("[1, 2]", "top level must be a JSON object"),
    ("null", "top level must be a JSON object"),
    (json.dumps({"arms": ROBOT["arms"]}), "missing field 'joint_angles_deg'"),
]


def run(capsys, argv):
    return run_cli(capsys, *argv)


def assert_one_clean_line(code, out, err, needle):
    assert code == 2, err
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert err.startswith("flexarm: error: ")
    assert len(err) <= 400, len(err)
    assert needle in err, err


def _values(case):
    return case.values if hasattr(case, "values") else case


@pytest.mark.parametrize(("argv", "needle"), CLI, ids=[" ".join(_values(c)[0])[:60] for c in CLI])
def test_cli_refuses_in_one_line(capsys, argv, needle):
    assert_one_clean_line(*run(capsys, argv), needle)


@pytest.mark.parametrize("command", [["modal"], ["simulate", "--time", "1"]])
@pytest.mark.parametrize(
    ("content", "needle"), CONFIG_FILES, ids=[f"config{k}" for k in range(len(CONFIG_FILES))]
)
def test_cli_refuses_a_bad_robot_file_in_one_line(capsys, tmp_path, command, content, needle):
    path = tmp_path / "robot.json"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    code, out, err = run(capsys, [*command, "--config", str(path)])
    assert_one_clean_line(code, out, err, needle)
    assert str(path) in err


@pytest.mark.parametrize("command", [["modal"], ["simulate", "--time", "1"]])
def test_a_fifo_as_config_is_refused_without_blocking(capsys, tmp_path, command):
    """A FIFO with no writer would block ``open()`` forever: it is refused before opening."""
    fifo = tmp_path / "robot.json"
    os.mkfifo(fifo)
    code, out, err = run(capsys, [*command, "--config", str(fifo)])
    assert_one_clean_line(code, out, err, "not a regular file (a FIFO (named pipe))")


# ------------------------------------------------------------------------------------ API
R = fa.paper_manipulator()
A = R.arms[0]
STRAIGHT = fa.paper_manipulator(joint_angles_deg=(0, 0))


def frame(n_nodes=2):
    f = fa.Frame()
    for k in range(n_nodes):
        f.add_node(float(k), 0.0)
    return f


JOINTED = fa.paper_manipulator(joint_masses=[(0.5, 0.0)])


def loaded_frame(fx=1.0):
    """A clamped-free member of Table I loaded at its free end along its axis."""
    f = frame()
    f.add_member(0, 1, E=A.E, rho=A.rho, area=A.area, inertia=A.inertia, elements=4)
    f.support(0)
    f.add_load(1, fx=fx)
    return f


def simulate(**kwargs):
    return fa.simulate(STRAIGHT, **{"nodes": 5, **kwargs})


API = [
    # Arm: NaN, infinities, huge integers, strings, bools, None, complex, arrays
    ("Arm.length", lambda: fa.Arm(0.0, 71e9, 2710, 0.0012, 9e-8)),
    ("Arm.length", lambda: fa.Arm(-1.0, 71e9, 2710, 0.0012, 9e-8)),
    ("Arm.length", lambda: fa.Arm(None, 71e9, 2710, 0.0012, 9e-8)),
    ("Arm.length", lambda: fa.Arm(1j, 71e9, 2710, 0.0012, 9e-8)),
    ("Arm.length", lambda: fa.Arm(np.array([1.0, 2.0]), 71e9, 2710, 0.0012, 9e-8)),
    ("Arm.E", lambda: fa.Arm(1.0, BIG, 2710, 0.0012, 9e-8)),
    ("Arm.E", lambda: fa.Arm(1.0, "71e9", 2710, 0.0012, 9e-8)),
    ("Arm.E", lambda: fa.Arm(1.0, True, 2710, 0.0012, 9e-8)),
    ("Arm.E", lambda: fa.Arm(1.0, float("nan"), 2710, 0.0012, 9e-8)),
    ("Arm.rho", lambda: fa.Arm(1.0, 71e9, float("inf"), 0.0012, 9e-8)),
    ("Arm.area", lambda: fa.Arm(1.0, 71e9, 2710, np.float32("nan"), 9e-8)),
    ("Arm.inertia", lambda: fa.Arm(1.0, 71e9, 2710, 0.0012, -(10**400))),
    ("Arm.poisson", lambda: fa.Arm(1.0, 71e9, 2710, 0.0012, 9e-8, poisson=0.5)),
    ("Arm.poisson", lambda: fa.Arm(1.0, 71e9, 2710, 0.0012, 9e-8, poisson=BIG)),
    ("Arm.shear_coefficient", lambda: fa.Arm(1, 71e9, 2710, 0.0012, 9e-8, shear_coefficient=0)),
    # Manipulator and paper_manipulator
    ("Manipulator.arms", lambda: fa.Manipulator((), ())),
    ("Manipulator.joint_angles_deg", lambda: fa.Manipulator((A, A), (45.0,))),
    pytest.param(
        "Manipulator.joint_angles_deg",
        lambda: fa.Manipulator((A, A), [0.0] * 4_000_000),
    ),
    ("Manipulator.joint_angles_deg", lambda: fa.Manipulator((A, A), np.zeros(4_000_000))),
    ("Manipulator.joint_angles_deg[0]", lambda: fa.Manipulator((A, A), (1e17, 0.0))),
    ("Manipulator.joint_angles_deg[1]", lambda: fa.Manipulator((A, A), (0.0, float("nan")))),
    ("Manipulator.joint_angles_deg[1]", lambda: fa.Manipulator((A, A), (0.0, "-15"))),
    ("Manipulator.joint_angles_deg[0]", lambda: fa.Manipulator((A, A), (True, 0.0))),
    ("Manipulator.joint_angles_deg[0]", lambda: fa.Manipulator((A, A), (BIG, 0.0))),
    ("Manipulator.base", lambda: fa.Manipulator((A, A), (0, 0), base="hinge")),
    ("Manipulator.base", lambda: fa.Manipulator((A, A), (0, 0), base=1)),
    ("Manipulator.tip_mass", lambda: fa.Manipulator((A, A), (0, 0), tip_mass=-1.0)),
    ("Manipulator.tip_mass", lambda: fa.Manipulator((A, A), (0, 0), tip_mass="1")),
    ("Manipulator.tip_inertia", lambda: fa.Manipulator((A, A), (0, 0), tip_inertia=BIG)),
    ("Manipulator.hub_inertia", lambda: fa.Manipulator((A, A), (0, 0), hub_inertia=np.inf)),
    ("Manipulator.joint_angles_deg[0]", lambda: fa.paper_manipulator(joint_angles_deg=(1e17, 0))),
    ("Manipulator.base", lambda: fa.paper_manipulator(base="glued")),
    ("Manipulator.tip_mass", lambda: fa.paper_manipulator(tip_mass=float("nan"))),
    ("colour", lambda: fa.paper_manipulator(colour="red")),
    # modal
    ("model", lambda: fa.modal("robot")),
    ("n_modes", lambda: fa.modal(R, nodes=9, n_modes=0)),
    ("n_modes", lambda: fa.modal(R, nodes=9, n_modes=True)),
    ("n_modes", lambda: fa.modal(R, nodes=9, n_modes="3")),
    ("n_modes", lambda: fa.modal(R, nodes=9, n_modes=2.0)),
    ("n_modes", lambda: fa.modal(R, nodes=9, n_modes=100)),
    pytest.param(
        "nodes",
        lambda: fa.modal(R, nodes=BIG + 1),
    ),
    pytest.param(
        "n_modes",
        lambda: fa.modal(R, nodes=9, n_modes=BIG),
    ),
    ("method", lambda: fa.modal(R, nodes=9, method="magic")),
    ("element", lambda: fa.modal(R, nodes=9, element="shell")),
    ("nodes", lambda: fa.modal(R, nodes=20)),
    ("nodes", lambda: fa.modal(R, nodes="9")),
    ("elements_per_arm", lambda: fa.modal(R, elements_per_arm=0)),
    ("elements_per_arm", lambda: fa.modal(R, elements_per_arm=1.5)),
    ("elements_per_arm", lambda: fa.modal(R, elements_per_arm=True)),
    ("shift", lambda: fa.modal(R, nodes=9, shift=-1.0)),
    ("shift", lambda: fa.modal(R, nodes=9, shift=float("nan"))),
    # sweep: strings, bools, NaN, 1e17 deg, shapes, huge lists
    ("manipulator", lambda: fa.sweep("robot", [[45, -15]])),
    ("joint_angles_deg", lambda: fa.sweep(R, "x")),
    ("joint_angles_deg", lambda: fa.sweep(R, True)),
    pytest.param(
        "joint_angles_deg",
        lambda: fa.sweep(R, [["45", "-15"]]),
    ),
    pytest.param(
        "joint_angles_deg",
        lambda: fa.sweep(R, [[True, False]]),
    ),
    ("joint_angles_deg", lambda: fa.sweep(R, [[np.nan, 0.0]])),
    ("joint_angles_deg", lambda: fa.sweep(R, [[45.0, np.inf]])),
    pytest.param(
        "joint_angles_deg",
        lambda: fa.sweep(R, [[45.0, 1e17]]),
    ),
    ("joint_angles_deg", lambda: fa.sweep(R, [[1, 2, 3]])),
    ("joint_angles_deg", lambda: fa.sweep(R, np.zeros((4_000_000, 3)))),
    ("n_modes", lambda: fa.sweep(R, [[45, -15]], n_modes="3")),
    ("n_modes", lambda: fa.sweep(R, [[45, -15]], n_modes=True)),
    ("nodes", lambda: fa.sweep(R, [[45, -15]], nodes=20)),
    ("element", lambda: fa.sweep(R, [[45, -15]], element="shell")),
    ("gravity", lambda: fa.sweep(R, [[45, -15]], gravity=float("nan"))),
    ("base_rate", lambda: fa.sweep(R, [[45, -15]], base_rate="fast")),
    ("plane", lambda: fa.sweep(R, [[45, -15]], plane="up")),
    ("plane='out' has no prestress", lambda: fa.sweep(R, [[45, -15]], gravity=9.81, plane="out")),
    ("element 'timoshenko'", lambda: fa.sweep(R, [[0, 0]], element="timoshenko", plane="both")),
    # Frame
    ("Frame.add_node x", lambda: frame(0).add_node(np.nan, 0.0)),
    ("Frame.add_node x", lambda: frame(0).add_node(BIG, 0.0)),
    ("y", lambda: frame(0).add_node(0.0, "1")),
    ("Frame.add_member i", lambda: frame().add_member(5, 1, E=1, rho=1, area=1, inertia=1)),
    ("Frame.add_member", lambda: frame().add_member(0, 0, E=1, rho=1, area=1, inertia=1)),
    ("Arm.E", lambda: frame().add_member(0, 1, E=-1, rho=1, area=1, inertia=1)),
    ("Arm.rho", lambda: frame().add_member(0, 1, E=1, rho="1", area=1, inertia=1)),
    ("elements", lambda: frame().add_member(0, 1, E=1, rho=1, area=1, inertia=1, elements=0)),
    ("elements", lambda: frame().add_member(0, 1, E=1, rho=1, area=1, inertia=1, elements=True)),
    ("Frame.support node", lambda: frame().support(True)),
    ("Frame.support node", lambda: frame().support(7)),
    ("Frame.add_mass mass", lambda: frame().add_mass(0, -1.0)),
    ("Frame.add_mass mass", lambda: frame().add_mass(0, BIG)),
    ("Frame.add_mass inertia", lambda: frame().add_mass(0, 1.0, np.nan)),
    ("Frame.add_load node", lambda: frame().add_load(2, fx=1.0)),
    ("Frame.add_load fx", lambda: frame().add_load(0, fx=np.inf)),
    ("Frame.add_load fy", lambda: frame().add_load(0, fy="1")),
    ("Frame.add_load moment", lambda: frame().add_load(0, moment=BIG)),
    ("Manipulator.joint_masses", lambda: fa.Manipulator((A, A), (0, 0), joint_masses=None)),
    ("Manipulator.joint_masses", lambda: fa.Manipulator((A,), (0,), joint_masses=[(1, 0)])),
    ("Manipulator.joint_masses", lambda: fa.Manipulator((A, A), (0, 0), joint_masses=[(1,)])),
    ("Manipulator.joint_masses", lambda: fa.paper_manipulator(joint_masses=[(-1.0, 0.0)])),
    ("Manipulator.joint_masses", lambda: fa.paper_manipulator(joint_masses=[(1.0, -1e-9)])),
    ("Manipulator.joint_masses", lambda: fa.paper_manipulator(joint_masses=[(np.nan, 0.0)])),
    ("Manipulator.joint_masses", lambda: fa.paper_manipulator(joint_masses=[(1.0, np.inf)])),
    ("Manipulator.joint_masses", lambda: fa.paper_manipulator(joint_masses=[(True, 0.0)])),
    ("Manipulator.joint_masses", lambda: fa.paper_manipulator(joint_masses=5)),
    ("Manipulator.joint_masses", lambda: fa.paper_manipulator(joint_masses=[(1.0, 0.0)] * 2)),
    ("models no joint masses", lambda: exudyn.exudyn_frequencies(JOINTED)),
    (
        "loads: method 'opensees' has no prestress",
        lambda: fa.modal(loaded_frame(), method="opensees"),
    ),
    (
        "element: method 'exact' solves a prestress (loads) with 'euler-bernoulli' members only",
        lambda: fa.modal(loaded_frame(), method="exact", element="timoshenko"),
    ),
    ("loads: the model buckles under its nodal loads", lambda: fa.modal(loaded_frame(-1e6))),
    # simulate and RotatingArm
    ("manipulator", lambda: fa.simulate("robot")),
    ("move_time", lambda: simulate(move_time=0.0)),
    ("move_time", lambda: simulate(move_time=float("nan"))),
    ("move_time", lambda: simulate(move_time="1")),
    ("move_time", lambda: simulate(move_time=1e-321)),
    ("move_time", lambda: simulate(move_time=5e-324)),
    ("move_time", lambda: simulate(move_time=1e-100)),
    ("dt", lambda: simulate(dt=5e-324)),
    ("dt", lambda: simulate(dt=0.5)),
    ("dt", lambda: simulate(dt=-1.0)),
    ("angle_deg", lambda: simulate(angle_deg=1e300)),
    ("angle_deg", lambda: simulate(angle_deg=1e100)),
    ("angle_deg", lambda: simulate(angle_deg="90")),
    ("angle_deg", lambda: simulate(move="turn", angle_deg=90)),
    ("start_deg", lambda: simulate(start_deg=np.nan)),
    ("start_deg", lambda: simulate(start_deg=BIG)),
    ("design_omega", lambda: simulate(design_omega=30.0)),
    ("design_omega", lambda: simulate(shaper="zv", design_omega=-1.0)),
    ("shaper", lambda: simulate(shaper="zz")),
    ("move", lambda: simulate(move="spin")),
    ("damping", lambda: simulate(damping=1.0)),
    ("damping", lambda: simulate(damping=True)),
    ("n_modes", lambda: simulate(n_modes=0)),
    ("n_modes", lambda: simulate(n_modes=13)),
    ("method", lambda: simulate(method="lu")),
    ("settle", lambda: simulate(settle=-1.0)),
    ("gravity", lambda: simulate(gravity=np.nan)),
    ("command", lambda: fa.RotatingArm(STRAIGHT, nodes=5).simulate("turn")),
    ("method", lambda: fa.RotatingArm(STRAIGHT, nodes=5, method="exact")),
    # config dicts and text
    ("top level", lambda: manipulator_from_dict([ROBOT])),
    (
        "joint_angles_deg",
        lambda: manipulator_from_dict({**ROBOT, "joint_angles_deg": [0] * 10**6}),
    ),
    ("arms[0]", lambda: manipulator_from_dict({**ROBOT, "arms": [{**ARM, "E": BIG}, ARM]})),
    ("arms[1]", lambda: manipulator_from_dict({**ROBOT, "arms": [ARM, {**ARM, "rho": "x"}]})),
    ("elements_per_arm", lambda: manipulator_from_dict({**ROBOT, "elements_per_arm": False})),
    ("nested too deep", lambda: parse_config("[" * 100_000 + "]" * 100_000)),
    ("NaN", lambda: parse_config('{"E": NaN}')),
    # issue 27 item 1: a weight that buckles the robot during the move (0 to 90 deg)
    (
        "buckles under its own weight",
        lambda: fa.simulate(fa.paper_manipulator(), gravity=1e4, nodes=9),
    ),
    (
        "buckles under its own weight",
        lambda: fa.simulate(fa.paper_manipulator(), gravity=1e6, nodes=9),
    ),
    (
        "buckles under its own weight at theta1 = 90",
        lambda: fa.RotatingArm(fa.paper_manipulator(tip_mass=500.0), nodes=9).prestressed_omega1(
            90
        ),
    ),
]


def _api_id(k, case):
    return f"{_values(case)[0]}-{k}"


@pytest.mark.parametrize(("needle", "call"), API, ids=[_api_id(k, c) for k, c in enumerate(API)])
def test_api_refuses_in_one_short_line(needle, call):
    with pytest.raises((ValueError, TypeError, MemoryError)) as info:
        call()
    message = str(info.value)
    assert "\n" not in message and len(message) <= MAX_CHARS, (len(message), message[:200])
    assert needle in message, message


RESULT = fa.modal(R, nodes=9)  # 6 modes


def _quiet_sweep_guard(monkeypatch):
    """fa.sweep on a machine with 1 GiB available (np.zeros is not touched: no memory used)."""
    from flexarm import _memory

    monkeypatch.setattr(_memory, "available_bytes", lambda: float(2**30))
    return lambda: fa.sweep(R, np.zeros((10**8, 2)))


API_27 = [
    ("mode must be an integer from 1 to 6 (1-based), got 0", lambda: explorer.shape(RESULT, 0)),
    ("mode must be an integer from 1 to 6", lambda: explorer.shape(RESULT, -1)),
    ("mode must be an integer from 1 to 6", lambda: explorer.shape(RESULT, True)),
    (
        "mode must be an integer from 1 to 6 (1-based), got 7",
        lambda: explorer.drawn_shape(RESULT, 7, 1.0),
    ),
    ("mode must be an integer >= 1", lambda: explorer.mode_view(nodes=9, mode=0)),
]


@pytest.mark.parametrize(
    ("needle", "call"), API_27, ids=[f"issue27-{k}" for k in range(len(API_27))]
)
def test_explorer_refuses_a_mode_outside_1_to_n_modes(needle, call):
    with pytest.raises(ValueError) as info:
        call()
    assert "\n" not in str(info.value) and needle in str(info.value), info.value


def test_a_sweep_too_big_for_memory_is_refused_before_copying_the_rows(monkeypatch):
    """Issue 27: 10^8 configurations ended in numpy's MemoryError after 119 s."""
    call = _quiet_sweep_guard(monkeypatch)
    start = time.perf_counter()
    with pytest.raises(MemoryError, match=r"fa.sweep: joint_angles_deg has 100000000 config"):
        call()
    assert time.perf_counter() - start < 5.0  # nothing touched: the guard comes first


def warned_run(capsys, argv):
    """Run the CLI; return its exit code, stdout and the warning lines on stderr."""
    code, out, err = run(capsys, argv)
    lines = err.splitlines()
    assert all(line.startswith("flexarm: warning: ") for line in lines), err
    return code, out, lines


def test_exact_method_on_three_nodes_answers(capsys):
    """Issue 27: the exact roots do not depend on the mesh: 3 nodes give the 9 nodes' answer."""
    for base in ("pinned", "free"):
        code, out, lines = warned_run(
            capsys, ["modal", "--base", base, "--method", "exact", "--nodes", "3", "--json"]
        )
        assert code == 0 and lines == []
        want = fa.modal(fa.paper_manipulator(base=base), nodes=9, method="exact").omega
        assert json.loads(out)["omega_rad_s"] == want.tolist()


@pytest.mark.filterwarnings("always::UserWarning")  # pyproject ignores SmallDeflectionWarning
@pytest.mark.parametrize(
    ("argv", "needles"),
    [
        (  # sags ~1000 m
            ["--gravity", "1e6", "--theta1", "0", "--theta2", "0"],
            [
                "static deflection under the prestress (gravity 1e+06 m/s^2, base rate 0 rad/s) "
                "reaches 1.02e+03 m"
            ],
        ),
        (  # root tension ~1.9 E S (and a huge deflection)
            ["--base-rate", "5000"],
            ["static deflection under", "N / (E S) = 1.89 in tension (element 0), more than 0.01"],
        ),
    ],
)
def test_modal_states_a_static_state_outside_the_linear_model(capsys, argv, needles):
    """Issue 27: every method agrees on these (right for the model), but the model is not
    valid there; one warning line each, the result still printed as strict JSON."""
    code, out, lines = warned_run(capsys, ["modal", *argv, "--json"])
    assert code == 0 and json.loads(out)["omega_rad_s"]
    assert len(lines) == len(needles)
    for needle, line in zip(needles, lines, strict=True):
        assert needle in line, lines
    assert warned_run(capsys, ["modal", "--gravity", "9.81", "--json"])[2] == []


@pytest.mark.parametrize("k", ["1e-6", "1e-3"])
def test_a_near_zero_spring_is_named_as_the_cause(capsys, k):
    """Issue 27: the warning said "use a coarser mesh"; the cause is the soft spring."""
    code, out, lines = warned_run(capsys, ["modal", "--base", "spring", "--base-stiffness", k])
    assert code == 0 and len(lines) == 1, lines
    assert f"cause: the spring on theta of node 0 ({float(k):g} N m/rad)" in lines[0]
    assert "coarser mesh" not in lines[0] and "... (" not in lines[0]  # not cut


def test_a_prestressed_warning_does_not_offer_the_sweep():
    """fa.sweep has no prestress: the advice of a prestressed solve must not point at it (its
    elements converge as h^4 like the unstressed ones: tests/test_prestress.py). 100 elements
    per arm already fail eigh's check (estimate 6e-6 prestressed; unstressed 1.1e-5, and that
    advice does offer fa.sweep), at 1/25 of the CPU time of 400."""
    with pytest.warns(fa.AccuracyWarning) as info:
        fa.modal(R, elements_per_arm=100, n_modes=3, method="eigh", gravity=9.81)
    message = str(info[0].message)
    assert "prestressed too" in message and "fa.sweep" not in message


@pytest.mark.skipif(not opensees.available(), reason="OpenSeesPy not installed")
def test_an_estimate_above_one_is_an_error(capsys, tmp_path):
    """Issue 27: OpenSees at E x 1e12 returned omega5 = 1.34e154 with an "estimated relative
    error 7.0e+142" warning: a result whose own estimate exceeds 1 is refused."""
    path = tmp_path / "robot.json"
    path.write_text(robot_with(arms=[{**ARM, "E": ARM["E"] * 1e12}] * 2))
    code, out, err = run(capsys, ["modal", "--method", "opensees", "--config", str(path)])
    assert_one_clean_line(code, out, err, "above 1: no digit of it is right; use method")


def test_the_table_holds_at_least_100_bad_inputs():
    n_cli = len(CLI) + 2 * len(CONFIG_FILES) + 2  # robot files and the FIFO in both commands
    assert n_cli >= 100 and len(API) >= 100


#: One fresh interpreter imports what ``python -m flexarm`` imports (flexarm.cli), then forks
#: one child per probe; a child's CPU time starts at 0 (fork resets it), so the parent's CPU up
#: to the fork (start-up and imports) plus the child's is what a fresh ``python -m flexarm``
#: spends on that probe, the probe's own lazy imports included (they happen in the child). The
#: imports are paid once instead of once per probe.
FORKED_PROBES = r"""
import json, os, resource, runpy, sys, tempfile
import flexarm.cli

def cpu(who):
    r = resource.getrusage(who)
    return r.ru_utime + r.ru_stime

imports = cpu(resource.RUSAGE_SELF)
records = []
for argv in json.loads(sys.argv[1]):
    out, err, used = (tempfile.TemporaryFile() for _ in range(3))
    pid = os.fork()
    if pid == 0:
        os.dup2(out.fileno(), 1)
        os.dup2(err.fileno(), 2)
        sys.argv = ["flexarm", *argv]
        try:
            runpy.run_module("flexarm", run_name="__main__", alter_sys=True)
            code = 0
        except SystemExit as stop:
            code = stop.code if isinstance(stop.code, int) else 1
        sys.stdout.flush()
        sys.stderr.flush()
        os.write(used.fileno(), repr(cpu(resource.RUSAGE_SELF)).encode())
        os._exit(code)
    _, status = os.waitpid(pid, 0)
    texts = []
    for f in (out, err, used):
        f.seek(0)
        texts.append(f.read().decode())
    records.append({"code": os.waitstatus_to_exitcode(status), "stdout": texts[0],
                    "stderr": texts[1], "cpu": imports + float(texts[2])})
print(json.dumps(records))
"""


@pytest.fixture(scope="module")
def forked_probes():
    """The records of :data:`FORKED_PROBES` for every probe of issue 19, by argv."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    argvs = [argv for argv, _ in PROBES]
    done = subprocess.run(
        [sys.executable, "-c", FORKED_PROBES, json.dumps(argvs)],
        cwd=root, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0 and done.stderr == "", done.stderr
    return dict(zip(map(tuple, argvs), json.loads(done.stdout), strict=True))


@pytest.mark.parametrize(
    "argv", [argv for argv, _ in PROBES], ids=lambda argv: " ".join(argv)[:60]
)
def test_each_probe_of_issue_19_ends_in_one_line_within_10_s(argv, forked_probes):
    """A fresh interpreter (imports included) answers each probe in one line, exit 2, within
    10 s of CPU time (the child's, which machine load does not inflate as it does the wall
    time); one interpreter's imports are shared by forked children (:data:`FORKED_PROBES`)."""
    done = forked_probes[tuple(argv)]
    assert done["code"] == 2, done["stderr"]
    assert done["stdout"] == ""
    assert done["stderr"].count("\n") == 1 and "error: " in done["stderr"], done["stderr"]
    assert done["cpu"] < 10.0, done["cpu"]


def test_reproduce_probe_of_issue_19_ends_in_one_line_within_10_s():
    """``tools/reproduce.py README.md`` in its own fresh interpreter: one line, exit 2, within
    10 s of the child's CPU time (the wall-clock timeout only catches a hang)."""
    import resource

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(
        [sys.executable, "tools/reproduce.py", "README.md"],
        cwd=root, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    assert done.returncode == 2, done.stderr
    assert done.stdout == ""
    assert done.stderr.count("\n") == 1 and "error: " in done.stderr, done.stderr
    assert cpu < 10.0, cpu
