"""The second test of Ass. 2.4 (see :mod:`trisearch.assumptions.passage`): A_d eroded by a disc
of radius ``w/2``.  If the erosion of a component of A_d falls apart, or vanishes, a disc of
diameter w cannot pass somewhere: a neck narrower than w.  A map with many holes (a speckled
raster map) is eroded piecewise (:func:`_eroded`), which GEOS does in seconds where eroding the
whole polygon at once takes minutes.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from trisearch.assumptions.geometry import polygons_of
from trisearch.assumptions.result import fmt_xy

__all__: list[str] = []  # used by passage.check_2_4 only

#: Above this many holes, A_d is eroded piecewise (see _eroded).
_ERODE_HOLES = 100


def _eroded(fs: BaseGeometry, r: float) -> list[BaseGeometry]:
    """The pieces of ``fs`` eroded by a disc of radius ``r``: per component, its outer ring
    eroded less its holes dilated (Minkowski: a disc fits in a polygon with holes iff it fits
    in the outer ring and misses every hole).  The same set as ``fs.buffer(-r)``, built from
    small buffers and a cascaded union: GEOS buffering a polygon with thousands of holes (a
    speckled raster map) at once takes minutes.  With at most ``_ERODE_HOLES`` holes, GEOS
    buffers ``fs`` at once, as it always did (the two differ by rounding, ~1e-10 m)."""
    comps = polygons_of(fs)
    if sum(len(c.interiors) for c in comps) <= _ERODE_HOLES:
        return polygons_of(fs.buffer(-r, quad_segs=16))
    out: list[BaseGeometry] = []
    for comp in comps:
        core = shapely.Polygon(comp.exterior).buffer(-r, quad_segs=16)
        if len(comp.interiors) and not core.is_empty:
            holes = shapely.buffer(shapely.polygons(list(comp.interiors)), r, quad_segs=16)
            core = core.difference(shapely.union_all(holes))
        out.extend(polygons_of(core))
    return out


def _piece_order(piece: BaseGeometry) -> tuple[float, float, float]:
    """Largest first; equal areas (to 1e-8 m², the rounding by which the piecewise and the
    direct erosion differ) by their lowest, then leftmost bound, so both forms list the
    pieces in one order."""
    x0, y0, _, _ = piece.bounds
    return (-round(piece.area, 8), round(y0, 6), round(x0, 6))


def _nearest_piece(tree: shapely.STRtree, pieces: list[BaseGeometry], j: int) -> int:
    """The piece nearest ``pieces[j]`` (another one); of pieces as near to 1e-9 m (equal gaps
    on a regular map, which rounding would otherwise decide), the first in ``pieces``."""
    (near,) = tree.query_nearest(pieces[j], exclusive=True, all_matches=False)
    d = pieces[j].distance(pieces[int(near)])
    ties = tree.query(pieces[j], predicate="dwithin", distance=d + 1e-9)
    return int(min(i for i in ties if int(i) != j))


def _erosion_necks(fs: BaseGeometry, w: float) -> list[tuple[BaseGeometry, str]]:
    """Places where eroding A_d by w/2 splits a component or makes it vanish."""
    out: list[tuple[BaseGeometry, str]] = []
    tiny = 1e-9 * w * w
    eroded = [e for e in _eroded(fs, w / 2.0) if e.area > tiny]
    comps = polygons_of(fs)
    owner = np.full(len(eroded), -1)
    if eroded:
        reps = shapely.point_on_surface(np.asarray(eroded, dtype=object))
        ei, ci = shapely.STRtree(comps).query(reps, predicate="within")
        owner[ei] = ci
    for k, comp in enumerate(comps):
        mine = [eroded[i] for i in np.flatnonzero(owner == k)]
        if not mine:
            c = comp.representative_point()
            out.append((comp, f"the part of A_d at {fmt_xy(c.x, c.y)} is narrower than w "
                              f"everywhere (no disc of diameter w fits)"))
            continue
        if len(mine) == 1:
            continue
        mine.sort(key=_piece_order)
        tree = shapely.STRtree(mine)
        cuts: set[tuple[int, int]] = set()  # two pieces nearest each other: one cut, not two
        for j in range(1, len(mine)):
            near = _nearest_piece(tree, mine, j)
            if (min(j, near), max(j, near)) in cuts:
                continue
            cuts.add((min(j, near), max(j, near)))
            line = shapely.shortest_line(mine[j], mine[near])
            c = line.centroid
            out.append((line, f"eroding A_d by w/2 cuts it near {fmt_xy(c.x, c.y)} (a neck "
                              f"narrower than w)"))
    return out
