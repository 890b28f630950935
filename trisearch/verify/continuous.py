"""Collision-freedom in continuous time: the smallest distance between robot centres.

Within a loop every robot is still during t_c and its rotation, then translates along one edge
with a trapezoidal (or triangular) velocity profile (§3.3, :mod:`trisearch.algorithm.motion`),
so robot i is always on the segment from its start to its end vertex.

For each loop and pair of robots we first take the exact distance between their two segments:
a lower bound of their distance at every instant.  Pairs whose segments are at least
``threshold`` apart are done.  The others are sampled at instants at most ``dt`` apart (and at
the loop's start and end); since a robot moves at most ``v_max * dt / 2`` from the nearest
sample, the true minimum is at least ``d_s - v_max * dt``.  :func:`min_separation` returns the
smallest certified lower bound over the run, and where it happened.  A pair is not sampled
when its segment distance less ``v_max * dt`` cannot beat the smallest bound found so far
(no sample of it could), which changes nothing in the result but its cost.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from trisearch.algorithm.loop import RunResult
from trisearch.maps.model import Point2
from trisearch.segments import segment_distance as _segment_distance

__all__ = ["Separation", "min_separation", "segment_distance"]


@dataclass(frozen=True)
class Separation:
    """The closest approach of any two robots over a run."""

    lower_bound: float  # certified smallest distance between centres (m)
    sampled: float  # the sampled (or exact segment) distance it came from
    loop: int  # loop where it happened (-1: fewer than two robots)
    time_in_loop: float
    robots: tuple[int, int]
    dt: float


def segment_distance(a0: Point2, a1: Point2, b0: Point2, b1: Point2) -> float:
    """Exact Euclidean distance between segments a0a1 and b0b1 (0 when they cross):
    :func:`trisearch.segments.segment_distance`."""
    return _segment_distance(a0[0], a0[1], a1[0], a1[1], b0[0], b0[1], b1[0], b1[1])


def min_separation(result: RunResult, *, threshold: float | None = None,
                   dt: float = 0.01) -> Separation:
    """Smallest certified distance between two robot centres over the run (module doc).

    ``threshold`` (default ``2 r_rob + a``) decides which pairs are sampled.
    """
    m = result.robots
    if m < 2:
        return Separation(math.inf, math.inf, -1, 0.0, (-1, -1), dt)
    p = result.params
    thr = 2 * p.r_rob + p.a if threshold is None else threshold
    best = Separation(math.inf, math.inf, -1, 0.0, (-1, -1), dt)
    for rec in result.records:
        if rec.stop is not None or not rec.moves:
            continue
        mv = rec.moves
        gone = {i for i, mode in getattr(rec, "failed", ()) if mode == "vanish"}
        for i in range(m):
            if i in gone:
                continue
            for j in range(i + 1, m):
                if j in gone:
                    continue
                seg = segment_distance(mv[i].start, mv[i].end, mv[j].start, mv[j].end)
                if seg >= thr:
                    if seg < best.lower_bound:
                        best = Separation(seg, seg, rec.loop, 0.0, (i, j), dt)
                    continue
                if seg - p.v_max * dt >= best.lower_bound:
                    continue  # every sample's bound is >= seg - v_max dt: cannot improve
                moving = max(mv[i].duration, mv[j].duration)
                n = max(2, int(math.ceil(moving / dt)) + 1)
                for k in range(n):
                    t = moving * k / (n - 1)
                    xi, yi, _ = mv[i].pose(t)
                    xj, yj, _ = mv[j].pose(t)
                    d = math.hypot(xi - xj, yi - yj)
                    lb = d - p.v_max * dt
                    if lb < best.lower_bound:
                        best = Separation(lb, d, rec.loop, p.t_c + t, (i, j), dt)
    return best
