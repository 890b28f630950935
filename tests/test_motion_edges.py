"""Motion and clearance at their edges (issue 27, survivors of the fresh mutation sample seed
982380): the six edge vectors of a grid do not depend on where its origin is (motion.py:139),
and the clearance of no loops is the no-pair answer for any empty input (clearance.py:188)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from trisearch.algorithm.clearance import clearance
from trisearch.algorithm.motion import edge_vectors, plan_edge_move, plan_move
from trisearch.grid import NEIGHBOUR_OFFSETS, TriGrid
from trisearch.params import Params

#: the lattice's six unit steps, in NEIGHBOUR_OFFSETS order, worked out by hand
UNIT = {(1, 0): (1.0, 0.0), (0, 1): (0.5, math.sqrt(3) / 2), (-1, 1): (-0.5, math.sqrt(3) / 2),
        (-1, 0): (-1.0, 0.0), (0, -1): (-0.5, -math.sqrt(3) / 2),
        (1, -1): (0.5, -math.sqrt(3) / 2)}


@pytest.mark.parametrize("origin", [(0.0, 0.0), (3.7, -2.1), (-120.25, 55.5)])
@pytest.mark.parametrize("a", [1.0, 0.35])
def test_edge_vectors_are_the_lattice_steps_wherever_the_origin_is(origin, a) -> None:
    vectors = edge_vectors(TriGrid(a=a, origin=origin))
    assert len(vectors) == 6
    for off, (x, y) in zip(NEIGHBOUR_OFFSETS, vectors, strict=True):
        assert (x, y) == pytest.approx((a * UNIT[off][0], a * UNIT[off][1]), abs=1e-9)


def test_a_move_along_an_edge_of_an_offset_grid_takes_the_edge_s_time() -> None:
    """The loop time of one edge is the time of its lattice vector: a 1 m move east from a
    start far from the origin is a plain 1 m move (no turn, heading 0)."""
    p = Params()
    grid = TriGrid(a=1.0, origin=(40.0, 7.0))
    east = edge_vectors(grid)[NEIGHBOUR_OFFSETS.index((1, 0))]
    mv = plan_edge_move((41.0, 7.0), (42.0, 7.0), east, 0.0, p)
    plain = plan_move((0.0, 0.0), (1.0, 0.0), 0.0, p)
    assert (mv.t_rot, mv.t_trans, mv.heading1) == (plain.t_rot, plain.t_trans, plain.heading1)
    assert (mv.start, mv.end) == ((41.0, 7.0), (42.0, 7.0))


@pytest.mark.parametrize("starts", [[], np.zeros(0), np.zeros((0, 3, 2)), np.zeros((4, 1, 2))])
def test_clearance_of_no_pair_of_robots(starts) -> None:
    p = Params()
    c = clearance(starts, starts, p)
    assert (c.min_distance, c.loop, c.time_in_loop, c.robots, c.overlaps) == \
        (math.inf, -1, 0.0, (-1, -1), 0)
    assert c.overlap_threshold == 2 * p.r_rob


def test_clearance_when_every_pair_is_left_out() -> None:
    """Two robots, the second gone in every loop (it vanished): no pair is compared, and the
    answer is the documented no-pair one (loop -1), not a distance."""
    p = Params()
    s = np.array([[[0.0, 0.0], [0.3, 0.0]], [[1.0, 0.0], [0.3, 0.0]]])
    e = np.array([[[1.0, 0.0], [0.3, 0.0]], [[2.0, 0.0], [0.3, 0.0]]])
    gone = np.array([[True, False], [True, False]])
    c = clearance(s, e, p, present=gone)
    assert (c.min_distance, c.loop, c.time_in_loop, c.robots, c.overlaps) == \
        (math.inf, -1, 0.0, (-1, -1), 0)
    assert c.to_dict()["min_distance_m"] is None
    both = clearance(s, e, p, present=np.ones((2, 2), bool))
    assert both.loop == 0 and both.overlaps == 1 and both.min_distance == pytest.approx(0.0)
