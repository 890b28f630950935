"""Coverage of A_d over a run, computed exactly with shapely.

At loop k the *covered* region is ``A_d ∩ ⋃ disc(v, r_st)`` over every vertex v some robot has
stood on at loops 0..k; the *coverage fraction* is its area over the area of A_d.  It only
changes when a vertex is visited for the first time (an *event*), so a run is summarised by
its events in order, and the covered region is built by an incremental union: at each
checkpoint the discs of the events since the previous checkpoint are unioned onto it.

Discs are the polygons of the coverage certificate (:mod:`trisearch.assumptions.coverage`):
regular 64-gons *circumscribed* about the true circle, so that a run visiting every vertex of
V_a on a map whose certificate holds reaches a fraction of exactly 1.  They exceed the true
discs by at most ``r_st (1/cos(pi/64) - 1)`` (0.12 % of r_st) near the edge of the union.

Each vertex's disc is clipped to A_d once per map (:class:`DiscCache`), and discs that lie
inside A_d are not clipped at all, so many runs on one map share the geometry.

Example
-------
>>> from trisearch.maps import load_builtin
>>> from trisearch.params import Params
>>> from trisearch.algorithm import simulate
>>> m = load_builtin("paper-fig1")
>>> r = simulate(m, Params(), robots=3, situation=2, seed=0)
>>> curve = coverage_curve(r, DiscCache(m, Params(), r.grid))
>>> round(curve.fraction[-1], 6)
1.0
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from trisearch.algorithm.loop import RunResult
from trisearch.assumptions.coverage import DISC_EDGES, disc_polygons
from trisearch.grid import TriGrid, Vertex
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["DISC_EDGES", "CoverageCurve", "DiscCache", "coverage_curve", "disc_polygon",
           "first_visits", "loop_times"]

def disc_polygon(x: float, y: float, r: float) -> Polygon:
    """The DISC_EDGES-gon circumscribed about the circle of radius ``r`` at (x, y): the same
    polygon as the coverage certificate's (:func:`trisearch.assumptions.coverage.disc_polygons`)."""
    return disc_polygons(np.array([[x, y]], dtype=float), r, True)[0]


class DiscCache:
    """The disc of radius r_st around each vertex, clipped to A_d, computed once per vertex."""

    def __init__(self, search_map: SearchMap, params: Params, grid: TriGrid) -> None:
        self.free = search_map.free_space
        self.total_area = float(self.free.area)
        self.r = float(params.r_st)
        self.grid = grid
        shapely.prepare(self.free)
        self._discs: dict[Vertex, BaseGeometry] = {}

    def disc(self, v: Vertex) -> BaseGeometry:
        """``disc(v, r_st) ∩ A_d`` (the disc itself when it lies inside A_d)."""
        d = self._discs.get(v)
        if d is None:
            x, y = self.grid.point(v)
            raw = disc_polygon(x, y, self.r)
            d = raw if self.free.contains(raw) else raw.intersection(self.free)
            self._discs[v] = d
        return d

    def union(self, vertices: Sequence[Vertex]) -> BaseGeometry:
        """Union of the clipped discs of ``vertices``."""
        if not vertices:
            return Polygon()
        return shapely.union_all([self.disc(v) for v in vertices])


def first_visits(run: RunResult) -> list[tuple[int, Vertex]]:
    """``(loop, vertex)`` for each vertex the first time a robot stands on it, in order."""
    seen: set[Vertex] = set()
    out: list[tuple[int, Vertex]] = []
    for rec in run.records:
        for v in rec.positions:
            if v not in seen:
                seen.add(v)
                out.append((rec.loop, v))
    return out


def loop_times(run: RunResult) -> np.ndarray:
    """``t[k]``: seconds from the start of the search to the start of loop k (k = 0..loops)."""
    durations = [rec.duration for rec in run.records]
    return np.concatenate([[0.0], np.cumsum(durations[:-1])]) if durations else np.zeros(1)


@dataclass
class CoverageCurve:
    """The exact coverage fraction of one run at its checkpoints.

    ``loops[c]``, ``seconds[c]`` and ``fraction[c]`` are the loop, the time (start of that
    loop, s) and the covered fraction of A_d there; ``snapshots`` maps a loop to the covered
    region at that loop (for drawing the uncovered part); ``reach[q]`` is the first loop at
    which the fraction reaches q (``None`` if never).
    """

    algorithm: str
    robots: int
    seed: int | None
    total_area: float
    loops: np.ndarray
    seconds: np.ndarray
    fraction: np.ndarray
    events: int
    snapshots: dict[int, BaseGeometry] = field(default_factory=dict, repr=False)
    reach: dict[float, int | None] = field(default_factory=dict)
    reach_seconds: dict[float, float | None] = field(default_factory=dict)

    @property
    def final(self) -> float:
        """The fraction at the end of the run."""
        return float(self.fraction[-1])


def coverage_curve(run: RunResult, cache: DiscCache, *, checkpoints: int = 60,
                   moments: Sequence[float] = (), thresholds: Sequence[float] = (0.5, 0.9, 0.99,
                                                                               1.0),
                   ) -> CoverageCurve:
    """Exact coverage of ``run`` at about ``checkpoints`` moments, evenly spread over its
    first visits, plus loop 0, the end and the loops at the fractions ``moments`` of the run
    (whose covered regions are kept in ``snapshots``, with the end's).

    The first loop reaching each fraction in ``thresholds`` is found exactly by bisection over
    the first visits between two checkpoints (a fraction of 1 means "all of A_d", to 1e-9).
    """
    events = first_visits(run)
    times = loop_times(run)
    n = len(events)
    last_loop = run.loops
    snap_loops = sorted({min(last_loop, max(0, round(m * last_loop))) for m in moments}
                        | {last_loop})
    # checkpoint = a number of events e (the first e first-visits are in); take it at the
    # last loop before the next event so the curve is exact at that loop.
    ev_loops = [lp for lp, _ in events]
    cuts = {n} | {max(1, min(n, math.ceil(i * n / max(1, checkpoints))))
                  for i in range(1, checkpoints + 1)}
    # snap every cut to a loop boundary: all the first visits of a loop or none
    cuts = {int(np.searchsorted(ev_loops, ev_loops[e - 1], side="right")) for e in cuts if e}
    for lp in [0, *snap_loops]:  # events up to and including loop lp
        cuts.add(int(np.searchsorted(ev_loops, lp, side="right")))
    cuts.discard(0)
    order = sorted(cuts)
    covered: BaseGeometry = Polygon()
    done = 0
    loops: list[int] = []
    fracs: list[float] = []
    at_cut: list[tuple[int, BaseGeometry, float]] = []  # (events, covered, area)
    total = cache.total_area
    for e in order:
        if e > done:
            covered = shapely.union_all([covered, cache.union([v for _, v in events[done:e]])])
            done = e
        area = float(covered.area)
        at_cut.append((e, covered, area))
        # the covered region is this one from the loop of event e-1 to the loop before event e
        loops.append(ev_loops[e - 1])
        fracs.append(area / total)
        if e < n and ev_loops[e] - 1 > ev_loops[e - 1]:
            loops.append(ev_loops[e] - 1)
            fracs.append(area / total)
    if not loops or loops[-1] != last_loop:
        loops.append(last_loop)
        fracs.append(fracs[-1] if fracs else 0.0)
    curve = CoverageCurve(
        algorithm=run.algorithm, robots=run.robots, seed=run.seed, total_area=total,
        loops=np.asarray(loops, dtype=np.int64),
        seconds=np.asarray([times[min(lp, len(times) - 1)] for lp in loops]),
        fraction=np.asarray(fracs), events=n)
    for lp in snap_loops:
        k = int(np.searchsorted(ev_loops, lp, side="right"))
        for e, geom, _ in at_cut:
            if e == k:
                curve.snapshots[lp] = geom
                break
    for q in thresholds:
        curve.reach[q] = _reach(q, events, at_cut, cache, total)
        lp = curve.reach[q]
        curve.reach_seconds[q] = None if lp is None else float(times[min(lp, len(times) - 1)])
    return curve


def _reach(q: float, events: list[tuple[int, Vertex]],
           at_cut: list[tuple[int, BaseGeometry, float]], cache: DiscCache,
           total: float) -> int | None:
    """First loop whose covered fraction is >= q (exact), or None."""
    goal = q * total - 1e-9 * total
    prev_e, prev_geom = 0, Polygon()
    if goal <= 0:
        return events[0][0] if events else None
    for e, geom, area in at_cut:
        if area >= goal:
            lo, hi = prev_e, e  # area(lo) < goal <= area(hi)
            while hi - lo > 1:
                mid = (lo + hi) // 2
                g = shapely.union_all([prev_geom, cache.union([v for _, v in
                                                               events[prev_e:mid]])])
                if g.area >= goal:
                    hi = mid
                else:
                    lo = mid
            return events[hi - 1][0]
        prev_e, prev_geom = e, geom
    return None
