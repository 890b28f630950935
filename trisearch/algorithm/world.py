"""The true geometry of one run, precomputed once at the edge (ARCHITECTURE rule 3).

The engine never calls shapely.  Everything a robot can sense is computed here once, from the
:class:`~trisearch.accessibility.Accessibility` (which used shapely) and the map:

* ``adjacency[v]``: the grid neighbours of ``v`` joined to it by an accessible edge.  A robot at
  ``v`` senses these within r_so (Ass. 2.5, r_so >= a + r_safe); the other grid neighbours are
  the *blocked* ones that §3.1 step 4 removes from N_s,i(k).
* ``detects[v]``: the targets within r_st of ``v`` (Euclidean distance; Ass. 2.3 circular
  ranges; line of sight is not modelled, the paper does not mention it).
* ``xy[v]``: world coordinates (for the priority order, communication and motion).

Each robot only *learns* the part near where it (or a robot it talks to) has been: the
knowledge (:mod:`trisearch.algorithm.knowledge`) looks ``adjacency`` up only for visited
vertices.

Example
-------
>>> from trisearch.maps import load_builtin
>>> from trisearch.params import Params
>>> w = World.build(load_builtin("paper-fig1"), Params())
>>> len(w.V_a), len(w.targets)
(866, 9)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from trisearch.accessibility import Accessibility, accessibility, require_start_vertices
from trisearch.errors import InputError
from trisearch.grid import TriGrid, Vertex
from trisearch.maps.model import Point2, SearchMap
from trisearch.params import Params

__all__ = ["World", "default_starts", "resolve_starts"]

_EPS = 1e-9


@dataclass(frozen=True)
class World:
    """Plain-data facts about the map that the robots may sense (see module docstring)."""

    grid: TriGrid
    params: Params
    V_a: frozenset[Vertex]
    adjacency: Mapping[Vertex, tuple[Vertex, ...]]  # accessible neighbours, NEIGHBOUR_OFFSETS order
    xy: Mapping[Vertex, Point2]
    targets: tuple[Point2, ...]
    detects: Mapping[Vertex, tuple[int, ...]]  # target indices within r_st
    starts: tuple[Vertex, ...]  # start vertex of every robot slot the map offers
    starts_generated: bool  # True when the map had no starts (see default_starts)
    map_name: str = "map"
    map_source: str = ""

    # -- construction -----------------------------------------------------------------------
    @classmethod
    def build(cls, search_map: SearchMap, params: Params, *, robots: int | None = None,
              acc: Accessibility | None = None) -> World:
        """Precompute the geometry of ``search_map`` under ``params``.

        ``robots`` is only needed for maps without starts (how many to generate).
        Raises :class:`InputError` for a start that is not an accessible vertex.
        """
        search_map.validate()
        if acc is None:
            acc = accessibility(search_map, params)
        grid = acc.grid
        V_a = acc.V_a
        if not V_a:
            raise InputError(f"{search_map.source or search_map.name}: no accessible vertex "
                             f"(V_a is empty at a = {params.a}, r_safe = {params.r_safe})")
        g = acc.graph
        adjacency: dict[Vertex, tuple[Vertex, ...]] = {}
        for v in V_a:
            nbrs = g.adj[v]
            adjacency[v] = tuple(w for w in grid.neighbours(v) if w in nbrs)
        order = sorted(V_a, key=lambda v: (v[1], v[0]))
        pts = grid.points(order)
        xy = {v: (float(p[0]), float(p[1])) for v, p in zip(order, pts, strict=True)}
        targets = tuple((float(x), float(y)) for x, y in search_map.targets)
        detects: dict[Vertex, tuple[int, ...]] = {}
        if targets:
            tp = np.asarray(targets, dtype=float)
            d = np.hypot(pts[:, None, 0] - tp[None, :, 0], pts[:, None, 1] - tp[None, :, 1])
            near = d <= params.r_st + _EPS * params.a
            for v, row in zip(order, near, strict=True):
                detects[v] = tuple(int(k) for k in np.flatnonzero(row))
        else:
            detects = {v: () for v in order}
        if search_map.starts:
            starts = tuple(require_start_vertices(acc, search_map))
            generated = False
        else:
            starts = default_starts(search_map, grid, V_a, robots or 1)
            generated = True
        return cls(grid=grid, params=params, V_a=V_a, adjacency=adjacency, xy=xy,
                   targets=targets, detects=detects, starts=starts, starts_generated=generated,
                   map_name=search_map.name, map_source=search_map.source)

    # -- helpers ----------------------------------------------------------------------------
    def distance(self, u: Vertex, v: Vertex) -> float:
        """Euclidean distance between two vertices (world metres)."""
        (x0, y0), (x1, y1) = self.xy[u], self.xy[v]
        return math.hypot(x1 - x0, y1 - y0)

    def blocked(self, v: Vertex) -> tuple[Vertex, ...]:
        """Grid neighbours of ``v`` not joined by an accessible edge (sensed within r_so)."""
        nbrs = set(self.adjacency[v])
        return tuple(w for w in self.grid.neighbours(v) if w not in nbrs)


def default_starts(search_map: SearchMap, grid: TriGrid, V_a: frozenset[Vertex],
                   robots: int) -> tuple[Vertex, ...]:
    """Starts for a map that has none (e.g. a ROS map): the ``robots`` vertices of V_a nearest
    the bottom-right corner of the area's bounding box (Ass. 2.2: "near a corner"; Figure 1
    puts the entrance at the bottom right).  Ties broken by lattice order ``(j, i)``."""
    _, miny, maxx, _ = search_map.area.bounds
    order = sorted(V_a, key=lambda v: (v[1], v[0]))
    pts = grid.points(order)
    d = np.hypot(pts[:, 0] - maxx, pts[:, 1] - miny)
    ranked = sorted(range(len(order)), key=lambda k: (round(float(d[k]), 9), order[k][1],
                                                       order[k][0]))
    return tuple(order[k] for k in ranked[:robots])


def resolve_starts(world: World, robots: int, situation: int,
                   starts: Sequence[Vertex] | None = None) -> list[Vertex]:
    """Check a run's arguments and return the start vertex of each robot.

    ``robots`` must be a positive integer and ``situation`` 1 or 2; without ``starts`` robot i
    takes ``world.starts[i]``.  Starts must be distinct vertices of V_a (Ass. 2.2).  Shared by
    the engine and the baselines; raises :class:`InputError` naming the problem.
    """
    if isinstance(robots, bool) or not isinstance(robots, int) or robots < 1:
        raise InputError(f"robots must be a positive integer, got {robots!r}")
    if situation not in (1, 2):
        raise InputError(f"situation must be 1 or 2, got {situation!r}")
    if starts is None:
        if robots > len(world.starts):
            raise InputError(f"{world.map_source or world.map_name}: {robots} robots but the "
                             f"map has only {len(world.starts)} start places")
        starts = world.starts[:robots]
    out = list(starts)
    if len(out) != robots:
        raise InputError(f"need {robots} starts, got {len(out)}")
    for s in out:
        if s not in world.V_a:
            raise InputError(f"start {s} is not an accessible vertex of V_a")
    if len(set(out)) != len(out):
        raise InputError("two robots share a start vertex (Ass. 2.2: different vertices)")
    return out
