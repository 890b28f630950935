"""eq. (1), Def. 2.3 and the choosing order of §3.1 step 1, on hand-made cases."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest

from trisearch.algorithm.choose import ChoiceView, choose, split_neighbours
from trisearch.algorithm.priority import choosing_order, has_priority
from trisearch.algorithm.repulsion import (
    average_position,
    repulsion_distances_sq,
    repulsion_maximisers,
)
from trisearch.algorithm.variants import VARIANTS, get_variant
from trisearch.errors import InputError
from trisearch.grid import TriGrid

S1, S2, S3 = VARIANTS["s1"], VARIANTS["s2"], VARIANTS["s3"]
REPLAN, FIRST = VARIANTS["s3-replan"], VARIANTS["s3-first-tie"]
C = (0, 0)
RING = tuple(TriGrid.neighbours(C))  # (1,0) (0,1) (-1,1) (-1,0) (0,-1) (1,-1)


def hexagon_adjacency(radius: int = 3) -> dict:
    """Full T grid adjacency on a hexagon of lattice radius ``radius`` around (0, 0)."""
    verts = {(i, j) for i in range(-radius, radius + 1) for j in range(-radius, radius + 1)
             if abs(i + j) <= radius}
    return {v: tuple(w for w in TriGrid.neighbours(v) if w in verts) for v in verts}


ADJ = hexagon_adjacency()
#: the 12 vertices at lattice distance 2 from C
RING2 = {v for v in ADJ if max(abs(v[0]), abs(v[1]), abs(v[0] + v[1])) == 2}


def view(**kw) -> ChoiceView:
    base = dict(position=C, free=RING, visited={C}, adjacency=ADJ)
    base.update(kw)
    return ChoiceView(**base)


# -- eq. (1), first case: c_u with probability 1/|V_u| ----------------------------------------
def test_eq1_unvisited_uniform_without_robot_obstacles() -> None:
    c = choose(view(visited={C, (1, 0)}), S3)
    assert c.branch == "u"
    assert c.support == ((0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1))
    assert {p for _, p in c.distribution} == {Fraction(1, 5)}
    assert c.flag is False


def test_s1_ignores_robot_obstacles_for_repulsion() -> None:
    c = choose(view(repulsion_points=((2, 0),)), S1)
    assert c.branch == "u" and c.support == RING


# -- eq. (1), second case and Def. 2.3: c_u from V_umax ----------------------------------------
def test_def23_single_neighbour_east_pushes_west() -> None:
    # distances^2 (units a^2) from (2, 0): (1,0) 1, (0,1) 3, (-1,1) 7, (-1,0) 9, (0,-1) 7, (1,-1) 3
    assert repulsion_distances_sq(RING, [(2, 0)]) == [1, 3, 7, 9, 7, 3]
    c = choose(view(repulsion_points=((2, 0),)), S2)
    assert c.branch == "umax" and c.support == ((-1, 0),)


def test_def23_two_points_tie_by_hand() -> None:
    # p_ave = mean of (2,0) and (0,2) = lattice (1, 1); n = 2, S = (2, 2); Q(2v - S):
    # (1,0) 4, (0,1) 4, (-1,1) 16, (-1,0) 28, (0,-1) 28, (1,-1) 16  -> max 28 = 4 * 7
    assert repulsion_distances_sq(RING, [(2, 0), (0, 2)]) == [4, 4, 16, 28, 28, 16]
    assert average_position([(2, 0), (0, 2)]) == (1, 1)
    got = repulsion_maximisers(RING, [(2, 0), (0, 2)])
    assert got == ((-1, 0), (0, -1))
    # the same in world metres: both at distance sqrt(7) a from p_ave
    g = TriGrid(a=1.0)
    px, py = g.point((1, 1))
    for v in got:
        x, y = g.point(v)
        assert math.isclose(math.hypot(x - px, y - py), math.sqrt(7))
    c = choose(view(repulsion_points=((2, 0), (0, 2))), S3)
    assert c.branch == "umax" and c.distribution == (((-1, 0), Fraction(1, 2)),
                                                     ((0, -1), Fraction(1, 2)))


def test_def23_symmetric_points_every_candidate_ties() -> None:
    assert repulsion_maximisers(RING, [(2, 0), (-2, 0), (0, 2), (0, -2), (2, -2), (-2, 2)]) \
        == RING


def test_def23_only_unvisited_candidates_count() -> None:
    # (-1, 0) would win, but it is visited: the maximiser is taken among V_u only
    c = choose(view(visited={C, (-1, 0)}, repulsion_points=((2, 0),)), S3)
    assert c.support == ((-1, 1), (0, -1))


def test_def23_no_points_no_repulsion() -> None:
    assert repulsion_maximisers(RING, []) == ()


# -- eq. (1), fourth case: |N_s| = 0 ------------------------------------------------------------
def test_eq1_no_free_neighbour_stays() -> None:
    for variant in (S1, S2, S3):
        c = choose(view(free=()), variant)
        assert c.branch == "stay" and c.support == (C,)


def test_free_neighbours_split_into_vu_and_vv() -> None:
    v_u, v_v = split_neighbours(view(free=((1, 0), (0, 1)), visited={C, (0, 1)}))
    assert v_u == ((1, 0),) and v_v == ((0, 1),)


# -- S1 / S2: only visited neighbours -> c_v ---------------------------------------------------
def test_s1_s2_visited_only_uniform_cv() -> None:
    visited = {C, *RING}
    for variant in (S1, S2):
        c = choose(view(visited=visited, free=((1, 0), (0, -1))), variant)
        assert c.branch == "v" and c.support == ((1, 0), (0, -1)) and c.flag is False


# -- eq. (1), third case: c_r,i from the BFS route ---------------------------------------------
def test_eq1_route_when_all_neighbours_visited_first_tie() -> None:
    visited = {C, *RING}
    c = choose(view(visited=visited), FIRST)
    # breadth 1 all visited; the first vertex of breadth 2 in BFS order is (2, 0) via (1, 0)
    assert c.branch == "route" and c.support == ((1, 0),) and c.route == ((2, 0),)
    assert c.flag is True  # f_i(k+1) = 1


def test_eq1_route_ties_drawn_among_all_nearest_unvisited() -> None:
    visited = {C, *RING}
    c = choose(view(visited=visited), S3)
    assert c.branch == "route" and c.flag is True and c.checks == 12  # breadth 1 is free
    # one option per vertex at breadth 2, each reached through its BFS father
    ends = [c.outcome(n)[1][-1] for n in range(len(c.support))]
    assert sorted(ends) == sorted(RING2) and len(c.support) == 12
    for n in range(12):
        first, rest = c.outcome(n)
        assert first in RING and len(rest) == 1 and rest[0] in ADJ[first]
    assert {p for _, p in c.distribution} == {Fraction(1, 12)}
    # (2, 0) is the father-chain end via (1, 0); (1, 1) is reached first via (1, 0) as well
    assert c.outcome(ends.index((2, 0))) == ((1, 0), ((2, 0),))
    assert c.outcome(ends.index((1, 1))) == ((1, 0), ((1, 1),))


def test_route_is_reused_while_target_unvisited() -> None:
    visited = {C, *RING}
    c = choose(view(visited=visited, flag=True, route=((0, 1), (0, 2))), S3)
    assert c.branch == "route" and c.support == ((0, 1),) and c.route == ((0, 2),)


def test_route_recomputed_when_target_became_visited() -> None:
    visited = {C, *RING, (0, 2)}
    c = choose(view(visited=visited, flag=True, route=((0, 1), (0, 2))), FIRST)
    assert c.support == ((1, 0),) and c.route == ((2, 0),)
    c = choose(view(visited=visited, flag=True, route=((0, 1), (0, 2))), S3)
    ends = {c.outcome(n)[1][-1] for n in range(len(c.support))}
    assert ends == RING2 - {(0, 2)}


def test_route_not_complete_stays_def24() -> None:
    visited = {C, *RING, (2, 0), (1, 1), (2, -1)}
    c = choose(view(visited=visited, budget=2), FIRST)
    assert c.branch == "route_incomplete" and c.support == (C,) and c.flag is True
    # breadth 1 (the six visited sensing neighbours) costs nothing: (2, 0), (1, 1) are checked
    assert c.route == () and c.progress is not None and c.checks == 2
    # next loop the search resumes: (2, -1) visited, then (0, 2) unvisited
    c2 = choose(view(visited=visited, budget=2, flag=True, progress=c.progress), FIRST)
    assert c2.branch == "route" and c2.checks == 2
    assert c2.support == ((0, 1),) and c2.route == ((0, 2),)


def test_budget_counts_the_whole_nearest_breadth_with_random_ties() -> None:
    visited = {C, *RING}
    c = choose(view(visited=visited, budget=10), S3)
    assert c.branch == "route_incomplete" and c.checks == 10
    assert len(c.progress.found) == 10  # breadth 1 is free: checks 1..10 are breadth 2
    c2 = choose(view(visited=visited, budget=10, flag=True, progress=c.progress), S3)
    assert c2.branch == "route" and c2.checks == 2 and len(c2.support) == 12
    assert c.progress.checks == 10 and len(c.progress.found) == 10  # the input is not changed


def test_resumed_search_drops_found_vertices_that_became_visited() -> None:
    """§3.2: "the target unvisited vertex may become a visited one based on the updated
    explored map in step 3"; a resumed search re-checks what it found."""
    c = choose(view(visited={C, *RING}, budget=10), S3)
    found = c.progress.found
    assert found[:2] == ((2, 0), (1, 1))
    now = {C, *RING, (2, 0), (1, 1)}  # learnt from a neighbour's map since
    c2 = choose(view(visited=now, budget=10, flag=True, progress=c.progress), S3)
    assert c2.branch == "route" and len(c2.support) == 10
    ends = [(s,) + r for s, r in zip(c2.support, c2.routes, strict=True)]
    assert all(route[-1] not in now for route in ends)
    assert {route[-1] for route in ends} == RING2 - {(2, 0), (1, 1)}


def test_resumed_search_goes_on_when_every_found_vertex_went_stale() -> None:
    c = choose(view(visited={C, *RING}, budget=10), S3)
    everything = set(ADJ)
    c2 = choose(view(visited=everything, flag=True, progress=c.progress), S3)
    assert c2.branch == "no_route"  # nothing unvisited is left: no stale route offered
    inner = {C, *RING, *RING2} - {(0, -2)}
    c3 = choose(view(visited=inner, flag=True, progress=c.progress), S3)
    assert c3.branch == "route" and c3.support == ((0, -1),) and c3.route == ((0, -2),)


def test_head_on_wait_is_the_paper_replan_is_ours() -> None:
    visited = {C, *RING}
    free = ((0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1))  # (1, 0) is a robot obstacle
    route = ((1, 0), (2, 0))
    lit = choose(view(visited=visited, free=free, flag=True, route=route), S3)
    assert lit.branch == "route_blocked" and lit.support == (C,) and lit.route == route
    assert lit.flag is True
    fix = choose(view(visited=visited, free=free, flag=True, route=route), REPLAN)
    assert fix.branch == "route" and set(fix.support) <= set(free)


def test_no_reachable_unvisited_vertex() -> None:
    everything = set(ADJ)
    fix = choose(view(visited=everything), REPLAN)
    assert fix.branch == "v_no_route" and fix.support == RING
    lit = choose(view(visited=everything), S3)
    assert lit.branch == "no_route" and lit.support == (C,) and lit.flag is False


def test_choose_is_pure() -> None:
    visited = {C, *RING}
    v = view(visited=visited, budget=2)
    first = choose(v, S3)
    again = choose(v, S3)
    assert first.support == again.support and first.progress.checks == again.progress.checks
    assert visited == {C, *RING}


# -- §3.1 step 1: the choosing order ------------------------------------------------------------
def test_priority_flag_first() -> None:
    assert has_priority(True, (0.0, 0.0), False, (9.0, 9.0))
    assert not has_priority(False, (9.0, 9.0), True, (0.0, 0.0))


def test_priority_then_larger_x_then_larger_y() -> None:
    assert has_priority(False, (2.0, 0.0), False, (1.0, 5.0))
    assert has_priority(False, (1.0, 3.0), False, (1.0, 2.0))
    assert not has_priority(False, (1.0, 2.0), False, (1.0, 3.0))
    assert not has_priority(False, (1.0, 2.0), False, (1.0, 2.0))


def test_choosing_order_sorts_robots() -> None:
    flags = [False, True, False, False]
    pts = [(0.0, 0.0), (-5.0, 0.0), (3.0, 1.0), (3.0, 2.0)]
    assert choosing_order(flags, pts) == [1, 3, 2, 0]


def test_unknown_variant_is_an_input_error() -> None:
    with pytest.raises(InputError, match="unknown algorithm"):
        get_variant("s4")


def test_a_view_built_without_a_flag_has_it_down() -> None:
    """f_i(0) = false (§3.2): a view built without ``flag`` has the flag down, so a route it
    carries is not followed (the BFS plans afresh); every optional input's default pinned."""
    bare = ChoiceView(position=C, free=RING, visited={C}, adjacency=ADJ)
    assert (bare.flag, bare.repulsion_points, bare.route, bare.progress, bare.budget) == (
        False, (), (), None, None)
    s3 = get_variant("s3")
    visited = {C, *RING}
    far = sorted(RING2)[0]
    near = next(w for w in RING if far in ADJ[w])
    default = choose(view(visited=visited, route=(near, far)), s3)
    assert default == choose(view(visited=visited, route=(near, far), flag=False), s3)
    assert default.branch == "route" and set(default.support) == set(RING)  # every ring2 tie
    up = choose(view(visited=visited, route=(near, far), flag=True), s3)
    assert (up.support, up.branch, up.flag, up.route) == ((near,), "route", True, (far,))
