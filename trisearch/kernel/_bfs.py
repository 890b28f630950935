"""The BFS of the compiled loop (kernel/_search.py): bfs.start_bfs / bfs_route / continue_search.

Robot r's search lives in the row ``bfs[r + rs[r, _SLOT]]`` (0: its own row; run_search
lends rows only to the robots that search, kernel/_search.py): ``father``, ``depth``,
``mark`` (search id: a vertex is discovered in the current search iff ``mark == sid``) and
the FIFO ``queue``; found nearest unvisited vertices are flagged by ``_FOUND`` in ``depth``.
Scalar per-robot state is one row ``rs[r]``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from trisearch.kernel._draws import nb_draw_index

if TYPE_CHECKING:
    from trisearch.kernel.world import KernelWorld

__all__: list[str] = []

_FOUND = 1 << 30

# per-robot scalar state rs[r, :] (one array, so that calls stay cheap)
_RLEN, _RHEAD, _ACTIVE, _NFIRST, _SID, _QHEAD, _QTAIL, _QFOUND, _DFOUND = range(9)
_FIRST = 9  # rs[r, 9:15] the free first steps of the open search, rs[r, 15] its origin
_ORIGIN = 15
_CHECKS = 16  # checks of the open search over all loops (BfsProgress.checks)
_RVER = 17  # how many routes robot r has taken (a route's identity, for _signature)
_SUPP = 18  # |support| of the choice _plan made (Choice.support; forced when <= 1)
_WAIT = 19  # s3-robust: loops waited on the route in a row (RobotState.waited)
_SLOT = 20  # robot r's BFS row is bfs[r + rs[r, _SLOT]] (0, the default: row r)
_RS = 21
# BFS arrays of a row, bfs[b, :, v]
_FATHER, _DEPTH, _MARK, _QUEUE = range(4)


def adjacency32(kworld: KernelWorld) -> tuple[np.ndarray, np.ndarray]:
    """``kworld``'s CSR adjacency (indptr, indices) as int32, made once per world: the BFS
    reads a vertex's neighbours for every vertex it expands, and half the bytes is half the
    cache lines (at 10^6 vertices its time is mostly cache misses).  run_search and the chain
    explorer take this form, so that their callees compile once."""
    got = kworld._derived.get("adjacency32")
    if got is None:
        if kworld.indices.shape[0] >= 1 << 31:
            raise ValueError(f"{kworld.indices.shape[0]} edges: more than int32 holds")
        got = (kworld.indptr.astype(np.int32), kworld.indices.astype(np.int32))
        kworld._derived["adjacency32"] = got
    return got


@njit(cache=True, inline="always")
def _u(i):
    """A non-negative index as unsigned: numba does not wrap an unsigned index around."""
    return np.uint64(i)


@njit(cache=True, inline="always")
def _is_free(v, free, nfree):
    for a in range(nfree):
        if free[a] == v:
            return True
    return False


@njit(cache=True)
def _bfs_start(r, p, free, nfree, rs, bfs, blog, blen):
    """bfs.start_bfs: a fresh search from p whose breadth 1 is the free sensing neighbours.
    s3-robust: robot r's blocked vertices ``blog[r, :blen[r]]`` are marked discovered, so
    that no search finds or crosses them (bfs._expand's ``blocked``)."""
    b = r + rs[r, _SLOT]
    father = bfs[b, _FATHER]
    depth = bfs[b, _DEPTH]
    mark = bfs[b, _MARK]
    queue = bfs[b, _QUEUE]
    rs[r, _SID] += 1
    sid = rs[r, _SID]
    for q in range(blen[r]):
        mark[blog[r, q]] = sid
    mark[p] = sid
    father[p] = -1
    depth[p] = 0
    tail = 0
    for a in range(nfree):
        w = free[a]
        if mark[w] != sid:
            mark[w] = sid
            father[w] = p
            depth[w] = 1
            queue[tail] = w
            tail += 1
    rs[r, _QHEAD] = 0
    rs[r, _QTAIL] = tail
    rs[r, _QFOUND] = -1
    rs[r, _DFOUND] = -1
    rs[r, _ORIGIN] = p
    rs[r, _CHECKS] = 0
    rs[r, _NFIRST] = nfree
    for a in range(nfree):
        rs[r, _FIRST + a] = free[a]
    rs[r, _ACTIVE] = 1


@njit(cache=True, inline="always")
def _expand(w, sid, father, depth, mark, queue, tail, indptr, indices):
    """bfs._expand: discover w's accessible neighbours; returns the new queue tail.
    Indices are cast to unsigned (``_u``; free): numba wraps a signed index around
    (a[-1]), which costs a shift, a mask and an add per access and half of the BFS's time."""
    dw = depth[_u(w)] & (_FOUND - 1)
    for e in range(indptr[_u(w)], indptr[_u(w + 1)]):
        x = indices[_u(e)]
        ux = _u(x)
        if mark[ux] != sid:
            mark[ux] = sid
            father[ux] = w
            depth[ux] = dw + 1
            queue[_u(tail)] = x
            tail += 1
    return tail


@njit(cache=True)
def _bfs_run(r, left, count_first, ties_first, visited, indptr, indices, rs, bfs):
    """bfs.bfs_route on the open search of robot r, at most ``left`` checks (< 0: no limit):
    re-check the found vertices (bfs._recheck), then check FIFO until the nearest breadth is
    complete.  Returns (status, checks): status 0 none, 1 found, 2 incomplete."""
    b = r + rs[r, _SLOT]
    father = bfs[b, _FATHER]
    depth = bfs[b, _DEPTH]
    mark = bfs[b, _MARK]
    queue = bfs[b, _QUEUE]
    sid = rs[r, _SID]
    head = rs[r, _QHEAD]
    tail = rs[r, _QTAIL]
    qfound = rs[r, _QFOUND]
    dfound = rs[r, _DFOUND]
    if qfound >= 0:  # a resumed search drops found vertices that became visited
        first = -1
        for q in range(qfound, head):
            w = queue[_u(q)]
            if depth[_u(w)] & _FOUND:
                if visited[_u(r), _u(w)]:
                    depth[_u(w)] &= _FOUND - 1
                    tail = _expand(w, sid, father, depth, mark, queue, tail, indptr, indices)
                elif first < 0:
                    first = q
        qfound = first
        dfound = -1 if first < 0 else depth[_u(queue[_u(first)])] & (_FOUND - 1)
    status = 0
    u = 0
    while head < tail:
        w = queue[_u(head)]
        dw = depth[_u(w)] & (_FOUND - 1)
        if qfound >= 0 and (ties_first or dw > dfound):
            break
        free_check = dw == 0 or (dw == 1 and not count_first)
        if not free_check and left >= 0 and u >= left:
            status = 2
            break
        head += 1
        if not free_check:
            u += 1
        if free_check or visited[_u(r), _u(w)]:
            tail = _expand(w, sid, father, depth, mark, queue, tail, indptr, indices)
            continue
        depth[_u(w)] |= _FOUND
        if qfound < 0:
            qfound = head - 1
            dfound = dw
    rs[r, _QHEAD] = head
    rs[r, _QTAIL] = tail
    rs[r, _QFOUND] = qfound
    rs[r, _DFOUND] = dfound
    rs[r, _CHECKS] += u
    if status == 0 and qfound >= 0:
        status = 1
    return status, u


@njit(cache=True)
def _take_route(r, seed, k, flag, route, rs, bfs, found_buf):
    """choose._new_route: draw one of the nearest unvisited vertices found, store its route
    (the father chain, reversed, without the origin) and return its first step."""
    b = r + rs[r, _SLOT]
    depth = bfs[b, _DEPTH]
    queue = bfs[b, _QUEUE]
    c = np.int64(0)  # not 0: see kernel/_search.py (Literal[int] compiles)
    for q in range(rs[r, _QFOUND], rs[r, _QHEAD]):
        w = queue[q]
        if depth[w] & _FOUND:
            found_buf[c] = w
            c += 1
    target = found_buf[nb_draw_index(seed, k, r, c, np.int64(0))]
    rs[r, _SUPP] = c
    rs[r, _RVER] += 1
    first = _route_to(r, target, route, rs, bfs)
    rs[r, _ACTIVE] = 0
    flag[r] = True
    return first


@njit(cache=True)
def _route_to(r, target, route, rs, bfs):
    """Store robot ``r``'s route to ``target`` (the father chain of its search, reversed,
    without the origin) and return its first step."""
    father = bfs[r + rs[r, _SLOT], _FATHER]
    n = 0
    v = target
    while father[v] >= 0:
        n += 1
        v = father[v]
    v = target
    for q in range(n - 1, -1, -1):
        route[r, q] = v
        v = father[v]
    rs[r, _RHEAD] = 1
    rs[r, _RLEN] = n
    return route[r, 0]


@njit(cache=True)
def _search_on(m, extra, incomplete, count_first, ties_first, visited, indptr, indices, rs,
               bfs):
    """loop.Engine._search_on: the robots whose search ran over the choose phase go on
    checking during the movement phase (§3.2); a search that finds nothing is dropped."""
    for i in range(m):
        if not incomplete[i] or rs[i, _ACTIVE] != 1:
            continue
        status, _u = _bfs_run(i, extra, count_first, ties_first, visited, indptr, indices, rs,
                              bfs)
        if status == 0:
            rs[i, _ACTIVE] = 0
