"""The Theorem 3.1 trap hunt: exact chains over every small map of a family and every start.

A *trap* of the chain (analysis.py) is a reachable state from which no absorbing state can be
reached; then absorption has probability < 1 and Theorem 3.1 fails for that map and start.
:func:`hunt` builds the exact chain (:func:`~trisearch.markov.chain.build_chain`, the engine's
own loop) for every map of the families below, every robot count, every start configuration,
both situations and every BFS budget asked for, and counts what it covered.

Maps are T-grid graphs given by their vertex sets and built as real :class:`SearchMap` s
(:func:`graph_map`: discs and capsules of half-width 0.45 a around the vertices and lattice
edges, so V_a and its edges are exactly the induced lattice subgraph; checked on every map).
As maps their 0.9 a passages break Ass. 2.4 literally; the engine sees only the graph, and
paths, rings and corridors are the graphs of the one-lane corridors Ass. 2.4 admits (width
a + 2 r_safe + 0.1 a, :func:`trisearch.strategies.corridor_environments`).
Families (:data:`FAMILIES`):

* ``path-n``: one-lane corridors of n vertices (n = 2 .. 10);
* ``ring-hex-r``: one-lane hexagonal rings of 6 r vertices around an obstacle, and
  ``ring-wxh``: the boundary of a w x h parallelogram of lattice points (2 (w + h) vertices;
  its 60-degree corners are triangles, as a one-lane corridor turning there is);
* ``ladder-k``: two rows of k vertices (a two-lane strip of triangles);
* ``rooms-L``: two hexagonal rooms (7 vertices each) joined by a one-lane corridor of L
  vertices; ``room-tail-L``: one room with a one-lane dead-end corridor of L vertices;
* ``polyhex-n``: every connected set of n lattice vertices, up to translation (n <= 5).

Starts: on maps of at most ``all_starts_up_to`` vertices every set of m distinct vertices (a
superset of Ass. 2.2); on larger maps every set allowed by our reading of "near a corner"
(:func:`near_corner`): the starts are a connected set of vertices (robots side by side, as
in Figure 1) containing a *corner vertex*, one with at most 3 accessible neighbours (a
straight boundary vertex of a T-grid region has 4, an inner vertex 6; a convex 120-degree
corner has 3, a 60-degree corner or a one-lane corridor vertex 2, a dead end 1).  Robots are
interchangeable (the loop never reads a robot's index, states.py), so start sets, not
sequences, are enumerated.  Situation I puts one target on a vertex farthest (in edges) from
the starts, seen only from that vertex and its neighbours.

Example
-------
>>> fam = dict(FAMILIES)["path"](4)
>>> [name for name, _ in fam][:2]
['path-2', 'path-3']
"""

from __future__ import annotations

import itertools
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np
from shapely.geometry import LineString, Point, Polygon
from shapely.ops import unary_union

from trisearch.algorithm.world import World
from trisearch.grid import NEIGHBOUR_OFFSETS, TriGrid, Vertex
from trisearch.maps.model import SearchMap
from trisearch.markov.analysis import reachability
from trisearch.markov.chain import MarkovChain, StateSpaceTooLarge, build_chain
from trisearch.params import Params

__all__ = ["FAMILIES", "HuntCase", "HuntRecord", "graph_map", "hunt", "hunt_case",
           "near_corner", "start_sets"]

VertexSet = tuple[Vertex, ...]


# -- maps -----------------------------------------------------------------------------------
def graph_map(vertices: Iterable[Vertex], name: str, *, targets: Sequence[Vertex] = (),
              a: float = 1.0) -> SearchMap:
    """A map whose accessible graph is the induced T-grid subgraph on ``vertices``.

    The free space is the union of discs and edge capsules of half-width 0.45 a (wider than
    r_safe = 0.3 a, narrower than the 0.5 a that would let a robot leave the lattice lines);
    targets sit exactly on the given vertices.
    """
    grid = TriGrid(a=a)
    vs = set(vertices)
    pieces = [Point(grid.point(v)).buffer(0.45 * a, quad_segs=8) for v in vs]
    for v in vs:
        for d in NEIGHBOUR_OFFSETS[:3]:
            w = (v[0] + d[0], v[1] + d[1])
            if w in vs:
                pieces.append(LineString([grid.point(v), grid.point(w)])
                              .buffer(0.45 * a, quad_segs=8))
    free = unary_union(pieces)
    return SearchMap(area=Polygon(free.exterior),
                     obstacles=tuple(Polygon(r) for r in free.interiors),
                     targets=tuple(grid.point(t) for t in targets), name=name,
                     grid_origin=(0.0, 0.0), source="trap-hunt")


def _path(n: int) -> VertexSet:
    return tuple((i, 0) for i in range(n))


def _ring(w: int, h: int) -> VertexSet:
    return tuple((i, j) for i in range(w + 1) for j in range(h + 1)
                 if i in (0, w) or j in (0, h))


_HEX: VertexSet = ((0, 0),) + NEIGHBOUR_OFFSETS


def _rooms(length: int) -> VertexSet:
    right = tuple((x + length + 3, y) for x, y in _HEX)
    return _HEX + tuple((1 + k, 0) for k in range(1, length + 1)) + right


def _tail(length: int) -> VertexSet:
    return _HEX + tuple((1 + k, 0) for k in range(1, length + 1))


def _polyhexes(n: int) -> list[VertexSet]:
    """Every connected set of ``n`` lattice vertices up to translation (fixed polyhexes)."""
    level: set[frozenset[Vertex]] = {frozenset({(0, 0)})}
    for _ in range(n - 1):
        nxt: set[frozenset[Vertex]] = set()
        for s in level:
            for v in s:
                for d in NEIGHBOUR_OFFSETS:
                    w = (v[0] + d[0], v[1] + d[1])
                    if w not in s:
                        t = s | {w}
                        mi, mj = min(u[0] for u in t), min(u[1] for u in t)
                        nxt.add(frozenset((u[0] - mi, u[1] - mj) for u in t))
        level = nxt
    return [tuple(sorted(s)) for s in sorted(level, key=sorted)]


def _family_path(size: int) -> list[tuple[str, VertexSet]]:
    return [(f"path-{n}", _path(n)) for n in range(2, size + 1)]


def _hex_ring(r: int) -> VertexSet:
    """The vertices at lattice distance exactly ``r`` from (0, 0): a ring of 6 r vertices."""
    def dist(i: int, j: int) -> int:
        return max(abs(i), abs(j), abs(i + j))
    return tuple((i, j) for i in range(-r, r + 1) for j in range(-r, r + 1) if dist(i, j) == r)


def _family_ring(size: int) -> list[tuple[str, VertexSet]]:
    out = [(f"ring-hex-{r}", _hex_ring(r)) for r in (1, 2, 3) if 6 * r <= size]
    for w in range(2, size):
        for h in range(2, w + 1):  # h = 1 would be a ladder
            if 2 * (w + h) <= size:
                out.append((f"ring-{w}x{h}", _ring(w, h)))
    return out


def _family_ladder(size: int) -> list[tuple[str, VertexSet]]:
    return [(f"ladder-{k}", tuple((i, j) for j in (0, 1) for i in range(k)))
            for k in range(2, size // 2 + 1)]


def _family_rooms(size: int) -> list[tuple[str, VertexSet]]:
    out = [(f"room-tail-{L}", _tail(L)) for L in range(1, size - 6)]
    out += [(f"rooms-{L}", _rooms(L)) for L in range(1, size - 13)]
    return out


def _family_polyhex(size: int) -> list[tuple[str, VertexSet]]:
    return [(f"polyhex-{n}-{k}", vs) for n in range(2, size + 1)
            for k, vs in enumerate(_polyhexes(n))]


#: family name -> builder(size) -> [(map name, vertex set)], size = the largest map's |V_a|
FAMILIES: tuple[tuple[str, Callable[[int], list[tuple[str, VertexSet]]]], ...] = (
    ("path", _family_path), ("ring", _family_ring), ("ladder", _family_ladder),
    ("polyhex", _family_polyhex), ("rooms", _family_rooms))


# -- starts ---------------------------------------------------------------------------------
def _components(vs: Sequence[Vertex], adjacency: dict) -> int:
    seen = {vs[0]}
    todo = deque([vs[0]])
    inside = set(vs)
    while todo:
        v = todo.popleft()
        for w in adjacency[v]:
            if w in inside and w not in seen:
                seen.add(w)
                todo.append(w)
    return len(seen)


def near_corner(world: World, starts: Sequence[Vertex]) -> bool:
    """Our reading of Ass. 2.2's "near a corner" (module docstring): the starts form a
    connected set that contains a vertex with at most 3 accessible neighbours."""
    adj = world.adjacency
    if not any(len(adj[s]) <= 3 for s in starts):
        return False
    return _components(list(starts), adj) == len(starts)


def start_sets(world: World, robots: int) -> Iterator[VertexSet]:
    """Every set of ``robots`` distinct vertices of V_a, in lattice order."""
    return itertools.combinations(sorted(world.V_a), robots)


def _far_vertex(world: World, starts: Sequence[Vertex]) -> Vertex:
    dist = {s: 0 for s in starts}
    todo = deque(starts)
    while todo:
        v = todo.popleft()
        for w in world.adjacency[v]:
            if w not in dist:
                dist[w] = dist[v] + 1
                todo.append(w)
    return max(sorted(dist), key=lambda v: dist[v])


# -- one case ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class HuntCase:
    """One chain of the hunt."""

    family: str
    map_name: str
    vertices: VertexSet
    robots: int
    starts: VertexSet
    situation: int
    budget: int | str | None  # max_bfs_checks: "auto", an integer or None (unbounded)
    corner: bool
    algorithm: str = "s3"


@dataclass
class HuntRecord:
    """What one chain showed."""

    case: HuntCase
    states: int = 0
    transitions: int = 0
    trap_states: int = 0
    seconds: float = 0.0
    refused: str = ""  # StateSpaceTooLarge message when the chain was too large
    chain: MarkovChain | None = field(default=None, repr=False)


_WORLDS: dict[tuple, World] = {}


def _world(case: HuntCase, params: Params) -> World:
    """The world of ``case`` (cached per map, target and parameters; starts are passed to
    the chain separately)."""
    key: tuple = (case.vertices, params, None)
    if key not in _WORLDS:
        if len(_WORLDS) > 256:
            _WORLDS.clear()
        _WORLDS[key] = World.build(graph_map(case.vertices, case.map_name), params)
    if case.situation == 2:
        return _WORLDS[key]
    target = _far_vertex(_WORLDS[key], case.starts)
    tkey = (case.vertices, params, target)
    if tkey not in _WORLDS:
        _WORLDS[tkey] = World.build(graph_map(case.vertices, case.map_name,
                                              targets=(target,)), params)
    return _WORLDS[tkey]


def hunt_case(case: HuntCase, params: Params, *, max_states: int = 200_000,
              keep_chain: bool = False, build: Callable[..., MarkovChain] = build_chain
              ) -> HuntRecord:
    """Build the chain of ``case`` and count its trap states.  ``build`` is the explorer
    (markov.chain.build_chain, or kernel.chain.build_chain_compiled: the same chain)."""
    p = Params.from_mapping({**params.to_dict(), "max_bfs_checks": case.budget})
    world = _world(case, p)
    t0 = time.process_time()
    rec = HuntRecord(case)
    try:
        chain = build(world, robots=case.robots, algorithm=case.algorithm,
                      situation=case.situation, starts=case.starts, max_states=max_states)
    except StateSpaceTooLarge as exc:
        rec.refused = str(exc)
        rec.seconds = time.process_time() - t0
        return rec
    good = reachability(chain)
    rec.states, rec.transitions = chain.n_states, chain.n_transitions
    rec.trap_states = int((~good).sum())
    rec.seconds = time.process_time() - t0
    if keep_chain or rec.trap_states:
        rec.chain = chain
    return rec


def cases(families: Sequence[str], size: int, robots: Sequence[int],
          situations: Sequence[int], budgets: Sequence[int | str | None], params: Params, *,
          all_starts_up_to: int = 7, polyhex_up_to: int = 5,
          algorithms: Sequence[str] = ("s3",)) -> Iterator[HuntCase]:
    """Every case of the hunt, family by family (module docstring)."""
    builders = dict(FAMILIES)
    for fam in families:
        for name, vs in builders[fam](polyhex_up_to if fam == "polyhex" else size):
            world = World.build(graph_map(vs, name), params)
            induced = {v: tuple((v[0] + d[0], v[1] + d[1]) for d in NEIGHBOUR_OFFSETS
                                if (v[0] + d[0], v[1] + d[1]) in set(vs)) for v in vs}
            if set(world.V_a) != set(vs) or dict(world.adjacency) != induced:
                raise RuntimeError(f"{name}: the map's V_a is not the intended graph")
            for m in robots:
                if m >= len(vs):
                    continue
                for starts in start_sets(world, m):
                    corner = near_corner(world, starts)
                    if not corner and len(vs) > all_starts_up_to:
                        continue
                    for sit in situations:
                        for b in budgets:
                            for alg in algorithms:
                                yield HuntCase(fam, name, vs, m, starts, sit, b, corner, alg)


def hunt(families: Sequence[str], *, size: int, robots: Sequence[int] = (2, 3, 4),
         situations: Sequence[int] = (1, 2),
         budgets: Sequence[int | str | None] = ("auto", None),
         params: Params | None = None, max_states: int = 200_000, deadline: float | None = None,
         all_starts_up_to: int = 7, polyhex_up_to: int = 5,
         on_record: Callable[[HuntRecord], None] | None = None,
         algorithms: Sequence[str] = ("s3",),
         build: Callable[..., MarkovChain] = build_chain) -> list[HuntRecord]:
    """Run every case (until ``deadline`` on ``time.monotonic()``, if given) with the
    explorer ``build`` (see :func:`hunt_case`)."""
    params = params or Params()
    out = []
    for case in cases(families, size, robots, situations, budgets, params,
                      all_starts_up_to=all_starts_up_to, polyhex_up_to=polyhex_up_to,
                      algorithms=algorithms):
        if deadline is not None and time.monotonic() > deadline:
            break
        rec = hunt_case(case, params, max_states=max_states, build=build)
        out.append(rec)
        if on_record is not None:
            on_record(rec)
    return out


def states_total(records: Sequence[HuntRecord]) -> int:
    """States explored over all records."""
    return int(np.sum([r.states for r in records])) if records else 0
