"""Variant s3-robust (ours, trisearch.algorithm.robust): robots that stop where they stand are
worked around; the exact chain with a failure injected (markov --fail)."""

from __future__ import annotations

import json

import pytest

from trisearch.algorithm.faults import Faults, RobotFailure
from trisearch.algorithm.loop import Engine, simulate
from trisearch.algorithm.robust import note_silence, silent_vertices
from trisearch.algorithm.variants import SILENT_LOOPS, VARIANTS, Variant
from trisearch.algorithm.world import World
from trisearch.cli.main import main
from trisearch.errors import InputError
from trisearch.maps import load_builtin
from trisearch.markov import analyse, build_chain
from trisearch.markov.examples import example
from trisearch.params import Params

pytestmark = pytest.mark.spec("s3-robust")

STAY_0 = Faults((RobotFailure(0, 0, "stay"),))


@pytest.fixture(scope="module")
def fig1() -> World:
    return World.build(load_builtin("paper-fig1"), Params(), robots=3)


def test_the_variant_and_its_parameter() -> None:
    v = VARIANTS["s3-robust"]
    assert v.silent_loops == SILENT_LOOPS > 0 and v.robust and v.head_on == "wait"
    assert not VARIANTS["s3"].robust and VARIANTS["s3"].silent_loops == 0
    for bad in (-1, 1.5, True, 10**6):
        with pytest.raises(InputError, match="silent_loops"):
            Variant("x", silent_loops=bad)
    with pytest.raises(InputError, match="silent_loops"):
        Variant("x", silent_loops=3, head_on="replan")


def test_silence_is_counted_in_a_row_and_not_on_blocked_vertices() -> None:
    P = [(0, 0), (1, 0), (2, 0)]
    assert silent_vertices(P, sensed=[1, 2], heard=[1, 2]) == set()
    assert silent_vertices(P, sensed=[1, 2], heard=[]) == {(1, 0), (2, 0)}
    counts = note_silence({}, {(1, 0)}, blocked=())
    counts = note_silence(counts, {(1, 0)}, blocked=())
    assert counts == {(1, 0): 2}
    assert note_silence(counts, set(), blocked=()) == {}  # not silent now: starts again
    assert note_silence(counts, {(1, 0)}, blocked={(1, 0)}) == {}


def test_done_when_reference(fig1: World) -> None:
    """Issue 26: robot 0 stops at loop 0 on paper-fig1, situation II: s3-robust terminates
    with every vertex visited (the stopped robot's own vertex is in its path); s3 does not."""
    robust = simulate(None, world=fig1, robots=3, situation=2, seed=0, algorithm="s3-robust",
                      faults=STAY_0)
    assert robust.terminated and robust.reason.startswith("explored map complete")
    assert robust.visited == robust.V_a
    plain = simulate(None, world=fig1, robots=3, situation=2, seed=0, algorithm="s3",
                     faults=STAY_0)
    assert not plain.terminated and plain.visited < plain.V_a


def test_the_stopped_robot_is_blocked_after_L_loops_and_shared(fig1: World) -> None:
    e = Engine(fig1, robots=3, situation=2, seed=0, variant="s3-robust", faults=STAY_0)
    e.run()
    p0 = e.robots[0].position
    blocked = [p0 in e.robots[i].knowledge.blocked for i in (1, 2)]
    assert all(blocked)  # sensed by one, shared with the other (or sensed by both)
    assert all(p0 in e.robots[i].knowledge.visited for i in (1, 2))
    # the vertex was sensed silent in L loops in a row before it was blocked: find them
    silent_loops = [rec.loop for rec in e.records
                    if any(p0 in fig1.adjacency[rec.positions[i]] for i in (1, 2))]
    assert len(silent_loops) >= SILENT_LOOPS


def test_without_faults_nothing_is_blocked(fig1: World) -> None:
    for seed in range(3):
        e = Engine(fig1, robots=3, situation=2, seed=seed, variant="s3-robust")
        r = e.run()
        assert r.terminated
        assert all(not rob.knowledge.blocked for rob in e.robots)


def test_markov_fail_gives_absorption_probability_1_for_the_variant_only() -> None:
    smap, params = example("hexagon")
    p = {}
    for alg in ("s3", "s3-robust"):
        chain = build_chain(smap, params, robots=2, algorithm=alg, situation=2, faults=STAY_0)
        p[alg] = analyse(chain).absorption_probability
    assert p == {"s3": 0.0, "s3-robust": 1.0}


def test_markov_fail_later_keeps_the_loop_until_the_failure() -> None:
    smap, params = example("strip")
    faults = Faults((RobotFailure(1, 2, "stay"),))
    chain = build_chain(smap, params, robots=2, algorithm="s3-robust", situation=2,
                        faults=faults)
    assert analyse(chain).absorption_probability == 1.0
    loops = {key[2][1] for key in chain.states}
    assert {0, 1, 2} <= loops and -1 in loops  # before the failure, then time-homogeneous


def test_markov_cli_fail_and_refused_rates(capsys: pytest.CaptureFixture) -> None:
    assert main(["markov", "--example", "hexagon", "--robots", "2", "--algorithm", "s3-robust",
                 "--situation", "2", "--fail", "0@0:stay", "--no-storm", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ours"]["absorption_probability"] == 1.0 and out["symmetry"] is False
    assert out["faults"]["failures"] == [[0, 0, "stay"]]
    assert main(["markov", "--example", "hexagon", "--robots", "2", "--situation", "2",
                 "--fail", "0@0:stay", "--no-storm"]) == 1  # s3: a trap
    capsys.readouterr()
    assert main(["markov", "--example", "hexagon", "--robots", "2", "--fail", "5@0"]) == 2
    assert "robot 5 does not exist" in capsys.readouterr().err
    smap, params = example("hexagon")
    with pytest.raises(InputError, match="explicit failures only"):
        build_chain(smap, params, robots=2, faults=Faults(message_loss=0.1))


@pytest.mark.parametrize("algorithm, complete", [("s3-robust", True), ("s3", False)])
def test_done_when_both_engines(algorithm: str, complete: bool,
                                capsys: pytest.CaptureFixture) -> None:
    """Issue 26's done-when, as the command says it: ``trisearch run --builtin paper-fig1
    --algorithm s3-robust --fail 0@0:stay --situation 2`` terminates with every vertex visited
    in both engines (the same JSON); with s3 it does not."""
    out = []
    for engine in ("reference", "kernel"):
        assert main(["run", "--builtin", "paper-fig1", "--algorithm", algorithm, "--fail",
                     "0@0:stay", "--situation", "2", "--engine", engine, "--json"]) == 0
        out.append(capsys.readouterr().out)
    assert out[0] == out[1]
    s = json.loads(out[0])
    assert s["terminated"] is complete
    assert (s["visited_vertices"] == s["accessible_vertices"]) is complete


def test_a_stop_cut_is_named_and_not_promised_in_verify_s_judge() -> None:
    """path-5-two: robot 0 stops at loop 0 on the second vertex, cutting off the first: no
    algorithm can visit it.  The verdict is *not promised* with the cut named (stop_cut and
    verify's judge alike), never *fails*."""
    from trisearch.verdict import Verdict
    from trisearch.verify.checks import check_completeness
    from trisearch.verify.judge import Promises, judge_run
    from trisearch.verify.stop_cut import judge_completeness, stop_cut

    smap, params = example("path-5-two")
    world = World.build(smap, params, robots=2)
    r = simulate(None, world=world, robots=2, situation=2, algorithm="s3-robust",
                 faults=STAY_0, max_loops=200)
    assert not r.terminated
    cut = stop_cut(world, r)
    assert cut is not None and cut.stopped == ((1, 0),) and cut.behind == {(0, 0)}
    outcome = judge_completeness(smap, world, r)
    assert outcome.verdict is Verdict.NOT_PROMISED and "(1, 0)" in outcome.reason()
    verdicts = judge_run(smap, r, {"completeness": check_completeness(smap, r)},
                         Promises(smap, params))
    assert verdicts["completeness"].verdict is Verdict.NOT_PROMISED
    # in a room nothing is cut: promised, and s3-robust completes (holds)
    room, rparams = example("room")
    rworld = World.build(room, rparams, robots=3)
    r2 = simulate(None, world=rworld, robots=3, situation=2, algorithm="s3-robust",
                  faults=STAY_0, max_loops=200)
    assert stop_cut(rworld, r2) is None
    assert judge_completeness(room, rworld, r2).verdict is Verdict.HOLDS
