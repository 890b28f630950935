"""``trisearch smc``: verdicts with interval and runs, identical on 1 process, N processes and a
Dask cluster, resumed from the sweep's store, counterexamples that replay (issue 24).

spec: SMC.sprt SMC.estimate SMC.parallel SMC.counterexample
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from trisearch.cli.main import main

DONE = ["smc", "--builtin", "paper-fig1", "--robots", "3", "--property",
        'P>=0.9 [F<=600 "done"]', "--json", "--quiet"]


def _numbers(out: str) -> dict:  # type: ignore[type-arg]
    d = json.loads(out)
    d.pop("wall_time")
    d.pop("computed_now")
    return d


@pytest.mark.spec("SMC.sprt", "SMC.parallel")
def test_done_when_the_same_numbers_on_one_process_two_and_a_dask_cluster(capsys) -> None:  # type: ignore
    import distributed

    assert main(DONE) == 0
    serial = _numbers(capsys.readouterr().out)
    assert serial["verdict"] == "holds" and serial["method"] == "sprt"
    lo, hi = serial["interval"]
    assert lo <= serial["estimate"] <= hi and serial["runs"] == serial["successes"] > 0
    assert serial["errors"]["indifference_region"] == pytest.approx([0.89, 0.91])
    assert len(serial["seeds"]["first"]) == 5
    assert main([*DONE, "--jobs", "2"]) == 0
    assert _numbers(capsys.readouterr().out) == serial
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        assert main([*DONE, "--scheduler", cluster.scheduler_address]) == 0
    assert _numbers(capsys.readouterr().out) == serial


@pytest.mark.spec("SMC.sprt")
def test_a_stopped_check_resumes_from_its_store(capsys, tmp_path: Path) -> None:  # type: ignore
    db = str(tmp_path / "smc.sqlite")
    assert main([*DONE, "--db", db, "--max-runs", "100"]) == 3  # undecided within 100 runs
    cut = json.loads(capsys.readouterr().out)
    assert cut["verdict"] == "inconclusive" and cut["runs"] == 100
    assert main([*DONE, "--db", db]) == 0
    resumed = json.loads(capsys.readouterr().out)
    assert resumed["computed_now"] < resumed["runs"] + 256  # the first 100 came from the store
    assert main([*DONE, "--db", db]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["computed_now"] == 0 and _numbers(json.dumps(again)) == \
        _numbers(json.dumps(resumed))


@pytest.mark.spec("SMC.estimate")
def test_an_estimate_has_its_interval_and_fixed_size(capsys) -> None:  # type: ignore
    base = ["smc", "--builtin", "paper-fig1", "--robots", "3", "--json", "--quiet",
            "--property", 'P=? [F<=350 "done"]']
    assert main([*base, "--runs", "100"]) == 0
    cp = json.loads(capsys.readouterr().out)
    assert cp["verdict"] is None and cp["runs"] == 100 and 0 < cp["estimate"] < 1
    assert cp["interval"][0] < cp["estimate"] < cp["interval"][1]
    assert main([*base, "--runs", "100", "--interval", "okamoto"]) == 0
    ok = json.loads(capsys.readouterr().out)
    half = ok["errors"]["okamoto_half_width"]
    assert ok["estimate"] == cp["estimate"]
    assert ok["interval"] == pytest.approx([max(0, ok["estimate"] - half),
                                            min(1, ok["estimate"] + half)])
    assert ok["interval"][1] - ok["interval"][0] > cp["interval"][1] - cp["interval"][0]


@pytest.mark.spec("SMC.counterexample")
def test_a_collision_run_is_a_counterexample_that_replays(capsys, tmp_path: Path) -> None:  # type: ignore
    """Lost messages (90 %) on a 5-vertex path with 2 robots make collisions common."""
    from trisearch.maps.geojson import dump_geojson
    from trisearch.markov.examples import example

    m, p = example("path-5-two")
    dump_geojson(m, tmp_path / "path.geojson")
    (tmp_path / "p.toml").write_text(p.to_toml())
    out = tmp_path / "out"
    assert main(["smc", str(tmp_path / "path.geojson"), "--config", str(tmp_path / "p.toml"),
                 "--robots", "2", "--situation", "2", "--message-loss", "0.9", "--quiet",
                 "--property", 'P>=0.99 [G !"collision"]', "--delta", "0.005",
                 "--out", str(out)]) == 1
    text = capsys.readouterr().out
    assert "fails by SPRT" in text and "counterexample" in text
    [ce] = (out / "counterexamples").iterdir()
    assert ce.name.startswith("collision-free-") and (ce / "trace.jsonl").is_file()
    assert main(["replay", str(ce), "--json"]) == 1  # it reproduces, and still fails
    assert json.loads(capsys.readouterr().out)["holds"] is False


@pytest.mark.parametrize(("args", "why"), [
    (["--property", 'P>=0.9 [F<=600 "trap"]'], "exact chain only"),
    (["--property", 'P>=0.995 [F<=600 "done"]'], "--delta"),
    (["--property", 'P=? [F<=600 "done"]'], "--half-width"),
    (["--property", 'P>=0.9 [F<=600 "done"]', "--jobs", "0"], "--jobs"),
    (["--property", 'P>=0.9 [F<=600 "done"]', "--max-runs", "0"], "--max-runs"),
])
def test_bad_input_is_one_line_exit_2(capsys, args: list[str], why: str) -> None:  # type: ignore
    assert main(["smc", "--builtin", "paper-fig1", "--quiet", *args]) == 2
    err = capsys.readouterr().err
    assert why in err and err.count("\n") == 1
