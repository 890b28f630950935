"""The assumption checker (Ass. 2.1-2.8 and the coverage certificate), both sides of every bound."""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import LineString, Point, Polygon, box

from trisearch.accessibility import accessibility
from trisearch.assumptions import (
    AssumptionResult,
    check_2_1,
    check_2_2,
    check_2_3,
    check_2_4,
    check_2_5,
    check_2_6,
    check_2_7,
    check_2_8,
    check_all,
    check_coverage,
)
from trisearch.assumptions.coverage import uncovered_region
from trisearch.assumptions.initial import near_corner_distance
from trisearch.assumptions.ranges import check_def_2_2
from trisearch.maps.builtin import paper_fig1
from trisearch.maps.model import SearchMap
from trisearch.params import Params

ROOT = Path(__file__).resolve().parent.parent
P = Params()
W = P.a + 2 * P.r_safe  # 1.6 m with the defaults
IDS = [f"2.{n}" for n in range(1, 9)] + ["coverage", "M.1"]


def room(*obstacles: Polygon, area: Polygon | None = None, **kw: object) -> SearchMap:
    return SearchMap(area=area if area is not None else box(0, 0, 20, 10),
                     obstacles=tuple(obstacles), **kw)


def circle_room(radius: float, edges: int) -> Polygon:
    ang = np.arange(edges) * 2 * math.pi / edges + 0.1
    return Polygon(np.column_stack([radius * np.cos(ang), radius * np.sin(ang)]))


def rasterize(shape: Polygon, res: float) -> Polygon:
    """The union of the res x res pixels (on the grid of multiples of res) whose centres lie in
    ``shape``: the outline a raster map traces, staircase and all."""
    minx, miny, maxx, maxy = shape.bounds
    i0, j0 = math.floor(minx / res) - 1, math.floor(miny / res) - 1
    i1, j1 = math.ceil(maxx / res) + 1, math.ceil(maxy / res) + 1
    rows = []
    for j in range(j0, j1):
        xs = (np.arange(i0, i1) + 0.5) * res
        inside = shapely.contains_xy(shape, xs, np.full(len(xs), (j + 0.5) * res))
        edges = np.diff(np.r_[0, inside.astype(int), 0])
        starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
        for a, b in zip(starts, stops, strict=True):
            rows.append(box((i0 + a) * res, j * res, (i0 + b) * res, (j + 1) * res))
    poly = shapely.union_all(rows)
    return max(getattr(poly, "geoms", [poly]), key=lambda g: g.area)


def staircase_circle(radius: float, res: float) -> Polygon:
    """A circle of ``radius`` as a raster map draws it (centre off the pixel grid)."""
    return rasterize(Point(0.013, 0.007).buffer(radius, quad_segs=64), res)


# -- paper-fig1, check_all, JSON ----------------------------------------------------------------
def test_paper_fig1_passes_every_check() -> None:
    m = paper_fig1()
    results = check_all(m, P)  # timings: benchmarks/check_maps.py
    assert [r.id for r in results] == IDS
    bad = {r.id: r.detail for r in results if not r.holds}
    assert not bad, bad


def test_check_all_reuses_accessibility() -> None:
    m = paper_fig1()
    acc = accessibility(m, P)
    a = [r.to_json() for r in check_all(m, P, acc=acc)]
    b = [r.to_json() for r in check_all(m, P)]
    assert a == b


def test_to_json_round_trips_and_has_exactly_the_keys() -> None:
    m = room(box(5, 2, 15, 5), box(5, 5 + W - 0.1, 15, 8))  # a narrow corridor: witnesses
    for r in check_all(m, P):
        j = r.to_json()
        assert {"id", "name", "holds", "measured", "required", "tolerance", "within_tolerance",
                "unit", "witness_count", "witnesses", "places", "to_change", "highlights",
                "detail"} <= set(j)
        assert j["witness_count"] == len(j["witnesses"])
        text = json.dumps(j, allow_nan=False)
        assert json.loads(text) == j
        assert isinstance(j["holds"], bool)
        for wit in j["witnesses"]:
            assert wit["type"] in ("Point", "MultiPoint", "LineString", "MultiLineString",
                                   "Polygon", "MultiPolygon", "GeometryCollection")
        assert len(r.witness_geometries) == len(j["witnesses"])


def test_infinite_or_nan_measured_becomes_null() -> None:
    r = AssumptionResult.make("2.8", "x", True, math.inf, float("nan"))
    assert r.to_json()["measured"] is None and r.to_json()["required"] is None


# -- Def. 2.1 and Ass. 2.1 ----------------------------------------------------------------------
def test_free_space_excludes_obstacles_and_holes_def_2_1() -> None:
    area = Polygon(box(0, 0, 20, 10).exterior, [box(15, 4, 16, 5).exterior])
    m = room(box(2, 2, 4, 4), area=area)
    assert m.free_space.area == pytest.approx(200 - 4 - 1)
    assert not m.free_space.contains(Point(3, 3)) and not m.free_space.contains(Point(15.5, 4.5))
    assert check_2_1(m).holds


# -- Ass. 2.1 -----------------------------------------------------------------------------------
def test_disjoint_obstacles_hold_2_1() -> None:
    r = check_2_1(room(box(2, 2, 4, 4), box(4.01, 2, 6, 4)))
    assert r.holds and r.measured == 0


def test_touching_obstacles_violate_2_1() -> None:
    edge = check_2_1(room(box(2, 2, 4, 4), box(4, 3, 6, 5)))  # share a segment
    corner = check_2_1(room(box(2, 2, 4, 4), box(4, 4, 6, 6)))  # share one point
    for r in (edge, corner):
        assert not r.holds and r.measured == 1
        assert "touch" in r.detail
    assert edge.witnesses[0].equals(LineString([(4, 3), (4, 4)]))
    assert corner.witnesses[0].equals(Point(4, 4))


def test_overlapping_obstacles_violate_2_1_even_unvalidated() -> None:
    r = check_2_1(room(box(2, 2, 4, 4), box(3, 3, 5, 5)))
    assert not r.holds and "overlap" in r.detail
    assert r.witnesses[0].area == pytest.approx(1.0)


def test_obstacle_touching_a_hole_of_the_area_violates_2_1() -> None:
    area = Polygon(box(0, 0, 20, 10).exterior, [box(8, 4, 9, 5).exterior])
    assert not check_2_1(room(box(9, 4, 10, 5), area=area)).holds


def test_disconnected_free_space_and_bad_obstacles_violate_2_1() -> None:
    split = check_2_1(room(box(9, -1, 10, 11)))  # a wall right across the room
    assert not split.holds and "separate component" in split.detail
    assert split.witnesses and split.witnesses[0].geom_type == "Polygon"
    two_parts = shapely.MultiPolygon([box(2, 2, 3, 3), box(5, 5, 6, 6)])
    assert not check_2_1(room(two_parts)).holds  # an obstacle must be connected
    bowtie = Polygon([(2, 2), (4, 4), (4, 2), (2, 4)])
    assert not check_2_1(room(bowtie)).holds  # invalid polygon


# -- Ass. 2.2 -----------------------------------------------------------------------------------
def _starts_map(starts: list[tuple[float, float]]) -> SearchMap:
    return SearchMap(area=box(0, 0, 20, 20), starts=tuple(starts), grid_origin=(1.0, 1.0))


def test_starts_near_a_corner_hold_2_2() -> None:
    r = check_2_2(_starts_map([(1, 1), (2, 1), (1.5, 1 + math.sqrt(3) / 2)]), P)
    assert r.holds and r.required == pytest.approx(near_corner_distance(3, P))
    assert r.measured == pytest.approx(math.hypot(1.5, 1 + math.sqrt(3) / 2))  # corner (0, 0)


def test_starts_far_from_every_corner_violate_2_2() -> None:
    r = check_2_2(_starts_map([(10, 10 + math.sqrt(3) / 2 * 10), (11, 10 + math.sqrt(3) * 5)]), P)
    assert not r.holds and r.measured > r.required
    assert "not near one corner" in r.detail


def test_start_errors_violate_2_2() -> None:
    off_grid = check_2_2(_starts_map([(1, 1), (1.3, 1)]), P)
    same = check_2_2(_starts_map([(1, 1), (1, 1)]), P)
    too_close = check_2_2(SearchMap(area=box(0, 0, 20, 20), starts=((0.2, 0.2),)), P)
    assert "not on a grid vertex" in off_grid.detail and not off_grid.holds
    assert "share the vertex" in same.detail and not same.holds
    assert "not accessible" in too_close.detail and not too_close.holds
    assert too_close.witnesses[0].equals(Point(0.2, 0.2))


def test_no_starts_holds_2_2_vacuously() -> None:
    r = check_2_2(room(), P)
    assert r.holds and r.measured is None and "no starts" in r.detail


# -- Ass. 2.3, 2.5-2.7 and Def. 2.2 ---------------------------------------------------------------
def test_ranges_are_circular_by_construction_2_3() -> None:
    r = check_2_3(room(), P)
    assert r.holds and "by construction" in r.detail


@pytest.mark.parametrize(("check", "name", "bound"), [
    (check_2_5, "r_so", P.a + P.r_safe),
    (check_2_6, "r_st", P.a + P.r_safe),
    (check_2_7, "r_c", 2 * P.a + P.e),
])
def test_range_inequalities_both_sides(
    check: Callable[..., AssumptionResult], name: str, bound: float
) -> None:
    on = check(None, P.replace(**{name: bound}))
    above = check(None, P.replace(**{name: bound + 0.01}))
    below = check(None, P.replace(**{name: bound - 0.01}))
    assert on.holds and above.holds and not below.holds
    assert below.measured == pytest.approx(bound - 0.01) and below.required == pytest.approx(bound)


def test_safe_distance_def_2_2() -> None:
    from trisearch.errors import InputError

    assert check_def_2_2(None, P).holds
    with pytest.raises(InputError, match="Def. 2.2"):  # Params refuses it as bad input
        P.replace(r_safe=0.29)


# -- Ass. 2.4 -----------------------------------------------------------------------------------
def test_corridor_just_wider() -> None:
    m = room(box(5, 2, 15, 4), box(5, 4 + W + 0.01, 15, 8))
    r = check_2_4(m, P)
    assert r.holds, r.detail
    assert r.measured == pytest.approx(W + 0.01)


def test_corridor_just_narrower() -> None:
    m = room(box(5, 2, 15, 4), box(5, 4 + W - 0.01, 15, 8))
    r = check_2_4(m, P)
    assert not r.holds
    assert r.measured == pytest.approx(W - 0.01)
    assert len(r.witnesses) == 1
    chord = r.witnesses[0]
    assert chord.length == pytest.approx(W - 0.01)
    assert 5 <= chord.centroid.x <= 15 and 4 <= chord.centroid.y <= 4 + W


def test_corridor_exactly_w_is_not_wider() -> None:
    assert not check_2_4(room(box(5, 2, 15, 4), box(5, 4 + W, 15, 8)), P).holds


@pytest.mark.parametrize("delta", [-0.01, 0.01])
def test_dead_end_corridor(delta: float) -> None:
    """A slot 4 m deep in the outer wall, just narrower / just wider than w."""
    area = box(0, 0, 10, 10).union(box(10, 4, 14, 4 + W + delta))
    r = check_2_4(SearchMap(area=area), P)
    assert r.holds == (delta > 0), r.detail
    if delta < 0:
        assert r.measured == pytest.approx(W + delta)
        assert r.witnesses[0].centroid.x >= 10 - 1e-9


@pytest.mark.parametrize("delta", [-0.01, 0.01])
def test_neck_in_outer_boundary(delta: float) -> None:
    """Two rooms joined by a short neck of the outer boundary itself (no obstacle at all)."""
    area = box(0, 0, 10, 10).union(box(10, 4, 11, 4 + W + delta)).union(box(11, 0, 21, 10))
    r = check_2_4(SearchMap(area=area), P)
    assert r.holds == (delta > 0), r.detail
    if delta < 0:
        assert r.measured == pytest.approx(W + delta)


def test_v_shaped_neck_is_caught() -> None:
    area = Polygon([(0, 0), (20, 0), (20, 10), (0, 10), (0, 0)]).difference(
        Polygon([(9, -1), (10, 4.5), (11, -1)])).difference(Polygon([(9, 11), (10, 5.7), (11, 11)]))
    r = check_2_4(SearchMap(area=area), P)
    assert not r.holds and r.measured == pytest.approx(1.2)


@pytest.mark.parametrize("delta", [-0.01, 0.01])
def test_doorway_in_thin_wall_and_gaps(delta: float) -> None:
    d = W + delta
    doorway = room(box(9.9, 0, 10.1, 5), box(9.9, 5 + d, 10.1, 10))  # touches the outer wall
    gap = room(box(4, 4, 8, 6), box(8 + d, 4, 12, 6))  # two free-standing obstacles
    near_wall = room(box(4, d, 8, 6))  # an obstacle and the boundary
    for m in (doorway, gap, near_wall):
        r = check_2_4(m, P)
        assert r.holds == (delta > 0), r.detail
        assert r.measured == pytest.approx(d)


def test_room_corners_and_obstacle_corners_are_not_passages() -> None:
    plain = check_2_4(room(), P)
    assert plain.holds and plain.measured is None
    obstacles = room(box(3, 3, 6, 6), Polygon([(10, 3), (14, 3), (14, 4), (11, 4), (11, 7),
                                                (10, 7)]), Point(17, 6.5).buffer(1, quad_segs=16))
    r = check_2_4(obstacles, P)
    assert r.holds and r.measured == pytest.approx(2.0)  # circle to the right wall
    hexagon = circle_room(5, 6)
    assert check_2_4(SearchMap(area=hexagon), P).holds


def test_sharp_wedge_is_a_narrow_dead_end() -> None:
    r = check_2_4(SearchMap(area=Polygon([(0, 0), (10, 0), (10, 3)])), P)  # a 17 degree corner
    assert not r.holds and r.witnesses[0].centroid.x < 5


def test_shallow_pixel_notch_is_not_a_passage() -> None:
    area = box(0, 0, 10, 10).union(box(5, 10, 5.05, 10.05))  # one stray pixel of a raster map
    assert check_2_4(SearchMap(area=area), P).holds


def test_erosion_cut_is_reported() -> None:
    """A neck whose two sides are far apart along the boundary is found by both tests."""
    area = box(0, 0, 10, 10).union(box(10, 4.5, 10.5, 5.5)).union(box(10.5, 0, 20, 10))
    r = check_2_4(SearchMap(area=area), P)
    assert not r.holds and len(r.witnesses) == 1  # one place, not reported twice


@settings(max_examples=25, deadline=None)
@given(delta=st.floats(-0.3, 0.3).filter(lambda x: abs(x) > 1e-6),
       angle=st.floats(0, 180), length=st.floats(1.0, 8.0))
def test_rotated_corridor_property(delta: float, angle: float, length: float) -> None:
    d = W + delta
    m = room(box(5, 2, 5 + length, 4), box(5, 4 + d, 5 + length, 8.3))
    rot = SearchMap(area=affinity.rotate(m.area, angle, origin=(0, 0)),
                    obstacles=tuple(affinity.rotate(o, angle, origin=(0, 0))
                                    for o in m.obstacles))
    r = check_2_4(rot, P)
    assert r.holds == (delta > 0)
    assert r.measured == pytest.approx(min(d, 1.7), abs=1e-9)


# -- Ass. 2.8 -----------------------------------------------------------------------------------
def test_rectangular_room_fails_2_8_at_its_corners() -> None:
    r = check_2_8(room(), P)
    assert not r.holds and r.required == P.r_st and r.measured < 0.5 * P.r_st
    got = sorted((round(p.x, 9), round(p.y, 9)) for p in r.witnesses)
    assert got == [(0, 0), (0, 10), (20, 0), (20, 10)]
    assert "scale 0.325 m" in r.detail


def test_obstacle_corners_are_concave_from_free_space() -> None:
    rounded = box(2, 2, 28, 18).buffer(2, quad_segs=16)  # every room corner radius 2 >= r_st
    r = check_2_8(room(box(5, 5, 8, 8), Polygon([(12, 5), (14, 7), (12, 9)]), area=rounded), P)
    assert r.holds, r.detail
    # an L-shaped obstacle's inner corner is a convex corner of A_d
    ell = Polygon([(10, 5), (16, 5), (16, 6), (11, 6), (11, 12), (10, 12)])
    r = check_2_8(room(ell, area=rounded), P)
    assert not r.holds
    assert [(p.x, p.y) for p in r.witnesses] == [(11, 6)]


@pytest.mark.parametrize("edges", [64, 128, 256])
@pytest.mark.parametrize("radius", [1.3, 2.6, 10.0])
def test_finely_drawn_circle_reads_its_radius(edges: int, radius: float) -> None:
    r = check_2_8(SearchMap(area=circle_room(radius, edges)), P)
    assert r.measured == pytest.approx(radius, rel=0.02)
    assert r.holds


@pytest.mark.parametrize("factor", [1.0, 1.5])
def test_circular_room_holds_when_radius_at_least_r_st(factor: float) -> None:
    area = Point(0, 0).buffer(factor * P.r_st, quad_segs=16)  # 64 edges
    assert check_2_8(SearchMap(area=area), P).holds


def test_circular_room_fails_when_radius_below_r_st() -> None:
    r = check_2_8(SearchMap(area=Point(0, 0).buffer(0.9 * P.r_st, quad_segs=16)), P)
    assert not r.holds and r.measured == pytest.approx(0.9 * P.r_st, rel=0.02)


def test_coarse_polygon_corners_are_corners() -> None:
    assert not check_2_8(SearchMap(area=circle_room(5, 12)), P).holds  # 30 degree turns
    assert not check_2_8(SearchMap(area=circle_room(5, 6)), P).holds


@pytest.mark.parametrize("radius", [1.3, 2.0, 4.0])
def test_raster_staircase_circle_is_not_sharp_corners(radius: float) -> None:
    res = 0.05
    m = SearchMap(area=staircase_circle(radius, res), raster_resolution=res)
    r = check_2_8(m, P)
    assert r.holds, r.detail
    assert "pixels" in r.detail
    assert r.measured > 0.85 * radius
    # the same staircase read as a vector map is all corners
    assert not check_2_8(SearchMap(area=m.area), P).holds


@pytest.mark.parametrize("angle", [0, 10, 17, 30, 45])
def test_raster_rounded_room_holds_at_any_rotation(angle: float) -> None:
    """Straight walls at any angle and corners rounded to r_st, drawn in 0.05 m pixels."""
    rounded = box(1.3, 1.3, 6.7, 3.7).buffer(P.r_st, quad_segs=32)
    area = rasterize(affinity.rotate(rounded, angle, origin=(0, 0)), 0.05)
    m = SearchMap(area=area, raster_resolution=0.05)
    r = check_2_8(m, P)
    assert r.holds, r.detail
    assert check_2_4(m, P).holds


def test_paper_fig1_as_a_raster_map_still_passes() -> None:
    m0 = paper_fig1()
    m = SearchMap(area=rasterize(m0.free_space, 0.05), starts=m0.starts,
                  grid_origin=m0.grid_origin, raster_resolution=0.05)
    bad = {r.id: r.detail for r in check_all(m, P) if not r.holds}
    assert not bad, bad


def test_raster_room_corners_are_still_seen() -> None:
    res = 0.05
    square = check_2_8(SearchMap(area=rasterize(box(0, 0, 6, 4), res), raster_resolution=res), P)
    assert not square.holds and len(square.witnesses) == 4
    hexagon = check_2_8(SearchMap(area=rasterize(circle_room(3, 6), res), raster_resolution=res),
                        P)
    assert not hexagon.holds and len(hexagon.witnesses) == 6
    rotated = rasterize(affinity.rotate(box(0, 0, 6, 4), 17, origin=(0, 0)), res)
    assert len(check_2_8(SearchMap(area=rotated, raster_resolution=res), P).witnesses) == 4
    small = check_2_8(SearchMap(area=staircase_circle(0.7, res), raster_resolution=res), P)
    assert not small.holds  # a round room well below r_st


# -- coverage -----------------------------------------------------------------------------------
def test_coverage_fails_in_a_slot_robots_cannot_enter() -> None:
    area = box(0, 0, 10, 10).union(box(10, 4.8, 14, 5.2))  # 0.4 m wide, 4 m deep
    m = SearchMap(area=area, grid_origin=(0.5, 0.5))
    r = check_coverage(m, P)
    assert not r.holds and r.measured > 0.5
    assert all(w.representative_point().x > 10 for w in r.witnesses)


def test_coverage_is_exact_within_the_disc_tolerance() -> None:
    area = box(0, 0, 20, 10).union(box(20, 4.8, 23, 5.2))  # a slot no robot can enter
    m = room(box(4, 3, 7, 6), Point(14, 5).buffer(1.5), area=area, grid_origin=(0.3, 0.4))
    acc = accessibility(m, P)
    certain = uncovered_region(m, P, acc, circumscribed=True)
    possible = uncovered_region(m, P, acc, circumscribed=False)
    assert certain.area > 0 and possible.area >= certain.area
    centres = acc.grid.points(sorted(acc.V_a))
    rng = np.random.default_rng(7)
    pts = rng.uniform([0, 0], [23, 10], size=(6000, 2))
    pts = pts[shapely.contains_xy(m.free_space, pts[:, 0], pts[:, 1])]
    dist = np.min(np.hypot(pts[:, None, 0] - centres[None, :, 0],
                           pts[:, None, 1] - centres[None, :, 1]), axis=1)
    in_certain = shapely.contains_xy(certain, pts[:, 0], pts[:, 1])
    in_possible = shapely.intersects_xy(possible, pts[:, 0], pts[:, 1])
    assert np.all(dist[in_certain] > P.r_st)  # never claims a covered point is uncovered
    assert np.all(in_possible[dist > P.r_st])  # never misses an uncovered point


def test_coverage_reuses_accessibility() -> None:
    m = paper_fig1()
    acc = accessibility(m, P)
    r = check_coverage(m, P, acc=acc)
    assert r.holds and r.measured == 0 and str(len(acc.V_a)) in r.detail


# -- tb3-sandbox through the loaders -------------------------------------------------------------
def _tb3() -> SearchMap:
    from trisearch.maps.builtin import tb3_sandbox

    return tb3_sandbox()


def test_tb3_sandbox_with_default_params() -> None:
    m = _tb3()
    results = {r.id: r for r in check_all(m, P)}
    assert results["2.1"].holds
    assert not results["2.4"].holds  # the pillars stand about 0.75 m apart, w = 1.6 m
    assert results["2.4"].measured < W
    assert "pixels of 0.05 m" in results["2.8"].detail
    assert not results["2.8"].holds  # the arena's corners at r_st = 1.3 m


def test_tb3_sandbox_with_burger_params_and_yaml_loader() -> None:
    from trisearch.maps import load_map

    built = _tb3()
    params = Params.from_toml(ROOT / "examples" / "tb3_burger.toml")
    loaded = load_map(ROOT / "trisearch" / "maps" / "data" / "tb3_sandbox.yaml")
    a = check_all(built, params)
    b = check_all(loaded, params)
    assert [r.holds for r in a] == [r.holds for r in b]
    got = {r.id: r for r in a}
    assert got["2.4"].holds and got["2.4"].measured == pytest.approx(0.7, abs=0.06)
    assert got["coverage"].holds
    for r in a:
        json.dumps(r.to_json(), allow_nan=False)


def _speckled(n: int = 11, side: float = 0.04, pitch: float = 0.5) -> Polygon:
    """A square with n x n small square holes (a speckled raster map): n^2 > 100 holes."""
    outer = box(0, 0, n * pitch + 1, n * pitch + 1)
    holes = [box(0.5 + i * pitch, 0.5 + j * pitch, 0.5 + i * pitch + side,
                 0.5 + j * pitch + side) for i in range(n) for j in range(n)]
    return Polygon(outer.exterior, [h.exterior for h in holes])


def _speckled_free_space():  # type: ignore[no-untyped-def]
    from shapely.ops import unary_union

    # a component with 121 holes, a hole-free room, and a strip narrower than w everywhere
    return unary_union([_speckled(side=0.1, pitch=1.65), box(25, 0, 27, 2),
                        box(30, 0, 30.3, 2)])


@pytest.mark.parametrize("r", [0.2, 0.3, 0.8])
def test_2_4_piecewise_erosion_of_many_holes_is_the_erosion(r: float) -> None:
    """Above _ERODE_HOLES holes A_d is eroded piecewise (outer ring eroded, holes dilated):
    the same set, in the same pieces, as GEOS eroding it at once."""
    from trisearch.assumptions import erosion
    from trisearch.assumptions.geometry import polygons_of

    fs = _speckled_free_space()
    assert sum(len(c.interiors) for c in polygons_of(fs)) > erosion._ERODE_HOLES
    pieces = erosion._eroded(fs, r)
    direct = polygons_of(fs.buffer(-r, quad_segs=16))
    assert len(pieces) == len(direct)
    assert shapely.union_all(pieces).symmetric_difference(
        shapely.union_all(direct)).area < 1e-9
    assert sorted(round(p.area, 9) for p in pieces) == sorted(round(p.area, 9) for p in direct)


def test_2_4_necks_of_a_map_with_many_holes_match_the_direct_erosion(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The necks found through the piecewise erosion are those the direct erosion finds: the
    hole-free room has none, the narrow strip is narrower than w everywhere, and the speckled
    part falls apart into one island per cell between its holes (the holes dilated by
    w/2 = 0.8 m overlap along the 1.65 m pitch, not across the diagonals)."""
    from trisearch.assumptions import erosion, passage

    fs = _speckled_free_space()
    w = passage.passage_width(Params())
    piecewise = [why for _, why in erosion._erosion_necks(fs, w)]
    monkeypatch.setattr(erosion, "_ERODE_HOLES", 10**9)  # GEOS erodes at once
    direct = [why for _, why in erosion._erosion_necks(fs, w)]
    # the same number of necks: pieces of equal area are ordered by position and equally near
    # pieces by that order (erosion._piece_order, _nearest_piece), not by the order each
    # erosion happens to list them in; which of two equally near islands a cut is drawn to
    # can still differ where rounding reorders them, so the cuts are compared by count
    assert len(piecewise) == len(direct)
    assert [y for y in piecewise if "cuts" not in y] == [y for y in direct if "cuts" not in y]
    narrow = [why for why in piecewise if "narrower than w everywhere" in why]
    assert narrow == ["the part of A_d at (30.15, 1) is narrower than w everywhere (no disc of "
                      "diameter w fits)"]
    cuts = [why for why in piecewise if "cuts it near" in why]
    islands = 10 * 10 + 1  # the cells between the holes, and the wider rim on two sides
    # every island but the largest names a cut to its nearest; two islands that name each
    # other are one cut, not two (one such pair here)
    assert len(set(cuts)) == len(cuts) == islands - 2 and len(piecewise) == islands - 1
