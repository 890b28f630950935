"""Variant ``s3-robust``: OUR extension of S3 (not the paper's) for robots that stop.

The paper claims (§1) that the system "can still work after some robots are broken" but models
no failure.  Under our fault model (faults.py) a robot that *stays* where it stopped breaks S3:
if it stopped before anybody heard where it stood, its vertex is unvisited in every working
robot's map, eq. (3) never holds and S3's robots route to it and wait for ever.  Two rules, both
off unless ``Variant.silent_loops`` = L > 0:

1. **silent obstacle -> blocked vertex.**  In step 1 robot i senses the robot obstacles within
   r_so and hears the positions of its communication neighbours.  An obstacle sensed on a vertex
   from which no position arrived is *silent* this loop (:func:`silent_vertices`).  A vertex
   silent in L loops in a row (:func:`note_silence`) becomes a *blocked vertex* of robot i:
   recorded as visited (so eq. (3) can hold), left out of N_s,i like a blocked sensing neighbour
   (§3.1 step 3), never discovered by the BFS (so it is neither a target nor on a route), and
   sent with the explored map in step 3 (:func:`share_blocked`).  A robot whose blocked set grew
   in a loop forgets its route and its search (they may pass through the vertex) and plans
   afresh.  Blocked is for ever, like visited.
2. **waiting ends.**  A robot that has waited L loops in a row on its route (eq. (1) branch
   ``route_blocked``: the next route vertex is not free) replans from its free sensing
   neighbours in the next loop (choose._plan); if nothing unvisited is reachable it stays.

It assumes r_so <= r_c (the defaults: 1.30 <= 2.05 m): then a working robot that is sensed is
also heard, and without message loss rule 1 never blocks a working robot, so without faults
``s3-robust`` runs exactly as ``s3`` unless rule 2 ends a wait.  With message loss a working
robot standing still can look silent (probability P^L) and its vertex is blocked for ever; the
benchmark measures what that costs (benchmarks/faults.py).  L: variants.SILENT_LOOPS.

Example
-------
>>> silent_vertices([(0, 0), (1, 0), (2, 0)], sensed=[1, 2], heard=[1])
{(2, 0)}
>>> note_silence({(2, 0): 1}, {(2, 0), (3, 0)}, blocked=())
{(2, 0): 2, (3, 0): 1}
"""

from __future__ import annotations

from collections.abc import Container, Iterable, Mapping, Sequence

from trisearch.algorithm.knowledge import Knowledge
from trisearch.grid import Vertex

__all__ = ["note_silence", "share_blocked", "silent_vertices"]


def silent_vertices(positions: Sequence[Vertex], sensed: Iterable[int],
                    heard: Iterable[int]) -> set[Vertex]:
    """The vertices of the robot obstacles a robot senses from which no position arrived."""
    talking = {positions[j] for j in heard}
    return {positions[j] for j in sensed} - talking


def note_silence(counts: Mapping[Vertex, int], silent: Iterable[Vertex],
                 blocked: Container[Vertex]) -> dict[Vertex, int]:
    """The loops in a row each vertex has been silent, after this loop (``counts``: before);
    blocked vertices are no longer counted, a vertex not silent now starts again from 0."""
    return {v: counts.get(v, 0) + 1 for v in silent if v not in blocked}


def share_blocked(knowledge: Sequence[Knowledge], neighbours: Sequence[Sequence[int]],
                  adjacency: Mapping[Vertex, tuple[Vertex, ...]]) -> list[bool]:
    """Step 3 for blocked vertices: every robot takes its neighbours' blocked vertices as they
    were before the exchange (synchronous, like communication.share_maps); whose grew."""
    snap = {j: frozenset(knowledge[j].blocked) for nb in neighbours for j in nb}
    grew = []
    for i, nb in enumerate(neighbours):
        g = False
        for j in nb:
            for v in snap[j]:
                g = knowledge[i].block(v, adjacency) or g
        grew.append(g)
    return grew
