"""The checker on drawn maps: obstacles as drawn, passages not pixels (issue 12)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from shapely.geometry import Point, box

from trisearch.assumptions import check_2_1, check_2_4, check_all
from trisearch.maps.model import SearchMap
from trisearch.maps.rosmap import load_rosmap
from trisearch.params import Params

FREE, OCC = 254, 0


def write_map(tmp: Path, img: np.ndarray, resolution: float, name: str = "m") -> Path:
    """A map_server YAML + PGM of ``img`` (row 0 = top) at ``resolution``."""
    Image.fromarray(img).save(tmp / f"{name}.pgm")
    path = tmp / f"{name}.yaml"
    path.write_text(f"image: {name}.pgm\nresolution: {resolution!r}\norigin: [0.0, 0.0, 0.0]\n"
                    "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return path


def walled(h: int, w: int) -> np.ndarray:
    img = np.full((h, w), FREE, dtype=np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = OCC
    return img


def test_two_boxes_one_pixel_apart_are_two_obstacles_and_a_one_pixel_passage(
        tmp_path: Path) -> None:
    img = walled(40, 60)
    img[15:25, 20:30] = OCC
    img[15:25, 31:41] = OCC  # one free column between them
    m = load_rosmap(write_map(tmp_path, img, 0.05), simplify_tolerance=0.0)
    assert len(m.obstacles) == 2
    p = Params(a=0.35, r_rob=0.105, e=0.025, r_safe=0.13, r_st=0.48, r_so=0.48, r_c=0.725)
    r = check_2_4(m, p)
    assert not r.holds
    ones = [pl for pl in r.places if abs(pl["width"] - 0.05) < 1e-9]
    assert len(ones) == 1 and len(ones[0]["between"]) == 2 and not ones[0]["passable"]
    assert r.measured == pytest.approx(0.05)
    img[15:25, 30] = OCC  # closing the gap: one box, no passage of one pixel
    m2 = load_rosmap(write_map(tmp_path, img, 0.05), simplify_tolerance=0.0)
    assert len(m2.obstacles) == 1
    assert all(pl["width"] is None or pl["width"] > 0.05 + 1e-9
               for pl in check_2_4(m2, p).places)


def rows_of_boxes(tmp_path: Path) -> Path:
    img = walled(140, 240)
    for k in range(6):  # 1 m boxes, 0.3 m apart, two rows 0.9 m (18 px) apart
        c0 = 30 + k * 26
        img[40:60, c0:c0 + 20] = OCC
        img[78:98, c0:c0 + 20] = OCC
    return write_map(tmp_path, img, 0.05)


def test_two_rows_of_boxes_give_a_passage_per_facing_pair(tmp_path: Path) -> None:
    """A passage is a gap between two boundary parts (issue 20): the corridor between the
    rows is one 0.9 m gap per pair of facing boxes, each slot in a row one 0.3 m gap."""
    m = load_rosmap(rows_of_boxes(tmp_path), simplify_tolerance=0.0)
    assert len(m.obstacles) == 12
    p = Params(a=0.6, r_rob=0.15, e=0.05, r_safe=0.2, r_st=0.8, r_so=0.8, r_c=1.25)
    r = check_2_4(m, p)  # w = 1.0 m
    corridor = [pl for pl in r.places if abs(pl["width"] - 0.9) < 1e-9]
    assert len(corridor) == 6  # the corridor between the rows, once per facing pair
    assert all(len(pl["between"]) == 2 and pl["length"] < 1.0 for pl in corridor)
    gaps = [pl for pl in r.places if abs(pl["width"] - 0.3) < 1e-9]
    assert len(gaps) == len(r.places) - 6 == 10  # the slots between neighbouring boxes
    widths = [pl["width"] for pl in r.places]
    assert widths == sorted(widths, reverse=True)  # widest first
    assert len(r.witnesses) == len(r.places)
    small = Params(a=0.1, r_rob=0.05, e=0.02, r_safe=0.07, r_st=0.3, r_so=0.3, r_c=0.45)
    assert check_2_4(m, small).holds  # w = 0.24 m < 0.3 m: every passage is wide enough
    assert not check_2_4(m, small.replace(a=0.17)).holds  # w = 0.31 m > 0.3 m


def test_max_witnesses_limits_what_is_printed_not_what_is_counted(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    y = str(rows_of_boxes(tmp_path))
    flags = ["--a", "0.6", "--r-rob", "0.15", "--e", "0.05", "--r-safe", "0.2", "--r-st", "0.8",
             "--r-so", "0.8", "--r-c", "1.25"]
    _, out, _ = run_cli(capsys, "check", y, *flags, "--json")
    n = {r["id"]: r for r in json.loads(out)}["2.4"]["witness_count"]
    assert n >= 6
    _, out, _ = run_cli(capsys, "check", y, *flags, "--max-witnesses", "2")
    assert f"{n} places in all, 2 shown" in out
    assert f"{n} passage(s) not wider than" in out


def test_touching_vector_obstacles_violate_2_1_and_are_merged_for_the_rest() -> None:
    area = Point(10, 10).buffer(9.0, quad_segs=64)
    m = SearchMap(area=area, obstacles=(box(8, 8, 10, 10), box(10, 10, 12, 12)),
                  starts=((5.0, 10.0),)).validate()
    p = Params()
    results = {r.id: r for r in check_all(m, p)}
    assert not results["2.1"].holds
    assert results["2.1"].to_json()["merged"] == [["obstacle 0", "obstacle 1"]]
    assert results["2.4"].holds  # the corner contact is no passage of width zero
    assert results["2.4"].measured is None or results["2.4"].measured > 0.5
    assert check_2_1(m.with_(obstacles=(box(8, 8, 10, 10), box(10.5, 10, 12, 12)))).holds


# -- 2.2 near a corner, judged on the boundary's turning ------------------------------------


def _rounded_box(x0: float, y0: float, x1: float, y1: float, r: float):
    return box(x0 + r, y0 + r, x1 - r, y1 - r).buffer(r, quad_segs=32)


def test_rounded_corner_off_the_hull_counts_as_a_corner_for_2_2() -> None:
    from trisearch.assumptions import check_2_2
    from trisearch.assumptions.initial import area_corners

    small = _rounded_box(0, 2, 6, 8, 1.5)  # a small room, corners rounded with r = 1.5 m
    big = _rounded_box(14, 0, 30, 10, 1.5)  # a taller room: the small room's right corners
    corridor = box(5, 4.2, 15, 5.8)         # are off the convex hull of the dumbbell
    area = small.union(corridor).union(big)
    hull_pts = shapely_coords(area.convex_hull)
    assert not any(abs(x - 5.56) < 0.2 and abs(y - 7.56) < 0.2 for x, y in hull_pts)
    p = Params()
    starts = ((5.0, 7.0), (4.0, 7.0))  # near the rounded top-right corner of the small room
    m = SearchMap(area=area, starts=starts).validate()
    r = check_2_2(m, p)
    assert r.holds, r.detail
    corners = area_corners(area, 1.0)
    assert any(abs(x - 5.0) < 0.6 and abs(y - 7.0) < 0.6 for x, y in corners)
    far = SearchMap(area=area, starts=((22.0, 5.0), (23.0, 5.0))).validate()
    assert not check_2_2(far, p).holds  # the middle of the big room is near no corner


def shapely_coords(geom) -> list[tuple[float, float]]:
    import shapely

    return [tuple(c) for c in shapely.get_coordinates(geom)]


# -- tolerances in the open ------------------------------------------------------------------


def test_circle_of_radius_1_28_holds_2_8_only_within_tolerance() -> None:
    from trisearch.assumptions import check_2_8

    area = Point(0, 0).buffer(1.28, quad_segs=64)
    r = check_2_8(SearchMap(area=area), Params(r_st=1.3))
    assert r.holds and r.within_tolerance and r.measured < 1.3
    assert r.tolerance == pytest.approx(0.02 * 1.3)
    assert r.to_json()["within_tolerance"] is True
    exact = check_2_8(SearchMap(area=Point(0, 0).buffer(1.4, quad_segs=64)), Params(r_st=1.3))
    assert exact.holds and not exact.within_tolerance
    assert not check_2_8(SearchMap(area=Point(0, 0).buffer(1.25, quad_segs=64)),
                         Params(r_st=1.3)).holds  # 1.25 < 0.98 x 1.3 = 1.274


def test_tb3_sandbox_2_8_says_it_holds_only_within_tolerance() -> None:
    from trisearch.assumptions import check_2_8
    from trisearch.maps import load_builtin

    p = Params.from_toml(Path(__file__).parent.parent / "examples" / "tb3_burger.toml")
    r = check_2_8(load_builtin("tb3-sandbox"), p)
    assert r.holds and r.within_tolerance and r.measured < p.r_st
    assert r.extra["scale"] == pytest.approx(max(p.r_st / 2, 8 * 0.05))
    assert 0 < r.extra["smallest_visible_turn_deg"] < 90


# -- our motion clearance M.1 ----------------------------------------------------------------


def test_motion_clearance_fails_at_0_45_and_holds_at_0_43() -> None:
    from trisearch.assumptions import check_motion_clearance

    bad = check_motion_clearance(None, Params(a=1.0, r_rob=0.45, e=0.05, r_safe=0.5))
    assert not bad.holds and bad.id == "M.1"
    assert bad.measured == pytest.approx(3 ** 0.5 / 2) and bad.required == pytest.approx(0.9)
    assert "0.433" in bad.to_change and "1.039" in bad.to_change
    ok = check_motion_clearance(None, Params(a=1.0, r_rob=0.43, e=0.05, r_safe=0.5))
    assert ok.holds and not ok.within_tolerance and not ok.to_change
    edge = check_motion_clearance(None, Params(a=1.0, r_rob=3 ** 0.5 / 4, e=0.05, r_safe=0.5))
    assert edge.holds


# -- the command line: starts, targets, warnings ---------------------------------------------

EXAMPLES = Path(__file__).parent.parent / "examples"


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    from trisearch.cli.main import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_run_in_situation_1_on_a_map_without_targets_is_bad_input(
        capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(capsys, "run", "--builtin", "tb3-sandbox", "--config",
                             str(EXAMPLES / "tb3_burger.toml"))
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1
    assert "--target" in err and "--situation 2" in err


def test_run_warns_when_motion_clearance_fails(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["run", "--builtin", "paper-fig1", "--robots", "2", "--max-loops", "3", "--json"]
    code, _, err = run_cli(capsys, *argv, "--r-rob", "0.45", "--r-safe", "0.5")
    assert code == 0
    lines = [ln for ln in err.splitlines() if "M.1" in ln]
    assert len(lines) == 1 and "overlap mid-move" in lines[0] and "collision count" in lines[0]
    code, _, err = run_cli(capsys, *argv, "--r-rob", "0.43", "--r-safe", "0.5")
    assert code == 0 and "M.1" not in err


def test_start_and_target_flags_give_v_a_the_component_of_the_starts(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    img = walled(40, 80)
    img[:, 40] = OCC  # two rooms, no door: the right one is smaller
    img[1:-1, 41:60] = OCC
    y = write_map(tmp_path, img, 0.1)
    code, out, _ = run_cli(capsys, "check", str(y), "--json")
    base = {r["id"]: r for r in json.loads(out)}
    code, out, err = run_cli(capsys, "check", str(y), "--start", "6.5,2.0", "--start",
                             "6.5,2.5", "--target", "7,3", "--json")
    res = {r["id"]: r for r in json.loads(out)}
    assert res["coverage"]["V_a"] < base["coverage"]["V_a"]  # the small room's V_a
    code, out, err = run_cli(capsys, "check", str(y), "--start", "4.05,2")  # on a wall
    assert code == 2 and "start" in err and len(err.strip().splitlines()) == 1
    code, _, err = run_cli(capsys, "check", str(y), "--target", "abc")
    assert code == 2 and "X,Y" in err


def test_trisearch_block_in_the_map_yaml_gives_starts_and_targets(tmp_path: Path) -> None:
    from trisearch.errors import MapError

    img = walled(40, 60)
    y = write_map(tmp_path, img, 0.1)
    y.write_text(y.read_text() + "trisearch:\n  starts: [[1.0, 1.0], [1.5, 1.0]]\n"
                 "  targets: [[4.0, 3.0]]\n")
    m = load_rosmap(y)
    assert m.starts == ((1.0, 1.0), (1.5, 1.0)) and m.targets == ((4.0, 3.0),)
    y.write_text(y.read_text().replace("[4.0, 3.0]", "[4.0, 'x']"))
    with pytest.raises(MapError, match=r"trisearch.targets\[0\]"):
        load_rosmap(y)
    y.write_text(y.read_text().replace("targets: [[4.0, 'x']]", "target: []"))
    with pytest.raises(MapError, match="unknown key"):
        load_rosmap(y)


# -- --suggest -------------------------------------------------------------------------------


def _corridor_map(width: float) -> SearchMap:
    area = box(3, 3, 27, 17).buffer(3, quad_segs=32)  # a room with corners of radius 3 m
    obs = (box(5, 3, 25, 10 - width / 2), box(5, 10 + width / 2, 25, 17))
    return SearchMap(area=area, obstacles=obs, starts=((1.0, 1.5),)).validate()


def test_suggest_on_a_corridor_gives_the_exact_a_bound() -> None:
    from trisearch.assumptions.suggest import suggest

    p = Params()  # r_safe = 0.3
    for width in (1.5, 1.9):
        s = suggest(_corridor_map(width), p)
        assert s.a_max == pytest.approx(width - 2 * p.r_safe, abs=1e-9) and s.a_max_strict
        assert s.a < s.a_max and s.all_hold, s.text()
        at = p.replace(a=s.a_max, r_st=s.a_max + p.r_safe, r_so=s.a_max + p.r_safe,
                       r_c=2 * s.a_max + p.e)
        assert not check_2_4(_corridor_map(width), at).holds  # not at the bound: strict
    narrow = suggest(_corridor_map(0.5), p)  # narrower than 2 r_safe: no a at all
    assert narrow.a_max is None and "2 r_safe" in narrow.why_none


def test_check_suggest_prints_the_bound(capsys: pytest.CaptureFixture[str],
                                        tmp_path: Path) -> None:
    from trisearch.maps import dump_geojson

    path = tmp_path / "corridor.geojson"
    dump_geojson(_corridor_map(1.5), path)
    code, out, _ = run_cli(capsys, "check", str(path), "--suggest")
    assert code == 0 and "a < 0.9 m" in out and "all 10 checks hold" in out


# -- the shipped real map --------------------------------------------------------------------


def test_small_warehouse_example_loads_with_its_starts_and_targets(
        capsys: pytest.CaptureFixture[str]) -> None:
    path = EXAMPLES / "small_warehouse.yaml"
    assert (EXAMPLES / "small_warehouse.png").stat().st_size < 300_000
    m = load_rosmap(path)
    assert len(m.starts) == 3 and len(m.targets) == 4
    code, out, _ = run_cli(capsys, "check", str(path), "--config",
                           str(EXAMPLES / "tb3_burger.toml"), "--json")
    res = {r["id"]: r for r in json.loads(out)}
    assert code == 1
    assert res["2.1"]["holds"] and res["2.2"]["holds"] and res["M.1"]["holds"]
    r24 = res["2.4"]
    assert r24["witness_count"] == len(r24["witnesses"]) == len(r24["places"]) > 0
    assert r24["to_change"]
    widths = [pl["width"] for pl in r24["places"] if pl["width"] is not None]
    assert widths == sorted(widths, reverse=True)


# -- pictures that show the margins ----------------------------------------------------------


def test_margins_are_highlighted_even_when_everything_holds(tmp_path: Path) -> None:
    from trisearch.accessibility import accessibility
    from trisearch.maps import load_builtin
    from trisearch.plotting.check import COLOURS, plot_check

    m, p = load_builtin("paper-fig1"), Params()
    acc = accessibility(m, p)
    results = check_all(m, p, acc=acc)
    assert all(r.holds for r in results)
    by_id = {r.id: r for r in results}
    (h24,) = by_id["2.4"].highlights
    assert h24.geometry.length == pytest.approx(by_id["2.4"].measured)
    (h28,) = by_id["2.8"].highlights
    assert h28.geometry.geom_type == "Point"
    assert by_id["coverage"].to_json()["V_a"] == len(acc.V_a)
    assert set(COLOURS) >= {r.id for r in results}
    assert len(set(COLOURS.values())) == len(COLOURS)
    png = tmp_path / "fig1.png"
    plot_check(m, acc, results, png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_sub_pixel_gap_within_one_obstacle_is_no_passage_but_a_pixel_gap_is() -> None:
    def slotted(gap: float, res: float | None) -> SearchMap:
        ob = box(2, 2, 6, 6).difference(box(4 - gap / 2, 3, 4 + gap / 2, 6.5))  # one ring
        return SearchMap(area=box(0, 0, 12, 10), obstacles=(ob,), raster_resolution=res)

    p = Params()

    def slot_places(m: SearchMap) -> list[dict]:
        return [pl for pl in check_2_4(m, p).places if pl.get("width", 1) < 0.1]

    assert slot_places(slotted(0.04, 0.05)) == []  # narrower than a pixel: drawing artefact
    (wide,) = slot_places(slotted(0.06, 0.05))  # wider than a pixel: a (dead-end) passage
    assert wide["width"] == pytest.approx(0.06) and not wide["passable"]
    (vec,) = slot_places(slotted(0.04, None))  # on a vector map every gap counts
    assert vec["width"] == pytest.approx(0.04)
