"""The choose phase of the compiled loop (kernel/_search.py): choose.choose (steps 4-6).

:func:`_choose_options` is the common path of eq. (1) / Figure 4, shared by ``run_search``
(which draws with ``nb_draw_index``) and kernel/_chain_loop._loop (which enumerates the
options); it is inlined into both (no call, no refcounts, on the common path).  :func:`_plan`
is the BFS branch (follow, resume or generate the BFS route), in the BFS row lent to the robot
(``rs[r, _SLOT]``, kernel/_bfs.py).  (numba caches a function with the callees it was compiled
with: a change to a callee in another file needs a change in the caller's file too, or its
cache is stale; delete the ``*.nbi``/``*.nbc`` files.)
"""

from __future__ import annotations

import numpy as np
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

# the kind of choice _choose_options finds (the branches of algorithm/choose.py's table)
_STAY = 0  # |N_s| = 0: stay, keep flag, route and search
_PLAN = 1  # |V_u| = 0 with BFS (S3): follow or plan a route (_plan)
_U = 2  # V_u: the unvisited free neighbours, no repulsion
_UMAX = 3  # V_umax (Def. 2.3): the unvisited free neighbours farthest from p_i,ave(k)
_V = 4  # V_v: the visited free neighbours, no BFS (S1, S2)


@njit(cache=True, inline="always")
def _choose_options(i, free, nfree, visited, lattice, points_i, points_j, npts, repulsion,
                    use_bfs, flag, rs, cand, vv):
    """eq. (1)'s support for robot i: (kind, n) with the options in ``cand[:n]`` for kinds
    _U, _UMAX, _V; for _PLAN, n = |V_v| with V_v in ``vv``.  Branches u, umax and v drop the
    flag, the route and the search (choose.choose)."""
    if nfree == 0:
        return _STAY, np.int64(1)
    nvu = np.int64(0)
    nvv = np.int64(0)
    for a in range(nfree):  # choose.split_neighbours: V_u and V_v in N_s order
        w = free[a]
        if visited[i, w]:
            vv[nvv] = w
            nvv += 1
        else:
            cand[nvu] = w
            nvu += 1
    if nvu > 0 or not use_bfs:
        flag[i] = False
        rs[i, _RLEN] = 0
        rs[i, _RHEAD] = 0
        rs[i, _ACTIVE] = 0
    if nvu > 0 and repulsion and npts > 0:
        return _UMAX, _repulsion_maximisers(cand, nvu, lattice, points_i, points_j, npts)
    if nvu > 0:
        return _U, nvu
    if not use_bfs:
        for a in range(nvv):
            cand[a] = vv[a]
        return _V, nvv
    return _PLAN, nvv


@njit(cache=True, inline="always")
def _repulsion_maximisers(cand, nvu, lattice, points_i, points_j, npts):
    """V_umax,i(k) (Def. 2.3, repulsion.repulsion_maximisers) in exact lattice integers: the
    maximisers move to the front of ``cand[:nvu]``, in order; returns how many."""
    si = 0
    sj = 0
    for b in range(npts):
        si += points_i[b]
        sj += points_j[b]
    best = -1
    nbest = np.int64(0)
    for a in range(nvu):  # nbest <= a: cand[a] is read before any write over it
        w = cand[a]
        di = npts * lattice[w, 0] - si
        dj = npts * lattice[w, 1] - sj
        d = di * di + di * dj + dj * dj
        if d > best:
            best = d
            nbest = np.int64(0)
        if d == best:
            cand[nbest] = w
            nbest += 1
    return nbest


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
    return vv[nb_draw_index(seed, k, r, nvv, np.int64(0))]  # "v_no_route" (s3-replan)
