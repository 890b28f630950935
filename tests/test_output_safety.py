"""Issue 23: no output over a user's file -- with or without ``--force``, read-only refused."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from trisearch.cli.main import main
from trisearch.errors import InputError
from trisearch.io import LEDGER, atomic_write, build_dir, check_output_file, install_tree

RUN = ["run", "--builtin", "paper-fig1", "--robots", "2", "--max-loops", "3"]


def _read_only(path: Path, text: str) -> None:
    path.write_text(text)
    path.chmod(stat.S_IRUSR | stat.S_IRGRP | stat.S_IROTH)


def _one_error_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_force_never_replaces_a_file_not_in_the_ledger(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.md").write_text("my own notes")  # one of our names, not in the ledger
    with build_dir(out) as tmp, pytest.raises(InputError, match="not in .trisearch-files"):
        (tmp / "report.md").write_text("generated")
        (tmp / "index.html").write_text("generated")
        install_tree(tmp, out, flag="--out", force=True)
    assert (out / "report.md").read_text() == "my own notes"
    assert sorted(p.name for p in out.iterdir()) == ["report.md"]  # nothing half-written


def test_force_never_replaces_one_of_ours_the_user_edited(tmp_path: Path) -> None:
    out = tmp_path / "out"
    with build_dir(out) as tmp:
        (tmp / "report.md").write_text("generated 1")
        install_tree(tmp, out, flag="--out")
    (out / "report.md").write_text("generated 1, then edited by hand")
    with build_dir(out) as tmp, pytest.raises(InputError, match="even with --force"):
        (tmp / "report.md").write_text("generated 2")
        install_tree(tmp, out, flag="--out", force=True)
    assert (out / "report.md").read_text() == "generated 1, then edited by hand"


def test_force_keeps_foreign_files_and_replaces_its_own(tmp_path: Path) -> None:
    out = tmp_path / "out"
    with build_dir(out) as tmp:
        (tmp / "index.html").write_text("1")
        install_tree(tmp, out, flag="--out")
    (out / "thesis.tex").write_text("mine")
    with build_dir(out) as tmp:
        (tmp / "index.html").write_text("2")
        install_tree(tmp, out, flag="--out", force=True)
    assert (out / "index.html").read_text() == "2" and (out / "thesis.tex").read_text() == "mine"
    assert "thesis.tex" not in json.loads((out / LEDGER).read_text())["files"]


def test_a_read_only_file_of_ours_is_not_replaced(tmp_path: Path) -> None:
    out = tmp_path / "out"
    with build_dir(out) as tmp:
        (tmp / "index.html").write_text("1")
        install_tree(tmp, out, flag="--out")
    (out / "index.html").chmod(0o444)
    with build_dir(out) as tmp, pytest.raises(InputError, match="read-only"):
        (tmp / "index.html").write_text("2")
        install_tree(tmp, out, flag="--out")
    assert (out / "index.html").read_text() == "1"


def test_check_output_file_refuses_a_read_only_file(tmp_path: Path) -> None:
    target = tmp_path / "keep.txt"
    _read_only(target, "keep")
    with pytest.raises(InputError, match="read-only"):
        check_output_file(target, "--x")
    with pytest.raises(InputError, match="read-only"):
        atomic_write(target, "replaced", flag="--x")
    assert target.read_text() == "keep"


def test_run_trace_refuses_an_existing_read_only_file(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]
                                                      ) -> None:
    trace = tmp_path / "run.jsonl"
    _read_only(trace, "my read-only file\n")
    for engine in ("reference", "kernel"):
        assert main([*RUN, "--engine", engine, "--trace", str(trace)]) == 2
        line = _one_error_line(capsys)
        assert "--trace" in line and "read-only" in line
        assert trace.read_text() == "my read-only file\n"
    trace.chmod(0o644)  # writable: it is the user's to replace
    assert main([*RUN, "--trace", str(trace)]) == 0
    assert trace.read_text().startswith("{")


def test_replay_html_refuses_a_read_only_file(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    trace = tmp_path / "run.jsonl"
    assert main([*RUN, "--trace", str(trace)]) == 0
    page = tmp_path / "player.html"
    _read_only(page, "keep")
    assert main(["replay", str(trace), "--html", str(page)]) == 2
    assert "read-only" in _one_error_line(capsys)
    assert page.read_text() == "keep"


def test_markov_drn_refuses_a_read_only_file(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    drn = tmp_path / "chain.drn"
    _read_only(drn, "keep")
    assert main(["markov", "--example", "path-3", "--no-storm", "--drn", str(drn)]) == 2
    assert "read-only" in _one_error_line(capsys)
    assert drn.read_text() == "keep"
    assert not [p for p in os.listdir(tmp_path) if p != "chain.drn"]


def test_pictures_get_the_ordinary_mode_and_read_only_ones_are_kept(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    old = os.umask(0o022)
    try:
        picture = tmp_path / "routes.png"
        assert main([*RUN, "--plot", str(picture)]) == 0
        assert stat.S_IMODE(picture.stat().st_mode) == 0o644  # not mkstemp's private 0600
        picture.chmod(0o444)
        before = picture.read_bytes()
        assert main([*RUN, "--plot", str(picture)]) == 2
        assert "read-only" in _one_error_line(capsys) and picture.read_bytes() == before
    finally:
        os.umask(old)


def test_report_force_keeps_a_report_md_the_user_wrote(tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]
                                                        ) -> None:
    from test_geojson_members import BASE

    path = tmp_path / "room.geojson"
    path.write_text(json.dumps(BASE))
    out = tmp_path / "rep"
    out.mkdir()
    (out / "report.md").write_text("my own report")
    argv = ["report", str(path), "--out", str(out), "--robots", "1", "--seeds", "1",
            "--algorithms", "s3", "--quiet"]
    assert main([*argv, "--force"]) == 2
    line = _one_error_line(capsys)
    assert "report.md" in line and "even with --force" in line
    assert (out / "report.md").read_text() == "my own report"
    assert sorted(p.name for p in out.iterdir()) == ["report.md"]  # nothing half-written
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".rep.tmp")]
