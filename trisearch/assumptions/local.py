"""``shapely.covers(fs, lines)`` for many short segments, on local copies of ``fs``.

GEOS decides that a polygon covers a segment that touches its boundary (a chord of 2.4 ends on
the boundary at both ends) by a full topological test whose cost grows with the polygon's
holes: on a speckled raster map (thousands of one-pixel obstacles) about 0.1 ms per segment,
prepared or not.  Holes that miss a segment's bounding box play no part in that test (the
segment meets none of their edges, and a ray from any point of it crosses each of them an even
number of times), so :class:`LocalCovers` asks GEOS about each group of nearby segments against
a copy of ``fs`` that keeps every shell of a component near the group and only the holes that
meet the group's bounding box: the same answers, from polygons with tens of holes instead of
thousands.  ``tests/test_local_covers.py`` compares both on speckled maps.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from trisearch.assumptions.geometry import polygons_of

__all__ = ["LocalCovers"]

#: Polygons with at most this many holes are asked whole (no copy pays off).
_FEW_HOLES = 64


class LocalCovers:
    """``covers(lines)`` == ``shapely.covers(fs, lines)``, the segments grouped by the cells of
    a square grid of side ``tile`` that hold the corners of their bounding boxes, each group
    asked of ``fs`` less the holes that miss its bounding box."""

    def __init__(self, fs: BaseGeometry, tile: float) -> None:
        self.fs = fs
        self.tile = float(tile)
        comps = polygons_of(fs)
        self.whole = sum(len(c.interiors) for c in comps) <= _FEW_HOLES or self.tile <= 0
        if self.whole:
            shapely.prepare(fs)
            return
        self.shells = [c.exterior for c in comps]
        self.shell_polys = [shapely.Polygon(s) for s in self.shells]
        shapely.prepare(self.shell_polys)
        self.shell_tree = shapely.STRtree(self.shell_polys)
        holes, owner = [], []
        for k, c in enumerate(comps):
            holes.extend(c.interiors)
            owner.extend([k] * len(c.interiors))
        self.holes = np.asarray(holes, dtype=object)
        self.hole_owner = np.asarray(owner, dtype=int)
        self.hole_tree = shapely.STRtree(shapely.polygons(self.holes))
        self._cache: dict[tuple[int, ...], BaseGeometry] = {}

    def covers(self, lines: np.ndarray) -> np.ndarray:
        """Whether ``fs`` covers each of ``lines`` (an array of LineStrings)."""
        lines = np.asarray(lines, dtype=object)
        if self.whole or not len(lines):
            return np.asarray(shapely.covers(self.fs, lines), dtype=bool).reshape(len(lines))
        bounds = shapely.bounds(lines)
        cell = np.floor(bounds / self.tile)  # the cells of both corners
        keys, group = np.unique(cell, axis=0, return_inverse=True)
        group = group.reshape(-1)
        order = np.argsort(group, kind="stable")
        cuts = np.flatnonzero(np.diff(group[order])) + 1
        out = np.zeros(len(lines), dtype=bool)
        for key, idx in zip(keys, np.split(order, cuts), strict=True):
            out[idx] = shapely.covers(self._cell_fs(key), lines[idx])
        return out

    def _cell_fs(self, key: np.ndarray) -> BaseGeometry:
        """The local copy of ``fs`` for the segments whose bounding boxes have their corners in
        cells ``key[:2]`` and ``key[2:]`` (kept: the same cells come back in later rounds)."""
        k = tuple(int(c) for c in key)
        if k not in self._cache:
            m = 0.01 * self.tile  # a margin for the rounding of bounds / tile
            box = np.array([[k[0] * self.tile - m, k[1] * self.tile - m,
                             (k[2] + 1) * self.tile + m, (k[3] + 1) * self.tile + m]])
            self._cache[k] = self._near(box)
        return self._cache[k]

    def _near(self, bounds: np.ndarray) -> BaseGeometry:
        """``fs`` near the box around ``bounds``: each component whose shell's bounding box
        meets the box, with only its holes whose bounding boxes meet it; a shell that stays
        clear of the box (and of those holes) is replaced by a rectangle around them, inside
        it."""
        x0, y0 = bounds[:, 0].min(), bounds[:, 1].min()
        x1, y1 = bounds[:, 2].max(), bounds[:, 3].max()
        box = shapely.box(x0, y0, x1, y1)
        near = np.sort(self.hole_tree.query(box))  # by bounding box: more holes do no harm
        parts = []
        for k in np.sort(self.shell_tree.query(box)):
            holes = self.holes[near[self.hole_owner[near] == k]]
            parts.append(shapely.Polygon(self._shell(int(k), holes, (x0, y0, x1, y1)),
                                         list(holes)))
        near_fs = parts[0] if len(parts) == 1 else shapely.MultiPolygon(parts)
        shapely.prepare(near_fs)
        return near_fs

    def _shell(self, k: int, holes: np.ndarray, box: tuple[float, float, float, float]
               ) -> BaseGeometry:
        """Shell ``k``, or a rectangle a tile wider than ``box`` and ``holes`` when the shell
        properly contains it (inside the shell, the rectangle bounds the same set)."""
        x0, y0, x1, y1 = box
        if len(holes):
            hx0, hy0, hx1, hy1 = shapely.total_bounds(holes)
            x0, y0, x1, y1 = min(x0, hx0), min(y0, hy0), max(x1, hx1), max(y1, hy1)
        m = self.tile
        rect = shapely.box(x0 - m, y0 - m, x1 + m, y1 + m)
        if shapely.contains_properly(self.shell_polys[k], rect):
            return rect.exterior
        return self.shells[k]
