"""Robot faults and lost messages (trisearch.algorithm.faults): the model, the engine, traces,
counterexamples and the commands that take them."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from trisearch.algorithm.checks import discrete_collisions
from trisearch.algorithm.clearance import clearance
from trisearch.algorithm.faults import Faults, RobotFailure, parse_failure
from trisearch.algorithm.loop import Engine, simulate
from trisearch.algorithm.trace import ReplayError, replay, trace_lines
from trisearch.algorithm.world import World
from trisearch.cli.main import main
from trisearch.errors import InputError
from trisearch.maps import load_builtin
from trisearch.params import Params
from trisearch.verify.checks import check_completeness


@pytest.fixture(scope="module")
def fig1() -> World:
    return World.build(load_builtin("paper-fig1"), Params(), robots=3)


def test_parse_failure_forms() -> None:
    assert parse_failure("2@10") == RobotFailure(2, 10, "stay")
    assert parse_failure("2@10", mode="vanish") == RobotFailure(2, 10, "vanish")
    assert parse_failure(" 0 @ 3 : vanish ") == RobotFailure(0, 3, "vanish")
    assert str(RobotFailure(1, 4, "stay")) == "1@4:stay"


@pytest.mark.parametrize("text", ["", "x@2", "1@", "@3", "1@2:melt", "-1@2", "1@2:stay:x",
                                  "1" * 30 + "@2", "1@2" + "0" * 20])
def test_bad_failures_are_refused(text: str) -> None:
    with pytest.raises(InputError):
        parse_failure(text)


@pytest.mark.parametrize("kwargs", [{"fail_rate": 1.5}, {"fail_rate": float("nan")},
                                    {"message_loss": -0.1}, {"message_loss": True},
                                    {"rate_mode": "melt"},
                                    {"failures": (RobotFailure(1, 2), RobotFailure(1, 5))}])
def test_bad_fault_models_are_refused(kwargs: dict) -> None:
    with pytest.raises(InputError):
        Faults(**kwargs)


def test_failure_of_a_robot_that_does_not_exist(fig1: World) -> None:
    with pytest.raises(InputError, match="robot 5 does not exist"):
        Engine(fig1, robots=3, faults=Faults((RobotFailure(5, 1),)))


def test_to_dict_round_trip_and_bad_dicts() -> None:
    f = Faults((RobotFailure(1, 4, "vanish"), RobotFailure(0, 2)), 0.01, "vanish", 0.2)
    assert Faults.from_dict(f.to_dict()) == f
    assert f.failures[0].robot == 0  # sorted
    for bad in ([], {"failures": [[0, 1]]}, {"fail_rate": "x"}, {"lost": 1},
                {"failures": [[0, 1, "melt"]]}):
        with pytest.raises(InputError):
            Faults.from_dict(bad)


def test_a_failure_that_never_comes_changes_nothing(fig1: World) -> None:
    plain = simulate(None, world=fig1, robots=3, seed=4)
    late = simulate(None, world=fig1, robots=3, seed=4,
                    faults=Faults((RobotFailure(0, 10**9),)))
    assert [r.to_dict() for r in plain.records] == [r.to_dict() for r in late.records]
    summary = late.summary()
    assert summary.pop("faults")["failed"] == []
    assert summary == plain.summary()


def test_the_same_seed_gives_the_same_faulty_run(fig1: World) -> None:
    f = Faults(fail_rate=0.005, message_loss=0.3)
    a = simulate(None, world=fig1, robots=3, seed=9, situation=2, faults=f)
    b = simulate(None, world=fig1, robots=3, seed=9, situation=2, faults=f)
    assert trace_lines(a) == trace_lines(b)
    c = simulate(None, world=fig1, robots=3, seed=10, situation=2, faults=f)
    assert trace_lines(a) != trace_lines(c)


def test_a_vanished_robot_is_gone_and_a_stopped_one_is_sensed(fig1: World) -> None:
    for mode in ("vanish", "stay"):
        e = Engine(fig1, robots=3, seed=1, faults=Faults((RobotFailure(1, 0, mode),)))
        rec = e.step()
        assert rec.failed == ((1, mode),)
        assert 1 not in rec.order and all(1 not in c for c in rec.comm)
        assert rec.comm[1] == () and rec.branches[1] == "failed"
        assert rec.choices[1] == rec.positions[1]  # it does not move
        p1 = rec.positions[1]
        sensed = any(p1 in fig1.adjacency[rec.positions[i]] for i in (0, 2))
        if mode == "stay" and sensed:  # a neighbour of the stopped robot never chooses it
            assert all(p1 not in rec.supports[i] for i in (0, 2))


def test_all_robots_failing_stops_the_search(fig1: World) -> None:
    r = simulate(None, world=fig1, robots=2, seed=0,
                 faults=Faults((RobotFailure(0, 3), RobotFailure(1, 5, "vanish"))))
    assert not r.terminated and r.reason == "every robot has failed" and r.loops == 5
    assert r.summary()["faults"]["working_at_end"] == 0
    assert check_completeness(load_builtin("paper-fig1"), r) == []  # not claimed


def test_a_fixed_point_is_a_fixed_point() -> None:
    """S3 with a robot that stays from loop 0: the others wait forever; the stop 'deadlock'
    is honest (stepping on changes nothing)."""
    world = World.build(load_builtin("corridor"), Params(), robots=2)
    e = Engine(world, robots=2, situation=1, seed=0, faults=Faults((RobotFailure(0, 0),)))
    r = e.run()
    assert r.reason.startswith("no working robot can ever move again") and not r.terminated
    before = [rob.position for rob in e.robots]
    e.finished, e._fixed = False, False
    for _ in range(30):
        rec = e.step()
        assert rec.stop in (None, "deadlock")
        if rec.stop:
            break
    assert [rob.position for rob in e.robots] == before


def test_all_messages_lost(fig1: World) -> None:
    r = simulate(None, world=fig1, robots=3, seed=2, situation=2,
                 faults=Faults(message_loss=1.0), max_loops=50)
    assert all(rec.learnt == (0, 0, 0) for rec in r.records)
    lost = r.summary()["faults"]["messages_lost"]
    assert lost == sum(rec.lost for rec in r.records) > 0


def test_masks_leave_vanished_robots_out() -> None:
    paths = [[(0, 0), (1, 0), (2, 0)], [(3, 0), (2, 0), (2, 0)]]
    assert discrete_collisions(paths)["same_vertex"] == 1
    present = [[True, True, True], [True, True, False]]
    assert discrete_collisions(paths, present=present)["same_vertex"] == 0
    starts = np.array([[[0.0, 0.0], [0.1, 0.0]]])
    ends = starts.copy()
    assert clearance(starts, ends, Params()).overlaps == 1
    gone = np.array([[True, False]])
    assert clearance(starts, ends, Params(), present=gone).overlaps == 0


def test_traces_of_faulty_runs_replay_and_tampering_is_caught(fig1: World,
                                                              tmp_path: Path) -> None:
    r = simulate(None, world=fig1, robots=3, seed=3, situation=2,
                 faults=Faults((RobotFailure(2, 30, "vanish"),), message_loss=0.2))
    lines = trace_lines(r)
    header = json.loads(lines[0])
    assert header["faults"]["message_loss"] == 0.2
    smap = load_builtin("paper-fig1")
    assert replay(lines, search_map=smap).summary() == r.summary()
    header["faults"]["message_loss"] = 0.25
    with pytest.raises(ReplayError):
        replay([json.dumps(header)] + lines[1:], search_map=smap)
    header["faults"] = {"failures": "all"}
    with pytest.raises(ReplayError, match="faults"):
        replay([json.dumps(header)] + lines[1:], search_map=smap)


@pytest.mark.parametrize("argv, message", [
    (["run", "--builtin", "paper-fig1", "--fail", "7@1"], "robot 7 does not exist"),
    (["run", "--builtin", "paper-fig1", "--fail", "1@1", "--fail", "1@2"], "more than one"),
    (["compare", "--builtin", "paper-fig1", "--fail", "0@1", "--robots", "2", "--runs", "1"],
     "S1-S3 only"),
    (["verify", "--builtin", "paper-fig1", "--fail", "2@1", "--robots", "1-3"],
     "at least 3 robots"),
])
def test_commands_refuse_faults_they_cannot_run(argv: list[str], message: str,
                                                capsys: pytest.CaptureFixture,
                                                tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_run_prints_and_reports_faults(capsys: pytest.CaptureFixture) -> None:
    assert main(["run", "--builtin", "paper-fig1", "--situation", "2", "--fail", "0@20:vanish",
                 "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["faults"]["failed"] == [[0, 20, "vanish"]] and s["terminated"]


def test_verify_finds_a_robot_stopped_in_the_corridor(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture) -> None:
    """The issue's acceptance: a one-lane corridor and a robot failing in 'stays' mode: exit 1
    and a counterexample directory that trisearch replay reproduces."""
    out = tmp_path / "v"
    code = main(["verify", "--builtin", "corridor", "--robots", "2-3", "--algorithms", "s3",
                 "--situation", "1", "--fail-drawn", "stay", "--examples", "20", "--out",
                 str(out), "--quiet", "--json"])
    assert code == 1
    found = json.loads(capsys.readouterr().out)
    comp = next(p for p in found["properties"] if p["property"] == "completeness")
    assert not comp["holds"] and found["faults"]
    d = Path(comp["counterexample"])
    run = json.loads((d / "run.json").read_text())
    assert run["faults"]["failures"][0][2] == "stay"
    assert main(["replay", str(d)]) == 1
    assert "still fails" in capsys.readouterr().out


def test_verify_with_vanishing_robots_holds_on_the_corridor(tmp_path: Path,
                                                            capsys: pytest.CaptureFixture
                                                            ) -> None:
    code = main(["verify", "--builtin", "corridor", "--robots", "2-3", "--algorithms", "s3",
                 "--fail-drawn", "vanish", "--examples", "15", "--out", str(tmp_path / "v"),
                 "--quiet"])
    out = capsys.readouterr().out
    assert code == 0, out
    held = [line for line in out.splitlines() if line.split()[:1] == ["holds"]]
    assert len(held) == 4 and "vanishes at a drawn loop" in out  # one line per property
    assert "verdict: holds (exit 0)" in out


def test_pictures_show_a_failed_robot_as_failed(fig1: World) -> None:
    from trisearch.plotting.movie import movie_from_result
    from trisearch.plotting.player import KIND_CODES, player_data

    smap = load_builtin("paper-fig1")
    r = simulate(None, world=fig1, robots=3, seed=1, faults=Faults((RobotFailure(2, 5),)),
                 max_loops=20)
    movie = movie_from_result(r, smap)
    kinds = [f.kinds[2] == "failed" for f in movie.loops]
    assert kinds == [k >= 5 for k in range(len(movie.loops))]
    assert player_data(movie, smap)["kind"][6][2] == KIND_CODES["failed"]


def test_compare_with_faults_runs_on_the_reference_and_keeps_its_own_rows(
        tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    db = tmp_path / "c.sqlite"
    base = ["compare", "--builtin", "corridor", "--algorithms", "s3", "--robots", "2",
            "--runs", "3", "--situation", "2", "--db", str(db), "--no-progress", "--json"]
    assert main(base + ["--fail", "0@0"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["faults"]["failures"] == [[0, 0, "stay"]]
    assert s["cells"][0]["unterminated"] == 3  # S3 waits for ever on the stopped robot
    assert main(base) == 2  # the same store without faults: refused, nothing mixed
    assert "params_hash" in capsys.readouterr().err


def test_the_exact_chain_refuses_drawn_faults(fig1: World) -> None:
    """Failure rates and lost messages are drawn per loop: no chain state holds them (explicit
    failures are taken: tests/test_robust.py)."""
    from trisearch.markov import chain_from_engine

    for faults in (Faults(message_loss=0.1), Faults(fail_rate=0.01)):
        with pytest.raises(InputError, match="explicit failures only"):
            chain_from_engine(Engine(fig1, robots=2, faults=faults))
# -- gaps found by mutation testing (benchmarks/README.md, "Mutation score") -----------------

def test_lost_messages_take_robots_out_of_the_repulsion(fig1: World) -> None:
    """Def. 2.3 repels a robot only from what it heard: with every message lost nobody is
    repelled (no "umax" choice) although robots meet within r_c; without loss they are."""
    def branches(loss: float) -> set[str]:
        r = simulate(None, world=fig1, robots=3, seed=2, situation=2, algorithm="s2",
                     faults=Faults(message_loss=loss), max_loops=60)
        assert any(any(c) for rec in r.records for c in rec.comm)  # robots did meet
        return {b for rec in r.records if rec.stop is None for b in rec.branches}
    assert "umax" in branches(0.0) and "umax" in branches(0.5)
    assert "umax" not in branches(1.0) and "u" in branches(1.0)


def test_repulsion_points_are_what_arrived(fig1: World) -> None:
    """A neighbour's sent choice when that message arrived, else its position when that one
    arrived, else nothing (module docstring of faults.py), worked out by hand."""
    e = Engine(fig1, robots=3, seed=0, faults=Faults(message_loss=0.5))
    P = [(0, 0), (1, 0), (2, 0)]
    comm = [[1, 2], [0, 2], [0, 1]]
    heard = [[1], [0, 2], []]
    told = [[2], [], [0, 1]]
    chosen = {2: (5, 5), 0: (6, 6)}  # robots 2 then 0 have chosen; robot 1 has not
    assert e._repulsion_points(0, P, comm, heard, told, chosen) == ((1, 0), (5, 5))
    assert e._repulsion_points(1, P, comm, heard, told, chosen) == ((0, 0), (2, 0))
    assert e._repulsion_points(2, P, comm, heard, told, chosen) == ((6, 6),)
    # nothing lost (the engine passes comm itself): choices where made, else positions
    assert e._repulsion_points(1, P, comm, comm, comm, chosen) == ((6, 6), (5, 5))
    assert e._repulsion_points(2, P, comm, comm, comm, chosen) == ((6, 6), (1, 0))


def test_fault_draws_follow_the_documented_streams() -> None:
    """The draw scheme is part of what a trace means (a trace stores the faults and the seed;
    replay draws again), so its streams are pinned: message (kind, j -> i) in loop k is lost
    when draw_uniform(seed, k, j, stream(kind) + i) < p, with streams 2, 3, 4 << 32 for
    position, map, choice; robot i fails at a rate p when draw_uniform(seed, k, i, 1 << 32) <
    p.  Every (kind, receiver) stream differs from every other and from the choice stream 0."""
    from trisearch.algorithm.faults import FAIL_STREAM, LOSS_KINDS, LOSS_STREAM
    from trisearch.draws import draw_uniform

    streams = {"position": 2 << 32, "map": 3 << 32, "choice": 4 << 32}
    assert LOSS_STREAM == streams and FAIL_STREAM == 1 << 32 and LOSS_KINDS == tuple(streams)
    f = Faults(message_loss=0.4)
    nb = [[1, 2, 3], [0, 2], [0, 1, 3], [0, 2]]
    lost = 0
    for seed in (0, 7):
        for k in range(5):
            for kind, s in streams.items():
                want = [[j for j in js if draw_uniform(seed, k, j, s + i) >= 0.4]
                        for i, js in enumerate(nb)]
                assert f.received(seed, k, kind, nb) == want
                lost += sum(len(a) - len(b) for a, b in zip(nb, want, strict=True))
    assert 0 < lost < sum(map(len, nb)) * 2 * 5 * 3
    rate = Faults(fail_rate=0.3, rate_mode="vanish")
    for k in range(20):
        for i in range(4):
            want = "vanish" if draw_uniform(5, k, i, 1 << 32) < 0.3 else None
            assert rate.failing(5, k, i) == want


def test_describe_names_each_fault() -> None:
    assert Faults().describe() == "no faults"
    f = Faults((RobotFailure(1, 20, "stay"), RobotFailure(0, 3, "vanish")))
    assert f.describe() == "robot 0 vanishes at loop 3; robot 1 stays at loop 20"
    assert Faults(fail_rate=0.01, rate_mode="vanish", message_loss=0.1).describe() == (
        "each robot fails (vanish) with probability 0.01 per loop; "
        "each message lost with probability 0.1")
    assert Faults(message_loss=1.0).describe() == "each message lost with probability 1"
    assert Faults(fail_rate=0.5).describe() == "each robot fails (stay) with probability 0.5 " \
        "per loop"


def test_a_fault_model_is_a_value() -> None:
    """Frozen and hashable (it is part of a run's identity in the store): equal models hash
    alike and no field can be set."""
    import dataclasses

    a = Faults((RobotFailure(1, 4),), 0.01, "vanish", 0.2)
    b = Faults((RobotFailure(1, 4),), 0.01, "vanish", 0.2)
    assert a == b and hash(a) == hash(b) and len({a, b, Faults()}) == 2
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.message_loss = 0.5
    with pytest.raises(dataclasses.FrozenInstanceError):
        RobotFailure(1, 4).loop = 5


def test_a_collision_just_before_a_robot_vanishes_is_counted(fig1: World) -> None:
    """Every choice message lost: robots 0 and 1 both end loop 1 on one vertex (seed 0).  If
    robot 1 vanishes at the start of loop 2, the collision has still happened (in loop 1, both
    working): the engine's counter and the verify check both see it, not only the continuous
    check (found by mutation testing: both once left the robot out at its vanishing loop)."""
    from trisearch.verify.checks import check_continuous_collisions, check_discrete_collisions

    smap = load_builtin("paper-fig1")
    plain = simulate(None, world=fig1, robots=3, seed=0, situation=2, max_loops=80,
                     faults=Faults(message_loss=1.0))
    assert plain.paths[0][2] == plain.paths[1][2] and plain.paths[0][1] != plain.paths[1][1]
    r = simulate(None, world=fig1, robots=3, seed=0, situation=2, max_loops=80,
                 faults=Faults((RobotFailure(1, 2, "vanish"),), message_loss=1.0))
    assert [p[:3] for p in r.paths] == [p[:3] for p in plain.paths]
    assert r.collisions["same_vertex"] >= 1
    assert any("loop 2: two robots on one vertex" in m for m in check_discrete_collisions(smap, r))
    assert check_continuous_collisions(smap, r)
    # from loop 3 on the vertex robot 1 vanished at is free: entering it is no collision
    e = Engine(fig1, robots=3, seed=0, faults=Faults((RobotFailure(1, 2, "vanish"),)))
    e.run()
    present = e.presence()
    assert present is not None and present[1][:3] == [True] * 3 and not any(present[1][3:])
    assert all(present[0]) and all(present[2])


def test_the_vertex_of_a_vanished_robot_is_free_for_the_clearance(fig1: World) -> None:
    """Robot 1 vanishes at loop 3 (seed 0); robot 0 later stands on its last vertex.  That is
    no overlap: the continuous-time clearance leaves the vanished robot out from loop 3 on."""
    r = simulate(None, world=fig1, robots=3, seed=0, situation=2,
                 faults=Faults((RobotFailure(1, 3, "vanish"),)))
    gone_at = r.paths[1][3]
    assert any(r.paths[0][t] == gone_at for t in range(4, len(r.paths[0])))
    assert r.clearance.overlaps == 0 and r.collisions["total"] == 0
    assert r.clearance.min_distance >= 2 * r.params.r_rob


def test_faults_from_nothing_are_no_faults() -> None:
    assert Faults.from_dict(None) == Faults() and not Faults.from_dict(None).active
