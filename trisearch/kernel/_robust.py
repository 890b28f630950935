"""Variant s3-robust in the compiled loop (kernel/_search.py): algorithm/robust.py over arrays.

Per robot r: ``blocked[r, v]`` (uint8) and the log ``blog[r, :blen[r]]`` of its blocked vertices
(Knowledge.blocked); ``scount[r, v]`` the loops in a row vertex v has been silent and
``slast[r, v]`` the last loop it was (robust.note_silence keeps only the vertices silent in the
loop before: here a count whose ``slast`` is not k - 1 starts again).  The BFS never discovers
a blocked vertex: ``_bfs_start`` marks them as discovered (kernel/_bfs.py), which is the same
as bfs._expand skipping them while the blocked set stays unchanged during a search -- it does:
a robot whose blocked set grows drops its search (``_drop``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from trisearch.kernel._bfs import _ACTIVE, _RHEAD, _RLEN, _WAIT
from trisearch.kernel._knowledge import _visit

__all__: list[str] = []


@njit(cache=True)
def _block(r, v, blocked, blog, blen, visited, bits, log, loglen, fcount, comp, ccount):
    """Knowledge.block: v blocked (and visited) for robot r; whether it was new."""
    if blocked[r, v]:
        return False
    _visit(r, v, visited, bits, log, loglen, fcount, comp, ccount)
    blocked[r, v] = 1
    blog[r, blen[r]] = v
    blen[r] += 1
    return True


@njit(cache=True)
def _silence(k, m, L, pos, mode, sens, scnt, talk, tcnt, scount, slast, blocked, blog, blen,
             grew, visited, bits, log, loglen, fcount, comp, ccount):
    """loop.Engine._silence (robust.silent_vertices, note_silence): every working robot counts
    the sensed obstacles on vertices no heard position (``talk[i, :tcnt[i]]``) names; a vertex
    silent in L loops in a row is blocked.  Returns whether any silence is being counted."""
    pending = False
    for i in range(m):
        if mode[i] != 0:
            continue
        for b in range(scnt[i]):
            v = pos[sens[i, b]]
            if blocked[i, v] or slast[i, v] == k:
                continue
            heard = False
            for a in range(tcnt[i]):
                if pos[talk[i, a]] == v:
                    heard = True
                    break
            if heard:
                continue
            pending = True
            scount[i, v] = scount[i, v] + 1 if slast[i, v] == k - 1 else 1
            slast[i, v] = k
            if scount[i, v] >= L and _block(i, v, blocked, blog, blen, visited, bits, log,
                                            loglen, fcount, comp, ccount):
                grew[i] = True
    return pending


@njit(cache=True)
def _share_blocked(m, comm, ccnt, blocked, blog, blen, bsnap, grew, visited, bits, log, loglen,
                   fcount, comp, ccount):
    """robust.share_blocked: every robot takes its neighbours' blocked vertices as they were
    before the exchange (``bsnap``: the log lengths then)."""
    for j in range(m):
        bsnap[j] = blen[j]
    for i in range(m):
        for a in range(ccnt[i]):
            j = comm[i, a]
            for q in range(bsnap[j]):
                if _block(i, np.int64(blog[j, q]), blocked, blog, blen, visited, bits, log, loglen,
                          fcount, comp, ccount):
                    grew[i] = True


@njit(cache=True)
def _drop(m, grew, rs):
    """loop.Engine._replan: a robot whose blocked set grew forgets its route and search."""
    for i in range(m):
        if grew[i]:
            rs[i, _RLEN] = 0
            rs[i, _RHEAD] = 0
            rs[i, _ACTIVE] = 0
            rs[i, _WAIT] = 0
            grew[i] = False
