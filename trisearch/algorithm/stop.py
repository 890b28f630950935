"""The stop strategies of §3.4.

* eq. (2), situation I: robot i stops (p_i(k+1) = p_i(k)) once |T_ki| = |T|.  Found targets are
  broadcast, so all robots stop in the same loop.
* eq. (3), situation II: robot i stops once no visited vertex of its explored map has an
  unvisited accessible sensing neighbour (its frontier is empty); it then broadcasts its targets
  and a stop signal, and every robot terminates.
"""

from __future__ import annotations

from collections.abc import Mapping

from trisearch.algorithm.knowledge import Knowledge
from trisearch.grid import Vertex

__all__ = ["explored_map_complete", "stop_rule_2", "stop_rule_3"]


def stop_rule_2(knowledge: Knowledge, n_targets: int) -> bool:
    """eq. (2): |T_ki| = |T| (situation I)."""
    return len(knowledge.targets) >= n_targets


def stop_rule_3(knowledge: Knowledge) -> bool:
    """eq. (3): every visited vertex has no unvisited accessible sensing neighbour (situation II).

    Uses the incrementally kept frontier; :func:`explored_map_complete` is the literal check.
    """
    return not knowledge.frontier


def explored_map_complete(visited: set[Vertex],
                          adjacency: Mapping[Vertex, tuple[Vertex, ...]]) -> bool:
    """eq. (3) evaluated literally: for all visited v, all accessible neighbours are visited."""
    return all(w in visited for v in visited for w in adjacency[v])
