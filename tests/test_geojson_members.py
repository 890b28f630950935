"""Issue 23: GeoJSON member types are checked (Feature, FeatureCollection, geometry types, text
members), and a name no output can encode (a lone surrogate) is refused with one line."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest

from trisearch.cli.main import main
from trisearch.errors import MapError
from trisearch.maps.geojson import loads_geojson

BASE: dict[str, Any] = {
    "type": "FeatureCollection",
    "trisearch": {"name": "room", "units": "m"},
    "features": [
        {"type": "Feature", "properties": {"role": "area", "name": "outer"},
         "geometry": {"type": "Polygon",
                      "coordinates": [[[0, 0], [6, 0], [6, 4], [0, 4], [0, 0]]]}},
        {"type": "Feature", "properties": {"role": "start"},
         "geometry": {"type": "Point", "coordinates": [1.0, 1.0]}},
    ],
}


def _with(change: Any) -> str:
    doc = copy.deepcopy(BASE)
    change(doc)
    return json.dumps(doc)


def test_the_base_map_loads() -> None:
    m = loads_geojson(json.dumps(BASE), source="m.geojson")
    assert m.name == "room" and len(m.starts) == 1


@pytest.mark.parametrize("kind", ["Bogus", None, 5, "feature", "FeatureCollection"])
def test_a_feature_whose_type_is_not_feature_is_refused(kind: Any) -> None:
    text = _with(lambda d: d["features"][1].__setitem__("type", kind))
    with pytest.raises(MapError, match=r"feature 1: expected a GeoJSON Feature"):
        loads_geojson(text, source="m.geojson")


def test_a_feature_without_type_is_refused() -> None:
    text = _with(lambda d: d["features"][1].pop("type"))
    with pytest.raises(MapError, match="feature 1"):
        loads_geojson(text, source="m.geojson")


@pytest.mark.parametrize("kind", ["Feature", None, "featurecollection"])
def test_the_top_level_must_be_a_feature_collection(kind: Any) -> None:
    with pytest.raises(MapError, match="FeatureCollection"):
        loads_geojson(_with(lambda d: d.__setitem__("type", kind)), source="m.geojson")


@pytest.mark.parametrize("kind", ["GeometryCollection", "Bogus", None, 3])
def test_an_unknown_geometry_type_is_refused(kind: Any) -> None:
    text = _with(lambda d: d["features"][1]["geometry"].__setitem__("type", kind))
    with pytest.raises(MapError, match="geometry type must be one of"):
        loads_geojson(text, source="m.geojson")


@pytest.mark.parametrize(("where", "value"), [
    ("trisearch.name", {"a": 1}), ("trisearch.name", 5), ("trisearch.description", [1]),
    ("properties.name", ["x"]), ("properties.name", True)])
def test_text_members_must_be_strings(where: str, value: Any) -> None:
    def change(d: dict[str, Any]) -> None:
        if where == "properties.name":
            d["features"][0]["properties"]["name"] = value
        else:
            d["trisearch"][where.split(".")[1]] = value
    with pytest.raises(MapError, match=f"{where} must be a string"):
        loads_geojson(_with(change), source="m.geojson")


def test_properties_must_be_an_object_or_null() -> None:
    text = _with(lambda d: d["features"][1].__setitem__("properties", [1]))
    with pytest.raises(MapError, match="'properties' must be an object or null"):
        loads_geojson(text, source="m.geojson")


@pytest.mark.parametrize("member", ["name", "feature"])
def test_a_lone_surrogate_in_a_name_is_one_line_in_report(
        member: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = copy.deepcopy(BASE)
    if member == "name":
        doc["trisearch"]["name"] = "bad \ud800 name"
    else:
        doc["features"][0]["properties"]["name"] = "bad \udfff name"
    path = tmp_path / "m.geojson"
    path.write_text(json.dumps(doc), encoding="ascii")  # \\ud800 escapes: valid JSON text
    out = tmp_path / "rep"
    assert main(["report", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "lone surrogate" in err[0] and "m.geojson" in err[0]
    assert not out.exists()


def test_an_undecodable_file_name_still_gives_a_report(tmp_path: Path) -> None:
    import os

    doc = copy.deepcopy(BASE)
    del doc["trisearch"]["name"]  # the name is the file's stem: b"bad\xffname"
    folder = os.fsencode(tmp_path)
    path = os.path.join(folder, b"bad\xffname.geojson")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(json.dumps(doc))
    out = os.fsdecode(os.path.join(folder, b"rep"))
    assert main(["report", os.fsdecode(path), "--out", out, "--robots", "1", "--seeds", "1",
                 "--algorithms", "s3", "--quiet"]) == 0
    md = Path(out, "report.md").read_text(encoding="utf-8")
    assert "bad\ufffdname" in md


@pytest.mark.parametrize("name", ["bad $x^{ name $\\frac", "\\$ $\\alpha$"])
def test_a_dollar_in_a_name_is_drawn_not_parsed_as_tex(name: str, tmp_path: Path) -> None:
    doc = copy.deepcopy(BASE)
    doc["trisearch"]["name"] = name
    path = tmp_path / "m.geojson"
    path.write_text(json.dumps(doc))
    picture = tmp_path / "m.png"
    assert main(["check", str(path), "--plot", str(picture), "--quiet"]) in (0, 1)
    assert main(["run", str(path), "--robots", "1", "--situation", "2", "--max-loops", "3",
                 "--plot", str(picture)]) == 0
    assert picture.stat().st_size > 1000
