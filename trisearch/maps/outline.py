"""The free cells of a ROS map_server image as polygons (used by :mod:`trisearch.maps.rosmap`):
horizontal runs of free pixels, their 4-connected components, a component's exact pixel
outline, its simplification, and pixel <-> world coordinates."""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from trisearch.maps.components import min_labels


class RosMapMeta(Protocol):
    """Where the image lies in the world (rosmap.RosMapMeta has it): its lower-left pose
    ``origin`` (x, y, yaw) and ``resolution`` in metres per pixel."""

    origin: tuple[float, float, float]
    resolution: float

__all__: list[str] = []  # used by rosmap.load_rosmap only


def _runs(free: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Horizontal runs of free pixels: ``(row, first col, end col exclusive)``, row-major."""
    h, w = free.shape
    pad = np.zeros((h, w + 2), dtype=np.int8)
    pad[:, 1:-1] = free
    d = np.diff(pad, axis=1)
    row, c0 = np.nonzero(d == 1)
    _, c1 = np.nonzero(d == -1)
    return row.astype(np.int64), c0.astype(np.int64), c1.astype(np.int64)


def _label_runs(row: np.ndarray, c0: np.ndarray, c1: np.ndarray, width: int) -> np.ndarray:
    """Label runs by 4-connected component (runs in adjacent rows whose columns overlap).

    Returns, for each run, the index of the smallest run in its component.
    """
    n = len(row)
    stride = width + 1
    key0 = row * stride + c0
    key1 = row * stride + c1
    base = (row - 1) * stride
    # Runs i of the row above with c1_i > c0_j and c0_i < c1_j form the contiguous block [lo, hi).
    lo = np.searchsorted(key1, base + c0, side="right")
    hi = np.searchsorted(key0, base + c1, side="left")
    cnt = np.maximum(hi - lo, 0)
    total = int(cnt.sum())
    below = np.repeat(np.arange(n), cnt)
    offsets = np.arange(total) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    above = np.repeat(lo, cnt) + offsets
    return min_labels(n, above, below)


def _component_polygon(row: np.ndarray, c0: np.ndarray, c1: np.ndarray, height: int) -> Polygon:
    """Exact outline (integer pixel coordinates, y up) of one 4-connected set of runs."""
    order = np.lexsort((row, c1, c0))
    r, a, b = row[order], c0[order], c1[order]
    new = np.ones(len(r), dtype=bool)
    new[1:] = (a[1:] != a[:-1]) | (b[1:] != b[:-1]) | (r[1:] != r[:-1] + 1)
    starts = np.flatnonzero(new)
    ends = np.append(starts[1:], len(r)) - 1
    top, bottom = r[starts], r[ends]
    rects = shapely.box(a[starts], height - 1 - bottom, b[starts], height - top)
    geom = shapely.union_all(rects)
    if not isinstance(geom, Polygon):  # pragma: no cover - a 4-connected set has one part
        raise RuntimeError(f"free component traced as {geom.geom_type}, expected one Polygon")
    return geom


def _pixel_of(meta: RosMapMeta, height: int, x: float, y: float) -> list[tuple[int, int]]:
    """The (row, col) of every pixel whose closed square holds the world point ``(x, y)``."""
    ox, oy, yaw = meta.origin
    dx, dy = x - ox, y - oy
    c, s = math.cos(yaw), math.sin(yaw)
    u = (c * dx + s * dy) / meta.resolution
    v = (-s * dx + c * dy) / meta.resolution
    eps = 1e-9 * max(1.0, abs(u), abs(v))
    cols = {math.floor(u - eps), math.floor(u + eps)}
    rows_up = {math.floor(v - eps), math.floor(v + eps)}
    return [(height - 1 - ru, cc) for ru in sorted(rows_up) for cc in sorted(cols)]


def _to_world(geom: Polygon, meta: RosMapMeta) -> Polygon:
    """Map integer pixel coordinates (x right, y up from the bottom edge) to world metres."""
    ox, oy, yaw = meta.origin
    res = meta.resolution
    if yaw == 0.0:
        return shapely.transform(geom, lambda p: np.column_stack(
            (ox + p[:, 0] * res, oy + p[:, 1] * res)))
    c, s = math.cos(yaw), math.sin(yaw)
    return shapely.transform(geom, lambda p: np.column_stack(
        (ox + (c * p[:, 0] - s * p[:, 1]) * res, oy + (s * p[:, 0] + c * p[:, 1]) * res)))


def _simplified(poly: Polygon, tol_px: float, start_px: Point | None) -> Polygon:
    """Topology-preserving simplification that stays a valid polygon and keeps ``start``.

    Tries ``tol_px``, then halves it twice, then 0 (only collinear vertices dropped), and
    falls back to the exact outline.
    """
    for tol in (tol_px, tol_px / 2, tol_px / 4, 0.0):  # tol_px >= 0 (rosmap validates it)
        cand = shapely.simplify(poly, tol, preserve_topology=True)
        if (isinstance(cand, Polygon) and not cand.is_empty and cand.is_valid
                and (start_px is None or cand.covers(start_px))):
            return cand
    return poly
