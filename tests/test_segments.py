"""trisearch/segments.py: the one home of the segment distance and the exact closest approach.

* the compiled form (numba, as the kernel calls it) computes the very same floats as the
  interpreted one (the reference engine), on many random pairs: ``==``, not approx;
* the closest approach equals the ``np.roots`` form it replaced (kept below as the oracle) to
  1e-9 m, the clearance's own touching tolerance (``_TOUCH``); the JSON rounds to 1e-9 m;
* it is a true minimum: no dense sample of the two motions comes closer.
"""

from __future__ import annotations

import math
import random

import numpy as np
from numba import njit

from trisearch.algorithm.clearance import _TOUCH, _segment_distances, translation_pieces
from trisearch.kernel import _clearance  # noqa: F401  (registers segments.JITABLE)
from trisearch.segments import closest_approach, segment_distance

_nb_approach = njit(closest_approach)
_nb_segment = njit(segment_distance)
V_MAX, ACC = 0.5, 0.5


def _old_coefficients(pieces: list, length: float, tau: float) -> tuple[float, float, float]:
    if not pieces or tau < pieces[0][0]:
        return 0.0, 0.0, 0.0
    for a, b, s0, s1, s2 in pieces:
        if a <= tau < b:
            u = tau - a
            return s0 + s1 * u + s2 * u * u, s1 + 2.0 * s2 * u, s2
    return length, 0.0, 0.0


def _old_pair_min_distance(si, ei, t0_i, sj, ej, t0_j, duration):  # type: ignore[no-untyped-def]
    """algorithm/clearance.pair_min_distance as it was (np.roots), the oracle."""
    robots = []
    for s, e, t0 in ((si, ei, t0_i), (sj, ej, t0_j)):
        d = np.asarray(e, float) - np.asarray(s, float)
        length = float(math.hypot(d[0], d[1]))
        unit = d / length if length > 0 else np.zeros(2)
        robots.append((np.asarray(s, float), unit, length,
                       translation_pieces(t0, length, V_MAX, ACC)))
    cuts = {0.0, duration}
    for *_x, pieces in robots:
        for a, b, *_ in pieces:
            cuts.update((a, b))
    times = sorted(t for t in cuts if 0.0 <= t <= duration)
    best, when = math.inf, 0.0
    for lo, hi in zip(times[:-1], times[1:], strict=True):
        coef = []
        for s, unit, length, pieces in robots:
            c0, c1, c2 = _old_coefficients(pieces, length, lo)
            coef.append((s + c0 * unit, c1 * unit, c2 * unit))
        dp, dq, dr = (coef[0][q] - coef[1][q] for q in range(3))
        cands = [0.0, hi - lo]
        cubic = [2.0 * dr @ dr, 3.0 * dq @ dr, dq @ dq + 2.0 * dp @ dr, dp @ dq]
        if any(abs(c) > 1e-15 for c in cubic[:3]):
            for root in np.roots(np.trim_zeros(np.array(cubic), "f")):
                if abs(root.imag) < 1e-9 and 0.0 < root.real < hi - lo:
                    cands.append(float(root.real))
        for w in sorted(cands):
            diff = dp + dq * w + dr * w * w
            d = float(math.hypot(diff[0], diff[1]))
            if d < best - _TOUCH:
                best, when = d, lo + w
            elif d < best:
                best = d
    return best, when


def _random_pair(rng: random.Random) -> tuple:
    """Two moves as the engines make them (one lattice edge or none, unit a) or arbitrary."""
    def move() -> tuple[float, float, float, float]:
        x, y = rng.uniform(-2, 2), rng.uniform(-2, 2)
        kind = rng.random()
        if kind < 0.2:
            return x, y, x, y
        if kind < 0.7:
            ang = math.pi / 3 * rng.randrange(6)
            return x, y, x + math.cos(ang), y + math.sin(ang)
        return x, y, rng.uniform(-2, 2), rng.uniform(-2, 2)
    t_c = 1.0
    a, b = move(), move()
    t0_i, t0_j = t_c + rng.choice([0.0, rng.uniform(0, 3)]), t_c + rng.choice([0.0, 1.5])
    duration = max(t0_i, t0_j) + 12.0 * rng.choice([0.5, 1.0, 1.0])
    return a, t0_i, b, t0_j, duration


def test_compiled_and_interpreted_closest_approach_are_the_same_floats() -> None:
    rng = random.Random(5)
    for _ in range(3000):
        a, t0_i, b, t0_j, duration = _random_pair(rng)
        args = (*a, t0_i, *b, t0_j, V_MAX, ACC, duration, _TOUCH)
        assert closest_approach(*args) == _nb_approach(*args)


def test_closest_approach_equals_the_np_roots_form_to_the_touch_tolerance() -> None:
    rng = random.Random(6)
    worst = 0.0
    for _ in range(3000):
        a, t0_i, b, t0_j, duration = _random_pair(rng)
        d, when = closest_approach(*a, t0_i, *b, t0_j, V_MAX, ACC, duration, _TOUCH)
        d_old, _when = _old_pair_min_distance(a[:2], a[2:], t0_i, b[:2], b[2:], t0_j,
                                              duration)
        worst = max(worst, abs(d - d_old))
        assert 0.0 <= when <= duration
    assert worst <= _TOUCH


def test_closest_approach_is_a_true_minimum_of_the_sampled_motion() -> None:
    rng = random.Random(7)
    for _ in range(200):
        a, t0_i, b, t0_j, duration = _random_pair(rng)
        d, when = closest_approach(*a, t0_i, *b, t0_j, V_MAX, ACC, duration, _TOUCH)

        def where(x0, y0, x1, y1, t0, t):  # type: ignore[no-untyped-def]
            length = math.hypot(x1 - x0, y1 - y0)
            s = 0.0
            for pa, pb, s0, s1, s2 in translation_pieces(t0, length, V_MAX, ACC):
                if t >= pb:
                    s = length
                elif t >= pa:
                    s = s0 + s1 * (t - pa) + s2 * (t - pa) ** 2
            f = s / length if length > 0 else 0.0
            return x0 + f * (x1 - x0), y0 + f * (y1 - y0)

        sampled = min(math.dist(where(*a, t0_i, t), where(*b, t0_j, t))
                      for t in np.linspace(0.0, duration, 400))
        assert d <= sampled + 1e-12
        assert math.dist(where(*a, t0_i, when), where(*b, t0_j, when)) <= d + 1e-6


def test_segment_distance_compiled_interpreted_and_vectorised_agree() -> None:
    rng = random.Random(8)
    s = np.array([[[rng.uniform(-2, 2), rng.uniform(-2, 2)] for _ in range(400)]])
    e = s + np.array([[[rng.choice([0.0, 1.0]) * rng.uniform(-1, 1), rng.uniform(-1, 1)]
                       for _ in range(400)]])
    ii, jj = np.arange(0, 400, 2), np.arange(1, 400, 2)
    vec = _segment_distances(s, e, ii, jj)[0]
    for q, (i, j) in enumerate(zip(ii, jj, strict=True)):
        args = (*s[0, i], *e[0, i], *s[0, j], *e[0, j])
        assert segment_distance(*args) == _nb_segment(*args) == vec[q]


def test_the_kernels_candidate_order_is_np_lexsort() -> None:
    from trisearch.kernel._clearance import _order

    rng = np.random.default_rng(9)
    for n in (0, 1, 2, 7, 64, 1000):
        b = rng.choice([0.5, 0.8660254037844386, 1.0, 1.5], size=n) + 0.0
        key = rng.permutation(3 * n + 1)[:n].astype(np.int64)
        assert _order(b, key).tolist() == np.lexsort((key, b)).tolist()
