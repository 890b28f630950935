"""``LocalCovers`` answers exactly as ``shapely.covers`` on the whole free space.

2.4 asks whether A_d covers each chord (both ends on the boundary) of polygons with thousands
of holes; ``LocalCovers`` asks GEOS of copies that keep only the holes near each group of
chords.  The answers must be the same, bit for bit, including the chords whose ends lie a
rounding error outside A_d.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import shapely

from trisearch.assumptions.local import _FEW_HOLES, LocalCovers


def _speckled(seed: int, n: int = 40, fraction: float = 0.15) -> shapely.Polygon:
    """A square of n x n unit pixels with ``fraction`` of its inner pixels occupied."""
    rng = np.random.default_rng(seed)
    occ = rng.random((n, n)) < fraction
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = False
    r, c = np.nonzero(occ)
    holes = shapely.union_all(shapely.box(c, r, c + 1, r + 1))
    return shapely.box(0, 0, n, n).difference(holes)


def _chords(fs: shapely.Geometry, seed: int, k: int = 3000) -> np.ndarray:
    """Segments from boundary points to other boundary points (and a few random ones)."""
    rng = np.random.default_rng(seed)
    bd = fs.boundary
    t = rng.random((k, 2)) * bd.length
    a = shapely.get_coordinates(shapely.line_interpolate_point(bd, t[:, 0]))
    b = shapely.get_coordinates(shapely.line_interpolate_point(bd, t[:, 1]))
    near = a + rng.normal(scale=1.5, size=a.shape)  # short chords, the kind 2.4 asks about
    b[: k // 2] = near[: k // 2]
    return shapely.linestrings(np.stack([a, b], axis=1))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_local_covers_is_shapely_covers(seed: int) -> None:
    fs = _speckled(seed)
    assert len(fs.interiors) > _FEW_HOLES  # the local path, not the whole polygon
    lines = _chords(fs, seed)
    want = shapely.covers(fs, lines)
    got = LocalCovers(fs).covers(lines)
    assert 0.05 < want.mean() < 0.95  # both answers occur
    np.testing.assert_array_equal(got, want)


def test_islands_in_holes_and_few_holes() -> None:
    """A MultiPolygon (an island inside a hole of another part), and the whole-polygon path."""
    big = _speckled(2)
    island = shapely.box(100, 100, 120, 120).difference(shapely.box(105, 105, 115, 115))
    inner = shapely.box(108, 108, 112, 112)
    fs = shapely.MultiPolygon([big, island, inner])
    lines = np.concatenate([_chords(big, 3, 1000), _chords(island, 4, 500),
                            _chords(shapely.MultiPolygon([island, inner]), 5, 500)])
    np.testing.assert_array_equal(LocalCovers(fs).covers(lines), shapely.covers(fs, lines))
    # two parts that touch at a corner: a segment through it lies in A_d, in no single part
    fs = shapely.MultiPolygon([big, shapely.box(100, 0, 101, 1), shapely.box(101, 1, 102, 2)])
    through = shapely.linestrings([[(100.5, 0.5), (101.5, 1.5)], [(100.5, 0.5), (101.5, 1.6)]])
    assert LocalCovers(fs).covers(through).tolist() == [True, False]
    assert shapely.covers(fs, through).tolist() == [True, False]
    few = shapely.box(0, 0, 10, 10).difference(shapely.box(4, 4, 5, 5))
    lines = _chords(few, 6, 200)
    lc = LocalCovers(few)
    assert lc.whole
    np.testing.assert_array_equal(lc.covers(lines), shapely.covers(few, lines))
    assert len(lc.covers(np.array([], dtype=object))) == 0


def test_a_segment_through_a_shell_vertex(speckled_yaml: Path) -> None:
    """On this 40 px speckled raster map a chord passes exactly through a corner of the outer
    ring: GEOS's prepared test of the shell says it leaves the shell, its full test (and the
    prepared test of the whole polygon) says it does not.  LocalCovers gives the whole
    polygon's answer."""
    from trisearch.assumptions.geometry import free_space
    from trisearch.maps import load_map

    fs = free_space(load_map(speckled_yaml))
    line = shapely.from_wkt("LINESTRING (0.6000000000000001 1.9500000000000002, 0.4 1.75)")
    lines = np.array([line])
    want = shapely.covers(fs, lines)
    assert want.tolist() == [True]
    assert LocalCovers(fs).covers(lines).tolist() == [True]
    assert shapely.covers(fs, lines).tolist() == [True]  # fs now prepared: the same


def _probe_points(fs: shapely.Geometry, seed: int, k: int = 4000) -> tuple[np.ndarray, ...]:
    """Random points, every vertex of ``fs``, the middle of every edge and a lattice of
    half-pixels: points inside, outside and exactly on the boundary."""
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = fs.bounds
    c = shapely.get_coordinates(fs)
    gx, gy = np.meshgrid(np.arange(x0 - 1, x1 + 1, 0.5), np.arange(y0 - 1, y1 + 1, 0.5))
    x = np.r_[rng.uniform(x0 - 1, x1 + 1, k), c[:, 0], (c[:-1, 0] + c[1:, 0]) / 2, gx.ravel()]
    y = np.r_[rng.uniform(y0 - 1, y1 + 1, k), c[:, 1], (c[:-1, 1] + c[1:, 1]) / 2, gy.ravel()]
    return x, y


@pytest.mark.parametrize("seed", [0, 1])
def test_local_contains_xy_is_shapely_contains_xy(seed: int) -> None:
    """Points in the interior, ring by ring, as GEOS says for the whole polygon: on the
    boundary (vertices, edges) is not inside."""
    fs = _speckled(seed)
    x, y = _probe_points(fs, seed)
    want = shapely.contains_xy(fs, x, y)
    local = LocalCovers(fs)
    got = local.contains_xy(x, y)
    assert 0.2 < want.mean() < 0.8
    np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(local.contains_xy(x[::-1], y[::-1]), want[::-1])  # again


def test_local_contains_xy_on_parts_and_islands() -> None:
    """A MultiPolygon with an island inside a hole of another part and two parts that touch
    at a corner (that corner is on the boundary); the few-holes path; no points."""
    big = _speckled(2)
    island = shapely.box(100, 100, 120, 120).difference(shapely.box(105, 105, 115, 115))
    inner = shapely.box(108, 108, 112, 112)
    fs = shapely.MultiPolygon([big, island, inner, shapely.box(130, 0, 131, 1),
                               shapely.box(131, 1, 132, 2)])
    x, y = _probe_points(fs, 3)
    x, y = np.r_[x, 131.0, 110.0, 106.0], np.r_[y, 1.0, 110.0, 106.0]
    want = shapely.contains_xy(fs, x, y)
    np.testing.assert_array_equal(LocalCovers(fs).contains_xy(x, y), want)
    assert want[-3:].tolist() == [False, True, False]
    few = shapely.box(0, 0, 10, 10).difference(shapely.box(4, 4, 5, 5))
    x, y = _probe_points(few, 4, 300)
    np.testing.assert_array_equal(LocalCovers(few).contains_xy(x, y),
                                  shapely.contains_xy(few, x, y))
    assert len(LocalCovers(fs).contains_xy(np.zeros(0), np.zeros(0))) == 0
