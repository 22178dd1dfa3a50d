"""Committed notebook outputs hold nothing that differs between machines: nbval compares them
on a fresh clone elsewhere, so a repository path, a home directory or a memory address in an
output would fail there and pass here."""

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))
#: What varies with the machine or the run (the sanitizers of nbval_sanitize.cfg aside).
MACHINE_DEPENDENT = re.compile(
    "|".join([re.escape(str(ROOT)), r"PosixPath\(", r"/home/", r"/root/", r"/tmp/", r"\.stage-"])
)


def _outputs(path: Path):
    for k, cell in enumerate(json.loads(path.read_text())["cells"]):
        for output in cell.get("outputs", []):
            texts = [output.get("text", "")]
            texts += [v for m, v in output.get("data", {}).items() if m.startswith("text/")]
            for text in texts:
                yield k, "".join(text) if isinstance(text, list) else text


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_outputs_hold_no_machine_dependent_text(path):
    found = [
        (k, m.group()) for k, text in _outputs(path) for m in MACHINE_DEPENDENT.finditer(text)
    ]
    assert not found, f"{path.name}: machine-dependent output in cells {found}"


def test_every_numbered_notebook_is_checked():
    assert len(NOTEBOOKS) >= 14
