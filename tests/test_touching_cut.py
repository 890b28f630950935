"""``bridge_pinches`` subtracts the diamonds as a MultiPolygon when none meet (issue 23: the
union of a thousand diamonds cost ~0.2 s per call on the speckle map): the polygon must be the
one the union gave, vertex for vertex, ring for ring."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from trisearch.maps.outline import _component_polygon, _label_runs, _runs, _simplified
from trisearch.maps.touching import BRIDGE_FRACTION, _cut, bridge_pinches, diamonds, pinch_points


def _free_outline(seed: int, px: int, fraction: float) -> shapely.Polygon:
    """The largest free component of a speckled raster, in pixel coordinates."""
    rng = np.random.default_rng(seed)
    free = np.ones((px, px), dtype=bool)
    free[0, :] = free[-1, :] = free[:, 0] = free[:, -1] = False
    free[1:-1, 1:-1] &= rng.random((px - 2, px - 2)) >= fraction
    row, c0, c1 = _runs(free)
    labels = _label_runs(row, c0, c1, px)
    sizes = np.bincount(labels, weights=(c1 - c0).astype(float), minlength=len(row))
    mine = labels == int(np.argmax(sizes))
    return _component_polygon(row[mine], c0[mine], c1[mine], px)


@pytest.mark.parametrize(("seed", "px", "fraction"), [(0, 60, 0.15), (1, 60, 0.3), (2, 90, 0.1),
                                                       (3, 40, 0.45)])
@pytest.mark.parametrize("tol", [0.5, 0.0])
def test_the_cut_is_the_unions(seed: int, px: int, fraction: float, tol: float) -> None:
    free = _simplified(_free_outline(seed, px, fraction), tol, None)
    pts = pinch_points(free)
    assert len(pts) > 5
    want = free.difference(shapely.union_all(diamonds(pts, BRIDGE_FRACTION)))
    assert shapely.to_wkb(bridge_pinches(free, BRIDGE_FRACTION)) == shapely.to_wkb(want)


def test_diamonds_that_meet_are_united() -> None:
    near = diamonds(np.array([[0.0, 0.0], [0.001, 0.0], [5.0, 5.0]]), 0.001)
    assert _cut(near).equals(shapely.union_all(near))
    assert len(_cut(near).geoms) == 2
    apart = diamonds(np.array([[0.0, 0.0], [1.0, 0.0]]), 0.001)
    assert shapely.get_num_geometries(_cut(apart)) == 2


def test_pinch_points_of_polygons_parts_and_collections() -> None:
    from shapely.geometry import GeometryCollection, MultiPolygon, Point, Polygon, box

    holes = box(0, 0, 10, 10).difference(shapely.union_all([box(1, 1, 2, 2), box(2, 2, 3, 3)]))
    assert pinch_points(holes).tolist() == [[2.0, 2.0]]
    assert pinch_points(MultiPolygon([box(0, 0, 1, 1), box(1, 1, 2, 2)])).tolist() == [[1, 1]]
    assert pinch_points(GeometryCollection([box(0, 0, 1, 1), box(1, 1, 2, 2),
                                            Point(5, 5)])).tolist() == [[1.0, 1.0]]
    assert pinch_points(Polygon()).shape == (0, 2) == pinch_points(MultiPolygon()).shape
    assert pinch_points(box(0, 0, 1, 1)).shape == (0, 2)
