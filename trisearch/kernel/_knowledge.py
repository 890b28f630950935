"""Explored maps of the compiled loop (kernel/_search.py): Knowledge.visit and share_maps.

``visited[r, v]`` (uint8), the same as a bitset ``bits[r]``, and an append-only log
``log[r, :loglen[r]]`` of the vertices in the order robot r learnt them; ``fcount[r]`` =
|known unvisited accessible vertices|, kept incrementally (eq. (3) is ``fcount[r] == 0``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__: list[str] = []


@njit(cache=True)
def _settle(r, v, visited, bits, fcount, indptr, indices):
    """Mark v visited by robot r (it was not) and keep the frontier count (Knowledge.visit)."""
    was_frontier = False
    for e in range(indptr[v], indptr[v + 1]):
        if visited[r, indices[e]]:
            was_frontier = True
            break
    visited[r, v] = 1
    bits[r, v >> 6] |= np.uint64(1) << np.uint64(v & 63)
    if was_frontier:
        fcount[r] -= 1
    for e in range(indptr[v], indptr[v + 1]):
        w = indices[e]
        if visited[r, w]:
            continue
        known = False
        for f in range(indptr[w], indptr[w + 1]):
            x = indices[f]
            if x != v and visited[r, x]:
                known = True
                break
        if not known:
            fcount[r] += 1


@njit(cache=True)
def _visit(r, v, visited, bits, log, loglen, fcount, indptr, indices):
    """Knowledge.visit: record v as visited by robot r, in its log too."""
    if visited[r, v]:
        return
    _settle(r, v, visited, bits, fcount, indptr, indices)
    log[r, loglen[r]] = v
    loglen[r] += 1

@njit(cache=True)
def _share(m, comm, ccnt, visited, bits, log, loglen, cursor, snap, fcount, indptr, indices,
           pmark, stamp0):
    """Step 3, share_maps: one synchronous one-hop exchange of explored maps.

    Phase 1 collects, for every robot, what its neighbours' maps *before the exchange* hold
    that it lacks, appended after its log: from a neighbour's log since the last merge
    (``cursor``), or, when that is longer than the map's bitset, as the bitset difference.
    Phase 2 then marks them visited.  The union is the same either way (order does not
    matter); the two phases keep the exchange synchronous."""
    nwords = bits.shape[1]
    for j in range(m):
        snap[j] = loglen[j]
    for i in range(m):
        stamp = stamp0 + i + 1
        end = snap[i]
        for a in range(ccnt[i]):
            j = comm[i, a]
            if snap[j] - cursor[i, j] > nwords:
                for w in range(nwords):
                    x = bits[j, w] & ~bits[i, w]
                    while x != 0:
                        low = x & (~x + np.uint64(1))
                        v = w * 64 + np.int64(np.log2(np.float64(low)))
                        if pmark[v] != stamp:
                            pmark[v] = stamp
                            log[i, end] = v
                            end += 1
                        x ^= low
            else:
                for q in range(cursor[i, j], snap[j]):
                    v = log[j, q]
                    if not visited[i, v] and pmark[v] != stamp:
                        pmark[v] = stamp
                        log[i, end] = v
                        end += 1
            cursor[i, j] = snap[j]
        loglen[i] = end
    for i in range(m):
        for q in range(snap[i], loglen[i]):
            _settle(i, np.int64(log[i, q]), visited, bits, fcount, indptr, indices)
