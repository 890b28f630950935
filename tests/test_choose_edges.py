"""The choose step (algorithm/choose.py) at the edge of its budget (issue 27, branch
coverage): a stale search that spends the whole budget and finds nothing leaves no check for
its restart, so the robot stays with a fresh search to go on with in the movement phase."""

from __future__ import annotations

from collections import deque

from trisearch.algorithm.bfs import BfsProgress, start_bfs
from trisearch.algorithm.choose import ChoiceView, choose
from trisearch.algorithm.variants import get_variant

LINE = {(i, 0): tuple((j, 0) for j in (i - 1, i + 1) if 0 <= j < 12) for i in range(12)}


def test_a_stale_search_that_spends_the_budget_leaves_its_restart_none() -> None:
    visited = frozenset((i, 0) for i in range(11))  # (11, 0) is the only unvisited vertex
    father = {(i, 0): (i - 1, 0) if i else None for i in range(11)}
    stale = BfsProgress((0, 0), ((1, 0),), father, deque([(2, 0)]), 0,
                        {(i, 0): i for i in range(11)})  # one check left, then nothing
    view = ChoiceView(position=(0, 0), free=((1, 0),), visited=visited, adjacency=LINE,
                      flag=True, progress=stale, budget=1)
    c = choose(view, get_variant("s3"))
    assert (c.branch, c.support, c.flag, c.checks) == ("route_incomplete", ((0, 0),), True, 1)
    fresh = start_bfs((0, 0), ((1, 0),))
    assert c.progress is not None and c.progress.checks == 0
    assert (c.progress.origin, tuple(c.progress.first), c.progress.father,
            list(c.progress.queue)) == (fresh.origin, tuple(fresh.first), fresh.father,
                                        list(fresh.queue))
