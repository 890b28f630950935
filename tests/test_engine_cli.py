"""``trisearch run``: summary, --json, --trace, pictures, bad input (exit 2)."""

from __future__ import annotations

import json

import pytest

from trisearch.algorithm import replay
from trisearch.cli.main import main


def test_run_json_summary(capsys) -> None:
    assert main(["run", "--builtin", "paper-fig1", "--robots", "2", "--seed", "3",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["terminated"] is True and out["robots"] == 2 and out["algorithm"] == "s3"
    assert len(out["targets_found"]) == 9 and out["collisions"]["total"] == 0
    assert {"loops", "search_time_s", "visited_fraction", "distance_per_robot_m"} <= set(out)


def test_run_human_summary_trace_and_plots(tmp_path, capsys) -> None:
    trace, fig6, fig5 = tmp_path / "t.jsonl", tmp_path / "all.png", tmp_path / "r0.png"
    assert main(["run", "--builtin", "paper-fig1", "--algorithm", "s2", "--robots", "3",
                 "--situation", "2", "--trace", str(trace), "--plot", str(fig6),
                 "--plot-robot", "0", str(fig5)]) == 0
    text = capsys.readouterr().out
    assert "terminated: yes" in text and "collisions: 0" in text and "search time" in text
    assert fig6.stat().st_size > 10_000 and fig5.stat().st_size > 10_000
    r = replay(trace)
    assert r.algorithm == "s2" and r.terminated


def test_run_same_seed_same_output(capsys) -> None:
    args = ["run", "--builtin", "paper-fig1", "--robots", "3", "--seed", "9", "--json"]
    main(args)
    first = capsys.readouterr().out
    main(args)
    assert capsys.readouterr().out == first


@pytest.mark.parametrize("args, message", [
    (["--robots", "0"], "argument --robots: '0'"),
    (["--robots", "14"], "only 13 start places"),
    (["--plot-robot", "5", "x.png"], "--plot-robot"),
    (["--bfs-budget", "0"], "--bfs-budget"),
])
def test_run_bad_input_exit_2(args, message, capsys) -> None:
    assert main(["run", "--builtin", "paper-fig1", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_run_map_without_starts_mentions_it(tmp_path, capsys) -> None:
    m = tmp_path / "room.wkt"
    m.write_text("POLYGON ((-0.5 -0.5, 6.5 -0.5, 6.5 4, -0.5 4, -0.5 -0.5))\n")
    code = main(["run", str(m), "--robots", "2", "--situation", "2"])
    out = capsys.readouterr()
    assert code == 0, out.err
    assert "the map has none" in out.out


def test_replay_subcommand(tmp_path, capsys) -> None:
    import argparse

    from trisearch.cli import replay as replay_cli

    trace = tmp_path / "t.jsonl"
    assert main(["run", "--builtin", "paper-fig1", "--robots", "2", "--trace", str(trace)]) == 0
    capsys.readouterr()
    # through the parser once the lead lists "replay" in SUBCOMMANDS, directly until then
    parser = argparse.ArgumentParser()
    replay_cli.register(parser.add_subparsers())
    args = parser.parse_args(["replay", str(trace)])
    assert args.func(args) == 0
    assert "reproduces" in capsys.readouterr().out
    bad = tmp_path / "bad.jsonl"
    bad.write_text("not json\n")
    from trisearch.cli.main import SUBCOMMANDS

    if "replay" in SUBCOMMANDS:
        assert main(["replay", str(bad)]) == 2
    else:
        from trisearch.errors import InputError

        with pytest.raises(InputError, match="not JSON"):
            args.func(parser.parse_args(["replay", str(bad)]))
