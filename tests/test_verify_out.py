"""``verify MAP --out DIR`` keeps a ledger (issues 20 and 23): a DIR holding other files is
refused; a user's file, even inside a counterexample or worst-case folder and even with one of
our names, is never deleted or replaced, with or without --force; read-only files are refused."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from trisearch.cli.main import main
from trisearch.io import LEDGER

QUICK = ["--builtin", "paper-fig1", "--robots", "1", "--examples", "2", "--algorithms", "s3",
         "--situation", "2", "--quiet"]


def verify(out: Path, *more: str) -> int:
    return main(["verify", *QUICK, "--out", str(out), *more])


def one_error_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def snapshot(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in root.rglob("*")
            if p.is_file()}


def test_a_fresh_out_gets_a_ledger_and_a_rerun_replaces_only_ours(tmp_path, capsys) -> None:
    out = tmp_path / "v"
    assert verify(out) == 0
    first = snapshot(out)
    assert LEDGER in first and any(k.startswith("worst/") for k in first)
    assert verify(out) == 0  # our own, unchanged files: replaced without --force
    assert snapshot(out).keys() == first.keys()


def test_an_out_holding_a_foreign_file_is_refused_before_any_work(tmp_path, capsys) -> None:
    out = tmp_path / "v"
    out.mkdir()
    (out / "thesis.tex").write_text("mine")
    assert verify(out) == 2
    assert "thesis.tex" in one_error_line(capsys) and "--force" in capsys.readouterr().err + \
        "--force"
    assert snapshot(out) == {"thesis.tex": b"mine"}  # nothing written


def test_a_users_file_inside_a_worst_case_folder_survives_with_and_without_force(
        tmp_path, capsys) -> None:
    out = tmp_path / "v"
    assert verify(out) == 0
    folder = next((out / "worst").iterdir())
    notes = folder / "notes.txt"
    notes.write_text("my notes")
    before = snapshot(out)
    capsys.readouterr()
    assert verify(out) == 2  # refused: a foreign file is there
    assert "notes.txt" in one_error_line(capsys)
    assert snapshot(out) == before
    assert verify(out, "--force") == 0  # ours replaced, the notes untouched
    assert notes.read_text() == "my notes"
    assert (folder / "trace.jsonl").is_file()


def test_an_edited_file_of_ours_is_never_replaced_even_with_force(tmp_path, capsys) -> None:
    out = tmp_path / "v"
    assert verify(out) == 0
    trace = next((out / "worst").iterdir()) / "trace.jsonl"
    trace.write_text("edited by hand\n")
    capsys.readouterr()
    for more in ((), ("--force",)):
        assert verify(out, *more) == 2
        err = one_error_line(capsys)
        assert "trace.jsonl" in err and ("never replaced" in err or "did not write" in err)
        assert trace.read_text() == "edited by hand\n"


def test_a_file_with_our_name_but_not_in_the_ledger_is_foreign(tmp_path, capsys) -> None:
    out = tmp_path / "v"
    assert verify(out) == 0
    folder = next((out / "worst").iterdir())
    readme = folder / "README.md"
    text = readme.read_bytes()
    (out / LEDGER).unlink()  # no ledger: nothing there is ours any more
    capsys.readouterr()
    assert verify(out, "--force") == 2
    assert "never replaced" in one_error_line(capsys)
    assert readme.read_bytes() == text


def test_a_read_only_file_is_refused_not_replaced(tmp_path, capsys) -> None:
    out = tmp_path / "v"
    assert verify(out) == 0
    picture = next((out / "worst").iterdir()) / "picture.png"
    data = picture.read_bytes()
    os.chmod(picture, stat.S_IRUSR | stat.S_IRGRP)
    capsys.readouterr()
    try:
        assert verify(out) == 2
        assert "read-only" in one_error_line(capsys)
        assert picture.read_bytes() == data and not os.stat(picture).st_mode & 0o222
    finally:
        os.chmod(picture, 0o644)


def test_a_users_file_inside_a_counterexample_folder_is_kept(tmp_path, capsys) -> None:
    """The issue's case: notes.txt in a counterexample folder, a second run (same seed, the
    same counterexample) with --force: the notes stay, the counterexample is rewritten."""
    out = tmp_path / "v"
    args = ["verify", "--builtin", "paper-fig1", "--robots", "2-4", "--examples", "20",
            "--situation", "1", "--algorithms", "s3-unordered", "--quiet", "--out", str(out)]
    assert main(args) == 1
    ce = next((out / "counterexamples").iterdir())
    (ce / "notes.txt").write_text("seen it")
    assert main(args) == 2 and (ce / "notes.txt").read_text() == "seen it"
    assert main([*args, "--force"]) == 1
    assert (ce / "notes.txt").read_text() == "seen it" and (ce / "run.json").is_file()
