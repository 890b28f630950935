"""``shapely.covers(fs, lines)`` for many short segments, asked of the parts of ``fs``.

GEOS decides that a polygon covers a segment that touches its boundary (a chord of 2.4 ends on
the boundary at both ends) by a full topological test whose cost grows with the polygon: on a
speckled raster map (thousands of one-pixel obstacles) about 0.1 ms per segment, prepared or
not.  :class:`LocalCovers` asks it of the parts instead.  A valid polygon with shell ``S`` and
holes ``H`` is ``S`` less the interiors of its holes, so a segment lies in it iff ``S`` covers
it and it meets the interior of no hole; a hole whose bounding box misses the segment's cannot
meet it.  Each of these is one GEOS predicate on two small geometries (a segment against a
shell, or against one hole: it meets the hole's interior iff it intersects the hole without
only touching it), so the answers are GEOS's own, at a few microseconds a segment.

A segment lies in one part of a multi-part ``fs`` unless it passes through a point where two
parts touch: a segment that no single part covers but whose bounding box meets several parts'
is asked of the whole ``fs``.  ``tests/test_local_covers.py`` compares the answers with
``shapely.covers(fs, lines)`` on speckled maps.

Points likewise (:meth:`LocalCovers.contains_xy`): GEOS's prepared ``contains_xy`` counts the
crossings of a ray with every segment of ``fs`` at the point's height (about 10 microseconds a
point on the speckle map) and says "boundary" when the point lies on a segment.  A point is in
the interior of ``fs`` iff it lies on no ring and strictly inside an odd number of rings (the
parity of the crossings, ring by ring), and only the rings whose bounding boxes hold it count:
each ring is asked as a polygon of its own, ``contains_xy`` (strictly inside) and
``intersects_xy`` (inside or on it), with GEOS's exact orientation test, so the answers are the
same, bit for bit.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from trisearch.assumptions.geometry import polygons_of

__all__ = ["LocalCovers"]

#: Polygons with at most this many holes are asked whole (the parts do not pay off).
_FEW_HOLES = 64
#: Fewer points than this are asked of the whole polygon (the rings' set-up costs more).
_FEW_POINTS = 64


class LocalCovers:
    """``covers(lines)`` == ``shapely.covers(fs, lines)`` and ``contains_xy(x, y)`` ==
    ``shapely.contains_xy(fs, x, y)``, asked of the shells and the nearby holes of ``fs`` one
    by one (see the module's text)."""

    def __init__(self, fs: BaseGeometry) -> None:
        self.fs = fs
        comps = polygons_of(fs)
        self.whole = sum(len(c.interiors) for c in comps) <= _FEW_HOLES
        shapely.prepare(fs)
        if self.whole:
            return
        self.shells = shapely.polygons([c.exterior for c in comps])
        self.shells_raw = shapely.polygons([c.exterior for c in comps])  # not prepared
        self.shell_rings = shapely.linestrings([c.exterior.coords for c in comps])
        shapely.prepare(self.shells)
        shapely.prepare(self.shell_rings)
        self.shell_tree = shapely.STRtree(self.shells)
        self.holes = shapely.polygons([h for c in comps for h in c.interiors])
        self.holes_raw = shapely.polygons([h for c in comps for h in c.interiors])
        self.hole_owner = np.repeat(np.arange(len(comps)), [len(c.interiors) for c in comps])
        shapely.prepare(self.holes)
        self.hole_tree = shapely.STRtree(self.holes)
        self._boxes: list[tuple[np.ndarray, _Boxes]] | None = None

    def covers(self, lines: np.ndarray) -> np.ndarray:
        """Whether ``fs`` covers each of ``lines`` (an array of LineStrings)."""
        lines = np.asarray(lines, dtype=object)
        if self.whole or not len(lines):
            return np.asarray(shapely.covers(self.fs, lines), dtype=bool).reshape(len(lines))
        n, parts = len(lines), len(self.shells)
        li, ki = self.shell_tree.query(lines)  # by bounding box
        # a segment that meets no shell ring lies wholly inside or outside (the prepared test
        # is exact there); one that meets it is asked of the shell unprepared (GEOS's prepared
        # covers can differ from its full test where a segment passes through a vertex)
        inside = shapely.covers(self.shells[ki], lines[li])
        edge = shapely.intersects(self.shell_rings[ki], lines[li])
        inside[edge] = shapely.covers(self.shells_raw[ki[edge]], lines[li[edge]])
        lj, hj = self.hole_tree.query(lines)
        hit = shapely.intersects(self.holes[hj], lines[lj])
        hit[hit] = ~shapely.touches(self.holes_raw[hj[hit]], lines[lj[hit]])  # into it
        entered = lj[hit] * parts + self.hole_owner[hj[hit]]  # (segment, part) pairs
        ok = inside & ~np.isin(li * parts + ki, entered)
        out = np.zeros(n, dtype=bool)
        out[li[ok]] = True
        shared = np.flatnonzero(~out & (np.bincount(li, minlength=n) > 1))
        if len(shared):  # through a point where two parts touch: asked of the whole
            out[shared] = shapely.covers(self.fs, lines[shared])
        return out

    def contains_xy(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Whether each point ``(x, y)`` lies in the interior of ``fs`` (what
        ``shapely.contains_xy(fs, x, y)`` says), asked of the rings one by one (see the
        module's text)."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if self.whole or len(x) < _FEW_POINTS:
            return np.asarray(shapely.contains_xy(self.fs, x, y), dtype=bool).reshape(len(x))
        if self._boxes is None:
            self._boxes = [(rings, _Boxes(shapely.bounds(rings)))
                           for rings in (self.shells, self.holes)]
        odd = np.zeros(len(x), dtype=bool)
        on = np.zeros(len(x), dtype=bool)
        for rings, boxes in self._boxes:
            pi, ri = boxes.holding(x, y)  # a ring whose bounding box misses a point adds nothing
            inside = shapely.contains_xy(rings[ri], x[pi], y[pi])
            odd ^= np.bincount(pi[inside], minlength=len(x)) % 2 == 1
            touch = ~inside
            touch[touch] = shapely.intersects_xy(rings[ri[touch]], x[pi[touch]], y[pi[touch]])
            on[pi[touch]] = True
        return odd & ~on


class _Boxes:
    """Axis-parallel boxes (``(k, 4)`` bounds) in a uniform grid of cells, for
    :meth:`holding`: which boxes hold which points, without making GEOS points."""

    def __init__(self, bounds: np.ndarray) -> None:
        self.bounds = bounds
        lo, hi = bounds[:, :2].min(axis=0), bounds[:, 2:].max(axis=0)
        size = np.median(np.maximum(bounds[:, 2:] - bounds[:, :2], 0.0), axis=0)
        self.origin = lo
        self.cell = np.maximum(np.maximum(size, (hi - lo) / 1024.0), 1e-300)
        self.shape = self._cell(hi) + 1
        c0, c1 = self._cell(bounds[:, :2]), self._cell(bounds[:, 2:])
        nx, ny = (c1 - c0 + 1).T
        box = np.repeat(np.arange(len(bounds)), nx * ny)  # every cell of every box
        k = np.arange(len(box)) - np.repeat(np.cumsum(nx * ny) - nx * ny, nx * ny)
        cx = c0[box, 0] + k // ny[box]
        cy = c0[box, 1] + k % ny[box]
        key = cx * self.shape[1] + cy
        order = np.argsort(key, kind="stable")
        self.box = box[order]
        self.start = np.searchsorted(key[order], np.arange(self.shape[0] * self.shape[1] + 1))

    def _cell(self, xy: np.ndarray) -> np.ndarray:
        # monotone in the coordinates, so a point of a box lies in one of the box's cells
        return np.floor((xy - self.origin) / self.cell).astype(np.int64)

    def holding(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pairs ``(point index, box index)``: every box that holds the point (boundary
        included)."""
        c = self._cell(np.column_stack([x, y]))
        inside = np.all((c >= 0) & (c < self.shape), axis=1)
        key = np.where(inside, c[:, 0] * self.shape[1] + c[:, 1], 0)
        lo = self.start[key]
        cnt = np.where(inside, self.start[key + 1] - lo, 0)
        pi = np.repeat(np.arange(len(x)), cnt)
        bi = self.box[np.repeat(lo - np.cumsum(cnt) + cnt, cnt) + np.arange(int(cnt.sum()))]
        b = self.bounds[bi]
        px, py = x[pi], y[pi]
        keep = (b[:, 0] <= px) & (px <= b[:, 2]) & (b[:, 1] <= py) & (py <= b[:, 3])
        return pi[keep], bi[keep]
