"""WKT maps.

A ``.wkt`` file holds one geometry per line, each preceded by its role::

    # comment
    area POLYGON ((0 0, 10 0, 10 8, 0 8, 0 0))
    obstacle POLYGON ((4 3, 6 3, 6 5, 4 5, 4 3))
    start POINT (1 1)
    target POINT (8 6)

A file with a single bare ``POLYGON`` is read as the area (its holes act as obstacles).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import shapely
from shapely.errors import ShapelyError
from shapely.geometry import MultiPolygon, Polygon

from trisearch.errors import MapError
from trisearch.io import bounded, check_geometry, read_text
from trisearch.io.escape import file_stem
from trisearch.io.limits import MAX_POINTS, MAX_POLYGON_VERTICES
from trisearch.maps.model import SearchMap, check_polygon

__all__ = ["load_wkt", "loads_wkt"]

ROLES = ("area", "obstacle", "start", "target")
_WKT_TYPES = {"POINT", "LINESTRING", "POLYGON", "MULTIPOINT", "MULTILINESTRING", "MULTIPOLYGON",
              "GEOMETRYCOLLECTION", "LINEARRING"}


def _parse(text: str, where: str) -> shapely.Geometry:
    try:
        geom = shapely.from_wkt(text)
    except (ShapelyError, ValueError) as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise MapError(f"{where}: not valid WKT ({bounded(msg, 80)})") from None
    if geom is None:
        raise MapError(f"{where}: not valid WKT")
    check_geometry(geom, where=where, error=MapError, max_vertices=MAX_POLYGON_VERTICES)
    return geom


def loads_wkt(text: str, *, source: str = "<string>") -> SearchMap:
    """Parse WKT map text into a validated :class:`SearchMap`.

    Every coordinate must be finite and within :data:`trisearch.io.MAX_COORDINATE` metres.
    """
    with warnings.catch_warnings():  # shapely's RuntimeWarnings on bad input: we say it once
        warnings.simplefilter("ignore", RuntimeWarning)
        return _loads(text, source)


def _loads(text: str, source: str) -> SearchMap:
    lines = [(n + 1, ln.strip()) for n, ln in enumerate(text.splitlines())]
    lines = [(n, ln) for n, ln in lines if ln and not ln.startswith("#")]
    if not lines:
        raise MapError(f"{source}: empty WKT file")
    if len(lines) > MAX_POINTS:
        raise MapError(f"{source}: {len(lines)} lines, more than the limit of {MAX_POINTS}")
    first_word = lines[0][1].split(None, 1)[0].upper().split("(")[0]
    if len(lines) == 1 and first_word in _WKT_TYPES:
        geom = _parse(lines[0][1], f"{source}: line {lines[0][0]}")
        if not isinstance(geom, Polygon):
            raise MapError(f"{source}: a bare WKT map must be one POLYGON, got {geom.geom_type}")
        return SearchMap(area=geom, source=source, name=file_stem(source)).validate()
    area = None
    obstacles: list[Polygon] = []
    names: list[str] = []
    starts: list[tuple[float, float]] = []
    targets: list[tuple[float, float]] = []
    for n, ln in lines:
        where = f"{source}: line {n}"
        parts = ln.split(None, 1)
        role = parts[0].lower()
        if role not in ROLES or len(parts) < 2:
            raise MapError(f"{where}: expected '<role> <WKT>' with role one of {', '.join(ROLES)}")
        geom = _parse(parts[1], where)
        if role == "area":
            if area is not None:
                raise MapError(f"{where}: a second area; a map has exactly one")
            if not isinstance(geom, Polygon):
                raise MapError(f"{where}: the area must be a POLYGON, got {geom.geom_type}")
            check_polygon(geom, where)
            area = geom
        elif role == "obstacle":
            polys = list(geom.geoms) if isinstance(geom, MultiPolygon) else [geom]
            for p in polys:
                if not isinstance(p, Polygon):
                    raise MapError(f"{where}: an obstacle must be a POLYGON, got {p.geom_type}")
                check_polygon(p, where)
                obstacles.append(p)
                names.append(f"obstacle on line {n}")
        else:
            if geom.is_empty:
                raise MapError(f"{where}: empty {role} point")
            if geom.geom_type == "Point":
                pts = [(geom.x, geom.y)]
            elif geom.geom_type == "MultiPoint":
                pts = [(p.x, p.y) for p in geom.geoms]
            else:
                raise MapError(f"{where}: a {role} must be a POINT, got {geom.geom_type}")
            (starts if role == "start" else targets).extend(pts)
    if area is None:
        raise MapError(f"{source}: no 'area' line")
    return SearchMap(area=area, obstacles=tuple(obstacles), starts=tuple(starts),
                     targets=tuple(targets), source=source, name=file_stem(source),
                     obstacle_names=tuple(names)).validate()


def load_wkt(path: str | Path) -> SearchMap:
    """Load a WKT map file."""
    p = Path(path)
    return loads_wkt(read_text(p, what="map", error=MapError), source=str(p))
