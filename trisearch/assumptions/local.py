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
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from trisearch.assumptions.geometry import polygons_of

__all__ = ["LocalCovers"]

#: Polygons with at most this many holes are asked whole (the parts do not pay off).
_FEW_HOLES = 64


class LocalCovers:
    """``covers(lines)`` == ``shapely.covers(fs, lines)``, asked of the shells and the nearby
    holes of ``fs`` one by one (see the module's text)."""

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
