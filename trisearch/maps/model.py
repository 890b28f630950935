"""The area model of §2: the area A, obstacles O_i, A_d = A \\ ∪O_i (Def. 2.1), starts, targets.

Coordinates are metres in a planar (projected) frame.  A map also fixes the T grid's origin and
orientation (Ass. 2.2: every robot uses the same grid and coordinate system); by default the
grid origin is the first start point, so starts given on the grid stay on it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Point, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.validation import explain_validity

from trisearch.errors import MapError
from trisearch.grid import TriGrid

__all__ = ["Point2", "SearchMap", "check_polygon", "snap_starts", "snap_text"]

Point2 = tuple[float, float]


def _fmt(x: float, y: float) -> str:
    return f"({x:.6g}, {y:.6g})"


def check_polygon(geom: BaseGeometry, where: str) -> None:
    """Raise :class:`MapError` naming ``where`` unless ``geom`` is a valid, non-empty polygon."""
    if geom.is_empty:
        raise MapError(f"{where}: polygon is empty")
    coords = shapely.get_coordinates(geom)
    bad = [c for c in coords if not (math.isfinite(c[0]) and math.isfinite(c[1]))]
    if bad:
        raise MapError(f"{where}: coordinate {tuple(bad[0])} is NaN or infinite")
    if not isinstance(geom, (Polygon, MultiPolygon)):
        raise MapError(f"{where}: expected a polygon, got {geom.geom_type}")
    if not geom.is_valid:
        raise MapError(f"{where}: invalid polygon ({explain_validity(geom)})")
    if geom.area <= 0:
        raise MapError(f"{where}: polygon has zero area")


def _all_polygons_fine(geoms: np.ndarray) -> bool:
    """Whether :func:`check_polygon` would pass every one of ``geoms`` (asked at once)."""
    if not len(geoms):
        return True
    coords = shapely.get_coordinates(geoms)
    return bool(np.isin(shapely.get_type_id(geoms), (3, 6)).all()
                and not shapely.is_empty(geoms).any() and np.isfinite(coords).all()
                and shapely.is_valid(geoms).all() and (shapely.area(geoms) > 0).all())


@dataclass(frozen=True)
class SearchMap:
    """A search environment.

    Parameters
    ----------
    area : Polygon
        The search area A (Ass. 2.1).  Holes, if any, act like obstacles.
    obstacles : sequence of Polygon
        The static obstacles O_1..O_l.
    starts : sequence of (x, y)
        Start positions, one per robot, in robot order (Ass. 2.2).  May be empty for checking.
    targets : sequence of (x, y)
        Target positions t_1..t_n.
    grid_origin, grid_orientation
        The shared T grid (Ass. 2.2).  Origin defaults to the first start, else the lower-left
        corner of A's bounding box.
    raster_resolution : float or None
        For maps traced from an occupancy grid: metres per pixel.  The curvature check of
        Ass. 2.8 measures at a scale above it so that the pixel staircase does not count.
    pixel_free_space : Polygon or None
        For maps traced from an occupancy grid: A_d as drawn, the exact pixel outline before
        simplification (8-connected obstacles bridged as in ``area``).  Ass. 2.4 measures
        passages on it.  ``with_`` drops it when ``area`` or ``obstacles`` change.
    """

    area: Polygon
    obstacles: tuple[Polygon, ...] = ()
    starts: tuple[Point2, ...] = ()
    targets: tuple[Point2, ...] = ()
    name: str = "map"
    description: str = ""
    source: str = ""
    grid_origin: Point2 | None = None
    grid_orientation: float = 0.0
    raster_resolution: float | None = None
    obstacle_names: tuple[str, ...] = field(default=())
    pixel_free_space: BaseGeometry | None = field(default=None, compare=False, repr=False)

    # -- derived sets -----------------------------------------------------------------------
    @cached_property
    def obstacle_union(self) -> BaseGeometry:
        """O := ∪ O_i (Def. 2.1)."""
        return shapely.union_all(list(self.obstacles)) if self.obstacles else Polygon()

    @cached_property
    def free_space(self) -> BaseGeometry:
        """A_d := A \\ O, the area that needs to be detected (Def. 2.1)."""
        if not self.obstacles:
            return self.area
        return self.area.difference(self.obstacle_union)

    @cached_property
    def free_space_is_valid(self) -> bool:
        """Whether :attr:`free_space` is a valid polygon (asked once; every check needs it)."""
        return bool(self.free_space.is_valid)

    def grid(self, a: float) -> TriGrid:
        """The shared T grid of side ``a`` (Ass. 2.2)."""
        if self.grid_origin is not None:
            origin = self.grid_origin
        elif self.starts:
            origin = self.starts[0]
        else:
            minx, miny, _, _ = self.area.bounds
            origin = (minx, miny)
        return TriGrid(a=a, origin=(float(origin[0]), float(origin[1])),
                       orientation=self.grid_orientation)

    def obstacle_label(self, index: int) -> str:
        """Human name of obstacle ``index`` (from the file, else ``obstacle <index>``)."""
        if index < len(self.obstacle_names) and self.obstacle_names[index]:
            return self.obstacle_names[index]
        return f"obstacle {index}"

    def with_(self, **changes: object) -> SearchMap:
        """A copy with some fields replaced (a changed ``area`` or ``obstacles`` drops
        ``pixel_free_space``, which would no longer be this map's A_d)."""
        if ("area" in changes or "obstacles" in changes) and "pixel_free_space" not in changes:
            changes["pixel_free_space"] = None
        return replace(self, **changes)

    # -- validation -------------------------------------------------------------------------
    def validate(self) -> SearchMap:
        """Raise :class:`MapError` for input that is not a usable map; return ``self``.

        Refused: empty, invalid or self-intersecting polygons; NaN or infinite coordinates;
        obstacles whose interiors overlap (a malformed map: Ass. 2.1 wants them disjoint);
        starts or targets outside A_d.  Obstacles that merely touch are *not* refused here: that
        is a violation of Ass. 2.1 which the assumption checker reports with its place.
        """
        src = f"{self.source}: " if self.source else ""
        check_polygon(self.area, f"{src}area")
        if isinstance(self.area, MultiPolygon):
            raise MapError(f"{src}area: A must be one connected polygon (Ass. 2.1), "
                           f"got {len(self.area.geoms)} parts")
        obs = np.asarray(self.obstacles, dtype=object)
        if not _all_polygons_fine(obs):  # the loop names the first bad one
            for k, ob in enumerate(self.obstacles):
                check_polygon(ob, f"{src}{self.obstacle_label(k)}")
        for k, m in zip(*shapely.STRtree(obs).query(obs, predicate="intersects"), strict=True):
            k, m = int(k), int(m)
            if m > k:
                ob = self.obstacles[k]
                inter = ob.intersection(self.obstacles[m])
                if inter.area > 1e-12 * max(ob.area, 1.0):
                    c = inter.representative_point()
                    raise MapError(
                        f"{src}{self.obstacle_label(k)} and {self.obstacle_label(m)} overlap "
                        f"(area {inter.area:.4g} m^2 near {_fmt(c.x, c.y)}); "
                        f"Ass. 2.1 needs non-overlapping obstacles"
                    )
        for kind, pts in (("start", self.starts), ("target", self.targets)):
            for k, (x, y) in enumerate(pts):
                if not (math.isfinite(x) and math.isfinite(y)):
                    raise MapError(f"{src}{kind} {k}: coordinate ({x}, {y}) is NaN or infinite")
                if not self.free_space.intersects(Point(x, y)):
                    raise MapError(
                        f"{src}{kind} {k} at {_fmt(x, y)} is not in the free area A_d "
                        f"(outside A or inside an obstacle)"
                    )
        return self


def points_tuple(points: Sequence[Sequence[float]]) -> tuple[Point2, ...]:
    """Normalise a sequence of points to a tuple of float pairs."""
    return tuple((float(p[0]), float(p[1])) for p in points)


def snap_starts(search_map: SearchMap, a: float) -> tuple[SearchMap, tuple[float, ...]]:
    """The map with each start moved to the nearest vertex of its grid of side ``a`` (what
    ``--start X,Y`` does), and how far each moved (m).  The grid is the one the starts would
    have used: a map without a grid origin keeps the first start's, so it does not move.
    Starts already on a vertex (within 1e-6 a) are kept exactly."""
    if not search_map.starts:
        return search_map, ()
    grid = search_map.grid(a)
    moved, dists = [], []
    for x, y in search_map.starts:
        if grid.vertex_at(x, y) is not None:
            moved.append((x, y))
            dists.append(0.0)
            continue
        u, v = grid.point(grid.nearest_vertex(x, y))
        moved.append((u, v))
        dists.append(math.hypot(u - x, v - y))
    if not any(dists):
        return search_map, tuple(dists)
    # the first start is on its own grid unless the map sets the origin: the grid stays put
    return search_map.with_(starts=tuple(moved)), tuple(dists)


def snap_text(before: SearchMap, after: SearchMap, dists: Sequence[float]) -> str:
    """One line naming each start that moved, where to and how far ("" when none moved)."""
    parts = [f"start {k} {_fmt(*p)} -> {_fmt(*q)} ({d:.3g} m)"
             for k, (p, q, d) in enumerate(zip(before.starts, after.starts, dists, strict=True))
             if d > 0]
    if not parts:
        return ""
    return (f"{before.source or before.name}: {len(parts)} start(s) snapped to the nearest grid "
            f"vertex, as --start does: " + "; ".join(parts[:6])
            + (f"; and {len(parts) - 6} more" if len(parts) > 6 else ""))
