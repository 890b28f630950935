"""Commands that write a directory never lose a user's file (issue 14): ``paper --out`` uses
the same ledger as ``report --out`` (``.trisearch-files``), growing its ``runs.sqlite`` in
place."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from trisearch.cli.main import main
from trisearch.errors import InputError
from trisearch.io import LEDGER, foreign_entries, install_tree, prepare_out_dir

PAPER = ["paper", "--runs", "1", "--robots", "1", "--engine", "reference", "--quiet"]


def test_paper_refuses_a_directory_holding_a_thesis(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "thesis.tex").write_text("mine")
    assert main([*PAPER, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "did not write" in err[0] and "--force" in err[0]
    assert sorted(p.name for p in out.iterdir()) == ["thesis.tex"]  # nothing half-written
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.tmp")]


def test_paper_force_replaces_only_its_own_files_and_resumes(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "thesis.tex").write_text("mine")
    assert main([*PAPER, "--out", str(out), "--force"]) == 0
    assert (out / "thesis.tex").read_text() == "mine"
    ledger = json.loads((out / LEDGER).read_text())["files"]
    assert "runs.sqlite" in ledger and "TIMING.md" in ledger and "thesis.tex" not in ledger
    assert foreign_entries(out, in_place=("runs.sqlite",)) == ["thesis.tex"]
    # again, on the same store: every run is in it already, ours are replaced, the thesis kept
    assert main([*PAPER, "--out", str(out), "--force"]) == 0
    assert (out / "thesis.tex").read_text() == "mine"


def test_paper_reruns_into_its_own_directory_without_force(tmp_path: Path) -> None:
    out = tmp_path / "fresh"
    assert main([*PAPER, "--out", str(out)]) == 0
    assert main([*PAPER, "--runs", "2", "--out", str(out)]) == 0  # the store grew: still ours
    assert foreign_entries(out, in_place=("runs.sqlite",)) == []


def test_in_place_file_is_ours_only_when_in_the_ledger(tmp_path: Path) -> None:
    out, tmp = tmp_path / "o", tmp_path / "t"
    out.mkdir()
    tmp.mkdir()
    (out / "runs.sqlite").write_text("someone else's")
    assert foreign_entries(out, in_place=("runs.sqlite",)) == ["runs.sqlite"]
    for force in (False, True):  # a foreign store would be written into: refused either way
        with pytest.raises(InputError, match="not written by trisearch"):
            prepare_out_dir(out, flag="--out", force=force, in_place=("runs.sqlite",))
    (out / "runs.sqlite").unlink()
    (tmp / "a.txt").write_text("ours")
    (out / "runs.sqlite").write_text("written by this run")
    install_tree(tmp, out, flag="--out", in_place=("runs.sqlite",))
    (out / "runs.sqlite").write_text("grown by us")
    assert foreign_entries(out, in_place=("runs.sqlite",)) == []
    assert foreign_entries(out) == ["runs.sqlite"]  # without the exemption it changed


def test_deviations_refuses_a_fifo_at_its_prefix_without_reading_it(tmp_path: Path) -> None:
    import os

    prefix = tmp_path / "dev"
    os.mkfifo(prefix.with_suffix(".md"))  # reading it would block for ever
    assert main(["deviations", "--runs", "2", "--robots", "3", "--situation", "2",
                 "--quiet", "--out", str(prefix)]) == 2
    assert not prefix.with_suffix(".json").exists()
