"""The coverage certificate for a set of points: is every point of A_d within r of one?"""

from __future__ import annotations

import math
from collections.abc import Sequence

import shapely
from shapely.geometry import Point

from trisearch.maps.model import Point2, SearchMap

__all__ = ["uncovered_by"]

#: Discs are drawn as inscribed polygons with this many segments per quarter circle; their
#: largest gap to the true circle is r (1 - cos(pi / (4 * QUAD))), which the test allows for.
QUAD = 64


def uncovered_by(search_map: SearchMap, points: Sequence[Point2], r: float) -> str | None:
    """``None`` when every point of A_d is within ``r`` of some point; else a description of
    the uncovered part (area and a point in it).

    The discs are inscribed polygons, so they cover slightly less than the true discs; a
    leftover piece counts only when it reaches farther than the polygon gap
    ``r (1 - cos(pi / 4 QUAD))`` from the true discs' union, i.e. when some point of it is
    truly farther than r from every point.
    """
    if not points:
        return "no points"
    discs = shapely.union_all([Point(p).buffer(r, quad_segs=QUAD) for p in points])
    rest = search_map.free_space.difference(discs)
    if rest.is_empty:
        return None
    gap = r * (1 - math.cos(math.pi / (4 * QUAD))) * 1.01
    # Shrink by the gap: what survives is truly uncovered.
    core = rest.buffer(-gap)
    if core.is_empty:
        return None
    c = core.representative_point()
    return f"{rest.area:.4g} m^2 uncovered, e.g. near ({c.x:.3f}, {c.y:.3f})"
