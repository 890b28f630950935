"""The T grid: lattice <-> world, neighbours, polygons, networkx export."""

from __future__ import annotations

import math

import networkx as nx
import pytest
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import Point, box

from trisearch.grid import NEIGHBOUR_OFFSETS, TriGrid

grids = st.builds(
    TriGrid,
    a=st.floats(0.1, 10.0),
    origin=st.tuples(st.floats(-100, 100), st.floats(-100, 100)),
    orientation=st.floats(-math.pi, math.pi),
)
vertices = st.tuples(st.integers(-50, 50), st.integers(-50, 50))


@given(grids, vertices)
def test_neighbours_are_symmetric_and_at_distance_a(g: TriGrid, v: tuple[int, int]) -> None:
    nbrs = g.neighbours(v)
    assert len(set(nbrs)) == 6
    px, py = g.point(v)
    for w in nbrs:
        assert v in g.neighbours(w)
        qx, qy = g.point(w)
        assert math.isclose(math.hypot(qx - px, qy - py), g.a, rel_tol=1e-9)


@given(grids, vertices)
def test_point_vertex_round_trip(g: TriGrid, v: tuple[int, int]) -> None:
    x, y = g.point(v)
    assert g.nearest_vertex(x, y) == v
    assert g.vertex_at(x, y) == v
    assert g.vertex_at(x + 0.3 * g.a, y) is None


@given(grids, st.floats(-50, 50), st.floats(-50, 50))
def test_nearest_vertex_is_nearest(g: TriGrid, x: float, y: float) -> None:
    v = g.nearest_vertex(x, y)
    d = math.dist(g.point(v), (x, y))
    for w in g.neighbours(v):
        assert d <= math.dist(g.point(w), (x, y)) + 1e-9
    assert d <= g.a / math.sqrt(3) + 1e-9  # circumradius of a grid triangle


def test_six_offsets_counter_clockwise() -> None:
    g = TriGrid(a=1.0)
    angles = [math.atan2(*reversed(g.point(o))) for o in NEIGHBOUR_OFFSETS]
    assert [round(math.degrees(a)) % 360 for a in angles] == [0, 60, 120, 180, 240, 300]


def test_orientation_rotates_the_lattice() -> None:
    g = TriGrid(a=2.0, origin=(1.0, 1.0), orientation=math.pi / 2)
    x, y = g.point((1, 0))
    assert (round(x, 9), round(y, 9)) == (1.0, 3.0)


@pytest.mark.parametrize("rows,cols", [(1, 1), (2, 3), (3, 2), (4, 4), (5, 7), (8, 3)])
def test_isomorphic_to_networkx_triangular_lattice(rows: int, cols: int) -> None:
    ref = nx.triangular_lattice_graph(rows, cols)
    g = TriGrid(a=1.0)
    # map each reference position to our vertex; positions must coincide exactly
    ours = {}
    for node, (x, y) in ref.nodes(data="pos"):
        v = g.vertex_at(x, y)
        assert v is not None, (node, x, y)
        ours[node] = v
    mine = g.graph(ours.values())
    assert nx.is_isomorphic(ref, mine)
    # and the isomorphism is the position map itself
    assert {frozenset((ours[u], ours[w])) for u, w in ref.edges} == {
        frozenset(e) for e in mine.edges
    }


def test_rectangle_layout_matches_offset_rows() -> None:
    g = TriGrid(a=1.0)
    vs = g.rectangle(30, 30)
    assert len(vs) == 900
    xs = sorted({round(g.point(v)[0], 9) for v in vs})
    assert xs[0] == 0.0 and xs[-1] == 29.5
    graph = g.graph(vs)
    assert nx.is_connected(graph)
    assert all(
        math.isclose(math.dist(graph.nodes[u]["pos"], graph.nodes[w]["pos"]), 1.0)
        for u, w in graph.edges
    )


def test_vertices_in_polygon() -> None:
    g = TriGrid(a=1.0)
    inside = g.vertices_in(box(-0.1, -0.1, 2.1, 0.1))
    assert inside == [(0, 0), (1, 0), (2, 0)]
    # boundary handling
    assert g.vertices_in(box(0, 0, 1, 0.5), include_boundary=True) == [(0, 0), (1, 0)]
    assert g.vertices_in(box(0, 0, 1, 0.5), include_boundary=False) == []
    disc = Point(0, 0).buffer(1.01, quad_segs=64)
    assert sorted(g.vertices_in(disc)) == sorted([(0, 0), *g.neighbours((0, 0))])


@pytest.mark.parametrize("bad", [{"a": 0.0}, {"a": -1.0}, {"a": float("nan")},
                                 {"origin": (float("inf"), 0.0)}])
def test_invalid_grid_raises(bad: dict) -> None:
    with pytest.raises(ValueError):
        TriGrid(**bad)
