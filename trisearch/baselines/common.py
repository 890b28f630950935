"""What every baseline shares: the world indexed for speed, the run's uniforms, collisions.

The baselines run on the same T grid and the same §3.3 motion model as S1-S3 (one edge per
loop, loop time t_c + the slowest robot's rotation + translation).  To keep the per-loop cost
tiny, :class:`IndexedWorld` turns the :class:`~trisearch.algorithm.world.World` into integer
arrays once:

* vertices are numbered ``0..n-1`` in the World's lattice order ``(j, i)``;
* ``neighbours[v]`` are ``(w, d)`` pairs: accessible neighbour ``w`` in lattice direction ``d``
  (the index in :data:`~trisearch.grid.NEIGHBOUR_OFFSETS`), so a map-free walk can "keep going
  straight" by looking up direction ``d`` in ``step[v]``;
* a robot's heading is one of 7 states (the six lattice directions, or the initial heading 0)
  and ``move_time[h][d]`` / ``next_heading[h][d]`` are computed by
  :func:`~trisearch.algorithm.motion.plan_move` itself, so the loop time is the engine's;
* vertex sets (explored maps, the union of visited vertices) are Python ints used as bit sets.

Collisions (§4.2) are counted with the semantics of
:func:`~trisearch.algorithm.checks.discrete_collisions`: per loop, robots minus distinct
vertices after the move (same vertex), plus pairs that swapped along an edge.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from trisearch.algorithm.motion import plan_move
from trisearch.algorithm.priority import priority_key
from trisearch.algorithm.world import World
from trisearch.grid import NEIGHBOUR_OFFSETS, Vertex

__all__ = ["IndexedWorld", "Uniforms", "indexed_world", "loop_collisions"]

#: Heading state of a robot that has not moved yet (heading 0, the x axis, as in the engine).
INITIAL_HEADING = 6


@dataclass(frozen=True)
class IndexedWorld:
    """A :class:`World` as integer tables (see module docstring)."""

    world: World
    vertices: tuple[Vertex, ...]  # index -> vertex
    index: dict[Vertex, int]  # vertex -> index
    neighbours: tuple[tuple[tuple[int, int], ...], ...]  # v -> ((w, direction), ...)
    step: tuple[tuple[int, ...], ...]  # v -> 6 entries: neighbour in direction d, or -1
    detects: tuple[tuple[int, ...], ...]  # v -> target indices within r_st
    xy: tuple[tuple[float, float], ...]
    rank: tuple[int, ...]  # §3.1 step 1 choosing order of a robot on v (0 chooses first)
    components: tuple[int, ...]  # bit sets of the connected components of V_a
    component_of: tuple[int, ...]  # v -> component number
    unit: tuple[tuple[float, float], ...]  # world unit vector of lattice direction d
    move_time: tuple[tuple[float, ...], ...]  # [heading state][direction] -> t_rot + t_trans
    next_heading: tuple[tuple[int, ...], ...]  # [heading state][direction] -> heading state
    t_c: float

    @property
    def n(self) -> int:
        """|V_a|."""
        return len(self.vertices)

    def bit(self, v: int) -> int:
        """The bit set {v}."""
        return 1 << v

    def reachable(self, starts: Sequence[int]) -> int:
        """Bit set of the components of V_a that contain a start."""
        mask = 0
        for s in starts:
            mask |= self.components[self.component_of[s]]
        return mask

    def closed(self, visited: int) -> bool:
        """eq. (3) on a bit set: no visited vertex has an unvisited accessible neighbour.

        A vertex set is closed under adjacency iff it is a union of connected components.
        """
        for c in self.components:
            part = visited & c
            if part and part != c:
                return False
        return True


def _build(world: World) -> IndexedWorld:
    vertices = tuple(sorted(world.V_a, key=lambda v: (v[1], v[0])))
    index = {v: k for k, v in enumerate(vertices)}
    offsets = {o: d for d, o in enumerate(NEIGHBOUR_OFFSETS)}
    neighbours = []
    step = []
    for v in vertices:
        row = [-1] * 6
        nb = []
        for w in world.adjacency[v]:
            d = offsets[(w[0] - v[0], w[1] - v[1])]
            row[d] = index[w]
            nb.append((index[w], d))
        neighbours.append(tuple(nb))
        step.append(tuple(row))
    # connected components (iterative, on the index graph)
    component_of = [-1] * len(vertices)
    components = []
    for s in range(len(vertices)):
        if component_of[s] >= 0:
            continue
        c = len(components)
        component_of[s] = c
        stack, mask = [s], 0
        while stack:
            u = stack.pop()
            mask |= 1 << u
            for w, _ in neighbours[u]:
                if component_of[w] < 0:
                    component_of[w] = c
                    stack.append(w)
        components.append(mask)
    xy = tuple(world.xy[v] for v in vertices)
    a = world.params.a
    keys = [priority_key(False, p, scale=a)[:3] for p in xy]
    order = sorted(range(len(vertices)), key=lambda k: keys[k])
    rank = [0] * len(vertices)
    for r, k in enumerate(order):
        rank[k] = r
    # motion tables from the engine's own motion model (§3.3)
    grid = world.grid
    o = grid.point((0, 0))
    vec = []
    for off in NEIGHBOUR_OFFSETS:
        p = grid.point(off)
        vec.append((p[0] - o[0], p[1] - o[1]))
    unit = tuple((x / math.hypot(x, y), y / math.hypot(x, y)) for x, y in vec)
    angles = [math.atan2(y, x) for x, y in vec] + [0.0]
    move_time = []
    next_heading = []
    for h, heading in enumerate(angles):
        times, heads = [], []
        for d in range(6):
            mv = plan_move((0.0, 0.0), vec[d], heading, world.params)
            times.append(mv.duration)
            heads.append(d if mv.t_rot > 0 else h)
        move_time.append(tuple(times))
        next_heading.append(tuple(heads))
    detects = tuple(tuple(world.detects.get(v, ())) for v in vertices)
    return IndexedWorld(world=world, vertices=vertices, index=index,
                        neighbours=tuple(neighbours), step=tuple(step), detects=detects, xy=xy,
                        rank=tuple(rank), components=tuple(components),
                        component_of=tuple(component_of), unit=unit,
                        move_time=tuple(move_time), next_heading=tuple(next_heading),
                        t_c=world.params.t_c)


_CACHE: dict[int, IndexedWorld] = {}


def indexed_world(world: World) -> IndexedWorld:
    """The :class:`IndexedWorld` of ``world``, built once per World object (cached)."""
    iw = _CACHE.get(id(world))
    if iw is not None and iw.world is world:
        return iw
    if len(_CACHE) >= 16:
        _CACHE.clear()
    iw = _build(world)
    _CACHE[id(world)] = iw
    return iw


class Uniforms:
    """Uniform floats in [0, 1) from ``np.random.default_rng(seed)``, drawn in blocks.

    The run's only randomness; the same seed gives the same sequence.  ``choice(n)`` is
    ``floor(u n)``, a uniform index in ``range(n)``.
    """

    def __init__(self, rng: np.random.Generator, block: int = 4096) -> None:
        self._rng = rng
        self._block = block
        self._buf: list[float] = []
        self._pos = 0

    def next(self) -> float:
        """One uniform in [0, 1)."""
        if self._pos >= len(self._buf):
            self._buf = self._rng.random(self._block).tolist()
            self._pos = 0
        u = self._buf[self._pos]
        self._pos += 1
        return u

    def choice(self, n: int) -> int:
        """A uniform index in ``range(n)`` (``n >= 1``; no draw when ``n == 1``)."""
        if n == 1:
            return 0
        return min(int(self.next() * n), n - 1)


def loop_collisions(before: Sequence[int], after: Sequence[int]) -> tuple[int, int]:
    """Collisions of one loop: ``(same_vertex, swap)``, as
    :func:`~trisearch.algorithm.checks.discrete_collisions` counts them.

    ``same_vertex`` = robots minus distinct vertices after the move; ``swap`` = pairs
    ``i < j`` that exchanged vertices along an edge.
    """
    m = len(after)
    same = m - len(set(after))
    swaps = 0
    if m > 1:
        where: dict[int, list[int]] = {}
        for i, p in enumerate(before):
            where.setdefault(p, []).append(i)
        for i in range(m):
            if after[i] == before[i]:
                continue
            for j in where.get(after[i], ()):
                if j > i and after[j] == before[i]:
                    swaps += 1
    return same, swaps
