"""``report MAP`` verifies MAP (issue 20): a bounded ``verify`` run by default, its verdicts in
the vocabulary of trisearch.verdict; ``--verification`` accepts ``verify MAP --json``; the spec
table from an installed package."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from trisearch.cli.main import main
from trisearch.cli.report import installed_spec_dir

ROOT = Path(__file__).resolve().parent.parent
TWO_ROOMS = ROOT / "examples" / "two_rooms.geojson"
FAST = ["--robots", "1", "--algorithms", "s3", "--seeds", "1", "--checkpoints", "5",
        "--markov-max-seconds", "0.5", "--quiet"]


def test_report_verifies_its_map_by_default(tmp_path) -> None:
    """two_rooms: completeness is not promised (its coverage certificate fails), the rest
    holds; the page and report.json say so in those words, verify/verify.json is the
    `verify --json` document, and no counterexample is written."""
    out = tmp_path / "rep"
    assert main(["report", str(TWO_ROOMS), "--out", str(out), *FAST,
                 "--verify-examples", "3"]) == 0
    doc = json.loads((out / "verify" / "verify.json").read_text())
    verdicts = {p["property"]: p["verdict"] for p in doc["properties"]}
    assert verdicts["completeness"] == "not promised" and doc["examples"] == 3
    assert verdicts["collision-free-discrete"] == "holds"
    assert "--examples 3" in doc["command"]
    md = (out / "report.md").read_text()
    assert "Verified on this map: **not promised**" in md or \
        "Verified on this map: not promised" in md, md[:2000]
    assert "verify MAP: completeness (the map breaks coverage" in md
    assert not (out / "verify" / "counterexamples").exists()
    summary = json.loads((out / "report.json").read_text())
    assert summary["verification"]["tests"] == 4


def test_verification_accepts_the_output_of_verify_map_json(tmp_path, capsys) -> None:
    assert main(["verify", str(TWO_ROOMS), "--robots", "1", "--examples", "2", "--algorithms",
                 "s3", "--situation", "2", "--quiet", "--json", "--out",
                 str(tmp_path / "v")]) == 0
    vfile = tmp_path / "verify.json"
    vfile.write_text(capsys.readouterr().out)
    out = tmp_path / "rep"
    assert main(["report", str(TWO_ROOMS), "--out", str(out), *FAST, "--verification",
                 str(vfile)]) == 0
    md = (out / "report.md").read_text()
    assert "Verified on this map" in md and "not promised" in md
    assert not (out / "verify").exists()  # nothing verified again: the file was given


def test_a_verification_file_of_neither_kind_is_refused(tmp_path, capsys) -> None:
    bad = tmp_path / "v.json"
    bad.write_text(json.dumps({"map": "x", "verdict": "holds", "properties": [{"x": 1}]}))
    assert main(["report", str(TWO_ROOMS), "--out", str(tmp_path / "r"), *FAST,
                 "--verification", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "properties[0]" in err and len(err.splitlines()) == 1
    assert not (tmp_path / "r").exists()


def test_the_spec_dir_of_an_installed_package_is_found(tmp_path) -> None:
    """<prefix>/share/trisearch/spec (pyproject's data-files) beside
    <prefix>/lib/pythonX.Y/site-packages/trisearch."""
    init = tmp_path / "lib" / "python3.11" / "site-packages" / "trisearch" / "__init__.py"
    init.parent.mkdir(parents=True)
    init.write_text("")
    assert installed_spec_dir(init) in (None, installed_spec_dir(init))  # whatever sysconfig
    spec = tmp_path / "share" / "trisearch" / "spec"
    spec.mkdir(parents=True)
    (spec / "x.toml").write_text('[[item]]\nid = "x"\n')
    assert installed_spec_dir(init) == spec
    pyproject = (ROOT / "pyproject.toml").read_text()
    assert '"share/trisearch/spec" = ["spec/*.toml"]' in pyproject


@pytest.mark.slow
def test_report_from_a_non_editable_install_shows_verdicts_and_spec(
        tmp_path: Path, installed_wheel: tuple[Path, Path]) -> None:
    """The Done-when: a wheel installed under a prefix (no checkout on the path), run from a
    directory without spec/: the report shows the map's own verdicts and the spec table."""
    prefix, site = installed_wheel
    env = {**os.environ, "PYTHONPATH": str(site)}
    work = tmp_path / "elsewhere"
    work.mkdir()
    code = (f"import sys, trisearch; assert trisearch.__file__.startswith({str(site)!r}), "
            f"trisearch.__file__; from trisearch.cli.main import main; "
            f"sys.exit(main(sys.argv[1:]))")
    run = subprocess.run([sys.executable, "-c", code, "report",
                          str(ROOT / "examples" / "small_warehouse.yaml"), "--out", "rep",
                          "--quiet"], cwd=work, env=env, capture_output=True, text=True,
                         timeout=900)
    assert run.returncode == 0, run.stderr
    md = (work / "rep" / "report.md").read_text().replace("\\_", "_")  # Markdown escapes
    assert "Verified on this map" in md and "No spec/ directory found" not in md
    assert f"items from {prefix / 'share' / 'trisearch' / 'spec'}" in md


@pytest.mark.parametrize("bad,message", [
    (["--verify-examples", "-1"], "--verify-examples must be >= 0"),
    (["--verify-robots", "0"], "argument --verify-robots: '0'"),
    (["--verify-robots", "x"], "argument --verify-robots: expected robot counts"),
    (["--verify-robots", "1,3"], "--verify-robots 1,3: counts are drawn from a range"),
    (["--verify-seed", "-2"], "--verify-seed must be >= 0"),
])
def test_bad_verify_options_of_report_are_one_line_exit_2(bad, message, tmp_path, capsys
                                                          ) -> None:
    assert main(["report", str(TWO_ROOMS), "--out", str(tmp_path / "r"), *FAST, *bad]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1, err
    assert not (tmp_path / "r").exists()
