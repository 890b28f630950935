"""Issue 23: one line and exit 2 instead of each traceback that was found, and no accepted
nonsense (tampered traces under --no-check, read-only and locked stores, bad options)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from trisearch.cli.main import main
from trisearch.sweep import store as store_module

RUN = ["run", "--builtin", "paper-fig1", "--robots", "2", "--max-loops", "4"]
COMPARE = ["compare", "--builtin", "paper-fig1", "--algorithms", "s3", "--robots", "1",
           "--runs", "1", "--situation", "2", "--engine", "reference", "--quiet"]


def _error_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert "Traceback" not in err[0]
    return err[0]


@pytest.fixture(scope="module")
def trace_lines(tmp_path_factory: pytest.TempPathFactory) -> list[dict[str, Any]]:
    path = tmp_path_factory.mktemp("trace") / "run.jsonl"
    assert main([*RUN, "--trace", str(path)]) == 0
    return [json.loads(line) for line in path.read_text().splitlines()]


def _set(member: str, value: Any) -> Any:
    def change(lines: list[dict[str, Any]]) -> None:
        lines[1][member] = value
    return change


def _third_robot(lines: list[dict[str, Any]]) -> None:
    lines[1]["positions"].append([1, 1])


def _found(lines: list[dict[str, Any]]) -> None:
    lines[-1]["targets_found"] = [{"target": "x"}]


#: The tampered loop lines of the attack (issue 23), each with the member its error names.
TAMPERED = {
    "flat positions": (_set("positions", [5, 6]), "positions"),
    "string positions": (_set("positions", ["a", "b"]), "positions"),
    "a third robot": (_third_robot, "positions"),
    "moves with a string": (_set("moves", [["x", 1], [1, 1]]), "moves"),
    "duration a string": (_set("duration", "x"), "duration"),
    "duration NaN": (_set("duration", math.nan), "duration"),
    "duration negative": (_set("duration", -1.0), "duration"),
    "branches a number": (_set("branches", 5), "branches"),
    "detections short": (_set("detections", [[1]]), "detections"),
    "choices of one robot": (_set("choices", [[1, 1]]), "choices"),
    "huge lattice vertex": (_set("positions", [[10**12, 0], [0, 0]]), "positions"),
    "targets_found a string": (_found, "targets_found"),
}


@pytest.mark.parametrize("case", sorted(TAMPERED))
@pytest.mark.parametrize("view", ["--plot", "--html"])
def test_no_check_replay_of_a_tampered_trace_is_one_line(
        case: str, view: str, trace_lines: list[dict[str, Any]], tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    change, member = TAMPERED[case]
    lines = json.loads(json.dumps(trace_lines))
    change(lines)
    bad = tmp_path / "bad.jsonl"
    bad.write_text("\n".join(json.dumps(x) for x in lines) + "\n")  # NaN as JSON's NaN
    out = tmp_path / ("out.png" if view == "--plot" else "out.html")
    assert main(["replay", str(bad), "--no-check", view, str(out)]) == 2
    line = _error_line(capsys)
    assert "bad.jsonl" in line and repr(member) in line, line
    assert not out.exists()


def test_no_check_replay_of_an_intact_trace_draws(trace_lines: list[dict[str, Any]],
                                                  tmp_path: Path) -> None:
    good = tmp_path / "good.jsonl"
    good.write_text("\n".join(json.dumps(x) for x in trace_lines) + "\n")
    assert main(["replay", str(good), "--no-check", "--html", str(tmp_path / "p.html")]) == 0
    assert (tmp_path / "p.html").stat().st_size > 1000


@pytest.mark.parametrize("fps", ["nan", "inf", "0", "-1"])
def test_replay_refuses_a_bad_fps_before_any_work(fps: str, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["replay", str(tmp_path / "none.jsonl"), "--animate", str(tmp_path / "a.gif"),
                 "--fps", fps]) == 2
    assert "--fps" in _error_line(capsys)


def test_a_read_only_store_is_one_line_even_when_complete(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    db = tmp_path / "runs.sqlite"
    assert main([*COMPARE, "--db", str(db)]) == 0
    capsys.readouterr()
    db.chmod(0o444)
    assert main([*COMPARE, "--db", str(db)]) == 2
    line = _error_line(capsys)
    assert "read-only" in line and "runs.sqlite" in line


_HOLDER = """
import sqlite3, sys, time
c = sqlite3.connect(sys.argv[1], isolation_level=None)
c.execute("BEGIN IMMEDIATE")
print("locked", flush=True)
time.sleep(60)
"""


def test_a_store_locked_too_long_names_its_holder(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    db = tmp_path / "runs.sqlite"
    assert main([*COMPARE, "--db", str(db)]) == 0
    capsys.readouterr()
    holder = subprocess.Popen([sys.executable, "-c", _HOLDER, str(db)], stdout=subprocess.PIPE,
                              text=True)
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "locked"
        monkeypatch.setattr(store_module, "LOCK_WAIT_S", 0.5)
        t0 = time.perf_counter()
        assert main([*COMPARE, "--db", str(db)]) == 2
        assert time.perf_counter() - t0 < 30
        line = _error_line(capsys)
        assert "locked by another process" in line
        if Path("/proc/locks").exists():
            assert f"pid {holder.pid}" in line, line
    finally:
        holder.kill()
        holder.wait()


def test_bare_trisearch_prints_a_short_usage(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert 1 <= len(lines) <= 5 and lines[0].startswith("usage: trisearch")
    assert "check" in captured.err and not captured.out


@pytest.mark.parametrize("value", ["-1", "0", "nan", "inf"])
def test_report_refuses_a_bad_markov_time_limit(value: str, tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "rep"
    assert main(["report", "--builtin", "paper-fig1", "--out", str(out), "--quiet",
                 f"--markov-max-seconds={value}"]) == 2
    assert "--markov-max-seconds" in _error_line(capsys)
    assert not out.exists()


def test_markov_prints_nothing_on_a_stderr_that_is_not_a_terminal(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["markov", "--example", "path-3", "--no-storm"]) in (0, 1)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("argv", [
    ["run", "--builtin", "paper-fig1", "--max-vertices", "-1"],
    ["compare", "--builtin", "paper-fig1", "--runs", "1", "--robots", "1", "--algorithms",
     "s3", "--max-vertices", "0"],
    ["markov", "--builtin", "paper-fig1", "--max-vertices", "0"]])
def test_max_vertices_must_be_positive(argv: list[str], tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*argv, *(["--db", str(tmp_path / "x.sqlite")] if argv[0] == "compare"
                          else [])]) == 2
    assert "--max-vertices must be >= 1" in _error_line(capsys)
    assert not (tmp_path / "x.sqlite").exists()
