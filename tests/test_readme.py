"""The README's Python session runs as printed (its outputs are compared, so every number it
shows is asserted), and its generated blocks equal the saved results."""

import doctest
import re
from pathlib import Path

from flexarm.study.readme import readme_blocks, sync_readme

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


def test_every_generated_block_equals_its_saved_result():
    blocks = readme_blocks(README)
    assert "table2" in blocks
    for name, quoted in blocks.items():
        saved = ROOT / "data" / "results" / f"{name}.md"
        assert saved.exists(), f"README block {name!r} has no data/results/{name}.md"
        assert quoted == saved.read_text().strip(), f"README block {name!r} is stale"


def test_sync_readme_fills_a_block_from_its_file(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("a\n<!-- table2 -->\nold\n<!-- /table2 -->\nb\n")
    assert sync_readme(readme) == ["table2"]
    assert readme_blocks(readme.read_text())["table2"] == (
        (ROOT / "data" / "results" / "table2.md").read_text().strip()
    )
    assert sync_readme(readme) == []
