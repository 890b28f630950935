"""ROS map_server maps (YAML + PGM/PNG): cell rules, exact tracing, components, errors."""

from __future__ import annotations

import math
from collections.abc import Callable
from importlib import resources
from pathlib import Path

import networkx as nx
import numpy as np
import pytest
import shapely
from PIL import Image
from shapely.geometry import Point, box

from trisearch.accessibility import accessibility
from trisearch.errors import MapError
from trisearch.maps import load_map
from trisearch.maps.builtin import tb3_sandbox
from trisearch.maps.outline import _label_runs, _runs
from trisearch.maps.rosmap import (
    free_cells,
    load_rosmap,
    occupancy_grid,
    read_rosmap_yaml,
)
from trisearch.params import Params

FREE, OCC, UNK = 254, 0, 205  # the values map_saver writes


def write_map(
    tmp: Path,
    pixels: np.ndarray | Image.Image,
    *,
    name: str = "m",
    ext: str = "pgm",
    resolution: float = 1.0,
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
    negate: int = 0,
    occupied_thresh: float = 0.65,
    free_thresh: float = 0.196,
    mode: str | None = None,
) -> Path:
    """Write ``pixels`` (row 0 = top) and a map_server YAML beside it; return the YAML path."""
    img = pixels if isinstance(pixels, Image.Image) else Image.fromarray(np.asarray(pixels))
    img.save(tmp / f"{name}.{ext}")
    lines = [
        f"image: {name}.{ext}",
        f"resolution: {resolution!r}",
        f"origin: [{origin[0]!r}, {origin[1]!r}, {origin[2]!r}]",
        f"negate: {negate}",
        f"occupied_thresh: {occupied_thresh!r}",
        f"free_thresh: {free_thresh!r}",
    ]
    if mode is not None:
        lines.append(f"mode: {mode}")
    path = tmp / f"{name}.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def grid(rows: list[str]) -> np.ndarray:
    """Pixels from text: ``.`` free, ``#`` occupied, ``?`` unknown."""
    lut = {".": FREE, "#": OCC, "?": UNK}
    return np.array([[lut[c] for c in r] for r in rows], dtype=np.uint8)


# -- tb3 sandbox -----------------------------------------------------------------------------

TB3_FREE_PIXELS = 7903  # all free pixels in the image (254)
TB3_ROOM_PIXELS = 7895  # the room; the other 8 are specks in 5 tiny components


def test_tb3_sandbox_builtin() -> None:
    m = tb3_sandbox()
    assert m.name == "tb3-sandbox" and m.source == "builtin:tb3-sandbox"
    assert m.area.is_valid and m.area.geom_type == "Polygon"
    assert m.raster_resolution == 0.05
    # The image shows nine pillars (rings of occupied pixels, unknown inside) in a 3 x 3 array.
    assert len(m.obstacles) == 9
    cents = np.array([(o.centroid.x, o.centroid.y) for o in m.obstacles])
    for axis in (0, 1):
        levels = np.sort(cents[:, axis])
        groups = np.split(levels, np.flatnonzero(np.diff(levels) > 0.5) + 1)
        assert [len(g) for g in groups] == [3, 3, 3]
        assert np.allclose(np.diff([g.mean() for g in groups]), 1.1, atol=0.1)
    for o in m.obstacles:
        w, h = o.bounds[2] - o.bounds[0], o.bounds[3] - o.bounds[1]
        assert 0.3 <= w <= 0.45 and 0.3 <= h <= 0.45  # a pillar about 0.35 m across
        assert 0.08 < o.area < 0.12
        assert m.area.contains(o)
    # Free area against the pixel count, within the simplification error (tolerance res/2).
    res = 0.05
    exact = TB3_ROOM_PIXELS * res**2
    perimeter = m.area.length + sum(o.length for o in m.obstacles)
    assert abs(m.free_space.area - exact) <= res / 2 * perimeter
    assert abs(m.free_space.area - exact) < 0.01 * exact
    assert 15.0 < m.free_space.area < 25.0
    assert TB3_FREE_PIXELS * res**2 - m.free_space.area < 0.1


def test_tb3_yaml_path_and_exact_outline() -> None:
    ref = resources.files("trisearch.maps") / "data" / "tb3_sandbox.yaml"
    with resources.as_file(ref) as p:
        meta = read_rosmap_yaml(p)
        assert int(free_cells(meta).sum()) == TB3_FREE_PIXELS
        m = load_rosmap(p)
        exact = load_rosmap(p, simplify_tolerance=0)
        via_load_map = load_map(p)
    assert m.name == "tb3_sandbox" and m.source == str(p)
    assert via_load_map.area.equals(m.area)
    assert exact.free_space.area == pytest.approx(TB3_ROOM_PIXELS * 0.05**2, rel=1e-9)
    # Simplification drops vertices but never moves the outline by more than the tolerance.
    assert shapely.get_num_coordinates(m.area) < shapely.get_num_coordinates(exact.area)
    assert m.area.hausdorff_distance(exact.area) <= 0.025 + 1e-9
    for ob in m.obstacles:
        assert ob.is_valid


def test_tb3_accessibility_with_default_params() -> None:
    acc = accessibility(tb3_sandbox(), Params())
    assert len(acc.accessible_vertices) > 0
    assert len(acc.V_a) > 0


def test_tb3_start_selects_and_is_recorded() -> None:
    ref = resources.files("trisearch.maps") / "data" / "tb3_sandbox.yaml"
    with resources.as_file(ref) as p:
        m = load_rosmap(p, start=(-2.0, -0.5))
        assert m.starts == ((-2.0, -0.5),)
        with pytest.raises(MapError, match=r"start \(-9, -9\)"):
            load_rosmap(p, start=(-9.0, -9.0))  # unknown area outside the room


# -- cell rules ------------------------------------------------------------------------------


def test_trinary_thresholds_are_strict_on_both_sides(tmp_path: Path) -> None:
    # value 204: p = 51/255 = 0.2 exactly; 205: p < 0.2.  value 51: p = 0.8; 50: p > 0.8.
    row = np.array([[205, 204, 51, 50]], dtype=np.uint8)
    y = write_map(tmp_path, row, free_thresh=0.2, occupied_thresh=0.8)
    assert occupancy_grid(read_rosmap_yaml(y)).tolist() == [[0, -1, -1, 100]]
    assert free_cells(read_rosmap_yaml(y)).tolist() == [[True, False, False, False]]


def test_negate_swaps_black_and_white(tmp_path: Path) -> None:
    # negate: p = value/255; value 51 gives p = 0.2 (not < 0.2), 50 is free, 205 > 0.8 occupied,
    # 204 gives p = 0.8 (not > 0.8).  Without negate 51 gives p = 0.8 and 204 gives p = 0.2.
    row = np.array([[0, 50, 51, 204, 205, 255]], dtype=np.uint8)
    y = write_map(tmp_path, row, negate=1, free_thresh=0.2, occupied_thresh=0.8)
    assert occupancy_grid(read_rosmap_yaml(y)).tolist() == [[0, 0, -1, -1, 100, 100]]
    y0 = write_map(tmp_path, row, name="plain", negate=0, free_thresh=0.2, occupied_thresh=0.8)
    assert occupancy_grid(read_rosmap_yaml(y0)).tolist() == [[100, 100, -1, -1, 0, 0]]


def test_negate_map_traces_the_dark_area(tmp_path: Path) -> None:
    img = np.full((4, 6), 255, dtype=np.uint8)
    img[1:3, 1:5] = 0  # black = free with negate
    m = load_rosmap(write_map(tmp_path, img, negate=1))
    assert m.area.equals(box(1, 1, 5, 3))


def test_scale_mode_alpha_and_intermediate_values(tmp_path: Path) -> None:
    rgba = np.array([[
        (254, 254, 254, 255),  # opaque white: free
        (254, 254, 254, 128),  # translucent: unknown in scale mode
        (153, 153, 153, 255),  # p = 0.4: rint((0.4 - 0.2) / 0.6 * 100) = 33
        (0, 0, 0, 255),        # occupied
        (255, 255, 0, 255),    # mean 170: p = 1/3 -> 22
    ]], dtype=np.uint8)
    y = write_map(tmp_path, Image.fromarray(rgba, "RGBA"), ext="png", mode="scale",
                  free_thresh=0.2, occupied_thresh=0.8)
    meta = read_rosmap_yaml(y)
    assert meta.mode == "scale"
    assert occupancy_grid(meta).tolist() == [[0, -1, 33, 100, 22]]
    assert free_cells(meta).tolist() == [[True, False, False, False, False]]


def test_trinary_averages_alpha_in(tmp_path: Path) -> None:
    rgba = np.array([[
        (254, 254, 254, 255),  # (762 + 255) / 4 = 254.25: free
        (254, 254, 254, 0),    # (762 + 0) / 4 = 190.5: p = 0.253 -> unknown
        (0, 0, 0, 0),          # p = 1: occupied
        (255, 0, 0, 255),      # (255 + 255) / 4 = 127.5: p = 0.5 -> unknown
    ]], dtype=np.uint8)
    y = write_map(tmp_path, Image.fromarray(rgba, "RGBA"), ext="png")
    assert occupancy_grid(read_rosmap_yaml(y)).tolist() == [[0, -1, 100, -1]]
    la = np.array([[(254, 255), (254, 0)]], dtype=np.uint8)
    y2 = write_map(tmp_path, Image.fromarray(la, "LA"), name="la", ext="png")
    assert occupancy_grid(read_rosmap_yaml(y2)).tolist() == [[0, -1]]


def test_colour_channels_are_averaged(tmp_path: Path) -> None:
    rgb = np.array([[(254, 254, 254), (255, 0, 0), (255, 255, 0), (0, 0, 0)]], dtype=np.uint8)
    # means 254, 85 (p = 0.667 > 0.65), 170 (p = 0.333), 0
    y = write_map(tmp_path, Image.fromarray(rgb, "RGB"), ext="png")
    assert occupancy_grid(read_rosmap_yaml(y)).tolist() == [[0, 100, -1, 100]]


def test_raw_mode_values_are_occupancy_percent(tmp_path: Path) -> None:
    row = np.array([[0, 19, 20, 100, 101, 255]], dtype=np.uint8)
    for negate in (0, 1):  # nav2 ignores negate in raw mode
        y = write_map(tmp_path, row, name=f"raw{negate}", mode="RAW", negate=negate,
                      free_thresh=0.2)
        meta = read_rosmap_yaml(y)
        assert meta.mode == "raw"
        assert occupancy_grid(meta).tolist() == [[0, 19, 20, 100, -1, -1]]
        assert free_cells(meta).tolist() == [[True, True, False, False, False, False]]


def test_sixteen_bit_png(tmp_path: Path) -> None:
    row = np.array([[65535, 0, 40000]], dtype=np.uint16)  # 40000: p = 0.39 -> unknown
    y = write_map(tmp_path, Image.fromarray(row), ext="png")
    assert occupancy_grid(read_rosmap_yaml(y)).tolist() == [[0, 100, -1]]


def test_pgm_and_png_agree(tmp_path: Path) -> None:
    img = grid(["#######", "#..?..#", "#.....#", "#######"])
    a = load_rosmap(write_map(tmp_path, img, name="a", ext="pgm"))
    b = load_rosmap(write_map(tmp_path, img, name="b", ext="png"))
    assert a.area.equals(b.area) and len(a.obstacles) == len(b.obstacles) == 0


# -- tracing ---------------------------------------------------------------------------------


def test_exact_pixel_boundaries_with_origin(tmp_path: Path) -> None:
    img = grid([
        "#####",
        "#...#",
        "#...#",
        "#####",
    ])
    ox, oy, res = 1.5, -2.0, 0.25
    m = load_rosmap(write_map(tmp_path, img, resolution=res, origin=(ox, oy, 0.0)))
    h = img.shape[0]
    # free pixels: cols 1..3, rows 1..2; x in [ox + 1 res, ox + 4 res], y from the bottom
    expected = box(ox + 1 * res, oy + (h - 1 - 2) * res, ox + 4 * res, oy + (h - 1) * res)
    assert m.area.equals(expected)
    assert m.area.bounds == (1.75, -1.75, 2.5, -1.25)
    assert m.raster_resolution == res and m.name == "m" and m.starts == ()


def test_unknown_cells_are_obstacles_and_holes_become_obstacles(tmp_path: Path) -> None:
    img = grid([
        "??????????",
        "?........?",
        "?.##.....?",
        "?.##..?..?",
        "?........?",
        "??????????",
    ])
    m = load_rosmap(write_map(tmp_path, img))
    assert m.area.equals(box(1, 1, 9, 5))
    assert len(m.obstacles) == 2
    # sorted top to bottom: the 2x2 occupied block (rows 2-3), then the unknown pixel (row 3)
    assert m.obstacles[0].equals(box(2, 2, 4, 4))
    assert m.obstacles[1].equals(box(6, 2, 7, 3))
    assert m.obstacle_names[0] == "hole 0 near (3, 3)"
    assert m.obstacle_label(1).startswith("hole 1 near (")
    assert m.free_space.area == (img == FREE).sum()


def test_largest_component_unless_start_picks_another(tmp_path: Path) -> None:
    img = grid([
        "##########",
        "#..#.....#",
        "#..#.....#",
        "#..#.....#",
        "##########",
    ])
    y = write_map(tmp_path, img, origin=(10.0, 20.0, 0.0))
    assert load_rosmap(y).area.equals(box(14, 21, 19, 24))
    m = load_rosmap(y, start=(11.5, 22.5))
    assert m.area.equals(box(11, 21, 13, 24)) and m.starts == ((11.5, 22.5),)
    with pytest.raises(MapError, match=r"start \(13\.5, 22\.5\) is not in a free cell"):
        load_rosmap(y, start=(13.5, 22.5))  # on the wall


def test_diagonal_pixels_are_not_connected(tmp_path: Path) -> None:
    img = grid([
        "#####",
        "#.###",
        "##..#",
        "#####",
    ])
    y = write_map(tmp_path, img)
    assert load_rosmap(y).area.equals(box(2, 1, 4, 2))
    # a start on the shared corner belongs to both pixels; the larger component wins
    assert load_rosmap(y, start=(2.0, 2.0)).area.equals(box(2, 1, 4, 2))
    assert load_rosmap(y, start=(1.5, 2.5)).area.equals(box(1, 2, 2, 3))


@pytest.mark.parametrize("seed", range(6))
def test_run_labels_match_4_connected_components(seed: int) -> None:
    rng = np.random.default_rng(seed)
    free = rng.random((23, 31)) < (0.45 + 0.05 * seed)
    row, c0, c1 = _runs(free)
    labels = _label_runs(row, c0, c1, free.shape[1])
    ours = sorted(np.bincount(labels, weights=c1 - c0)[np.unique(labels)].astype(int).tolist())
    g = nx.grid_2d_graph(*free.shape)
    g.remove_nodes_from([tuple(p) for p in np.argwhere(~free)])
    assert ours == sorted(len(c) for c in nx.connected_components(g))


def test_random_maps_trace_exactly(tmp_path: Path) -> None:
    rng = np.random.default_rng(7)
    for k in range(5):
        img = np.where(rng.random((20, 25)) < 0.7, FREE, OCC).astype(np.uint8)
        img[[0, -1], :] = OCC
        img[:, [0, -1]] = OCC
        y = write_map(tmp_path, img, name=f"r{k}", origin=(-3.0, 2.0, 0.0))
        m = load_rosmap(y, simplify_tolerance=0)
        free = img == FREE
        row, c0, c1 = _runs(free)
        labels = _label_runs(row, c0, c1, free.shape[1])
        biggest = np.bincount(labels, weights=c1 - c0).max()
        assert m.free_space.area == pytest.approx(biggest)
        assert load_rosmap(y).area.is_valid


def test_pixels_touching_the_wall_at_corners_join_the_wall(tmp_path: Path) -> None:
    # Pixel (3,3) touches the wall spur at a corner, (4,4) touches (3,3): all one drawn wall.
    img = grid([
        "#########",
        "#.#.....#",
        "#.#.....#",
        "#..#....#",
        "#...#...#",
        "#.......#",
        "#########",
    ])
    m = load_rosmap(write_map(tmp_path, img), simplify_tolerance=0.0)
    assert m.area.is_valid
    assert len(m.obstacles) == 0  # 8-connected occupied pixels are one obstacle: the wall
    assert m.free_space.area == pytest.approx((img == FREE).sum(), abs=1e-5)
    assert m.free_space.area < (img == FREE).sum()  # the bridges took a sliver


def test_diagonal_pixel_object_is_one_obstacle_and_2_1_holds(tmp_path: Path) -> None:
    from trisearch.assumptions import check_2_1

    img = grid([
        "##########",
        "#........#",
        "#.#......#",
        "#..#.....#",
        "#...#.#..#",
        "#....#...#",
        "#........#",
        "##########",
    ])
    m = load_rosmap(write_map(tmp_path, img), simplify_tolerance=0.0)
    assert len(m.obstacles) == 1  # the V drawn with diagonal pixels is one object
    assert check_2_1(m).holds
    img[2, 2] = FREE  # one pixel fewer: still one object
    img[4, 6] = FREE
    assert len(load_rosmap(write_map(tmp_path, img), simplify_tolerance=0.0).obstacles) == 1
    img[3, 3] = FREE  # now (4,4),(5,5) and nothing else touch: still one
    assert len(load_rosmap(write_map(tmp_path, img), simplify_tolerance=0.0).obstacles) == 1
    img[4, 4] = FREE  # (5,5) alone; add a separate pixel two cells away: two obstacles
    img[2, 7] = OCC
    assert len(load_rosmap(write_map(tmp_path, img), simplify_tolerance=0.0).obstacles) == 2


def test_rotated_origin_is_honoured(tmp_path: Path) -> None:
    img = grid(["....", "...."])  # 4 x 2 free
    y = write_map(tmp_path, img, resolution=0.5, origin=(1.0, 1.0, math.pi / 2))
    m = load_rosmap(y, start=(0.5, 2.5))
    # pixel frame [0, 2] x [0, 1] rotated 90 degrees about (1, 1): x in [0, 1], y in [1, 3]
    assert m.area.symmetric_difference(box(0, 1, 1, 3)).area < 1e-12
    with pytest.raises(MapError, match="not in a free cell"):
        load_rosmap(y, start=(2.5, 1.5))  # where the unrotated map would be


def test_simplification_keeps_start_and_validity(tmp_path: Path) -> None:
    n = 60
    yy, xx = np.mgrid[0:n, 0:n]
    img = np.where((xx - 30) ** 2 + (yy - 30) ** 2 < 27**2, FREE, OCC).astype(np.uint8)
    img[((xx - 30) ** 2 + (yy - 30) ** 2) < 6**2] = UNK  # a round hole
    res = 0.1
    y = write_map(tmp_path, img, resolution=res)
    exact = load_rosmap(y, simplify_tolerance=0)
    assert exact.free_space.area == pytest.approx((img == FREE).sum() * res**2)
    for tol in (None, res, 3 * res):
        m = load_rosmap(y, simplify_tolerance=tol)
        assert m.area.is_valid and len(m.obstacles) == 1
        limit = res / 2 if tol is None else tol
        assert m.area.hausdorff_distance(exact.area) <= limit + 1e-9
        assert shapely.get_num_coordinates(m.area) < shapely.get_num_coordinates(exact.area)
    # a start on a staircase corner that simplification would cut off is kept in A_d
    corner = max(shapely.get_coordinates(exact.area), key=lambda c: c[0] + c[1])
    m = load_rosmap(y, start=(float(corner[0]), float(corner[1])), simplify_tolerance=3 * res)
    assert m.free_space.intersects(Point(corner))


def test_large_building_map_is_fast(tmp_path: Path) -> None:
    n, rng = 2000, np.random.default_rng(0)
    img = np.full((n, n), UNK, dtype=np.uint8)
    img[50:-50, 50:-50] = FREE
    for k in range(50, n - 50, 190):  # walls with doors
        img[k:k + 4, 50:-50] = OCC
        img[50:-50, k:k + 4] = OCC
        for j in range(50, n - 200, 190):
            img[k:k + 4, j + 70:j + 120] = FREE
            img[j + 70:j + 120, k:k + 4] = FREE
    for _ in range(300):  # furniture
        r, c = rng.integers(60, n - 80, 2)
        img[r:r + 8, c:c + 12] = OCC
    img[rng.integers(60, n - 60, 500), rng.integers(60, n - 60, 500)] = OCC  # speckle
    y = write_map(tmp_path, img, resolution=0.05)
    m = load_rosmap(y)  # timings: benchmarks/check_maps.py
    assert m.area.is_valid and len(m.obstacles) > 300
    assert m.free_space.area == pytest.approx(int(free_cells(read_rosmap_yaml(y)).sum())
                                              * 0.05**2, rel=0.01)


# -- bad input -------------------------------------------------------------------------------

GOOD = {
    "image": "m.pgm",
    "resolution": "0.05",
    "origin": "[0.0, 0.0, 0.0]",
    "negate": "0",
    "occupied_thresh": "0.65",
    "free_thresh": "0.196",
}


def _yaml(**changes: str | None) -> str:
    keys = {**GOOD, **changes}
    return "".join(f"{k}: {v}\n" for k, v in keys.items() if v is not None)


def _garbage_image(tmp: Path) -> None:
    (tmp / "m.pgm").write_bytes(b"this is not an image")


def _all_occupied(tmp: Path) -> None:
    Image.fromarray(np.zeros((4, 4), dtype=np.uint8)).save(tmp / "m.pgm")


BAD: list[tuple[str, str | None, Callable[[Path], None] | None, str]] = [
    ("no yaml file", None, None, "cannot read"),
    ("invalid yaml", "image: [unclosed\nresolution: 0.05\n", None, "not valid YAML"),
    ("not a mapping", "- 1\n- 2\n", None, "expected a map_server YAML mapping"),
    ("empty file", "", None, "expected a map_server YAML mapping"),
    ("missing resolution", _yaml(resolution=None), None, "missing key 'resolution'"),
    ("missing image", _yaml(image=None), None, "missing key 'image'"),
    ("missing negate", _yaml(negate=None), None, "missing key 'negate'"),
    ("missing thresholds", _yaml(free_thresh=None, occupied_thresh=None), None,
     "missing keys 'occupied_thresh', 'free_thresh'"),
    ("empty image name", _yaml(image="''"), None, "'image' must be a non-empty"),
    ("missing image file", _yaml(image="nowhere.pgm"), None, "nowhere.pgm' does not exist"),
    ("unreadable image", _yaml(), _garbage_image, "cannot be read as an image"),
    ("zero resolution", _yaml(resolution="0"), None, "'resolution' must be a positive"),
    ("negative resolution", _yaml(resolution="-0.05"), None, "'resolution' must be a positive"),
    ("NaN resolution", _yaml(resolution=".nan"), None, "'resolution' must be a positive"),
    ("text resolution", _yaml(resolution="fine"), None, "'resolution' must be a number"),
    ("short origin", _yaml(origin="[0, 0]"), None, "'origin' must be a list of three"),
    ("NaN origin", _yaml(origin="[.nan, 0, 0]"), None, "NaN or infinity"),
    ("occupied above 1", _yaml(occupied_thresh="1.5"), None, "'occupied_thresh' must lie in"),
    ("free below 0", _yaml(free_thresh="-0.1"), None, "'free_thresh' must lie in"),
    ("NaN threshold", _yaml(free_thresh=".nan"), None, "'free_thresh' must lie in"),
    ("free above occupied", _yaml(free_thresh="0.7"), None, "is greater than occupied_thresh"),
    ("bad negate", _yaml(negate="maybe"), None, "'negate' must be"),
    ("unknown mode", _yaml(mode="fuzzy"), None, "unknown mode 'fuzzy'"),
    ("no free cells", _yaml(), _all_occupied, "no free cells"),
]


@pytest.mark.parametrize(("yaml_text", "setup", "message"),
                         [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_input_is_a_one_line_map_error(
    tmp_path: Path, yaml_text: str | None, setup: Callable[[Path], None] | None, message: str
) -> None:
    path = tmp_path / "bad.yaml"
    if yaml_text is not None:
        path.write_text(yaml_text)
    if setup is not None:
        setup(tmp_path)
    with pytest.raises(MapError) as info:
        load_rosmap(path)
    text = str(info.value)
    assert str(path) in text
    assert message in text
    assert "\n" not in text


def test_bad_arguments(tmp_path: Path) -> None:
    y = write_map(tmp_path, grid(["...", "..."]))
    with pytest.raises(MapError, match="simplify_tolerance"):
        load_rosmap(y, simplify_tolerance=-1.0)
    with pytest.raises(MapError, match="NaN or infinite"):
        load_rosmap(y, start=(math.nan, 0.0))
