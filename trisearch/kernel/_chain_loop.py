"""One loop of the compiled kernel with *scripted* draws, over packed joint states (numba).

The compiled explorer of the exact chain (kernel/chain.py) enumerates, for one joint state,
every outcome of the loop's random draws: robot i's draw among the |support| options of eq. (1)
(``nb_draw_index`` in kernel/_search.py) is replaced by the next entry of a *script*, and
:func:`expand` replays the loop once per combination of the robots' sequential draws, depth
first, as markov/chain.py replays :meth:`Engine.step`.  The loop's phases are the kernel's own
(``_within``, ``_choosing_order``, ``_detect``, ``_share``, ``_plan``, ``_move_phase``,
``_search_on``, ``_visit``, and the choose step's options ``_choose_options``); only the
choose step's draws are written here (``run_search`` draws them), with the loop's no-fault path
only: no failures, no s3-robust (no blocked vertices, no waits counted;
kernel/chain.compiled_refusal).

Packed state (int32, robots in key order; markov/states.py lists what a state holds)::

    per robot: pos, flag, heading, L, route[L], active,
               [if active: origin, F, first[F], father[n] (-2: not discovered, -1: origin),
                Q, queue[Q], K, found[K]],
               visited bitset (W words of 32 bits)
    then: found targets bitset (situation I; W_t words)

Depth is left out: it is a function of the father tree.  The BFS search id, the check tally,
the route count, the map-exchange log and cursors are not state (kernel/_search.py).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from trisearch.kernel._bfs import (
    _ACTIVE,
    _DEPTH,
    _DFOUND,
    _FATHER,
    _FIRST,
    _FOUND,
    _MARK,
    _NFIRST,
    _ORIGIN,
    _QFOUND,
    _QHEAD,
    _QTAIL,
    _QUEUE,
    _RHEAD,
    _RLEN,
    _RS,
    _SID,
    _SUPP,
    _is_free,
    _route_to,
    _search_on,
)
from trisearch.kernel._choose import _PLAN, _STAY, _choose_options, _plan
from trisearch.kernel._knowledge import _share, _visit
from trisearch.kernel._phases import _choosing_order, _detect, _move_phase, _within

__all__ = ["expand"]


@njit(cache=True)
def _unpack(st, m, n, W, Wt, ntg, comp, csize, ccount, pos, flag, heading, visited, bits, log,
            loglen, fcount, rs, route, bfs, found_loop):
    """The kernel arrays of packed state ``st`` (a fresh search id 1 for open searches)."""
    visited[:, :] = 0
    bits[:, :] = 0
    loglen[:] = 0
    fcount[:] = 0
    for r in range(m):  # every component untouched (kernel/_knowledge.py)
        for c in range(csize.shape[0]):
            ccount[r, c] = csize[c]
    rs[:, :] = 0
    bfs[:, _MARK, :] = 0
    c = 0
    for r in range(m):
        pos[r] = st[c]
        flag[r] = st[c + 1] != 0
        heading[r] = st[c + 2]
        L = st[c + 3]
        c += 4
        for q in range(L):
            route[r, q] = st[c + q]
        c += L
        rs[r, _RLEN] = L
        rs[r, _RHEAD] = 0
        active = st[c]
        c += 1
        rs[r, _SID] = 1
        if active:
            rs[r, _ACTIVE] = 1
            rs[r, _ORIGIN] = st[c]
            F = st[c + 1]
            rs[r, _NFIRST] = F
            c += 2
            for a in range(F):
                rs[r, _FIRST + a] = st[c + a]
            c += F
            father = bfs[r, _FATHER]
            depth = bfs[r, _DEPTH]
            mark = bfs[r, _MARK]
            for v in range(n):
                f = st[c + v]
                if f != -2:
                    mark[v] = 1
                    father[v] = f
            origin = rs[r, _ORIGIN]
            for v in range(n):  # depth from the father chain
                if mark[v] == 1:
                    d = 0
                    x = v
                    while x != origin:
                        x = father[x]
                        d += 1
                    depth[v] = d
            c += n
            queue = bfs[r, _QUEUE]
            K0 = st[c]
            c += 1
            # queue[0:head] holds the found vertices (flagged), queue[head:tail] the rest
            Q = K0
            K = st[c + Q]
            for a in range(K):
                w = st[c + Q + 1 + a]
                queue[a] = w
                depth[w] |= _FOUND
            for a in range(Q):
                queue[K + a] = st[c + a]
            rs[r, _QHEAD] = K
            rs[r, _QTAIL] = K + Q
            rs[r, _QFOUND] = 0 if K > 0 else -1
            rs[r, _DFOUND] = (depth[queue[0]] & (_FOUND - 1)) if K > 0 else -1
            c += Q + 1 + K
        for w in range(W):
            word = np.uint32(st[c + w])
            while word != 0:
                low = word & (~word + np.uint32(1))
                b = np.int64(np.log2(np.float64(low)))
                v = w * 32 + b
                _visit(r, v, visited, bits, log, loglen, fcount, comp, ccount)
                word ^= low
        c += W
    for t in range(ntg):
        found_loop[t] = 0 if (st[c + (t >> 5)] >> (t & 31)) & 1 else -1
    return c + Wt


@njit(cache=True)
def _pack(out, o, m, n, W, Wt, ntg, perm, pos, flag, heading, hcanon, keep_heading, visited,
          rs, route, bfs, found_loop):
    """Write the packed state of the kernel arrays at ``out[o:]`` (robots in ``perm`` order);
    returns the end offset."""
    for a in range(m):
        r = perm[a]
        out[o] = pos[r]
        out[o + 1] = 1 if flag[r] else 0
        out[o + 2] = hcanon[heading[r]] if keep_heading else 0
        L = rs[r, _RLEN] - rs[r, _RHEAD]
        out[o + 3] = L
        o += 4
        for q in range(L):
            out[o + q] = route[r, rs[r, _RHEAD] + q]
        o += L
        if rs[r, _ACTIVE] == 1:
            out[o] = 1
            out[o + 1] = rs[r, _ORIGIN]
            F = rs[r, _NFIRST]
            out[o + 2] = F
            o += 3
            for q in range(F):
                out[o + q] = rs[r, _FIRST + q]
            o += F
            sid = rs[r, _SID]
            father = bfs[r, _FATHER]
            depth = bfs[r, _DEPTH]
            mark = bfs[r, _MARK]
            queue = bfs[r, _QUEUE]
            for v in range(n):
                out[o + v] = father[v] if mark[v] == sid else -2
            o += n
            head = rs[r, _QHEAD]
            tail = rs[r, _QTAIL]
            out[o] = tail - head
            o += 1
            for q in range(head, tail):
                out[o] = queue[q]
                o += 1
            kpos = o
            o += 1
            K = 0
            if rs[r, _QFOUND] >= 0:
                for q in range(rs[r, _QFOUND], head):
                    w = queue[q]
                    if depth[w] & _FOUND:
                        out[o] = w
                        o += 1
                        K += 1
            out[kpos] = K
        else:
            out[o] = 0
            o += 1
        for w in range(W):
            out[o + w] = 0
        for v in range(n):
            if visited[r, v]:
                out[o + (v >> 5)] |= np.int32(1) << np.int32(v & 31)
        o += W
    for w in range(Wt):
        out[o + w] = 0
    for t in range(ntg):
        if found_loop[t] >= 0:
            out[o + (t >> 5)] |= np.int32(1) << np.int32(t & 31)
    return o + Wt


@njit(cache=True, inline="always")
def _pick(n, script, nscript, taken, sizes, d):
    """Decision ``d`` has ``n`` options: the script's entry, or option 0 past its end."""
    v = script[d] if d < nscript else 0
    taken[d] = v
    sizes[d] = n
    return v


@njit(cache=True)
def _loop(script, nscript, taken, sizes, xs, ys, lattice, indptr, indices, comp, ccount, key_x,
          key_y, det_ptr, det_idx, situation, variant, budget, r_c, r_so, table, trans, move_rate,
          pos, flag, heading, visited, bits, log, loglen, fcount, rs, route, bfs, found_loop,
          wk):
    """loop.Engine.step without faults, robot i's draw of eq. (1) taken from the script
    (kernel/_search.run_search's loop body, the same phases).  Returns (stop code, number of
    decisions, the loop's seconds t_c + the slowest move); ``wk`` holds work arrays."""
    (cursor, snap, pmark, comm, ccnt, sens, scnt, order, chosen, free, cand, vv,
     found_buf, points_i, points_j, incomplete, mode, found_robot, found_vertex, blog, blen,
     t_c) = wk
    m = pos.shape[0]
    repulsion, use_bfs, ordered = variant[0], variant[1], variant[2]
    head_wait, ties_first, count_first = variant[3], variant[4], variant[5]
    # step 1: positions to communication neighbours; robots sensed; choosing order
    _within(xs, ys, pos, m, r_c, r_so, mode, comm, ccnt, sens, scnt)
    for i in range(m):
        for a in range(ccnt[i]):
            v = pos[comm[i, a]]
            if not visited[i, v]:
                _visit(i, v, visited, bits, log, loglen, fcount, comp, ccount)
    nw = _choosing_order(flag, pos, key_x, key_y, m, mode, order)
    # step 2: detection, broadcast; eq. (2)
    zero = np.int64(0)  # loop 0, seed 0 (no draws here): int64, not Literal[int](0), so the
    # search's callees are typed once for both (numba compiles a literal's form apart)
    seed0 = np.uint64(0)  # the search's seed type
    known = _detect(pos, m, zero, mode, det_ptr, det_idx, found_loop, found_robot, found_vertex)
    if situation == 1 and known >= found_loop.shape[0]:
        return 1, 0, 0.0
    # step 3: explored maps; eq. (3)
    cursor[:, :] = 0
    pmark[:] = 0
    _share(m, comm, ccnt, visited, bits, log, loglen, cursor, snap, fcount, comp, ccount,
           pmark, zero)
    for i in range(m):
        if fcount[i] == 0:
            return (2 if situation == 2 else 3), 0, 0.0
    # steps 4-6: choose in priority order (run_search's choose step, draws scripted)
    for i in range(m):
        chosen[i] = -1
        incomplete[i] = False
    d = 0
    for a in range(nw):
        i = order[a]
        p = pos[i]
        nfree = np.int64(0)  # not Literal[int](0): one typing of the callees
        for e in range(indptr[p], indptr[p + 1]):
            w = indices[e]
            ok = True
            for b in range(scnt[i]):
                if pos[sens[i, b]] == w:
                    ok = False
                    break
            if ok and ordered:
                for b in range(ccnt[i]):
                    if chosen[comm[i, b]] == w:
                        ok = False
                        break
            if ok:
                free[nfree] = w
                nfree += 1
        npts = ccnt[i]
        for b in range(npts):
            j = comm[i, b]
            q = chosen[j] if (ordered and chosen[j] >= 0) else pos[j]
            points_i[b] = lattice[q, 0]
            points_j[b] = lattice[q, 1]
        kind, nopt = _choose_options(i, free, nfree, visited, lattice, points_i, points_j, npts,
                                     repulsion, use_bfs, flag, rs, cand, vv)
        c = p  # kind _STAY: |N_s| = 0, stay, keep flag, route and search
        n_opt = 1
        if kind != _STAY:
            if kind != _PLAN:  # branches u, umax, v: one of cand[:nopt]
                n_opt = nopt
                c = cand[_pick(nopt, script, nscript, taken, sizes, d)]
            elif (flag[i] and rs[i, _RHEAD] < rs[i, _RLEN]
                  and not visited[i, route[i, rs[i, _RLEN] - 1]]
                  and _is_free(route[i, rs[i, _RHEAD]], free, nfree)):
                c = route[i, rs[i, _RHEAD]]
                rs[i, _RHEAD] += 1
                rs[i, _ACTIVE] = 0
            else:
                rs[i, _SUPP] = 1
                c = _plan(i, p, free, nfree, nopt, budget, head_wait, ties_first, count_first,
                          seed0, zero, visited, indptr, indices, flag, route, rs, bfs, found_buf,
                          vv, incomplete, zero, zero, blog, blen)
                n_opt = rs[i, _SUPP]
                if n_opt > 1:
                    v = _pick(n_opt, script, nscript, taken, sizes, d)
                    if flag[i]:  # a new route to one of the nearest unvisited vertices
                        c = _route_to(i, found_buf[v], route, rs, bfs)
                    else:  # "v_no_route" (s3-replan)
                        c = vv[v]
        if n_opt <= 1:
            _pick(1, script, nscript, taken, sizes, d)
        d += 1
        chosen[i] = c
    # step 7: move, all at once; unfinished searches go on meanwhile (§3.2)
    longest = _move_phase(pos, chosen, lattice, heading, table, trans, m)
    if move_rate > 0 and longest > 0:
        extra = np.int64(np.floor(longest * move_rate + 1e-9))
        if extra > 0:
            _search_on(m, extra, incomplete, count_first, ties_first, visited, indptr,
                       indices, rs, bfs)
    for i in range(m):
        pos[i] = chosen[i]
        _visit(i, pos[i], visited, bits, log, loglen, fcount, comp, ccount)
    return 0, d, t_c + longest


@njit(cache=True)
def expand(flat, soff, nst, m, n, W, Wt, symmetric, keep_heading, hcanon, rank, xs, ys,
           lattice, indptr, indices, comp, csize, key_x, key_y, det_ptr, det_idx, n_targets,
           situation, variant, budget, r_c, r_so, table, trans, move_rate, t_c, out, offsets,
           dens, secs, codes, counts, probe_from):
    """Every outcome of one loop from each packed state ``flat[soff[b]:soff[b+1]]``, b <
    ``nst``: ``codes[b]`` its stop code (> 0: it stops, no leaves) and ``counts[b]`` its
    leaves.  The leaves of all states follow one another: leaf ``k`` is the packed successor
    ``out[offsets[k]:offsets[k+1]]`` reached with probability ``1 / dens[k]`` in ``secs[k]``
    seconds.  Leaves are enumerated depth first over the robots' sequential draws (a later
    robot's options may depend on the earlier draws), as markov/chain._expand does.  Returns
    how many states were expanded: fewer than ``nst`` when ``out`` or ``offsets`` filled up
    (call again for the rest; 0: give larger ones).  States ``b >= probe_from`` (those at the
    chain's horizon) are probed only: one loop tells whether they stop (``codes[b]``), no
    leaves (``codes[b] = 4`` when they do not stop)."""
    pos = np.empty(m, np.int64)
    flag = np.zeros(m, np.bool_)
    heading = np.zeros(m, np.int64)
    visited = np.zeros((m, n), np.uint8)
    bits = np.zeros((m, (n + 63) // 64), np.uint64)
    log = np.empty((m, n), np.int32)
    loglen = np.zeros(m, np.int64)
    fcount = np.zeros(m, np.int64)
    ccount = np.empty((m, csize.shape[0]), np.int64)
    rs = np.zeros((m, _RS), np.int64)
    route = np.empty((m, n), np.int32)
    bfs = np.zeros((m, 4, n), np.int32)
    found_loop = np.full(max(n_targets, 1), -1, np.int64)[:n_targets]
    wk = (np.zeros((m, m), np.int64), np.zeros(m, np.int64), np.zeros(n, np.int64),
          np.empty((m, m), np.int64), np.zeros(m, np.int64), np.empty((m, m), np.int64),
          np.zeros(m, np.int64), np.empty(m, np.int64), np.full(m, -1, np.int64),
          np.empty(6, np.int64), np.empty(6, np.int64), np.empty(6, np.int64),
          np.empty(n, np.int64), np.empty(m, np.int64),
          np.empty(m, np.int64), np.zeros(m, np.bool_), np.zeros(m, np.int64),
          np.full(max(n_targets, 1), -1, np.int64)[:n_targets],
          np.full(max(n_targets, 1), -1, np.int64)[:n_targets],
          np.empty((0, 0), np.int32), np.zeros(m, np.int64), t_c)
    perm = np.arange(m)
    stack = np.zeros((64, m), np.int64)
    slen = np.zeros(64, np.int64)
    taken = np.zeros(m, np.int64)
    sizes = np.ones(m, np.int64)
    leaves = 0
    o = np.int64(0)  # not Literal[int](0): _pack typed once
    offsets[0] = 0
    for b in range(nst):
        st = flat[soff[b]:soff[b + 1]]
        first = leaves
        top = 1  # the empty script
        slen[0] = 0
        codes[b] = 0
        while top > 0:
            top -= 1
            ns = slen[top]
            script = stack[top].copy()
            _unpack(st, m, n, W, Wt, n_targets, comp, csize, ccount, pos, flag, heading, visited,
                    bits, log, loglen, fcount, rs, route, bfs, found_loop)
            stop, nd, sec = _loop(script, ns, taken, sizes, xs, ys, lattice, indptr, indices,
                                  comp, ccount,
                                  key_x, key_y, det_ptr, det_idx, situation, variant, budget,
                                  r_c, r_so, table, trans, move_rate, pos, flag, heading,
                                  visited, bits, log, loglen, fcount, rs, route, bfs,
                                  found_loop, wk)
            if stop != 0:
                codes[b] = stop
                break
            if b >= probe_from:
                codes[b] = 4
                break
            if leaves + 1 >= offsets.shape[0] or o + m * (4 * n + 16 + W) + Wt > out.shape[0]:
                return b  # out of room: state b and the rest in the next call
            den = 1
            for q in range(nd):
                den *= sizes[q]
            _order(perm, pos, rank, m, symmetric)
            o = _pack(out, o, m, n, W, Wt, n_targets, perm, pos, flag, heading, hcanon,
                      keep_heading, visited, rs, route, bfs, found_loop)
            dens[leaves] = den
            secs[leaves] = sec
            leaves += 1
            offsets[leaves] = o
            for q in range(ns, nd):  # the fresh decisions: push their other options
                for alt in range(1, sizes[q]):
                    if top >= stack.shape[0]:
                        bigger = np.zeros((stack.shape[0] * 2, m), np.int64)
                        bigger[:top] = stack[:top]
                        stack = bigger
                        longer = np.zeros(stack.shape[0], np.int64)
                        longer[:top] = slen[:top]
                        slen = longer
                    for x in range(q):
                        stack[top, x] = taken[x]
                    stack[top, q] = alt
                    slen[top] = q + 1
                    top += 1
        counts[b] = leaves - first
    return nst


@njit(cache=True)
def _order(perm, pos, rank, m, symmetric):
    """The robots in key order: by position (lattice tuple order) when ``symmetric`` and all
    positions differ (markov/states.StateCodec.key), else by index."""
    for a in range(m):
        perm[a] = a
    if not symmetric:
        return
    for a in range(m):
        for b in range(a + 1, m):
            if pos[a] == pos[b]:
                return
    for a in range(1, m):
        x = perm[a]
        b = a - 1
        while b >= 0 and rank[pos[perm[b]]] > rank[pos[x]]:
            perm[b + 1] = perm[b]
            b -= 1
        perm[b + 1] = x

