"""Distances of segments and of robots moving along them: the one home of both (§3.3).

* :func:`segment_distance`: the exact Euclidean distance between two segments (0 when they
  cross), a lower bound of two robots' distance while each moves on its segment; used by
  ``verify/continuous.py`` and the kernel's clearance prefilter (``kernel/_clearance.py``).
* :func:`closest_approach`: the exact closest approach of two robots in one loop.  §3.3 moves
  every robot at once: after t_c it rotates in place, then translates along its edge with a
  trapezoidal (or triangular) profile, then waits, so its centre is piecewise polynomial of
  degree <= 2 along a straight segment (:func:`pieces`).  On every interval between the two
  robots' breakpoints the squared distance is a quartic; its minimum is at an end of the
  interval or at a sign change of its cubic derivative, which is found by bisection on the
  cubic's monotone stretches (split at the real roots of its quadratic derivative).
* :func:`scan_pairs`: the clearance scan of ``algorithm/clearance.clearance`` over candidate
  pair-loops in increasing order of their bound (the closest approach and the overlaps).

Every function here is plain Python on floats and integers with only ``+ - * /``, ``sqrt``
and comparisons (no ``hypot``: CPython's and the C library's differ in the last bit), and
calls only functions of this module (and ``np.empty``), so that the very same code runs
interpreted (the reference engine) and compiled by numba (the kernel registers
:data:`JITABLE`, ``kernel/_clearance.py``): both compute the same floats in the same order,
which keeps the kernel's summary equal to the reference's bit for bit.  No lists, sorts or
tuple comparisons: they would cost numba seconds to compile.  No numba import here.
"""


from __future__ import annotations

import math

import numpy as np

__all__ = ["JITABLE", "closest_approach", "pieces", "point_segment_distance", "scan_pairs",
           "segment_distance"]

_BISECTIONS = 200  # more than enough: a double's interval stops halving after ~1100 at worst


def point_segment_distance(px: float, py: float, ax: float, ay: float, bx: float,
                           by: float) -> float:
    """Distance from the point (px, py) to the segment (ax, ay)-(bx, by)."""
    dx = bx - ax
    dy = by - ay
    L2 = dx * dx + dy * dy
    t = 0.0
    if L2 > 0:
        t = ((px - ax) * dx + (py - ay) * dy) / L2
        t = min(1.0, max(0.0, t))
    rx = px - ax - t * dx
    ry = py - ay - t * dy
    return math.sqrt(rx * rx + ry * ry)


def _cross(ox: float, oy: float, ax: float, ay: float, bx: float, by: float) -> float:
    return (ax - ox) * (by - oy) - (ay - oy) * (bx - ox)


def segment_distance(a0x: float, a0y: float, a1x: float, a1y: float, b0x: float, b0y: float,
                     b1x: float, b1y: float) -> float:
    """Exact Euclidean distance between segments a0a1 and b0b1 (0 when they cross)."""
    d1 = _cross(b0x, b0y, b1x, b1y, a0x, a0y)
    d2 = _cross(b0x, b0y, b1x, b1y, a1x, a1y)
    d3 = _cross(a0x, a0y, a1x, a1y, b0x, b0y)
    d4 = _cross(a0x, a0y, a1x, a1y, b1x, b1y)
    if ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0)) and d1 != 0 and d2 != 0 \
            and d3 != 0 and d4 != 0:
        return 0.0
    return min(min(point_segment_distance(a0x, a0y, b0x, b0y, b1x, b1y),
                   point_segment_distance(a1x, a1y, b0x, b0y, b1x, b1y)),
               min(point_segment_distance(b0x, b0y, a0x, a0y, a1x, a1y),
                   point_segment_distance(b1x, b1y, a0x, a0y, a1x, a1y)))


def pieces(t0: float, length: float, v_max: float, acc: float
           ) -> tuple[int, tuple[tuple[float, float, float, float, float], ...]]:
    """Arc length s(tau) of one translation starting at loop time ``t0``: (count, three
    pieces ``(tau_a, tau_b, s0, s1, s2)``, the unused ones zero) with ``s = s0 + s1 u + s2 u^2``,
    ``u = tau - tau_a`` (before the first piece s = 0, after the last s = length)."""
    zero = (0.0, 0.0, 0.0, 0.0, 0.0)
    if length <= 0.0:
        return 0, (zero, zero, zero)
    if length >= v_max * v_max / acc:  # trapezoidal
        t1 = v_max / acc
        total = length / v_max + t1
        d1 = 0.5 * acc * t1 * t1
        return 3, ((t0, t0 + t1, 0.0, 0.0, 0.5 * acc),
                   (t0 + t1, t0 + total - t1, d1, v_max, 0.0),
                   (t0 + total - t1, t0 + total, length - d1, v_max, -0.5 * acc))
    half = math.sqrt(length / acc)
    return 2, ((t0, t0 + half, 0.0, 0.0, 0.5 * acc),
               (t0 + half, t0 + 2.0 * half, 0.5 * acc * half * half, acc * half, -0.5 * acc),
               zero)


def _coefficients(n: int, ps: tuple, length: float, tau: float) -> tuple[float, float, float]:
    """(s0, s1, s2) of s in powers of (t - tau) on the piece that contains [tau, next break)."""
    if n == 0 or tau < ps[0][0]:
        return 0.0, 0.0, 0.0
    for q in range(n):
        a, b, s0, s1, s2 = ps[q]
        if a <= tau < b:
            u = tau - a
            return s0 + s1 * u + s2 * u * u, s1 + 2.0 * s2 * u, s2
    return length, 0.0, 0.0


def _cubic(a: float, b: float, c: float, d: float, w: float) -> float:
    return ((a * w + b) * w + c) * w + d


def _bisect(a: float, b: float, c: float, d: float, lo: float, hi: float) -> float:
    """A root of the cubic on [lo, hi], where it changes sign, to the last bit."""
    glo = _cubic(a, b, c, d, lo)
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        g = _cubic(a, b, c, d, mid)
        if g == 0.0:
            return mid
        if (g < 0.0) == (glo < 0.0):
            lo, glo = mid, g
        else:
            hi = mid
    return lo if abs(glo) <= abs(_cubic(a, b, c, d, hi)) else hi


def _turning_points(a: float, b: float, c: float) -> tuple[float, float]:
    """The real roots (r1 <= r2) of the cubic's derivative 3a w^2 + 2b w + c, both -1 when
    there are none (-1 lies outside every interval (0, h))."""
    qa, qb = 3.0 * a, 2.0 * b
    if qa == 0.0:
        if qb != 0.0:
            r = -c / qb
            return r, r
        return -1.0, -1.0
    disc = qb * qb - 4.0 * qa * c
    if disc < 0.0:
        return -1.0, -1.0
    root = math.sqrt(disc)
    q = -0.5 * (qb + root) if qb >= 0.0 else -0.5 * (qb - root)
    if q == 0.0:
        return 0.0, 0.0
    r1, r2 = q / qa, c / q
    return (r1, r2) if r1 <= r2 else (r2, r1)


def _sign_change(a: float, b: float, c: float, d: float, lo: float, hi: float,
                 h: float) -> float:
    """The point of (lo, hi) clipped to [0, h] where the cubic changes sign (or is 0 at lo
    > 0), else -1."""
    lo = max(lo, 0.0)
    hi = min(hi, h)
    if not lo < hi:
        return -1.0
    glo = _cubic(a, b, c, d, lo)
    ghi = _cubic(a, b, c, d, hi)
    if glo == 0.0 and lo > 0.0:
        return lo
    if glo != 0.0 and ghi != 0.0 and (glo < 0.0) != (ghi < 0.0):
        return _bisect(a, b, c, d, lo, hi)
    return -1.0


def _stationary(a: float, b: float, c: float, d: float, h: float
                ) -> tuple[float, float, float]:
    """The points of (0, h) where the cubic a w^3 + b w^2 + c w + d changes sign (or is 0 at
    a turning point), in increasing order, on its monotone stretches (0, r1), (r1, r2),
    (r2, h) split at its turning points; -1 for none."""
    r1, r2 = _turning_points(a, b, c)
    r1 = min(max(r1, 0.0), h)
    r2 = min(max(r2, 0.0), h)
    return (_sign_change(a, b, c, d, 0.0, r1, h), _sign_change(a, b, c, d, r1, r2, h),
            _sign_change(a, b, c, d, r2, h, h))


def _next_cut(lo: float, duration: float, n_i: int, p_i: tuple, n_j: int, p_j: tuple
              ) -> float:
    """The smallest breakpoint of either robot's pieces (or ``duration``) after ``lo``."""
    hi = duration
    for q in range(n_i):
        for t in (p_i[q][0], p_i[q][1]):
            if lo < t < hi:
                hi = t
    for q in range(n_j):
        for t in (p_j[q][0], p_j[q][1]):
            if lo < t < hi:
                hi = t
    return hi


def _closer(w: float, lo: float, dpx: float, dpy: float, dqx: float, dqy: float, drx: float,
            dry: float, best: float, when: float, touch: float) -> tuple[float, float]:
    """(best, when) after the candidate instant lo + w: near-equal distances (within
    ``touch``) keep the earlier instant."""
    gx = dpx + dqx * w + drx * w * w
    gy = dpy + dqy * w + dry * w * w
    dist = math.sqrt(gx * gx + gy * gy)
    if dist < best - touch:
        return dist, lo + w
    if dist < best:
        return dist, when
    return best, when


def closest_approach(ax: float, ay: float, bx: float, by: float, t0_i: float, cx: float,
                     cy: float, dx: float, dy: float, t0_j: float, v_max: float, acc: float,
                     duration: float, touch: float) -> tuple[float, float]:
    """Exact closest approach (distance, loop time) of robot i moving a -> b and robot j
    moving c -> d in one loop (module doc): ``t0`` is when each one's translation begins
    (t_c + t_rot), ``duration`` the loop's; near-equal distances (within ``touch``): the
    earliest instant is kept."""
    ex, ey = bx - ax, by - ay
    fx, fy = dx - cx, dy - cy
    len_i = math.sqrt(ex * ex + ey * ey)
    len_j = math.sqrt(fx * fx + fy * fy)
    ux, uy = (ex / len_i, ey / len_i) if len_i > 0 else (0.0, 0.0)
    vx, vy = (fx / len_j, fy / len_j) if len_j > 0 else (0.0, 0.0)
    n_i, p_i = pieces(t0_i, len_i, v_max, acc)
    n_j, p_j = pieces(t0_j, len_j, v_max, acc)
    best, when = math.inf, 0.0
    lo = 0.0
    while lo < duration:  # the intervals between the sorted breakpoints in [0, duration]
        hi = _next_cut(lo, duration, n_i, p_i, n_j, p_j)
        i0, i1, i2 = _coefficients(n_i, p_i, len_i, lo)
        j0, j1, j2 = _coefficients(n_j, p_j, len_j, lo)
        dpx = (ax + i0 * ux) - (cx + j0 * vx)
        dpy = (ay + i0 * uy) - (cy + j0 * vy)
        dqx, dqy = i1 * ux - j1 * vx, i1 * uy - j1 * vy
        drx, dry = i2 * ux - j2 * vx, i2 * uy - j2 * vy
        # d/dw |dp + dq w + dr w^2|^2 / 2, a cubic in w = t - lo
        a3 = 2.0 * (drx * drx + dry * dry)
        a2 = 3.0 * (dqx * drx + dqy * dry)
        a1 = (dqx * dqx + dqy * dqy) + 2.0 * (dpx * drx + dpy * dry)
        a0 = dpx * dqx + dpy * dqy
        h = hi - lo
        best, when = _closer(0.0, lo, dpx, dpy, dqx, dqy, drx, dry, best, when, touch)
        if abs(a3) > 1e-15 or abs(a2) > 1e-15 or abs(a1) > 1e-15:
            for w in _stationary(a3, a2, a1, a0, h):
                if w > 0.0:
                    best, when = _closer(w, lo, dpx, dpy, dqx, dqy, drx, dry, best, when,
                                         touch)
        best, when = _closer(h, lo, dpx, dpy, dqx, dqy, drx, dry, best, when, touch)
        lo = hi
    return best, when


def _earlier(k: int, i: int, j: int, k2: int, i2: int, j2: int) -> bool:
    """(k, i, j) < (k2, i2, j2)."""
    return k < k2 or (k == k2 and (i < i2 or (i == i2 and j < j2)))


def scan_pairs(order: np.ndarray, ks: np.ndarray, ps: np.ndarray, bs: np.ndarray,
               ii: np.ndarray, jj: np.ndarray, sx: np.ndarray, sy: np.ndarray,
               ex: np.ndarray, ey: np.ndarray, t0: np.ndarray, durations: np.ndarray,
               v_max: float, acc: float, threshold: float, touch: float
               ) -> tuple[float, int, int, int, float, int]:
    """The clearance scan (``algorithm/clearance.clearance``): the candidate pair-loops
    ``(ks, ps, bs)`` (loop, pair index into ``ii``/``jj``, bound) in the given ``order`` of
    increasing bound, until no bound can beat the best distance or the overlap threshold.
    ``sx, sy, ex, ey, t0`` are (loops, robots) arrays (start, end, translation start),
    ``durations`` per loop.  Returns (min distance, loop, robot i, robot j, time in loop,
    overlaps); near-equal minima: the first (loop, robot pair)."""
    best = math.inf
    overlaps = 0
    seen_d = np.empty(len(order))
    seen_tau = np.empty(len(order))
    seen = np.empty(len(order), np.int64)  # the candidate examined
    n_seen = 0
    for n in order:
        k, p, bound = ks[n], ps[n], bs[n]
        if bound >= best - touch and bound >= threshold - touch:
            break
        i, j = ii[p], jj[p]
        d, tau = closest_approach(sx[k, i], sy[k, i], ex[k, i], ey[k, i], t0[k, i],
                                  sx[k, j], sy[k, j], ex[k, j], ey[k, j], t0[k, j],
                                  v_max, acc, durations[k], touch)
        if d < threshold - touch:
            overlaps += 1
        best = min(best, d)
        seen_d[n_seen] = d
        seen_tau[n_seen] = tau
        seen[n_seen] = n
        n_seen += 1
    pick = -1
    for q in range(n_seen):
        if seen_d[q] <= best + touch:
            c, a = seen[q], seen[pick]
            if pick < 0 or _earlier(ks[c], ii[ps[c]], jj[ps[c]], ks[a], ii[ps[a]], jj[ps[a]]):
                pick = q
    if pick < 0:
        return math.inf, -1, -1, -1, 0.0, overlaps
    c = seen[pick]
    return best, ks[c], ii[ps[c]], jj[ps[c]], seen_tau[pick], overlaps


#: every function above, for ``numba.extending.register_jitable`` (kernel/_clearance.py)
JITABLE = (point_segment_distance, _cross, segment_distance, pieces, _coefficients, _cubic,
           _bisect, _turning_points, _sign_change, _stationary, _next_cut, _closer,
           closest_approach, _earlier, scan_pairs)
