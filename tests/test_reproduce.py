"""tools/reproduce.py: which notebooks run and in what order, ``-p`` names checked against the
notebook's parameters cell (one line, exit 2), and a failed run that leaves the committed
notebook byte for byte untouched (issue 11, item 7)."""

from __future__ import annotations

import functools
import importlib
import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@functools.cache
def _nbformat():
    """nbformat, imported on first use: it takes seconds to import (jsonschema's format
    checkers), and collecting the tests must stay fast."""
    return importlib.import_module("nbformat")


@functools.cache
def _reproduce():
    """tools/reproduce.py as a module, loaded on first use (it imports papermill)."""
    spec = importlib.util.spec_from_file_location("reproduce", ROOT / "tools" / "reproduce.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def new_code_cell(*args, **kwargs):
    return _nbformat().v4.new_code_cell(*args, **kwargs)


def new_notebook(*args, **kwargs):
    return _nbformat().v4.new_notebook(*args, **kwargs)


def tiny_notebook(path: Path) -> Path:
    """A parameters cell (tuple unpacking included) and a cell that checks the value."""
    parameters = new_code_cell(
        "x = 1.0\ntheta1, theta2 = 45.0, -15.0", metadata={"tags": ["parameters"]}
    )
    check = new_code_cell(
        "from flexarm.study import check_parameters\n"
        "check_parameters(theta1=theta1, theta2=theta2)\n"
        "assert x > 0, 'x must be positive'\nprint(x)"
    )
    metadata = {
        "kernelspec": {"name": "python3", "language": "python", "display_name": "Python 3"},
        "language_info": {"name": "python"},
    }
    _nbformat().write(new_notebook(cells=[parameters, check], metadata=metadata), path)
    return path


def test_run_order_accepts_split_notebooks_sorted(tmp_path):
    names = [
        "09_errata.ipynb",
        "08b_codes.ipynb",
        "08a_convergence.ipynb",
        "07_static.ipynb",
        "10_dynamics.ipynb",
        "12_payload_and_hub.ipynb",
        "README.md",
        ".08a_x.tmp.ipynb",
        "8_short.ipynb",
        "08ab_two_letters.ipynb",
    ]
    for name in names:
        (tmp_path / name).write_text("{}")
    assert [p.name for p in _reproduce().notebooks(tmp_path)] == [
        "07_static.ipynb",
        "08a_convergence.ipynb",
        "08b_codes.ipynb",
        "09_errata.ipynb",
        "10_dynamics.ipynb",
        "12_payload_and_hub.ipynb",
    ]


def test_repository_run_order_is_sorted_and_complete():
    found = _reproduce().notebooks()
    assert found == sorted(found) and len(found) >= 12
    assert all(_reproduce().NOTEBOOK_NAME.fullmatch(p.name) for p in found)


def test_parameter_names_include_tuple_unpacking(tmp_path):
    path = tiny_notebook(tmp_path / "01_tiny.ipynb")
    assert _reproduce().parameter_names(path) == ["x", "theta1", "theta2"]


@pytest.mark.parametrize(
    "text, value",
    [
        ("9", 9),
        ("-15.0", -15.0),
        ("1e3", 1000.0),
        ("(9, 21)", (9, 21)),
        ("abc", "abc"),
        ("'c'", "c"),
    ],
)
def test_values_are_python_literals_or_text(text, value):
    assert _reproduce()._value(text) == value and type(_reproduce()._value(text)) is type(value)


def test_unknown_parameter_is_one_line_exit_2(tmp_path):
    path = tiny_notebook(tmp_path / "01_tiny.ipynb")
    before = path.read_bytes()
    done = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "reproduce.py"), str(path), "-p", "thetta1", "3"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "thetta1" in lines[0] and "theta1" in lines[0], lines
    assert path.read_bytes() == before


def test_failed_run_leaves_the_notebook_untouched_and_no_temporary(tmp_path, monkeypatch):
    monkeypatch.setattr(_reproduce(), "RUNS", tmp_path / "runs")
    path = tiny_notebook(tmp_path / "01_tiny.ipynb")
    before = path.read_bytes()
    with pytest.raises(Exception, match="theta2 must be a finite angle"):
        _reproduce().run(path, {"theta2": "abc"})
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["01_tiny.ipynb", "runs"]
    assert list((tmp_path / "runs").iterdir()) == []


def test_a_run_with_parameters_goes_to_a_run_folder(tmp_path, monkeypatch):
    """-p never touches the committed notebook: its executed copy goes to runs/<name>-..."""
    monkeypatch.setattr(_reproduce(), "RUNS", tmp_path / "runs")
    path = tiny_notebook(tmp_path / "01_tiny.ipynb")
    before = path.read_bytes()
    folder = _reproduce().run(path, {"x": 2.5})
    assert path.read_bytes() == before
    assert folder == tmp_path / "runs" / "01_tiny-x-2.5"
    nb = _nbformat().read(folder / "notebooks" / "01_tiny.ipynb", as_version=4)
    text = "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))
    assert "2.5" in text and "papermill" not in nb.metadata
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == ["01_tiny-x-2.5"]


def test_a_run_without_parameters_replaces_the_notebook_with_its_outputs(tmp_path, monkeypatch):
    monkeypatch.setattr(_reproduce(), "RUNS", tmp_path / "runs")
    path = tiny_notebook(tmp_path / "01_tiny.ipynb")
    assert _reproduce().run(path, {}) is None
    nb = _nbformat().read(path, as_version=4)
    text = "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))
    assert "1.0" in text and "papermill" not in nb.metadata
    assert sorted(p.name for p in tmp_path.iterdir()) == ["01_tiny.ipynb", "runs"]
    assert list((tmp_path / "runs").iterdir()) == []  # the staging folder is gone


def test_failed_claim_or_parameter_is_reported_in_one_error_line(tmp_path):
    path = tiny_notebook(tmp_path / "01_tiny.ipynb")
    before = path.read_bytes()
    done = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "reproduce.py"), str(path), "-p", "theta2", "abc"],
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert done.returncode == 1
    errors = [line for line in done.stderr.splitlines() if line.startswith("reproduce.py: error")]
    assert errors == [
        "reproduce.py: error: 01_tiny.ipynb: ValueError: theta2 must be a finite angle "
        "within +-3600 deg, got 'abc'"
    ]
    assert path.read_bytes() == before


def test_consecutive_stream_outputs_are_merged():
    """One cell's print can reach the notebook as two stream outputs, depending on Jupyter's
    timing; the committed notebook must not depend on it."""
    nbf = _nbformat()
    out = nbf.v4.new_output
    outputs = [
        out("stream", name="stdout", text="a\n"),
        out("stream", name="stdout", text="b\n"),
        out("stream", name="stderr", text="w\n"),
        out("stream", name="stdout", text="c\n"),
    ]
    merged = _reproduce().merge_streams(outputs)
    assert [(o["name"], o["text"]) for o in merged] == [
        ("stdout", "a\nb\n"),
        ("stderr", "w\n"),
        ("stdout", "c\n"),
    ]


def test_machine_dependent_cells_keep_their_committed_outputs(tmp_path):
    """The main job does not rewrite timings, BLAS names or round-off measurements (cells
    marked NBVAL_IGNORE_OUTPUT); everything else is regenerated."""
    nbf = _nbformat()
    machine = "# NBVAL_IGNORE_OUTPUT\nprint('kernel')"
    committed = new_notebook(cells=[new_code_cell(machine), new_code_cell("print(1)")])
    committed.cells[0].outputs = [nbf.v4.new_output("stream", name="stdout", text="SkylakeX\n")]
    fresh = new_notebook(cells=[new_code_cell(machine), new_code_cell("print(1)")])
    fresh.cells[0].outputs = [nbf.v4.new_output("stream", name="stdout", text="Haswell\n")]
    fresh.cells[1].outputs = [nbf.v4.new_output("stream", name="stdout", text="1\n")]
    _reproduce().keep_machine_outputs(fresh, committed)
    assert fresh.cells[0].outputs[0]["text"] == "SkylakeX\n"
    assert fresh.cells[1].outputs[0]["text"] == "1\n"


def test_an_interrupted_run_exits_non_zero_and_writes_nothing(tmp_path):
    """Issue 27: SIGINT during a run (nbclient installs its own handler) must end with a
    non-zero status and leave the notebook and every output as they were."""
    import signal
    import time

    nbf = _nbformat()
    slow = new_code_cell("import time\nprint('started', flush=True)\ntime.sleep(60)")
    path = tmp_path / "01_slow.ipynb"
    metadata = {
        "kernelspec": {"name": "python3", "language": "python", "display_name": "Python 3"},
        "language_info": {"name": "python"},
    }
    nbf.write(new_notebook(cells=[slow], metadata=metadata), path)
    before = path.read_bytes()
    env = {**__import__("os").environ, "FLEXARM_RUNS": str(tmp_path / "runs")}
    process = subprocess.Popen(
        [sys.executable, str(ROOT / "tools" / "reproduce.py"), str(path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    time.sleep(12)  # the kernel is up and in its sleep
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=120)
    assert process.returncode == 130, (out, err)
    assert "interrupted" in err and "nothing written" in err
    assert path.read_bytes() == before
    assert list((tmp_path / "runs").iterdir()) == []
