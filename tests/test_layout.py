"""The package's shape: imports run one way, `flexarm.<name>` is always the submodule, modules
stay small."""

import importlib
import pkgutil
import shutil
import subprocess
import sys
import types
from pathlib import Path

import pytest

import flexarm as fa

PACKAGE = Path(fa.__file__).parent
#: A module past this many lines holds more than one concept (design notes: "about 400").
MAX_LINES = 420


def submodules():
    return [m.name for m in pkgutil.walk_packages(fa.__path__, "flexarm.")]


def test_import_layers_contract_holds():
    """The layers of pyproject.toml's import-linter contract: no module imports a layer above
    its own, not even inside a function."""
    exe = shutil.which("lint-imports", path=str(Path(sys.executable).parent))
    if exe is None:
        pytest.skip("import-linter is not installed (pip install -r environment.txt)")
    out = subprocess.run([exe], cwd=PACKAGE.parent, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout[-3000:]


@pytest.mark.parametrize("name", submodules())
def test_every_submodule_is_reachable_as_itself(name):
    """No public function shadows a module: ``flexarm.a.b`` is the module a/b.py, and
    ``mock.patch("flexarm.a.b.X")`` patches it."""
    module = importlib.import_module(name)
    parent, _, last = name.rpartition(".")
    assert isinstance(getattr(importlib.import_module(parent), last), types.ModuleType)
    assert getattr(importlib.import_module(parent), last) is module


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: p.name)
def test_modules_are_short(path):
    n = len(path.read_text().splitlines())
    assert n <= MAX_LINES, f"{path.relative_to(PACKAGE)} has {n} lines: split it by concept"


def test_modal_and_sweep_are_functions_of_the_api():
    assert callable(fa.modal) and callable(fa.sweep)
    assert not hasattr(fa.modal, "__path__")
