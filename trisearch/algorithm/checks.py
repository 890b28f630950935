"""Independent checks of a run, computed from positions only (they do not trust the rule).

Discrete collision-freedom on the grid: never two robots on one vertex, never two robots
swapping along an edge in one loop.  (The engine's rule also forbids entering a vertex that is
occupied at the start of the loop, i.e. "follow" moves; a follow move is not a discrete
collision and is counted separately, so that a rule change shows up.)
"""

from __future__ import annotations

from collections.abc import Sequence

from trisearch.grid import Vertex

__all__ = ["discrete_collisions"]


def discrete_collisions(paths: Sequence[Sequence[Vertex]], *,
                        present: Sequence[Sequence[bool]] | None = None) -> dict[str, int]:
    """Count same-vertex pairs, edge swaps and follow moves in robot paths p_i(0..K).

    ``paths[i][k]`` is robot i's vertex at loop k; all paths have the same length.
    ``present[i][k]`` False leaves robot i out of loop k (a robot that has vanished,
    :mod:`trisearch.algorithm.faults`).
    """
    m = len(paths)
    same = swaps = follows = 0
    if m == 0:
        return {"same_vertex": 0, "swap": 0, "follow": 0, "total": 0}
    n = len(paths[0])
    for k in range(n):
        here = [i for i in range(m) if present is None or present[i][k]]
        now = [paths[i][k] for i in range(m)]
        same += len(here) - len({now[i] for i in here})
        if k == 0:
            continue
        before = [paths[i][k - 1] for i in range(m)]
        where: dict[Vertex, list[int]] = {}
        for i in here:
            where.setdefault(before[i], []).append(i)
        for i in here:
            if now[i] == before[i]:
                continue
            for j in where.get(now[i], ()):
                if j == i:  # pragma: no cover - j stood on now[i] != before[i]: never i itself
                    continue
                if now[j] == before[i]:
                    if i < j:
                        swaps += 1
                elif now[j] != before[j]:  # j left: i followed it in
                    follows += 1
    return {"same_vertex": same, "swap": swaps, "follow": follows, "total": same + swaps}
