"""Lattice automorphisms of a map, and why the exact chain does not lump by them.

The issue asked to lump the chain by the map's lattice automorphisms (rotations and
reflections of the T grid that map V_a, its edges, the starts and the targets onto
themselves).  They are symmetries of the *map*, not of the algorithm: the choosing order
compares x, then y coordinates (§3.1 step 1, priority.py), and a BFS vertex's father is the
first neighbour in lattice neighbour order (bfs.py, ``NEIGHBOUR_OFFSETS``), which also decides
which vertices a budgeted search checks first.  A rotation or reflection changes both orders
(:func:`keeps_the_orders`: only the identity keeps them), so the image of a run is in general
not a run of the algorithm.  :func:`lattice_automorphisms` lists a map's automorphisms so that
a test can show it: from the starts and from their image the chains give different answers
(tests/test_markov_symmetry.py), hence no reduction by them is offered.  The relabelling of
robots (markov/states.py) stays the only lumping: it is exact.

>>> from trisearch.markov.hunt import graph_map
>>> from trisearch.algorithm import World
>>> from trisearch.params import Params
>>> w = World.build(graph_map([(0, 0), (1, 0), (2, 0)], "path-3"), Params())
>>> len(lattice_automorphisms(w))  # the identity and the half turn
2
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from trisearch.algorithm.world import World
from trisearch.grid import NEIGHBOUR_OFFSETS, Vertex

__all__ = ["LINEAR_MAPS", "Automorphism", "keeps_the_orders", "lattice_automorphisms"]

Linear = Callable[[Vertex], Vertex]


def _rot(v: Vertex) -> Vertex:
    """60 degrees anticlockwise in lattice coordinates: e1 -> e2, e2 -> e2 - e1."""
    return (-v[1], v[0] + v[1])


def _mirror(v: Vertex) -> Vertex:
    """The reflection x -> -x: point(i, j) = a (i + j/2, j sqrt(3)/2) -> (-i - j, j)."""
    return (-v[0] - v[1], v[1])


def _power(f: Linear, k: int) -> Linear:
    def g(v: Vertex) -> Vertex:
        for _ in range(k):
            v = f(v)
        return v
    return g


#: the 12 linear maps of the T lattice: 6 rotations, then 6 reflections
LINEAR_MAPS: tuple[Linear, ...] = tuple(_power(_rot, k) for k in range(6)) + tuple(
    (lambda f: (lambda v: f(_mirror(v))))(_power(_rot, k)) for k in range(6))


class Automorphism:
    """v -> linear(v) + shift, a lattice map that sends the map onto itself."""

    def __init__(self, linear: Linear, shift: Vertex, index: int) -> None:
        self.linear, self.shift, self.index = linear, shift, index

    def __call__(self, v: Vertex) -> Vertex:
        w = self.linear(v)
        return (w[0] + self.shift[0], w[1] + self.shift[1])

    @property
    def is_identity(self) -> bool:
        return self.index == 0 and self.shift == (0, 0)

    def __repr__(self) -> str:
        kind = f"rotation {60 * self.index}" if self.index < 6 else \
            f"reflection {self.index - 6}"
        return f"Automorphism({kind}, shift {self.shift})"


def keeps_the_orders(g: Automorphism) -> bool:
    """Whether ``g`` keeps the lattice neighbour order (the BFS's father order); only then
    could it keep the algorithm's choices.  True for the identity only."""
    image = [g.linear(d) for d in NEIGHBOUR_OFFSETS]
    return image == list(NEIGHBOUR_OFFSETS)


def lattice_automorphisms(world: World, starts: Sequence[Vertex] | None = None
                          ) -> list[Automorphism]:
    """Every lattice map that sends V_a onto itself, keeps its accessible edges, and sends
    the targets' detection sets and the set of ``starts`` (if given) onto themselves."""
    vs = sorted(world.V_a)
    vset = set(vs)
    adj = world.adjacency
    out = []
    for k, f in enumerate(LINEAR_MAPS):
        image = sorted(f(v) for v in vs)
        shift = (vs[0][0] - image[0][0], vs[0][1] - image[0][1])
        g = Automorphism(f, shift, k)
        if {g(v) for v in vs} != vset:
            continue
        if any({g(w) for w in adj[v]} != set(adj[g(v)]) for v in vs):
            continue
        if any(set(world.detects[g(v)]) != set(world.detects[v]) for v in vs):
            continue
        if starts is not None and {g(s) for s in starts} != set(starts):
            continue
        out.append(g)
    return out
