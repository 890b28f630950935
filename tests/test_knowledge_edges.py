"""A robot's knowledge (algorithm/knowledge.py) pinned method by method (issue 27, survivors
of the fresh mutation sample seed 982380 at knowledge.py:75, 79 and 87: s3-robust's block()
and the copy the Markov chain takes were exercised only far away, by the robust and Markov
suites): block() records a vertex once, as visited, and says whether it was new; copy() is
equal and independent."""

from __future__ import annotations

from trisearch.algorithm.knowledge import Knowledge

#: a path 0 - 1 - 2 - 3 on the lattice's first row
LINE = {(i, 0): tuple((j, 0) for j in (i - 1, i + 1) if 0 <= j < 4) for i in range(4)}


def test_block_records_a_vertex_once_as_visited_and_says_whether_it_was_new() -> None:
    k = Knowledge.at((0, 0), LINE)
    assert k.block((2, 0), LINE) is True
    assert k.blocked == {(2, 0)} and k.visited == {(0, 0), (2, 0)}
    assert k.frontier == {(1, 0), (3, 0)}  # the blocked vertex's neighbours become known
    assert k.block((2, 0), LINE) is False and k.blocked == {(2, 0)}
    assert k.block((0, 0), LINE) is True  # visited before, but not blocked: new as a block
    assert k.blocked == {(0, 0), (2, 0)} and k.visited == {(0, 0), (2, 0)}


def test_copy_is_equal_and_independent() -> None:
    k = Knowledge.at((0, 0), LINE)
    k.targets.add(1)
    k.block((3, 0), LINE)
    c = k.copy()
    assert isinstance(c, Knowledge) and c == k
    c.visit((1, 0), LINE)
    c.targets.add(2)
    c.block((2, 0), LINE)
    assert k == Knowledge({(0, 0), (3, 0)}, {(1, 0), (2, 0)}, {1}, {(3, 0)})
    assert c.visited == {(0, 0), (1, 0), (2, 0), (3, 0)} and c.frontier == set()


def test_merge_counts_the_new_vertices_and_is_unvisited_reads_the_map() -> None:
    k = Knowledge.at((0, 0), LINE)
    assert k.merge({(0, 0), (1, 0), (3, 0)}, LINE) == 2 and k.frontier == {(2, 0)}
    assert k.merge({(1, 0)}, LINE) == 0
    assert k.is_unvisited((2, 0)) is True and k.is_unvisited((1, 0)) is False
