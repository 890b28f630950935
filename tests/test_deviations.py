"""``trisearch deviations``: the deviation table on a tiny run count (issue 10)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from trisearch.cli.deviations import CONFIGS, _relative, _stats, summarise
from trisearch.cli.main import main

pytestmark = pytest.mark.spec("§4.2")


def test_tiny_table_is_the_commands_output(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "dev"
    rc = main(["deviations", "--runs", "2", "--robots", "3", "--situations", "2",
               "--out", str(out)])
    printed = capsys.readouterr().out
    assert rc == 0
    data = json.loads(out.with_suffix(".json").read_text())
    md = out.with_suffix(".md").read_text()
    assert data["generator"] == "trisearch deviations" and data["runs"] == 2
    cells = data["cells"]
    assert [c["config"] for c in cells] == [c.label for c in CONFIGS]
    assert all(c["n"] == 2 and c["situation"] == 2 and c["robots"] == 3 for c in cells)
    assert "relative_loops" not in cells[0] and all("relative_loops" in c for c in cells[1:])
    for c in cells:  # every mean printed in the Markdown is the JSON's, to one decimal
        assert f"{c['loops']['mean']:.1f}" in md
        lo, hi = c["loops"]["ci"]
        assert lo <= c["loops"]["mean"] <= hi
    assert md in printed
    # rerun over our own files: allowed; over a file we did not write: refused, exit 2
    assert main(["deviations", "--runs", "2", "--robots", "3", "--situations", "2",
                 "--out", str(out)]) == 0
    foreign = tmp_path / "mine"
    foreign.with_suffix(".md").write_text("my notes\n")
    assert main(["deviations", "--runs", "2", "--robots", "3", "--out", str(foreign)]) == 2
    assert foreign.with_suffix(".md").read_text() == "my notes\n"
    assert not foreign.with_suffix(".json").exists()


@pytest.mark.parametrize("argv", [["--runs", "1"], ["--jobs", "0"], ["--robots", "x"],
                                  ["--situations", "3"], ["--robots", "0"]])
def test_bad_arguments_exit_2(argv: list[str], tmp_path: Path,
                              capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["deviations", *argv, "--out", str(tmp_path / "d")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_relative_difference_and_interval() -> None:
    a, b = _stats([10.0, 12.0, 14.0]), _stats([15.0, 18.0, 21.0])
    rel = _relative(a, b)
    assert rel["value"] == pytest.approx(0.5)
    lo, hi = rel["ci"]
    assert lo < 0.5 < hi
    se = 1.5 * math.sqrt((a["se"] / 12) ** 2 + (b["se"] / 18) ** 2)
    assert hi - lo == pytest.approx(2 * 1.96 * se)


def test_summary_groups_by_cell_and_baseline() -> None:
    rows = [("s3", 3, 1, 10, 1.0, True), ("s3", 3, 1, 12, 1.2, True),
            ("s3-replan", 3, 1, 20, 2.0, True), ("s3-replan", 3, 1, 24, 2.4, False)]
    s = summarise(rows)
    assert [e["config"] for e in s] == ["s3", "s3-replan"]
    assert s[1]["relative_loops"]["value"] == pytest.approx(1.0)
    assert s[1]["unterminated"] == 1 and s[0]["unterminated"] == 0


def test_a_hostile_map_name_stays_one_code_span() -> None:
    """A backtick or markup in a map name or command cannot break out of its code span."""
    from markdown_it import MarkdownIt

    from trisearch.cli.deviations import markdown

    name = "a`b</script><script>alert(1)</script>"
    text = markdown([], {"map": name, "runs": 2, "seconds": 1.0, "jobs": 1, "engine": "kernel",
                         "command": "trisearch deviations --map `x`"})
    html = MarkdownIt().render(text)
    assert "<script>" not in html and "&lt;script&gt;" in html
    tokens = [t for t in MarkdownIt().parseInline(text.splitlines()[3])[0].children
              if t.type == "code_inline"]
    assert [t.content for t in tokens] == [name, "trisearch deviations --map `x`"]
