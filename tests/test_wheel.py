"""The built wheel carries its data: installed outside the checkout, it runs the CLI and reads
Table I (the regression of the architecture issue: `FileNotFoundError: Table I file not found`)."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """flexarm built as a wheel (no build isolation: the pinned setuptools of the venv) and
    installed into a bare folder; returns (wheel, folder)."""
    dist = tmp_path_factory.mktemp("dist")
    build = [sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "--no-build-isolation"]
    subprocess.run([*build, "-q", "-w", str(dist)], check=True, capture_output=True)
    (wheel,) = dist.glob("flexarm-*.whl")
    target = tmp_path_factory.mktemp("site")
    install = [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target"]
    subprocess.run([*install, str(target), str(wheel)], check=True, capture_output=True)
    return wheel, target


def run_outside(target, cwd, *args):
    """Run the venv's Python from ``cwd`` with only the installed copy of flexarm importable."""
    env = {**os.environ, "PYTHONPATH": str(target)}
    return subprocess.run(
        [sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=120
    )


def test_wheel_ships_the_tables(installed):
    wheel, _ = installed
    names = zipfile.ZipFile(wheel).namelist()
    assert "flexarm/data/table1_properties.csv" in names
    assert "flexarm/data/paper_table2.csv" in names
    assert not [n for n in names if n.startswith(("tests/", "notebooks/", "data/"))]


def test_installed_wheel_runs_from_another_directory(installed, tmp_path):
    _, target = installed
    code = (
        "import flexarm as fa, pathlib;"
        "print(pathlib.Path(fa.__file__).parent.parent);"
        "print(fa.paper_manipulator().total_mass);"
        "from flexarm.study.paper.table2 import read_paper_table2;"
        "print(read_paper_table2().loc[1].tolist())"
    )
    out = run_outside(target, tmp_path, "-c", code)
    assert out.returncode == 0, out.stderr
    where, mass, table2 = out.stdout.splitlines()
    assert Path(where) == target  # the installed copy, not the checkout
    assert float(mass) == pytest.approx(6.504)
    assert table2 == "[15.49, 15.15, 14.03]"
    cli = run_outside(target, tmp_path, "-m", "flexarm", "modal", "--nodes", "21")
    assert cli.returncode == 0, cli.stderr
    assert "39.2578" in cli.stdout
