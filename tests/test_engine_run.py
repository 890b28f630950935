"""The loop of §3.1 end to end: stop rules, collision rule, determinism, replay, paper-fig1."""

from __future__ import annotations

import json

import numpy as np
import pytest
from shapely.geometry import box

from trisearch.algorithm import Engine, ReplayError, World, replay, simulate, trace_lines
from trisearch.algorithm.knowledge import Knowledge
from trisearch.algorithm.stop import explored_map_complete, stop_rule_2, stop_rule_3
from trisearch.errors import InputError
from trisearch.maps import load_builtin
from trisearch.maps.model import SearchMap
from trisearch.params import Params

FIG1 = load_builtin("paper-fig1")
PARAMS = Params()
WORLD = World.build(FIG1, PARAMS)


def corridor(n: int, starts=((0.0, 0.0),), targets=()) -> SearchMap:
    """A one-vertex-wide corridor of n vertices (0,0)..(n-1,0) along the x axis."""
    return SearchMap(area=box(-0.5, -0.5, n - 0.5, 0.5), starts=tuple(starts),
                     targets=tuple(targets), name="corridor", grid_origin=(0.0, 0.0))


# -- stop rules ------------------------------------------------------------------------------
def test_stop_rule_2_and_3_on_knowledge() -> None:
    adj = {(0, 0): ((1, 0),), (1, 0): ((0, 0),)}
    k = Knowledge.at((0, 0), adj)
    assert not stop_rule_3(k) and not explored_map_complete(k.visited, adj)
    k.visit((1, 0), adj)
    assert stop_rule_3(k) and explored_map_complete(k.visited, adj)
    k.targets = {0, 1}
    assert stop_rule_2(k, 2) and not stop_rule_2(k, 3)


def test_situation_1_stops_when_the_last_target_is_detected() -> None:
    m = corridor(8, targets=[(6.0, 0.0)])
    r = simulate(m, algorithm="s3", robots=1, situation=1, seed=0)
    assert r.terminated and r.reason.startswith("all targets")
    # r_st = 1.3: the target at x = 6 is first within range at vertex (5, 0), loop 5
    assert r.targets_found == [{"target": 0, "loop": 5, "robot": 0, "vertex": [5, 0],
                                "distance_m": 1.0}]
    assert r.loops == 5 and r.paths[0][-1] == (5, 0)


def test_situation_2_stops_when_the_explored_map_is_complete() -> None:
    r = simulate(corridor(6), robots=1, situation=2, seed=0)
    assert r.terminated and r.reason.startswith("explored map complete")
    assert r.loops == 5 and r.visited == r.V_a == 6


def test_undetectable_target_is_reported_not_hidden() -> None:
    m = corridor(4, targets=[(1.5, 0.3)])
    r = simulate(m, Params(r_st=0.1), robots=1, situation=1, seed=0)
    assert not r.terminated and "never detected" in r.reason
    assert r.visited == r.V_a


def test_zero_targets_situation_1_stops_at_once() -> None:
    r = simulate(corridor(5), robots=1, situation=1)
    assert r.terminated and r.loops == 0


# -- the head-on wait: literal vs fixed -----------------------------------------------------
def _head_on(variant: str) -> Engine:
    """Robots 0 at (3,0) and 1 at (4,0) in a 9-vertex corridor, each on a route through the
    other; both know (1,0)..(7,0), the ends (0,0) and (8,0) are unvisited."""
    m = corridor(9, starts=[(3.0, 0.0), (4.0, 0.0)])
    world = World.build(m, PARAMS)
    eng = Engine(world, robots=2, situation=2, variant=variant, max_loops=40,
                 seed=0)
    for r in eng.robots:
        for i in range(1, 8):
            r.knowledge.visit((i, 0), world.adjacency)
        r.flag = True
    eng.robots[0].route = ((4, 0), (5, 0), (6, 0), (7, 0), (8, 0))
    eng.robots[1].route = ((3, 0), (2, 0), (1, 0), (0, 0))
    return eng


def test_head_on_literal_waits_forever_and_is_reported() -> None:
    r = _head_on("s3").run()
    assert not r.terminated and r.reason == "loop cap reached" and r.loops == 40
    assert set(r.records[0].branches) == {"route_blocked"}
    assert r.paths[0] == [(3, 0)] * 41


def test_head_on_fixed_replans_and_finishes() -> None:
    r = _head_on("s3-replan").run()
    assert r.terminated and r.visited == 9 and r.collisions["total"] == 0


# -- Def. 2.4 on a real map ---------------------------------------------------------------------
def test_check_budget_robot_stays_and_continues_next_loop() -> None:
    params = PARAMS.replace(max_bfs_checks=5)
    world = World.build(FIG1, params)
    r = simulate(FIG1, params, robots=3, situation=2, seed=2, world=world)
    assert r.terminated and r.visited == r.V_a
    waits = [(rec, i) for rec in r.records for i, b in enumerate(rec.branches)
             if b == "route_incomplete"]
    assert waits
    for rec, i in waits:
        assert rec.choices[i] == rec.positions[i] and rec.checks[i] <= 5
        nxt = r.records[rec.loop + 1]
        assert nxt.flags[i] == 1  # f_i(k+1) = 1: the robot keeps priority while planning


# -- collision rule and Ass. 2.7 ----------------------------------------------------------------
def test_robots_that_could_choose_one_vertex_are_communication_neighbours() -> None:
    adj = WORLD.adjacency
    r = simulate(FIG1, robots=13, situation=2, seed=5, world=WORLD)
    pairs = 0
    for rec in r.records:
        for i in range(13):
            for j in range(i + 1, 13):
                if set(adj[rec.positions[i]]) & set(adj[rec.positions[j]]):
                    pairs += 1
                    assert j in rec.comm[i] and i in rec.comm[j]
    assert pairs > 0


def test_no_robot_enters_an_occupied_vertex() -> None:
    r = simulate(FIG1, robots=13, situation=1, seed=3, world=WORLD)
    for rec in r.records[:-1]:
        occupied = set(rec.positions)
        for p, c in zip(rec.positions, rec.choices, strict=True):
            assert c == p or c not in occupied
    assert r.collisions == {"same_vertex": 0, "swap": 0, "follow": 0, "overlap": 0, "total": 0}


def test_unordered_variant_collides_and_the_independent_count_sees_it() -> None:
    hits = sum(simulate(FIG1, algorithm="s3-unordered", robots=13, seed=s,
                        world=WORLD).collisions["total"] for s in range(3))
    assert hits > 0


# -- determinism, traces, replay ---------------------------------------------------------------
def test_same_seed_same_json_and_trace() -> None:
    a = simulate(FIG1, robots=4, situation=2, seed=11, world=WORLD)
    b = simulate(FIG1, robots=4, situation=2, seed=11, world=WORLD)
    assert json.dumps(a.summary()) == json.dumps(b.summary())
    assert trace_lines(a) == trace_lines(b)
    c = simulate(FIG1, robots=4, situation=2, seed=12, world=WORLD)
    assert trace_lines(a) != trace_lines(c)


def test_replay_reproduces_and_detects_tampering(tmp_path) -> None:
    r = simulate(FIG1, robots=3, situation=1, seed=4, world=WORLD)
    path = tmp_path / "run.jsonl"
    path.write_text("\n".join(trace_lines(r)) + "\n")
    again = replay(path)
    assert again.summary() == json.loads(json.dumps(r.summary()))
    assert again.paths == r.paths
    lines = trace_lines(r)
    loop3 = json.loads(lines[4])
    assert loop3["loop"] == 3
    p = loop3["positions"][0]
    loop3["choices"][0] = [p[0] + 5, p[1]]  # not a neighbour: outside eq. (1)'s support
    lines[4] = json.dumps(loop3)
    with pytest.raises(ReplayError, match="loop 3 robot 0"):
        replay(lines)


def test_position_at_is_continuous_across_loops() -> None:
    r = simulate(FIG1, robots=2, seed=1, world=WORLD)
    for k in range(min(r.loops - 1, 30)):
        d = r.records[k].duration
        end = r.position_at(0, k, d)
        start = r.position_at(0, k + 1, 0.0)
        assert end[:2] == pytest.approx(start[:2]) and end[2] == pytest.approx(start[2])
        assert r.position_at(0, k, 0.0)[:2] == pytest.approx(WORLD.xy[r.paths[0][k]])
    assert r.search_time == pytest.approx(sum(rec.duration for rec in r.records[:-1]))


# -- bad input ------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, message", [
    ({"robots": 0}, "positive integer"),
    ({"robots": 14}, "only 13 start places"),
    ({"situation": 3}, "situation must be 1 or 2"),
    ({"algorithm": "s9"}, "unknown algorithm"),
])
def test_bad_arguments_raise_input_error(kwargs, message) -> None:
    with pytest.raises(InputError, match=message):
        simulate(FIG1, **kwargs, world=WORLD)


def test_start_that_is_not_accessible_is_an_input_error() -> None:
    m = corridor(5, starts=[(0.0, 0.0), (1.5, 0.0)])
    with pytest.raises(InputError, match="not on a grid vertex"):
        simulate(m, robots=2)
    m = SearchMap(area=box(-0.5, -0.5, 4.5, 0.5), starts=((4.0, 0.0), (0.0, 0.0)),
                  obstacles=(box(0.2, -0.5, 0.6, 0.0),), grid_origin=(0.0, 0.0))
    with pytest.raises(InputError, match="not an accessible vertex"):
        simulate(m, robots=2)


def test_target_outside_free_area_is_an_input_error() -> None:
    with pytest.raises(InputError, match="not in the free area"):
        simulate(corridor(5, targets=[(2.0, 3.0)]), robots=1)


def test_map_without_starts_uses_the_bottom_right_corner() -> None:
    m = SearchMap(area=box(-0.5, -0.5, 5.5, 3.0), name="room")
    r = simulate(m, robots=2, situation=2, seed=0)
    assert r.starts_generated and r.terminated
    world = World.build(m, PARAMS, robots=2)
    dist = {v: np.hypot(x - 5.5, y + 0.5) for v, (x, y) in world.xy.items()}
    nearest = sorted(dist.values())[:2]
    assert [dist[s] for s in r.starts] == pytest.approx(nearest)
    assert r.starts[0] != r.starts[1]


# -- the whole of Figure 1: S3, 1..13 robots, situations I and II -----------------------------
@pytest.mark.parametrize("situation", [1, 2])
@pytest.mark.parametrize("robots", range(1, 14))
def test_s3_completes_on_paper_fig1(robots: int, situation: int) -> None:
    r = simulate(FIG1, PARAMS, robots=robots, situation=situation, seed=robots, world=WORLD)
    assert r.terminated
    assert r.collisions["total"] == 0 and r.collisions["follow"] == 0
    assert len(r.targets_found) == len(FIG1.targets)
    for f in r.targets_found:  # each found within r_st of the finder
        assert f["distance_m"] <= PARAMS.r_st + 1e-9
        assert r.paths[f["robot"]][f["loop"]] == tuple(f["vertex"])
    if situation == 2:
        assert r.visited == len(WORLD.V_a)


def test_independent_collision_count_by_hand() -> None:
    from trisearch.algorithm.checks import discrete_collisions

    a, b, c = (0, 0), (1, 0), (2, 0)
    assert discrete_collisions([[a, b], [b, a]])["swap"] == 1  # swap along an edge
    assert discrete_collisions([[a, b], [c, b]])["same_vertex"] == 1  # one vertex, two robots
    follow = discrete_collisions([[a, b], [b, c]])
    assert follow == {"same_vertex": 0, "swap": 0, "follow": 1, "total": 0}
    assert discrete_collisions([[a, a], [b, b]])["total"] == 0


def test_the_loop_cap_cuts_the_run_exactly_there() -> None:
    """A hang is a failure: the run's loop is bounded by its cap.  A run capped at K loops is
    the uncapped run cut after loop K (same paths up to K), not terminated unless K is where
    the run ends anyway."""
    fig1 = load_builtin("paper-fig1")
    full = simulate(fig1, Params(), algorithm="s3", robots=2, situation=1, seed=3)
    assert full.terminated and full.loops > 10
    for cap in (1, 5, full.loops - 1, full.loops):
        cut = simulate(fig1, Params(), algorithm="s3", robots=2, situation=1, seed=3,
                       max_loops=cap)
        assert (cut.loops, cut.max_loops, cut.terminated) == (cap, cap, cap == full.loops)
        assert cut.reason == (full.reason if cap == full.loops else "loop cap reached")
        assert cut.paths == [p[:cap + 1] for p in full.paths]


@pytest.mark.parametrize("order", [(0, 1, 2), (1, 0, 2), (2, 1, 0)])
def test_a_robot_that_stays_does_not_hide_the_others_collisions(order: tuple[int, ...]) -> None:
    """A robot staying put is skipped, and every robot after it is still examined: a swap of
    two robots and a follow-in are counted wherever the staying robot is in the order."""
    from trisearch.algorithm.checks import discrete_collisions

    a, b, c, d, e = (0, 0), (1, 0), (2, 0), (5, 0), (6, 0)
    swap = {0: [a, a], 1: [b, c], 2: [c, b]}  # robot 0 stays, 1 and 2 swap
    got = discrete_collisions([swap[i] for i in order])
    assert got == {"same_vertex": 0, "swap": 1, "follow": 0, "total": 1}
    follow = {0: [a, a], 1: [d, e], 2: [e, (7, 0)]}  # 1 follows 2 in
    got = discrete_collisions([follow[i] for i in order])
    assert got == {"same_vertex": 0, "swap": 0, "follow": 1, "total": 0}
