"""The coverage certificate: every point of A_d lies within r_st of some vertex of V_a.

This is what Ass. 2.4 and 2.8 are there to guarantee (a robot visiting every accessible vertex
then senses every target), checked directly and exactly up to a stated tolerance:

    uncovered = A_d \\ union of the discs of radius r_st around the vertices of V_a.

A disc drawn as a polygon is either inscribed in the true disc (slightly smaller) or, scaled by
1/cos(pi/n), circumscribed about it (slightly larger).  The discs are drawn with n = 64 edges both
ways: the region left uncovered by the *circumscribed* polygons is certainly uncovered, and the
region left uncovered by the *inscribed* ones contains every uncovered point.  The verdict and
``measured`` use the certain region (so the certificate is never refused for a polygonisation
artefact); the detail also gives the area of the inscribed bound.  The two differ only within
``r_st (1/cos(pi/64) - 1)`` (about 0.12 % of r_st) of the edges of the union of discs.

To keep the union small, the discs are only unioned where they matter: the triangles of the grid
whose three corners are in V_a are covered anyway (each point of such a triangle is within
a/sqrt(3) of a corner; the shortcut is used only when the polygon discs reach that far), so only
the part of A_d outside them is tested against the discs near it.

``measured`` = uncovered area (m^2), ``required`` = 0; witnesses are the uncovered regions,
largest first, and the detail names a point in each.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from trisearch.accessibility import Accessibility, accessibility, components
from trisearch.assumptions.geometry import free_space, polygons_of
from trisearch.assumptions.result import AssumptionResult, fmt_xy
from trisearch.grid import SQRT3
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["DISC_EDGES", "check_coverage", "disc_polygons", "uncovered_region"]

#: Edges of the polygon drawn for each sensing disc.
DISC_EDGES = 64


def _disc_template(r: float, circumscribed: bool) -> np.ndarray:
    n = DISC_EDGES
    rr = r / math.cos(math.pi / n) if circumscribed else r
    ang = (np.arange(n) + 0.5) * 2.0 * math.pi / n if circumscribed else np.arange(n) * 2.0 * \
        math.pi / n
    return np.column_stack([rr * np.cos(ang), rr * np.sin(ang)])


def disc_polygons(centres: np.ndarray, r: float, circumscribed: bool) -> np.ndarray:
    """The r-discs around ``centres`` ((n, 2) array) as DISC_EDGES-gons, circumscribed about
    the true circles or inscribed in them."""
    tpl = _disc_template(r, circumscribed)
    rings = centres[:, None, :] + tpl[None, :, :]
    rings = np.concatenate([rings, rings[:, :1, :]], axis=1)
    return shapely.polygons(rings)


def _covered_triangles(acc: Accessibility) -> BaseGeometry:
    """Union of the grid triangles whose three corners are all in V_a."""
    va = acc.V_a
    tris = []
    for i, j in va:
        for c1, c2 in (((i + 1, j), (i, j + 1)), ((i + 1, j), (i + 1, j - 1))):
            if c1 in va and c2 in va:
                tris.append(((i, j), c1, c2))
    if not tris:
        return Polygon()
    flat = [v for t in tris for v in t]
    pts = acc.grid.points(flat).reshape(len(tris), 3, 2)
    rings = np.concatenate([pts, pts[:, :1, :]], axis=1)
    polys = shapely.polygons(rings)
    try:
        return shapely.coverage_union_all(polys)
    except shapely.errors.GEOSException:  # pragma: no cover - not an exact coverage
        return shapely.union_all(polys)


def uncovered_region(
    search_map: SearchMap, params: Params, acc: Accessibility, *, circumscribed: bool = True
) -> BaseGeometry:
    """A_d minus the r_st discs (circumscribed or inscribed polygons) around the vertices of V_a."""
    fs = free_space(search_map)
    r = params.r_st
    if not acc.V_a:
        return fs
    centres = acc.grid.points(sorted(acc.V_a))
    rest = fs
    reach = r if circumscribed else r * math.cos(math.pi / DISC_EDGES)
    if reach >= acc.grid.a / SQRT3:
        rest = fs.difference(_covered_triangles(acc))
    if rest.is_empty:
        return rest
    discs = disc_polygons(centres, r, circumscribed)
    tree = shapely.STRtree(discs)
    near = tree.query(rest, predicate="intersects")
    if len(near) == 0:
        return rest
    return rest.difference(shapely.union_all(discs[np.unique(near)]))


def check_coverage(
    search_map: SearchMap, params: Params, *, acc: Accessibility | None = None
) -> AssumptionResult:
    """Coverage certificate: is every point of A_d within r_st of a vertex of V_a?

    Parameters
    ----------
    search_map, params
        The map and the parameters (a, r_safe for V_a; r_st for the discs).
    acc : Accessibility, optional
        Reused when given (it must be for the same map and parameters).

    Returns
    -------
    AssumptionResult
        ``measured`` = area of A_d certainly farther than r_st from every vertex of V_a (m^2),
        ``required`` = 0; witnesses are those regions.
    """
    if acc is None:
        acc = accessibility(search_map, params)
    fs = free_space(search_map)
    certain = uncovered_region(search_map, params, acc, circumscribed=True)
    eps = 1e-9 * max(fs.area, 1.0)
    parts = sorted((p for p in polygons_of(certain) if p.area > eps), key=lambda p: -p.area)
    area = float(sum(p.area for p in parts))
    ok = not parts
    if ok:
        possible = uncovered_region(search_map, params, acc, circumscribed=False)
        bound = sum(p.area for p in polygons_of(possible))
        detail = (f"every point of A_d ({fs.area:.6g} m^2) is within r_st = {params.r_st:.4g} m of "
                  f"one of the {len(acc.V_a)} vertices of V_a (discs as {DISC_EDGES}-gons; "
                  f"inscribed-polygon bound on the uncovered area: {bound:.3g} m^2)")
    else:
        where = ", ".join(
            f"{p.area:.3g} m^2 at {fmt_xy(c.x, c.y)}"
            for p in parts[:4] for c in [p.representative_point()]
        )
        more = f" and {len(parts) - 4} more" if len(parts) > 4 else ""
        detail = (f"{area:.4g} m^2 of A_d in {len(parts)} region(s) is farther than r_st = "
                  f"{params.r_st:.4g} m from every vertex of V_a ({len(acc.V_a)} vertices): "
                  f"{where}{more}")
    tol_r = params.r_st * (1.0 / math.cos(math.pi / DISC_EDGES) - 1.0)
    return AssumptionResult.make(
        "coverage", "every point of A_d within r_st of V_a", ok, area, 0, parts, detail, "m^2",
        tolerance=0.0, extra={"V_a": len(acc.V_a), "disc_radius_tolerance": tol_r,
                              "components": [c.to_json() for c in components(acc)]},
        places=[{"area": p.area, "at": [c.x, c.y], "text": f"{p.area:.3g} m^2 at "
                 f"{fmt_xy(c.x, c.y)}"} for p in parts for c in [p.representative_point()]],
        to_change="" if ok else _to_change(parts, params, acc),
    )


def needed_r_st(parts: list[Polygon], acc: Accessibility, spacing: float) -> float:
    """The largest distance from a point of ``parts`` to the nearest vertex of V_a, over the
    parts' vertices and a square lattice of ``spacing`` inside them (a lower bound on the r_st
    that covers them, within ``spacing``)."""
    if not acc.V_a or not parts:
        return math.inf
    from scipy.spatial import cKDTree  # a slow import: only when it is needed

    pts = [shapely.get_coordinates(p) for p in parts]
    for p in parts:
        minx, miny, maxx, maxy = p.bounds
        xs = np.arange(minx, maxx + spacing, spacing)
        ys = np.arange(miny, maxy + spacing, spacing)
        gx, gy = np.meshgrid(xs, ys)
        inside = shapely.contains_xy(p, gx.ravel(), gy.ravel())
        pts.append(np.column_stack([gx.ravel()[inside], gy.ravel()[inside]]))
    allp = np.vstack(pts)
    dist, _ = cKDTree(acc.grid.points(sorted(acc.V_a))).query(allp)
    return float(dist.max())


def _to_change(parts: list[Polygon], params: Params, acc: Accessibility) -> str:
    if not acc.V_a:
        return "no vertex is accessible: V_a is empty (a smaller a or r_safe is needed)"
    spacing = params.r_st / 20.0
    need = needed_r_st(parts, acc, spacing)
    return (f"coverage needs r_st >= {need:.4g} m with this grid (the farthest uncovered point "
            f"from V_a, sampled every {spacing:.3g} m), or a finer grid")
