"""``trisearch compare``: resumable after kill -9, independent of --jobs, Dask, bad input."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from trisearch.cli.compare import parse_algorithms
from trisearch.cli.main import main
from trisearch.errors import InputError
from trisearch.sweep.analysis import VERDICT_RULE, VERDICTS, overall_verdict
from trisearch.sweep.plan import parse_robot_range, run_seed
from trisearch.sweep.store import RunRow, StoreError, SweepStore

ARGS = ["compare", "--builtin", "paper-fig1", "--algorithms", "s3,s1", "--robots", "1-2",
        "--runs", "3", "--no-progress"]


def table(db: Path) -> list[tuple]:
    with sqlite3.connect(db) as c:
        return c.execute("SELECT algorithm, robots, situation, run_index, seed, loops, seconds,"
                         " collisions, targets_found, coverage, terminated FROM runs ORDER BY "
                         "algorithm, robots, situation, run_index").fetchall()


def test_results_do_not_depend_on_jobs(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert main([*ARGS, "--db", str(tmp_path / "a.sqlite")]) == 0
    assert main([*ARGS, "--db", str(tmp_path / "b.sqlite"), "--jobs", "2"]) == 0
    a, b = table(tmp_path / "a.sqlite"), table(tmp_path / "b.sqlite")
    assert len(a) == 12 and a == b
    out = capsys.readouterr().out
    assert "verdict" not in out or "situation I" in out


def test_kernel_and_reference_engines_store_the_same_rows(tmp_path: Path) -> None:
    args = ["compare", "--builtin", "paper-fig1", "--algorithms", "s3,s1,lfp,rw,r", "--robots",
            "1,3", "--runs", "2", "--no-progress", "--situation", "1,2"]
    dbs = [tmp_path / "kernel.sqlite", tmp_path / "reference.sqlite"]
    assert main([*args, "--db", str(dbs[0])]) == 0
    assert main([*args, "--db", str(dbs[1]), "--engine", "reference"]) == 0
    a, b = table(dbs[0]), table(dbs[1])
    assert len(a) == len(b) == 5 * 2 * 2 * 2  # algorithms x robots x runs x situations
    assert [r[:6] + r[7:] for r in a] == [r[:6] + r[7:] for r in b]
    assert all(abs(x[6] - y[6]) <= 1e-6 for x, y in zip(a, b, strict=True))
    for db, engine in zip(dbs, ("kernel", "reference"), strict=True):
        store = SweepStore.__new__(SweepStore)
        store.conn = sqlite3.connect(db)
        assert store.engines() == [engine]
        store.conn.close()


def test_restart_skips_finished_runs(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    db = tmp_path / "r.sqlite"
    assert main([*ARGS, "--db", str(db), "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert first["runs_done_now"] == 12
    assert main([*ARGS, "--db", str(db), "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["runs_done_now"] == 0 and again["runs_skipped"] == 12
    assert again["cells"] == first["cells"]


def test_kill_minus_9_then_resume_equals_uninterrupted(tmp_path: Path) -> None:
    args = ["compare", "--builtin", "paper-fig1", "--algorithms", "s1,s2,s3", "--robots",
            "1-2", "--runs", "8", "--no-progress", "--situation", "2"]
    ref = tmp_path / "ref.sqlite"
    assert main([*args, "--db", str(ref)]) == 0
    db = tmp_path / "killed.sqlite"
    cmd = [sys.executable, "-m", "trisearch.cli.main", *args, "--db", str(db)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    stored = 0
    while time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
        if db.exists():
            try:
                with sqlite3.connect(db, timeout=1) as c:
                    stored = c.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
            except sqlite3.OperationalError:
                continue
            if stored >= 5:
                break
    if proc.poll() is None:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    partial = len(table(db))
    assert 0 < partial < 48, "the sweep should have been killed part way"
    assert main([*args, "--db", str(db)]) == 0
    assert table(db) == table(ref)


def test_dask_local_cluster_gives_the_same_table(tmp_path: Path) -> None:
    import distributed
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        assert main([*ARGS, "--db", str(tmp_path / "d.sqlite"), "--scheduler",
                     cluster.scheduler_address]) == 0
    assert main([*ARGS, "--db", str(tmp_path / "s.sqlite")]) == 0
    assert table(tmp_path / "d.sqlite") == table(tmp_path / "s.sqlite")


def test_out_dir_has_figures_and_verdicts(tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert main([*ARGS, "--db", str(tmp_path / "o.sqlite"), "--out", str(out)]) == 0
    text = (out / "README.md").read_text()
    assert "S3 < S1" in text and "| 1 | S3 |" in text
    for name in ("situation1_loops.png", "situation1_seconds.png", "runs.csv", "summary.json"):
        assert (out / name).stat().st_size > 0
    summary = json.loads((out / "summary.json").read_text())
    assert {v["verdict"] for v in summary["verdicts"]} <= set(VERDICTS)
    assert VERDICT_RULE in text and summary["verdict_rule"] == VERDICT_RULE
    for v in summary["verdicts"]:  # the counts behind every word, and the word from them
        assert v["holds"] + v["fails"] + v["not_significant"] == v["of"] == 2
        assert f"holds at {v['holds']}, fails at {v['fails']}, n.s. at " \
               f"{v['not_significant']} of 2" in v["detail"]
        assert v["verdict"] == overall_verdict(v["holds"], v["fails"], v["not_significant"])


@pytest.mark.parametrize("flags,message", [
    (["--algorithms", "s3,foo"], "argument --algorithms: unknown 'foo'"),
    (["--algorithms", ","], "unknown (none given)"),
    (["--robots", "5-2"], "smallest first"),
    (["--robots", "0"], "must lie in 1.."),
    (["--robots", "x"], "expected robot counts"),
    (["--robots", "1-20"], "only 13 start places"),
    (["--runs", "0"], "argument --runs: must be >= 1"),
    (["--jobs", "0"], "--jobs must be >= 1"),
])
def test_bad_input_exits_2(flags: list[str], message: str, tmp_path: Path,
                           capsys: pytest.CaptureFixture) -> None:
    code = main(["compare", "--builtin", "paper-fig1", "--no-progress",
                 "--db", str(tmp_path / "x.sqlite"), *flags])
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1


def test_other_parameters_or_version_refused_and_nothing_lost(tmp_path: Path,
                                                              capsys: pytest.CaptureFixture
                                                              ) -> None:
    db = tmp_path / "p.sqlite"
    assert main([*ARGS, "--db", str(db)]) == 0
    before = table(db)
    code = main([*ARGS, "--db", str(db), "--r-st", "1.5"])
    assert code == 2 and "another parameters" in capsys.readouterr().err
    with pytest.raises(StoreError, match="another trisearch version"):
        SweepStore(db, map_name="paper-fig1", map_hash=_meta(db, "map_hash"),
                   params_hash=_meta(db, "params_hash"), code_version="0.0.0-other")
    assert table(db) == before
    (tmp_path / "junk.sqlite").write_text("not a database at all" * 100)
    code = main([*ARGS, "--db", str(tmp_path / "junk.sqlite")])
    assert code == 2 and "not a usable SQLite database" in capsys.readouterr().err


def _meta(db: Path, key: str) -> str:
    with sqlite3.connect(db) as c:
        return c.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()[0]


def test_full_disk_is_a_clear_error(tmp_path: Path) -> None:
    store = SweepStore(tmp_path / "f.sqlite", map_name="m", map_hash="h", params_hash="p",
                       code_version="v")
    row = RunRow("s3", 1, 1, 0, 1, 10, 1.0, 0, 1, 1.0, True, 0.1)
    store.add(row)
    store.conn.execute("PRAGMA max_page_count = 1")  # simulate a full disk: no page to grow
    with pytest.raises(StoreError, match="disk is full"):
        for k in range(1, 200):
            store.add(RunRow("s3", 1, 1, k, k, 10, 1.0, 0, 1, 1.0, True, 0.1))
    assert (store.rows()[0]) == row


def test_plan_helpers() -> None:
    assert parse_robot_range("1-3,8") == [1, 2, 3, 8]
    assert parse_algorithms("all")[0] == "s3" and parse_algorithms("S2, s3") == ["s2", "s3"]
    with pytest.raises(InputError):
        parse_robot_range("")
    assert run_seed("k", "s3", 1, 1, 0) == run_seed("k", "s3", 1, 1, 0)
    assert run_seed("k", "s3", 1, 1, 0) != run_seed("k", "s3", 1, 1, 1)


def test_paper_command_writes_the_reproduction(tmp_path: Path,
                                               capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "paper"
    assert main(["paper", "--runs", "1", "--robots", "1-2", "--out", str(out),
                 "--no-progress"]) == 0
    rows = (out / "runs.csv").read_text().splitlines()
    assert len(rows) == 1 + 8 * 2 + 2 * 2  # header, 8 algorithms in I, S2 and S3 in II
    timing = (out / "TIMING.md").read_text()
    assert "20 run by this call" in timing
    assert main(["paper", "--runs", "1", "--robots", "1-2", "--out", str(out),
                 "--no-progress"]) == 0
    assert (out / "TIMING.md").read_text() == timing  # a call that ran nothing keeps it
    readme = (out / "README.md").read_text()
    assert "How long it took" in readme and "situation II: S3 < S2" in readme


def test_verdicts_are_computed_from_the_data() -> None:
    import numpy as np

    from trisearch.sweep.analysis import cells, paper_verdicts

    rng = np.random.default_rng(0)

    def rows(alg: str, mean: float, robots: int, n: int = 50) -> list[RunRow]:
        return [RunRow(alg, robots, 1, k, k, int(x), float(x), 0, 1, 1.0, True, 0.0)
                for k, x in enumerate(rng.normal(mean, 10.0, n).clip(1))]

    data = []
    for r in (1, 2, 3):
        data += rows("s3", 100, r) + rows("s2", 300, r) + rows("s1", 300, r)
    table = cells(data)
    assert table[(1, "s3", 1)].n == 50
    lo, hi = table[(1, "s3", 1)].ci("loops")
    assert lo < 100 < hi
    verdicts = {(v.claim, v.metric): v.verdict for v in paper_verdicts(data)}
    assert verdicts[("situation I: S3 < S2", "loops")] == "holds"
    assert verdicts[("situation I: S3 < half of S2", "loops")] == "holds"  # 100 < 150
    assert verdicts[("situation I: S2 < S1", "loops")] == "not significant"  # equal means
    reverse = []
    for r in (1, 2, 3):
        reverse += rows("s3", 300, r) + rows("s2", 100, r)
    verdicts = {(v.claim, v.metric): v.verdict for v in paper_verdicts(reverse)}
    assert verdicts[("situation I: S3 < S2", "loops")] == "fails"


def test_overall_verdict_follows_the_stated_rule() -> None:
    """holds: a majority holds and none fails; fails: a majority fails and none holds;
    mixed: some hold and some fail; otherwise not significant (VERDICT_RULE)."""
    import numpy as np

    from trisearch.sweep.analysis import paper_verdicts

    rng = np.random.default_rng(1)

    def rows(alg: str, mean: float, robots: int, n: int = 40) -> list[RunRow]:
        return [RunRow(alg, robots, 1, k, k, int(x), float(x), 0, 1, 1.0, True, 0.0)
                for k, x in enumerate(rng.normal(mean, 5.0, n).clip(1))]

    def verdict(s3_means: list[float]) -> tuple:
        data = []
        for r, mean in enumerate(s3_means, start=1):
            data += rows("s3", mean, r) + rows("s2", 200, r)
        v = next(v for v in paper_verdicts(data)
                 if v.claim == "situation I: S3 < S2" and v.metric == "loops")
        return v.verdict, (v.holds, v.fails, v.not_significant, v.of), v.detail

    low, same, high = 100.0, 200.0, 300.0
    word, counts, detail = verdict([low, low, same])  # 2 of 3 hold, none fails
    assert (word, counts) == ("holds", (2, 0, 1, 3))
    assert detail.startswith("holds at 2, fails at 0, n.s. at 1 of 3 robot counts")
    assert verdict([low, same, same])[:2] == ("not significant", (1, 0, 2, 3))
    assert verdict([low, low, high])[:2] == ("mixed", (2, 1, 0, 3))
    assert verdict([high, high, same])[:2] == ("fails", (0, 2, 1, 3))
    assert verdict([high, same, same])[:2] == ("not significant", (0, 1, 2, 3))
    assert [overall_verdict(*c) for c in ((7, 0, 6), (6, 0, 7), (13, 0, 0), (0, 7, 6),
                                          (1, 1, 11), (0, 0, 13), (0, 0, 0))] == \
        ["holds", "not significant", "holds", "fails", "mixed", "not significant", "no data"]


def test_a_database_is_pinned_to_its_loop_cap(tmp_path: Path,
                                              capsys: pytest.CaptureFixture) -> None:
    db = tmp_path / "cap.sqlite"
    assert main([*ARGS, "--db", str(db), "--max-loops", "50"]) == 0
    before = table(db)
    assert main([*ARGS, "--db", str(db)]) == 2
    assert "loop cap" in capsys.readouterr().err
    assert table(db) == before
