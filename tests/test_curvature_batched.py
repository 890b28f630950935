"""2.8 read together: smoothing all rings at once is each ring smoothed alone, bit for bit
(issue 23's speed goals keep every verdict and figure of check --json)."""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry import Point, box

from trisearch.assumptions.curvature import _resample, smooth_ring, smooth_rings
from trisearch.assumptions.geometry import rings_left_inside


def _alone(ring: np.ndarray, sigma: float) -> np.ndarray:
    """The explicit form: one ring, one Gaussian, np.roll offset by offset."""
    pts, dl, _ = _resample(ring, sigma / 6.0)
    sig = sigma / dl
    m = int(math.ceil(3.0 * sig))
    weights = np.exp(-0.5 * (np.arange(-m, m + 1) / sig) ** 2)
    weights /= weights.sum()
    out = np.zeros_like(pts)
    for off, wgt in zip(range(-m, m + 1), weights, strict=True):
        out += wgt * np.roll(pts, -off, axis=0)
    return np.vstack([out, out[:1]])


def test_rings_smoothed_together_are_each_ring_smoothed_alone() -> None:
    shapes = [box(0, 0, 0.05, 0.05), box(1, 1, 4, 2.5), Point(7, 7).buffer(2.0, 64),
              box(0, 0, 0.05, 0.15).union(box(0.05, 0.1, 0.1, 0.15))]
    rings = [r for g in shapes for r in rings_left_inside(g)]
    for sigma in (0.075, 0.3):
        together = smooth_rings(rings, sigma)
        assert len(together) == len(rings)
        for ring, got in zip(rings, together, strict=True):
            assert np.array_equal(got, _alone(ring, sigma))
            assert np.array_equal(got, smooth_ring(ring, sigma))
    assert smooth_rings([], 0.1) == []
