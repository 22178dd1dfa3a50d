"""Every number in a notebook's prose is on its page (issue 23): each number of a Markdown cell
appears in that notebook's outputs (text/plain or stream text, compared at the digits the prose
prints) or is one of a short list of inputs that are not results. A sentence that quotes a
number no cell prints is either stale or unchecked."""

import json
import math
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]*_*.ipynb"))

#: Numbers that name something rather than measure it, recognised by the word before them:
#: equations, figures, tables, sections, notebooks, issues, references, theorems, modes, arms,
#: nodes, elements and the like (a mode number or "Figure 9" is not a result).
NAMING = re.compile(
    r"(?:Eqs?\.|Equations?|[Ff]igures?|Figs?\.|Tables?|Sections?|notebooks?|Notebooks?|issues?|"
    r"modes?|Modes?|arms?|nodes?|node|cells?|parts?|Part|rows?|columns?|steps?|v|version|"
    r"Theorems?|Thm\.)"
    r"\s*(?:\(?[a-z]\)?\s*)?$"
)
#: Inputs of the study that are not computed results, each with why it is exempt:
EXEMPT = {
    # Table I of the paper (the robot's data): 1 m arms, E = 70 GPa, rho = 2700 kg/m^3, the
    # 0.04 m x 0.03 m section, theta1 = 45 deg, theta2 = -15 deg; and 2 m, the two arms' length
    "1", "70", "2700", "0.04", "0.03", "45", "-15", "2",
    # Table II of the paper as printed (rad/s): what the study compares with, not a result
    "15.49", "15.48", "15.47", "15.15", "7.49", "7.07", "14.03", "7.74", "7.10", "7.1",
    # full angles of the sweeps' ranges (deg) and the percent base of a ratio
    "90", "180", "-180", "270", "360", "100",
    # the 10 % drawing scale of the mode figures (an input of study.plotting.mode_figure)
    "10",
}  # fmt: skip
#: Years (citations): four digits from 1900 to 2099.
YEAR = re.compile(r"^(19|20)\d\d$")

#: Parts of the Markdown that are not prose: display equations (their constants and tags),
#: code spans, links' targets, images, HTML, the notebook number of a heading, the number of
#: an enumerated point (``**4. Refinement ...``, ``4. ...``).
NOT_PROSE = re.compile(
    r"\$\$.*?\$\$|`[^`]*`|\]\([^)]*\)|!\[[^\]]*\]|<[^>]+>|https?://\S+|^# \d+\w*"
    r"|^(?:\*\*)?\d+\.(?=\s)",
    re.DOTALL | re.MULTILINE,
)
#: A mesh named by its size (the 9-node model, 4 elements per arm): an input, not a result.
MESH = re.compile(r"^(?:-node|‑node| nodes?\b| elements?\b| el/arm|-element)")
#: LaTeX powers of ten, 2\times10^{-6} or 10^{-8}, rewritten as 2e-6 and 1e-8 first.
LATEX_POWER = re.compile(r"(?:(\d+(?:\.\d+)?)\s*\\times\s*)?10\^\{?(-?\d+)\}?")
NUMBER = re.compile(r"(?<![\w.^_{\\])[-−]?\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\w^])")


def _text(source) -> str:
    return "".join(source) if isinstance(source, list) else source


def prose_numbers(markdown: str) -> list[tuple[str, str]]:
    """The numbers of ``markdown`` that are not names (``(number, context)``)."""
    text = NOT_PROSE.sub(" ", markdown)
    text = LATEX_POWER.sub(lambda m: f"{m[1] or '1'}e{m[2]}", text)
    text = re.sub(r"(\d) (\d{3})", r"\1\2", text)  # 1 500 words
    found = []
    for m in NUMBER.finditer(text):
        before = text[max(0, m.start() - 40) : m.start()]
        if (
            NAMING.search(before.rstrip("–- ,and"))
            or re.search(r"[–-]\s*$", before)
            and (NAMING.search(re.sub(r"[\d.]+\s*[–-]\s*$", "", before).rstrip()))
        ):
            continue
        if MESH.match(text[m.end() :]):
            continue
        found.append((m[0].replace("−", "-"), text[max(0, m.start() - 30) : m.end() + 10]))
    return found


def output_numbers(nb: dict) -> list[float]:
    """Every number printed by the notebook's cells."""
    values = []
    for cell in nb["cells"]:
        for output in cell.get("outputs", []):
            texts = [_text(output.get("text", ""))]
            texts.append(_text(output.get("data", {}).get("text/plain", "")))
            for text in texts:
                for m in re.finditer(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?", text):
                    values.append(float(m[0]))
    return values


def shown_as(value: float, written: str) -> bool:
    """``value`` printed at the digits of ``written`` gives ``written`` (or its percentage)."""
    target = float(written)
    if "e" in written:
        digits = len(written.split("e")[0].replace("-", "").replace(".", ""))
        return any(
            f"{v:.{digits - 1}e}" == f"{target:.{digits - 1}e}" for v in (value, 100 * value)
        )
    decimals = len(written.split(".")[1]) if "." in written else 0
    return any(
        math.isclose(round(v, decimals), target, abs_tol=0.5 * 10**-decimals * 1e-6)
        for v in (value, abs(value), 100 * value, 100 * abs(value))
    )


def unmatched(path: Path) -> list[tuple[int, str, str]]:
    nb = json.loads(path.read_text())
    printed = output_numbers(nb)
    missing = []
    for k, cell in enumerate(nb["cells"]):
        if cell["cell_type"] != "markdown":
            continue
        for written, context in prose_numbers(_text(cell["source"])):
            bare = written.lstrip("-")
            if written in EXEMPT or bare in EXEMPT or YEAR.match(bare):
                continue
            if not any(shown_as(v, written) for v in printed):
                missing.append((k, written, context.replace("\n", " ")))
    return missing


def test_prose_numbers_are_found_or_named():
    found = prose_numbers(
        "# 04 · omega1 = 39.26 rad/s (Eq. 16–22, Figure 9, notebook 08a) on 9 nodes, to "
        "$2\\times10^{-6}$; $$\\omega = 1.875^2 \\qquad (12)$$"
    )
    assert [n for n, _ in found] == ["39.26", "2e-6"]
    points = prose_numbers("**4. Refinement** of 0.25 m\n5. in the figures 6–8 of 1.5 m")
    assert [n for n, _ in points] == ["0.25", "1.5"]


def test_shown_as_compares_at_the_written_digits():
    assert shown_as(0.0593, "0.06") and shown_as(5.93e-4, "0.06") and shown_as(1.96e-6, "2e-6")
    assert not shown_as(0.0651, "0.06") and not shown_as(3e-6, "2e-6")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_prose_number_is_printed_by_the_notebook(path):
    missing = unmatched(path)
    shown = "\n".join(f"  cell {k}: {n!r} in ...{c}..." for k, n, c in missing)
    assert not missing, f"{path.name}: numbers in the prose that no output prints:\n{shown}"
