"""The main job: re-execute every notebook in order with papermill; or re-run one notebook
with other parameters into a run folder.

    python tools/reproduce.py                 # all notebooks/NN_*.ipynb (and NNa_*.ipynb), sorted
    python tools/reproduce.py --jobs 1        # the same, one notebook at a time (default: 2,
                                              # the longest first)
    python tools/reproduce.py notebooks/04_table2_eigenfrequencies.ipynb -p theta2 0

``-p NAME VALUE`` must name a variable that the notebook's ``parameters`` cell assigns (else
one error line, exit 2); VALUE is read as a Python literal (``9``, ``-15.0``, ``"'pinned'"``)
or else kept as a string.

Every notebook runs in a staging folder (the notebook's figures and tables are written there:
``FLEXARM_OUTPUT``, read by :mod:`flexarm.study.outputs`), so a failed run (a false claim, a bad
parameter, an interrupt) writes nothing anywhere.

* Without ``-p`` (the paper's parameters) a successful run replaces the committed notebook
  and its figures/ and data/results/ files, and the README's generated blocks are synced.
  Papermill's timing metadata is removed and the machine-dependent cells (timings, BLAS
  kernel, round-off measurements: ``# NBVAL_IGNORE_OUTPUT``) keep their committed outputs,
  so that re-running changes no committed byte on any machine (``--machine-outputs``, used
  by ``make bench``, regenerates those too).
* With ``-p`` nothing committed is touched: the executed notebook, its figures and tables go
  to ``runs/<notebook>-<name>-<value>.../`` (ignored by git), and the path is printed. Claims
  about the paper's configuration are skipped there, each with a line saying so
  (:func:`flexarm.study.claim`, ``FLEXARM_CHANGED``).
"""

from __future__ import annotations

import argparse
import ast
import concurrent.futures
import json
import multiprocessing
import os
import re
import shutil
import signal
import sys
import tempfile
import time
from pathlib import Path

import nbformat
import papermill

from flexarm.study import sync_readme

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
#: Run folders of ``-p`` runs (``FLEXARM_RUNS`` overrides it, for the tests).
RUNS = Path(os.environ.get("FLEXARM_RUNS") or ROOT / "runs")
#: The notebooks of the main job: two digits, an optional letter of a split notebook, "_".
NOTEBOOK_NAME = re.compile(r"\d\d[a-z]?_.+\.ipynb")
#: What a notebook writes, relative to its output root (the repository, or a run folder).
OUTPUT_FOLDERS = ("figures", "data/results")

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
#: Notebooks run at once by the main job: the machine's cores, at most two (each notebook's
#: BLAS is one thread: OPENBLAS_NUM_THREADS=1).
JOBS = min(2, os.cpu_count() or 1)
#: Worker processes are forked: they inherit the environment set by main().
_CONTEXT = multiprocessing.get_context("fork")
#: Seconds each notebook took in the last main job, in RUNS (git-ignored): the parallel job
#: starts the longest first, so that the last notebook to finish is a short one.
DURATIONS = ".durations.json"
#: The order of a fresh clone (no DURATIONS yet): the five longest notebooks, longest first
#: (26, 20, 17, 12 and 12 s of wall in a two-job main job, 2026-12-22; the next one 9 s); the
#: others follow in run order. tests/test_reruns.py starts its re-runs in this order too.
LONGEST = (
    "13_closing_the_loop",
    "10a_end_of_arm_dynamics",
    "12_payload_and_hub",
    "08b_independent_codes",
    "09_paper_errata",
)


class ParameterError(ValueError):
    """A ``-p NAME`` that the notebook's parameters cell does not define."""


class Interrupted(Exception):
    """SIGINT or SIGTERM during a run (nbclient's own handler must not let it 'finish')."""


def notebooks(folder: Path = NOTEBOOKS) -> list[Path]:
    """The notebooks of ``folder`` in run order (``08a_`` after ``08_``, before ``09_``)."""
    return sorted(p for p in folder.iterdir() if NOTEBOOK_NAME.fullmatch(p.name))


def longest_first(paths: list[Path], durations: dict | None = None) -> list[Path]:
    """``paths`` in the order the parallel job starts them: by decreasing ``durations``
    (seconds by notebook stem; default: :data:`DURATIONS` of the last main job, else
    :data:`LONGEST`'s order ahead of the others), run order among equals."""
    if durations is None:
        durations = _last_durations()
    if not durations:
        durations = {name: len(LONGEST) - k for k, name in enumerate(LONGEST)}
    return sorted(paths, key=lambda p: -float(durations.get(p.stem, 0.0)))


def _last_durations() -> dict:
    try:
        saved = json.loads((RUNS / DURATIONS).read_text())
    except (OSError, ValueError):
        return {}
    return saved if isinstance(saved, dict) else {}


def parameter_defaults(path: Path) -> dict:
    """The names assigned in the notebook's cell tagged ``parameters`` with their default
    values (literals; ``None`` for one that is not a literal)."""
    nb = nbformat.read(path, as_version=4)
    cells = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
    defaults: dict = {}
    for cell in cells:
        for node in ast.walk(ast.parse(cell.source)):
            if isinstance(node, ast.Assign):
                for target in node.targets:
                    for name in ast.walk(target):
                        if isinstance(name, ast.Name):
                            defaults[name.id] = _literal(node.value, target, name.id)
    return defaults


def parameter_names(path: Path) -> list[str]:
    """The names assigned in the notebook's cell tagged ``parameters``."""
    return list(parameter_defaults(path))


def _literal(value: ast.expr, target: ast.expr, name: str):
    """The default of ``name`` in ``target = value`` (tuple unpacking too), or None."""
    try:
        literal = ast.literal_eval(value)
    except ValueError:
        return None
    if isinstance(target, ast.Tuple):
        names = [n.id if isinstance(n, ast.Name) else None for n in target.elts]
        return literal[names.index(name)]
    return literal


def check_names(path: Path, parameters: dict) -> None:
    """Refuse parameters that ``path``'s parameters cell does not define (one line)."""
    known = parameter_names(path)
    unknown = [name for name in parameters if name not in known]
    if unknown:
        allowed = ", ".join(known) if known else "none (no cell tagged 'parameters')"
        raise ParameterError(
            f"{path.name} has no parameter {', '.join(unknown)}; its parameters: {allowed}"
        )


def changed_parameters(path: Path, parameters: dict) -> dict:
    """The parameters whose value differs from the notebook's default."""
    defaults = parameter_defaults(path)
    return {k: v for k, v in parameters.items() if k not in defaults or defaults[k] != v}


def run_folder(path: Path, parameters: dict) -> Path:
    """``runs/<notebook>-<name>-<value>...``: one folder per notebook and parameter set."""
    parts = [path.stem] + [f"{k}-{v}" for k, v in sorted(parameters.items())]
    slug = re.sub(r"[^A-Za-z0-9_.+-]+", "_", "-".join(parts)).strip("_")
    return RUNS / slug[:150]


def clean(path: Path, committed: Path | None = None) -> None:
    """Strip run-dependent data from a notebook: papermill's times and durations, the random
    model ids of ipywidgets (live widgets need a kernel anyway; their text stays), and the
    split of a cell's printed text into several stream outputs (it depends on Jupyter's
    timing). With ``committed``, the machine-dependent cells (:func:`is_machine_dependent`)
    keep that notebook's outputs: timings, BLAS names and round-off measurements are not
    regenerated by the main job (``make bench`` does, without ``committed``)."""
    nb = nbformat.read(path, as_version=4)
    nb.metadata.pop("papermill", None)
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        cell.metadata.pop("papermill", None)
        cell.metadata.pop("execution", None)
        for output in cell.get("outputs", []):
            output.get("data", {}).pop(WIDGET_VIEW, None)
        if "outputs" in cell:
            cell.outputs = merge_streams(cell.outputs)
    if committed is not None:
        keep_machine_outputs(nb, nbformat.read(committed, as_version=4))
    nbformat.write(nb, path)


def merge_streams(outputs: list) -> list:
    """Consecutive stream outputs of the same stream (stdout, stderr) joined into one."""
    merged: list = []
    for output in outputs:
        last = merged[-1] if merged else None
        if (
            output.get("output_type") == "stream"
            and last is not None
            and last.get("output_type") == "stream"
            and last.get("name") == output.get("name")
        ):
            last["text"] = last["text"] + output["text"]
        else:
            merged.append(output)
    return merged


def is_machine_dependent(cell) -> bool:
    """A code cell whose output depends on the machine (timings, the BLAS kernel, round-off
    measurements): marked ``# NBVAL_IGNORE_OUTPUT`` on its first line, so nbval skips it."""
    return cell.cell_type == "code" and cell.source.startswith("# NBVAL_IGNORE_OUTPUT")


def keep_machine_outputs(nb, committed) -> None:
    """Give each machine-dependent cell of ``nb`` the outputs of the same cell (same source)
    in ``committed``, so that the main job changes no committed byte on another machine."""
    old = {c.source: c for c in committed.cells if is_machine_dependent(c)}
    for cell in nb.cells:
        if is_machine_dependent(cell) and cell.source in old:
            cell.outputs = old[cell.source].outputs
            cell.execution_count = old[cell.source].execution_count


def run(
    path: Path, parameters: dict, machine_outputs: bool = False, published: list | None = None
) -> Path | None:
    """Execute ``path`` with ``parameters`` in a staging folder and publish its outputs only
    on success: in place (no parameters; their paths appended to ``published``) or in a run
    folder (returned). ``machine_outputs``: regenerate the machine-dependent cells' outputs
    too."""
    check_names(path, parameters)
    changed = changed_parameters(path, parameters)
    RUNS.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=".stage-", dir=RUNS) as name:
        stage = Path(name)
        executed = stage / "notebooks" / path.name
        executed.parent.mkdir()
        _execute(path, executed, parameters, stage, changed)
        if parameters:
            clean(executed)
            return _publish_run(stage, run_folder(path, parameters))
        clean(executed, None if machine_outputs else path)
        files = _publish_in_place(stage, executed, path)
        if published is not None:
            published.extend(files)
    return None


def _execute(path: Path, executed: Path, parameters: dict, stage: Path, changed: dict) -> None:
    """papermill with the notebook's outputs sent to ``stage``; SIGINT/SIGTERM end it."""
    env = {
        "FLEXARM_OUTPUT": str(stage),
        "FLEXARM_CHANGED": json.dumps({k: repr(v) for k, v in changed.items()}),
    }
    saved = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    handlers = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        papermill.execute_notebook(
            str(path),
            str(executed),
            parameters=parameters,
            cwd=str(path.parent),
            kernel_name="python3",
            progress_bar=False,
            request_save_on_cell_execute=False,  # staged and written once, at the end
        )
    finally:
        for s, h in handlers.items():
            signal.signal(s, h)
        for k, v in saved.items():
            os.environ.pop(k) if v is None else os.environ.__setitem__(k, v)
    if _INTERRUPTED:
        raise Interrupted()


def _publish_in_place(stage: Path, executed: Path, path: Path) -> list[Path]:
    """Move the staged figures and tables into the repository; return their paths."""
    published = []
    for folder in OUTPUT_FOLDERS:
        source = stage / folder
        if source.is_dir():
            for file in sorted(source.rglob("*")):
                if file.is_file():
                    target = ROOT / folder / file.relative_to(source)
                    target.parent.mkdir(parents=True, exist_ok=True)
                    os.replace(file, target)
                    published.append(target)
    os.replace(executed, path)
    return published


def _publish_run(stage: Path, folder: Path) -> Path:
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    for item in sorted(stage.iterdir()):
        os.replace(item, folder / item.name)
    return folder


_INTERRUPTED: list[int] = []


def _on_signal(signum, frame):
    """Remember the interrupt and stop the run (also when nbclient catches it)."""
    _INTERRUPTED.append(signum)
    raise KeyboardInterrupt


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="*", type=Path, help="default: all, in order")
    parser.add_argument(
        "-p",
        nargs=2,
        action="append",
        default=[],
        metavar=("NAME", "VALUE"),
        help="a parameter for papermill (with one notebook); outputs go to runs/",
    )
    parser.add_argument(
        "--machine-outputs",
        action="store_true",
        help="also regenerate the machine-dependent cells (timings, BLAS kernel): make bench",
    )
    parser.add_argument(
        "--jobs",
        type=int,
        default=JOBS,
        metavar="N",
        help=f"notebooks run at once in the main job (default {JOBS}; 1 with -p)",
    )
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs must be a positive integer, got {args.jobs}")
    os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"  # figures inline
    os.environ["OPENBLAS_NUM_THREADS"] = "1"  # as in `make test`: displayed round-off matches
    parameters = {name: _value(v) for name, v in args.p}
    try:
        paths = [_notebook(p) for p in args.notebooks] or notebooks()
        if parameters and len(paths) != 1:
            parser.error("-p needs exactly one notebook")
        for path in paths:
            check_names(path, parameters)
    except (ParameterError, OSError, ValueError) as error:
        print(f"reproduce.py: error: {error}", file=sys.stderr)
        return 2
    signal.signal(signal.SIGINT, _on_signal)
    signal.signal(signal.SIGTERM, _on_signal)
    jobs = min(args.jobs, len(paths))
    if jobs > 1:
        code = _run_parallel(paths, args.machine_outputs, jobs)
        if code:
            return code
    for path in paths if jobs <= 1 else []:
        print(f"running {_shown(path)}", flush=True)
        code, folder, _ = _run_one(path, parameters, args.machine_outputs)
        if code:
            return code
        if folder is not None:
            print(f"outputs of this run (notebook, figures, tables): {_shown(folder)}")
    if not parameters:
        changed = sync_readme()
        if changed:
            print("README blocks regenerated: " + ", ".join(changed), flush=True)
    return 0


def _run_one(path: Path, parameters: dict, machine_outputs: bool):
    """Run one notebook: (exit status, run folder or None, published files); a failure is
    reported on stderr in one line (and "nothing written")."""
    published: list[Path] = []
    try:
        folder = run(path, parameters, machine_outputs, published)
    except papermill.PapermillExecutionError as error:  # a false claim, a bad parameter
        if _INTERRUPTED:
            print(f"reproduce.py: interrupted in {path.name}: nothing written", file=sys.stderr)
            return 130, None, []
        print(f"reproduce.py: error: {path.name}: {error.ename}: {error.evalue}", file=sys.stderr)
        print("  (nothing written: the committed files are as they were)", file=sys.stderr)
        return 1, None, []
    except (KeyboardInterrupt, Interrupted):
        print(f"reproduce.py: interrupted in {path.name}: nothing written", file=sys.stderr)
        return 130, None, []
    return 0, folder, published


def _worker(path: Path, machine_outputs: bool):
    """One notebook of the main job in a worker process (its own interrupt handlers), with
    its wall time in seconds."""
    signal.signal(signal.SIGINT, _on_signal)
    signal.signal(signal.SIGTERM, _on_signal)
    start = time.perf_counter()
    code, folder, published = _run_one(path, {}, machine_outputs)
    return code, folder, published, time.perf_counter() - start


def _run_parallel(paths: list[Path], machine_outputs: bool, jobs: int) -> int:
    """The main job on ``jobs`` worker processes: the notebooks are independent (none reads
    what another writes: each writes its own figures and tables, read back only by the README
    sync at the end), which is checked: a file written by two notebooks is an error, since
    its content would depend on the order. They start longest first (:func:`longest_first`;
    each one's time is saved for the next job). The first failure stops the job (notebooks
    already published stay published, as in a serial run)."""
    writers: dict[Path, str] = {}
    durations = _last_durations()
    with concurrent.futures.ProcessPoolExecutor(jobs, mp_context=_CONTEXT) as pool:
        futures = {}
        for path in longest_first(paths, durations):
            print(f"running {_shown(path)}", flush=True)
            futures[pool.submit(_worker, path, machine_outputs)] = path
        try:
            for future in concurrent.futures.as_completed(futures):
                code, _, published, seconds = future.result()
                durations[futures[future].stem] = round(seconds, 1)
                if code:
                    pool.shutdown(cancel_futures=True)
                    return code
                for file in published:
                    other = writers.setdefault(file, futures[future].name)
                    if other != futures[future].name:
                        print(
                            f"reproduce.py: error: {other} and {futures[future].name} both "
                            f"write {_shown(file)}: run them with --jobs 1",
                            file=sys.stderr,
                        )
                        pool.shutdown(cancel_futures=True)
                        return 1
        except KeyboardInterrupt:
            pool.shutdown(cancel_futures=True)
            print("reproduce.py: interrupted: nothing more written", file=sys.stderr)
            return 130
    _save_durations(durations)
    return 0


def _save_durations(durations: dict) -> None:
    try:
        RUNS.mkdir(parents=True, exist_ok=True)
        (RUNS / DURATIONS).write_text(json.dumps(durations, indent=1, sort_keys=True) + "\n")
    except OSError:  # a read-only checkout still runs; the next job uses LONGEST's order
        pass


def _notebook(path: Path) -> Path:
    """``path`` resolved, if it is a notebook (``.ipynb`` file)."""
    path = path.resolve()
    if path.suffix != ".ipynb" or not path.is_file():
        raise ValueError(f"not a notebook (an existing .ipynb file): {path}")
    return path


def _value(text: str):
    """A Python literal (int, float, tuple, quoted string, ...) or else the text itself."""
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        return text


def _shown(path: Path) -> str:
    try:
        return str(path.relative_to(ROOT))
    except ValueError:
        return str(path)


if __name__ == "__main__":
    sys.exit(main())
