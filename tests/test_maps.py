"""Map model and the GeoJSON / WKT loaders and built-in maps."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from shapely.geometry import box

from trisearch.accessibility import accessibility
from trisearch.errors import MapError
from trisearch.grid import TriGrid
from trisearch.maps import (
    SearchMap,
    load_builtin,
    load_geojson,
    load_map,
    loads_geojson,
    loads_wkt,
    to_geojson,
)
from trisearch.params import Params

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def fc(*features: dict, **meta: object) -> str:
    doc: dict = {"type": "FeatureCollection", "features": list(features)}
    if meta:
        doc["trisearch"] = meta
    return json.dumps(doc)


def feat(role: str, geometry: dict, **props: object) -> dict:
    return {"type": "Feature", "properties": {"role": role, **props}, "geometry": geometry}


def poly(x0: float, y0: float, x1: float, y1: float) -> dict:
    return {"type": "Polygon",
            "coordinates": [[[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]]}


AREA = feat("area", poly(0, 0, 10, 10))


def test_example_geojson_and_wkt_agree() -> None:
    g = load_map(EXAMPLES / "two_rooms.geojson")
    w = load_map(EXAMPLES / "two_rooms.wkt")
    assert g.free_space.symmetric_difference(w.free_space).area < 1e-9
    assert g.starts == w.starts and g.targets == w.targets
    assert g.obstacle_label(2) == "pillar"


def test_free_space_is_area_minus_obstacles() -> None:  # Def. 2.1
    m = loads_geojson(fc(AREA, feat("obstacle", poly(2, 2, 4, 4)),
                         feat("obstacle", poly(6, 6, 7, 8))))
    assert m.free_space.area == pytest.approx(100 - 4 - 2)
    assert not m.free_space.contains(box(2.5, 2.5, 3, 3))


def test_round_trip_through_geojson() -> None:
    m = load_builtin("paper-fig1")
    again = loads_geojson(json.dumps(to_geojson(m)))
    assert again.free_space.symmetric_difference(m.free_space).area < 1e-9
    assert again.starts == m.starts and again.targets == m.targets
    assert again.grid(1.0) == m.grid(1.0)


def test_multipolygon_obstacle_becomes_several() -> None:
    mp = {"type": "MultiPolygon", "coordinates": [poly(1, 1, 2, 2)["coordinates"],
                                                  poly(5, 5, 6, 6)["coordinates"]]}
    m = loads_geojson(fc(AREA, feat("obstacle", mp, name="crates")))
    assert len(m.obstacles) == 2 and m.obstacle_label(1) == "crates part 1"


def test_touching_obstacles_load_overlapping_refused() -> None:
    touching = loads_geojson(fc(AREA, feat("obstacle", poly(1, 1, 2, 2)),
                                feat("obstacle", poly(2, 1, 3, 2))))
    assert len(touching.obstacles) == 2  # reported by the checker (Ass. 2.1), not refused
    with pytest.raises(MapError, match="overlap.*Ass. 2.1"):
        loads_geojson(fc(AREA, feat("obstacle", poly(1, 1, 3, 3), name="box"),
                         feat("obstacle", poly(2, 2, 4, 4))), source="m.geojson")


BAD_GEOJSON = [
    ("{not json", "not valid JSON"),
    (json.dumps({"type": "Feature"}), "FeatureCollection"),
    (fc(feat("obstacle", poly(0, 0, 1, 1))), "no feature with properties.role = 'area'"),
    (fc(AREA, AREA), "second 'area'"),
    (fc(feat("wall", poly(0, 0, 1, 1))), "properties.role must be one of"),
    (fc(feat("area", {"type": "Polygon", "coordinates": [[[0, 0], [10, 10], [10, 0],
                                                          [0, 10], [0, 0]]]})),
     "invalid polygon"),  # self-intersecting bow tie
    (fc(feat("area", {"type": "Polygon", "coordinates": []})), "empty"),
    (fc(feat("area", {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 0]]]})),
     "feature 0"),
    ('{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": '
     '{"role": "area"}, "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [NaN, 0], '
     '[1, 1], [0, 0]]]}}]}', "NaN or infinite"),
    (fc(feat("area", {"type": "Polygon", "coordinates": [[[0, 0], [1e400, 0], [1, 1],
                                                          [0, 0]]]})), "NaN or infinite"),
    (fc(feat("area", poly(151.20, -33.87, 151.21, -33.86))), "degrees"),
    (json.dumps({"type": "FeatureCollection", "crs": {"type": "name", "properties": {
        "name": "urn:ogc:def:crs:EPSG::4326"}}, "features": [AREA]}), "degrees"),
    (fc(AREA, feat("start", {"type": "Point", "coordinates": [20, 20]})), "start 0"),
    (fc(AREA, feat("obstacle", poly(2, 2, 4, 4)),
        feat("target", {"type": "Point", "coordinates": [3, 3]})), "target 0"),
    (fc(AREA, feat("target", {"type": "LineString", "coordinates": [[1, 1], [2, 2]]})),
     "Point or MultiPoint"),
    (fc(AREA, feat("obstacle", {"type": "Point", "coordinates": [1, 1]})), "Polygon"),
]


@pytest.mark.parametrize("text,message", BAD_GEOJSON)
def test_bad_geojson_is_a_clear_map_error(text: str, message: str) -> None:
    with pytest.raises(MapError, match=message) as info:
        loads_geojson(text, source="bad.geojson")
    assert str(info.value).startswith("bad.geojson")
    assert "\n" not in str(info.value)


def test_degrees_can_be_declared_metres() -> None:
    m = loads_geojson(fc(feat("area", poly(0, 0, 0.5, 0.5)), units="m"))
    assert m.area.area == pytest.approx(0.25)


BAD_WKT = [
    ("", "empty"),
    ("area POLYGON ((0 0, 1 0", "not valid WKT"),
    ("wall POLYGON ((0 0, 1 0, 1 1, 0 0))", "role one of"),
    ("obstacle POLYGON ((0 0, 1 0, 1 1, 0 0))", "no 'area'"),
    ("LINESTRING (0 0, 1 1)", "one POLYGON"),
    ("area POLYGON ((0 0, 10 10, 10 0, 0 10, 0 0))", "invalid polygon"),
    ("area POLYGON ((0 0, 10 0, 10 10, 0 10, 0 0))\nstart POINT (11 11)", "start 0"),
    ("area POLYGON ((0 0, 10 0, 10 10, 0 10, 0 0))\nstart POINT EMPTY", "empty start point"),
]


@pytest.mark.parametrize("text,message", BAD_WKT)
def test_bad_wkt_is_a_clear_map_error(text: str, message: str) -> None:
    with pytest.raises(MapError, match=message):
        loads_wkt(text, source="bad.wkt")


def test_bare_wkt_polygon_is_the_area() -> None:
    m = loads_wkt("POLYGON ((0 0, 10 0, 10 10, 0 10, 0 0), (4 4, 6 4, 6 6, 4 6, 4 4))")
    assert m.free_space.area == pytest.approx(96)


def test_load_map_errors(tmp_path: Path) -> None:
    with pytest.raises(MapError, match="no such file"):
        load_map(tmp_path / "missing.geojson")
    (tmp_path / "m.shp").write_text("x")
    with pytest.raises(MapError, match="unknown map format"):
        load_map(tmp_path / "m.shp")
    with pytest.raises(MapError, match="directory"):
        load_map(tmp_path)
    (tmp_path / "bin.geojson").write_bytes(b"\xff\xfe\x00")
    with pytest.raises(MapError, match="UTF-8"):
        load_geojson(tmp_path / "bin.geojson")


def test_unknown_builtin() -> None:
    with pytest.raises(MapError, match="paper-fig1"):
        load_builtin("nope")


def test_paper_fig1_is_the_described_reconstruction() -> None:
    m = load_builtin("paper-fig1")
    assert "reconstruction" in m.description
    g = m.grid(1.0)
    rect = set(g.rectangle(30, 30))
    acc = accessibility(m, Params())
    # every accessible vertex lies in the 30 x 30 block, and most of the block is accessible
    assert acc.accessible_vertices <= rect
    assert len(acc.V_a) > 0.9 * 900
    assert acc.V_a == acc.accessible_vertices  # no unreachable pockets
    # 13 distinct starts at the bottom-right corner, all accessible; 9 targets
    assert len(set(acc.starts)) == 13 and set(acc.starts) <= acc.V_a
    xs = [g.point(s)[0] for s in acc.starts]
    assert min(xs) >= 25 and max(g.point(s)[1] for s in acc.starts) < 2
    assert len(m.targets) == 9


def test_searchmap_validate_rejects_multipolygon_area() -> None:
    from shapely.geometry import MultiPolygon

    m = SearchMap(area=MultiPolygon([box(0, 0, 1, 1), box(3, 3, 4, 4)]))
    with pytest.raises(MapError, match="one connected polygon"):
        m.validate()


def test_grid_origin_defaults_to_first_start() -> None:
    m = loads_wkt("area POLYGON ((0 0, 10 0, 10 10, 0 10, 0 0))\nstart POINT (2.5 3.5)")
    assert m.grid(1.0) == TriGrid(1.0, (2.5, 3.5), 0.0)
