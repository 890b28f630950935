"""Ass. 2.8: the convex part of the boundary has curvature <= 1/r_st (radius >= r_st).

Convexity is judged from inside A_d: every boundary ring is walked with A_d on its left, so the
boundary is convex where it turns left (a room's corner), and concave where it turns right (an
obstacle's corner, seen from the free space).  Only convex parts are measured.

Radius of curvature at scale ``s``
    The ring is resampled every ``s/16`` of arc length; at each sample a circle is fitted (linear
    least squares on ``v = A (u^2 + v^2) + B u + D`` in the frame of the window's chord: exact for
    points on a circle, a straight line reads as radius infinity) to the samples within ``s`` of
    arc length on either side.  Its radius is the reading at scale s.  At a polygon corner
    turning by beta (radians) the reading is about ``s / beta`` (0.62 s for a right angle, s for a
    hexagon's corner), so corners read small; on an arc of radius R >= 3 s the reading is R.

Vector maps (``raster_resolution`` is None)
    The base scale is ``s0 = r_st / 4``.  Where the reading at s0 is at least ``3 s0`` the
    boundary is smooth at that scale, and the reading is refined at the scales
    ``s0 sqrt(2)^j`` (up to 32 s0) while it stays at least 3 times the scale; the radius at a
    point is the reading at the largest such scale.  So a circle drawn with n >= 64 edges reads as
    its radius R within 1 % at any size (the window then spans several edges), while a vertex
    turning by more than about 19 degrees reads below 3 s0 = 0.75 r_st and is a corner.
    Holds when the smallest radius is >= 0.98 r_st (2 %: the stated accuracy of the reading).

Raster maps (``raster_resolution = res`` is set)
    The outline is first smoothed along the boundary with a Gaussian of 1.5 pixels, then read at
    the single scale ``s = max(r_st / 2, 8 res)``.  On staircase circles of radius 0.48-5 m (raw
    and Douglas-Peucker-simplified, 0.05 m pixels, scales 0.3-1 m) the reading of the curvature
    was never more than ``1.84 res / s^2`` too high; the tolerance is ``2 res / s^2``, i.e.
    2.8 holds when the largest convex curvature is <= 1/r_st + 2 res / s^2 (as a radius: 0.99 m
    for r_st = 1.3 m and 0.05 m pixels, s = 13 pixels).  Real corners still read far below
    that: a corner turning by more than about ``s / threshold`` radians is seen (37 degrees at
    r_st = 1.3 m and 0.05 m pixels).  When r_st is only a few pixels, a corner and an arc of
    radius r_st differ by about one pixel and the check says so through that angle.  Readings
    are refined at larger scales (as for vectors) only where even the curvature less its
    tolerance is smooth.

``measured`` is the smallest convex radius of curvature found (m; null when the boundary has no
convex part), ``required`` is r_st.  Witnesses are the points of smallest radius of every stretch
of boundary that fails (snapped to the polygon vertex there, if any).
"""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry import Point

from trisearch.accessibility import Accessibility
from trisearch.assumptions.geometry import free_space, rings_left_inside
from trisearch.assumptions.result import AssumptionResult, Highlight, fmt_len, fmt_xy
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = [
    "RASTER_TOLERANCE",
    "VECTOR_TOLERANCE",
    "check_2_8",
    "curvature_scale",
    "max_r_st_2_8",
    "radius_profile",
    "radius_profiles",
]

#: Relative tolerance on the radius for vector maps.
VECTOR_TOLERANCE = 0.02
#: Curvature tolerance for raster maps is RASTER_TOLERANCE * res / s^2.
RASTER_TOLERANCE = 2.0
#: Raster outlines are first smoothed with a Gaussian of this many pixels (along the boundary).
RASTER_SMOOTHING = 1.5
#: Readings are refined at larger scales while radius >= SMOOTH_RATIO * scale.
SMOOTH_RATIO = 3.0
#: Samples per scale length.
SAMPLES_PER_SCALE = 16
#: Centres fitted per pass (arrays of (2k+1) x _CHUNK: small enough to stay in the cache;
#: the curvatures do not depend on it).
_CHUNK = 4096


def curvature_scale(params: Params, raster_resolution: float | None) -> float:
    """The scale (m) at which 2.8 reads the boundary (see the module docstring)."""
    if raster_resolution is None:
        return params.r_st / 4.0
    res = float(raster_resolution)
    return max(params.r_st / 2.0, 8.0 * res)


def smooth_ring(ring: np.ndarray, sigma: float) -> np.ndarray:
    """The closed ring resampled every sigma/6 and smoothed with a Gaussian of ``sigma`` (m)."""
    return smooth_rings([ring], sigma)[0]


def smooth_rings(rings: list[np.ndarray], sigma: float) -> list[np.ndarray]:
    """:func:`smooth_ring` of every ring, computed together: each ring's Gaussian (``m`` samples
    either side, weights normalised per ring) is added offset by offset over all rings at once,
    in the same order for every point, so each result is the one ring's alone, bit for bit
    (an offset beyond a ring's ``m`` adds an exact zero)."""
    if not rings:
        return []
    pts, weights = [], []
    for ring in rings:
        p, dl, _ = _resample(ring, sigma / 6.0)
        sig = sigma / dl
        m = int(math.ceil(3.0 * sig))
        wgt = np.exp(-0.5 * (np.arange(-m, m + 1) / sig) ** 2)
        weights.append(wgt / wgt.sum())
        pts.append(p)
    sizes = np.array([len(p) for p in pts])
    starts = np.repeat(np.cumsum(sizes) - sizes, sizes)
    local = np.arange(int(sizes.sum())) - starts
    n = np.repeat(sizes, sizes)
    half = np.array([(len(w) - 1) // 2 for w in weights])
    big = int(half.max())
    table = np.zeros((len(rings), 2 * big + 1))  # ring k's weight at offset o: table[k, big + o]
    for k, wgt in enumerate(weights):
        table[k, big - half[k]:big + half[k] + 1] = wgt
    owner = np.repeat(np.arange(len(rings)), sizes)
    allp = np.vstack(pts)
    out = np.zeros_like(allp)
    for off in range(-big, big + 1):
        out += table[owner, big + off][:, None] * allp[starts + (local + off) % n]
    ends = np.cumsum(sizes)
    return [np.vstack([out[e - k:e], out[e - k:e - k + 1]]) for e, k in zip(ends, sizes,
                                                                           strict=True)]


def _resample(ring: np.ndarray, delta: float) -> tuple[np.ndarray, float, np.ndarray]:
    """Uniform arc-length samples of a closed ring; returns (points, spacing, cumulative arc)."""
    seg = np.hypot(*np.diff(ring, axis=0).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    length = float(cum[-1])
    n = max(int(math.ceil(length / delta)), 16)
    t = np.arange(n) * (length / n)
    pts = np.column_stack([np.interp(t, cum, ring[:, 0]), np.interp(t, cum, ring[:, 1])])
    return pts, length / n, cum


def _fit_curvature(pts: np.ndarray, k: int, scale: float) -> np.ndarray:
    """Signed curvature (positive = turning left) of the circle fitted to each window of 2k+1
    (:func:`_fit_curvatures` of one ring)."""
    return _fit_curvatures([pts], k, [scale])[0]


def _fit_curvatures(rings: list[np.ndarray], k: int, scales: list[float]) -> list[np.ndarray]:
    """Signed curvature (positive = turning left) of the circle fitted to each window of 2k+1
    samples of each closed ring (``rings[r]`` at scale ``scales[r]``), all rings at once.

    The least-squares system of each window, ``sum over the window of x x^T`` with
    ``x = (u^2 + v^2, u, 1)``, is summed term by term in window order, window position by
    position over many centres at once (``(2k+1, m)`` arrays): the sums ``einsum("nki,nkj->nij")``
    forms, in its order, bit for bit (``tests/test_curvature_sums.py``), without the
    ``(m, 2k+1, 3)`` array and the nine products per term.  Every operation is per centre, so a
    centre's curvature is the same whichever centres share its arrays: the speckle map's
    thousand rings of ~100 samples each are fitted in one pass instead of a thousand
    (issue 23), in chunks of ``_CHUNK`` centres; a chunk of one centre is summed by einsum,
    in the same order (numpy would sum a ``(2k+1, 1)`` array pairwise)."""
    sizes = np.array([len(p) for p in rings], dtype=np.int64)
    first = np.cumsum(np.r_[0, sizes])
    allp = np.concatenate(rings) if rings else np.zeros((0, 2))
    ring = np.repeat(np.arange(len(rings)), sizes)
    out = np.empty(len(allp))
    for lo in range(0, len(allp), _CHUNK):
        r = ring[lo:lo + _CHUNK]
        base = first[r]
        centre = np.arange(lo, lo + len(r)) - base
        scale = np.asarray(scales, dtype=float)[r]
        out[lo:lo + len(r)] = _fit_windows(allp, k, scale, centre, sizes[r], base) / scale
    return [out[first[i]:first[i + 1]] for i in range(len(rings))]


def _fit_windows(pts: np.ndarray, k: int, scale: np.ndarray, centre: np.ndarray, n: np.ndarray,
                 base: np.ndarray) -> np.ndarray:
    """``2 A / sqrt(B^2 + 1 - 4 A D)`` of the circle fitted at each centre (sample ``centre``
    of the ring of ``n`` samples starting at row ``base`` of ``pts``), coordinates divided by
    the centre's ``scale``."""
    offsets = np.arange(-k, k + 1)
    win = pts[base + (offsets[:, None] + centre[None, :]) % n]  # (2k+1, m, 2)
    d = (win - pts[base + centre][None, :, :]) / scale[None, :, None]
    chord = win[-1] - win[0]
    norm = np.hypot(chord[:, 0], chord[:, 1])
    fallback = pts[base + (centre + 1) % n] - pts[base + (centre - 1) % n]
    chord = np.where(norm[:, None] > 1e-12, chord, fallback)
    chord /= np.maximum(np.hypot(chord[:, 0], chord[:, 1]), 1e-300)[:, None]
    u = d[..., 0] * chord[:, 0] + d[..., 1] * chord[:, 1]
    v = -d[..., 0] * chord[:, 1] + d[..., 1] * chord[:, 0]
    m, rhs = _normal_equations(u, v)
    a, b, c = np.linalg.solve(m + 1e-12 * np.eye(3), rhs[..., None])[..., 0].T
    return 2.0 * a / np.sqrt(np.maximum(b * b + 1.0 - 4.0 * a * c, 1e-300))


def _normal_equations(u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``sum x x^T`` and ``sum x v`` over axis 0 of ``(K, m)`` window coordinates, with
    ``x = (u^2 + v^2, u, 1)``; summed in window order (a reduction over the outer axis of a
    C-ordered array adds term after term).  One centre alone is left to einsum, which adds
    term after term there too, where numpy's sum of a ``(K, 1)`` array would add pairwise."""
    w = u * u + v * v
    if u.shape[1] == 1:
        x = np.ascontiguousarray(np.stack([w, u, np.ones_like(u)], axis=2).transpose(1, 0, 2))
        return np.einsum("nki,nkj->nij", x, x), np.einsum("nki,nk->ni", x,
                                                            np.ascontiguousarray(v.T))
    m = np.empty((u.shape[1], 3, 3))
    m[:, 0, 0] = (w * w).sum(axis=0)
    m[:, 0, 1] = m[:, 1, 0] = (w * u).sum(axis=0)
    m[:, 0, 2] = m[:, 2, 0] = w.sum(axis=0)
    m[:, 1, 1] = (u * u).sum(axis=0)
    m[:, 1, 2] = m[:, 2, 1] = u.sum(axis=0)
    m[:, 2, 2] = float(len(u))  # a sum of ones
    rhs = np.column_stack([(w * v).sum(axis=0), (u * v).sum(axis=0), v.sum(axis=0)])
    return m, rhs


def radius_profile(
    ring: np.ndarray, s0: float, *, noise: float = 0.0, refine: bool = True
) -> tuple[np.ndarray, np.ndarray, float]:
    """Radius of curvature along a ring (inside on the left) at base scale ``s0``.

    ``noise`` is the curvature uncertainty times scale squared (``3 res`` for rasters, else 0):
    a reading is refined at a larger scale only while even its curvature less that uncertainty
    keeps the radius at least 3 times the scale.  Returns ``(points, radius, spacing)``: samples
    every ``s0/16``, the radius at each (``inf`` where straight or concave), the sample spacing.
    """
    return radius_profiles([ring], s0, noise=noise, refine=refine)[0]


def radius_profiles(
    rings: list[np.ndarray], s0: float, *, noise: float = 0.0, refine: bool = True
) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """:func:`radius_profile` of each ring; the readings at the base scale are fitted for all
    rings at once (:func:`_fit_curvatures`, each ring's the same as alone)."""
    reads = []
    for ring in rings:
        seg = np.hypot(*np.diff(ring, axis=0).T)
        length = float(seg.sum())
        s = min(s0, length / 6.0)
        pts, dl, _ = _resample(ring, s / SAMPLES_PER_SCALE)
        reads.append((pts, dl, s, length, max(1, int(round(s / dl)))))
    kaps: list[np.ndarray] = [np.zeros(0)] * len(rings)
    for k in sorted({r[4] for r in reads}):
        which = [i for i, r in enumerate(reads) if r[4] == k]
        fits = _fit_curvatures([reads[i][0] for i in which], k, [reads[i][2] for i in which])
        for i, kap in zip(which, fits, strict=True):
            kaps[i] = kap
    return [_refined(ring, pts, dl, s, length, kap, noise, refine)
            for ring, (pts, dl, s, length, _), kap in zip(rings, reads, kaps, strict=True)]


def _refined(ring: np.ndarray, pts: np.ndarray, dl: float, s0: float, length: float,
             kap: np.ndarray, noise: float, refine: bool
             ) -> tuple[np.ndarray, np.ndarray, float]:
    """The profile of :func:`radius_profile` from the reading ``kap`` at the ring's scale
    ``s0`` (samples ``pts`` every ``dl``), refined at larger scales where smooth."""

    def radius_of(kappa: np.ndarray, sigma: float) -> tuple[np.ndarray, np.ndarray]:
        raw = np.where(kappa > 0, 1.0 / np.maximum(kappa, 1e-300), np.inf)
        low = kappa - noise / (sigma * sigma)
        corrected = np.where(low > 0, 1.0 / np.maximum(low, 1e-300), np.inf)
        return raw, corrected

    best, corrected = radius_of(kap, s0)
    smooth = corrected >= SMOOTH_RATIO * s0
    sigma = s0
    t = np.arange(len(pts)) * dl
    while refine and smooth.any():
        sigma *= math.sqrt(2.0)
        if sigma > 32.0 * s0 or sigma > length / 6.0:
            break
        p2, dl2, _ = _resample(ring, sigma / SAMPLES_PER_SCALE)
        k2 = max(1, int(round(sigma / dl2)))
        raw2, corr2 = radius_of(_fit_curvature(p2, k2, sigma), sigma)
        at = np.rint(t / dl2).astype(int) % len(p2)
        smooth &= corr2[at] >= SMOOTH_RATIO * sigma
        best = np.where(smooth, raw2[at], best)
    return pts, best, dl


def _turns_left_somewhere(ring: np.ndarray) -> bool:
    """Whether the closed ring turns left at some vertex (:func:`_turning_left` of one)."""
    return bool(_turning_left([ring])[0])


def _turning_left(rings: list[np.ndarray]) -> np.ndarray:
    """For each closed ring: whether it turns left somewhere (a cross product of two
    consecutive non-zero edges above 1e-12 of the first's squared length), all rings at once,
    edge by edge as each ring alone; a ring of fewer than 3 such edges does not."""
    if not rings:
        return np.zeros(0, dtype=bool)
    d = np.diff(np.concatenate(rings), axis=0)
    ring = np.repeat(np.arange(len(rings)), [len(r) for r in rings])[:-1]
    keep = np.ones(len(d), dtype=bool)
    keep[np.cumsum([len(r) for r in rings])[:-1] - 1] = False  # the step from ring to ring
    keep &= np.hypot(d[:, 0], d[:, 1]) > 0
    d, ring = d[keep], ring[keep]
    count = np.bincount(ring, minlength=len(rings))
    start = np.cumsum(count) - count
    nxt = np.arange(len(d)) + 1
    last = start + count - 1
    nxt[last[count > 0]] = start[count > 0]  # each ring's last edge is followed by its first
    cross = d[:, 0] * d[nxt, 1] - d[:, 1] * d[nxt, 0]
    left = cross > 1e-12 * np.einsum("ij,ij->i", d, d)
    return (np.bincount(ring[left], minlength=len(rings)) > 0) & (count >= 3)


def _runs(mask: np.ndarray) -> list[np.ndarray]:
    """Indices of each cyclic run of True in ``mask``."""
    n = len(mask)
    if not mask.any():
        return []
    if mask.all():
        return [np.arange(n)]
    start = int(np.flatnonzero(~mask)[0])
    rolled = np.roll(mask, -start)
    idx = (np.arange(n) + start) % n
    edges = np.diff(np.r_[0, rolled.astype(int), 0])
    ups, downs = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return [idx[a:b] for a, b in zip(ups, downs, strict=True)]


def _threshold(params: Params, res: float | None, s0: float) -> float:
    """The smallest radius that still holds (r_st less the stated tolerance)."""
    if res is not None:
        return 1.0 / (1.0 / params.r_st + RASTER_TOLERANCE * float(res) / (s0 * s0))
    return params.r_st * (1.0 - VECTOR_TOLERANCE)


class _Convex:
    """The rings of ``fs`` that turn left somewhere, their lines as 2.8 reads them (smoothed on
    a raster map) and their radius profiles per scale.  None depends on r_st (only the scale
    does, and on a raster map it stays at 8 pixels for every r_st below 16 pixels), so
    check_2_8, its bisection and ``suggest`` read each ring once per scale."""

    def __init__(self, fs: object, res: float | None) -> None:
        self.res = res
        rings = rings_left_inside(fs)
        self.rings = [r for r, left in zip(rings, _turning_left(rings), strict=True) if left]
        self.lines = self.rings if res is None else smooth_rings(
            self.rings, RASTER_SMOOTHING * float(res))
        self._profiles: dict[tuple[int, float], tuple[np.ndarray, np.ndarray, float]] = {}

    def profile(self, k: int, s0: float) -> tuple[np.ndarray, np.ndarray, float]:
        """:func:`radius_profile` of line ``k`` at scale ``s0`` (computed once)."""
        return self.profiles([k], s0)[0]

    def profiles(self, ks: list[int], s0: float) -> list[tuple[np.ndarray, np.ndarray, float]]:
        """:meth:`profile` of each line of ``ks``; those not yet read are read together
        (:func:`radius_profiles`: the same profiles as one by one)."""
        todo = [k for k in dict.fromkeys(ks) if (k, s0) not in self._profiles]
        if todo:
            noise = RASTER_TOLERANCE * float(self.res) if self.res is not None else 0.0
            got = radius_profiles([self.lines[k] for k in todo], s0, noise=noise)
            self._profiles.update({(k, s0): g for k, g in zip(todo, got, strict=True)})
        return [self._profiles[(k, s0)] for k in ks]


def _fails(convex: _Convex, params: Params, first: list[int]) -> bool:
    """Whether 2.8 fails (``bool(_measure(...)[2])``, the same test), stopped at the first
    ring that fails, trying the rings of ``first`` first (and recording there the one that
    failed)."""
    res = convex.res
    s0 = curvature_scale(params, res)
    threshold = _threshold(params, res, s0)
    order = first + [k for k in range(len(convex.lines)) if k not in first]
    for k in order:
        radius = convex.profile(k, s0)[1]
        if len(radius) and bool((radius < threshold).any()):
            first[:] = [k]
            return True
    return False


def _measure(fs: object, params: Params, res: float | None, convex: _Convex | None = None
             ) -> tuple[float, tuple[float, float] | None, list[tuple[float, float, float]]]:
    """``(smallest convex radius, where, failing places (radius, x, y) sorted)``."""
    convex = convex if convex is not None else _Convex(fs, res)
    s0 = curvature_scale(params, res)
    threshold = _threshold(params, res, s0)
    smallest, where = math.inf, None
    places: list[tuple[float, float, float]] = []
    for ring, (pts, radius, dl) in zip(convex.rings, convex.profiles(
            list(range(len(convex.rings))), s0), strict=True):
        if len(radius) and float(radius.min()) < smallest:
            smallest = float(radius.min())
            where = (float(pts[int(np.argmin(radius))][0]), float(pts[int(np.argmin(radius))][1]))
        verts = ring[:-1]
        for run in _runs(radius < threshold):
            i = run[int(np.argmin(radius[run]))]
            x, y = pts[i]
            dv = np.hypot(verts[:, 0] - x, verts[:, 1] - y)
            j = int(np.argmin(dv))
            if dv[j] <= 2.0 * dl:
                x, y = verts[j]
            places.append((float(radius[i]), float(x), float(y)))
    places.sort()
    return smallest, where, places


def max_r_st_2_8(fs: object, params: Params, res: float | None, *, steps: int = 8,
                 fails_at_r_st: bool = False, convex: _Convex | None = None) -> float | None:
    """The largest r_st (<= ``params.r_st``) at which 2.8 holds on ``fs``, by bisection on a
    log scale; ``None`` when it fails even at the bottom of the range.

    On raster maps the range reaches down to one pixel (below 16 pixels the scale stays at 8
    pixels while the threshold falls with r_st).  On vector maps the reading of a corner scales
    with r_st (the scale is r_st/4), so a corner that fails at r_st/4 fails at every r_st: the
    range is [r_st/4, r_st].
    """
    convex = convex if convex is not None else _Convex(fs, res)
    first: list[int] = []  # the ring that failed last: tried first next time

    def holds(r: float) -> bool:
        return not _fails(convex, params.replace(r_st=r), first)

    hi = params.r_st
    if not fails_at_r_st and holds(hi):
        return hi
    lo = float(res) if res is not None else hi / 4.0
    if lo >= hi or not holds(lo):
        return None
    for _ in range(steps):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if holds(mid) else (lo, mid)
    return lo


def check_2_8(
    search_map: SearchMap, params: Params, *, acc: Accessibility | None = None
) -> AssumptionResult:
    """Ass. 2.8: every convex part of the boundary of A_d has radius of curvature >= r_st.

    Parameters
    ----------
    search_map, params
        The map (``raster_resolution`` selects the raster rule) and the parameters (r_st).
    acc
        Unused; accepted so that every check has the same signature.

    Returns
    -------
    AssumptionResult
        ``measured`` = smallest convex radius of curvature (m), ``required`` = r_st,
        ``tolerance`` = r_st less the smallest radius that still holds; witnesses are points of
        the boundary where the radius is too small; ``extra`` gives the scale and the smallest
        corner turn visible at it; the tightest curve is highlighted even when it holds.
    """
    res = search_map.raster_resolution
    raster = res is not None
    s0 = curvature_scale(params, res)
    r_st = params.r_st
    threshold = _threshold(params, res, s0)
    fs = free_space(search_map)
    convex = _Convex(fs, res)  # read once: the advice's bisection reuses it
    smallest, where, places = _measure(fs, params, res, convex)
    ok = not places
    if raster:
        seen = math.degrees(0.98 * s0 / threshold)
        how = (f"at scale {fmt_len(s0)} m = {s0 / float(res):.3g} pixels of {fmt_len(res)} m, "
               f"outline smoothed over {RASTER_SMOOTHING:g} pixels (staircase tolerance: holds if "
               f"radius >= {fmt_len(threshold)} m; corners turning more than about {seen:.0f} "
               "degrees are seen, flatter ones are not)")
    else:
        seen = 19.0
        how = (f"at scale {fmt_len(s0)} m = r_st/4, refined on smooth stretches (holds if radius "
               f">= {fmt_len(threshold)} m, {VECTOR_TOLERANCE:.0%} tolerance; vertices turning "
               "more than about 19 degrees are corners)")
    if math.isinf(smallest):
        detail = f"the boundary of A_d has no convex part; measured {how}"
    elif ok:
        rel = ">=" if smallest >= r_st else "is below but within the tolerance of"
        detail = (f"smallest convex radius of curvature {fmt_len(smallest)} m {rel} r_st = "
                  f"{fmt_len(r_st)} m, measured from inside A_d {how}")
    else:
        shown = ", ".join(f"{fmt_len(r)} m at {fmt_xy(x, y)}" for r, x, y in places[:4])
        more = f" and {len(places) - 4} more" if len(places) > 4 else ""
        detail = (f"{len(places)} convex place(s) with radius of curvature below r_st = "
                  f"{fmt_len(r_st)} m: {shown}{more}; measured from inside A_d {how}")
    highlights = () if where is None else (
        Highlight(f"2.8 tightest {fmt_len(smallest)} m", Point(*where)),)
    return AssumptionResult.make(
        "2.8", "convex boundary curvature <= 1/r_st", ok,
        None if math.isinf(smallest) else smallest, r_st,
        [Point(x, y) for _, x, y in places], detail, "m",
        tolerance=r_st - threshold, within_tolerance=ok and smallest < r_st,
        places=[{"radius": r, "at": [x, y], "text": f"radius {fmt_len(r)} m at {fmt_xy(x, y)}"}
                for r, x, y in places],
        highlights=highlights, extra={"scale": s0, "smallest_visible_turn_deg": seen},
        to_change="" if ok else _to_change_2_8(fs, params, res, smallest, convex),
    )


def _to_change_2_8(fs: object, params: Params, res: float | None, smallest: float,
                   convex: _Convex) -> str:
    best = max_r_st_2_8(fs, params, res, fails_at_r_st=True, convex=convex)
    if best is None:
        low = res if res is not None else params.r_st / 4
        return (f"no r_st down to {fmt_len(low)} m helps: the boundary has sharp "
                "convex corners, which read as corners at every scale; round them (radius >= "
                "r_st) or rely on the coverage certificate, which says whether they matter")
    from trisearch.assumptions.domain import advise

    at = params.replace(r_st=best)
    seen = _measure(fs, at, res, convex)[0]
    floor = _threshold(at, res, curvature_scale(at, res))
    scale = (f"; the radius is read at a scale that shrinks with r_st: the measured "
             f"{fmt_len(smallest)} m is at r_st = {fmt_len(params.r_st)} m, "
             f"at r_st = {fmt_len(best)} m the tightest convex curve reads "
             f"{fmt_len(seen)} m, which holds there (>= {fmt_len(floor)} m with the "
             f"tolerance)" if math.isfinite(seen) else "")
    then = best - params.r_safe
    if then <= 0:
        return (f"2.8 needs r_st <= {fmt_len(best)} m (bisection{scale}), but 2.6 needs "
                f"r_st >= a + "
                f"r_safe > r_safe = {fmt_len(params.r_safe)} m: no a meets both (short by "
                f"more than {fmt_len(-then)} m); round the corners, or judge by the coverage "
                f"certificate")
    return (f"2.8 needs r_st <= {fmt_len(best)} m (bisection{scale}; then 2.6 needs "
            f"{advise('a', '<=', then, params)}, as a <= r_st - r_safe)")
