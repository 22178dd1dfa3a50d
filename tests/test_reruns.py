"""Every numbered notebook re-runs with other parameters (issue 26): the run completes, its
claims hold or say they were skipped (claims about the paper's configuration), its outputs go
to a run folder, and no committed file changes.

These runs execute whole notebooks (minutes in all): they are the notebooks' own test of
"a sentence stated generally holds for every allowed parameter value".
"""

from __future__ import annotations

import os
import shlex
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from test_reproduce import _reproduce

ROOT = Path(__file__).resolve().parent.parent
#: Minutes of CPU: the last step of `make test` (`make test-reruns` runs them alone): not
#: beside nbval, which rewrites committed figures while this file checks `git status`.
pytestmark = pytest.mark.reruns

#: One non-default parameter set per notebook (theta2 = 0, a pinned base, 41 nodes, ...).
RERUNS = {
    "00_explore.ipynb": [("theta2", "0.0")],
    "01_element_matrices.ipynb": [("beta_deg", "0.0")],
    "02_assembly.ipynb": [("base", "'pinned'")],
    "03_eigenproblem.ipynb": [("theta2", "0.0")],
    "04_table2_eigenfrequencies.ipynb": [("base", "'pinned'")],  # theta2 = 0: the README's
    "05_mode_shapes_9_nodes.ipynb": [("base", "'pinned'")],
    "06_mode_shapes_21_nodes.ipynb": [("nodes", "41")],
    "07_rigid_vs_flexible.ipynb": [("nodes", "41")],
    "08a_convergence.ipynb": [("theta2", "0.0")],
    "08b_independent_codes.ipynb": [("theta2", "0.0")],
    "08c_out_of_plane.ipynb": [("theta2", "0.0")],
    # a list: papermill injects a tuple as its text, "(9, 41)"; the parameters cell is a list
    "09_paper_errata.ipynb": [("nodes", "[9, 41]")],
    "10a_end_of_arm_dynamics.ipynb": [("theta2", "-15.0")],
    "10b_input_shaping.ipynb": [("move_time", "0.8")],
    "11_performance.ipynb": [("saved_run", "'bench_quick.json'")],
    "12_payload_and_hub.ipynb": [("theta2", "0.0")],
    "13_closing_the_loop.ipynb": [("hub_inertia", "0.2")],
}


def git_status() -> str:
    done = subprocess.run(
        ["git", "status", "--porcelain", "--", "notebooks", "figures", "data", "README.md"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    return done.stdout


def readme_examples() -> list[list[str]]:
    """The README's re-run commands (``.venv/bin/python tools/reproduce.py ... -p ...``)."""
    lines = (ROOT / "README.md").read_text().splitlines()
    prefix = ".venv/bin/python tools/reproduce.py "
    return [shlex.split(line[len(prefix) :]) for line in lines if line.startswith(prefix)]


def rerun(arguments: list[str], runs: Path) -> subprocess.CompletedProcess:
    """tools/reproduce.py with ``arguments``, its run folders under ``runs``."""
    argv = [sys.executable, str(ROOT / "tools" / "reproduce.py"), *arguments]
    env = {**os.environ, "FLEXARM_RUNS": str(runs)}
    return subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, env=env, timeout=900)


def test_every_numbered_notebook_has_a_rerun():
    numbered = sorted(p.name for p in (ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))
    assert sorted(RERUNS) == numbered


def rerun_here(arguments: list[str], runs: Path, monkeypatch, capfd) -> tuple[int, str, str]:
    """tools/reproduce.py's ``main(arguments)`` in this process, its run folders under ``runs``:
    (exit status, stdout, stderr). The same code path as the command line (argument parsing,
    parameter checks, papermill and its own kernel) without a new interpreter that imports
    papermill and the study again (2-3 s of CPU a re-run); the command itself runs as a
    process in :func:`test_the_readme_examples_run_as_written` and tests/test_reproduce.py.
    Whatever ``main`` changes in the process (its environment variables, signal handlers) is
    put back."""
    reproduce = _reproduce()
    monkeypatch.setattr(reproduce, "RUNS", runs)
    for name in ("MPLBACKEND", "OPENBLAS_NUM_THREADS"):  # main sets them: undone at teardown
        monkeypatch.setenv(name, os.environ.get(name, ""))
    handlers = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        code = reproduce.main(arguments)
    finally:
        for s, h in handlers.items():
            signal.signal(s, h)
    out, err = capfd.readouterr()
    return code, out, err


#: The re-runs, the longest first (tools/reproduce.py's fresh-clone order, the same in every
#: xdist worker), so that the workers end on short ones.
IN_ORDER = [
    p.name for p in _reproduce().longest_first([ROOT / "notebooks" / n for n in RERUNS], {})
]


@pytest.mark.parametrize("notebook", IN_ORDER)
def test_a_rerun_with_other_parameters_completes_and_touches_nothing(
    notebook, tmp_path, monkeypatch, capfd
):
    before = git_status()
    arguments = [str(ROOT / "notebooks" / notebook)]
    for name, value in RERUNS[notebook]:
        arguments += ["-p", name, value]
    code, out, err = rerun_here(arguments, tmp_path, monkeypatch, capfd)
    assert code == 0, err[-2000:]
    (folder,) = tmp_path.iterdir()
    assert f"outputs of this run (notebook, figures, tables): {folder}" in out
    assert (folder / "notebooks" / notebook).is_file()
    assert git_status() == before


def test_the_readme_examples_run_as_written(tmp_path):
    examples = readme_examples()
    assert examples, "the README shows how to re-run a notebook with other parameters"
    before = git_status()
    for k, arguments in enumerate(examples):
        done = rerun(arguments, tmp_path / str(k))
        assert done.returncode == 0, done.stderr[-2000:]
        assert "outputs of this run" in done.stdout
    assert git_status() == before
