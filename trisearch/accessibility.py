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

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from trisearch.errors import InputError, TooLargeError
from trisearch.grid import TriGrid, Vertex
from trisearch.maps.model import SearchMap
from trisearch.params import Params

if TYPE_CHECKING:  # networkx only where a graph is made (not in a kernel run)
    import networkx as nx

__all__ = ["Accessibility", "Component", "DEFAULT_MAX_VERTICES", "accessibility", "components",
           "components_text", "pick_component", "start_refusal", "start_vertices"]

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
    import networkx as nx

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


def start_refusal(where: str, k: int, point: tuple[float, float], on_vertex: bool,
                  grid: TriGrid, va_points: np.ndarray) -> str:
    """The one message for a start that is not a vertex of V_a (both engines use it): what,
    where, why, and the nearest vertex of V_a with its distance."""
    x, y = float(point[0]), float(point[1])
    why = ("is not an accessible vertex of V_a (its r_safe disc leaves A_d, or it lies in "
           "another component)" if on_vertex else
           f"is not on a grid vertex (grid origin ({grid.origin[0]:.6g}, {grid.origin[1]:.6g}),"
           f" a = {grid.a:g} m)")
    near = ""
    if len(va_points):
        d = np.hypot(va_points[:, 0] - x, va_points[:, 1] - y)
        i = int(np.argmin(d))
        near = (f"; the nearest vertex of V_a is ({va_points[i, 0]:.6g}, "
                f"{va_points[i, 1]:.6g}), {d[i]:.3g} m away")
    return f"{where}: start {k} at ({x:.6g}, {y:.6g}) {why}{near}"


def require_start_vertices(acc: Accessibility, search_map: SearchMap) -> list[Vertex]:
    """The start vertices, or :class:`InputError` naming a start that is not in V_a (and the
    nearest vertex of V_a: :func:`start_refusal`)."""
    out: list[Vertex] = []
    for k, (pt, v) in enumerate(zip(search_map.starts, acc.starts, strict=True)):
        if v is None or v not in acc.V_a:
            va = (acc.grid.points(sorted(acc.V_a, key=lambda v: (v[1], v[0]))) if acc.V_a
                  else np.zeros((0, 2)))
            raise InputError(start_refusal(search_map.source or search_map.name, k, pt,
                                           v is not None, acc.grid, va))
        out.append(v)
    if len(set(out)) != len(out):
        raise InputError(f"{search_map.source or search_map.name}: two robots share a start vertex "
                         f"(Ass. 2.2: different vertices)")
    return out


@dataclass(frozen=True)
class Component:
    """One connected component of the accessible graph, as a user sees it.

    ``number`` ranks it by size (1 = the most vertices; ties by lattice order); ``area`` is
    its vertices' share of the plane, ``vertices * sqrt(3)/2 a^2`` (each T-grid vertex owns a
    hexagonal cell of that area); ``centre`` the mean of its vertices' points; ``searched``
    whether it is (part of) V_a.
    """

    number: int
    vertices: int
    area: float
    centre: tuple[float, float]
    searched: bool
    members: frozenset[Vertex]

    def text(self) -> str:
        """``"component 2 (120 vertices, about 104 m^2, centre (3.2, -1.5))"``."""
        return (f"component {self.number} ({self.vertices} vertices, about {self.area:.3g} m^2, "
                f"centre ({self.centre[0]:.4g}, {self.centre[1]:.4g}))")

    def to_json(self) -> dict[str, Any]:
        """JSON-ready form (without the members)."""
        return {"number": self.number, "vertices": self.vertices, "area_m2": self.area,
                "centre": [self.centre[0], self.centre[1]], "searched": self.searched}


def components(acc: Accessibility) -> list[Component]:
    """The accessible graph's connected components, largest first (see :class:`Component`)."""
    import networkx as nx

    cell = math.sqrt(3.0) / 2.0 * acc.grid.a ** 2
    comps = sorted((frozenset(c) for c in nx.connected_components(acc.graph)),
                   key=lambda c: (-len(c), min((v[1], v[0]) for v in c)))
    out = []
    for k, comp in enumerate(comps, start=1):
        pts = acc.grid.points(sorted(comp))
        out.append(Component(k, len(comp), len(comp) * cell,
                             (float(pts[:, 0].mean()), float(pts[:, 1].mean())),
                             bool(comp & acc.V_a), comp))
    return out


def components_text(acc: Accessibility, *, has_starts: bool, option: str = "--component"
                    ) -> str:
    """Which component is searched, why, and what is dropped ("" when there is only one)."""
    comps = components(acc)
    if len(comps) <= 1:
        return ""
    searched = [c for c in comps if c.searched]
    dropped = [c for c in comps if not c.searched]
    why = "the component of the starts" if has_starts else (
        "the map has no starts: the largest" if searched and searched[0].number == 1 else
        "the one picked")
    shown = ", ".join(c.text() for c in dropped[:5])
    more = f" and {len(dropped) - 5} more" if len(dropped) > 5 else ""
    dropped_area = sum(c.area for c in dropped)
    return (f"V_a is {' + '.join(c.text() for c in searched)} of {len(comps)} accessible "
            f"components ({why}); not searched: {len(dropped)} component(s), about "
            f"{dropped_area:.3g} m^2: {shown}{more}"
            + ("" if has_starts else f"; {option} N searches component N instead"))


def pick_component(acc: Accessibility, number: int, *, option: str = "--component"
                   ) -> Accessibility:
    """``acc`` with V_a = component ``number`` (1 = the largest) of :func:`components`;
    :class:`InputError` naming the valid range."""
    comps = components(acc)
    if isinstance(number, bool) or not 1 <= number <= len(comps):
        raise InputError(f"{option} {number}: the map has {len(comps)} accessible "
                         f"component(s); choose 1 to {len(comps)} (1 = the largest)")
    return replace(acc, V_a=comps[number - 1].members)
