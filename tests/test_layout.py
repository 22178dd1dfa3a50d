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


def _flexarm_imports(path: Path, root: Path = PACKAGE.parent) -> set[str]:
    """Every flexarm module a file imports, at the top or inside a function (absolute names)."""
    import ast

    package = ".".join(path.relative_to(root).with_suffix("").parts)
    if path.name != "__init__.py":
        package = package.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("flexarm")}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1] + ([base] if base else []))
            if base.startswith("flexarm"):
                found |= {base} | {f"{base}.{a.name}" for a in node.names}
    return found


LIBRARY = sorted(p for p in PACKAGE.rglob("*.py") if "study" not in p.relative_to(PACKAGE).parts)


@pytest.mark.parametrize("path", LIBRARY, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_the_library_never_imports_the_study(path):
    """The study (flexarm.study) imports the library; no library module imports the study,
    not even inside a function (a stricter reading than the import-linter contract's)."""
    upward = sorted(m for m in _flexarm_imports(path) if m.startswith("flexarm.study"))
    assert not upward, f"{path.relative_to(PACKAGE)} imports {upward}"


def test_the_import_scan_sees_a_study_import(tmp_path):
    """The scan above can fail: it finds relative and function-level imports of the study."""
    probe = tmp_path / "flexarm" / "probe.py"
    probe.parent.mkdir()
    probe.write_text("import numpy\n\n\ndef f():\n    from .study import claims\n")
    assert "flexarm.study.claims" in _flexarm_imports(probe, root=tmp_path)
