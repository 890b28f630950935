"""Accessible vertices and edges, and V_a (Def. 2.2 and §2).

* A vertex v is *accessible* when the closed disc of radius r_safe around it lies in A_d, i.e.
  v is in A_d and its distance to the boundary of A_d is at least r_safe (a disc tangent to an
  obstacle counts as accessible: r_safe already contains the margin e).
* An edge (u, w) is *accessible* when both ends are and the capsule of radius r_safe around the
  segment lies in A_d, i.e. the segment keeps a distance of at least r_safe from the boundary.
* V_a, "the set of all the accessible vertices", is the connected component of the accessible
  graph that holds the start vertices (the union of their components if they differ); with no
  starts, the largest component.  Vertices in other components can never be reached.

Geometry stays here, at the edge: the engine receives plain vertex sets and a graph.
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx
import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from trisearch.errors import InputError, TooLargeError
from trisearch.grid import TriGrid, Vertex
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["Accessibility", "DEFAULT_MAX_VERTICES", "accessibility", "start_vertices"]

#: Refuse maps needing more grid vertices than this (an upper estimate over the bounding box):
#: 2e6 admits 10^6 accessible vertices on a compact map (a square of 10^6 needs ~1.003e6);
#: see ``--max-vertices``.
DEFAULT_MAX_VERTICES = 2_000_000


@dataclass(frozen=True)
class Accessibility:
    """The grid restricted to where a robot of safe radius r_safe can be and move."""

    grid: TriGrid
    candidate_vertices: tuple[Vertex, ...]  # grid vertices inside A_d
    accessible_vertices: frozenset[Vertex]
    graph: nx.Graph  # accessible vertices, accessible edges, node attribute ``pos``
    V_a: frozenset[Vertex]  # V_a: the component holding the starts
    starts: tuple[Vertex | None, ...]  # start vertex of each robot, None if off the grid

    @property
    def reachable_graph(self) -> nx.Graph:
        """The accessible graph restricted to V_a."""
        return self.graph.subgraph(self.V_a)


def start_vertices(search_map: SearchMap, grid: TriGrid) -> tuple[Vertex | None, ...]:
    """The grid vertex at each start point (``None`` where a start is not on a vertex)."""
    return tuple(grid.vertex_at(x, y, tolerance=1e-6 * grid.a) for x, y in search_map.starts)


def _clear_of(boundary: BaseGeometry, geoms: np.ndarray, r: float) -> np.ndarray:
    """``shapely.distance(boundary, geoms) >= r``, through an STRtree of the boundary's segments.

    The same answers (GEOS takes the distance to a line as the least distance to one of its
    segments): a geometry no segment is within ``r`` of is clear; the distance is computed
    only for the others, near the boundary, where a nearest-segment search is quick.  A
    boundary of 10 000 vertices costs milliseconds, not seconds.
    """
    ok = np.zeros(len(geoms), dtype=bool)
    coords, part = shapely.get_coordinates(shapely.get_parts(boundary), return_index=True)
    same = part[1:] == part[:-1]
    if len(geoms) == 0 or not same.any():
        return ok  # no boundary: the distance is NaN, never >= r
    segs = shapely.linestrings(np.stack([coords[:-1][same], coords[1:][same]], axis=1))
    tree = shapely.STRtree(segs)
    ok[:] = True
    near = np.unique(tree.query(geoms, predicate="dwithin", distance=r)[0])
    if len(near):
        (i, _), d = tree.query_nearest(geoms[near], return_distance=True, all_matches=False)
        ok[near[i]] = d >= r
    return ok


def accessibility(
    search_map: SearchMap,
    params: Params,
    *,
    max_vertices: int = DEFAULT_MAX_VERTICES,
) -> Accessibility:
    """Compute accessible vertices, edges and V_a for ``search_map`` under ``params``.

    Raises :class:`TooLargeError` when the map's bounding box would hold more than
    ``max_vertices`` grid vertices.
    """
    grid = search_map.grid(params.a)
    estimate = grid.count_vertices_in_bounds(search_map.area.bounds)
    if estimate > max_vertices:
        raise TooLargeError(
            f"{search_map.source or search_map.name}: the map would need about {estimate:,} grid "
            f"vertices at a = {params.a} m, more than the limit {max_vertices:,} "
            f"(raise it with --max-vertices, or use a larger a; are the units metres?)"
        )
    free = search_map.free_space
    candidates = grid.vertices_in(free, include_boundary=False)
    boundary = free.boundary
    shapely.prepare(boundary)
    pts = grid.points(candidates) if candidates else np.zeros((0, 2))
    if len(candidates):
        ok = _clear_of(boundary, shapely.points(pts), params.r_safe - 1e-12)
    else:
        ok = np.zeros(0, dtype=bool)
    accessible = [v for v, flag in zip(candidates, ok, strict=True) if flag]
    acc_set = frozenset(accessible)
    pos = {
        v: (float(p[0]), float(p[1]))
        for v, p, flag in zip(candidates, pts, ok, strict=True)
        if flag
    }

    # Edges between accessible vertices whose r_safe capsule stays in A_d.
    pairs: list[tuple[Vertex, Vertex]] = []
    for v in accessible:
        for w in grid.neighbours(v)[:3]:  # each undirected edge once
            if w in acc_set:
                pairs.append((v, w))
    if pairs:
        lines = shapely.linestrings([[pos[u], pos[w]] for u, w in pairs])
        edge_ok = _clear_of(boundary, lines, params.r_safe - 1e-12)
    else:
        edge_ok = np.zeros(0, dtype=bool)

    g = nx.Graph()
    for v in accessible:
        g.add_node(v, pos=pos[v])
    g.add_edges_from(p for p, flag in zip(pairs, edge_ok, strict=True) if flag)

    starts = start_vertices(search_map, grid)
    start_nodes = [s for s in starts if s is not None and s in acc_set]
    if start_nodes:
        comp: set[Vertex] = set()
        for s in start_nodes:
            if s not in comp:
                comp |= nx.node_connected_component(g, s)
        V_a = frozenset(comp)
    elif g.number_of_nodes():
        V_a = frozenset(max(nx.connected_components(g), key=len))
    else:
        V_a = frozenset()
    return Accessibility(
        grid=grid,
        candidate_vertices=tuple(candidates),
        accessible_vertices=acc_set,
        graph=g,
        V_a=V_a,
        starts=starts,
    )


def require_start_vertices(acc: Accessibility, search_map: SearchMap) -> list[Vertex]:
    """The start vertices, or :class:`InputError` naming a start that is not in V_a."""
    out: list[Vertex] = []
    for k, (pt, v) in enumerate(zip(search_map.starts, acc.starts, strict=True)):
        if v is None:
            raise InputError(
                f"{search_map.source or search_map.name}: start {k} at ({pt[0]:.6g}, {pt[1]:.6g})"
                f" is not on a grid vertex (grid origin {acc.grid.origin}, a = {acc.grid.a})"
            )
        if v not in acc.V_a:
            raise InputError(
                f"{search_map.source or search_map.name}: start {k} at ({pt[0]:.6g}, "
                f"{pt[1]:.6g}) is not an accessible vertex (its r_safe disc leaves A_d)"
            )
        out.append(v)
    if len(set(out)) != len(out):
        raise InputError(f"{search_map.source or search_map.name}: two robots share a start vertex "
                         f"(Ass. 2.2: different vertices)")
    return out
