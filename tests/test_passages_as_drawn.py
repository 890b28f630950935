"""Ass. 2.4 passages as a roboticist sees them (issue 20 §6): separate gaps are separate
passages with their own widths, a neck is listed once, and no passage is narrower than one
pixel between obstacles that are apart in the image (measured on the pixels as drawn)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from shapely.geometry import Point, box
from shapely.geometry.base import BaseGeometry
from shapely.ops import unary_union

from trisearch.assumptions import check_2_4, erosion, gaps
from trisearch.assumptions import passage as ps
from trisearch.assumptions.geometry import drawn_free_space, free_space
from trisearch.maps import load_builtin
from trisearch.maps.model import SearchMap
from trisearch.maps.rosmap import load_rosmap
from trisearch.params import Params

#: TurtleBot3 Burger figures (examples/tb3_burger.toml): w = a + 2 r_safe = 0.61 m.
BURGER = Params(a=0.35, r_rob=0.105, e=0.025, r_safe=0.13, r_st=0.48, r_so=0.48, r_c=0.725)


def beam_and_disc() -> SearchMap:
    """The small house's corner (issue 20 §6) drawn by hand: a beam 0.6 m from the right wall,
    a round table 0.2 m above the beam's top."""
    beam = box(3.0, 1.0, 3.45, 3.5)
    table = Point(3.0, 4.2).buffer(0.5, quad_segs=16)
    return SearchMap(area=box(0.0, 0.0, 4.05, 6.0), obstacles=(beam, table), name="corner")


def test_a_passable_gap_beside_a_shut_one_is_its_own_passage() -> None:
    r = check_2_4(beam_and_disc(), BURGER)
    assert not r.holds
    gaps = {tuple(pl["between"]): pl for pl in r.places if pl["kind"] == "passage"}
    wall = gaps[("obstacle 0", "the wall (boundary of A)")]
    assert wall["width"] == pytest.approx(0.6) and wall["passable"]
    table = gaps[("obstacle 0", "obstacle 1")]
    assert table["width"] == pytest.approx(0.2, abs=1e-3) and not table["passable"]
    assert table["length"] < 1.0  # the gap under the table, not a chain along the beam
    assert all(len(pl["between"]) <= 2 for pl in r.places if pl["kind"] == "passage")


def pockets() -> BaseGeometry:
    """A room, a corridor narrower than w to a small room, and a neck from it to a smaller
    one: eroding by w/2 leaves three pieces, the two small ones nearest each other."""
    return unary_union([box(0, 0, 10, 10), box(10, 4.8, 16, 5.2), box(16, 3, 19, 7),
                        box(19, 4.8, 19.3, 5.2), box(19.3, 3.5, 21.8, 6.5)])



def test_a_neck_between_two_pieces_nearest_each_other_is_listed_once() -> None:
    necks = erosion._erosion_necks(pockets(), ps.passage_width(Params()))
    centres = [(round(g.centroid.x, 9), round(g.centroid.y, 9)) for g, _ in necks]
    assert len(centres) == len(set(centres)) >= 1


def test_every_place_of_2_4_is_listed_once_on_the_small_warehouse() -> None:
    from trisearch.maps import load_map

    root = Path(__file__).resolve().parent.parent
    m = load_map(root / "examples" / "small_warehouse.yaml")
    r = check_2_4(m, BURGER)
    keys = [(pl["kind"], tuple(round(c, 9) for c in pl["centre"]), pl.get("width"))
            for pl in r.places]
    assert len(keys) == len(set(keys))


# -- on the pixels as drawn -------------------------------------------------------------------

HOOK = ["##########",
        "#........#",
        "#..#.....#",  # three pixels and one touching them at a corner: one obstacle,
        "#.#......#",  # one free pixel from the wall all round
        "#.##.....#",
        "#........#",
        "#........#",
        "#........#",
        "#........#",
        "##########"]


def drawn(tmp: Path, rows: list[str]) -> SearchMap:
    img = np.array([[0 if ch == "#" else 254 for ch in r] for r in rows], dtype=np.uint8)
    Image.fromarray(img).save(tmp / "m.pgm")
    (tmp / "m.yaml").write_text("image: m.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
                                "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return load_rosmap(tmp / "m.yaml")


def test_no_passage_narrower_than_the_one_pixel_gap_drawn(
        tmp_path: Path) -> None:
    m = drawn(tmp_path, HOOK)
    simplified = check_2_4(m.with_(pixel_free_space=None), BURGER)
    assert simplified.measured < 0.05 - 1e-9  # the simplified outline brings them closer
    r = check_2_4(m, BURGER)
    assert r.measured == pytest.approx(0.05, abs=1e-9)
    assert all(pl["width"] >= 0.05 - 1e-9 for pl in r.places if pl["width"] is not None)
    one = [pl for pl in r.places if pl["kind"] == "passage"]
    assert len(one) == 1 and "the wall (boundary of A)" in one[0]["between"]


def test_the_drawn_outline_is_the_exact_pixel_outline(tmp_path: Path) -> None:
    m = drawn(tmp_path, HOOK)
    fs = drawn_free_space(m)
    assert fs.area == pytest.approx(64 * 0.05 ** 2 - 4 * 0.05 ** 2, abs=1e-6)
    assert len(fs.interiors) == 1  # the corner contact bridged: one obstacle
    assert m.with_(obstacles=()).pixel_free_space is None  # another A_d: not kept
    assert drawn_free_space(SearchMap(area=box(0, 0, 1, 1))).equals(box(0, 0, 1, 1))


# -- the tree grouping is the explicit rule ----------------------------------------------------

def _chords(m: SearchMap, params: Params) -> tuple[np.ndarray, ...]:
    w = ps.passage_width(params)
    fs = drawn_free_space(m) if m.raster_resolution else free_space(m)
    p, q, rings, d = ps._chords(fs, w, m.raster_resolution)
    bad = d <= w
    return p[bad], q[bad], rings[bad], w


def speckle(tmp: Path, px: int = 24, seed: int = 1) -> SearchMap:
    rng = np.random.default_rng(seed)
    rows = [["#" if r in (0, px - 1) or c in (0, px - 1) or rng.random() < 0.12 else "."
             for c in range(px)] for r in range(px)]
    return drawn(tmp, ["".join(r) for r in rows])


@pytest.mark.parametrize("name", ["corner", "pockets", "tb3-sandbox", "hook", "speckle"])
def test_passages_equal_the_explicit_grouping(name: str, tmp_path: Path) -> None:
    maps = {"corner": lambda: beam_and_disc(), "pockets": lambda: SearchMap(area=pockets()),
            "tb3-sandbox": lambda: load_builtin("tb3-sandbox"),
            "hook": lambda: drawn(tmp_path, HOOK), "speckle": lambda: speckle(tmp_path)}
    p, q, rings, w = _chords(maps[name](), Params() if name == "tb3-sandbox" else BURGER)
    assert len(p) > 0
    fast = gaps.passages(p, q, rings, w)
    slow = gaps.passages_reference(p, q, rings, w)
    assert [g.tolist() for g in fast] == [g.tolist() for g in slow]
    if name == "speckle":  # many rings: many passages, none joining more than two parts
        assert len(fast) > 20
        assert all(len(np.unique(rings[g])) <= 2 for g in fast)
