"""Tests that close the gaps mutation testing found (issue 13): each would have failed on a
surviving mutant.  Geometry helpers against an independent computation (shapely), once-only
target detection, ``supports`` in records, traces and replay, the BFS budget across resumed
and restarted searches, both branches of the Ass. 2.4 neck merge, the Ass. 2.8 left-turn test
and the scale cap for short rings.  ``python benchmarks/mutation.py`` measures the result.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Point, Polygon, box

from trisearch.algorithm import ReplayError, replay, simulate, trace_lines
from trisearch.algorithm.bfs import bfs_route
from trisearch.assumptions import erosion, passage
from trisearch.assumptions.curvature import _turns_left_somewhere, radius_profile
from trisearch.maps import load_builtin
from trisearch.maps.model import SearchMap
from trisearch.params import Params
from trisearch.strategies import Environment, corridor_environments, environments
from trisearch.verify.continuous import min_separation, segment_distance

COORD = st.floats(-10, 10, allow_nan=False, allow_infinity=False).map(lambda x: round(x, 3))
POINT = st.tuples(COORD, COORD)


@settings(max_examples=200, database=None)
@given(POINT, POINT, POINT, POINT)
def test_segment_distance_equals_shapely(a0, a1, b0, b1) -> None:
    expected = LineString([a0, a1]).distance(LineString([b0, b1])) if a0 != a1 and b0 != b1 \
        else _shapely_distance(a0, a1, b0, b1)
    assert segment_distance(a0, a1, b0, b1) == pytest.approx(expected, abs=1e-9)


def _shapely_distance(a0, a1, b0, b1) -> float:
    ga = Point(a0) if a0 == a1 else LineString([a0, a1])
    gb = Point(b0) if b0 == b1 else LineString([b0, b1])
    return ga.distance(gb)


@pytest.mark.parametrize("a0,a1,b0,b1,d", [
    ((0, 0), (2, 2), (0, 2), (2, 0), 0.0),            # crossing in the middle
    ((0, 0), (1, 0), (0, 5), (1, 5), 5.0),            # parallel, 5 apart
    ((0, 0), (4, 0), (1, 3), (3, 3), 3.0),            # parallel, overlapping in x
    ((0, 0), (1, 0), (3, 0), (4, 0), 2.0),            # collinear, apart
    ((0, 0), (2, 0), (1, 0), (3, 0), 0.0),            # collinear, overlapping
    ((0, 0), (2, 0), (1, 0), (1, 1), 0.0),            # T junction
    ((0, 0), (0, 0), (3, 4), (3, 4), 5.0),            # two points
])
def test_segment_distance_known_answers(a0, a1, b0, b1, d) -> None:
    assert segment_distance(a0, a1, b0, b1) == pytest.approx(d, abs=1e-12)
    assert segment_distance(b1, b0, a1, a0) == pytest.approx(d, abs=1e-12)


def test_min_separation_is_the_true_closest_approach() -> None:
    """paper-fig1, 13 robots: the certified bound lies within v_max dt below the sampled
    minimum, and no robot pair is ever closer (checked independently every 0.005 s)."""
    r = simulate(load_builtin("paper-fig1"), robots=13, seed=3)
    sep = min_separation(r)
    p = r.params
    assert sep.sampled - sep.lower_bound == pytest.approx(p.v_max * sep.dt) or \
        sep.sampled == sep.lower_bound
    i, j = sep.robots
    assert i != j and 0 <= sep.loop < r.loops
    best = math.inf
    for rec in r.records[:60]:
        if not rec.moves:
            continue
        dur = max(m.duration for m in rec.moves)
        for t in np.linspace(0, dur, int(dur / 0.005) + 2):
            xy = [m.pose(t)[:2] for m in rec.moves]
            for a in range(len(xy)):
                for b in range(a + 1, len(xy)):
                    best = min(best, math.dist(xy[a], xy[b]))
    assert best >= sep.lower_bound - 1e-9
    assert sep.lower_bound <= 3 ** 0.5 / 2 * p.a + 1e-9


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_each_target_is_detected_once_and_recorded_where_first_seen(seed: int) -> None:
    """Situation II goes on after detections: a found target must not be detected again,
    and its record (loop, robot, vertex) is that of the first detection."""
    r = simulate(load_builtin("paper-fig1"), robots=4, situation=2, seed=seed)
    first: dict[int, tuple[int, int]] = {}
    for rec in r.records:
        for robot, t in rec.detections:
            assert t not in first, f"target {t} detected again in loop {rec.loop}"
            first[t] = (rec.loop, robot)
    assert sorted(first) == [f["target"] for f in r.targets_found] == list(range(9))
    for f in r.targets_found:
        loop, robot = first[f["target"]]
        assert (f["loop"], f["robot"]) == (loop, robot)
        assert tuple(f["vertex"]) == r.paths[robot][loop]


def test_supports_in_records_traces_and_replay() -> None:
    r = simulate(load_builtin("paper-fig1"), robots=3, seed=4)
    moving = [rec for rec in r.records if rec.stop is None]
    assert moving
    for rec in moving:
        assert len(rec.supports) == len(rec.choices) == 3
        for here, v, support in zip(rec.positions, rec.choices, rec.supports, strict=True):
            # a support is a multiset (equal BFS ties may share a first step) of one-step moves
            assert v in support
            assert all(w == here or w in r.grid.neighbours(here) for w in support)
    assert any(len(s) > 1 for rec in moving for s in rec.supports)
    lines = trace_lines(r)
    loop1 = json.loads(lines[1])
    assert loop1["supports"] == [[list(v) for v in s] for s in moving[0].supports]
    replay(lines, search_map=load_builtin("paper-fig1"))
    tampered = dict(loop1, supports=[s[:1] for s in loop1["supports"]])
    if tampered != loop1:
        with pytest.raises(ReplayError, match="supports"):
            replay([lines[0], json.dumps(tampered), *lines[2:]],
                   search_map=load_builtin("paper-fig1"))


LINE = {(i, 0): tuple(w for w in ((i - 1, 0), (i + 1, 0)) if 0 <= w[0] < 12)
        for i in range(12)}


@pytest.mark.parametrize("budget", [1, 2, 3, 5])
def test_bfs_budget_is_kept_across_resumed_searches(budget: int) -> None:
    """A search needing 10 checks, resumed every loop: no call uses more than the budget,
    and the calls together use exactly the checks of one unbounded search."""
    visited = {(i, 0) for i in range(11)}
    full = bfs_route((0, 0), [(1, 0)], visited, LINE)
    assert full.status == "found" and full.route[-1] == (11, 0)
    used, progress, status = [], None, "incomplete"
    while status == "incomplete":
        res = bfs_route((0, 0), [(1, 0)], visited, LINE, budget=budget, progress=progress)
        assert res.checks <= budget
        used.append(res.checks)
        status, progress = res.status, res.progress
    assert res.route == full.route and sum(used) == full.checks
    assert len(used) == math.ceil(full.checks / budget)
    # the finished search's tally is the checks of every call (BfsProgress.checks)
    assert progress.checks == full.progress.checks == full.checks == 10


@settings(max_examples=12, database=None)
@given(env=st.one_of(environments(max_cells=5, robots=(1, 4)),
                     corridor_environments(rooms=(2, 3), robots=(2, 3))),
       budget=st.integers(1, 4), algorithm=st.sampled_from(["s3", "s3-replan", "s3-v1"]),
       seed=st.integers(0, 2**32 - 1))
def test_bfs_checks_per_loop_never_exceed_the_budget(env: Environment, budget: int,
                                                     algorithm: str, seed: int) -> None:
    """Also when a stale search restarts (its free first steps changed) in the same loop."""
    p = env.params.replace(max_bfs_checks=budget)
    r = simulate(env.search_map, p, algorithm=algorithm, robots=env.robots, situation=2,
                 seed=seed)
    assert r.terminated
    for rec in r.records:
        assert all(0 <= c <= budget for c in rec.checks), (rec.loop, rec.checks)


def test_neck_merge_keeps_far_erosion_necks_and_drops_near_ones(monkeypatch) -> None:
    """check_2_4 adds an erosion neck to the chord witnesses unless one is within w of it."""
    params = Params()
    w = passage.passage_width(params)
    wide = SearchMap(area=box(0, 0, 20, 20), obstacles=(box(3, 3, 17, 17),), name="ring")
    gap = SearchMap(area=box(0, 0, 20, 20),
                    obstacles=(box(3, 3, 17, 17), box(17 + 0.8 * w, 3, 19.5, 17)), name="gap")
    assert passage.check_2_4(wide, params).holds  # 3 m all round: no narrow place
    chords = passage.check_2_4(gap, params).witnesses
    assert chords and all(c.geom_type == "LineString" for c in chords)
    far = LineString([(1, 18), (1.5, 18.5)])  # nowhere near a chord
    monkeypatch.setattr(passage, "_erosion_necks", lambda fs, w_: [(far, "far neck")])
    res = passage.check_2_4(wide, params)
    assert not res.holds and "far neck" in res.detail and len(res.witnesses) == 1
    both = passage.check_2_4(gap, params)  # chord witnesses exist: the far neck is kept
    assert len(both.witnesses) == len(chords) + 1 and "far neck" in both.detail
    near = LineString(list(chords[0].coords))  # a neck at a chord: the same place
    monkeypatch.setattr(passage, "_erosion_necks", lambda fs, w_: [(near, "near neck")])
    again = passage.check_2_4(gap, params)
    assert len(again.witnesses) == len(chords) and "near neck" not in again.detail


def _ring(points: list[tuple[float, float]]) -> np.ndarray:
    return np.asarray(points + points[:1], dtype=float)


@pytest.mark.parametrize("points,left", [
    ([(0, 0), (1, 0), (1, 1), (0, 1)], True),                       # CCW square: all left
    ([(0, 0), (0, 1), (1, 1), (1, 0)], False),                      # CW square: all right
    ([(0, 0), (0, 3), (3, 3), (3, 0), (2, 0), (2, 1), (1, 1), (1, 0)], True),  # CW with a notch
    ([(0, 0), (2, 0), (2, 0.001), (0, 0.001)], True),              # thin CCW sliver
    ([(0, 0), (5, 0), (5, 1)], True),                               # CCW triangle
    ([(0, 0), (5, 1), (5, 0)], False),                              # CW triangle
    ([(0, 0), (1, 0), (2, 0)], False),                              # degenerate (collinear)
])
def test_turns_left_somewhere(points, left) -> None:
    assert _turns_left_somewhere(_ring(points)) is left


@pytest.mark.parametrize("radius", [0.2, 0.25, 0.3])
def test_short_rings_are_read_at_a_capped_scale(radius: float) -> None:
    """A ring shorter than 6 s0 is read at scale length / 6: a small circle (r_st / 4 =
    0.325 m would be wider than the ring allows) still reads its own radius."""
    t = np.linspace(0, 2 * np.pi, 129)
    ring = np.c_[radius * np.cos(t), radius * np.sin(t)]
    for refine in (True, False):
        _, r, dl = radius_profile(ring, 0.325, refine=refine)
        assert np.all(np.abs(r - radius) < 0.02 * radius), (refine, r.min(), r.max())
        assert dl == pytest.approx(2 * np.pi * radius / 6 / 16, rel=0.05)


@pytest.mark.parametrize("paths,expected", [
    ([[(0, 0), (1, 0)], [(2, 0), (2, 0)]], (0, 0, 0)),          # one moves, one stays
    ([[(0, 0), (1, 0)], [(1, 0), (0, 0)]], (0, 1, 0)),          # swap along an edge
    ([[(0, 0), (1, 0)], [(2, 0), (1, 0)]], (1, 0, 0)),          # both enter one vertex
    ([[(0, 0), (1, 0)], [(1, 0), (2, 0)]], (0, 0, 1)),          # robot 0 follows robot 1 in
    ([[(0, 0), (1, 0)], [(1, 0), (1, 0)]], (1, 0, 0)),          # enters an occupied vertex
    ([[(0, 0)], [(0, 0)], [(0, 0)]], (2, 0, 0)),                 # three on one vertex
    ([[(0, 0), (1, 0), (0, 0)], [(1, 0), (0, 0), (1, 0)]], (0, 2, 0)),  # two swaps
    ([], (0, 0, 0)),
])
def test_discrete_collisions_known_answers(paths, expected) -> None:
    from trisearch.algorithm.checks import discrete_collisions

    got = discrete_collisions(paths)
    assert (got["same_vertex"], got["swap"], got["follow"]) == expected
    assert got["total"] == expected[0] + expected[1]


def test_summary_rounds_to_micro_units() -> None:
    r = simulate(load_builtin("paper-fig1"), robots=3, seed=2)
    s = r.summary()
    assert s["search_time_s"] == round(r.search_time, 6)
    assert s["distance_per_robot_m"] == [round(d, 6) for d in r.distances]
    assert s["visited_fraction"] == round(r.visited / r.V_a, 6)
    assert s["collisions"] == r.collisions and s["loops"] == r.loops


@pytest.mark.parametrize("budget", [2, 3, 5])
def test_budget_is_shared_by_a_stale_search_and_its_restart(budget: int) -> None:
    """A resumed search that finds nothing is restarted afresh in the same loop: both
    together may use at most the loop's budget (the restart gets what is left)."""
    from collections import deque

    from trisearch.algorithm.bfs import BfsProgress
    from trisearch.algorithm.choose import ChoiceView, choose
    from trisearch.algorithm.variants import get_variant

    visited = frozenset((i, 0) for i in range(11))
    # a stale search whose tree already holds the whole line: one check ((2, 0), breadth 2;
    # breadth 1 costs none), then nothing is left to discover
    father = {(i, 0): (i - 1, 0) if i else None for i in range(11)}
    stale = BfsProgress((0, 0), ((1, 0),), father, deque([(2, 0)]), 0,
                        {(i, 0): i for i in range(11)})
    view = ChoiceView(position=(0, 0), free=((1, 0),), visited=visited, adjacency=LINE,
                      flag=True, progress=stale, budget=budget)
    c = choose(view, get_variant("s3"))
    assert c.branch == "route_incomplete" and c.support == ((0, 0),)
    assert c.checks == budget  # 1 on the stale search, budget - 1 on the fresh one
    assert c.progress is not None and c.progress.checks == budget - 1  # the fresh search


def test_min_separation_without_moves_is_the_documented_sentinel() -> None:
    """Two robots, stopped in loop 0 (both targets within r_st of the starts): no move, so no
    pair is compared: infinite distance, loop -1, robots (-1, -1)."""
    m = load_builtin("paper-fig1")
    m = m.with_(targets=m.starts[:2])
    r = simulate(m, robots=2, seed=0)
    assert r.loops == 0
    sep = min_separation(r)
    assert (sep.lower_bound, sep.loop, sep.robots) == (math.inf, -1, (-1, -1))


def test_continuous_check_of_a_run_without_records_uses_its_clearance() -> None:
    from types import SimpleNamespace

    from trisearch.verify.checks import check_continuous_collisions

    far = SimpleNamespace(records=None, params=Params(),
                          clearance=SimpleNamespace(min_distance=0.866, overlaps=0))
    assert check_continuous_collisions(None, far) == []
    near = SimpleNamespace(records=None, params=Params(),
                           clearance=SimpleNamespace(min_distance=0.3, overlaps=2))
    (msg,) = check_continuous_collisions(None, near)
    assert "0.3000" in msg and "2 overlapping" in msg


def _gaps_map(n: int, gap: float) -> SearchMap:
    """A 40 m x 10 m room crossed by a wall of n + 1 blocks at y 4-6 with n gaps of ``gap``
    between them (and 1.0 m, also narrow, at each end)."""
    blocks, x = [], 1.0
    width = (38.0 - n * gap) / (n + 1)
    for _ in range(n + 1):
        blocks.append(box(x, 4, x + width, 6))
        x += width + gap
    return SearchMap(area=box(0, 0, 40, 10), obstacles=tuple(blocks), name="gaps")


@pytest.mark.parametrize("n", [1, 2, 6])
def test_2_4_lists_three_places_then_counts_the_rest(n: int) -> None:
    params = Params()
    res = passage.check_2_4(_gaps_map(n, 0.5 * passage.passage_width(params)), params)
    assert not res.holds and len(res.witnesses) == n + 2  # n gaps and the two ends
    assert res.detail.startswith(f"{n + 2} passage(s) not wider")
    assert (f", {n + 2 - 3} more" in res.detail) is (n + 2 > 3)
    assert res.detail.count(" m at (") == min(3, n + 2)


@pytest.mark.parametrize("obstacles", [
    (Polygon([(9, 0), (10, 1), (9, 2), (8, 1)]),),                       # touches the wall
    (box(4, 4, 6, 6), Polygon([(6, 5), (7, 4), (8, 5), (7, 6)])),        # two touching
])
def test_2_4_obstacles_touching_at_a_point_leave_a_pinch(obstacles) -> None:
    """Touching at one point pinches A_d: a passage far narrower than w is reported."""
    m = SearchMap(area=box(0, 0, 20, 10), obstacles=obstacles, name="touch")
    res = passage.check_2_4(m, Params())
    assert not res.holds and res.measured < 0.3 * passage.passage_width(Params())


def test_chain_from_engine_defaults_symmetry_and_the_map_name() -> None:
    from trisearch.algorithm import Engine, World
    from trisearch.markov import analyse, example
    from trisearch.markov.chain import chain_from_engine

    m, p = example("path-3")
    engine = Engine(World.build(m, p, robots=1), robots=1, situation=2, variant="s1")
    chain = chain_from_engine(engine)
    assert chain.symmetry is True and chain.map_name == m.name
    plain = chain_from_engine(engine, symmetry=False, map_name="other")
    assert plain.symmetry is False and plain.map_name == "other"
    assert analyse(chain).expected_loops == pytest.approx(analyse(plain).expected_loops)


def test_documented_defaults_of_priority_key_and_build_chain() -> None:
    from trisearch.algorithm.priority import priority_key
    from trisearch.markov import example
    from trisearch.markov.chain import build_chain

    assert priority_key(True, (0.0, 0.0)) == (0, 0, 0, 0)
    assert priority_key(False, (2.0, 1.0), 5) == (1, -2 * 10**9, -(10**9), 5)
    m, p = example("path-3")
    assert build_chain(m, p, situation=2).robots == 1


@pytest.mark.parametrize("width,depth,narrow", [
    (0.5, 0.3, False), (0.8, 0.45, False),   # shallow notches are alcoves, not passages
    (0.5, 1.5, True), (0.8, 2.0, True),      # deep narrow slots are dead-end passages
])
def test_2_4_notch_depth_decides_whether_it_is_a_passage(width, depth, narrow) -> None:
    """A slot of width ``width`` w and depth ``depth`` w in the top wall of a room: the two
    sides face each other only when the way round the slot's end exceeds their distance by w
    (the arc position of the facing point must be exact for that)."""
    params = Params()
    w = passage.passage_width(params)
    half, d = width * w / 2, depth * w
    area = Polygon([(0, 0), (10, 0), (10, 5), (5 + half, 5), (5 + half, 5 + d),
                    (5 - half, 5 + d), (5 - half, 5), (0, 5)])
    res = passage.check_2_4(SearchMap(area=area, name="slot"), params)
    assert res.holds is not narrow
    if narrow:
        assert res.measured == pytest.approx(width * w)
    else:
        assert res.measured is None


def _pixel_disc(radius: float, res: float):  # noqa: ANN202
    from shapely.ops import unary_union

    n = int(radius / res) + 2
    return unary_union([box(i * res, j * res, (i + 1) * res, (j + 1) * res)
                        for i in range(-n, n) for j in range(-n, n)
                        if ((i + 0.5) * res) ** 2 + ((j + 0.5) * res) ** 2 <= radius ** 2])


def test_2_8_raster_reading_scales_with_the_map() -> None:
    """The raster rule is dimensionally consistent: the same pixel disc at twice the size,
    pixel size and r_st reads exactly twice the radius (the staircase noise term is a
    curvature times a scale squared)."""
    from trisearch.assumptions.curvature import check_2_8

    readings = []
    for k in (1, 2):
        m = SearchMap(area=_pixel_disc(3.0 * k, 0.05 * k), name="disc",
                      raster_resolution=0.05 * k)
        readings.append(check_2_8(m, Params(r_st=1.3 * k, r_so=1.3 * k)).measured)
    assert readings[1] == pytest.approx(2 * readings[0], rel=1e-6)
    assert 0.85 * 3.0 < readings[0] < 3.0  # and it reads a radius near the disc's


@pytest.mark.parametrize("rooms", [2, 3, 4])
def test_erosion_necks_one_per_cut(rooms: int) -> None:
    """Rooms in a row joined by corridors narrower than w: eroding by w/2 leaves one piece per
    room, and every cut between them is reported (rooms - 1 necks)."""
    from shapely.ops import unary_union

    w = passage.passage_width(Params())
    parts = [box(10 * k, 0, 10 * k + 5, 5) for k in range(rooms)]
    parts += [box(10 * k + 5, 2, 10 * k + 10, 2 + 0.5 * w) for k in range(rooms - 1)]
    necks = erosion._erosion_necks(unary_union(parts), w)
    assert len(necks) == rooms - 1
    assert all("cuts it near" in why for _, why in necks)


def test_2_4_a_passage_exactly_at_the_reach_is_measured() -> None:
    """Facing parts exactly 2 w apart are still within the search reach: measured = 2 w."""
    w = passage.passage_width(Params())
    m = SearchMap(area=box(0, 0, 20, 10), obstacles=(box(5, 2 * w, 15, 6),), name="reach")
    res = passage.check_2_4(m, Params())
    assert res.holds and res.measured == pytest.approx(2 * w, abs=1e-12)


def test_max_r_st_2_8_finds_the_radius_of_a_round_room() -> None:
    """A round room of radius 1 m fails 2.8 at r_st = 1.3 m; the largest r_st at which it
    holds is found by bisection just below 1 m (within the 5 % vector tolerance)."""
    from trisearch.assumptions.curvature import check_2_8, max_r_st_2_8
    from trisearch.assumptions.geometry import free_space

    m = SearchMap(area=Point(0, 0).buffer(1.0, quad_segs=64), name="round")
    params = Params()
    assert not check_2_8(m, params).holds
    best = max_r_st_2_8(free_space(m), params, None, fails_at_r_st=True)
    assert best is not None and 0.9 < best <= 1.06
    assert check_2_8(m, params.replace(r_st=best)).holds


def test_2_4_to_change_counts_a_gap_of_exactly_2_r_safe_as_passable() -> None:
    """Gaps of 0.3 m (shut: < 2 r_safe), exactly 0.6 m = 2 r_safe (a robot just passes) and
    1 m: the passable ones are 0.6 and 1 m, so 2.4 would need a < 0.6 - 0.6 = 0 m."""
    m = SearchMap(area=box(0, 0, 20, 10), obstacles=(box(0.6, 2, 8, 8), box(8.3, 2, 19, 8)),
                  name="gaps")
    res = passage.check_2_4(m, Params())
    assert sorted(round(pl["width"], 9) for pl in res.places) == [0.3, 0.6, 1.0]
    assert "1 gap(s) are narrower than 2 r_safe" in res.to_change
    assert res.to_change.endswith("among the passable ones no grid size fits (it would need "
                                  "a < 0 m or less)")  # advice stays inside a > 0 (issue 20)


# -- survivors of `mutation.py --sample 12 --seed 2026` (benchmarks/README.md) ---------------

def test_no_route_with_visited_neighbours_takes_one_of_them_and_lowers_the_flag() -> None:
    """eq. (1), last case with the replan fix: no unvisited vertex is reachable through the
    free neighbours, so f_i(k+1) = 0 (no route is followed) and the option is any free visited
    neighbour, c_v.  A flag left up would give the robot a choosing priority it has not."""
    from trisearch.algorithm.choose import ChoiceView, choose
    from trisearch.algorithm.variants import get_variant

    visited = frozenset((i, 0) for i in range(6))  # (6, 0) .. (11, 0) are unvisited
    # at (3, 0); (4, 0) is taken by a robot: the way to the unvisited part is shut
    for flag in (True, False):
        view = ChoiceView(position=(3, 0), free=((2, 0),), visited=visited, adjacency=LINE,
                          flag=flag)
        for name in ("s3-replan", "s3-v1"):
            c = choose(view, get_variant(name))
            assert (c.branch, c.support, c.flag, c.route) == ("v_no_route", ((2, 0),), False,
                                                              ())
            assert c.checks > 0
        lit = choose(view, get_variant("s3"))  # the paper: it stays, flag down
        assert (lit.branch, lit.support, lit.flag) == ("no_route", ((3, 0),), False)


def test_a_hand_made_search_in_progress_has_done_no_checks() -> None:
    """BfsProgress is public: one built with the defaults (as start_bfs builds it) has done 0
    checks, so the first incomplete resume records exactly the checks it used."""
    from collections import deque

    from trisearch.algorithm.bfs import BfsProgress, start_bfs

    made = BfsProgress((0, 0), ((1, 0),), {(0, 0): None, (1, 0): (0, 0)}, deque([(1, 0)]),
                       depth={(0, 0): 0, (1, 0): 1})
    assert made.checks == 0 and made.found == ()
    assert made == start_bfs((0, 0), ((1, 0),))
    visited = {(i, 0) for i in range(11)}
    res = bfs_route((0, 0), [(1, 0)], visited, LINE, budget=3, progress=made)
    assert res.status == "incomplete" and res.checks == 3 and res.progress.checks == 3


def test_progress_depth_is_the_breadth() -> None:
    """BfsProgress.depth is the breadth of every discovered vertex: on a line (and on the
    hexagonal grid, the lattice distance) it is the distance from the origin."""
    from trisearch.grid import TriGrid

    visited = {(i, 0) for i in range(11)}
    res = bfs_route((0, 0), [(1, 0)], visited, LINE, budget=4)
    assert res.status == "incomplete"
    assert res.progress.depth == {(i, 0): i for i in range(7)}  # breadth 1 is free
    verts = {(i, j) for i in range(-4, 5) for j in range(-4, 5) if abs(i + j) <= 4}
    adj = {v: tuple(w for w in TriGrid.neighbours(v) if w in verts) for v in verts}
    res = bfs_route((0, 0), adj[(0, 0)], verts - {(4, 0)}, adj, budget=40)
    assert res.status == "incomplete"
    for v, d in res.progress.depth.items():
        assert d == max(abs(v[0]), abs(v[1]), abs(v[0] + v[1])), v
    assert max(res.progress.depth.values()) >= 3


def _one_loop(moves: list[tuple[tuple[float, float], tuple[float, float]]],
              failed: tuple = ()):  # noqa: ANN202
    """A stand-in run of one loop in which robot i moves from moves[i][0] to moves[i][1]."""
    from types import SimpleNamespace

    from trisearch.algorithm.motion import plan_move

    p = Params()
    mv = tuple(plan_move(a, b, 0.0, p) for a, b in moves)
    rec = SimpleNamespace(stop=None, moves=mv, loop=0, failed=failed)
    return SimpleNamespace(robots=len(moves), params=p, records=[rec])


def test_min_separation_of_two_robots_far_and_near() -> None:
    """Two robots moving side by side: a pair whose segments stay >= 2 r_rob + a = 1.5 m apart
    is reported at its exact segment distance; a nearer pair is sampled, and its certified
    bound is the sampled distance less v_max dt."""
    p = Params()
    assert 2 * p.r_rob + p.a == 1.5
    far = min_separation(_one_loop([((0, 0), (1, 0)), ((0, 1.6), (1, 1.6))]))
    assert (far.lower_bound, far.sampled, far.loop, far.robots) == (1.6, 1.6, 0, (0, 1))
    assert far.lower_bound == pytest.approx(
        LineString([(0, 0), (1, 0)]).distance(LineString([(0, 1.6), (1, 1.6)])))
    near = min_separation(_one_loop([((0, 0), (1, 0)), ((0, 1.0), (1, 1.0))]))
    assert near.sampled == pytest.approx(1.0) and near.robots == (0, 1)
    assert near.lower_bound == pytest.approx(1.0 - p.v_max * near.dt)


@pytest.mark.parametrize("gone", [0, 1])
def test_min_separation_leaves_out_only_the_vanished_robot(gone: int) -> None:
    """Robot ``gone`` has vanished on top of another robot (distance 0, not a collision); the
    remaining pair, 1.6 m apart, is still compared."""
    others = [r for r in range(3) if r != gone]
    where = {others[0]: (0.0, 0.0), others[1]: (0.0, 1.6), gone: (0.0, 0.0)}
    moves = [(where[r], (where[r][0] + 1, where[r][1])) for r in range(3)]
    sep = min_separation(_one_loop(moves, failed=((gone, "vanish"),)))
    assert sep.robots == tuple(others) and sep.lower_bound == pytest.approx(1.6)
    stays = min_separation(_one_loop(moves, failed=((gone, "stay"),)))  # a stopped one counts
    assert stays.lower_bound < 0 and gone in stays.robots


@pytest.mark.parametrize("paths,kinds", [
    ([[(0, 0), (1, 0)], [(1, 0), (0, 0)]], ["swap", "swap"]),                # swap (each)
    ([[(0, 0), (1, 0)], [(1, 0), (2, 0)]], ["enters a vertex being left"]),  # follow-in
    ([[(0, 0), (0, 0)], [(1, 0), (2, 0)]], []),                              # apart
    ([[(0, 0), (1, 0), (1, 0)], [(2, 0), (2, 0), (3, 0)]], []),
])
def test_check_discrete_collisions_known_answers(paths, kinds) -> None:
    """The verify check reports every swap and follow-in of hand-made paths (an independent
    oracle of the engine's own counters: robot i entered a vertex robot j stood on)."""
    from types import SimpleNamespace

    from trisearch.algorithm.checks import discrete_collisions
    from trisearch.verify.checks import check_discrete_collisions

    out = check_discrete_collisions(None, SimpleNamespace(paths=paths, fault_report=None))
    assert len(out) == len(kinds) and all(k in m for k, m in zip(kinds, out, strict=True))
    counted = discrete_collisions(paths)
    assert (counted["swap"], counted["follow"]) == (kinds.count("swap") // 2,
                                                    kinds.count("enters a vertex being left"))


def test_check_discrete_collisions_with_a_vanished_robot() -> None:
    """Robot 1 vanishes at loop 1: at loop 1 it still stands where loop 0 took it (robot 0
    arriving there collides); from loop 2 on its vertex is free."""
    from types import SimpleNamespace

    from trisearch.verify.checks import check_discrete_collisions

    report = {"failed": [[1, 1, "vanish"]], "working_at_end": 1}
    clash = [[(0, 0), (1, 0)], [(2, 0), (1, 0)]]
    out = check_discrete_collisions(None, SimpleNamespace(paths=clash, fault_report=report))
    assert len(out) == 1 and "loop 1: two robots on one vertex" in out[0]
    later = [[(0, 0), (1, 0), (2, 0)], [(3, 0), (2, 0), (2, 0)]]
    assert check_discrete_collisions(None, SimpleNamespace(paths=later,
                                                           fault_report=report)) == []
    stays = {"failed": [[1, 1, "stay"]], "working_at_end": 1}
    assert check_discrete_collisions(None, SimpleNamespace(paths=later, fault_report=stays))


@pytest.mark.parametrize("distance,fails", [(0.5, False), (0.5 - 5e-10, False), (0.5 - 1e-9, False),
                                            (0.5 - 2e-9, True), (0.3, True)])
def test_exact_clearance_of_exactly_2_r_rob_passes(distance: float, fails: bool) -> None:
    """Touching (centres exactly 2 r_rob apart) is no collision; the tolerance is 1e-9 m,
    inclusive."""
    from types import SimpleNamespace

    from trisearch.verify.checks import check_continuous_collisions

    run = SimpleNamespace(records=None, params=Params(),
                          clearance=SimpleNamespace(min_distance=distance, overlaps=0))
    assert bool(check_continuous_collisions(None, run)) is fails


@pytest.mark.parametrize("how", ["argument", "environment"])
def test_a_case_with_faults_asked_of_the_kernel_is_the_reference_run(how: str,
                                                                     monkeypatch) -> None:
    """A faulty case asked of the kernel (by argument or by $TRISEARCH_ENGINE) runs on the
    kernel, faults and all: the same run as asking for the reference."""
    from trisearch.algorithm.faults import Faults, RobotFailure
    from trisearch.verify.cases import Case, run_case

    m = load_builtin("paper-fig1")
    faults = Faults((RobotFailure(1, 5, "vanish"),))
    case = Case(m.with_(starts=m.starts[:3]), Params(), "s3", 3, 2, 7, faults, 200)
    engine = "kernel"
    if how == "environment":
        monkeypatch.setenv("TRISEARCH_ENGINE", "kernel")
        engine = None
    got = run_case(case, engine=engine)
    want = simulate(case.search_map, case.params, robots=3, situation=2, seed=7,
                    faults=faults, max_loops=200)
    assert type(got).__name__ == "KernelRun"
    assert got.fault_report["failed"] == [[1, 5, "vanish"]]
    assert got.paths == want.paths and got.summary() == want.summary()


def test_an_empty_verification_has_no_bound_no_cap_and_passes() -> None:
    """MapVerification is public: one built without examples (its defaults) has absorption
    bound 0, loop cap 0 and no faults, and vacuously passes."""
    from trisearch.verify.onmap import MapVerification

    v = MapVerification("nothing", 0, {}, {})
    assert v.passed and (v.bound, v.max_loops_cap, v.faults) == (0, 0, "")
    assert v.to_dict() == {"map": "nothing", "examples": 0, "verdict": "holds",
                           "exit_status": 0, "passed": True, "properties": [],
                           "worst": [], "absorption_bound": 0, "loop_cap": 0, "faults": None}


def test_verify_map_counts_every_example_once_per_property(tmp_path) -> None:
    """Every property is checked on every example; the absorption bound is the formula's at
    the largest robot count drawn, 80 |V_a| 3|V_a| + 10 |V_a| (m + 1)."""
    import re

    from trisearch.algorithm import World
    from trisearch.strategies import MapSpace
    from trisearch.verify.onmap import verify_map

    m = load_builtin("paper-fig1")
    lines: list[str] = []
    found = verify_map(MapSpace.of(m), robots=(1, 3), algorithms=("s3",), situations=(2,),
                       examples=5, seed=2, out=tmp_path, progress=lines.append,
                       write_worst=False)
    assert found.passed and found.examples == 5
    assert [p.examples for p in found.properties.values()] == [5] * len(found.properties)
    assert [p["examples"] for p in found.to_dict()["properties"]] == [5] * len(found.properties)
    most = max(int(g.group(1)) for g in (re.search(r"(\d+) robot\(s\)", s) for s in lines) if g)
    n = len(World.build(m, Params(), robots=most).V_a)
    assert found.bound == 80 * n * 3 * n + 10 * n * (most + 1)
    assert found.max_loops_cap > 0


def test_verify_map_defaults_draw_both_situations_and_the_seed_decides(tmp_path) -> None:
    """By default both situations are drawn (I and II, nothing else); the search is
    reproducible from ``seed`` and another seed draws other examples."""
    from trisearch.strategies import MapSpace
    from trisearch.verify.onmap import verify_map

    space = MapSpace.of(load_builtin("paper-fig1"))

    def lines(seed: int) -> list[str]:
        out: list[str] = []
        verify_map(space, robots=(1, 1), algorithms=("s3",), examples=6, seed=seed,
                   out=tmp_path / str(seed), progress=out.append, write_worst=False)
        # each example is announced ("example k: running ...") and then reported
        assert len([s for s in out if ": running " in s]) == 6
        return [s for s in out if ": running " not in s]

    first = lines(1)
    assert len(first) == 6
    situations = {s.split("situation ")[1].split(",")[0] for s in first}
    assert situations == {"I", "II"}
    assert lines(1) == first
    assert lines(2) != first


def test_facing_chords_without_chords_are_empty_k_by_2_arrays() -> None:
    """The documented shapes hold when nothing faces: (0, 2) points, (0, 2) points and (0, 2)
    integer ring numbers (an open 10 m square: its sides are farther apart than the reach)."""
    from trisearch.assumptions.geometry import free_space

    w = passage.passage_width(Params())
    fs = free_space(SearchMap(area=box(0, 0, 10, 10), name="open"))
    p, q, rings = passage.facing_chords(fs, w, 2 * w)
    assert p.shape == q.shape == rings.shape == (0, 2)
    assert rings.dtype.kind == "i" and p.dtype.kind == q.dtype.kind == "f"
    p2, q2, r2 = passage.facing_chords(free_space(_gaps_map(1, 0.5 * w)), w, 2 * w)
    assert len(p2) > 0 and p2.shape == q2.shape == r2.shape == (len(p2), 2)


@pytest.mark.parametrize("extra,narrow", [(0.0, False), (1e-6, True)])
def test_2_4_a_notch_exactly_half_w_deep_is_an_alcove(extra: float, narrow: bool) -> None:
    """A slot w wide: its mouth corners face each other when the way round the slot, 2 D + w,
    exceeds kappa d = 2 w, strictly: a slot exactly w / 2 deep is an alcove, a deeper one a
    dead-end passage of width w."""
    params = Params()
    w = passage.passage_width(params)
    half, d = w / 2, w / 2 + extra * w
    area = Polygon([(0, 0), (10, 0), (10, 5), (5 + half, 5), (5 + half, 5 + d),
                    (5 - half, 5 + d), (5 - half, 5), (0, 5)])
    res = passage.check_2_4(SearchMap(area=area, name="slot"), params)
    assert res.holds is not narrow
    assert (res.measured is None) is not narrow
    if narrow:
        assert res.measured == pytest.approx(w)


@pytest.mark.parametrize("off", [0.0, 100.0])
def test_2_4_a_side_slot_and_its_corridor_are_two_passages(off: float) -> None:
    """A 1 m corridor between two rooms with a 0.8 m dead-end slot off its middle: the slot's
    chords run across the corridor's, so they are two passages (widest first), wherever the
    map lies (the grouping compares chord directions q - p, not positions)."""
    from shapely.ops import unary_union

    parts = [box(0, 0, 6, 6), box(14, 0, 20, 6), box(6, 2.5, 14, 3.5), box(9.6, 3.5, 10.4, 7)]
    area = unary_union([shapely_translate(b, off, off) for b in parts])
    res = passage.check_2_4(SearchMap(area=area, name="tee"), Params())
    assert not res.holds and len(res.witnesses) == 2
    assert [round(pl["width"], 9) for pl in res.places] == [1.0, 0.8]
    assert res.measured == pytest.approx(0.8)
    corridor, slot = res.places  # a place's length: how far its chords slide along it
    assert corridor["length"] == pytest.approx(8.0) and 1.5 < slot["length"] < 3.5


def shapely_translate(g, dx: float, dy: float):  # noqa: ANN201
    from shapely.affinity import translate

    return translate(g, dx, dy)


def test_2_4_to_change_names_the_r_safe_that_would_open_the_gaps() -> None:
    """Gaps of 0.3 m are shut (< 2 r_safe = 0.6 m): r_safe below half the widest, 0.15 m,
    would open them.  A gap of exactly 2 r_safe is passable but leaves no room for any grid
    size (a < 0.6 - 0.6 = 0): no grid size helps."""
    m = SearchMap(area=box(0, 0, 20, 10), obstacles=(box(0.6, 2, 8, 8), box(8.3, 2, 19, 8)),
                  name="gaps")
    res = passage.check_2_4(m, Params())
    # r_safe < 0.15 m would open them, but Def. 2.2 needs r_safe >= r_rob + e (issue 20)
    assert "it would need r_safe < 0.15 m, but Def. 2.2 needs r_safe >= r_rob + e = 0.3 m" \
        in res.to_change
    thin = passage.check_2_4(m, Params(r_rob=0.05, e=0.05, r_safe=0.3))
    assert "or r_safe < 0.15 m)" in thin.to_change
    exact = SearchMap(area=box(0, 0, 20, 10), obstacles=(box(0.6, 2, 19, 8),), name="exact")
    res = passage.check_2_4(exact, Params())
    assert not res.holds and sorted(round(pl["width"], 9) for pl in res.places) == [0.6, 1.0]
    assert res.to_change == "no grid size helps: a passage is narrower than 2 r_safe = 0.6 m"


def test_smooth_ring_is_a_closed_ring_near_the_circle() -> None:
    """A circle of radius 5 m smoothed at 0.5 m: a closed ring (last point = first, no
    point repeated), every point within the Gaussian's shrinkage sigma^2 / (2 R) of radius 5."""
    from trisearch.assumptions.curvature import smooth_ring

    t = np.linspace(0, 2 * np.pi, 721)
    ring = np.c_[5 * np.cos(t), 5 * np.sin(t)]
    ring[-1] = ring[0]
    out = smooth_ring(ring, 0.5)
    assert np.array_equal(out[0], out[-1])
    assert np.all(np.hypot(*np.diff(out, axis=0).T) > 1e-6)
    r = np.hypot(out[:, 0], out[:, 1])
    assert np.all(np.abs(r - 5) <= 0.5 ** 2 / (2 * 5) + 1e-3)
    perimeter = float(np.sum(np.hypot(*np.diff(out, axis=0).T)))
    assert perimeter == pytest.approx(2 * np.pi * 5, rel=0.01)


@pytest.mark.parametrize("radius", [1.0, 5.0])
def test_2_8_highlights_the_tightest_place_whether_or_not_it_holds(radius: float) -> None:
    """A round room: the tightest convex place is marked (label with its radius, a point on
    the wall) both when 2.8 fails (1 m < r_st) and when it holds (5 m)."""
    from trisearch.assumptions.curvature import check_2_8
    from trisearch.assumptions.result import fmt_len

    res = check_2_8(SearchMap(area=Point(0, 0).buffer(radius, quad_segs=64), name="round"),
                    Params())
    assert res.holds is (radius > 1.3)
    (h,) = res.highlights
    assert h.label == f"2.8 tightest {fmt_len(res.measured)} m"
    assert res.measured == pytest.approx(radius, rel=0.01)
    assert math.hypot(h.geometry.x, h.geometry.y) == pytest.approx(radius, rel=0.01)


def test_markov_chain_defaults() -> None:
    """MarkovChain is public: built without them, a chain is symmetry-reduced (the default of
    build_chain), named "map", with no time, no engine loops and no info."""
    from trisearch.markov.chain import MarkovChain

    c = MarkovChain([], np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int64),
                    np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), [], "s1", 1, 1)
    assert (c.symmetry, c.map_name, c.seconds, c.leaves, c.info) == (True, "map", 0.0, 0, {})


def test_chain_leaves_count_every_engine_loop_run(monkeypatch) -> None:
    """``MarkovChain.leaves`` is the number of loops the engine ran while the chain was
    built (one per outcome of a transient state, one for each absorbing state's stop loop),
    counted here independently by wrapping Engine.step."""
    from trisearch.algorithm.loop import Engine
    from trisearch.markov import example
    from trisearch.markov.chain import build_chain

    calls = []
    step = Engine.step
    monkeypatch.setattr(Engine, "step", lambda self, chooser=None: calls.append(1)
                        or step(self, chooser))
    for robots, algorithm in ((1, "s1"), (1, "s3")):
        m, p = example("path-3")
        calls.clear()
        chain = build_chain(m, p, robots=robots, algorithm=algorithm, situation=2,
                            symmetry=False)
        absorbing = sum(s is not None for s in chain.stop)
        assert absorbing >= 1 and chain.leaves == len(calls) > absorbing


def test_the_state_cap_defaults_agree() -> None:
    """build_chain, chain_from_engine and ``trisearch markov --max-states`` share one default
    cap (200 000 states, as the CLI's help says)."""
    import inspect

    from trisearch.markov.chain import build_chain, chain_from_engine

    caps = {inspect.signature(f).parameters["max_states"].default
            for f in (build_chain, chain_from_engine)}
    assert caps == {200_000}


@pytest.mark.parametrize("s0", [0.325, 0.5])
def test_radius_profile_refines_up_to_32_s0(s0: float, monkeypatch) -> None:
    """Module docstring of curvature.py: smooth stretches are re-read at s0 sqrt(2)^j *up to
    32 s0*.  A circle of radius 100 m is smooth at every scale, and long enough (length / 6 =
    105 m) not to cap the scale itself: the scales read are s0 sqrt(2)^j up to 32 s0 = s0
    sqrt(2)^10 (that last one in or out by rounding)."""
    from trisearch.assumptions import curvature

    seen: list[float] = []
    windows: list[tuple[int, int, float]] = []
    fit = curvature._fit_curvatures  # every fit, the base scale's and the refinements'

    def spy(rings, k, scales):  # noqa: ANN001, ANN202
        for pts, scale in zip(rings, scales, strict=True):
            seen.append(scale)
            windows.append((len(pts), k, scale))
        return fit(rings, k, scales)

    monkeypatch.setattr(curvature, "_fit_curvatures", spy)
    t = np.linspace(0, 2 * np.pi, 4097)
    ring = np.c_[100 * np.cos(t), 100 * np.sin(t)]
    _, r, _ = curvature.radius_profile(ring, s0)
    length = float(np.sum(np.hypot(*np.diff(ring, axis=0).T)))
    for n, k, scale in windows:  # every scale is read from samples every scale / 16
        assert n == max(math.ceil(length / (scale / 16)), 16) and k == 16
    assert len(seen) in (10, 11) and max(seen) <= 32 * s0 * (1 + 1e-9)
    assert seen[:10] == pytest.approx([s0 * math.sqrt(2) ** j for j in range(10)])
    assert np.all(np.abs(r - 100) < 1.0)


def test_min_separation_goes_on_after_a_far_pair() -> None:
    """Robot 0 is far from robot 1 (2 m) and near robot 2 (1 m): the far pair does not end
    the search among robot 0's pairs; the closest approach is pair (0, 2)."""
    p = Params()
    sep = min_separation(_one_loop([((0, 0), (1, 0)), ((0, 2), (1, 2)), ((0, -1), (1, -1))]))
    assert sep.robots == (0, 2) and sep.sampled == pytest.approx(1.0)
    assert sep.lower_bound == pytest.approx(1.0 - p.v_max * sep.dt)


def test_average_position_of_unsymmetric_points() -> None:
    """p_ave of Def. 2.3 coordinate by coordinate, worked out by hand; and the repulsion
    distances are n^2 times the squared lattice distance of each candidate from it."""
    from fractions import Fraction

    from trisearch.algorithm.repulsion import (
        average_position,
        lattice_sq_norm,
        repulsion_distances_sq,
    )

    pts = [(3, 0), (0, 1), (0, -5)]
    assert average_position(pts) == (Fraction(1), Fraction(-4, 3))
    assert average_position([(1, 2)]) == (1, 2)
    ax, ay = average_position(pts)
    for v, d in zip([(0, 0), (2, -1), (-1, 3)], repulsion_distances_sq([(0, 0), (2, -1), (-1, 3)],
                                                                      pts), strict=True):
        di, dj = 3 * (v[0] - ax), 3 * (v[1] - ay)
        assert di.denominator == dj.denominator == 1
        assert d == lattice_sq_norm(int(di), int(dj))


def test_facing_chords_of_a_slot_mouth_are_its_two_corners() -> None:
    """A slot w wide, just deeper than w / 2: only its two mouth corners face each other,
    so facing_chords gives exactly the two chords between them, one from each corner."""
    from trisearch.assumptions.geometry import free_space

    w = passage.passage_width(Params())
    half, d = w / 2, w / 2 + 1e-6 * w
    area = Polygon([(0, 0), (10, 0), (10, 5), (5 + half, 5), (5 + half, 5 + d),
                    (5 - half, 5 + d), (5 - half, 5), (0, 5)])
    p, q, _ = passage.facing_chords(free_space(SearchMap(area=area, name="slot")), w, 2 * w)
    corners = {(round(5 - half, 9), 5.0), (round(5 + half, 9), 5.0)}
    assert len(p) == 2
    assert {tuple(np.round(x, 9)) for x in p} == corners == {tuple(np.round(x, 9)) for x in q}


def test_2_8_raster_smallest_visible_turn_is_scale_free() -> None:
    """The smallest turn a raster reading can see is 0.98 s0 / threshold radians: a ratio of
    two lengths, so the same pixel disc at twice the size, pixel and r_st sees the same turn,
    and the detail quotes it."""
    from trisearch.assumptions.curvature import check_2_8

    seen = []
    for k in (1, 2):
        m = SearchMap(area=_pixel_disc(3.0 * k, 0.05 * k), name="disc",
                      raster_resolution=0.05 * k)
        res = check_2_8(m, Params(r_st=1.3 * k, r_so=1.3 * k))
        threshold = 1.3 * k - res.tolerance
        deg = res.extra["smallest_visible_turn_deg"]
        assert deg == pytest.approx(math.degrees(0.98 * res.extra["scale"] / threshold))
        assert f"more than about {deg:.0f} " in res.detail
        seen.append(deg)
    assert seen[0] == pytest.approx(seen[1]) and 5 < seen[0] < 60


def test_check_discrete_collisions_names_the_loop_robots_and_vertex() -> None:
    """The messages say exactly which loop the move started in (k - 1 for positions k-1 -> k),
    which robots, and where: a swap in the loop from position 1 to 2, a follow-in in the loop
    from position 2 to 3."""
    from types import SimpleNamespace

    from trisearch.verify.checks import check_discrete_collisions

    paths = [[(0, 0), (0, 0), (1, 0), (1, 0)],
             [(5, 0), (1, 0), (0, 0), (0, 0)],
             [(8, 0), (8, 0), (9, 0), (8, 0)],
             [(7, 0), (7, 0), (8, 0), (9, 0)]]
    out = check_discrete_collisions(None, SimpleNamespace(paths=paths, fault_report=None))
    assert out == ["loop 1: robot 0 swap by robot 1 at (1, 0)",
                   "loop 1: robot 1 swap by robot 0 at (0, 0)",
                   "loop 1: robot 3 enters a vertex being left by robot 2 at (8, 0)",
                   "loop 2: robot 2 swap by robot 3 at (8, 0)",
                   "loop 2: robot 3 swap by robot 2 at (9, 0)"]
