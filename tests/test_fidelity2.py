"""Issue 19 (Fidelity 2): the BFS goes on through the movement phase, breadth 1 is free, and
both engines give bit-identical runs.

spec: §3.2, Def. 2.4, §3.3
"""

from __future__ import annotations

import json

import pytest

from trisearch.algorithm.loop import simulate
from trisearch.algorithm.motion import profile_time
from trisearch.algorithm.world import World
from trisearch.cli.main import main
from trisearch.cli.params import budget_rule
from trisearch.kernel import simulate_kernel
from trisearch.maps import load_builtin
from trisearch.params import Params

pytestmark = pytest.mark.spec("§3.2", "Def. 2.4")


def test_move_checks_follow_the_rate_only_with_the_auto_budget() -> None:
    p = Params()
    edge = profile_time(p.a, p.v_max, p.acc_max)  # 3.6515 s: one edge, triangular profile
    assert p.bfs_budget == 10
    assert p.move_checks(edge) == 730 and p.move_checks(0.0) == 0  # everyone stays: none
    assert Params(max_bfs_checks=7).move_checks(edge) == 0  # N = N checks per loop in all
    assert Params(max_bfs_checks=None).move_checks(edge) == 0
    assert Params(check_rate=20.0).move_checks(edge) == 73


def test_budget_rule_is_shown_with_its_source(capsys: pytest.CaptureFixture) -> None:
    rule = budget_rule(Params())
    assert rule["choose_phase_checks"] == 10 and rule["movement_phase_checks_per_s"] == 200.0
    assert "730" in rule["rule"] and "continue its calculation" in rule["source"]
    fixed = budget_rule(Params(max_bfs_checks=3))
    assert fixed["movement_phase_checks_per_s"] == 0 and "3 checks per loop" in fixed["rule"]
    assert main(["params", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["bfs_budget_rule"]["choose_phase_checks"] == 10
    assert main(["params"]) == 0
    assert "BFS budget: 10 checks in the choose phase" in capsys.readouterr().out


@pytest.fixture(scope="module")
def fig1() -> World:
    return World.build(load_builtin("paper-fig1"), Params(check_rate=40.0), robots=4)


def test_an_unfinished_search_goes_on_in_the_movement_phase(fig1: World) -> None:
    """With 2 checks in the choose phase (rate 40/s), searches run over it; the robot stays,
    goes on during the move, and takes a route next loop with no choose-phase check needed."""
    r = simulate(None, world=fig1, algorithm="s3", robots=4, seed=3)
    moved_on = 0
    for rec, nxt in zip(r.records, r.records[1:], strict=False):
        for i, n in enumerate(rec.move_checks):
            if n == 0:
                continue
            assert rec.branches[i] == "route_incomplete" and rec.choices[i] == rec.positions[i]
            assert n <= fig1.params.move_checks(rec.duration - fig1.params.t_c)
            if nxt.stop is None and nxt.branches[i] == "route" and nxt.checks[i] == 0:
                moved_on += 1
    assert moved_on > 0
    old = simulate(None, world=fig1, algorithm="s3-choose-budget", robots=4, seed=3)
    assert not any(any(rec.move_checks) for rec in old.records)
    assert old.loops > r.loops  # the movement phase's checks save waiting loops here


def test_trace_records_the_movement_checks(fig1: World) -> None:
    r = simulate(None, world=fig1, algorithm="s3", robots=4, seed=3)
    rec = next(rec for rec in r.records if any(rec.move_checks))
    assert rec.to_dict()["move_checks"] == list(rec.move_checks)
    quiet = next(rec for rec in r.records if rec.stop is None and not any(rec.move_checks))
    assert "move_checks" not in quiet.to_dict()


@pytest.mark.parametrize("algorithm", ["s3", "s3-choose-budget", "s3-first-tie", "s2"])
def test_kernel_summary_is_bit_identical(fig1: World, algorithm: str) -> None:
    ref = simulate(None, world=fig1, algorithm=algorithm, robots=4, situation=2, seed=5)
    ker = simulate_kernel(None, world=fig1, algorithm=algorithm, robots=4, situation=2, seed=5)
    assert ker.search_time == ref.search_time  # the same floats, added in the same order
    assert json.dumps(ker.summary()) == json.dumps(ref.summary())


def test_the_chain_keeps_headings_only_when_they_can_change_a_choice() -> None:
    """A heading sets a movement phase's length, hence the checks an unfinished search gets
    in it: the exact chain's states hold headings when the shortest movement phase allows
    fewer checks than |V_a| (check rate 0.5/s: 1 check), and leave them out otherwise."""
    import math

    from trisearch.algorithm.loop import Engine
    from trisearch.markov.hunt import graph_map
    from trisearch.markov.states import StateCodec, headings_matter, template

    m = graph_map(tuple((i, 0) for i in range(16)), "path-16")
    for rate, matters in ((200.0, False), (0.5, True)):
        w = World.build(m, Params(check_rate=rate), robots=2)
        eng = Engine(w, robots=2, situation=2, starts=[(7, 0), (8, 0)])
        assert headings_matter(eng) is matters
        codec = StateCodec(template(eng))
        before = codec.key(eng)
        eng.robots[1].heading = math.pi
        after = codec.key(eng)
        assert (before != after) is matters
        assert codec.restore(after).robots[1].heading == (math.pi if matters else 0.0)
    choose_only = Engine(w, robots=2, situation=2, variant="s3-choose-budget",
                         starts=[(7, 0), (8, 0)])
    assert not headings_matter(choose_only)  # no movement-phase checks: headings never matter
