"""The compiled loop of the baselines: :func:`trisearch.baselines.loop.simulate_baseline` over
arrays, step for step (private; the public entry is :mod:`trisearch.kernel.baselines`).

Every line mirrors the reference (``trisearch/baselines/``): the same loop steps in the same
order, the same draws (:mod:`trisearch.kernel._draws`, shared with S1-S3), the same float
operations in the same order (so the search time is the same to the last bit), the same tie
rules.  Data:

* adjacency as CSR in the reference's neighbour order (``nb_ptr``, ``nb_w``, ``nb_d``) and the
  direction table ``step[v, d]`` (-1 = no accessible neighbour that way);
* explored maps (R, RU) as bit sets, ``uint64[robots, words]``: a merge is a word-wise OR; per
  robot and component the number of known vertices is kept incrementally, so eq. (3) ("no
  known vertex has an unknown accessible neighbour", i.e. every component is known wholly or
  not at all) is ``partial[i] == 0``;
* the vertices stood on as a byte array with a running count;
* the per-loop sets of the reference (occupied vertices, claimed vertices, vertices of the
  swap test) as arrays stamped with the loop number, so nothing is cleared per loop.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from trisearch.kernel._draws import nb_draw_index as draw_index
from trisearch.kernel._draws import nb_draw_uniform as draw_uniform

__all__ = ["ALG_LF", "ALG_LFP", "ALG_R", "ALG_RU", "ALG_RW", "STOP_CODES", "run_baseline"]

ALG_R, ALG_RU, ALG_RW, ALG_LF, ALG_LFP = 0, 1, 2, 3, 4
#: Stop codes of :func:`run_baseline`, as the reference's ``stop`` keys.
STOP_CODES = {1: "targets", 2: "explored", 3: "undetectable", 4: "max_loops"}

_STREAM_CHOICE, _STREAM_LENGTH, _STREAM_KEEP = 0, 1, 2
_HARD_CAP = 10**9
_ONE = np.uint64(1)


@njit(cache=True)
def _levy(u: float, mu: float, l_min: int, l_max: int) -> int:
    """:func:`trisearch.baselines.levy.levy_flight_edges` (``l_max < 0`` = none)."""
    x = l_min * (1.0 - u) ** (-1.0 / (mu - 1.0))
    length = int(x) if x < _HARD_CAP else _HARD_CAP
    if l_max >= 0 and length > l_max:
        length = l_max
    return max(length, l_min)


@njit(cache=True)
def _know(known, cnt, partial, comp_of, comp_size, i, v) -> None:
    """Robot i learns vertex v (no-op if known); keeps ``cnt``/``partial`` up to date."""
    w = v >> 6
    b = _ONE << np.uint64(v & 63)
    if known[i, w] & b:
        return
    known[i, w] |= b
    c = comp_of[v]
    cnt[i, c] += 1
    size = comp_size[c]
    if size > 1:
        if cnt[i, c] == 1:
            partial[i] += 1
        elif cnt[i, c] == size:
            partial[i] -= 1


@njit(cache=True)
def _merge(known, snap, j, cnt, partial, comp_of, comp_size, i, debruijn) -> None:
    """known[i] |= snap[j], word by word, counting every new vertex."""
    for w in range(known.shape[1]):
        new = snap[j, w] & ~known[i, w]
        while new:
            low = new & (~new + _ONE)
            v = w * 64 + debruijn[(low * np.uint64(0x03F79D71B4CB0A89)) >> np.uint64(58)]
            _know(known, cnt, partial, comp_of, comp_size, i, v)
            new ^= low


@njit(cache=True)
def _comm(P, xy, r_c, comm) -> None:
    """N_c,i(k) as a boolean matrix: |x_i - x_j| <= r_c (+1e-9), as ``within`` tests it."""
    m = P.shape[0]
    lim = r_c + 1e-9
    sure_in = lim * lim * (1.0 - 1e-12)  # the squared distance decides all but a sliver ...
    sure_out = lim * lim * (1.0 + 1e-12)
    for i in range(m):
        comm[i, i] = False
        xi, yi = xy[P[i], 0], xy[P[i], 1]
        for j in range(i + 1, m):
            dx = xy[P[j], 0] - xi
            dy = xy[P[j], 1] - yi
            d2 = dx * dx + dy * dy
            if d2 < sure_in:
                inside = True
            elif d2 > sure_out:
                inside = False
            else:  # ... where hypot, as the reference computes it, decides
                inside = math.hypot(dx, dy) <= lim
            comm[i, j] = inside
            comm[j, i] = inside


@njit(cache=True)
def _advance(i, p, step, free, nfree, direction, remaining, has_force, fx, fy, unit, seed, k,
             mu, l_min, l_max, cand, score):
    """LevyWalk._advance: continue robot i's flight or start a new one -> (vertex, dir)."""
    d = direction[i]
    inside = False
    at = -1
    for q in range(nfree):
        if free[q] == d:
            inside = True
            at = q
    broken = remaining[i] <= 0 or d < 0 or not inside
    ncand = nfree
    for q in range(nfree):
        cand[q] = free[q]
    if has_force and nfree > 0:
        for q in range(nfree):
            e = free[q]
            score[q] = unit[e, 0] * fx + unit[e, 1] * fy
        if not broken and score[at] < -1e-12:
            broken = True
        if broken:
            na = 0
            for q in range(nfree):
                if score[q] > 1e-12:
                    cand[na] = free[q]
                    na += 1
            if na == 0:
                for q in range(nfree):
                    if score[q] >= -1e-12:
                        cand[na] = free[q]
                        na += 1
            if na > 0:
                ncand = na
            else:
                for q in range(nfree):
                    cand[q] = free[q]
    if broken:
        if ncand == 0:
            direction[i] = -1
            remaining[i] = 0
            return -1, -1
        d = cand[draw_index(seed, k, i, ncand, np.int64(_STREAM_CHOICE))]
        direction[i] = d
        remaining[i] = _levy(draw_uniform(seed, k, i, np.int64(_STREAM_LENGTH)), mu, l_min, l_max)
    remaining[i] -= 1
    return step[p, d], d


@njit(cache=True)
def _step_lfp(P, step, xy, rank, unit, r_c, senses, seed, k, mu, l_min, l_max, direction,
              remaining, comm, occ, claim, cstamp, new, dirs, free, cand, score) -> None:
    """LevyWalk._step_lfp: choices one by one in the §3.1 order, no collisions."""
    m = P.shape[0]
    _comm(P, xy, r_c, comm)
    for i in range(m):
        occ[P[i]] = k
    keys = np.empty(m, dtype=np.int64)
    for i in range(m):
        keys[i] = rank[P[i]] * m + i
    order = np.argsort(keys)
    for oi in range(m):
        i = order[oi]
        p = P[i]
        nfree = np.int64(0)  # not Literal[int](0): one typing of the callees
        for d in range(6):
            w = step[p, d]
            if w < 0:
                continue
            if senses and occ[w] == k:
                continue
            if cstamp[w] == k and comm[i, claim[w]]:
                continue
            free[nfree] = d
            nfree += 1
        fx = 0.0
        fy = 0.0
        any_comm = False
        xi, yi = xy[p, 0], xy[p, 1]
        for j in range(m):
            if comm[i, j]:
                any_comm = True
                dx = xi - xy[P[j], 0]
                dy = yi - xy[P[j], 1]
                d2 = dx * dx + dy * dy
                if d2 > 0.0:
                    fx += dx / d2
                    fy += dy / d2
        has_force = any_comm and not math.hypot(fx, fy) <= 1e-12
        w, d = _advance(i, p, step, free, nfree, direction, remaining, has_force, fx, fy, unit,
                        seed, k, mu, l_min, l_max, cand, score)
        if d < 0:
            w = p
        new[i] = w
        dirs[i] = d
        claim[w] = i
        cstamp[w] = k


@njit(cache=True)
def _step_walk(alg, P, step, seed, k, mu, l_min, l_max, rho, direction, remaining, new, dirs,
               free, cand, score, unit) -> None:
    """RW (CorrelatedWalk.step) and LF (LevyWalk.step without repulsion)."""
    for i in range(P.shape[0]):
        p = P[i]
        if alg == ALG_RW:
            d = direction[i]
            if d >= 0 and step[p, d] >= 0:
                if draw_uniform(seed, k, i, np.int64(_STREAM_KEEP)) < rho:
                    new[i] = step[p, d]
                    dirs[i] = d
                    continue
        nfree = np.int64(0)
        for e in range(6):
            if step[p, e] >= 0:
                free[nfree] = e
                nfree += 1
        if alg == ALG_RW:
            if nfree == 0:
                direction[i] = -1
                new[i] = p
                dirs[i] = -1
                continue
            d = free[draw_index(seed, k, i, nfree, np.int64(_STREAM_CHOICE))]
            direction[i] = d
            new[i] = step[p, d]
            dirs[i] = d
            continue
        w, d = _advance(i, p, step, free, nfree, direction, remaining, np.bool_(False), 0.0,
                        0.0, unit, seed, k, mu, l_min, l_max, cand, score)
        new[i] = w if d >= 0 else p
        dirs[i] = d


@njit(cache=True)
def _step_choice(ru, P, known, nb_ptr, nb_w, nb_d, seed, k, new, dirs, cand) -> None:
    """RandomChoice.step: R (uniform neighbour) or RU (unvisited first)."""
    for i in range(P.shape[0]):
        p = P[i]
        s, e = nb_ptr[p], nb_ptr[p + 1]
        if e == s:
            new[i] = p
            dirs[i] = -1
            continue
        if ru:
            nu = np.int64(0)
            for q in range(s, e):
                w = nb_w[q]
                if not (known[i, w >> 6] >> np.uint64(w & 63)) & _ONE:
                    cand[nu] = q
                    nu += 1
            if nu > 0:
                q = cand[draw_index(seed, k, i, nu, np.int64(_STREAM_CHOICE))]
                new[i] = nb_w[q]
                dirs[i] = nb_d[q]
                continue
        q = s + draw_index(seed, k, i, e - s, np.int64(_STREAM_CHOICE))
        new[i] = nb_w[q]
        dirs[i] = nb_d[q]


@njit(cache=True)
def _collisions(before, after, k, vstamp, hstamp, head, nxt):
    """loop_collisions: (same_vertex, swap) of one loop."""
    m = after.shape[0]
    distinct = 0
    for i in range(m):
        if vstamp[after[i]] != k:
            vstamp[after[i]] = k
            distinct += 1
    same = m - distinct
    swaps = 0
    if m > 1:
        for i in range(m):
            v = before[i]
            if hstamp[v] != k:
                hstamp[v] = k
                head[v] = -1
            nxt[i] = head[v]
            head[v] = i
        for i in range(m):
            if after[i] == before[i]:
                continue
            v = after[i]
            if hstamp[v] != k:
                continue
            j = head[v]
            while j >= 0:
                if j > i and after[j] == before[i]:
                    swaps += 1
                j = nxt[j]
    return same, swaps


@njit(cache=True)
def run_baseline(alg, situation, seed, cap, starts, nb_ptr, nb_w, nb_d, step, det_ptr, det_t,
                 n_targets, xy, rank, comp_of, comp_size, unit, move_time, next_heading, t_c,
                 r_c, senses, mu, l_min, l_max, rho, penalty, record, debruijn):
    """One baseline run; see the module docstring.  Returns the run's arrays and counts."""
    n = xy.shape[0]
    m = starts.shape[0]
    uses_map = alg == ALG_R or alg == ALG_RU
    words = (n + 63) // 64
    P = starts.copy()
    known = np.zeros((m if uses_map else 0, words), dtype=np.uint64)
    snap = np.zeros_like(known)
    ncomp = comp_size.shape[0]
    cnt = np.zeros((m if uses_map else 0, ncomp), dtype=np.int32)
    partial = np.zeros(m, dtype=np.int64)
    if uses_map:
        for i in range(m):
            _know(known, cnt, partial, comp_of, comp_size, i, P[i])
    stood = np.zeros(n, dtype=np.uint8)
    n_stood = 0
    reach = 0
    seen_comp = np.zeros(ncomp, dtype=np.uint8)
    for i in range(m):
        if not stood[P[i]]:
            stood[P[i]] = 1
            n_stood += 1
        c = comp_of[P[i]]
        if not seen_comp[c]:
            seen_comp[c] = 1
            reach += comp_size[c]
    headings = np.full(m, 6, dtype=np.int64)
    direction = np.full(m, -1, dtype=np.int64)
    remaining = np.zeros(m, dtype=np.int64)
    rows = min(cap, 1023) + 1 if record else 1
    paths = np.empty((rows, m), dtype=np.int64)
    durations = np.empty(rows, dtype=np.float64)
    paths[0, :] = P
    found = np.zeros(n_targets, dtype=np.uint8)
    n_found = 0
    detections = np.empty((n_targets, 3), dtype=np.int64)
    comm = np.zeros((m, m), dtype=np.bool_)
    new = np.empty(m, dtype=np.int64)
    dirs = np.empty(m, dtype=np.int64)
    free = np.empty(6, dtype=np.int64)
    cand = np.empty(6, dtype=np.int64)
    score = np.empty(6, dtype=np.float64)
    occ = np.full(n, -1, dtype=np.int64)
    claim = np.zeros(n, dtype=np.int64)
    cstamp = np.full(n, -1, dtype=np.int64)
    vstamp = np.full(n, -1, dtype=np.int64)
    hstamp = np.full(n, -1, dtype=np.int64)
    head = np.full(n, -1, dtype=np.int64)
    nxt = np.full(m, -1, dtype=np.int64)
    k = np.int64(0)  # not Literal[int](0): callees typed once, for int64 (numba)
    loops = 0
    same_total = 0
    swap_total = 0
    time = 0.0
    stop = 0
    while True:
        pairs = False
        if uses_map:  # step 1: positions of communication neighbours are visited
            _comm(P, xy, r_c, comm)
            for i in range(m):
                for j in range(m):
                    if comm[i, j]:
                        pairs = True
                        _know(known, cnt, partial, comp_of, comp_size, i, P[j])
        for i in range(m):  # step 2: detect, broadcast
            for q in range(det_ptr[P[i]], det_ptr[P[i] + 1]):
                t = det_t[q]
                if not found[t]:
                    found[t] = 1
                    detections[n_found, 0] = t
                    detections[n_found, 1] = k
                    detections[n_found, 2] = i
                    n_found += 1
        if situation == 1 and n_found >= n_targets:
            stop = 1
            break
        if uses_map:  # step 3: share explored maps one hop; eq. (3)
            if pairs:
                snap[:, :] = known
                for i in range(m):
                    for j in range(m):
                        if comm[i, j]:
                            _merge(known, snap, j, cnt, partial, comp_of, comp_size, i,
                                   debruijn)
            complete = False
            for i in range(m):
                if partial[i] == 0:
                    complete = True
        else:
            complete = n_stood == reach
        if complete:
            stop = 2 if situation == 2 else 3
            break
        if k >= cap:
            stop = 4
            break
        if uses_map:
            _step_choice(alg == ALG_RU, P, known, nb_ptr, nb_w, nb_d, seed, k, new, dirs, cand)
        elif alg == ALG_LFP:
            _step_lfp(P, step, xy, rank, unit, r_c, senses, seed, k, mu, l_min, l_max,
                      direction, remaining, comm, occ, claim, cstamp, new, dirs, free, cand,
                      score)
        else:
            _step_walk(alg, P, step, seed, k, mu, l_min, l_max, rho, direction, remaining, new,
                       dirs, free, cand, score, unit)
        slowest = 0.0
        for i in range(m):
            d = dirs[i]
            if d >= 0:
                h = headings[i]
                mt = move_time[h, d]
                if mt > slowest:
                    slowest = mt
                headings[i] = next_heading[h, d]
        duration = t_c + slowest
        same, swaps = _collisions(P, new, k, vstamp, hstamp, head, nxt)
        same_total += same
        swap_total += swaps
        extra = same + swaps if penalty else 0
        loops += 1 + extra
        time += duration * (1 + extra)
        k += 1
        if record:
            if k >= paths.shape[0]:
                grown = min(2 * paths.shape[0], cap + 1)
                p2 = np.empty((grown, m), dtype=np.int64)
                p2[:paths.shape[0]] = paths
                paths = p2
                d2 = np.empty(grown, dtype=np.float64)
                d2[:durations.shape[0]] = durations
                durations = d2
            durations[k - 1] = duration
        for i in range(m):
            P[i] = new[i]
            v = P[i]
            if not stood[v]:
                stood[v] = 1
                n_stood += 1
            if uses_map:
                _know(known, cnt, partial, comp_of, comp_size, i, v)
        if record:
            paths[k, :] = P
    return (stop, k, loops, time, same_total, swap_total, n_found, detections, n_stood,
            paths, durations)
