"""The README's generated blocks: written to ``data/results/<name>.md`` by the notebooks and
synced into README.md by ``tools/reproduce.py``; the short number forms they use."""

from __future__ import annotations

import re
from pathlib import Path

from flexarm.study.outputs import RESULTS, ROOT

#: ``<!-- name -->`` ... ``<!-- /name -->``: a README block generated from data/results/<name>.md.
BLOCK = re.compile(r"<!-- ([a-z0-9_]+) -->\n(.*?)<!-- /\1 -->", flags=re.S)


def write_block(name: str, text: str) -> Path:
    """Write the README block ``name`` to ``data/results/<name>.md`` (see :func:`sync_readme`)."""
    path = RESULTS / f"{name}.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text.strip() + "\n")
    return path


def readme_blocks(text: str) -> dict[str, str]:
    """The generated blocks of a README text, by name (their content, stripped)."""
    return {m.group(1): m.group(2).strip() for m in BLOCK.finditer(text)}


def sync_readme(path: Path | None = None) -> list[str]:
    """Replace every generated block of the README by its ``data/results/<name>.md``.

    Returns the names of the blocks that changed; a block without its file raises
    FileNotFoundError naming it.
    """
    path = ROOT / "README.md" if path is None else path
    text = path.read_text()
    changed = []

    def fill(match):
        name = match.group(1)
        source = RESULTS / f"{name}.md"
        if not source.exists():
            raise FileNotFoundError(f"README block {name!r} has no data/results/{name}.md")
        new = source.read_text().strip()
        if new != match.group(2).strip():
            changed.append(name)
        return f"<!-- {name} -->\n{new}\n<!-- /{name} -->"

    new_text = BLOCK.sub(fill, text)
    if new_text != text:
        path.write_text(new_text)
    return changed


def sci(value: float, digits: int = 0) -> str:
    """A number in the README's short scientific form: ``5e-8``, ``3.0e-4`` (no zero padding
    of the exponent, no plus sign).

    >>> sci(5.3e-08), sci(2.96e-4, 1), sci(-1.2e3)
    ('5e-8', '3.0e-4', '-1e3')
    """
    mantissa, exponent = f"{value:.{digits}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def paragraph(text: str, width: int = 96, indent: str = "") -> str:
    """``text`` wrapped to ``width`` columns for a README block (``indent`` on continuation
    lines, e.g. two spaces in a list item)."""
    import textwrap

    return textwrap.fill(" ".join(text.split()), width, subsequent_indent=indent)


__all__ = [
    "BLOCK",
    "paragraph",
    "readme_blocks",
    "sci",
    "sync_readme",
    "write_block",
]
