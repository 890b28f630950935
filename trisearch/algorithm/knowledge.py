"""A robot's knowledge (§3.1 steps 1-3): its explored map and the targets it knows, T_ki.

The explored map is the set of *visited* vertices (stood on by this robot, or reported to it).
For a visited vertex the robot also knows its accessible neighbours (they were sensed there,
within r_so, and shared with the map), so the map needs no separate edge store: the edges are
looked up in the true geometry (:class:`~trisearch.algorithm.world.World`) for visited vertices
only.  The *frontier* is the set of known unvisited vertices: accessible neighbours of visited
vertices that are not visited.  It is kept up to date incrementally.

"A blocked sensing neighbour is also recorded as visited" (§3.1 step 3) is read as: a blocked
neighbour never counts as an unvisited sensing neighbour of that vertex (it is not in the
frontier through that edge), which is what eq. (1) and eq. (3) need.  The vertex itself is not
marked as stood on: an accessible vertex behind a thin wall can still be reached another way.

Variant ``s3-robust`` (ours, :mod:`trisearch.algorithm.robust`) adds the *blocked* vertices: held
by a robot that went silent; recorded as visited, and shared with the map (:meth:`block`).

Example
-------
>>> adj = {(0, 0): ((1, 0),), (1, 0): ((0, 0),)}
>>> k = Knowledge.at((0, 0), adj)
>>> sorted(k.frontier)
[(1, 0)]
>>> k.visit((1, 0), adj); sorted(k.frontier)
[]
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from trisearch.grid import Vertex

__all__ = ["Knowledge"]


@dataclass
class Knowledge:
    """Explored map (visited set + frontier) and known targets T_ki of one robot."""

    visited: set[Vertex] = field(default_factory=set)
    frontier: set[Vertex] = field(default_factory=set)
    targets: set[int] = field(default_factory=set)  # T_ki: indices of known targets
    blocked: set[Vertex] = field(default_factory=set)  # s3-robust: vertices held by silent robots

    @classmethod
    def at(cls, start: Vertex, adjacency: Mapping[Vertex, tuple[Vertex, ...]]) -> Knowledge:
        """The knowledge of a robot that has only seen its start vertex."""
        k = cls()
        k.visit(start, adjacency)
        return k

    def visit(self, v: Vertex, adjacency: Mapping[Vertex, tuple[Vertex, ...]]) -> None:
        """Record ``v`` as visited (its accessible neighbours become known)."""
        if v in self.visited:
            return
        self.visited.add(v)
        self.frontier.discard(v)
        visited = self.visited
        for w in adjacency[v]:
            if w not in visited:
                self.frontier.add(w)

    def merge(self, visited: Iterable[Vertex],
              adjacency: Mapping[Vertex, tuple[Vertex, ...]]) -> int:
        """Merge another robot's explored map (§3.1 step 3); return how many vertices were new."""
        new = set(visited) - self.visited
        for v in new:  # order does not matter: the result is the union
            self.visit(v, adjacency)
        return len(new)

    def block(self, v: Vertex, adjacency: Mapping[Vertex, tuple[Vertex, ...]]) -> bool:
        """s3-robust: record ``v`` as blocked (and visited, for eq. (3)); whether it was new."""
        if v in self.blocked:
            return False
        self.visit(v, adjacency)
        self.blocked.add(v)
        return True

    def is_unvisited(self, v: Vertex) -> bool:
        """Whether ``v`` is unvisited in this robot's explored map."""
        return v not in self.visited

    def copy(self) -> Knowledge:
        """An independent copy."""
        return Knowledge(set(self.visited), set(self.frontier), set(self.targets),
                         set(self.blocked))
