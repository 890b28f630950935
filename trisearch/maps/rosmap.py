"""ROS map_server occupancy grids (a YAML file plus a PGM/PNG image) as a :class:`SearchMap`.

Reading the cells
-----------------
The rules follow nav2's map_server (``nav2_map_server/src/map_io.cpp``, ``loadMapYaml`` and
``loadMapFromFile`` in ros-navigation/navigation2; mode names from ``map_mode.cpp``):

* YAML keys ``image``, ``resolution``, ``origin`` (``[x, y, yaw]``, exactly three numbers),
  ``negate`` (integer or boolean), ``occupied_thresh`` and ``free_thresh`` are required; ``mode``
  is optional: ``trinary`` (default), ``scale`` or ``raw``, case-insensitive.  A relative
  ``image`` path is relative to the YAML file's directory.
* Every pixel's *shade* is the mean of its red, green and blue channels (a grey pixel counts as
  R = G = B), on a scale 0..1.  In **trinary** mode an image with an alpha channel also averages
  in the alpha value (opaque = 1), as map_server does "to preserve existing behavior".
* Occupancy ``p = (255 - value) / 255``, i.e. ``1 - shade`` (``p = shade`` when ``negate``).
  ``p > occupied_thresh`` is occupied (100), ``p < free_thresh`` is free (0), anything else is
  unknown (-1): both comparisons strict.  We compute ``p`` as one correctly rounded division of
  two integers, so a pixel whose ``p`` equals a threshold as a rational number (e.g. value 204
  and ``free_thresh: 0.2``) compares equal, as the mathematics says; nav2 computes
  ``1.0 - shade`` in floating point, which can land one ulp to either side at such a value.
* **scale** mode: like trinary, but the shade ignores alpha and any pixel that is not fully
  opaque is unknown; values between the thresholds become ``rint(100 (p - free) / (occ - free))``
  in the published grid.  For the geometry only ``p < free_thresh`` (and opaque) counts as free.
* **raw** mode: the cell value is ``round(255 * shade)`` (alpha and ``negate`` ignored, as in
  nav2); 0..100 is an occupancy in percent, anything else unknown.  map_server itself applies no
  thresholds here; we call a raw cell free when ``value / 100 < free_thresh`` (so with the usual
  ``free_thresh`` values 0..19 or 0..24 are free), the same rule as the other modes.
* 16-bit images use 65535 in place of 255.  PGMs whose maxval is not 255/65535 are rescaled by
  Pillow when read.
* ``origin`` is the pose of the lower-left corner of the bottom-left pixel.  A non-zero yaw is
  *honoured*: the map is rotated about that corner by ``yaw`` (counter-clockwise), which is what
  the ``OccupancyGrid`` message map_server publishes means (many consumers ignore it).

From cells to polygons
----------------------
Unknown and occupied cells are obstacles.  Pixel ``(col, row)`` (row 0 is the *top* image row)
covers ``x`` in ``[ox + col res, ox + (col + 1) res]`` and ``y`` in
``[oy + (H - 1 - row) res, oy + (H - row) res]`` (with yaw 0).  Free space is split into
4-connected components of free pixels (labelled on horizontal runs); the component holding
``start`` is kept, else the largest.  Its exact pixel outline is the union of its runs (merged
into rectangles), computed in integer pixel coordinates.  The outline is then simplified with a
topology-preserving Douglas-Peucker of tolerance ``resolution / 2`` by default (every vertex
stays a pixel corner; every dropped corner lies within the tolerance of the result).  The exact
outline (bridged alike) is kept as ``SearchMap.pixel_free_space``: Ass. 2.4 measures passages
on the pixels as drawn, where two obstacles that do not touch are at least one pixel apart.

Obstacles as drawn: occupied (and unknown) pixels that touch, even only at a corner
(8-connected), are *one* obstacle.  The free outline touches itself at such a corner; every
such contact is bridged by a diamond of half-diagonal ``BRIDGE_FRACTION`` (1e-3) of a pixel
(:mod:`trisearch.maps.touching`), so that the drawn object is one polygon, and an object
touching the outer wall at a corner becomes part of the wall.  The outer ring becomes the area
A, each hole an obstacle ``hole k near (x, y)``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image, UnidentifiedImageError
from shapely.geometry import Point, Polygon

from trisearch.errors import MapError
from trisearch.io import (
    bounded,
    check_coordinates,
    check_input_file,
    loads_yaml,
    number,
    read_text,
    shown_path,
)
from trisearch.io.escape import file_stem
from trisearch.io.limits import (
    MAX_COORDINATE,
    MAX_IMAGE_BYTES,
    MAX_PATH_CHARS,
    MAX_ROBOTS,
)
from trisearch.maps.model import Point2, SearchMap
from trisearch.maps.outline import (
    _component_polygon,
    _label_runs,
    _pixel_of,
    _runs,
    _simplified,
    _to_world,
)
from trisearch.maps.sidecar import SIDECAR_KEY
from trisearch.maps.touching import BRIDGE_FRACTION, bridge_pinches

__all__ = [
    "MODES",
    "RosMapMeta",
    "free_cells",
    "load_rosmap",
    "occupancy_grid",
    "read_rosmap_yaml",
]

#: The map_server modes, lower case.
MODES = ("trinary", "scale", "raw")

_REQUIRED = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")
#: Every top-level key read (the rest of the YAML is parsed and checked, never built).
_KEYS = (*_REQUIRED, "mode", SIDECAR_KEY)
#: Largest resolution accepted, metres per pixel.
_MAX_RESOLUTION = 1000.0
#: Smallest resolution accepted (a micrometre per pixel; a subnormal one made world-to-pixel
#: coordinates infinite).
_MIN_RESOLUTION = 1e-6


@dataclass(frozen=True)
class RosMapMeta:
    """The contents of a map_server YAML file, checked.

    Attributes
    ----------
    yaml_path, image_path : Path
        The YAML file and the image it names (resolved against the YAML's directory).
    resolution : float
        Metres per pixel, > 0.
    origin : (x, y, yaw)
        Pose of the lower-left corner of the bottom-left pixel (metres, radians).
    negate : bool
        Whether white means occupied.
    occupied_thresh, free_thresh : float
        Thresholds in [0, 1], ``free_thresh <= occupied_thresh``.
    mode : str
        One of :data:`MODES`.
    """

    yaml_path: Path
    image_path: Path
    resolution: float
    origin: tuple[float, float, float]
    negate: bool
    occupied_thresh: float
    free_thresh: float
    mode: str = "trinary"
    #: The ``trisearch:`` block as parsed with the rest of the YAML (checked by the loader).
    block: Any = None


# -- YAML ------------------------------------------------------------------------------------


def _number(value: Any, key: str, where: Path, *, limit: float = MAX_COORDINATE) -> float:
    """A YAML scalar as a float (numbers, or strings that parse as numbers, like yaml-cpp);
    booleans, NaN, infinities and magnitudes beyond ``limit`` are refused."""
    return number(value, where=str(where), member=key, error=MapError, limit=limit,
                  strings=True, nonfinite_ok=True)


def read_rosmap_yaml(path: str | Path) -> RosMapMeta:
    """Read and check a map_server YAML file.

    Raises :class:`MapError` naming the file for: an unreadable file, invalid YAML, a missing
    key, a resolution that is not a positive finite number, an origin that is not three finite
    numbers, thresholds outside [0, 1] or ``free_thresh > occupied_thresh``, a bad ``negate``,
    an unknown ``mode`` or an empty ``image``.
    """
    p = Path(path)
    doc = loads_yaml(read_text(p, what="map", error=MapError), source=str(p), error=MapError,
                     keys=_KEYS)  # other keys (map_server ignores them) are never built
    if not isinstance(doc, dict):
        raise MapError(f"{p}: expected a map_server YAML mapping (image, resolution, origin, ...)"
                       f", got {type(doc).__name__}")
    missing = [k for k in _REQUIRED if k not in doc]
    if missing:
        raise MapError(f"{p}: missing key{'s' if len(missing) > 1 else ''} "
                       f"{', '.join(repr(k) for k in missing)} (map_server needs "
                       f"{', '.join(_REQUIRED)})")
    image = doc["image"]
    if not isinstance(image, str) or not image.strip() or "\0" in image:
        raise MapError(f"{p}: 'image' must be a non-empty file name, got {bounded(image)}")
    if len(image) > MAX_PATH_CHARS:
        raise MapError(f"{p}: 'image' is a name of {len(image)} characters, more than "
                       f"{MAX_PATH_CHARS}")
    resolution = _number(doc["resolution"], "resolution", p, limit=_MAX_RESOLUTION)
    if not (math.isfinite(resolution) and resolution >= _MIN_RESOLUTION):
        raise MapError(f"{p}: 'resolution' must be a positive number of metres per pixel "
                       f"(at least {_MIN_RESOLUTION:g}), got {bounded(doc['resolution'])}")
    origin_raw = doc["origin"]
    if not isinstance(origin_raw, (list, tuple)) or len(origin_raw) != 3:
        raise MapError(f"{p}: 'origin' must be a list of three numbers [x, y, yaw], "
                       f"got {bounded(origin_raw)}")
    origin = tuple(_number(v, "origin", p) for v in origin_raw)
    if not all(math.isfinite(v) for v in origin):
        raise MapError(f"{p}: 'origin' {bounded(list(origin_raw))} holds NaN or infinity")
    thresholds = {}
    for key in ("occupied_thresh", "free_thresh"):
        t = _number(doc[key], key, p)
        if not (0.0 <= t <= 1.0):
            raise MapError(f"{p}: '{key}' must lie in [0, 1], got {bounded(doc[key])}")
        thresholds[key] = t
    if thresholds["free_thresh"] > thresholds["occupied_thresh"]:
        raise MapError(f"{p}: free_thresh {thresholds['free_thresh']} is greater than "
                       f"occupied_thresh {thresholds['occupied_thresh']}")
    negate_raw = doc["negate"]
    if isinstance(negate_raw, str) and len(negate_raw) < 20 and negate_raw.strip().lstrip(
            "+-").isdigit():
        negate_raw = int(negate_raw)
    if not isinstance(negate_raw, (bool, int)):
        raise MapError(f"{p}: 'negate' must be 0, 1, true or false, got {bounded(negate_raw)}")
    mode_raw = doc.get("mode", "trinary")
    mode = mode_raw.lower() if isinstance(mode_raw, str) else None
    if mode not in MODES:
        raise MapError(f"{p}: unknown mode {bounded(mode_raw)} (expected trinary, scale or "
                       f"raw)")
    return RosMapMeta(
        yaml_path=p,
        image_path=p.parent / image,
        resolution=resolution,
        origin=(origin[0], origin[1], origin[2]),
        negate=bool(negate_raw),
        occupied_thresh=thresholds["occupied_thresh"],
        free_thresh=thresholds["free_thresh"],
        mode=mode,
        block=doc.get(SIDECAR_KEY),
    )


#: Most points the ``trisearch:`` block may list: starts (robot i takes the i-th, and no
#: command takes more robots) and targets (as many: YAML is slow to build, about 20 us a
#: number even with libyaml, so the block stays within seconds).
BLOCK_LIMITS = {"starts": MAX_ROBOTS, "targets": MAX_ROBOTS}


def _block_points(meta: RosMapMeta) -> tuple[tuple[Point2, ...], tuple[Point2, ...]]:
    """``(starts, targets)`` of the ``trisearch:`` block (:mod:`trisearch.maps.sidecar`),
    read from the YAML already parsed: a mapping with optional ``starts`` and ``targets``
    lists of ``[x, y]`` metres, each list within :data:`BLOCK_LIMITS`."""
    p, block = meta.yaml_path, meta.block
    if block is None:
        return (), ()
    if not isinstance(block, dict):
        raise MapError(f"{p}: '{SIDECAR_KEY}' must be a mapping with 'starts' and/or "
                       f"'targets', got {bounded(block)}")
    unknown = sorted(str(k) for k in set(block) - set(BLOCK_LIMITS))
    if unknown:
        raise MapError(f"{p}: unknown key '{SIDECAR_KEY}.{unknown[0][:40]}' (expected "
                       f"starts, targets)")
    out = []
    for key, limit in BLOCK_LIMITS.items():
        value = block.get(key, [])
        member = f"{SIDECAR_KEY}.{key}"
        if not isinstance(value, list):
            raise MapError(f"{p}: '{member}' must be a list of [x, y] pairs, got "
                           f"{bounded(value)}")
        if len(value) > limit:
            raise MapError(f"{p}: '{member}' lists {len(value)} points, more than the limit "
                           f"of {limit}")
        for k, item in enumerate(value):
            if not isinstance(item, list) or len(item) != 2 or any(
                    isinstance(c, (list, dict)) for c in item):
                raise MapError(f"{p}: '{member}[{k}]' must be [x, y] in metres, got "
                               f"{bounded(item)}")
            check_coordinates(item, where=f"{p}: '{member}[{k}]'", error=MapError)
        out.append(tuple((float(x), float(y)) for x, y in value))
    return out[0], out[1]


# -- image -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Pixels:
    """Channel sums of an image: ``rgb`` = R + G + B (grey counts three times) and ``alpha``."""

    rgb: np.ndarray  # int32, H x W
    alpha: np.ndarray | None  # int32, H x W, maxval = opaque
    maxval: int  # 255 or 65535


def _read_image(meta: RosMapMeta) -> _Pixels:
    """Read the image as map_server sees it (R, G, B and alpha channels)."""
    where = f"{meta.yaml_path}: image {shown_path(meta.image_path)!r}"
    try:
        st = check_input_file(meta.image_path, what="image", error=MapError)
    except MapError as exc:
        reason = str(exc).rsplit(": ", 1)[-1]
        raise MapError(f"{where} does not exist" if reason == "no such file" else
                       f"{where}: {reason}") from None
    if st.st_size > MAX_IMAGE_BYTES:
        raise MapError(f"{where}: {st.st_size} bytes, more than the limit of {MAX_IMAGE_BYTES}")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(meta.image_path) as im:
                _check_extent(meta, im.size, where)
                im.load()
                return _channels(im, where)
    except MapError:
        raise
    except Image.DecompressionBombError:
        raise MapError(f"{where} has too many pixels to load") from None
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise MapError(f"{where} cannot be read as an image ({msg})") from None


def _check_extent(meta: RosMapMeta, size: tuple[int, int], where: str) -> None:
    """The map's corners must lie within :data:`~trisearch.io.MAX_COORDINATE` metres."""
    reach = max(abs(meta.origin[0]), abs(meta.origin[1])) + 1.5 * max(size) * meta.resolution
    if reach > MAX_COORDINATE:
        raise MapError(f"{where}: the map reaches {reach:.3g} m from (0, 0) (origin plus "
                       f"{max(size)} pixels of {meta.resolution:g} m), beyond {MAX_COORDINATE:g}"
                       f" m")


def _channels(im: Image.Image, where: str) -> _Pixels:
    """Channel sums for a loaded Pillow image."""
    mode = im.mode
    if mode in ("I", "I;16", "I;16B", "I;16L", "I;16N"):
        a = np.asarray(im)
        if a.size and (int(a.min()) < 0 or int(a.max()) > 65535):
            raise MapError(f"{where}: pixel values outside 0..65535 are not supported")
        return _Pixels(rgb=3 * a.astype(np.int32), alpha=None, maxval=65535)
    if mode == "1":
        im = im.convert("L")
    elif mode == "P" or mode == "PA":
        has_alpha = mode == "PA" or "transparency" in im.info or (
            im.palette is not None and im.palette.mode == "RGBA")
        im = im.convert("RGBA" if has_alpha else "RGB")
    elif mode in ("L", "RGB") and "transparency" in im.info:
        im = im.convert("LA" if mode == "L" else "RGBA")
    elif mode == "La":
        im = im.convert("LA")
    elif mode == "RGBa":
        im = im.convert("RGBA")
    elif mode not in ("L", "LA", "RGB", "RGBA", "RGBX"):
        if mode in ("F", "I;16S", "I;32", "I;32B", "I;32L"):
            raise MapError(f"{where}: unsupported pixel format {mode!r}")
        im = im.convert("RGB")
    a = np.asarray(im).astype(np.int32)
    if im.mode == "L":
        return _Pixels(rgb=3 * a, alpha=None, maxval=255)
    if im.mode == "LA":
        return _Pixels(rgb=3 * a[..., 0], alpha=a[..., 1], maxval=255)
    rgb = a[..., 0] + a[..., 1] + a[..., 2]
    alpha = a[..., 3] if im.mode == "RGBA" else None
    return _Pixels(rgb=rgb, alpha=alpha, maxval=255)


def _occupancy_lut(total: int, negate: bool) -> np.ndarray:
    """``p`` for every channel sum ``0..total`` (``total`` = channels x maxval), exactly rounded."""
    s = np.arange(total + 1, dtype=np.float64)
    return (s if negate else total - s) / float(total)


def _classify(meta: RosMapMeta, px: _Pixels) -> tuple[np.ndarray, np.ndarray]:
    """``(values, free)``: map_server's cell values (int8, image row order) and our free mask."""
    m = px.maxval
    if meta.mode == "raw":
        # round(255 * shade), shade = rgb / (3 m), rounded half up with integers.
        value = (2 * 255 * px.rgb.astype(np.int64) + 3 * m) // (6 * m)
        in_range = value <= 100
        values = np.where(in_range, value, -1).astype(np.int8)
        free = in_range & (value / 100.0 < meta.free_thresh)
        return values, free
    if meta.mode == "trinary" and px.alpha is not None:
        sums, total = px.rgb + px.alpha, 4 * m
    else:
        sums, total = px.rgb, 3 * m
    occ = _occupancy_lut(total, meta.negate)
    lut = np.full(total + 1, -1, dtype=np.int8)
    lut[occ > meta.occupied_thresh] = 100
    lut[occ < meta.free_thresh] = 0
    if meta.mode == "scale":
        mid = (occ >= meta.free_thresh) & (occ <= meta.occupied_thresh)
        span = meta.occupied_thresh - meta.free_thresh
        if span > 0:
            lut[mid] = np.rint((occ[mid] - meta.free_thresh) / span * 100.0).astype(np.int8)
    free_lut = occ < meta.free_thresh
    values = lut[sums]
    free = free_lut[sums]
    if meta.mode == "scale" and px.alpha is not None:
        opaque = px.alpha == m
        values = np.where(opaque, values, np.int8(-1))
        free &= opaque
    return values, free


def occupancy_grid(meta: RosMapMeta) -> np.ndarray:
    """The cell values map_server publishes, as an int8 array in *image* row order.

    0 is free, 100 occupied, -1 unknown; scale mode has 1..99 between the thresholds and raw
    mode the pixel values 0..100.  Row 0 is the top image row (the published
    ``OccupancyGrid.data`` runs bottom row first).
    """
    return _classify(meta, _read_image(meta))[0]


def free_cells(meta: RosMapMeta) -> np.ndarray:
    """Boolean mask (image row order) of the cells that count as free space (see module doc)."""
    return _classify(meta, _read_image(meta))[1]


def load_rosmap(
    path: str | Path,
    *,
    start: tuple[float, float] | None = None,
    simplify_tolerance: float | None = None,
) -> SearchMap:
    """Load a ROS map_server map (YAML + image) as a validated :class:`SearchMap`.

    Parameters
    ----------
    path : str or Path
        The map_server YAML file.
    start : (x, y), optional
        A point in world metres.  The free component holding it is kept and it becomes the
        map's only start.  Without it, the first start of the YAML's ``trisearch:`` block
        (:mod:`trisearch.maps.sidecar`) chooses the component and the block gives the starts
        and targets; without either, the largest free component (by area) is kept and the map
        has no starts.
    simplify_tolerance : float, optional
        Douglas-Peucker tolerance in metres for the traced outline; default
        ``resolution / 2``.  ``0`` keeps the exact pixel outline (minus collinear vertices).
        The simplification preserves topology; if it would make the polygon invalid or drop
        ``start``, a smaller tolerance is used.

    Returns
    -------
    SearchMap
        ``area`` = outer ring of the component, one obstacle per hole (``hole k near (x,
        y)``), ``raster_resolution`` = the map's resolution, ``pixel_free_space`` = the
        exact pixel outline of the component, ``name`` = the YAML stem, ``source`` = the YAML
        path.

    Raises
    ------
    MapError
        Bad YAML or image (see :func:`read_rosmap_yaml`), no free cell, or ``start`` not in a
        free cell.  The message names the YAML file.
    """
    meta = read_rosmap_yaml(path)
    src = str(meta.yaml_path)
    if simplify_tolerance is None:
        simplify_tolerance = meta.resolution / 2.0
    if not (math.isfinite(simplify_tolerance) and simplify_tolerance >= 0):
        raise MapError(f"{src}: simplify_tolerance must be a finite number >= 0, "
                       f"got {simplify_tolerance!r}")
    if start is not None:
        start = (float(start[0]), float(start[1]))
        if not (math.isfinite(start[0]) and math.isfinite(start[1])):
            raise MapError(f"{src}: start {start} is NaN or infinite")
    side_starts, side_targets = _block_points(meta)  # the trisearch: block
    if start is None and side_starts:
        start = side_starts[0]
    free = free_cells(meta)
    height, width = free.shape
    row, c0, c1 = _runs(free)
    if len(row) == 0:
        raise MapError(f"{src}: no free cells in image {str(meta.image_path)!r} (mode "
                       f"{meta.mode}, free_thresh {meta.free_thresh}, negate "
                       f"{int(meta.negate)})")
    labels = _label_runs(row, c0, c1, width)
    sizes = np.bincount(labels, weights=(c1 - c0).astype(np.float64), minlength=len(row))
    start_px: Point | None = None
    if start is not None:
        chosen = -1
        for r, c in _pixel_of(meta, height, *start):
            if 0 <= r < height and 0 <= c < width and free[r, c]:
                k = np.flatnonzero((row == r) & (c0 <= c) & (c < c1))
                lab = int(labels[k[0]])
                if chosen < 0 or sizes[lab] > sizes[chosen]:
                    chosen = lab
        if chosen < 0:
            raise MapError(f"{src}: start ({start[0]:.6g}, {start[1]:.6g}) is not in a free "
                           f"cell of the map")
        ox, oy, yaw = meta.origin
        dx, dy = start[0] - ox, start[1] - oy
        cy, sy = math.cos(yaw), math.sin(yaw)
        start_px = Point((cy * dx + sy * dy) / meta.resolution,
                         (-sy * dx + cy * dy) / meta.resolution)
    else:
        chosen = int(np.argmax(sizes))
    mine = labels == chosen
    exact_px = _component_polygon(row[mine], c0[mine], c1[mine], height)
    poly_px = _simplified(exact_px, simplify_tolerance / meta.resolution, start_px)
    poly_px = bridge_pinches(poly_px, BRIDGE_FRACTION)  # 8-connected obstacles are one
    poly = _to_world(poly_px, meta)
    drawn = poly if simplify_tolerance == 0 else _to_world(
        bridge_pinches(_simplified(exact_px, 0.0, None), BRIDGE_FRACTION), meta)
    if start is not None and not poly.intersects(Point(start)):
        # Only a start exactly on a pixel edge of a rotated map can get here (rounding).
        raise MapError(f"{src}: start ({start[0]:.6g}, {start[1]:.6g}) lies on the edge of the "
                       f"free cells and rounding puts it outside; move it into a free cell")
    holes = [Polygon(ring) for ring in poly.interiors]
    reps = [h.representative_point() for h in holes]
    order = sorted(range(len(holes)), key=lambda k: (-round(reps[k].y, 9), round(reps[k].x, 9)))
    obstacles = tuple(holes[k] for k in order)
    names = tuple(f"hole {n} near ({reps[k].x:.6g}, {reps[k].y:.6g})"
                  for n, k in enumerate(order))
    return SearchMap(
        area=Polygon(poly.exterior),
        obstacles=obstacles,
        obstacle_names=names,
        starts=side_starts if side_starts and start == side_starts[0] else (
            (start,) if start is not None else ()),
        targets=side_targets,
        name=file_stem(meta.yaml_path),
        source=src,
        raster_resolution=meta.resolution,
        pixel_free_space=drawn,
    ).validate()
