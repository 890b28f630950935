"""Continuous-time clearance (trisearch.algorithm.clearance) against independent computations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from trisearch.algorithm.clearance import (
    _segment_distances,
    clearance,
    move_times,
    pair_min_distance,
)
from trisearch.algorithm.loop import simulate
from trisearch.algorithm.motion import plan_move
from trisearch.grid import NEIGHBOUR_OFFSETS, TriGrid
from trisearch.maps import load_builtin
from trisearch.params import Params

P = Params()


def sampled_min(s_i, e_i, h_i, s_j, e_j, h_j, params: Params, dt: float = 2e-4) -> float:
    """Closest approach by dense sampling of Move.pose (motion.py), an independent path: the
    least distance over the n sample times.  A sample whose distance exceeds the best so far by
    d skips the next d / (2 v_max dt) - 1 samples: the distance changes by at most 2 v_max per
    second (each robot's speed is at most v_max), so none of them can be lower; and the samples
    while both robots still turn on the spot have the first one's distance.  The result is the
    minimum over every sample."""
    mi = plan_move(s_i, e_i, h_i, params)
    mj = plan_move(s_j, e_j, h_j, params)
    horizon = max(mi.duration, mj.duration)
    n = max(2, int(horizon / dt) + 2)
    per_sample = 2.0 * params.v_max * horizon / (n - 1) * (1 + 1e-9)
    best, k = math.inf, 0
    turning = min(mi.t_rot, mj.t_rot)  # both robots at their start until then
    while k < n:
        t = horizon * k / (n - 1)
        xi, yi, _ = mi.pose(t)
        xj, yj, _ = mj.pose(t)
        d = math.hypot(xi - xj, yi - yj)
        best = min(best, d)
        k += max(1, int((d - best) / per_sample)) if per_sample > 0 else 1
        if 0 < k and horizon * k / (n - 1) < turning:
            k = max(k, math.ceil(turning * (n - 1) / horizon) - 1)
    return best


def exact_min(s_i, e_i, h_i, s_j, e_j, h_j, params: Params) -> float:
    mi = plan_move(s_i, e_i, h_i, params)
    mj = plan_move(s_j, e_j, h_j, params)
    dur = params.t_c + max(mi.duration, mj.duration)
    d, _ = pair_min_distance(np.array(s_i), np.array(e_i), params.t_c + mi.t_rot,
                             np.array(s_j), np.array(e_j), params.t_c + mj.t_rot, params, dur)
    return d


G = TriGrid()
DIRS = [G.point(o) for o in NEIGHBOUR_OFFSETS] + [(0.0, 0.0)]


@settings(max_examples=60, deadline=None)
@given(vi=st.sampled_from(range(-2, 3)), vj=st.sampled_from(range(-2, 3)),
       di=st.integers(0, 6), dj=st.integers(0, 6),
       hi=st.sampled_from([0.0, math.pi / 3, math.pi, -2 * math.pi / 3]),
       hj=st.sampled_from([0.0, math.pi / 3, math.pi]))
def test_exact_minimum_matches_dense_sampling(vi, vj, di, dj, hi, hj) -> None:
    s_i = G.point((vi, 0))
    s_j = G.point((0, vj + 1))
    if s_i == s_j:
        return
    e_i = (s_i[0] + DIRS[di][0], s_i[1] + DIRS[di][1])
    e_j = (s_j[0] + DIRS[dj][0], s_j[1] + DIRS[dj][1])
    exact = exact_min(s_i, e_i, hi, s_j, e_j, hj, P)
    sampled = sampled_min(s_i, e_i, hi, s_j, e_j, hj, P)
    assert exact <= sampled + 1e-9
    assert exact >= sampled - P.v_max * 2e-4 - 1e-9


def test_head_on_pass_and_perpendicular_crossing_by_hand() -> None:
    # two robots swap along one edge (facing each other): they meet at the midpoint, distance 0
    d = exact_min((0.0, 0.0), (1.0, 0.0), 0.0, (1.0, 0.0), (0.0, 0.0), math.pi, P)
    assert d == pytest.approx(0.0, abs=1e-9)
    # robot 0 passes under a robot standing at the apex of its triangle: sqrt(3)/2
    d = exact_min((0.0, 0.0), (1.0, 0.0), 0.0, (0.5, math.sqrt(3) / 2),
                  (0.5, math.sqrt(3) / 2), 0.0, P)
    assert d == pytest.approx(math.sqrt(3) / 2, abs=1e-12)
    # two parallel moves of neighbours one row apart, same profile: constantly a = 1 apart
    d = exact_min((0.0, 0.0), (1.0, 0.0), 0.0, (0.5, math.sqrt(3) / 2),
                  (1.5, math.sqrt(3) / 2), 0.0, P)
    assert d == pytest.approx(1.0, abs=1e-12)
    # the same with the upper robot turning first (rotation delays it): the lower one passes
    # under it before it leaves, closer than a but never below sqrt(3)/2
    d = exact_min((0.0, 0.0), (1.0, 0.0), 0.0, (0.5, math.sqrt(3) / 2),
                  (1.5, math.sqrt(3) / 2), math.pi, P)
    assert math.sqrt(3) / 2 - 1e-12 <= d < 1.0 - 1e-3


def test_segment_distances_crossing_parallel_and_apart() -> None:
    s = np.array([[[0.0, 0.0], [0.5, -1.0], [0.0, 5.0], [3.0, 0.0]]])
    e = np.array([[[1.0, 0.0], [0.5, 1.0], [1.0, 5.0], [4.0, 0.0]]])
    ii = np.array([0, 0, 0])
    jj = np.array([1, 2, 3])
    d = _segment_distances(s, e, ii, jj)[0]
    assert d[0] == 0.0  # crossing segments
    assert d[1] == pytest.approx(5.0)  # parallel, 5 apart
    assert d[2] == pytest.approx(2.0)  # collinear, end to end gap of 2


def test_move_times_replay_headings() -> None:
    s = np.array([[[0.0, 0.0]], [[1.0, 0.0]]])
    e = np.array([[[1.0, 0.0]], [[0.5, math.sqrt(3) / 2]]])
    t_rot, t_trans = move_times(s, e, P)
    first = plan_move((0.0, 0.0), (1.0, 0.0), 0.0, P)
    second = plan_move((1.0, 0.0), (0.5, math.sqrt(3) / 2), first.heading1, P)
    assert t_rot[0, 0] == first.t_rot == 0.0
    assert t_rot[1, 0] == pytest.approx(second.t_rot) and second.t_rot > 0
    assert t_trans[1, 0] == pytest.approx(second.t_trans)


def test_one_robot_has_no_pair() -> None:
    c = clearance(np.zeros((3, 1, 2)), np.zeros((3, 1, 2)), P)
    assert math.isinf(c.min_distance) and c.overlaps == 0 and c.to_dict()["min_distance_m"] is None


def _params(r_rob: float) -> Params:
    r_safe = r_rob + 0.05
    return Params(r_rob=r_rob, r_safe=r_safe, r_st=1.0 + r_safe, r_so=1.0 + r_safe)


def test_r_rob_045_overlaps_counted_043_none() -> None:
    m = load_builtin("paper-fig1")
    wide = simulate(m, _params(0.45), robots=7, seed=3)
    assert wide.clearance.overlaps > 0
    assert wide.collisions["overlap"] == wide.clearance.overlaps
    assert wide.collisions["total"] >= wide.clearance.overlaps > 0
    assert wide.clearance.min_distance < 0.9
    narrow = simulate(m, _params(0.43), robots=7, seed=3)
    assert narrow.clearance.overlaps == 0 and narrow.collisions["total"] == 0
    assert narrow.clearance.min_distance >= math.sqrt(3) / 2 - 1e-9
