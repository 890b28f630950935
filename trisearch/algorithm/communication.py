"""Communication and sensing of other robots (§3.1 steps 1, 3, 6; §3.4 broadcasts).

* :func:`communication_neighbours` (N_c,i(k)): robots within r_c of robot i (ad-hoc mode).
* :func:`sensed_robots`: robots within r_so of robot i, the robot obstacles it senses.
* :func:`share_maps` (§3.1 step 3): one synchronous one-hop exchange of explored maps between
  communication neighbours; information travels further one hop per loop.
* Targets and the situation-II stop signal are *broadcast* to every robot (§3.4, §4.2
  "broadcasting mode ... for sending positions of found targets").
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from trisearch.algorithm.knowledge import Knowledge
from trisearch.grid import Vertex
from trisearch.maps.model import Point2

__all__ = ["broadcast_targets", "communication_neighbours", "sensed_robots", "share_maps",
           "within"]


def within(points: Sequence[Point2], radius: float, *, eps: float = 1e-9) -> list[list[int]]:
    """For every point, the indices of the other points at distance <= ``radius``."""
    n = len(points)
    out: list[list[int]] = [[] for _ in range(n)]
    lim = radius + eps
    for i in range(n):
        xi, yi = points[i]
        for j in range(i + 1, n):
            xj, yj = points[j]
            if math.hypot(xj - xi, yj - yi) <= lim:
                out[i].append(j)
                out[j].append(i)
    return out


def communication_neighbours(points: Sequence[Point2], r_c: float) -> list[list[int]]:
    """N_c,i(k) for every robot i: the robots within r_c (§3.1 step 1, "ad-hoc mode with r_c")."""
    return within(points, r_c)


def sensed_robots(points: Sequence[Point2], r_so: float) -> list[list[int]]:
    """Robot obstacles sensed by every robot: the other robots within r_so (§3.1 step 1)."""
    return within(points, r_so)


def share_maps(knowledge: Sequence[Knowledge], neighbours: Sequence[Sequence[int]],
               adjacency: Mapping[Vertex, tuple[Vertex, ...]]) -> list[int]:
    """§3.1 step 3: every robot merges the explored maps its communication neighbours send.

    The exchange is synchronous: everybody sends the map it had before the exchange, so
    information moves one hop per loop.  Returns how many vertices each robot learnt.
    """
    sent = {j for nb in neighbours for j in nb}
    snap = {j: frozenset(knowledge[j].visited) for j in sent}
    learnt = []
    for i, nb in enumerate(neighbours):
        n = 0
        for j in nb:
            n += knowledge[i].merge(snap[j], adjacency)
        learnt.append(n)
    return learnt


def broadcast_targets(knowledge: Sequence[Knowledge], found: set[int]) -> None:
    """§3.4: found targets are broadcast, every robot adds them to T_ki."""
    if found:
        for k in knowledge:
            k.targets |= found
