"""The other phases of the compiled loop (kernel/_search.py): links, choosing order,
detection, movement, faults and the fixed-point signature.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from trisearch.kernel._bfs import (
    _ACTIVE,
    _CHECKS,
    _DEPTH,
    _FOUND,
    _ORIGIN,
    _QFOUND,
    _QHEAD,
    _QTAIL,
    _QUEUE,
    _RHEAD,
    _RLEN,
    _RVER,
    _SLOT,
)
from trisearch.kernel._draws import nb_draw_uniform
from trisearch.kernel._motion import nb_move_step

__all__: list[str] = []

# the draw streams of algorithm/faults.py (FAIL_STREAM, LOSS_STREAM), tested equal
# (np.int64, not int: numba would compile a callee once per literal value)
_FAIL_STREAM = np.int64(1 << 32)
_LOSS_POSITION = np.int64(2 << 32)
_LOSS_MAP = np.int64(3 << 32)
_LOSS_CHOICE = np.int64(4 << 32)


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
def _fail_start(k, m, seed, fail_loop, fail_mode, fail_rate, rate_mode, mode, failed_at):
    """loop.Engine._fail with faults.Faults.failing: the working robots that fail at the start
    of loop k (an explicit failure at k, else a fail-rate draw on FAIL_STREAM)."""
    for i in range(m):
        if mode[i] == 0:
            md = 0
            if fail_loop[i] == k:
                md = fail_mode[i]
            elif fail_rate > 0 and nb_draw_uniform(seed, k, i, np.int64(_FAIL_STREAM)) < fail_rate:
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
            b = r + rs[r, _SLOT]
            queue = bfs[b, _QUEUE]
            depth = bfs[b, _DEPTH]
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
