"""Obstacles as the user drew them: parts that touch are one obstacle.

A drawn object whose outline touches itself diagonally (two occupied pixels sharing only a
corner, or two polygons sharing one point) is *one* connected closed set.  shapely represents
such a set only as separate rings touching at points, which reads as separate "obstacles" with
a passage of width zero between them.  Here each such contact point is *bridged*: a diamond of
half-diagonal ``eps`` (``BRIDGE_FRACTION`` of a pixel on raster maps) centred on the point is
added to the obstacle, so that touching parts become one valid polygon and the free space loses
only ``2 eps^2`` per contact.

>>> from shapely.geometry import box
>>> merged, names, groups = merge_touching([box(0, 0, 1, 1), box(1, 1, 2, 2), box(5, 0, 6, 1)])
>>> len(merged), groups
(2, [[0, 1], [2]])
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from trisearch.maps.components import min_labels

__all__ = ["BRIDGE_FRACTION", "bridge_pinches", "diamonds", "merge_touching", "pinch_points"]

#: On raster maps a contact is bridged by a diamond of half-diagonal this fraction of a pixel.
BRIDGE_FRACTION = 1e-3


def diamonds(points: np.ndarray, eps: float) -> np.ndarray:
    """Diamonds (squares turned 45 degrees) of half-diagonal ``eps`` around ``points``."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    tpl = np.array([[eps, 0.0], [0.0, eps], [-eps, 0.0], [0.0, -eps], [eps, 0.0]])
    return shapely.polygons(pts[:, None, :] + tpl[None, :, :])


def pinch_points(geom: BaseGeometry) -> np.ndarray:
    """The points where two boundary rings of a (multi)polygon touch, as an ``(n, 2)`` array."""
    if isinstance(geom, (Polygon, MultiPolygon)):
        arr = shapely.get_rings(shapely.get_parts(geom))  # outer ring, holes; part by part
    else:
        polys = list(getattr(geom, "geoms", ()))
        arr = np.asarray([r for p in polys if isinstance(p, Polygon)
                          for r in (p.exterior, *p.interiors)], dtype=object)
    if len(arr) < 2:
        return np.zeros((0, 2))
    left, right = shapely.STRtree(arr).query(arr, predicate="intersects")
    keep = left < right
    if not keep.any():
        return np.zeros((0, 2))
    inter = shapely.intersection(arr[left[keep]], arr[right[keep]])
    pts = shapely.get_coordinates(inter)
    return np.unique(pts, axis=0) if len(pts) else np.zeros((0, 2))


def bridge_pinches(free: Polygon, eps: float) -> Polygon:
    """``free`` with every contact of two of its rings cut out by a diamond of size ``eps``.

    The obstacles (holes) and walls that touched at those points become one ring each.
    Returns ``free`` unchanged when nothing touches, or when the cut would not leave one
    valid polygon.
    """
    pts = pinch_points(free)
    if len(pts) == 0:
        return free
    out = free.difference(_cut(diamonds(pts, eps)))
    return out if isinstance(out, Polygon) and out.is_valid and not out.is_empty else free


def _cut(shapes: np.ndarray) -> BaseGeometry:
    """The diamonds as one geometry to subtract: their union, or, when no two of them meet,
    simply the MultiPolygon of them, which GEOS subtracts to the same polygon, vertex for
    vertex (``tests/test_touching_cut.py``), without first uniting a thousand diamonds.

    Every ring of ``free - cut`` holds edges of ``free``, which GEOS's overlay lists before
    those of ``cut`` and starts each result ring on; the diamonds' own order, orientation and
    first vertex (which the union changes) only decide how their edges are listed.
    """
    left, right = shapely.STRtree(shapes).query(shapes, predicate="intersects")
    if np.any(left != right):
        return shapely.union_all(shapes)
    return shapely.multipolygons(shapes)


def merge_touching(
    obstacles: Sequence[BaseGeometry], names: Sequence[str] = (), *, eps: float | None = None
) -> tuple[tuple[Polygon, ...], tuple[str, ...], list[list[int]]]:
    """Merge obstacles that touch or overlap into one polygon each (contacts bridged).

    Returns ``(merged, merged names, groups)``: ``groups[k]`` lists the input indices that form
    ``merged[k]``; a merged name joins the input names with ``" + "``.  ``eps`` defaults to
    ``1e-6`` of the size of the obstacles' bounding box.
    """
    obs = list(obstacles)
    n = len(obs)
    label = [names[k] if k < len(names) and names[k] else f"obstacle {k}" for k in range(n)]
    if n == 0:
        return (), (), []
    arr = np.asarray(obs, dtype=object)
    left, right = shapely.STRtree(arr).query(arr, predicate="intersects")
    comp = min_labels(n, left, right)  # groups in the order of their first obstacle
    if eps is None:
        minx, miny, maxx, maxy = shapely.total_bounds(arr)
        eps = 1e-6 * max(maxx - minx, maxy - miny, 1.0)
    merged: list[Polygon] = []
    merged_names: list[str] = []
    groups: list[list[int]] = []
    for c in np.unique(comp):
        members = [int(k) for k in np.flatnonzero(comp == c)]
        groups.append(members)
        merged_names.append(" + ".join(label[k] for k in members))
        if len(members) == 1:
            merged.append(obs[members[0]])
            continue
        union = shapely.union_all(arr[members])
        if isinstance(union, MultiPolygon):
            contacts = [shapely.get_coordinates(obs[i].intersection(obs[j]))
                        for i in members for j in members if i < j
                        and obs[i].intersects(obs[j])]
            pts = np.vstack(contacts) if contacts else np.zeros((0, 2))
            union = shapely.union_all([union, *diamonds(pts, eps)])
        merged.append(union)
    return tuple(merged), tuple(merged_names), groups
