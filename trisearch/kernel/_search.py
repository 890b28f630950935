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
* frontier: ``fcount[r]`` = |known unvisited accessible vertices|, kept incrementally
  (Knowledge.visit); eq. (3) is ``fcount[r] == 0``.
* BFS (bfs.py): per robot ``bfs[r]`` holds ``father``, ``depth``, ``mark`` (search id: a
  vertex is discovered in the current search iff ``mark == sid``) and the FIFO ``queue``; found
  nearest unvisited vertices are flagged by ``_FOUND`` in ``depth``.  A search can stay open
  across loops (Def. 2.4 budget).  Scalar per-robot state (route length and head, open search,
  its first steps, queue head/tail) is one row ``rs[r]``: calls with few arrays are cheap.
* routes: ``route[r, rs[r, _RHEAD]:rs[r, _RLEN]]``.
* faults (algorithm/faults.py): ``mode[r]`` 0 working, 1 failed and staying (a static obstacle
  that working robots sense), 2 vanished; ``failed_at[r]`` the loop of the failure.  Failures
  and lost messages take the reference's draws (FAIL_STREAM, LOSS_STREAM + receiver).  With
  explicit failures only, the fixed-point stop (loop.Engine._check_fixed_point) compares each
  loop's state signature (``_signature``) with the one before.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from trisearch.kernel._draws import nb_draw_index, nb_draw_uniform
from trisearch.kernel._motion import nb_move_step

__all__ = ["FAIL_CODES", "STOP_CODES", "run_search"]

#: stop codes of the kernel -> keys of trisearch.algorithm.loop.STOP_REASONS
STOP_CODES = {0: None, 1: "targets", 2: "explored", 3: "undetectable", 4: "max_loops",
              5: "failed", 6: "deadlock"}
#: failure modes of the kernel (``mode[r]``) -> algorithm.faults.FAIL_MODES
FAIL_CODES = {1: "stay", 2: "vanish"}
# the draw streams of algorithm/faults.py (FAIL_STREAM, LOSS_STREAM), tested equal
_FAIL_STREAM = 1 << 32
_LOSS_POSITION = 2 << 32
_LOSS_MAP = 3 << 32
_LOSS_CHOICE = 4 << 32

_FOUND = 1 << 30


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
def _within(xs, ys, pos, m, r_c, r_so, mode, comm, ccnt, sens, scnt):
    """communication.within for r_c and r_so at once: for every robot the others at distance
    <= radius + 1e-9, in increasing robot index (row i gets j < i before j > i, in order).
    With failed robots, loop.Engine._links: N_c among working robots (``mode`` 0), robots
    sensed among present ones (not vanished, ``mode`` != 2; only working robots' rows are
    read)."""
    lc = r_c + 1e-9
    ls = r_so + 1e-9
    lc2 = lc * lc
    ls2 = ls * ls
    for i in range(m):
        ccnt[i] = 0
        scnt[i] = 0
    lc_lo, lc_hi = lc2 * (1.0 - 1e-12), lc2 * (1.0 + 1e-12)
    ls_lo, ls_hi = ls2 * (1.0 - 1e-12), ls2 * (1.0 + 1e-12)
    for i in range(m):
        xi = xs[pos[i]]
        yi = ys[pos[i]]
        if mode[i] == 2:
            continue
        for j in range(i + 1, m):
            if mode[j] == 2:
                continue
            dx = xs[pos[j]] - xi
            dy = ys[pos[j]] - yi
            d2 = dx * dx + dy * dy
            if d2 > lc_hi and d2 > ls_hi:
                continue  # the common case with many robots: far apart
            # math.hypot(dx, dy) <= radius + 1e-9, decided by d2 outside a 1e-12 sliver
            if mode[i] == 0 and mode[j] == 0 and (
                    d2 < lc_lo or (d2 <= lc_hi and np.hypot(dx, dy) <= lc)):
                comm[i, ccnt[i]] = j
                ccnt[i] += 1
                comm[j, ccnt[j]] = i
                ccnt[j] += 1
            if d2 < ls_lo or (d2 <= ls_hi and np.hypot(dx, dy) <= ls):
                sens[i, scnt[i]] = j
                scnt[i] += 1
                sens[j, scnt[j]] = i
                scnt[j] += 1


@njit(cache=True)
def _choosing_order(flag, pos, key_x, key_y, m, mode, order):
    """priority.choosing_order over the working robots (``mode`` 0, as loop.Engine.step):
    flag first, then larger x, then larger y, then index; returns how many work."""
    nw = 0
    for i in range(m):
        if mode[i] == 0:
            order[nw] = i
            nw += 1
    for a in range(1, nw):
        i = order[a]
        ki0 = 0 if flag[i] else 1
        b = a - 1
        while b >= 0:
            j = order[b]
            kj0 = 0 if flag[j] else 1
            if kj0 < ki0:
                break
            if kj0 == ki0:
                if key_x[pos[j]] < key_x[pos[i]]:
                    break
                if key_x[pos[j]] == key_x[pos[i]]:
                    if key_y[pos[j]] < key_y[pos[i]]:
                        break
                    if key_y[pos[j]] == key_y[pos[i]] and j < i:
                        break
            order[b + 1] = j
            b -= 1
        order[b + 1] = i
    return nw


# per-robot scalar state rs[r, :] (one array, so that calls stay cheap)
_RLEN, _RHEAD, _ACTIVE, _NFIRST, _SID, _QHEAD, _QTAIL, _QFOUND, _DFOUND = range(9)
_FIRST = 9  # rs[r, 9:15] the free first steps of the open search, rs[r, 15] its origin
_ORIGIN = 15
_CHECKS = 16  # checks of the open search over all loops (BfsProgress.checks)
_RVER = 17  # how many routes robot r has taken (a route's identity, for _signature)
_SUPP = 18  # |support| of the choice _plan made (Choice.support; forced when <= 1)
_RS = 19
# per-robot BFS arrays bfs[r, :, v]
_FATHER, _DEPTH, _MARK, _QUEUE = range(4)


@njit(cache=True, inline="always")
def _is_free(v, free, nfree):
    for a in range(nfree):
        if free[a] == v:
            return True
    return False


@njit(cache=True)
def _bfs_start(r, p, free, nfree, rs, bfs):
    """bfs.start_bfs: a fresh search from p whose breadth 1 is the free sensing neighbours."""
    father = bfs[r, _FATHER]
    depth = bfs[r, _DEPTH]
    mark = bfs[r, _MARK]
    queue = bfs[r, _QUEUE]
    rs[r, _SID] += 1
    sid = rs[r, _SID]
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
    """bfs._expand: discover w's accessible neighbours; returns the new queue tail."""
    dw = depth[w] & (_FOUND - 1)
    for e in range(indptr[w], indptr[w + 1]):
        x = indices[e]
        if mark[x] != sid:
            mark[x] = sid
            father[x] = w
            depth[x] = dw + 1
            queue[tail] = x
            tail += 1
    return tail


@njit(cache=True)
def _bfs_run(r, left, count_first, ties_first, visited, indptr, indices, rs, bfs):
    """bfs.bfs_route on the open search of robot r, at most ``left`` checks (< 0: no limit):
    re-check the found vertices (bfs._recheck), then check FIFO until the nearest breadth is
    complete.  Returns (status, checks): status 0 none, 1 found, 2 incomplete."""
    father = bfs[r, _FATHER]
    depth = bfs[r, _DEPTH]
    mark = bfs[r, _MARK]
    queue = bfs[r, _QUEUE]
    sid = rs[r, _SID]
    head = rs[r, _QHEAD]
    tail = rs[r, _QTAIL]
    qfound = rs[r, _QFOUND]
    dfound = rs[r, _DFOUND]
    if qfound >= 0:  # a resumed search drops found vertices that became visited
        first = -1
        for q in range(qfound, head):
            w = queue[q]
            if depth[w] & _FOUND:
                if visited[r, w]:
                    depth[w] &= _FOUND - 1
                    tail = _expand(w, sid, father, depth, mark, queue, tail, indptr, indices)
                elif first < 0:
                    first = q
        qfound = first
        dfound = -1 if first < 0 else depth[queue[first]] & (_FOUND - 1)
    status = 0
    u = 0
    while head < tail:
        w = queue[head]
        dw = depth[w] & (_FOUND - 1)
        if qfound >= 0 and (ties_first or dw > dfound):
            break
        free_check = dw == 0 or (dw == 1 and not count_first)
        if not free_check and left >= 0 and u >= left:
            status = 2
            break
        head += 1
        if not free_check:
            u += 1
        if free_check or visited[r, w]:
            tail = _expand(w, sid, father, depth, mark, queue, tail, indptr, indices)
            continue
        depth[w] |= _FOUND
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
    father = bfs[r, _FATHER]
    depth = bfs[r, _DEPTH]
    queue = bfs[r, _QUEUE]
    c = 0
    for q in range(rs[r, _QFOUND], rs[r, _QHEAD]):
        w = queue[q]
        if depth[w] & _FOUND:
            found_buf[c] = w
            c += 1
    target = found_buf[nb_draw_index(seed, k, r, c, 0)]
    rs[r, _SUPP] = c
    rs[r, _RVER] += 1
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
    rs[r, _ACTIVE] = 0
    flag[r] = True
    return route[r, 0]


@njit(cache=True)
def _plan(r, p, free, nfree, nvv, budget, head_wait, ties_first, count_first, seed, k,
          visited, indptr, indices, flag, route, rs, bfs, found_buf, vv, incomplete):
    """choose._plan with bfs.start_bfs / bfs.bfs_route written out: follow, resume or
    generate the BFS route; returns p_i(k+1) and sets flag, route and the search state
    (``incomplete[r]``: the search ran over the choose phase's budget)."""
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
        if head_wait:  # "route_blocked": wait, keep route and flag; the search is dropped
            rs[r, _ACTIVE] = 0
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
                _bfs_start(r, p, free, nfree, rs, bfs)
            flag[r] = True
            rs[r, _RLEN] = 0
            rs[r, _RHEAD] = 0
            incomplete[r] = True
            return p
        if not resume:
            _bfs_start(r, p, free, nfree, rs, bfs)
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


@njit(cache=True)
def _move_phase(pos, chosen, lattice, heading, table, trans, m):
    """§3.3, each move by kernel/_motion.nb_move_step: the movement phase of the loop (the
    slowest robot's rotation + translation); updates the robots' headings."""
    longest = 0.0
    for i in range(m):
        u = pos[i]
        v = chosen[i]
        if u == v:
            continue
        t_rot, t_trans, heading[i] = nb_move_step(u, v, heading[i], lattice, table, trans)
        t = t_rot + t_trans
        if t > longest:
            longest = t
    return longest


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


@njit(cache=True)
def _detect(pos, m, k, mode, det_ptr, det_idx, found_loop, found_robot, found_vertex):
    """Step 2: targets within r_st of working robots, first detector in robot index order;
    returns how many targets are known after the loop's detections."""
    for i in range(m):
        if mode[i] != 0:
            continue
        v = pos[i]
        for e in range(det_ptr[v], det_ptr[v + 1]):
            t = det_idx[e]
            if found_loop[t] < 0:
                found_loop[t] = k
                found_robot[t] = i
                found_vertex[t] = v
    known = 0
    for t in range(found_loop.shape[0]):
        if found_loop[t] >= 0:
            known += 1
    return known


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
            _settle(i, log[i, q], visited, bits, fcount, indptr, indices)


@njit(cache=True)
def _fail_start(k, m, seed, fail_loop, fail_mode, fail_rate, rate_mode, mode, failed_at):
    """loop.Engine._fail with faults.Faults.failing: the working robots that fail at the start
    of loop k (an explicit failure at k, else a fail-rate draw on FAIL_STREAM)."""
    for i in range(m):
        if mode[i] == 0:
            md = 0
            if fail_loop[i] == k:
                md = fail_mode[i]
            elif fail_rate > 0 and nb_draw_uniform(seed, k, i, _FAIL_STREAM) < fail_rate:
                md = rate_mode
            if md != 0:
                mode[i] = md
                failed_at[i] = k


@njit(cache=True)
def _receive(k, seed, stream, loss, m, comm, ccnt, ok, got, gcnt):
    """loop.Engine._received with faults.Faults.received: message ``stream`` (LOSS_STREAM of
    a kind) from j reaches i unless draw_uniform(seed, k, j, stream + i) < loss.  ``ok[i, a]``
    says whether comm[i, a]'s message arrived, ``got[i, :gcnt[i]]`` lists those senders;
    returns how many were lost."""
    lost = 0
    for i in range(m):
        gcnt[i] = 0
        for a in range(ccnt[i]):
            j = comm[i, a]
            if nb_draw_uniform(seed, k, j, stream + i) >= loss:
                ok[i, a] = 1
                got[i, gcnt[i]] = j
                gcnt[i] += 1
            else:
                ok[i, a] = 0
                lost += 1
    return lost


@njit(cache=True)
def _signature(m, pos, flag, loglen, known, rs, bfs, sig, sfound, have):
    """loop.Engine._check_fixed_point's signature: per robot its position, flag, route,
    explored-map size, known targets and BFS progress (origin, checks, queue length, found
    vertices), kept in ``sig``/``sfound``; returns whether it equals the stored one
    (``have``: one is stored), and stores the new one."""
    same = have
    for r in range(m):
        rem = rs[r, _RLEN] - rs[r, _RHEAD]
        active = rs[r, _ACTIVE] == 1
        nf = 0
        if active and rs[r, _QFOUND] >= 0:
            queue = bfs[r, _QUEUE]
            depth = bfs[r, _DEPTH]
            for q in range(rs[r, _QFOUND], rs[r, _QHEAD]):
                w = queue[q]
                if depth[w] & _FOUND:
                    if nf >= sig[r, 10] or sfound[r, nf] != w:
                        same = False
                    sfound[r, nf] = w
                    nf += 1
        row = (pos[r], 1 if flag[r] else 0, rem, rs[r, _RVER] if rem > 0 else -1, loglen[r],
               known, 1 if active else 0, rs[r, _ORIGIN] if active else -1,
               rs[r, _CHECKS] if active else -1,
               rs[r, _QTAIL] - rs[r, _QHEAD] if active else -1, nf)
        for c in range(11):
            if sig[r, c] != row[c]:
                same = False
                sig[r, c] = row[c]
    return same


@njit(cache=True)
def run_search(xs, ys, lattice, indptr, indices, key_x, key_y, det_ptr, det_idx, n_targets,
               starts, situation, variant, budget, r_c, r_so, seed, max_loops, table, trans,
               move_rate, fail_loop, fail_mode, fail_rate, rate_mode, loss, fixed_from, t_c):
    """loop.Engine.run: run one search; returns (positions per loop [loops+1, m], stop code,
    found_loop, found_robot, found_vertex, mode, failed_at, messages lost, search time,
    distance per robot, vertices stood on).  The search time is loop.Engine's ``time``: t_c
    + the slowest move, added in loop order; the distances RunResult.distances, added in loop
    order as kernel/_motion.nb_move_lengths does.  ``variant`` =
    (repulsion, bfs, ordered, head_wait, ties_first, breadth_one_checks) as uint8; ``budget``
    < 0 = unbounded; ``move_rate``: checks per second in the movement phase (0: none;
    Params.move_checks), whose length comes from the rotation ``table`` and the edge times
    ``trans`` (kernel/_motion.py).  Faults (algorithm/faults.py): robot r fails at the start of
    loop ``fail_loop[r]`` (-1: never) in mode ``fail_mode[r]`` (FAIL_CODES), every working
    robot with probability ``fail_rate`` per loop in mode ``rate_mode``, every ad-hoc message
    is lost with probability ``loss``; from loop ``fixed_from`` on (-1: never) a fixed point
    of the loop stops the search as ``deadlock``."""
    n = xs.shape[0]
    m = starts.shape[0]
    visited = np.zeros((m, n), np.uint8)
    bits = np.zeros((m, (n + 63) // 64), np.uint64)
    pmark = np.zeros(n, np.int64)
    log = np.empty((m, n), np.int32)
    loglen = np.zeros(m, np.int64)
    fcount = np.zeros(m, np.int64)
    cursor = np.zeros((m, m), np.int64)
    snap = np.zeros(m, np.int64)
    bfs = np.empty((m, 4, n), np.int32)
    bfs[:, _MARK, :] = 0
    rs = np.zeros((m, _RS), np.int64)
    route = np.empty((m, n), np.int32)
    flag = np.zeros(m, np.bool_)
    pos = starts.copy()
    comm = np.empty((m, m), np.int64)
    ccnt = np.zeros(m, np.int64)
    sens = np.empty((m, m), np.int64)
    scnt = np.zeros(m, np.int64)
    order = np.empty(m, np.int64)
    chosen = np.full(m, -1, np.int64)
    free = np.empty(6, np.int64)
    vu = np.empty(6, np.int64)
    vv = np.empty(6, np.int64)
    found_buf = np.empty(n, np.int64)
    points_i = np.empty(m, np.int64)
    points_j = np.empty(m, np.int64)
    found_loop = np.full(max(n_targets, 1), -1, np.int64)[:n_targets]
    found_robot = np.full(max(n_targets, 1), -1, np.int64)[:n_targets]
    found_vertex = np.full(max(n_targets, 1), -1, np.int64)[:n_targets]
    # faults: failure state, the messages that arrived (only with loss), the fixed point
    mode = np.zeros(m, np.int64)
    failed_at = np.full(m, -1, np.int64)
    faulty = fail_rate > 0 or loss > 0
    for r in range(m):
        if fail_loop[r] >= 0:
            faulty = True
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
    lost = 0
    ms = m if fixed_from >= 0 else 0
    sig = np.zeros((ms, 11), np.int64)
    sfound = np.empty((ms, n if ms > 0 else 0), np.int64)
    have_sig = False
    fixed = False
    forced = True
    cap = 1024
    hist = np.empty((cap, m), np.int64)
    # the summary's sums, kept as the run goes (RunResult.search_time, distances, visited)
    search_time = 0.0
    dist = np.zeros(m)
    stood = np.zeros(n, np.uint8)
    nstood = 0
    for r in range(m):
        _visit(r, pos[r], visited, bits, log, loglen, fcount, indptr, indices)
        if not stood[pos[r]]:
            stood[pos[r]] = 1
            nstood += 1
    repulsion, use_bfs, ordered = variant[0], variant[1], variant[2]
    head_wait, ties_first, count_first = variant[3], variant[4], variant[5]
    heading = np.zeros(m, np.int64)  # 0: the initial heading; 1 + d: lattice direction d
    incomplete = np.zeros(m, np.bool_)
    vmax = np.empty(6, np.int64)
    k = 0
    stop = 0
    known = 0
    while True:
        if k >= cap:
            bigger = np.empty((cap * 2, m), np.int64)
            bigger[:cap] = hist
            hist = bigger
            cap *= 2
        hist[k] = pos
        if faulty:
            _fail_start(k, m, seed, fail_loop, fail_mode, fail_rate, rate_mode, mode,
                        failed_at)
        # step 1: positions to communication neighbours; robots sensed; choosing order
        _within(xs, ys, pos, m, r_c, r_so, mode, comm, ccnt, sens, scnt)
        if lossy:
            lost += _receive(k, seed, _LOSS_POSITION, loss, m, comm, ccnt, h_ok, heard, hcnt)
            for i in range(m):
                for a in range(hcnt[i]):
                    v = pos[heard[i, a]]
                    if not visited[i, v]:
                        _visit(i, v, visited, bits, log, loglen, fcount, indptr, indices)
        else:
            for i in range(m):
                for a in range(ccnt[i]):
                    v = pos[comm[i, a]]
                    if not visited[i, v]:
                        _visit(i, v, visited, bits, log, loglen, fcount, indptr, indices)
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
            if lossy:
                lost += _receive(k, seed, _LOSS_MAP, loss, m, comm, ccnt, m_ok, mapped, mcnt)
                _share(m, mapped, mcnt, visited, bits, log, loglen, cursor, snap, fcount,
                       indptr, indices, pmark, k * m)
            else:
                _share(m, comm, ccnt, visited, bits, log, loglen, cursor, snap, fcount,
                       indptr, indices, pmark, k * m)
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
        if lossy:
            lost += _receive(k, seed, _LOSS_CHOICE, loss, m, comm, ccnt, t_ok, told, tcnt)
        for i in range(m):
            chosen[i] = -1
            incomplete[i] = False
        forced = True
        for a in range(nw):
            i = order[a]
            p = pos[i]
            nfree = 0
            for e in range(indptr[p], indptr[p + 1]):
                w = indices[e]
                ok = True
                for b in range(scnt[i]):
                    if pos[sens[i, b]] == w:
                        ok = False
                        break
                if ok and ordered:
                    for b in range(ccnt[i]):
                        if chosen[comm[i, b]] == w and (not lossy or t_ok[i, b]):
                            ok = False
                            break
                if ok:
                    free[nfree] = w
                    nfree += 1
            npts = 0
            if not lossy:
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
            # eq. (1) / Figure 4 (choose.choose), written out here: no call on the common path
            c = p  # |N_s| = 0: stay, keep flag, route and search
            if nfree > 0:
                nvu = 0
                nvv = 0
                for a2 in range(nfree):
                    w = free[a2]
                    if visited[i, w]:
                        vv[nvv] = w
                        nvv += 1
                    else:
                        vu[nvu] = w
                        nvu += 1
                if nvu > 0 or not use_bfs:
                    flag[i] = False
                    rs[i, _RLEN] = 0
                    rs[i, _RHEAD] = 0
                    rs[i, _ACTIVE] = 0
                if nvu > 0 and repulsion and npts > 0:  # Def. 2.3 in exact lattice integers
                    si = 0
                    sj = 0
                    for b in range(npts):
                        si += points_i[b]
                        sj += points_j[b]
                    best = -1
                    nbest = 0
                    for a2 in range(nvu):
                        di = npts * lattice[vu[a2], 0] - si
                        dj = npts * lattice[vu[a2], 1] - sj
                        d = di * di + di * dj + dj * dj
                        if d > best:
                            best = d
                            nbest = 0
                        if d == best:
                            vmax[nbest] = vu[a2]
                            nbest += 1
                    c = vmax[nb_draw_index(seed, k, i, nbest, 0)]
                    forced = forced and nbest <= 1
                elif nvu > 0:
                    c = vu[nb_draw_index(seed, k, i, nvu, 0)]
                    forced = forced and nvu <= 1
                elif not use_bfs:
                    c = vv[nb_draw_index(seed, k, i, nvv, 0)]
                    forced = forced and nvv <= 1
                elif (flag[i] and rs[i, _RHEAD] < rs[i, _RLEN]
                      and not visited[i, route[i, rs[i, _RLEN] - 1]]
                      and _is_free(route[i, rs[i, _RHEAD]], free, nfree)):
                    # the common route step of _plan, without the call
                    c = route[i, rs[i, _RHEAD]]
                    rs[i, _RHEAD] += 1
                    rs[i, _ACTIVE] = 0
                else:
                    rs[i, _SUPP] = 1
                    c = _plan(i, p, free, nfree, nvv, budget, head_wait, ties_first,
                              count_first, seed, k, visited, indptr, indices, flag, route, rs,
                              bfs, found_buf, vv, incomplete)
                    forced = forced and rs[i, _SUPP] <= 1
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
            _visit(i, v, visited, bits, log, loglen, fcount, indptr, indices)
        if fixed_from >= 0 and k >= fixed_from:  # loop.Engine._check_fixed_point
            same = _signature(m, pos, flag, loglen, known, rs, bfs, sig, sfound, have_sig)
            have_sig = True
            fixed = forced and same
        k += 1
    return (hist[:k + 1].copy(), stop, found_loop, found_robot, found_vertex, mode, failed_at,
            lost, search_time, dist, nstood)
