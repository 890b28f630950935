"""Issue 25 (and two leftovers of issue 23): what the shared options promise beyond parsing.

``report --force`` refuses a foreign report.md before any work; the trace writer uses a
unique temporary file; ``--out A/B`` creates ``A``; ``params`` cites only the paper's
sections or our assumptions; ``paper`` re-emits its CHANGES.md; the closest-approach line says
whether the discs overlapped; a usage error is one line with the fix.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from trisearch.cli.main import main
from trisearch.errors import InputError

ROOT = Path(__file__).resolve().parent.parent


def _err_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err


@pytest.mark.parametrize("name", ["report.md", "index.html", "report.json", "images/x.png"])
def test_report_force_refuses_a_foreign_file_it_writes_before_any_work(
        name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "rep"
    (out / Path(name).parent).mkdir(parents=True, exist_ok=True)
    (out / name).write_text("mine")

    def no_work(*a: object, **k: object) -> None:
        raise AssertionError("the map was loaded: work began before the refusal")

    monkeypatch.setattr("trisearch.cli.report.map_from_args", no_work)
    code = main(["report", "--builtin", "paper-fig1", "--out", str(out), "--force",
                 "--quiet"])
    line = _err_line(capsys)
    assert code == 2 and name in line and "even with --force" in line
    assert (out / name).read_text() == "mine"
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]


def test_report_force_still_writes_beside_other_foreign_files(tmp_path: Path) -> None:
    from trisearch.io import prepare_out_dir
    from trisearch.report.build import REPORT_FILES

    out = tmp_path / "rep"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(InputError, match="--force"):
        prepare_out_dir(out, flag="--out", reserved=REPORT_FILES)
    assert prepare_out_dir(out, flag="--out", force=True, reserved=REPORT_FILES) == out


def test_the_trace_writer_uses_a_unique_temporary_file(tmp_path: Path) -> None:
    """The old fixed name ``.NAME.tmp`` is someone's directory here: the write still works
    and leaves it alone (and two writers never share a temporary file)."""
    from trisearch.algorithm.trace import write_lines

    target = tmp_path / "run.jsonl"
    blocker = tmp_path / ".run.jsonl.tmp"
    blocker.mkdir()
    (blocker / "keep").write_text("mine")
    write_lines(['{"a": 1}'], target)
    write_lines(['{"a": 2}'], target)
    assert target.read_text() == '{"a": 2}\n'
    assert (blocker / "keep").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == [".run.jsonl.tmp", "run.jsonl"]
    assert target.stat().st_mode & 0o044  # readable like any output, not mkstemp's 0600


def test_out_creates_missing_parents_for_verify(tmp_path: Path) -> None:
    from trisearch.verify.output import prepare

    out = tmp_path / "a" / "b" / "verify"
    prepare(out)
    assert out.parent.is_dir()


def test_deviations_out_creates_its_parents(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    prefix = tmp_path / "a" / "b" / "dev"
    assert main(["deviations", "--runs", "2", "--robots", "1", "--situation", "2",
                 "--out", str(prefix), "--quiet"]) == 0, capsys.readouterr().err
    assert prefix.with_suffix(".md").is_file() and prefix.with_suffix(".json").is_file()


def test_out_under_a_file_is_one_line(tmp_path: Path) -> None:
    from trisearch.io import prepare_out_dir

    (tmp_path / "f").write_text("x")
    with pytest.raises(InputError, match="not a directory"):
        prepare_out_dir(tmp_path / "f" / "a" / "b", flag="--out")


def test_params_cites_only_the_paper_spec_or_our_assumptions(capsys: pytest.CaptureFixture[str]
                                                             ) -> None:
    from trisearch.params import PARAM_SOURCES

    for name, source in PARAM_SOURCES.items():
        assert source.startswith(("the paper's", "our assumption", "spec/")), (name, source)
    assert main(["params", "--json"]) == 0
    text = capsys.readouterr().out
    assert "PAPER-NOTES" not in text and json.loads(text)


def test_paper_re_emits_its_changes_section(tmp_path: Path) -> None:
    from trisearch.cli.paper import CHANGES, _append_changes

    readme = tmp_path / "README.md"
    readme.write_text("# generated\n")
    _append_changes(tmp_path / CHANGES, readme)  # none: nothing added
    assert readme.read_text() == "# generated\n"
    (tmp_path / CHANGES).write_text("## What changed\n\nthis\n")
    _append_changes(tmp_path / CHANGES, readme)
    assert readme.read_text() == "# generated\n\n## What changed\n\nthis\n"


def test_the_committed_paper_readme_can_be_regenerated_and_keeps_its_changes() -> None:
    """reports/paper/README.md is exactly what ``paper`` wrote (its ledger digest holds, so
    ``paper --force`` may replace it) and the hand-written "what changed" section is the
    source CHANGES.md beside it, which the next ``paper --force`` re-emits."""
    import hashlib

    paper = ROOT / "reports" / "paper"
    ledger = json.loads((paper / ".trisearch-files").read_text())["files"]
    assert hashlib.sha256((paper / "README.md").read_bytes()).hexdigest() == ledger["README.md"]
    assert "CHANGES.md" not in ledger
    assert (paper / "CHANGES.md").read_text().startswith("## What changed")


def test_paper_force_writes_the_changes_into_its_readme(tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]
                                                        ) -> None:
    out = tmp_path / "paper"
    out.mkdir()
    (out / "CHANGES.md").write_text("## What changed\n\nwritten by hand\n")
    assert main(["paper", "--runs", "1", "--robots", "1", "--out", str(out), "--force",
                 "--quiet"]) == 0
    assert (out / "README.md").read_text().endswith("\n## What changed\n\nwritten by hand\n")
    assert (out / "CHANGES.md").read_text() == "## What changed\n\nwritten by hand\n"


def test_closest_approach_says_whether_the_discs_overlapped(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "--builtin", "paper-fig1", "--robots", "2", "--quiet"]) == 0
    line = next(ln for ln in capsys.readouterr().out.splitlines() if "closest" in ln)
    assert "never overlapped" in line and "overlap below" not in line
    assert main(["run", "--builtin", "paper-fig1", "--robots", "7", "--seed", "3", "--r-rob",
                 "0.45", "--r-safe", "0.5", "--r-st", "1.5", "--r-so", "1.5", "--quiet"]) == 0
    line = next(ln for ln in capsys.readouterr().out.splitlines() if "closest" in ln)
    assert "OVERLAPPED" in line


def test_check_help_names_only_files_that_exist(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["check", "--help"])
    out = capsys.readouterr().out
    for word in out.split():
        if word.startswith("examples/"):
            assert (ROOT / word).exists(), word
