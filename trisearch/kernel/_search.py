"""The compiled loop of S1, S2, S3 and its variants: §3.1 steps 1-7 over arrays (numba).

This is a second *form* of :mod:`trisearch.algorithm.loop` / ``choose`` / ``bfs`` /
``knowledge``, not a second opinion: every step below names the reference function it mirrors,
and ``properties/test_differential.py`` demands the same run loop by loop.

Data layout (m robots, n = |V_a| vertex ids, see kernel/world.py):

* explored maps: ``visited[r, v]`` (uint8), the same as a bitset ``bits[r]``, and an
  append-only log ``log[r, :loglen[r]]`` of the vertices in the order robot r learnt them; the
  map exchange of step 3 (``_share``) takes from a neighbour the part of its log not merged
  before (``cursor[i, j]``) up to its length at the exchange's start (the synchronous
  snapshot of ``share_maps``), or the bitset difference when that part is longer than the
  bitset: a merge costs what is new, or n/64 words, never n.
* frontier: eq. (3) is ``fcount[r] == 0``; ``fcount[r]`` counts the components of the
  accessible graph robot r has touched but not fully visited (``ccount``, ``comp``: O(1) per
  learnt vertex, kernel/_knowledge.py).  Knowledge calls are batched (one per loop and
  robot, not one per vertex): a numba call passing arrays costs a refcount pair per array.
* BFS (bfs.py): a row ``bfs[b]`` holds ``father``, ``depth``, ``mark`` (search id: a
  vertex is discovered in the current search iff ``mark == sid``) and the FIFO ``queue``; found
  nearest unvisited vertices are flagged by ``_FOUND`` in ``depth``.  A search can stay open
  across loops (Def. 2.4 budget).  Rows are lent: a robot takes one (``_lend``) before _plan
  and gives it back at the end of the loop when no search of it is open, last returned first
  lent, so that only as many rows as searches were ever open at once are written (the caller
  makes ``bfs`` with untouched pages; each row keeps its own search ids, ``row_sid``).
  Scalar per-robot state (route length and head, open search, its first steps, queue
  head/tail, BFS row) is one row ``rs[r]``: calls with few arrays are cheap.
* routes: ``route[r, rs[r, _RHEAD]:rs[r, _RLEN]]``.
* faults (algorithm/faults.py): ``mode[r]`` 0 working, 1 failed and staying (a static obstacle
  that working robots sense), 2 vanished; ``failed_at[r]`` the loop of the failure.  Failures
  and lost messages take the reference's draws (FAIL_STREAM, LOSS_STREAM + receiver).  With
  explicit failures only, the fixed-point stop (loop.Engine._check_fixed_point) compares each
  loop's state signature (``_signature``) with the one before.
* s3-robust (algorithm/robust.py): blocked vertices, their log and the silence counts, in
  kernel/_robust.py; ``rs[r, _WAIT]`` the waits in a row.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from trisearch.kernel._bfs import (
    _ACTIVE,
    _RHEAD,
    _RLEN,
    _RS,
    _SID,
    _SLOT,
    _SUPP,
    _WAIT,
    _is_free,
    _search_on,
)
from trisearch.kernel._choose import _PLAN, _STAY, _choose_options, _plan
from trisearch.kernel._draws import nb_draw_index
from trisearch.kernel._knowledge import _learn_positions, _share, _visit
from trisearch.kernel._phases import (
    _LOSS_CHOICE,
    _LOSS_MAP,
    _LOSS_POSITION,
    _choosing_order,
    _detect,
    _fail_start,
    _move_phase,
    _receive,
    _signature,
    _within,
)
from trisearch.kernel._robust import _drop, _share_blocked, _silence

__all__ = ["FAIL_CODES", "STOP_CODES", "run_search"]

#: stop codes of the kernel -> keys of trisearch.algorithm.loop.STOP_REASONS
STOP_CODES = {0: None, 1: "targets", 2: "explored", 3: "undetectable", 4: "max_loops",
              5: "failed", 6: "deadlock"}
#: failure modes of the kernel (``mode[r]``) -> algorithm.faults.FAIL_MODES
FAIL_CODES = {1: "stay", 2: "vanish"}


@njit(cache=True)
def _lend(i, b, row_of, row_sid, rs):
    """Lend BFS row b to robot i: its searches go on from the row's last search id."""
    row_of[i] = b
    rs[i, _SLOT] = b - i
    rs[i, _SID] = row_sid[b]


@njit(cache=True)
def run_search(xs, ys, lattice, indptr, indices, key_x, key_y, det_ptr, det_idx, n_targets,
               starts, situation, variant, budget, r_c, r_so, seed, max_loops, table, trans,
               move_rate, faults, t_c, silent_loops, visited, bits, log, bfs, route, ccount, comp):
    """loop.Engine.run: run one search; returns (positions per loop [loops+1, m], stop code,
    found_loop, found_robot, found_vertex, mode, failed_at, messages lost, search time,
    distance per robot, vertices stood on).  The search time is loop.Engine's ``time``: t_c
    + the slowest move, added in loop order; the distances RunResult.distances, added in loop
    order as kernel/_motion.nb_move_lengths does.  ``variant`` =
    (repulsion, bfs, ordered, head_wait, ties_first, breadth_one_checks) as uint8; ``budget``
    < 0 = unbounded; ``move_rate``: checks per second in the movement phase (0: none;
    Params.move_checks), whose length comes from the rotation ``table`` and the edge times
    ``trans`` (kernel/_motion.py).  ``faults`` (algorithm/faults.py): None, or
    (fail_loop, fail_mode, fail_rate, rate_mode, loss, fixed_from): robot r fails at the start
    of loop ``fail_loop[r]`` (-1: never) in mode ``fail_mode[r]`` (FAIL_CODES), every working
    robot with probability ``fail_rate`` per loop in mode ``rate_mode``, every ad-hoc message
    is lost with probability ``loss``; from loop ``fixed_from`` on (-1: never) a fixed point
    of the loop stops the search as ``deadlock``.  ``silent_loops``: None, or L of s3-robust
    (Variant.silent_loops, kernel/_robust.py).  Every branch of these features tests the
    argument itself (``faults is not None``): numba's dead-branch pruning drops such a branch
    when the argument is None, so a run without them never types or compiles their code
    (_fail_start, _receive, _signature, _silence, _share_blocked, _drop; a derived flag
    would not be pruned) and a run with them compiles its own specialisation.  ``visited``,
    ``bits`` (zeros), ``log``, ``bfs`` (its marks zero) and ``route``: the per-robot arrays
    of the module docstring, made by the caller (engine.workspace: numpy's zeros leave
    untouched pages unallocated, numba's fill them, so at 10^6 vertices only the pages a
    robot's searches reach count); ``ccount`` (every component untouched) and ``comp``: the
    frontier count (kernel/_knowledge.py)."""
    n = xs.shape[0]
    m = starts.shape[0]
    pmark = np.empty(n, np.int64)
    cmark = np.empty(n, np.int64)  # a vertex chosen by a neighbour of robot i: k * m + i + 1
    loglen = np.empty(m, np.int64)
    fcount = np.empty(m, np.int64)
    cursor = np.empty((m, m), np.int64)
    snap = np.empty(m, np.int64)
    rs = np.empty((m, _RS), np.int64)
    flag = np.empty(m, np.bool_)
    pos = np.empty(m, np.int64)
    comm = np.empty((m, m), np.int64)
    ccnt = np.empty(m, np.int64)
    sens = np.empty((m, m), np.int64)
    scnt = np.empty(m, np.int64)
    order = np.empty(m, np.int64)
    chosen = np.empty(m, np.int64)
    free = np.empty(6, np.int64)
    cand = np.empty(6, np.int64)
    vv = np.empty(6, np.int64)
    found_buf = np.empty(n, np.int64)
    points_i = np.empty(m, np.int64)
    points_j = np.empty(m, np.int64)
    found_loop = np.empty(n_targets, np.int64)
    found_robot = np.empty(n_targets, np.int64)
    found_vertex = np.empty(n_targets, np.int64)
    for t in range(n_targets):
        found_loop[t] = found_robot[t] = found_vertex[t] = -1
    # faults: failure state, the messages that arrived (only with loss), the fixed point
    mode = np.empty(m, np.int64)
    failed_at = np.empty(m, np.int64)
    lossy = False
    lost = 0
    fixed = False
    if faults is not None:  # pruned without faults, as every ``faults is not None`` below
        fail_loop, fail_mode, fail_rate, rate_mode, loss, fixed_from = faults
        failing = fail_rate > 0
        for r in range(m):
            if fail_loop[r] >= 0:
                failing = True
        lossy = loss > 0
        mm = m if lossy else 0
        h_ok = np.zeros((mm, mm), np.uint8)
        heard = np.empty((mm, mm), np.int64)
        hcnt = np.zeros(mm, np.int64)
        m_ok = np.zeros((mm, mm), np.uint8)
        mapped = np.empty((mm, mm), np.int64)
        mcnt = np.zeros(mm, np.int64)
        t_ok = np.zeros((mm, mm), np.uint8)
        told = np.empty((mm, mm), np.int64)
        tcnt = np.zeros(mm, np.int64)
        ms = m if fixed_from >= 0 else 0
        sig = np.zeros((ms, 11), np.int64)
        sfound = np.empty((ms, n if ms > 0 else 0), np.int64)
        have_sig = np.bool_(False)  # not False: a Literal[bool] compiles _signature twice
    forced = True
    cap = 1024
    hist = np.empty((cap, m), np.int64)
    # the summary's sums, kept as the run goes (RunResult.search_time, distances, visited)
    search_time = 0.0
    dist = np.empty(m)
    stood = np.empty(n, np.uint8)
    for v in range(n):
        stood[v] = 0
        pmark[v] = 0
        cmark[v] = 0
    nstood = 0
    heading = np.empty(m, np.int64)  # 0: the initial heading; 1 + d: lattice direction d
    incomplete = np.empty(m, np.bool_)
    row_of = np.empty(m, np.int64)  # the BFS row lent to each robot (-1: none)
    row_sid = np.empty(m, np.int64)  # the last search id of each row
    rows_free = np.empty(m, np.int64)  # a stack of the rows not lent
    nfree_rows = m
    # element loops, not np.zeros, full, arange or copy: each is one more numba
    # implementation to compile (cold start)
    for r in range(m):
        pos[r] = starts[r]
        flag[r] = incomplete[r] = False
        dist[r] = 0.0
        chosen[r] = failed_at[r] = row_of[r] = -1
        rows_free[r] = m - 1 - r
        loglen[r] = fcount[r] = snap[r] = ccnt[r] = scnt[r] = mode[r] = heading[r] = 0
        row_sid[r] = 0
        for c in range(m):
            cursor[r, c] = 0
        for c in range(_RS):
            rs[r, c] = 0
    for r in range(m):
        _visit(r, pos[r], visited, bits, log, loglen, fcount, comp, ccount)
        if not stood[pos[r]]:
            stood[pos[r]] = 1
            nstood += 1
    repulsion, use_bfs, ordered = variant[0], variant[1], variant[2]
    head_wait, ties_first, count_first = variant[3], variant[4], variant[5]
    # s3-robust (kernel/_robust.py): blocked vertices, silence counts; sized 0 when off, its
    # branches pruned (``silent_loops is not None``)
    mr = m if silent_loops is not None else 0
    nr = n if silent_loops is not None else 0
    silent = np.int64(0) if silent_loops is None else silent_loops  # _plan's L (0: off)
    blog = np.empty((mr, nr), np.int32)
    blen = np.empty(m, np.int64)
    for r in range(m):
        blen[r] = 0
    if silent_loops is not None:
        blocked = np.zeros((mr, nr), np.uint8)
        bsnap = np.zeros(m, np.int64)
        scount = np.zeros((mr, nr), np.int64)
        slast = np.full((mr, nr), -2, np.int64)
        grew = np.zeros(m, np.bool_)
    pending = False
    # counters passed to calls start as np.int64: a plain 0 is typed Literal[int](0) in
    # numba's first inference pass and compiles every callee a second time (cold start)
    k = np.int64(0)
    stop = 0
    known = np.int64(0)
    while True:
        if k >= cap:  # element loops: a slice assignment compiles numba's broadcasting
            bigger = np.empty((cap * 2, m), np.int64)
            for q in range(cap):
                for r in range(m):
                    bigger[q, r] = hist[q, r]
            hist = bigger
            cap *= 2
        for r in range(m):
            hist[k, r] = pos[r]
        if faults is not None and failing:
            _fail_start(k, m, seed, fail_loop, fail_mode, fail_rate, rate_mode, mode,
                        failed_at)
        # step 1: positions to communication neighbours; robots sensed; choosing order
        _within(xs, ys, pos, m, r_c, r_so, mode, comm, ccnt, sens, scnt)
        if faults is not None and lossy:
            lost += _receive(k, seed, _LOSS_POSITION, loss, m, comm, ccnt, h_ok, heard, hcnt)
            _learn_positions(m, pos, heard, hcnt, visited, bits, log, loglen, fcount, comp,
                             ccount)
        elif m > 1:
            _learn_positions(m, pos, comm, ccnt, visited, bits, log, loglen, fcount, comp,
                             ccount)
        if silent_loops is not None:  # s3-robust rule 1: silent obstacles (Engine._silence)
            if faults is not None and lossy:
                pending = _silence(k, m, silent_loops, pos, mode, sens, scnt, heard, hcnt,
                                   scount, slast, blocked, blog, blen, grew, visited, bits,
                                   log, loglen, fcount, comp, ccount)
            else:
                pending = _silence(k, m, silent_loops, pos, mode, sens, scnt, comm, ccnt,
                                   scount, slast, blocked, blog, blen, grew, visited, bits,
                                   log, loglen, fcount, comp, ccount)
        nw = _choosing_order(flag, pos, key_x, key_y, m, mode, order)
        # step 2: detection, broadcast; eq. (2)
        known = _detect(pos, m, k, mode, det_ptr, det_idx, found_loop, found_robot,
                        found_vertex)
        if nw == 0:
            stop = 5
        elif situation == 1 and known >= n_targets:
            stop = 1
        # step 3: explored maps; eq. (3)
        if stop == 0:
            if faults is not None and lossy:
                lost += _receive(k, seed, _LOSS_MAP, loss, m, comm, ccnt, m_ok, mapped, mcnt)
                _share(m, mapped, mcnt, visited, bits, log, loglen, cursor, snap, fcount,
                       comp, ccount, pmark, k * m)
                if silent_loops is not None:
                    _share_blocked(m, mapped, mcnt, blocked, blog, blen, bsnap, grew, visited,
                                   bits, log, loglen, fcount, comp, ccount)
            else:
                if m > 1:  # one robot: nothing to exchange, and a call costs refcounts
                    _share(m, comm, ccnt, visited, bits, log, loglen, cursor, snap, fcount,
                           comp, ccount, pmark, k * m)
                if silent_loops is not None:
                    _share_blocked(m, comm, ccnt, blocked, blog, blen, bsnap, grew, visited,
                                   bits, log, loglen, fcount, comp, ccount)
            if silent_loops is not None:
                _drop(m, grew, rs)
            complete = False
            for i in range(m):
                if fcount[i] == 0 and mode[i] == 0:
                    complete = True
            if complete:
                stop = 2 if situation == 2 else 3
        if stop == 0 and fixed:
            stop = 6
        if stop == 0 and k >= max_loops:
            stop = 4
        if stop != 0:
            break
        # steps 4-6: choose in priority order
        if faults is not None and lossy:
            lost += _receive(k, seed, _LOSS_CHOICE, loss, m, comm, ccnt, t_ok, told, tcnt)
        for i in range(m):
            chosen[i] = -1
            incomplete[i] = False
        forced = True
        for a in range(nw):
            i = order[a]
            p = pos[i]
            stamp = k * m + i + 1
            if ordered:  # the choices of i's neighbours that i has heard, marked
                for b in range(ccnt[i]):
                    if chosen[comm[i, b]] >= 0 and (faults is None or not lossy
                                                    or t_ok[i, b]):
                        cmark[chosen[comm[i, b]]] = stamp
            nfree = np.int64(0)
            for e in range(indptr[p], indptr[p + 1]):
                w = indices[e]
                ok = True
                for b in range(scnt[i]):
                    if pos[sens[i, b]] == w:
                        ok = False
                        break
                if ok and silent_loops is not None and blocked[i, w]:  # s3-robust: blocked
                    ok = False
                if ok and ordered and cmark[w] == stamp:
                    ok = False
                if ok:
                    free[nfree] = w
                    nfree += 1
            npts = 0
            if faults is None or not lossy:
                npts = ccnt[i]
                for b in range(npts):
                    j = comm[i, b]
                    q = chosen[j] if (ordered and chosen[j] >= 0) else pos[j]
                    points_i[b] = lattice[q, 0]
                    points_j[b] = lattice[q, 1]
            else:  # loop.Engine._repulsion_points: the choice sent, else the position heard
                for b in range(ccnt[i]):
                    j = comm[i, b]
                    if ordered and chosen[j] >= 0 and t_ok[i, b]:
                        q = chosen[j]
                    elif h_ok[i, b]:
                        q = pos[j]
                    else:
                        continue
                    points_i[npts] = lattice[q, 0]
                    points_j[npts] = lattice[q, 1]
                    npts += 1
            # eq. (1) / Figure 4 (choose.choose): _choose_options is inlined, no call
            waited = rs[i, _WAIT]
            rs[i, _WAIT] = 0  # s3-robust: the waits in a row end unless _plan waits again
            kind, nopt = _choose_options(i, free, nfree, visited, lattice, points_i, points_j,
                                         npts, repulsion, use_bfs, flag, rs, cand, vv)
            c = p  # kind _STAY: |N_s| = 0, stay, keep flag, route and search
            if kind != _STAY:
                if kind != _PLAN:  # branches u, umax, v: one of cand[:nopt], uniformly
                    c = cand[nb_draw_index(seed, k, i, nopt, np.int64(0))]
                    forced = forced and nopt <= 1
                elif (flag[i] and rs[i, _RHEAD] < rs[i, _RLEN]
                      and not visited[i, route[i, rs[i, _RLEN] - 1]]
                      and _is_free(route[i, rs[i, _RHEAD]], free, nfree)):
                    # the common route step of _plan, without the call
                    c = route[i, rs[i, _RHEAD]]
                    rs[i, _RHEAD] += 1
                    rs[i, _ACTIVE] = 0
                else:
                    if row_of[i] < 0:  # lend a BFS row (module docstring)
                        nfree_rows -= 1
                        _lend(i, rows_free[nfree_rows], row_of, row_sid, rs)
                    rs[i, _SUPP] = 1
                    c = _plan(i, p, free, nfree, nopt, budget, head_wait, ties_first,
                              count_first, seed, k, visited, indptr, indices, flag, route, rs,
                              bfs, found_buf, vv, incomplete, silent, waited, blog,
                              blen)
                    forced = forced and rs[i, _SUPP] <= 1
                    if silent_loops is not None and rs[i, _WAIT] > 0:  # a wait counted
                        pending = True
            chosen[i] = c
        if nw < m:  # failed robots stand still (loop.Engine._choose)
            for i in range(m):
                if mode[i] != 0:
                    chosen[i] = pos[i]
        # step 7: move, all at once; unfinished searches go on meanwhile (§3.2)
        longest = _move_phase(pos, chosen, lattice, heading, table, trans, m)
        search_time += t_c + longest
        if move_rate > 0 and longest > 0:
            extra = np.int64(np.floor(longest * move_rate + 1e-9))
            if extra > 0:
                _search_on(m, extra, incomplete, count_first, ties_first, visited, indptr,
                           indices, rs, bfs)
        for i in range(m):
            u = pos[i]
            v = chosen[i]
            if u != v:
                dist[i] += np.hypot(xs[v] - xs[u], ys[v] - ys[u])
                if not stood[v]:
                    stood[v] = 1
                    nstood += 1
            pos[i] = v
            if not visited[i, v]:  # a call only for what is new (a call costs refcounts)
                _visit(i, v, visited, bits, log, loglen, fcount, comp, ccount)
            if row_of[i] >= 0 and rs[i, _ACTIVE] != 1:  # no open search: give the row back
                rows_free[nfree_rows] = row_of[i]
                nfree_rows += 1
                row_sid[row_of[i]] = rs[i, _SID]
                row_of[i] = -1
        if faults is not None and fixed_from >= 0 and k >= fixed_from:  # _check_fixed_point
            same = _signature(m, pos, flag, loglen, known, rs, bfs, sig, sfound, have_sig)
            have_sig = True
            fixed = forced and same and not pending
        k += 1
    return (hist[:k + 1], stop, found_loop, found_robot, found_vertex, mode, failed_at,
            lost, search_time, dist, nstood)
