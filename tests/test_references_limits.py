"""The reference solvers (exact, CalculiX, OpenSees) on inputs that used to break them: each
gives the right answer or one clear line, never a traceback, a hang, NaN or chatter.

Reproducers of issue 10 (numbers measured on main before the fixes):

* ``modal --method exact --tip-mass 1e50`` raised FloatingPointError ("count not monotone"),
  ``--tip-mass 1e308`` ran past 2 minutes (a pole loop that never found a finite K);
* ``tip_mass=1e16``: exact's omega3, omega4 were 483.65, 793.97 rad/s, 3-10 % off the
  pinned-tip limit 496.757, 766.715. The cause: the frame's scaling ``1 / sqrt(K_ii(0))``
  ignored the payload, so its ``-omega^2 m`` entry (2.5e21) dwarfed the others by 1e13 and
  the eigenvalues that count the roots lost every digit; now the scaling includes
  ``omega^2 m`` (:meth:`~flexarm.references.frame_stiffness.ExactFrame.scaling`);
* ``--method calculix --nodes 9 --modes 24`` and ``--nodes 3`` raised RuntimeError with ccx's
  raw output (ccx 2.20's eigensolver breaks down when asked for too many eigenvalues of a
  small model: only zeros, or spurious negative mirror images of the positive ones).
"""

import os
import subprocess
import sys
import time

import numpy as np
import pytest

import flexarm as fa
from flexarm.assembly import global_matrices
from flexarm.mesh import mesh_model
from flexarm.references import calculix as cx
from flexarm.references import frame_stiffness as fs
from flexarm.references import opensees
from flexarm.references import wittrick_williams as ww
from flexarm.references.console import captured_output
from flexarm.references.errors import ReferenceSolverError
from flexarm.references.exact import modal_exact
from flexarm.results import RawEigen, SolverCheckError, finalize

ARM_MASS = fa.paper_manipulator().total_mass  # 6.504 kg, both arms
#: Measured: the 40-element-per-arm FEM lies 1e-10 to 2.8e-6 above the exact frequencies
#: (modes 1-6) for every payload from 0 to 1e3 arm masses.
FEM_40_RTOL = 1e-5
needs_ccx = pytest.mark.skipif(
    not cx.available(), reason="CalculiX not on PATH: apt-get install calculix-ccx"
)
needs_opensees = pytest.mark.skipif(
    not opensees.available(), reason="no openseespy (pip install openseespy)"
)


def cli(capfd, *args):
    """Run ``python -m flexarm`` in process, every file descriptor captured (ccx's and
    OpenSees's chatter included): (exit code, stdout, stderr, seconds). A traceback would
    escape ``main`` and fail the test; ``python -m flexarm`` itself is tests/test_cli.py's."""
    from flexarm.cli import main

    capfd.readouterr()
    start = time.monotonic()
    code = main(list(args))
    out, err = capfd.readouterr()
    return code, out, err, time.monotonic() - start


def pinned_tip_limit(n_modes):
    """The paper's robot with its tip pinned (u = v = 0, rotation free): the limit of an
    infinitely heavy payload without rotary inertia."""
    frame = fa.paper_manipulator().to_frame(1)
    frame.support(2, True, True, False)
    return ww.exact_frequencies(frame, n_modes)


# --- exact: heavy payloads ------------------------------------------------------------------


@pytest.mark.parametrize("ratio", [0.0, 0.1, 1.0, 10.0, 100.0, 1000.0])
def test_exact_agrees_with_the_fine_fem_for_payloads_up_to_1e3_arm_masses(ratio):
    robot = fa.paper_manipulator(tip_mass=ratio * ARM_MASS)
    exact = ww.exact_frequencies(robot, 6)
    fem = fa.modal(robot, elements_per_arm=40, n_modes=6, method="cholesky").omega
    excess = fem / exact - 1
    assert np.all(excess > -1e-9)  # the FEM is an upper bound (Rayleigh-Ritz)
    assert np.all(excess < FEM_40_RTOL)
    assert not ww.exact_count_check(mesh_model(robot, nodes=3), exact).any()


@pytest.mark.parametrize("payload", [1e12, 1e16, 1e50, 1e300])
def test_a_huge_payload_gives_the_pinned_tip_limit_and_payload_modes(payload):
    """Modes 3-6 tend to the pinned-tip frame's (within ~arm mass / payload); modes 1-2 are
    the payload on the arms' static stiffness, omega ~ 1 / sqrt(payload)."""
    robot = fa.paper_manipulator(tip_mass=payload)
    w = ww.exact_frequencies(robot, 6)
    np.testing.assert_allclose(w[2:], pinned_tip_limit(4), rtol=1e-9)
    reference = ww.exact_frequencies(fa.paper_manipulator(tip_mass=1e10), 2)
    np.testing.assert_allclose(w[:2] * np.sqrt(payload / 1e10), reference, rtol=1e-6)
    assert not ww.exact_count_check(mesh_model(robot, nodes=3), w).any()


def test_heavy_payload_mode_shapes_keep_unit_modal_mass():
    """The payload node's motion is the null vector itself (not its transfer along the arm,
    whose round-off times 1e50 kg ruined q^T M q): 2.3e-6 from I on the 40-element FEM's M,
    as for a light payload."""
    for payload in (1e3, 1e16, 1e50):
        mesh = mesh_model(fa.paper_manipulator(tip_mass=payload), elements_per_arm=40)
        _, q = modal_exact(mesh, 6)
        _, M = global_matrices(mesh)
        assert np.isfinite(q).all()
        assert np.abs(q.T @ M @ q - np.eye(6)).max() < 1e-5


def test_a_payload_whose_inertia_overflows_is_refused_at_once():
    start = time.monotonic()
    with pytest.raises(ReferenceSolverError, match="1.54e\\+307 times the members' mass"):
        ww.exact_frequencies(fa.paper_manipulator(tip_mass=1e308), 6)
    assert time.monotonic() - start < 5.0


def test_cli_exact_reproducers_end_in_a_result_or_one_line(capfd):
    """--tip-mass 1e50: frequencies (exit 0; a warning of the FEM comparison is allowed);
    --tip-mass 1e308: one line, exit 2, within seconds (was: a hang past 2 minutes)."""
    code, out, err, _ = cli(capfd, "modal", "--method", "exact", "--tip-mass", "1e50", "--json")
    assert "Traceback" not in err
    assert code in (0, 2)
    if code == 0:
        assert "496.757" in out
    code, out, err, seconds = cli(capfd, "modal", "--method", "exact", "--tip-mass", "1e308")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "too ill-conditioned" in err
    assert seconds < 60


# --- exact: overflow and iteration caps -----------------------------------------------------

ARM = dict(length=1.0, E=71e9, rho=2710.0, area=0.0012, inertia=9e-8)


@pytest.mark.parametrize(
    "change",
    [dict(E=1e300), dict(rho=1e-300), dict(rho=1e300), dict(length=1e-100), dict(area=1e-300)],
)
@pytest.mark.parametrize("element", ["euler-bernoulli", "timoshenko"])
def test_frequencies_beyond_floating_point_are_refused(change, element):
    """Their omega^2 would overflow or underflow (it raised OverflowError for rho = 1e-300)."""
    arm = fa.Arm(**(ARM | change))
    mesh = mesh_model(fa.Manipulator((arm, arm), (45.0, -15.0)), elements_per_arm=2)
    with pytest.raises(ReferenceSolverError, match="outside the range"):
        modal_exact(mesh, 4, element)


@pytest.mark.parametrize(
    "change", [dict(area=1e100), dict(inertia=1e100), dict(length=1e6), dict(length=1e-6)]
)
@pytest.mark.parametrize("element", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("base", ["clamped", "free"])
def test_extreme_sections_give_finite_modes_or_one_line(change, element, base):
    """Sections whose axial stiffness is 1e16 times their bending one, or Timoshenko pieces
    that would need 1e5 pieces per arm (a 1.02 TiB MemoryError, or a hang): finite results or
    a ReferenceSolverError, quickly."""
    arm = fa.Arm(**(ARM | change))
    mesh = mesh_model(fa.Manipulator((arm, arm), (45.0, -15.0), base=base), elements_per_arm=2)
    start = time.monotonic()
    try:
        w2, q = modal_exact(mesh, 6, element)
    except ReferenceSolverError as exc:
        assert "\n" not in str(exc)
    else:
        assert np.isfinite(w2).all() and np.isfinite(q).all()
    assert time.monotonic() - start < 10.0


def test_a_root_search_that_does_not_converge_hits_its_cap(monkeypatch):
    monkeypatch.setattr(ww, "MAX_BISECTIONS", 3)
    with pytest.raises(ReferenceSolverError, match="did not converge in 3 bisection steps"):
        ww.exact_frequencies(fa.paper_manipulator(), 3)


def test_the_whole_search_is_bounded_in_work(monkeypatch):
    monkeypatch.setattr(ww, "MAX_WORK", 1e3)
    with pytest.raises(ReferenceSolverError, match="exceeded its work bound"):
        ww.exact_frequencies(fa.paper_manipulator(), 6)


def test_a_stiffness_that_never_becomes_finite_is_an_overflow_not_a_hang(monkeypatch):
    """The pole loop of the count steps at most POLE_STEPS floats above omega."""
    frame = fs.exact_frame(mesh_model(fa.paper_manipulator(), nodes=3))
    monkeypatch.setattr(
        fs.ExactFrame, "stiffness", lambda self, omega, s=None: np.full((2, 2), np.nan)
    )
    with pytest.raises(ReferenceSolverError, match="not finite near omega"):
        frame.count(100.0)


# --- exact: the Wittrick-Williams count check -----------------------------------------------


@pytest.mark.parametrize("base", ["clamped", "pinned", "free"])
@pytest.mark.parametrize("element", ["euler-bernoulli", "timoshenko"])
def test_count_check_passes_exact_frequencies_and_flags_wrong_ones(base, element):
    mesh = mesh_model(fa.paper_manipulator(base=base, hub_inertia=0.02), nodes=9)
    w = ww.exact_frequencies(mesh, 8, element=element)
    n_rigid = {"clamped": 0, "pinned": 1, "free": 3}[base]
    assert ww.exact_count_check(mesh, w, element).tolist() == [0.0] * 8
    # 1e-6 too high: every elastic frequency flagged, the rigid zeros still right
    high = ww.exact_count_check(mesh, w * (1 + 1e-6), element)
    assert high.tolist() == [0.0] * n_rigid + [1.0] * (8 - n_rigid)
    # a missed frequency: every one after it is flagged
    missed = ww.exact_count_check(mesh, np.delete(w, n_rigid), element)
    assert missed.tolist() == [0.0] * n_rigid + [1.0] * (7 - n_rigid)


def test_count_check_flags_a_spurious_or_missing_zero():
    mesh = mesh_model(fa.paper_manipulator(base="free"), nodes=9)
    w = ww.exact_frequencies(mesh, 6)
    spurious = np.concatenate([[0.0], w[:-1]])  # four zeros where the supports leave three
    assert ww.exact_count_check(mesh, spurious).tolist() == [0, 0, 0, 1, 1, 1]
    missing = np.concatenate([w[1:], [w[-1] * 1.5]])  # two zeros
    assert ww.exact_count_check(mesh, missing)[2:].all()
    assert ww.exact_count_check(mesh, np.array([np.nan, -1.0])).tolist() == [1.0, 1.0]


# --- CalculiX -------------------------------------------------------------------------------


def test_calculix_limits_are_stated_without_running_ccx():
    assert cx.max_modes(8) == 7  # the paper's 9-node mesh
    assert cx.max_modes(2) == 0  # 3 nodes: too coarse for any mode
    mesh = mesh_model(fa.paper_manipulator(), nodes=3)
    with pytest.raises(ValueError, match="too coarse.*at least 8 B32R elements"):
        cx.modal_calculix(mesh, 6)


def test_ccx_message_is_the_last_error_on_one_line():
    out = (
        " Using up to 1 cpu(s)\n\n *ERROR in calinput: no density was assigned\n"
        "        to any material\n\n Job finished\n"
    )
    assert cx.ccx_message(out) == "*ERROR in calinput: no density was assigned to any material"
    assert cx.ccx_message(" Using up to 1 cpu(s)\n step 1 diverged\n Job finished\n") == (
        "step 1 diverged"
    )
    assert cx.ccx_message("") == "no output"


@needs_ccx
def test_calculix_too_many_modes_gives_the_limit(capfd):
    """9 nodes, 24 modes: ccx asked for 52 eigenvalues of its 294-equation model returns 18
    spurious negative ones (-4.1e7 ... -2.6e6, mirror images of the positive spectrum)."""
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    with pytest.raises(ValueError, match="n_modes = 24 is too many.*at most 7") as info:
        cx.modal_calculix(mesh, 24)
    assert "\n" not in str(info.value)
    with pytest.raises(cx.TooManyEigenvalues, match="spurious negative eigenvalues"):
        cx.run(cx.write_deck(mesh, 52))
    assert capfd.readouterr() == ("", "")


@needs_ccx
def test_calculix_failures_and_timeouts_are_one_line(capfd):
    with pytest.raises(ReferenceSolverError, match="no density was assigned") as info:
        cx.run("*HEADING\nbroken\n*STEP\n*FREQUENCY\n3\n*END STEP\n")
    assert "\n" not in str(info.value) and len(str(info.value)) < 250
    deck = cx.write_deck(mesh_model(fa.paper_manipulator(), nodes=41), 6, refine=8)
    with pytest.raises(ReferenceSolverError, match="did not finish within 0.01 s"):
        cx.run(deck, timeout=0.01)
    assert capfd.readouterr() == ("", "")


@needs_ccx
@pytest.mark.parametrize(
    ("args", "match"),
    [(("--nodes", "9", "--modes", "24"), "at most 7"), (("--nodes", "3"), "too coarse")],
)
def test_cli_calculix_reproducers_are_one_line_exit_2(capfd, args, match):
    code, out, err, _ = cli(capfd, "modal", "--method", "calculix", *args)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and match in err


@needs_ccx
def test_calculix_within_its_limit_still_runs():
    mesh = mesh_model(fa.paper_manipulator(), nodes=9)
    w2, _ = cx.modal_calculix(mesh, 7)
    np.testing.assert_allclose(np.sqrt(w2[:3]), [39.8202, 240.2039, 693.453], rtol=1e-5)


# --- OpenSees -------------------------------------------------------------------------------


@needs_opensees
@pytest.mark.parametrize("elements_per_arm", [4, 20])
def test_opensees_free_base_gives_the_elastic_frequencies_or_refuses(elements_per_arm):
    """A free base: three rigid modes (OpenSees's omega^2 at round-off, either sign), then the
    elastic ones. Through modal() they are verified; a wrong rigid eigenvalue raises."""
    robot = fa.paper_manipulator(base="free")
    ours = fa.modal(robot, elements_per_arm=elements_per_arm, n_modes=6, method="cholesky")
    try:
        r = fa.modal(robot, elements_per_arm=elements_per_arm, n_modes=6, method="opensees")
    except SolverCheckError:
        return
    assert r.n_rigid == 3 and np.all(r.omega[:3] == 0.0)
    np.testing.assert_allclose(r.omega[3:], ours.omega[3:], rtol=1e-8)


@needs_opensees
def test_opensees_garbage_on_a_singular_stiffness_is_refused_by_finalize():
    """-genBandArpack (shift-invert on K) on a free base of 100 elements per arm returns
    omega^2 = 1.57e12 for the rigid modes; finalize refuses it instead of zeroing it."""
    mesh = mesh_model(fa.paper_manipulator(base="free"), elements_per_arm=100)
    w2, q = opensees.modal_opensees(mesh, 6, solver="-genBandArpack")
    if np.all(np.abs(w2[:3]) < 1e-6 * w2[3]):
        pytest.skip("this OpenSees build solved it: nothing to refuse")
    with pytest.raises(SolverCheckError, match="rigid-body mode"):
        finalize(RawEigen(w2, q), mesh, 6, "opensees", "euler-bernoulli")


@needs_opensees
def test_opensees_is_silent_and_its_failures_are_one_line(capfd):
    mesh = mesh_model(fa.paper_manipulator(), nodes=3)
    opensees.modal_opensees(mesh, 3)  # -fullGenLapack: OpenSees advises it is VERY SLOW
    assert capfd.readouterr() == ("", "")
    n_free = len(mesh.free_dofs)
    with pytest.raises(ReferenceSolverError, match="NCV must be greater than NEV") as info:
        opensees.modal_opensees(mesh, n_free, solver="-genBandArpack")
    assert "\n" not in str(info.value)
    assert capfd.readouterr() == ("", "")
    assert opensees.import_opensees().getNodeTags() == []  # wiped after a failure too


@needs_opensees
def test_opensees_says_nothing_at_exit():
    """Its "Process 0 Terminating" (written after Python's exit handlers) is dropped."""
    code = (
        "import flexarm as fa\n"
        "from flexarm.mesh import mesh_model\n"
        "from flexarm.references import opensees\n"
        "print(opensees.modal_opensees(mesh_model(fa.paper_manipulator(), nodes=3), 2)[0][0])\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stderr == ""
    assert float(proc.stdout) == pytest.approx(1542.66, rel=1e-5)


def test_captured_output_restores_the_descriptors(capfd):
    with captured_output() as text:
        os.write(1, b"to stdout ")
        os.write(2, b"to stderr")
    print("after")
    assert text == ["to stdout to stderr"]
    assert capfd.readouterr().out == "after\n"
