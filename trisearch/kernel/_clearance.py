"""The candidate pairs of :func:`trisearch.algorithm.clearance.clearance`, compiled.

For every loop and pair of robots the exact distance between their two swept segments bounds
their distance at every instant; only pairs whose bound is below the larger of 2 r_rob and an
attained distance (every pair at every loop start) can matter.  This is the numpy prefilter of
clearance.py as a numba loop that first rejects a pair by its start distance minus both move
lengths, so that runs of 100 robots and 10^5 loops stay cheap.  The segment distance and the
exact closest approach of the candidates are :mod:`trisearch.segments`' (one home, the same code
as the reference's, compiled here: ``nb_clearance_scan``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit
from numba.extending import register_jitable

from trisearch import segments

__all__ = ["FEW_ROBOTS", "candidate_pairs", "nb_clearance_scan", "pairs_kernel"]

for _f in segments.JITABLE:  # the same code, compiled where a kernel function calls it
    register_jitable(_f)


@njit(cache=True)
def _cells(xs, ys, P, k, m, cs, cx, cy, order):
    """Robots of loop k binned in square cells of side cs, sorted by cell (insertion sort)."""
    for i in range(m):
        cx[i] = np.int64(np.floor(xs[P[k, i]] / cs))
        cy[i] = np.int64(np.floor(ys[P[k, i]] / cs))
        order[i] = i
    for a in range(1, m):
        x = order[a]
        b = a - 1
        while b >= 0 and (cy[order[b]] > cy[x] or (cy[order[b]] == cy[x] and
                                                    cx[order[b]] > cx[x])):
            order[b + 1] = order[b]
            b -= 1
        order[b + 1] = x


@njit(cache=True)
def _near_pairs(k, m, cx, cy, order, out_i, out_j):
    """Pairs i < j of loop k in the same or adjacent cells; returns their count."""
    c = 0
    for a in range(m):
        i = order[a]
        for b in range(a + 1, m):
            j = order[b]
            if cy[j] > cy[i] + 1:
                break
            if abs(cx[j] - cx[i]) <= 1:
                out_i[c] = min(i, j)
                out_j[c] = max(i, j)
                c += 1
    # a row below may still hold neighbours of a later robot: the sort is by (cy, cx), so
    # pairs with cy[j] = cy[i] + 1 are all after i; pairs with cy[j] = cy[i] were seen above
    return c


@njit(cache=True)
def _collect(xs, ys, P, k, m, c, pi, pj, limit, length, ks, ps, bs, n):
    """Append loop k's pairs (pi, pj)[:c] whose swept segments come closer than ``limit``
    to (ks, ps, bs)[:n]; returns the (maybe grown) arrays and the new count."""
    for q in range(c):
        i = pi[q]
        j = pj[q]
        dx = xs[P[k, j]] - xs[P[k, i]]
        dy = ys[P[k, j]] - ys[P[k, i]]
        reach = limit + length[i] + length[j] + 1e-9
        if dx * dx + dy * dy >= reach * reach:
            continue  # too far apart to come within the limit this loop
        b = segments.segment_distance(xs[P[k, i]], ys[P[k, i]], xs[P[k + 1, i]],
                                      ys[P[k + 1, i]], xs[P[k, j]], ys[P[k, j]],
                                      xs[P[k + 1, j]], ys[P[k + 1, j]])
        if b < limit:
            if n == ks.shape[0]:
                ks2 = np.empty(2 * n, np.int64)
                ps2 = np.empty(2 * n, np.int64)
                bs2 = np.empty(2 * n, np.float64)
                ks2[:n] = ks[:n]
                ps2[:n] = ps[:n]
                bs2[:n] = bs[:n]
                ks, ps, bs = ks2, ps2, bs2
            ks[n] = k
            ps[n] = i * m - (i * (i + 1)) // 2 + (j - i - 1)
            bs[n] = b
            n += 1
    return ks, ps, bs, n


@njit(cache=True)
def _attained2(xs, ys, P, k, c, pi, pj, gone, upper2):
    """The smallest squared start distance of loop k's present pairs (pi, pj)[:c] and
    ``upper2``."""
    for q in range(c):
        if k >= gone[pi[q]] or k >= gone[pj[q]]:
            continue
        dx = xs[P[k, pj[q]]] - xs[P[k, pi[q]]]
        dy = ys[P[k, pj[q]]] - ys[P[k, pi[q]]]
        d2 = dx * dx + dy * dy
        if d2 < upper2:
            upper2 = d2
    return upper2


@njit(cache=True)
def _lengths(xs, ys, P, k, m, length):
    for i in range(m):
        length[i] = np.hypot(xs[P[k + 1, i]] - xs[P[k, i]], ys[P[k + 1, i]] - ys[P[k, i]])


#: robots up to which candidate_pairs looks at every pair (below, binning costs more than it
#: saves)
FEW_ROBOTS = 32


def candidate_pairs(xs: np.ndarray, ys: np.ndarray, P: np.ndarray, threshold: float,
                    touch: float, gone: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(loops, pair indices in triu order, bounds) of the pairs worth an exact look, for
    the moves from P[k] to P[k + 1] (vertex ids; coordinates xs, ys); robot i is present in
    the loops k < gone[i] (a vanished robot's left-behind position bounds nothing, as in
    clearance.candidate_pairs): every (loop, pair) whose swept segments come closer than
    max(attained distance, threshold) + touch, in an order of no consequence (nb_clearance_scan
    sorts them).  :func:`_few_pairs` for up to FEW_ROBOTS robots, else :func:`_binned_pairs`."""
    return pairs_kernel(P.shape[1])(xs, ys, P, threshold, touch, gone)


def pairs_kernel(m: int) -> Any:
    """The compiled function candidate_pairs takes for m robots."""
    return _few_pairs if m <= FEW_ROBOTS else _binned_pairs


@njit(cache=True)
def _few_pairs(xs, ys, P, threshold, touch, gone):
    """candidate_pairs over every pair, in one pass: each pair of each loop updates the
    attained distance (the present pairs' smallest start distance so far) and is kept when its
    segment distance is below the limit of that attained distance (never below the final
    one), cut to the final limit at the end.  The robots of a loop are taken in increasing x
    of their start (the last loop's order, insertion-sorted: robots move one edge a loop), so
    that the pairs of a robot end where the x gap alone reaches the limit plus both move
    lengths (nothing farther can lower the attained distance or be kept); a pair whose start
    distance minus both move lengths is not below the limit is skipped, as _collect does, and
    so is one whose segments' bounding boxes are that far apart (a lower bound of the segment
    distance, with the same 1e-9 margin; a move's length is only a bound here, so its square
    root needs not be hypot's)."""
    n_loops, m = P.shape[0] - 1, P.shape[1]
    upper2 = np.inf
    limit = np.inf
    box2 = np.inf
    x0 = np.empty(m)
    y0 = np.empty(m)
    x1 = np.empty(m)
    y1 = np.empty(m)
    length = np.empty(m)
    lox = np.empty(m)  # the move's bounding box: x low, x high, y low, y high
    hix = np.empty(m)
    loy = np.empty(m)
    hiy = np.empty(m)
    order = np.empty(m, np.int64)
    for i in range(m):
        order[i] = i
    ks = np.empty(1024, np.int64)
    ps = np.empty(1024, np.int64)
    bs = np.empty(1024, np.float64)
    n = np.int64(0)  # not 0: a Literal[int](0) argument compiles _below twice
    for k in range(n_loops):
        longest = 0.0
        for i in range(m):
            ax, ay, bx, by = xs[P[k, i]], ys[P[k, i]], xs[P[k + 1, i]], ys[P[k + 1, i]]
            x0[i], y0[i], x1[i], y1[i] = ax, ay, bx, by
            length[i] = np.sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay))
            longest = max(longest, length[i])
            lox[i], hix[i] = min(ax, bx), max(ax, bx)
            loy[i], hiy[i] = min(ay, by), max(ay, by)
        for a in range(1, m):  # insertion sort by start x, from the last loop's order
            x = order[a]
            b = a - 1
            while b >= 0 and x0[order[b]] > x0[x]:
                order[b + 1] = order[b]
                b -= 1
            order[b + 1] = x
        for a in range(m):
            ia = order[a]
            far = limit + length[ia] + longest + 1e-9
            for c in range(a + 1, m):
                ja = order[c]
                if x0[ja] - x0[ia] >= far:
                    break
                i, j = min(ia, ja), max(ia, ja)
                dx = x0[j] - x0[i]
                dy = y0[j] - y0[i]
                d2 = dx * dx + dy * dy
                if d2 < upper2 and k < gone[i] and k < gone[j]:
                    upper2 = d2
                    limit = max(np.sqrt(upper2), threshold) + touch
                    box2 = (limit + 1e-9) * (limit + 1e-9)
                    far = limit + length[ia] + longest + 1e-9
                reach = limit + length[i] + length[j] + 1e-9
                if d2 >= reach * reach:
                    continue
                gx = max(lox[j] - hix[i], lox[i] - hix[j], 0.0)
                gy = max(loy[j] - hiy[i], loy[i] - hiy[j], 0.0)
                if gx * gx + gy * gy >= box2:
                    continue
                bound = segments.segment_distance(x0[i], y0[i], x1[i], y1[i], x0[j], y0[j],
                                                  x1[j], y1[j])
                if bound < limit:
                    if n == ks.shape[0]:
                        ks, ps, bs = _grown(ks, ps, bs)
                    ks[n] = k
                    ps[n] = i * m - (i * (i + 1)) // 2 + (j - i - 1)
                    bs[n] = bound
                    n += 1
    return _below(ks, ps, bs, n, limit)


@njit(cache=True)
def _below(ks, ps, bs, n, limit):
    """The first n candidates (loop, pair, bound) whose bound is below ``limit``, in order."""
    keep = 0
    for q in range(n):
        if bs[q] < limit:
            ks[keep] = ks[q]
            ps[keep] = ps[q]
            bs[keep] = bs[q]
            keep += 1
    return ks[:keep].copy(), ps[:keep].copy(), bs[:keep].copy()


@njit(cache=True)
def _grown(ks, ps, bs):
    """(ks, ps, bs) twice as long, their contents kept (element loops: a slice assignment
    compiles numba's broadcasting)."""
    n = ks.shape[0]
    ks2 = np.empty(2 * n, np.int64)
    ps2 = np.empty(2 * n, np.int64)
    bs2 = np.empty(2 * n, np.float64)
    for q in range(n):
        ks2[q] = ks[q]
        ps2[q] = ps[q]
        bs2[q] = bs[q]
    return ks2, ps2, bs2


@njit(cache=True)
def _binned_pairs(xs, ys, P, threshold, touch, gone):
    """candidate_pairs for many robots.

    Robots are binned per loop in cells of side 3 a_max + threshold + 1 (a_max: the longest
    move), so only pairs in the same or adjacent cells are examined; when a run has no such
    pair at all, every pair is (the attained distance must then come from far apart).  One
    pass: a loop's pairs are kept under the limit of the attained distance so far (never
    below the final one), and cut to the final limit at the end."""
    n_loops, m = P.shape[0] - 1, P.shape[1]
    amax = 0.0
    for k in range(n_loops):
        for i in range(m):
            d = np.hypot(xs[P[k + 1, i]] - xs[P[k, i]], ys[P[k + 1, i]] - ys[P[k, i]])
            if d > amax:
                amax = d
    cs = 3.0 * amax + threshold + 1.0
    cx = np.empty(m, np.int64)
    cy = np.empty(m, np.int64)
    order = np.empty(m, np.int64)
    npairs = m * (m - 1) // 2
    pi = np.empty(npairs, np.int64)
    pj = np.empty(npairs, np.int64)
    length = np.empty(m)
    ks = np.empty(1024, np.int64)
    ps = np.empty(1024, np.int64)
    bs = np.empty(1024, np.float64)
    n = np.int64(0)  # not 0: a Literal[int](0) argument compiles _collect twice
    upper2 = np.inf
    for k in range(n_loops):
        _cells(xs, ys, P, k, m, cs, cx, cy, order)
        c = _near_pairs(k, m, cx, cy, order, pi, pj)
        upper2 = _attained2(xs, ys, P, k, c, pi, pj, gone, upper2)
        _lengths(xs, ys, P, k, m, length)
        limit = max(np.sqrt(upper2), threshold) + touch
        ks, ps, bs, n = _collect(xs, ys, P, k, m, c, pi, pj, limit, length, ks, ps, bs, n)
    upper = np.sqrt(upper2)
    if not (upper + 2.0 * amax + touch + 1e-9 < cs):  # far apart: every pair is a candidate
        c = np.int64(0)
        for i in range(m):
            for j in range(i + 1, m):
                pi[c] = i
                pj[c] = j
                c += 1
        for k in range(n_loops):
            upper2 = _attained2(xs, ys, P, k, c, pi, pj, gone, upper2)
        upper = np.sqrt(upper2)
        limit = max(upper, threshold) + touch
        n = np.int64(0)
        for k in range(n_loops):
            _lengths(xs, ys, P, k, m, length)
            ks, ps, bs, n = _collect(xs, ys, P, k, m, c, pi, pj, limit, length, ks, ps, bs, n)
    limit = max(upper, threshold) + touch
    return _below(ks, ps, bs, n, limit)


@njit(cache=True)
def _order(b, key):
    """The indices sorted by (b, key) (np.lexsort((key, b)); ``key`` unique): a bottom-up
    merge sort (numba's own argsort kinds cost seconds to compile)."""
    n = b.shape[0]
    src = np.arange(n)
    dst = np.empty(n, np.int64)
    width = 1
    while width < n:
        for lo in range(0, n, 2 * width):
            mid = min(lo + width, n)
            hi = min(lo + 2 * width, n)
            x, y, o = lo, mid, lo
            while x < mid and y < hi:
                p, q = src[x], src[y]
                if b[q] < b[p] or (b[q] == b[p] and key[q] < key[p]):
                    dst[o] = q
                    y += 1
                else:
                    dst[o] = p
                    x += 1
                o += 1
            while x < mid:
                dst[o] = src[x]
                x += 1
                o += 1
            while y < hi:
                dst[o] = src[y]
                y += 1
                o += 1
        src, dst = dst, src
        width *= 2
    return src


@njit(cache=True)
def nb_clearance_scan(ks, ps, bs, xs, ys, P, t_rot, t_trans, gone, t_c, v_max, acc,
                      threshold, touch):
    """algorithm/clearance.clearance on the candidates of :func:`candidate_pairs`, compiled,
    without sorting them all.  The scan (segments.scan_pairs) takes the present candidates
    (k < gone[i], gone[j]) in increasing (bound, loop, pair) and stops at the first whose bound
    is not below max(best, threshold) - touch.  The first one, c0, is always examined, and its
    closest approach d0 bounds the best from above; so every candidate examined is c0 or has
    a bound below max(d0, threshold) - touch, and those come before all others in that order.
    :func:`_scan` on them alone examines the same candidates in the same order (on a lattice
    most candidates tie at one or two bounds, and this is often c0 alone)."""
    ii, jj = _pair_tables(P.shape[1])
    first = -1
    for q in range(ks.shape[0]):
        if ks[q] < gone[ii[ps[q]]] and ks[q] < gone[jj[ps[q]]]:
            if first < 0 or bs[q] < bs[first] or (bs[q] == bs[first] and (
                    ks[q] < ks[first] or (ks[q] == ks[first] and ps[q] < ps[first]))):
                first = q
    if first < 0:
        return np.inf, -1, -1, -1, 0.0, 0
    k = ks[first]
    i = ii[ps[first]]
    j = jj[ps[first]]
    d0 = segments.closest_approach(xs[P[k, i]], ys[P[k, i]], xs[P[k + 1, i]], ys[P[k + 1, i]],
                                   t_c + t_rot[k, i], xs[P[k, j]], ys[P[k, j]], xs[P[k + 1, j]],
                                   ys[P[k + 1, j]], t_c + t_rot[k, j], v_max, acc,
                                   _duration(t_rot, t_trans, k, t_c), touch)[0]
    cut = max(d0, threshold) - touch
    keep = np.zeros(ks.shape[0], np.bool_)
    for q in range(ks.shape[0]):
        if q == first or (bs[q] < cut and ks[q] < gone[ii[ps[q]]] and ks[q] < gone[jj[ps[q]]]):
            keep[q] = True
    return _scan(ks, ps, bs, keep, ii, jj, xs, ys, P, t_rot, t_trans, t_c, v_max, acc,
                 threshold, touch)


@njit(cache=True)
def _pair_tables(m):
    """(ii, jj): robots i < j of every pair of m robots, by triu index."""
    npairs = m * (m - 1) // 2
    ii = np.empty(npairs, np.int64)
    jj = np.empty(npairs, np.int64)
    c = 0
    for i in range(m):
        for j in range(i + 1, m):
            ii[c] = i
            jj[c] = j
            c += 1
    return ii, jj


@njit(cache=True)
def _duration(t_rot, t_trans, k, t_c):
    """Loop k's duration: t_c + the slowest robot's rotation and translation."""
    longest = -np.inf
    for i in range(t_rot.shape[1]):
        t = t_rot[k, i] + t_trans[k, i]
        if t > longest:
            longest = t
    return t_c + longest


@njit(cache=True)
def _scan(ks, ps, bs, keep, ii, jj, xs, ys, P, t_rot, t_trans, t_c, v_max, acc, threshold,
          touch):
    """The scan on the candidates ``keep`` marks (pair p: robots ii[p] < jj[p]): the loops
    with candidates renumbered in increasing order (np.unique), ordered by (bound, loop,
    pair) (np.lexsort), then
    segments.scan_pairs on those loops' starts, ends, translation starts (t_c + t_rot) and
    durations (t_c + the slowest move).  Returns scan_pairs' tuple with the loop's own
    number."""
    m = P.shape[1]
    npairs = ii.shape[0]
    ns = 0
    for q in range(ks.shape[0]):
        if keep[q]:
            ns += 1
    sel = np.empty(ns, np.int64)
    ns = 0
    for q in range(ks.shape[0]):
        if keep[q]:
            sel[ns] = q
            ns += 1
    n_loops = P.shape[0] - 1
    local = np.full(n_loops, -1, np.int64)
    for q in range(ns):
        local[ks[sel[q]]] = 0
    loops = np.empty(n_loops, np.int64)
    nl = 0
    for k in range(n_loops):
        if local[k] == 0:
            local[k] = nl
            loops[nl] = k
            nl += 1
    kk = np.empty(ns, np.int64)
    pp = np.empty(ns, np.int64)
    bb = np.empty(ns, np.float64)
    key = np.empty(ns, np.int64)
    for q in range(ns):
        kk[q] = local[ks[sel[q]]]
        pp[q] = ps[sel[q]]
        bb[q] = bs[sel[q]]
        key[q] = kk[q] * npairs + pp[q]
    order = _order(bb, key)
    sx = np.empty((nl, m))
    sy = np.empty((nl, m))
    ex = np.empty((nl, m))
    ey = np.empty((nl, m))
    t0 = np.empty((nl, m))
    durations = np.empty(nl)
    for a in range(nl):
        k = loops[a]
        for i in range(m):
            sx[a, i] = xs[P[k, i]]
            sy[a, i] = ys[P[k, i]]
            ex[a, i] = xs[P[k + 1, i]]
            ey[a, i] = ys[P[k + 1, i]]
            t0[a, i] = t_c + t_rot[k, i]
        durations[a] = _duration(t_rot, t_trans, k, t_c)
    best, k, i, j, tau, overlaps = segments.scan_pairs(order, kk, pp, bb, ii, jj, sx, sy, ex,
                                                       ey, t0, durations, v_max, acc,
                                                       threshold, touch)
    return best, (loops[k] if k >= 0 else -1), i, j, tau, overlaps
