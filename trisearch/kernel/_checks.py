"""checks.discrete_collisions over the kernel's position array, compiled (same counts), with the
presence mask of loop.Engine.presence (a robot that vanishes at the start of loop g stands at
its vertex up to loop g and is absent after)."""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["nb_discrete_collisions"]


@njit(cache=True)
def nb_discrete_collisions(positions, n, gone):
    """checks.discrete_collisions: (same_vertex, swap, follow) of paths positions[k, i]
    (vertex ids < n); robot i is present at loop k iff k <= gone[i].  Two passes a loop: the
    present robots' vertices of loop k (stamped, to count the distinct ones) and of loop k - 1
    (linked lists by vertex, stamped k: no reset; the counts do not depend on the lists'
    order), then every present robot that moved looks up who stood on its new vertex."""
    loops, m = positions.shape[0], positions.shape[1]
    head = np.empty(n, np.int64)  # robots standing on v before the move: a linked list
    stamp = np.zeros(n, np.int64)  # head[v] holds loop k's list iff stamp[v] == k + 1
    nxt = np.empty(m, np.int64)
    seen = np.zeros(n, np.int64)
    same = swaps = follows = 0
    for k in range(loops):
        distinct = 0
        here = 0
        for i in range(m):
            if k > gone[i]:
                continue
            here += 1
            v = positions[k, i]
            if seen[v] != k + 1:
                seen[v] = k + 1
                distinct += 1
            if k > 0:
                u = positions[k - 1, i]
                if stamp[u] != k + 1:
                    stamp[u] = k + 1
                    head[u] = -1
                nxt[i] = head[u]
                head[u] = i
        same += here - distinct
        if k == 0:
            continue
        for i in range(m):
            if k > gone[i]:
                continue
            before_i = positions[k - 1, i]
            now_i = positions[k, i]
            if now_i == before_i or stamp[now_i] != k + 1:
                continue
            j = head[now_i]
            while j >= 0:
                if j != i:
                    if positions[k, j] == before_i:
                        if i < j:
                            swaps += 1
                    elif positions[k, j] != positions[k - 1, j]:
                        follows += 1
                j = nxt[j]
    return same, swaps, follows
