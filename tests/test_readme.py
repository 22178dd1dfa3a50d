"""The README's Python session runs as printed (its outputs are compared, so every number it
shows is asserted), and its generated blocks equal the saved results."""

import doctest
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def test_python_session_prints_what_the_readme_says():
    blocks = re.findall(r"```pycon\n(.*?)```", README, flags=re.S)
    assert blocks
    parser, runner = doctest.DocTestParser(), doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    for k, block in enumerate(blocks):
        test = parser.get_doctest(block, {}, f"README block {k + 1}", "README.md", 0)
        assert test.examples
        report: list[str] = []
        result = runner.run(test, out=report.append)
        assert result.failed == 0, "".join(report)


def test_table2_in_readme_is_the_one_notebook_04_writes():
    quoted = README.split("<!-- table2 -->\n")[1].split("<!-- /table2 -->")[0].strip()
    assert quoted == (ROOT / "data" / "results" / "table2.md").read_text().strip()
