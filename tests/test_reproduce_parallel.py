"""tools/reproduce.py --jobs: the main job on worker processes publishes every notebook's
outputs as the serial job does, and refuses two notebooks that write the same file (its content
would depend on which finished last)."""

import sys

from test_reproduce import _nbformat, _reproduce, new_code_cell, new_notebook

METADATA = {
    "kernelspec": {"name": "python3", "language": "python", "display_name": "Python 3"},
    "language_info": {"name": "python"},
}


def writer(path, table: str):
    """A notebook that writes data/results/<table>.csv under its output root."""
    cell = new_code_cell(
        "import os, pathlib\n"
        "out = pathlib.Path(os.environ['FLEXARM_OUTPUT']) / 'data' / 'results'\n"
        "out.mkdir(parents=True, exist_ok=True)\n"
        f"(out / '{table}.csv').write_text('{path.stem}\\n')"
    )
    _nbformat().write(new_notebook(cells=[cell], metadata=METADATA), path)
    return path


def test_parallel_main_job_publishes_all_and_refuses_a_shared_output(
    tmp_path, monkeypatch, capsys
):
    module = _reproduce()
    monkeypatch.setitem(sys.modules, "reproduce", module)  # the workers unpickle its functions
    monkeypatch.setattr(module, "ROOT", tmp_path)
    monkeypatch.setattr(module, "RUNS", tmp_path / "runs")
    a, b, c = (writer(tmp_path / f"0{k}_nb.ipynb", t) for k, t in ((1, "a"), (2, "s"), (3, "s")))
    assert module._run_parallel([a, b], False, 2) == 0
    results = tmp_path / "data" / "results"
    assert (results / "a.csv").read_text() == "01_nb\n"
    assert (results / "s.csv").read_text() == "02_nb\n"
    assert "outputs" in _nbformat().read(a, as_version=4).cells[0]  # executed in place
    capsys.readouterr()
    assert module._run_parallel([b, c], False, 2) == 1
    err = capsys.readouterr().err
    assert "both write data/results/s.csv: run them with --jobs 1" in err
    assert err.count("\n") == 1


def test_parallel_job_starts_the_longest_notebook_first(tmp_path, monkeypatch):
    """Without a record, the LONGEST notebooks lead, the others follow in run order; with the
    last job's times, by decreasing time (an unrecorded notebook last, run order kept)."""
    module = _reproduce()
    monkeypatch.setattr(module, "RUNS", tmp_path / "runs")
    paths = module.notebooks()
    first = [p.stem for p in module.longest_first(paths)]
    assert first[: len(module.LONGEST)] == list(module.LONGEST)
    rest = [p for p in paths if p.stem not in module.LONGEST]
    assert first[len(module.LONGEST) :] == [p.stem for p in rest]
    a, b, c = (tmp_path / f"0{k}_nb.ipynb" for k in (1, 2, 3))
    assert module.longest_first([a, b, c], {"01_nb": 2.0, "03_nb": 9.5}) == [c, a, b]
    module._save_durations({"02_nb": 4.0})
    assert module.longest_first([a, b, c]) == [b, a, c]
