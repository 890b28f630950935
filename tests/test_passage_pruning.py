"""Ass. 2.4 on dense rings: the pruned facing-chord search equals the explicit one (issue 14).

``facing_chords`` drops pairs of one ring that provably do not face each other and searches
nearest first; ``_facing_chords_reference`` is the explicit form (every sample against every
sub-segment within reach).  Both must give the same arrays, and check_2_4 the same result.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, Polygon, box

from trisearch.assumptions import check_2_4
from trisearch.assumptions import passage as ps
from trisearch.assumptions.geometry import free_space
from trisearch.maps import load_builtin, load_map
from trisearch.maps.model import SearchMap
from trisearch.params import Params


def circle(n: int, radius: float = 20.0) -> Polygon:
    t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return Polygon(np.column_stack([radius * np.cos(t), radius * np.sin(t)]))


def dense(geom: Polygon, step: float = 0.05) -> Polygon:
    return shapely.segmentize(geom, step)


def speckle(tmp: Path, px: int = 40, seed: int = 0) -> SearchMap:
    from PIL import Image

    rng = np.random.default_rng(seed)
    img = np.full((px, px), 254, dtype=np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = 0
    img[1:-1, 1:-1][rng.random((px - 2, px - 2)) < 0.15] = 0
    Image.fromarray(img).save(tmp / "speckle.pgm")
    (tmp / "speckle.yaml").write_text("image: speckle.pgm\nresolution: 0.05\n"
                                      "origin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return load_map(tmp / "speckle.yaml")


SHAPES = {
    "circle-800": lambda: circle(800),
    # one ring facing itself across a neck, a slot and a narrow bay, all densely drawn
    "dumbbell": lambda: dense(Point(0, 0).buffer(4, 64).union(Point(10, 0).buffer(4, 64))
                              .union(box(3, -0.5, 7, 0.5))),
    "bay": lambda: dense(circle(400, 6.0).union(box(-0.6, 5.0, 0.6, 10.0))),
    "wedge": lambda: dense(Polygon([(0, 0), (12, 0), (12, 1.2), (0, 0.2)])),
    "spiral-corridor": lambda: dense(
        box(0, 0, 12, 12).difference(box(1.4, 1.4, 10.6, 10.6)).union(box(2.8, 2.8, 9.2, 9.2))
        .difference(box(4.2, 4.2, 7.8, 7.8))),
}


def _same(a: tuple[np.ndarray, ...], b: tuple[np.ndarray, ...]) -> bool:
    return all(x.shape == y.shape and np.array_equal(x, y) for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize("name", sorted(SHAPES))
@pytest.mark.parametrize("w", [0.9, 1.6])
def test_pruned_facing_chords_equal_the_explicit_ones(name: str, w: float) -> None:
    fs = free_space(SearchMap(area=SHAPES[name]()))
    assert _same(ps.facing_chords(fs, w, 2 * w), ps._facing_chords_reference(fs, w, 2 * w))


def test_the_dense_shapes_do_have_same_ring_facing_chords() -> None:
    """Otherwise the equality above would hold for a search that finds nothing."""
    for name in ("dumbbell", "bay", "wedge"):
        fs = free_space(SearchMap(area=SHAPES[name]()))
        _, _, rings = ps._facing_chords_reference(fs, 1.6, 3.2)
        assert np.any(rings[:, 0] == rings[:, 1]), name


@pytest.mark.parametrize("source", ["paper-fig1", "tb3-sandbox", "speckle"])
def test_pruned_facing_chords_equal_on_maps(source: str, tmp_path: Path) -> None:
    m = speckle(tmp_path) if source == "speckle" else load_builtin(source)
    fs = free_space(m)
    for w in (0.9, 1.6):
        assert _same(ps.facing_chords(fs, w, 2 * w), ps._facing_chords_reference(fs, w, 2 * w))


def test_circle_result_is_the_unpruned_result(monkeypatch: pytest.MonkeyPatch) -> None:
    """The 10 000-vertex circle's 2.4 result, computed pruned, is what the explicit form gives
    on an 800-vertex ring (the explicit form is too slow at 10 000), and both agree there."""
    big = check_2_4(SearchMap(area=circle(10_000)), Params())
    pruned = check_2_4(SearchMap(area=circle(800)), Params())
    monkeypatch.setattr(ps, "facing_chords", ps._facing_chords_reference)
    explicit = check_2_4(SearchMap(area=circle(800)), Params())
    assert pruned.to_json() == explicit.to_json()
    assert (big.holds, big.measured, len(big.witnesses)) == (
        explicit.holds, explicit.measured, len(explicit.witnesses)) == (True, None, 0)


def test_prune_angle_is_where_a_bend_can_first_face_itself() -> None:
    """2 arccos(1/KAPPA), less the rounding margin: 120 degrees for KAPPA = 2."""
    assert ps._PRUNE_TURN == pytest.approx(2 * math.acos(1 / ps.KAPPA), abs=1e-5)
    assert ps._PRUNE_TURN < 2 * math.acos(1 / ps.KAPPA)


def test_the_pruning_threshold_scales_with_w() -> None:
    """A piece of one ring is pruned when all of it lies within MIN_DETOUR x w of the sample
    along the ring.  With w = 0.3 a dead-end slot 0.1 m wide and 1 m deep (about 2.1 m of
    ring) is a passage: its walls face each other and both forms find the chords across it (a
    threshold of MIN_DETOUR / w = 3.3 m would prune the whole slot)."""
    w = 0.3
    fs = free_space(SearchMap(area=dense(box(0, 0, 4, 4).union(box(2, 4, 2.1, 5)), 0.02)))
    got = ps.facing_chords(fs, w, 2 * w)
    assert _same(got, ps._facing_chords_reference(fs, w, 2 * w))
    p, q, rings = got
    across = (rings[:, 0] == rings[:, 1]) & np.isclose(np.hypot(*(p - q).T), 0.1)
    assert across.sum() >= 10  # both walls of the slot, sampled every w/4 or finer


def test_no_rings_give_no_samples_and_no_chords() -> None:
    """An empty free space (and a ring of one repeated point) has no samples: every array of
    the sampling is empty with the right shape, and facing_chords returns three empty arrays."""
    for rings in ([], [np.zeros((4, 2))]):
        s = ps._sample_rings(rings, 0.1)
        assert s["p"].shape == (0, 2) and s["a"].shape == (0, 2) and s["b"].shape == (0, 2)
        assert len(s["ring"]) == len(s["arc"]) == len(s["ring_len"]) == 0
    p, q, rings = ps.facing_chords(Polygon(), 1.6, 3.2)
    assert p.shape == (0, 2) and q.shape == (0, 2) and rings.shape == (0, 2)
