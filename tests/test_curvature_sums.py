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
