"""The candidate pairs of :func:`trisearch.algorithm.clearance.clearance`, compiled.

For every loop and pair of robots the exact distance between their two swept segments bounds
their distance at every instant; only pairs whose bound is below the larger of 2 r_rob and an
attained distance (every pair at every loop start) can matter.  This is the numpy prefilter of
clearance.py as a numba loop that first rejects a pair by its start distance minus both move
lengths, so that runs of 100 robots and 10^5 loops stay cheap.  The segment distance and the
exact closest approach of the candidates are :mod:`trisearch.segments`' (one home, the same code
as the reference's, compiled here: ``nb_scan_pairs``).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numba.extending import register_jitable

from trisearch import segments

__all__ = ["candidate_pairs", "nb_scan_pairs"]

for _f in segments.JITABLE:  # the same code, compiled where a kernel function calls it
    register_jitable(_f)

#: segments.scan_pairs compiled: the clearance scan of both engines (algorithm/clearance.py)
nb_scan_pairs = njit(cache=True)(segments.scan_pairs)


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
def candidate_pairs(xs, ys, P, threshold, touch, gone):
    """(loops, pair indices in triu order, bounds) of the pairs worth an exact look, for
    the moves from P[k] to P[k + 1] (vertex ids; coordinates xs, ys); robot i is present in
    the loops k < gone[i] (a vanished robot's left-behind position bounds nothing, as in
    clearance.candidate_pairs).

    Robots are binned per loop in cells of side 3 a_max + threshold + 1 (a_max: the longest
    move), so only pairs in the same or adjacent cells are examined; when a run has no such
    pair at all, every pair is (the attained distance must then come from far apart)."""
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
    upper2 = np.inf
    for k in range(n_loops):
        _cells(xs, ys, P, k, m, cs, cx, cy, order)
        c = _near_pairs(k, m, cx, cy, order, pi, pj)
        for q in range(c):
            if k >= gone[pi[q]] or k >= gone[pj[q]]:
                continue
            dx = xs[P[k, pj[q]]] - xs[P[k, pi[q]]]
            dy = ys[P[k, pj[q]]] - ys[P[k, pi[q]]]
            d2 = dx * dx + dy * dy
            if d2 < upper2:
                upper2 = d2
    upper = np.sqrt(upper2)
    full = not (upper + 2.0 * amax + touch + 1e-9 < cs)  # else every candidate is near
    if full:
        for k in range(n_loops):
            for i in range(m):
                for j in range(i + 1, m):
                    if k >= gone[i] or k >= gone[j]:
                        continue
                    dx = xs[P[k, j]] - xs[P[k, i]]
                    dy = ys[P[k, j]] - ys[P[k, i]]
                    d2 = dx * dx + dy * dy
                    if d2 < upper2:
                        upper2 = d2
        upper = np.sqrt(upper2)
    limit = max(upper, threshold) + touch
    cap = 1024
    ks = np.empty(cap, np.int64)
    ps = np.empty(cap, np.int64)
    bs = np.empty(cap, np.float64)
    n = 0
    length = np.empty(m)
    for k in range(n_loops):
        for i in range(m):
            length[i] = np.hypot(xs[P[k + 1, i]] - xs[P[k, i]], ys[P[k + 1, i]] - ys[P[k, i]])
        if full:
            c = 0
            for i in range(m):
                for j in range(i + 1, m):
                    pi[c] = i
                    pj[c] = j
                    c += 1
        else:
            _cells(xs, ys, P, k, m, cs, cx, cy, order)
            c = _near_pairs(k, m, cx, cy, order, pi, pj)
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
                if n == cap:
                    cap *= 2
                    ks2 = np.empty(cap, np.int64)
                    ps2 = np.empty(cap, np.int64)
                    bs2 = np.empty(cap, np.float64)
                    ks2[:n] = ks[:n]
                    ps2[:n] = ps[:n]
                    bs2[:n] = bs[:n]
                    ks, ps, bs = ks2, ps2, bs2
                ks[n] = k
                ps[n] = i * m - (i * (i + 1)) // 2 + (j - i - 1)
                bs[n] = b
                n += 1
    return ks[:n].copy(), ps[:n].copy(), bs[:n].copy()
