"""Issue 23: sweeps on one store share the work: runs are claimed before they are computed,
a live process's claims are left to it, a dead one's are taken over."""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from trisearch.cli.main import main
from trisearch.sweep import store as store_module
from trisearch.sweep.store import RunRow, SweepStore

KEYS = [("s3", 1, 1, i) for i in range(6)]


def _store(path: Path) -> SweepStore:
    return SweepStore(path, map_name="m", map_hash="h", params_hash="p", code_version="v")


def _row(key: tuple[str, int, int, int]) -> RunRow:
    return RunRow(*key, 7, 10, 5.0, 0, 1, 0.5, True, 0.01)


def test_claims_are_exclusive_and_skip_stored_runs(tmp_path: Path) -> None:
    a, b = _store(tmp_path / "s.sqlite"), _store(tmp_path / "s.sqlite")
    # b stands for another live process on this host: pid 1 (init), with its start time
    b.owner = ":".join([*a.owner.split(":")[:-2], "1", store_module._start_time(1)])
    a.add(_row(KEYS[0]))
    assert a.claim(KEYS, 2) == KEYS[1:3]
    assert b.claim(KEYS, 10) == KEYS[3:]
    assert a.claim(KEYS, 10) == KEYS[1:3]  # its own, not stored yet; the rest is b's (alive)
    assert set(a.claimed_elsewhere(KEYS)) == set(KEYS[3:])
    b.release()
    assert a.claim(KEYS, 10) == KEYS[1:]
    a.close()
    b.close()


def test_claims_of_a_dead_process_are_taken_over(tmp_path: Path) -> None:
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    pid = int(dead.stdout)
    a = _store(tmp_path / "s.sqlite")
    host = ":".join(a.owner.split(":")[:-2])
    with sqlite3.connect(tmp_path / "s.sqlite") as c:
        c.executemany("INSERT INTO claims VALUES (?,?,?,?,?,?)",
                      [(*k, f"{host}:{pid}:1", 0.0) for k in KEYS])
    assert a.claimed_elsewhere(KEYS) == {}
    assert a.claim(KEYS, 10) == KEYS
    a.close()


def test_a_claim_from_another_host_expires(tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                                           ) -> None:
    import time

    a = _store(tmp_path / "s.sqlite")
    with sqlite3.connect(tmp_path / "s.sqlite") as c:
        c.execute("INSERT INTO claims VALUES (?,?,?,?,?,?)",
                  (*KEYS[0], "elsewhere.example:42:7", time.time()))
    assert a.claim(KEYS[:1], 1) == []
    monkeypatch.setattr(store_module, "CLAIM_TTL_S", 0.0)
    assert a.claim(KEYS[:1], 1) == KEYS[:1]
    a.close()


ARGS = ["compare", "--builtin", "paper-fig1", "--algorithms", "s3,s1", "--robots", "1-3",
        "--runs", "4", "--situation", "2", "--engine", "reference", "--max-loops", "150",
        "--quiet", "--json"]


def test_two_sweeps_at_once_compute_each_run_once(tmp_path: Path) -> None:
    db = tmp_path / "shared.sqlite"
    cmd = [sys.executable, "-m", "trisearch.cli.main", *ARGS, "--db", str(db)]
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    outs = [p.communicate(timeout=600) for p in procs]
    assert all(p.returncode == 0 for p in procs), [o[1][-500:] for o in outs]
    done = [json.loads(o[0])["runs_done_now"] for o in outs]
    assert sum(done) == 24, done  # no run computed twice, none left out
    assert main([*ARGS, "--db", str(tmp_path / "alone.sqlite")]) == 0
    query = ("SELECT algorithm, robots, situation, run_index, seed, loops, seconds FROM runs "
             "ORDER BY 1, 2, 3, 4")
    with sqlite3.connect(db) as a, sqlite3.connect(tmp_path / "alone.sqlite") as b:
        assert a.execute(query).fetchall() == b.execute(query).fetchall()
        assert a.execute("SELECT COUNT(*) FROM claims").fetchone() == (0,)  # released
