"""The choose phase of the compiled loop (kernel/_search.py): choose._plan (steps 4-6).

The common path of eq. (1) / Figure 4 is written out in ``run_search``; this is the BFS
branch (follow, resume or generate the BFS route), in the BFS row lent to the robot
(``rs[r, _SLOT]``, kernel/_bfs.py).  (numba caches a function with the callees it was compiled
with: a change to a callee in kernel/_bfs.py needs a change here too, or the cache is stale.)
"""

from __future__ import annotations

from numba import njit

from trisearch.kernel._bfs import (
    _ACTIVE,
    _FIRST,
    _NFIRST,
    _ORIGIN,
    _RHEAD,
    _RLEN,
    _SUPP,
    _WAIT,
    _bfs_run,
    _bfs_start,
    _take_route,
)
from trisearch.kernel._draws import nb_draw_index

__all__: list[str] = []


@njit(cache=True)
def _plan(r, p, free, nfree, nvv, budget, head_wait, ties_first, count_first, seed, k,
          visited, indptr, indices, flag, route, rs, bfs, found_buf, vv, incomplete,
          silent_loops, waited, blog, blen):
    """choose._plan with bfs.start_bfs / bfs.bfs_route written out: follow, resume or
    generate the BFS route; returns p_i(k+1) and sets flag, route and the search state
    (``incomplete[r]``: the search ran over the choose phase's budget).  s3-robust
    (``silent_loops`` L > 0): a robot that has ``waited`` L loops replans instead of waiting
    (``rs[r, _WAIT]`` counts the waits, reset by the caller)."""
    rlen = rs[r, _RLEN]
    rhead = rs[r, _RHEAD]
    # follow the route while its end is unvisited (branch "route")
    if flag[r] and rhead < rlen and not visited[r, route[r, rlen - 1]]:
        nxt = route[r, rhead]
        for a in range(nfree):
            if free[a] == nxt:
                rs[r, _RHEAD] = rhead + 1
                rs[r, _ACTIVE] = 0
                return nxt
        if head_wait and not (silent_loops > 0 and waited >= silent_loops):
            rs[r, _ACTIVE] = 0  # "route_blocked": wait, keep route and flag; drop the search
            rs[r, _WAIT] = waited + 1
            return p
    # choose._resumable: same origin, flag up, the same free first steps in the same order
    resume = rs[r, _ACTIVE] == 1 and rs[r, _ORIGIN] == p and flag[r] and rs[r, _NFIRST] == nfree
    if resume:
        for a in range(nfree):
            if rs[r, _FIRST + a] != free[a]:
                resume = False
                break
    used = 0
    for _attempt in range(2):
        left = -1 if budget < 0 else budget - used
        if budget >= 0 and left <= 0:  # "route_incomplete": the search goes on in the move
            if not resume:
                _bfs_start(r, p, free, nfree, rs, bfs, blog, blen)
            flag[r] = True
            rs[r, _RLEN] = 0
            rs[r, _RHEAD] = 0
            incomplete[r] = True
            return p
        if not resume:
            _bfs_start(r, p, free, nfree, rs, bfs, blog, blen)
        status, u = _bfs_run(r, left, count_first, ties_first, visited, indptr, indices, rs,
                             bfs)
        used += u
        if status == 2:  # incomplete (Def. 2.4): stay, f = 1, keep the search
            rs[r, _ACTIVE] = 1
            flag[r] = True
            rs[r, _RLEN] = 0
            rs[r, _RHEAD] = 0
            incomplete[r] = True
            return p
        if status == 1:  # found: draw one of the nearest unvisited vertices
            return _take_route(r, seed, k, flag, route, rs, bfs, found_buf)
        if resume:  # a resumed search found nothing: restart once, afresh
            resume = False
            continue
        break
    rs[r, _ACTIVE] = 0
    rs[r, _RLEN] = 0
    rs[r, _RHEAD] = 0
    flag[r] = False
    if head_wait or nvv == 0:
        return p  # "no_route"
    rs[r, _SUPP] = nvv
    return vv[nb_draw_index(seed, k, r, nvv, 0)]  # "v_no_route" (s3-replan)
