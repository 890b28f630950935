"""Nothing silent (issue 20): which accessible component is searched without starts, what is
dropped, an option to pick another; one message for a start off V_a in both engines, naming
the nearest vertex of V_a."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from trisearch.accessibility import accessibility, components, pick_component
from trisearch.algorithm import World
from trisearch.cli.main import main
from trisearch.errors import InputError
from trisearch.maps import load_map
from trisearch.params import Params

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def two_parts(tmp_path: Path) -> Path:
    """A 12 x 5 m room cut in two by a wall at x = 4: 18 accessible vertices west, 38 east."""
    doc = {"type": "FeatureCollection", "trisearch": {"name": "two-parts", "units": "m"},
           "features": [
               {"type": "Feature", "properties": {"role": "area"}, "geometry": {
                   "type": "Polygon", "coordinates": [[[0, 0], [12, 0], [12, 5], [0, 5],
                                                       [0, 0]]]}},
               {"type": "Feature", "properties": {"role": "obstacle", "name": "wall"},
                "geometry": {"type": "Polygon", "coordinates": [
                    [[4, -0.1], [4.2, -0.1], [4.2, 5.1], [4, 5.1], [4, -0.1]]]}}]}
    path = tmp_path / "two_parts.geojson"
    path.write_text(json.dumps(doc))
    return path


def test_components_are_ranked_measured_and_the_searched_one_marked(two_parts) -> None:
    acc = accessibility(load_map(two_parts), Params())
    comps = components(acc)
    assert [c.vertices for c in comps] == [38, 18]
    assert [c.searched for c in comps] == [True, False]
    assert comps[0].area == pytest.approx(38 * 3 ** 0.5 / 2)
    assert comps[0].centre[0] > 4.2 > 4.0 > comps[1].centre[0]
    picked = pick_component(acc, 2)
    assert picked.V_a == comps[1].members and len(picked.V_a) == 18
    with pytest.raises(InputError, match="--component 3: the map has 2 accessible"):
        pick_component(acc, 3)


def test_check_says_which_component_is_searched_and_what_is_dropped(two_parts, capsys) -> None:
    main(["check", str(two_parts)])
    out = capsys.readouterr().out
    assert "|V_a| = 38" in out
    assert "V_a is component 1 (38 vertices" in out and "the map has no starts: the largest" \
        in out
    assert "not searched: 1 component(s), about 15.6 m^2: component 2 (18 vertices" in out
    assert "--component N" in out
    main(["check", str(two_parts), "--json"])
    cov = next(r for r in json.loads(capsys.readouterr().out) if r["id"] == "coverage")
    assert [(c["number"], c["vertices"], c["searched"]) for c in cov["components"]] == [
        (1, 38, True), (2, 18, False)]
    main(["check", str(two_parts), "--component", "2"])
    assert "|V_a| = 18" in capsys.readouterr().out


@pytest.mark.parametrize("args,message", [
    (["--component", "3"], "--component 3: the map has 2 accessible component(s)"),
    (["--component", "0"], "choose 1 to 2"),
])
def test_a_component_that_does_not_exist_is_bad_input(two_parts, args, message, capsys
                                                      ) -> None:
    for cmd in (["check", str(two_parts)], ["verify", str(two_parts), "--examples", "1",
                                            "--quiet"]):
        assert main([*cmd, *args]) == 2
        err = capsys.readouterr().err.strip()
        assert message in err and len(err.splitlines()) == 1, err


def test_component_on_a_map_with_starts_is_bad_input(capsys) -> None:
    assert main(["check", str(ROOT / "examples" / "two_rooms.geojson"), "--component", "1"]) == 2
    assert "the map has starts" in capsys.readouterr().err


def test_verify_searches_the_component_picked_and_lists_them_in_json(two_parts, tmp_path,
                                                                      capsys) -> None:
    code = main(["verify", str(two_parts), "--component", "2", "--robots", "1", "--examples",
                 "2", "--algorithms", "s3", "--situation", "2", "--quiet", "--json", "--out",
                 str(tmp_path / "v")])
    doc = json.loads(capsys.readouterr().out)
    assert code == doc["exit_status"]
    assert [(c["number"], c["searched"]) for c in doc["components"]] == [(1, False), (2, True)]
    assert "V_a is component 2 (18 vertices" in doc["components_note"]
    assert doc["absorption_bound"] == 80 * 18 * 54 + 10 * 18 * 2  # |V_a| = 18, one robot


@pytest.mark.parametrize("start,why", [
    ((1.3, 1.0), "is not on a grid vertex (grid origin (1, 1), a = 1 m)"),
    ((0.0, 1.0), "is not an accessible vertex of V_a"),
])
def test_a_start_off_v_a_gets_one_message_in_both_engines(start, why) -> None:
    from trisearch.kernel.world import KernelWorld

    m = load_map(ROOT / "examples" / "two_rooms.geojson").with_(starts=(start,))
    messages = []
    for build in (World.build, KernelWorld.build):
        with pytest.raises(InputError) as exc:
            build(m, Params())
        messages.append(str(exc.value))
    assert messages[0] == messages[1], messages
    assert why in messages[0]
    assert "the nearest vertex of V_a is (1, 1)" in messages[0]


def test_check_says_where_the_grid_origin_comes_from(two_parts, capsys) -> None:
    """Starts move the grid of a map that sets no origin: check says so (for the starts the
    run will use), with and without --suggest."""
    main(["check", str(two_parts)])
    assert "grid origin (0, 0), the lower-left corner of A" in capsys.readouterr().out
    main(["check", str(two_parts), "--start", "1,1"])
    out = capsys.readouterr().out
    assert "grid origin (1, 1), the first start's" in out and "other starts move" in out
    main(["check", str(ROOT / "examples" / "two_rooms.geojson"), "--suggest"])
    assert "grid origin (1, 1), set by the map" in capsys.readouterr().out


def test_the_maps_own_starts_are_snapped_like_start_flags(tmp_path, capsys) -> None:
    """A start of the map's own that is off its grid vertex is moved to the nearest one by
    check, verify and report, as --start X,Y is, and the move is said with its distance."""
    from trisearch.maps.model import snap_starts

    doc = json.loads((ROOT / "examples" / "two_rooms.geojson").read_text())
    for f in doc["features"]:
        if f["properties"].get("role") == "start":
            f["geometry"]["coordinates"] = [[1.0, 1.0], [2.2, 1.1]]
    path = tmp_path / "offgrid.geojson"
    path.write_text(json.dumps(doc))
    m = load_map(path)
    snapped, dists = snap_starts(m, 1.0)
    assert snapped.starts == ((1.0, 1.0), (2.0, 1.0)) and dists[0] == 0
    assert dists[1] == pytest.approx((0.2 ** 2 + 0.1 ** 2) ** 0.5)
    flag, _ = snap_starts(m.with_(starts=((1.0, 1.0), (2.0, 1.0))), 1.0)
    assert flag.starts == snapped.starts  # what --start 2.2,1.1 gives
    said = "start 1 (2.2, 1.1) -> (2, 1) (0.224 m)"
    main(["check", str(path)])
    out = capsys.readouterr().out
    assert said in out and "start 1 at (2.2, 1.1) is not on a grid vertex" not in out
    main(["check", str(path), "--json"])
    r22 = next(r for r in json.loads(capsys.readouterr().out) if r["id"] == "2.2")
    assert [(m["start"], m["to"]) for m in r22["starts_snapped"]] == [(1, [2.0, 1.0])]
    code = main(["verify", str(path), "--robots", "2", "--starts", "map", "--examples", "1",
                 "--algorithms", "s3", "--situation", "2", "--out", str(tmp_path / "v")])
    captured = capsys.readouterr()
    assert code in (0, 1) and said in captured.out + captured.err
    for engine in ("reference", "kernel"):  # run snaps them too, in both engines
        assert main(["run", str(path), "--robots", "2", "--situation", "2", "--engine", engine,
                     "--json"]) == 0
        captured = capsys.readouterr()
        assert said in captured.err
        assert json.loads(captured.out)["starts"] == [[0, 0], [1, 0]]  # = --start 2,1's


@pytest.mark.parametrize("name", ["paper-fig1", "tb3-sandbox", "corridor", "two_rooms",
                                  "small_warehouse"])
def test_starts_verify_draws_pass_the_checkers_2_2(name) -> None:
    """verify draws starts within D(m) of a corner of A; the corners are the ones Ass. 2.2's
    checker reads (same reach), so a drawn start set never makes verify blame the map for 2.2
    (seen on nav2's smoothers_world: 5.707 m from the checker's corner, D = 5.625 m)."""
    from trisearch.assumptions import check_2_2
    from trisearch.maps import load_builtin
    from trisearch.strategies import MapSpace

    m = (load_map(ROOT / "examples" / f"{name}.{'yaml' if 'ware' in name else 'geojson'}")
         if name in ("two_rooms", "small_warehouse") else load_builtin(name))
    space = MapSpace.of(m.with_(starts=()))
    for robots in (1, 2, 4):
        for group in space.start_groups(robots):
            far = group[-robots:]  # the farthest the draw can take
            case_map = space.search_map.with_(starts=tuple(space.acc.grid.point(v)
                                                          for v in far))
            res = check_2_2(case_map, space.params)
            assert res.holds, (robots, res.detail)
