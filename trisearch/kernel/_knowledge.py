"""Explored maps of the compiled loop (kernel/_search.py): Knowledge.visit and share_maps.

``visited[r, v]`` (uint8), the same as a bitset ``bits[r]``, and an append-only log
``log[r, :loglen[r]]`` of the vertices in the order robot r learnt them.

Eq. (3) (Knowledge.frontier empty) is ``fcount[r] == 0``.  The frontier (known unvisited
accessible vertices: accessible neighbours of visited vertices) is empty exactly when robot
r's visited set is closed under adjacency, i.e. a union of whole connected components of the
(symmetric) accessible graph.  So ``fcount[r]`` counts robot r's *open* components: touched
but not all visited (KernelWorld.components: ``comp[v]`` the component of v).  ``ccount[r, c]``
starts at |c| (untouched); the first visit in c makes it -|c| + 1 and opens c, each further one
adds 1, and 0 closes c.  A visit costs O(1), not a scan of the neighbours' neighbours.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from trisearch.kernel._bfs import _u

__all__: list[str] = []


@njit(cache=True)
def _settle(r, lo, hi, visited, bits, log, fcount, comp, ccount):
    """The vertices ``log[r, lo:hi]``, new to robot r and distinct, become visited: the map,
    its bitset and the open-component count (Knowledge.visit; module docstring).  One call
    settles many: a call passing arrays costs a refcount pair per array (numba keeps them
    even when inlined), so callers batch."""
    ur = _u(r)  # unsigned indices: no wrap-around code (kernel/_bfs._u)
    for q in range(lo, hi):
        v = _u(log[ur, _u(q)])
        visited[ur, v] = 1
        bits[ur, v >> _u(6)] |= np.uint64(1) << (v & _u(63))
        c = _u(comp[v])
        x = ccount[ur, c]
        if x > 0:  # the first visit in component c: it opens
            x = -x
            fcount[ur] += 1
        x += 1
        if x == 0:  # every vertex of c visited: it closes
            fcount[ur] -= 1
        ccount[ur, c] = x


@njit(cache=True)
def _visit(r, v, visited, bits, log, loglen, fcount, comp, ccount):
    """Knowledge.visit: record v as visited by robot r, in its log too."""
    if visited[r, v]:
        return
    log[r, loglen[r]] = v
    loglen[r] += 1
    _settle(r, loglen[r] - 1, loglen[r], visited, bits, log, fcount, comp, ccount)


@njit(cache=True)
def _learn_positions(m, pos, src, cnt, visited, bits, log, loglen, fcount, comp, ccount):
    """Step 1: every robot i visits the positions it received, ``pos[src[i, :cnt[i]]]``
    (Knowledge.visit each, in that order), one call for all."""
    for i in range(m):
        lo = loglen[i]
        end = lo
        for a in range(cnt[i]):
            v = pos[src[i, a]]
            if not visited[i, v]:
                visited[i, v] = 1  # settled below; marked now so that it is logged once
                log[i, end] = v
                end += 1
        if end > lo:
            loglen[i] = end
            _settle(i, lo, end, visited, bits, log, fcount, comp, ccount)


@njit(cache=True)
def _share(m, comm, ccnt, visited, bits, log, loglen, cursor, snap, fcount, comp, ccount,
           pmark, stamp0):
    """Step 3, share_maps: one synchronous one-hop exchange of explored maps.

    Phase 1 collects, for every robot, what its neighbours' maps *before the exchange* hold
    that it lacks, appended after its log: from a neighbour's log since the last merge
    (``cursor``), or, when that is longer than the map's bitset, as the bitset difference.
    Phase 2 then marks them visited.  The union is the same either way (order does not
    matter); the two phases keep the exchange synchronous.  When every map is the same (as
    after step 1 whenever all robots hear all: the maps were equal after the last exchange and
    all learnt the same positions), the exchange brings nothing: m bitsets are compared, not
    m^2 merged."""
    nwords = bits.shape[1]
    for j in range(m):
        snap[j] = loglen[j]
    same = True  # all maps the same set: the sizes first, then the bitsets (no call)
    for j in range(1, m):
        if loglen[j] != loglen[0]:
            same = False
            break
    for j in range(1, m if same else 1):
        for w in range(nwords):
            if bits[j, w] != bits[0, w]:
                same = False
                break
        if not same:
            break
    if same:
        for i in range(m):
            for a in range(ccnt[i]):
                cursor[i, comm[i, a]] = snap[comm[i, a]]
        return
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
                for q in range(cursor[i, j], snap[j]):  # unsigned indices (kernel/_bfs._u)
                    v = _u(log[_u(j), _u(q)])
                    if not visited[_u(i), v] and pmark[v] != stamp:
                        pmark[v] = stamp
                        log[_u(i), _u(end)] = v
                        end += 1
            cursor[i, j] = snap[j]
        loglen[i] = end
    for i in range(m):
        if loglen[i] > snap[i]:
            _settle(i, snap[i], loglen[i], visited, bits, log, fcount, comp, ccount)
