"""Continuous-time clearance: the closest approach of two robot centres, from the motion profiles.

§3.3 moves every robot at once: after t_c (choose) robot i rotates in place for t_rot,i, then
translates along its edge with a trapezoidal (or triangular) profile for t_trans,i, then waits.
On one loop's time axis its centre is therefore piecewise polynomial of degree <= 2 along a
straight segment (:func:`translation_pieces`).  For two robots, on every interval between their
breakpoints the squared distance is a quartic whose minimum is at an end of the interval or at a
real root of its cubic derivative: :func:`pair_min_distance` evaluates exactly those candidates
(:func:`trisearch.segments.closest_approach`, the roots by bisection to the last bit), so the
result is the true minimum (up to floating point), not a sample.

:func:`clearance` scans a run.  Only pairs whose swept segments come closer than the clearance
already found, or than 2 r_rob, can matter: the exact distance between two segments is a lower
bound at every instant (computed for all pairs at once with numpy), and the pairs are examined in
increasing order of that bound.  An *overlap* is a pair-loop in which the discs of radius r_rob
intersect: closest approach < 2 r_rob (touching, = 2 r_rob up to 1e-9, is not an overlap).  Our
motion-clearance assumption (spec "M.1", not the paper's) sqrt(3)/2 a >= 2 r_rob is what rules
overlaps out on the T grid.

Both engines (the reference and the compiled kernel) compute it from the same floats;
the scan is :func:`trisearch.segments.scan_pairs`, interpreted here and compiled by the kernel
(``kernel/_clearance.nb_clearance_scan``: the same code, the same floats).

>>> import numpy as np
>>> from trisearch.params import Params
>>> p = Params(r_rob=0.45, e=0.05, r_safe=0.5, r_st=1.5, r_so=1.5)
>>> s = np.array([[[0.0, 0.0], [0.5, 0.8660254037844386]]])   # two robots, one loop
>>> e = np.array([[[1.0, 0.0], [0.5, 0.8660254037844386]]])   # robot 0 passes under robot 1
>>> c = clearance(s, e, p)
>>> round(c.min_distance, 6), c.overlaps
(0.866025, 1)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trisearch.algorithm.motion import plan_move
from trisearch.params import Params
from trisearch.segments import closest_approach, pieces, scan_pairs

__all__ = ["Clearance", "candidate_pairs", "clearance", "move_times", "pair_min_distance",
           "translation_pieces"]

_TOUCH = 1e-9


@dataclass(frozen=True)
class Clearance:
    """Closest approach of any two robot centres over a run, and the overlapping pair-loops."""

    min_distance: float  # metres; inf with fewer than two robots or no move
    loop: int  # where it happened (-1: none)
    time_in_loop: float  # seconds from the loop's start
    robots: tuple[int, int]
    overlaps: int  # pair-loops with closest approach < 2 r_rob
    overlap_threshold: float  # 2 r_rob

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form (``min_distance_m`` is null when there is no pair)."""
        finite = math.isfinite(self.min_distance)
        return {"min_distance_m": round(self.min_distance, 9) if finite else None,
                "loop": self.loop, "time_in_loop_s": round(float(self.time_in_loop), 9),
                "robots": list(self.robots), "overlap_pair_loops": self.overlaps,
                "overlap_threshold_m": self.overlap_threshold}


def move_times(starts: np.ndarray, ends: np.ndarray, params: Params
               ) -> tuple[np.ndarray, np.ndarray]:
    """(t_rot, t_trans) of every robot in every loop, replaying headings from 0 with
    :func:`~trisearch.algorithm.motion.plan_move` (§3.3; the engines pass their own times).

    ``starts``/``ends`` are (loops, robots, 2) arrays of centre positions.
    """
    n_loops, m = starts.shape[:2]
    t_rot = np.zeros((n_loops, m))
    t_trans = np.zeros((n_loops, m))
    heading = [0.0] * m
    for k in range(n_loops):
        for i in range(m):
            mv = plan_move(tuple(starts[k, i]), tuple(ends[k, i]), heading[i], params)
            t_rot[k, i], t_trans[k, i] = mv.t_rot, mv.t_trans
            heading[i] = mv.heading1
    return t_rot, t_trans


def translation_pieces(t0: float, length: float, v_max: float, acc: float
                       ) -> list[tuple[float, float, float, float, float]]:
    """Arc length s(tau) of one translation starting at loop time ``t0``, as pieces
    ``(tau_a, tau_b, s0, s1, s2)`` with ``s = s0 + s1 u + s2 u^2``, ``u = tau - tau_a``
    (before the first piece s = 0, after the last s = length): :func:`trisearch.segments.pieces`."""
    n, ps = pieces(t0, length, v_max, acc)
    return list(ps[:n])


def pair_min_distance(start_i: np.ndarray, end_i: np.ndarray, t0_i: float,
                      start_j: np.ndarray, end_j: np.ndarray, t0_j: float,
                      params: Params, duration: float) -> tuple[float, float]:
    """Exact closest approach (distance, loop time) of two robots in one loop (module doc):
    :func:`trisearch.segments.closest_approach`.

    ``t0`` is when each robot's translation begins (t_c + t_rot); ``duration`` the loop's.
    """
    return closest_approach(float(start_i[0]), float(start_i[1]), float(end_i[0]),
                            float(end_i[1]), float(t0_i), float(start_j[0]),
                            float(start_j[1]), float(end_j[0]), float(end_j[1]), float(t0_j),
                            float(params.v_max), float(params.acc_max), float(duration),
                            _TOUCH)


def _segment_distances(s: np.ndarray, e: np.ndarray, ii: np.ndarray, jj: np.ndarray
                       ) -> np.ndarray:
    """Exact distances between segments s[ii]e[ii] and s[jj]e[jj] (vectorised)."""
    a0, a1, b0, b1 = s[:, ii], e[:, ii], s[:, jj], e[:, jj]

    def point_seg(p: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        d = q1 - q0
        L2 = np.einsum("...k,...k->...", d, d)
        t = np.where(L2 > 0, np.einsum("...k,...k->...", p - q0, d) / np.where(L2 > 0, L2, 1),
                     0.0)
        t = np.clip(t, 0.0, 1.0)
        r = p - q0 - t[..., None] * d  # as segments.point_segment_distance, to the last bit
        return np.sqrt(r[..., 0] * r[..., 0] + r[..., 1] * r[..., 1])

    def cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - \
               (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0])

    d1, d2 = cross(b0, b1, a0), cross(b0, b1, a1)
    d3, d4 = cross(a0, a1, b0), cross(a0, a1, b1)
    crossing = ((d1 > 0) != (d2 > 0)) & ((d3 > 0) != (d4 > 0)) & (d1 != 0) & (d2 != 0) \
        & (d3 != 0) & (d4 != 0)
    dist = np.minimum(np.minimum(point_seg(a0, b0, b1), point_seg(a1, b0, b1)),
                      np.minimum(point_seg(b0, a0, a1), point_seg(b1, a0, a1)))
    return np.where(crossing, 0.0, dist)


def candidate_pairs(starts: np.ndarray, ends: np.ndarray, threshold: float,
                    present: np.ndarray | None = None
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(loops, pair indices in ``np.triu_indices`` order, bounds) of the pairs whose swept
    segments come closer than max(2 r_rob, an attained distance): the only ones that can
    hold the closest approach or an overlap (module docstring).  The attained distance is
    taken over the pairs ``present`` (loops, robots) at a loop's start only: a vanished
    robot's left-behind position bounds nothing."""
    n_loops, m = starts.shape[:2]
    ii, jj = np.triu_indices(m, 1)
    step = max(1, 1_000_000 // max(1, len(ii)))
    chunks = range(0, n_loops, step)

    def attained(k0: int) -> float:
        d = np.hypot(*(starts[k0:k0 + step, ii] - starts[k0:k0 + step, jj]).T).T
        if present is not None:
            d = np.where(present[k0:k0 + step, ii] & present[k0:k0 + step, jj], d, np.inf)
        return float(np.min(d))

    # an attained distance (every present pair at every loop start) bounds the minimum
    upper = min(attained(k0) for k0 in chunks)
    limit = max(upper, threshold) + _TOUCH
    cand_k, cand_p, cand_b = [], [], []
    for k0 in chunks:
        low = _segment_distances(starts[k0:k0 + step], ends[k0:k0 + step], ii, jj)
        kk, pp = np.nonzero(low < limit)
        cand_k.append(kk + k0)
        cand_p.append(pp)
        cand_b.append(low[kk, pp])
    return tuple(np.concatenate(x) for x in (cand_k, cand_p, cand_b))  # type: ignore


def clearance(starts: np.ndarray, ends: np.ndarray, params: Params, *,
              t_rot: np.ndarray | None = None, t_trans: np.ndarray | None = None,
              candidates: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
              present: np.ndarray | None = None) -> Clearance:
    """Closest approach and overlapping pair-loops over a run (module docstring).

    ``starts``/``ends``: (loops, robots, 2) centre positions at the start and end of every
    loop that moved; ``t_rot``/``t_trans`` as :func:`move_times` gives them (computed when
    omitted).  ``candidates`` = (loops, pair indices, bounds) of :func:`candidate_pairs`, or
    the kernel's compiled twin of it.  ``present`` (loops, robots) bool leaves a robot out of
    the loops where it is False (it has vanished: :mod:`trisearch.algorithm.faults`).
    """
    starts = np.asarray(starts, float)
    ends = np.asarray(ends, float)
    threshold = 2.0 * params.r_rob
    n_loops = starts.shape[0] if starts.ndim == 3 else 0
    m = starts.shape[1] if n_loops else 0
    if m < 2 or n_loops == 0:
        return Clearance(math.inf, -1, 0.0, (-1, -1), 0, threshold)
    if t_rot is None or t_trans is None:
        t_rot, t_trans = move_times(starts, ends, params)
    durations = params.t_c + np.max(t_rot + t_trans, axis=1)
    ii, jj = np.triu_indices(m, 1)
    ks, ps, bs = candidates if candidates is not None else candidate_pairs(starts, ends,
                                                                           threshold, present)
    if present is not None:
        keep = present[ks, ii[ps]] & present[ks, jj[ps]]
        ks, ps, bs = ks[keep], ps[keep], bs[keep]
    order = np.lexsort((ps, ks, bs))
    t0 = params.t_c + np.asarray(t_rot, float)
    best, k, i, j, tau, overlaps = scan_pairs(
        order, ks, ps, bs, ii, jj, np.ascontiguousarray(starts[..., 0]),
        np.ascontiguousarray(starts[..., 1]), np.ascontiguousarray(ends[..., 0]),
        np.ascontiguousarray(ends[..., 1]), t0, durations, float(params.v_max),
        float(params.acc_max), threshold, _TOUCH)
    if k < 0:
        return Clearance(math.inf, -1, 0.0, (-1, -1), overlaps, threshold)
    return Clearance(float(best), int(k), float(tau), (int(i), int(j)), int(overlaps),
                     threshold)
