"""The benchmark runs and reports well-formed figures (timings are never asserted)."""

import json

import numpy as np
import pytest

from flexarm.study import bench
from flexarm.study.bench.__main__ import main as bench_main


@pytest.fixture(scope="module")
def tiny():
    return bench.run("tiny")


def test_tiny_run_has_the_documented_json_shape(tiny):
    json.dumps(tiny)  # serializable as is
    for key in ("flexarm_s", "opensees_s", "ratio"):
        assert key in tiny["single_solve"]
    for key in ("configs_per_s", "ratio_vs_opensees", "ratio_vs_eigh"):
        assert key in tiny["sweep"]
    assert set(tiny["scaling"]) >= {"slope", "rows", "exact_omega1"}
    assert [r["elements_per_arm"] for r in tiny["scaling"]["rows"]] == list(bench.TINY["scaling"])
    assert tiny["machine"]["nproc"] >= 1
    assert all(t > 0 for t in (tiny["single_solve"]["flexarm_s"], tiny["sweep"]["flexarm_s"]))


def test_tiny_run_accuracy_columns_agree_with_the_exact_solution(tiny):
    """Not timings: on 4 and 8 elements per arm every solver is within the h^4 discretization
    error of the exact omega1 (2e-6 and 1.3e-7), and fa.sweep agrees with the loops."""
    for row in tiny["scaling"]["rows"]:
        assert 0 < row["sweep_error"] < 3e-6
        assert row["sparse_error"] == pytest.approx(row["sweep_error"], rel=1e-3)
        assert not row["sparse_warned"]
    assert tiny["sweep"]["max_rel_difference_vs_eigh"] < 1e-7
    for row in tiny["formulations"]["rows"]:
        errors = [v for k, v in row.items() if k.endswith("_error")]
        np.testing.assert_allclose(errors, errors[0], rtol=0, atol=3e-9)  # eigh: ~1e-9 off


def test_table_names_every_section(tiny):
    text = bench.format_table(tiny)
    for words in ("21-node", "configurations", "slope", "formulation"):
        assert words in text


def test_accuracy_tables_of_notebook_11(tiny):
    """On 4 and 8 elements per arm round-off is far below the mesh error: every solver reads
    "as mesh" and fa.sweep's column is the h^4 discretization error itself."""
    scaling = bench.scaling_accuracy(tiny)
    assert list(scaling.index) == list(bench.TINY["scaling"])
    assert list(scaling.columns) == ["DOF", "fa.sweep", "fa.modal sparse", "OpenSees band ARPACK"]
    assert (scaling["fa.modal sparse"] == "as mesh").all()
    errors = [r["sweep_error"] for r in tiny["scaling"]["rows"]]
    assert list(scaling["fa.sweep"]) == [f"{e:.1e}" for e in errors]
    forms = bench.formulation_accuracy(tiny)
    assert list(forms.index) == list(bench.TINY["fine"])
    assert forms.shape[1] == 4 and (forms.iloc[:, 1:] == "as mesh").all().all()


def test_error_formatters():
    assert bench.discretization(2.4e-10) == "2.4e-10"
    assert bench.discretization(9e-11) == "< 1e-10"
    assert bench.roundoff(5.4e-8 * (1 + 1e-4), 5.4e-8) == "as mesh"
    assert bench.roundoff(3e-8, 1e-12) == "< 1e-7"
    assert bench.roundoff(float("nan"), 1e-8) == "NaN"


def test_unknown_mode_is_refused():
    with pytest.raises(ValueError, match="mode must be one of"):
        bench.run("medium")


def test_fitted_slope_of_a_linear_and_a_quadratic_cost():
    rows = [{"n_dof": n, "t": 1e-6 * n, "q": 1e-9 * n**2} for n in (10, 100, 1000)]
    assert bench.fitted_slope(rows, "t") == pytest.approx(1.0)
    assert bench.fitted_slope(rows, "q") == pytest.approx(2.0)
    assert bench.fitted_slope(rows[:1], "t") is None


def test_cli_bench_json(monkeypatch, capsys, tmp_path):
    monkeypatch.setitem(bench.MODES, "quick", bench.TINY)
    out = tmp_path / "bench.json"
    assert bench_main(["--quick", "--json", "--output", str(out)]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["mode"] == "quick" and json.loads(out.read_text())["mode"] == "quick"


def test_cli_bench_rejects_unknown_options(capsys):
    assert bench_main(["--fast"]) == 2
    assert "flexarm: error:" in capsys.readouterr().err


def test_tiny_run_records_blas_threads_and_every_target(tiny):
    """The BLAS libraries with their default and in-flexarm thread counts (1: threadpoolctl
    inside the solves), both single solves, and one row per target of issue 13."""
    blas = tiny["machine"]["blas"]
    assert blas and all(b["threads_in_flexarm"] == 1 for b in blas)
    assert tiny["single_solve_9"]["nodes"] == 9 and tiny["single_solve"]["nodes"] == 21
    names = [t["name"] for t in tiny["targets"]]
    assert any("21-node" in n for n in names) and any(
        "configs" in t["target"] for t in tiny["targets"]
    )
    equal = next(t for t in tiny["targets"] if "equals fa.modal" in t["name"])
    assert equal["met"] is True  # not a timing: the sweep's agreement with fa.modal
    assert "targets (issue 13)" in bench.format_table(tiny)
