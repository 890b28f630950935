"""``report MAP``: the guarantees table (``trisearch smc`` per configuration, issue 24), and the
command it names gives the same numbers.

spec: SMC.report
"""

from __future__ import annotations

import html as html_lib
import json
import shlex
from pathlib import Path

import pytest

from trisearch.cli.main import main

pytestmark = pytest.mark.spec("SMC.report")


def test_the_report_states_a_guarantee_per_configuration(tmp_path: Path, capsys) -> None:  # type: ignore
    from test_report import small_report

    out = small_report(tmp_path, failing=False)  # paper-fig1, S3 with 2 robots, situation I
    [g] = json.loads((out / "report.json").read_text())["guarantees"]
    assert (g["algorithm"], g["robots"]) == ("s3", 2)
    assert g["property"].startswith('P>=0.9 [F<=') and g["verdict"] == "holds"
    lo, hi = g["interval"]
    assert lo <= g["estimate"] <= hi and g["runs"] > 0
    html = (out / "index.html").read_text(encoding="utf-8")
    md = (out / "report.md").read_text(encoding="utf-8")
    assert ">Statistical guarantees</h3>" in html and "### Statistical guarantees" in md
    assert any(html_lib.escape(g["property"], quote=q) in html for q in (True, False))
    capsys.readouterr()
    argv = shlex.split(g["command"])
    assert argv[:2] == ["trisearch", "smc"]
    assert main([*argv[1:], "--json", "--quiet"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert (again["verdict"], again["estimate"], again["interval"], again["runs"]) == \
        (g["verdict"], g["estimate"], g["interval"], g["runs"])
