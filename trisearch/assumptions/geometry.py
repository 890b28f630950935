"""Small geometry helpers shared by the checks (not part of the public API)."""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

from trisearch.maps.model import SearchMap

__all__ = ["drawn_free_space", "free_space", "merged", "outer_rings", "polygons_of", "repaired",
           "rings_left_inside"]


def polygons_of(geom: BaseGeometry) -> list[Polygon]:
    """The polygons of ``geom`` (a Polygon, MultiPolygon or collection), others dropped."""
    if geom is None or geom.is_empty:
        return []
    if isinstance(geom, Polygon):
        return [geom]
    if isinstance(geom, MultiPolygon):
        return [g for g in geom.geoms if not g.is_empty]
    out: list[Polygon] = []
    for g in getattr(geom, "geoms", ()):
        out.extend(polygons_of(g))
    return out


def free_space(search_map: SearchMap) -> BaseGeometry:
    """A_d of the map; repaired with ``make_valid`` if the input geometry is invalid."""
    try:
        fs = search_map.free_space
        if search_map.free_space_is_valid:
            return fs
    except shapely.errors.GEOSException:
        pass
    area = shapely.make_valid(search_map.area)
    obs = [shapely.make_valid(o) for o in search_map.obstacles]
    if obs:
        area = area.difference(shapely.union_all(obs))
    return shapely.MultiPolygon(polygons_of(area)) if not isinstance(area, Polygon) else area


def drawn_free_space(search_map: SearchMap) -> BaseGeometry:
    """A_d as drawn: the exact pixel outline of a raster map (``pixel_free_space``, where two
    obstacles that do not touch in the image are at least one pixel apart), else
    :func:`free_space`."""
    drawn = search_map.pixel_free_space
    return drawn if drawn is not None else free_space(search_map)


def repaired(search_map: SearchMap) -> SearchMap:
    """The map itself if its polygons are valid, else a copy with them repaired by make_valid.

    Lets every check but 2.1 (which reports the invalid input) run on a map that was never
    validated.
    """
    geoms = [search_map.area, *search_map.obstacles]
    if all(g.is_valid for g in geoms):
        return search_map
    area_parts = polygons_of(shapely.make_valid(search_map.area))
    area = area_parts[0] if len(area_parts) == 1 else MultiPolygon(area_parts)
    obstacles: list[Polygon] = []
    for ob in search_map.obstacles:
        obstacles.extend(polygons_of(shapely.make_valid(ob)))
    return search_map.with_(area=area, obstacles=tuple(obstacles), obstacle_names=())


def merged(search_map: SearchMap) -> tuple[SearchMap, list[list[int]]]:
    """The map with touching (or overlapping) obstacles merged into one obstacle each.

    Returns ``(map, groups)``: the map itself when no two obstacles touch, and the lists of
    original obstacle indices that were merged (only groups of two or more).  2.1 reports the
    contacts; the other checks judge the merged obstacles (see :mod:`trisearch.maps.touching`).
    """
    from trisearch.maps.touching import merge_touching

    obs, names, groups = merge_touching(
        search_map.obstacles, [search_map.obstacle_label(k) for k in
                               range(len(search_map.obstacles))])
    joined = [g for g in groups if len(g) > 1]
    if not joined:
        return search_map, []
    return search_map.with_(obstacles=obs, obstacle_names=names), joined


def rings_left_inside(geom: BaseGeometry) -> list[np.ndarray]:
    """Every boundary ring of ``geom`` as an ``(n, 2)`` closed coordinate array, oriented so
    that the inside of ``geom`` lies to the left of the direction of travel."""
    return [c for c, _ in _rings(geom)]


def outer_rings(geom: BaseGeometry) -> list[bool]:
    """For each ring of :func:`rings_left_inside`, whether it is the outer ring of its polygon."""
    return [outer for _, outer in _rings(geom)]


#: The last geometry :func:`_rings` read and its rings (2.4 asks three times of one A_d).
_LAST: list[tuple[BaseGeometry, list[tuple[np.ndarray, bool]]]] = []


def _rings(geom: BaseGeometry) -> list[tuple[np.ndarray, bool]]:
    if _LAST and _LAST[0][0] is geom:  # geometries are immutable
        return list(_LAST[0][1])
    out = _read_rings(geom)
    _LAST[:] = [(geom, out)]
    return list(out)


def _read_rings(geom: BaseGeometry) -> list[tuple[np.ndarray, bool]]:
    out: list[tuple[np.ndarray, bool]] = []
    for poly in polygons_of(geom):
        p = orient(poly, 1.0)
        for k, ring in enumerate((p.exterior, *p.interiors)):
            c = np.asarray(ring.coords, dtype=float)[:, :2]
            if len(c) >= 4 and math.isfinite(float(c.sum())):
                out.append((c, k == 0))
    return out
