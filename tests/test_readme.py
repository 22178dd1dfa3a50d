"""The README's Python example runs as printed, and its Table II matches notebook 04's output."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def test_python_example_runs():
    blocks = re.findall(r"```python\n(.*?)```", README, flags=re.S)
    assert blocks
    for block in blocks:
        exec(compile(block, "README.md", "exec"), {})


def test_table2_in_readme_is_the_one_notebook_04_writes():
    quoted = README.split("<!-- table2 -->\n")[1].split("<!-- /table2 -->")[0].strip()
    assert quoted == (ROOT / "data" / "results" / "table2.md").read_text().strip()
