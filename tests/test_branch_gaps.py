"""Branches of the core's public functions that no test reached (coverage, issue 27), each
pinned by value."""

from __future__ import annotations

from collections import deque
from fractions import Fraction

import pytest

from trisearch.algorithm.bfs import start_bfs
from trisearch.algorithm.faults import LOSS_KINDS, Faults
from trisearch.algorithm.repulsion import average_position


def test_a_fresh_search_takes_each_first_step_once_and_never_the_origin() -> None:
    """start_bfs: breadth 1 is the distinct first steps in their order, the origin excluded."""
    o, a, b = (0, 0), (1, 0), (0, 1)
    s = start_bfs(o, [a, b, a, o])
    assert s.queue == deque([a, b])
    assert s.father == {o: None, a: o, b: o}
    assert s.depth == {o: 0, a: 1, b: 1}
    assert (s.origin, s.first, s.checks, s.found) == (o, (a, b, a, o), 0, ())


def test_average_position_of_no_points_is_an_error_and_of_points_is_exact() -> None:
    with pytest.raises(ValueError, match="no points"):
        average_position([])
    assert average_position([(0, 0), (1, 0), (0, 2)]) == (Fraction(1, 3), Fraction(2, 3))


def test_without_message_loss_every_message_is_delivered() -> None:
    """delivered/received with no loss: everything arrives, no draw is made (the early
    returns), the lists copied, not shared."""
    f = Faults(fail_rate=0.5)
    assert all(f.delivered(seed, loop, kind, s, r) for seed in (0, 7) for loop in (0, 3)
               for kind in LOSS_KINDS for s in range(3) for r in range(3) if s != r)
    nb = [[1, 2], [0], [0]]
    got = f.received(5, 2, "map", nb)
    assert got == nb and all(g is not n for g, n in zip(got, nb, strict=True))
    lossy = Faults(message_loss=1.0)  # every message lost
    assert lossy.received(5, 2, "map", nb) == [[], [], []]
    assert not any(lossy.delivered(0, 0, kind, 0, 1) for kind in LOSS_KINDS)
