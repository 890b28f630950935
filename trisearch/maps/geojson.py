"""GeoJSON maps: a FeatureCollection whose features carry ``properties.role``.

Roles: ``area`` (exactly one Polygon: A), ``obstacle`` (Polygon or MultiPolygon: O_i, one per
part), ``start`` (Point or MultiPoint, in robot order), ``target`` (Point or MultiPoint).
Optional top-level member ``trisearch``::

    {"name": "...", "description": "...", "units": "m",
     "grid": {"origin": [x, y], "orientation_deg": 0}}

Coordinates are metres in a planar frame.  RFC 7946 GeoJSON is longitude/latitude; such a file
is refused with a clear message (reproject it to a metric CRS first).
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path
from typing import Any

from shapely.geometry import MultiPolygon, Polygon, mapping, shape

from trisearch.errors import MapError
from trisearch.io import (
    bounded,
    check_coordinates,
    check_geometry,
    loads_json,
    number,
    read_text,
)
from trisearch.io.escape import file_stem
from trisearch.io.limits import MAX_POINTS, MAX_POLYGON_VERTICES
from trisearch.maps.model import SearchMap, check_polygon

__all__ = ["load_geojson", "loads_geojson", "to_geojson", "dump_geojson"]

ROLES = ("area", "obstacle", "start", "target")
_GEOMETRY_TYPES = ("Point", "MultiPoint", "LineString", "MultiLineString", "Polygon",
                   "MultiPolygon")


def _check_coords(obj: Any, where: str) -> int:
    """Reject non-numeric (booleans too), NaN, infinite or huge coordinates; count positions."""
    if obj is None:
        raise MapError(f"{where}: geometry has no 'coordinates'")
    n = check_coordinates(obj, where=where, error=MapError)
    if n > MAX_POLYGON_VERTICES:
        raise MapError(f"{where}: {n} positions, more than the limit of {MAX_POLYGON_VERTICES}")
    return n


def _text(value: Any, where: str, member: str, limit: int) -> str | None:
    """An optional text member: a string of valid Unicode (no lone surrogate, which no
    output could encode), cut to ``limit`` characters; ``None`` when absent."""
    if value is None:
        return None
    if not isinstance(value, str):
        raise MapError(f"{where}: {member} must be a string, got {bounded(value)}")
    try:
        value.encode("utf-8")
    except UnicodeEncodeError as exc:
        raise MapError(f"{where}: {member} is not valid Unicode (a lone surrogate "
                       f"U+{ord(value[exc.start]):04X} at character {exc.start})") from None
    return value[:limit]


def _looks_like_degrees(search_map: SearchMap) -> bool:
    minx, miny, maxx, maxy = search_map.area.bounds
    in_range = -180 <= minx and maxx <= 180 and -90 <= miny and maxy <= 90
    return in_range and math.hypot(maxx - minx, maxy - miny) < 1.0


def loads_geojson(text: str, *, source: str = "<string>") -> SearchMap:
    """Parse GeoJSON text into a validated :class:`SearchMap`.

    The text goes through :func:`trisearch.io.loads_json` (nesting depth, number sizes) and
    every coordinate through :func:`trisearch.io.check_coordinates` (numbers, not booleans;
    finite; within :data:`trisearch.io.MAX_COORDINATE` metres).
    """
    with warnings.catch_warnings():  # shapely's RuntimeWarnings on bad input: we say it once
        warnings.simplefilter("ignore", RuntimeWarning)
        return _loads(text, source)


def _loads(text: str, source: str) -> SearchMap:
    data = loads_json(text, source=source, error=MapError)
    if not isinstance(data, dict) or data.get("type") != "FeatureCollection":
        raise MapError(f"{source}: expected a GeoJSON FeatureCollection")
    meta = data.get("trisearch") or {}
    if not isinstance(meta, dict):
        raise MapError(f"{source}: member 'trisearch' must be an object")
    map_name = _text(meta.get("name"), source, "trisearch.name", 200)
    description = _text(meta.get("description"), source, "trisearch.description", 10_000)
    crs = json.dumps(data.get("crs", "")).lower()
    units = str(meta.get("units", ""))[:40].lower()
    if "4326" in crs or "crs84" in crs or units in ("deg", "degree", "degrees"):
        raise MapError(f"{source}: coordinates are longitude/latitude degrees; trisearch needs "
                       f"metres in a planar frame (reproject, e.g. to UTM)")
    feats = data.get("features")
    if not isinstance(feats, list):
        raise MapError(f"{source}: 'features' must be a list")
    if len(feats) > MAX_POINTS:
        raise MapError(f"{source}: {len(feats)} features, more than the limit of {MAX_POINTS}")
    positions = 0
    area: Polygon | None = None
    obstacles: list[Polygon] = []
    names: list[str] = []
    starts: list[tuple[float, float]] = []
    targets: list[tuple[float, float]] = []
    for k, feat in enumerate(feats):
        if not isinstance(feat, dict) or feat.get("type") != "Feature":
            got = bounded(feat.get("type") if isinstance(feat, dict) else feat)
            raise MapError(f"{source}: feature {k}: expected a GeoJSON Feature object "
                           f"(\"type\": \"Feature\"), got type {got}")
        props = feat.get("properties")
        props = {} if props is None else props
        if not isinstance(props, dict):
            raise MapError(f"{source}: feature {k}: 'properties' must be an object or null, "
                           f"got {bounded(props)}")
        name = _text(props.get("name"), f"{source}: feature {k}", "properties.name", 200)
        label = name or f"feature {k}"
        where = f"{source}: feature {k}" + (f" ({bounded(name, 40)})" if name else "")
        role = props.get("role")
        if not isinstance(role, str) or role not in ROLES:
            raise MapError(f"{where}: properties.role must be one of {', '.join(ROLES)}, "
                           f"got {bounded(role)}")
        geom_json = feat.get("geometry")
        if not isinstance(geom_json, dict):
            raise MapError(f"{where}: missing geometry")
        if geom_json.get("type") not in _GEOMETRY_TYPES:
            raise MapError(f"{where}: geometry type must be one of "
                           f"{', '.join(_GEOMETRY_TYPES)}, got {bounded(geom_json.get('type'))}")
        positions += _check_coords(geom_json.get("coordinates"), where)
        if positions > MAX_POLYGON_VERTICES:
            raise MapError(f"{source}: more than {MAX_POLYGON_VERTICES} positions in all")
        try:
            geom = shape(geom_json)
        except Exception as exc:  # shapely raises several types for malformed input
            raise MapError(f"{where}: unreadable geometry ({bounded(str(exc), 80)})") from None
        check_geometry(geom, where=where, error=MapError, max_vertices=MAX_POLYGON_VERTICES)
        if role == "area":
            if area is not None:
                raise MapError(f"{where}: a second 'area' feature; a map has exactly one area")
            if not isinstance(geom, Polygon):
                raise MapError(f"{where}: the area must be a Polygon, got {geom.geom_type}")
            check_polygon(geom, where)
            area = geom
        elif role == "obstacle":
            parts = list(geom.geoms) if isinstance(geom, MultiPolygon) else [geom]
            for n, part in enumerate(parts):
                if not isinstance(part, Polygon):
                    raise MapError(f"{where}: an obstacle must be a Polygon, got "
                                   f"{part.geom_type}")
                check_polygon(part, where)
                obstacles.append(part)
                names.append(f"{label}" if len(parts) == 1 else f"{label} part {n}")
        else:
            if geom.is_empty:
                raise MapError(f"{where}: empty {role} point")
            if geom.geom_type == "Point":
                pts = [(geom.x, geom.y)]
            elif geom.geom_type == "MultiPoint":
                pts = [(p.x, p.y) for p in geom.geoms]
            else:
                raise MapError(f"{where}: a {role} must be a Point or MultiPoint, got "
                               f"{geom.geom_type}")
            (starts if role == "start" else targets).extend(pts)
    if area is None:
        raise MapError(f"{source}: no feature with properties.role = 'area'")
    grid = meta.get("grid") or {}
    if not isinstance(grid, dict):
        raise MapError(f"{source}: trisearch.grid must be an object")
    origin = grid.get("origin")
    if origin is not None:
        if not isinstance(origin, list) or len(origin) != 2 or any(
                isinstance(c, (list, dict)) for c in origin):
            raise MapError(f"{source}: trisearch.grid.origin must be [x, y], got "
                           f"{bounded(origin)}")
        _check_coords(origin, f"{source}: trisearch.grid.origin")
        origin = (float(origin[0]), float(origin[1]))
    orientation = math.radians(number(grid.get("orientation_deg", 0.0), where=source,
                                      member="trisearch.grid.orientation_deg", error=MapError,
                                      limit=1e6))
    m = SearchMap(
        area=area,
        obstacles=tuple(obstacles),
        starts=tuple(starts),
        targets=tuple(targets),
        name=map_name or file_stem(source),
        description=description or "",
        source=source,
        grid_origin=origin,
        grid_orientation=orientation,
        obstacle_names=tuple(names),
    )
    if units not in ("m", "metre", "metres", "meter", "meters") and _looks_like_degrees(m):
        raise MapError(f"{source}: the area spans less than 1 unit and lies within "
                       f"longitude/latitude ranges: these look like degrees, but trisearch "
                       f"needs metres (reproject, or declare \"trisearch\": {{\"units\": \"m\"}})")
    return m.validate()


def load_geojson(path: str | Path) -> SearchMap:
    """Load a GeoJSON map file."""
    p = Path(path)
    return loads_geojson(read_text(p, what="map", error=MapError), source=str(p))


def to_geojson(search_map: SearchMap) -> dict[str, Any]:
    """The map as a GeoJSON FeatureCollection (the format :func:`loads_geojson` reads)."""
    feats: list[dict[str, Any]] = [
        {"type": "Feature", "properties": {"role": "area"}, "geometry": mapping(search_map.area)}
    ]
    for k, ob in enumerate(search_map.obstacles):
        feats.append({"type": "Feature",
                      "properties": {"role": "obstacle", "name": search_map.obstacle_label(k)},
                      "geometry": mapping(ob)})
    for role, pts in (("start", search_map.starts), ("target", search_map.targets)):
        for k, (x, y) in enumerate(pts):
            feats.append({"type": "Feature", "properties": {"role": role, "name": f"{role} {k}"},
                          "geometry": {"type": "Point", "coordinates": [x, y]}})
    meta: dict[str, Any] = {"name": search_map.name, "description": search_map.description,
                            "units": "m",
                            "grid": {"orientation_deg": math.degrees(search_map.grid_orientation)}}
    if search_map.grid_origin is not None:
        meta["grid"]["origin"] = list(search_map.grid_origin)
    return {"type": "FeatureCollection", "trisearch": meta, "features": feats}


def dump_geojson(search_map: SearchMap, path: str | Path) -> None:
    """Write the map as GeoJSON."""
    Path(path).write_text(json.dumps(to_geojson(search_map), indent=1), encoding="utf-8")
