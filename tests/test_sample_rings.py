"""2.4 samples all rings at once (issue 23: 4 000 rings on the speckle map); the samples, arc
lengths and ring lengths must be the ring-by-ring loop's, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from trisearch.assumptions.passage import _sample_rings


def _sample_rings_loop(rings: list[np.ndarray], h: float) -> dict[str, np.ndarray]:
    """The form before: one ring at a time (the oracle)."""
    pts, ring_id, arc, lengths = [], [], [], []
    for rid, c in enumerate(rings):
        seg = np.diff(c, axis=0)
        seg_len = np.hypot(seg[:, 0], seg[:, 1])
        keep = seg_len > 0
        c0, seg, seg_len = c[:-1][keep], seg[keep], seg_len[keep]
        if len(seg_len) == 0:
            continue
        nsub = np.maximum(1, np.ceil(seg_len / h).astype(int))
        owner = np.repeat(np.arange(len(nsub)), nsub)
        frac = np.arange(len(owner)) - np.repeat(np.cumsum(nsub) - nsub, nsub)
        t = frac / nsub[owner]
        pts.append(c0[owner] + seg[owner] * t[:, None])
        arc.append(np.concatenate([[0.0], np.cumsum(seg_len)[:-1]])[owner] + seg_len[owner] * t)
        ring_id.append(np.full(len(pts[-1]), rid))
        lengths.append(float(seg_len.sum()))
    p, ring = np.vstack(pts), np.concatenate(ring_id)
    nxt = np.arange(len(p)) + 1
    last = np.r_[ring[1:] != ring[:-1], True]
    nxt[last] = np.r_[0, np.flatnonzero(last)[:-1] + 1]
    return {"p": p, "ring": ring, "arc": np.concatenate(arc), "a": p, "b": p[nxt],
            "ring_len": np.asarray(lengths)}


@pytest.mark.parametrize("seed", range(4))
def test_samples_are_the_loops(seed: int) -> None:
    rng = np.random.default_rng(seed)
    rings = []
    for _ in range(300):  # many rings of few vertices, some of many, repeated vertices too
        n = int(rng.choice([4, 5, 6, 9, 17, 130, 1500]))
        c = np.round(rng.normal(0, 3, (n, 2)) / 0.05) * 0.05 + rng.normal(0, 1e-3, (1, 2))
        if rng.random() < 0.2:
            c[1] = c[0]
        rings.append(np.vstack([c, c[:1]]))
    rings.append(np.zeros((4, 2)))  # no segment at all: no samples, as before
    rings.append(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]))
    h = float(rng.uniform(0.05, 1.0))
    got, want = _sample_rings(rings, h), _sample_rings_loop(rings, h)
    assert got.keys() == want.keys()
    for key in want:
        np.testing.assert_array_equal(got[key], want[key], err_msg=key)
    assert len(_sample_rings([], h)["p"]) == 0
    assert len(_sample_rings([np.zeros((4, 2))], h)["p"]) == 0
