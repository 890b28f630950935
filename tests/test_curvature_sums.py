"""2.8's circle fits sum their normal equations term by term (issue 23: the speckle map's
time); the curvatures must be the ones the einsum form gave, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from trisearch.assumptions import curvature
from trisearch.assumptions.curvature import _fit_curvature


def _fit_curvature_einsum(pts: np.ndarray, k: int, scale: float) -> np.ndarray:
    """The form before: one ``(m, 2k+1, 3)`` array and einsum (the oracle)."""
    n = len(pts)
    out = np.empty(n)
    offsets = np.arange(-k, k + 1)
    for lo in range(0, n, curvature._CHUNK):
        centre = np.arange(lo, min(n, lo + curvature._CHUNK))
        win = pts[(centre[:, None] + offsets[None, :]) % n]
        d = (win - pts[centre][:, None, :]) / scale
        chord = win[:, -1] - win[:, 0]
        norm = np.hypot(chord[:, 0], chord[:, 1])
        fallback = pts[(centre + 1) % n] - pts[(centre - 1) % n]
        chord = np.where(norm[:, None] > 1e-12, chord, fallback)
        chord /= np.maximum(np.hypot(chord[:, 0], chord[:, 1]), 1e-300)[:, None]
        u = d[..., 0] * chord[:, None, 0] + d[..., 1] * chord[:, None, 1]
        v = -d[..., 0] * chord[:, None, 1] + d[..., 1] * chord[:, None, 0]
        x = np.stack([u * u + v * v, u, np.ones_like(u)], axis=2)
        m = np.einsum("nki,nkj->nij", x, x) + 1e-12 * np.eye(3)
        rhs = np.einsum("nki,nk->ni", x, v)
        a, b, c = np.linalg.solve(m, rhs[..., None])[..., 0].T
        out[centre] = 2.0 * a / np.sqrt(np.maximum(b * b + 1.0 - 4.0 * a * c, 1e-300))
    return out / scale


def _staircase(rng: np.random.Generator, n: int) -> np.ndarray:
    """A wobbly closed curve snapped to a 0.05 grid (a raster outline), ``n`` points."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 3.0 + 0.4 * np.sin(3 * t) + rng.normal(0, 0.05, n)
    return np.round(np.column_stack([r * np.cos(t), r * np.sin(t)]) / 0.05) * 0.05


@pytest.mark.parametrize("k", [1, 2, 3, 7, 15, 16, 17, 32])
def test_curvatures_are_the_einsum_ones(k: int) -> None:
    rng = np.random.default_rng(k)
    for n in (2 * k + 1, 16, 97, 1000):
        pts = _staircase(rng, n)
        scale = float(rng.uniform(0.1, 2.0))
        np.testing.assert_array_equal(_fit_curvature(pts, k, scale),
                                      _fit_curvature_einsum(pts, k, scale))


@pytest.mark.parametrize("tail", [1, 2, 3])
def test_a_last_chunk_of_one_two_or_three_centres(tail: int, monkeypatch) -> None:
    """A chunk of one centre is summed as einsum sums it (which then sums otherwise)."""
    monkeypatch.setattr(curvature, "_CHUNK", 50)
    pts = _staircase(np.random.default_rng(tail), 100 + tail)
    np.testing.assert_array_equal(_fit_curvature(pts, 16, 0.5),
                                  _fit_curvature_einsum(pts, 16, 0.5))


def _turns_left_reference(ring: np.ndarray) -> bool:
    """The one-ring form before (the oracle of _turning_left)."""
    d = np.diff(ring, axis=0)
    d = d[np.hypot(d[:, 0], d[:, 1]) > 0]
    if len(d) < 3:
        return False
    nxt = np.roll(d, -1, axis=0)
    cross = d[:, 0] * nxt[:, 1] - d[:, 1] * nxt[:, 0]
    return bool((cross > 1e-12 * np.einsum("ij,ij->i", d, d)).any())


def _rings(rng: np.random.Generator, count: int) -> list[np.ndarray]:
    """Closed staircase rings of 16-300 points, and a few squares (convex from inside)."""
    out = []
    for _ in range(count):
        ring = _staircase(rng, int(rng.integers(16, 300))) * rng.uniform(0.05, 1.0)
        out.append(np.vstack([ring, ring[:1]]))
    return out


@pytest.mark.parametrize("chunk", [50_000, 40, 97])
def test_many_rings_at_once_are_each_ring_alone(chunk: int, monkeypatch) -> None:
    """_fit_curvatures of many rings (issue 23: one pass for the speckle map's thousand) gives
    each ring's curvatures bit for bit, also when rings span chunks, chunks join in one batch,
    or a ring's last chunk holds one centre."""
    monkeypatch.setattr(curvature, "_CHUNK", chunk)
    rng = np.random.default_rng(chunk)
    rings = [_staircase(rng, int(n)) for n in rng.integers(16, 200, 40)]
    if chunk < 1000:  # rings whose last chunk holds one centre
        rings += [_staircase(np.random.default_rng(j), j * chunk + 1) for j in (1, 2, 3, 4)]
    scales = [float(s) for s in rng.uniform(0.1, 2.0, len(rings))]
    got = curvature._fit_curvatures(rings, 16, scales)
    for pts, scale, kap in zip(rings, scales, got, strict=True):
        np.testing.assert_array_equal(kap, _fit_curvature_einsum(pts, 16, scale))


def test_radius_profiles_are_each_ring_alone() -> None:
    rng = np.random.default_rng(5)
    rings = _rings(rng, 30)
    together = curvature.radius_profiles(rings, 0.4, noise=0.1)
    for ring, (pts, radius, dl) in zip(rings, together, strict=True):
        p1, r1, dl1 = curvature.radius_profile(ring, 0.4, noise=0.1)
        np.testing.assert_array_equal(pts, p1)
        np.testing.assert_array_equal(radius, r1)
        assert dl == dl1


def test_turning_left_is_each_ring_alone() -> None:
    rng = np.random.default_rng(7)
    rings = _rings(rng, 20)
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], dtype=float)
    rings += [square, square[::-1].copy(), np.repeat(square, 2, axis=0),  # repeated points
              np.array([[0, 0], [1, 0], [0, 0]], dtype=float),  # fewer than 3 edges
              np.array([[0, 0], [1, 0], [2, 0], [0, 0]], dtype=float)]  # flat
    want = [_turns_left_reference(r) for r in rings]
    assert curvature._turning_left(rings).tolist() == want
    assert True in want and False in want
