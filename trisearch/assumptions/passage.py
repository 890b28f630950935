"""Ass. 2.4: every passage of A_d is wider than ``w = a + 2 r_safe``.

The paper speaks of the width between two obstacles, or between an obstacle and the boundary.
A narrow neck of the outer boundary, or a narrow dead-end slot, blocks robots just as well, so
the width is measured between any two parts of the boundary of A_d that *face each other*:

* Two boundary points p, q *face each other across a passage* when the open segment pq lies in
  A_d and either they are on different boundary rings (an obstacle and the wall, two obstacles),
  or they are on the same ring and the shorter way from p to q along the ring is more than
  ``KAPPA = 2`` times |pq| and longer than |pq| by at least w (a neck, a slot, a corridor of the
  outer wall; a notch less than w/2 deep, such as a stray pixel of a raster map, is not a
  passage: it is an alcove, which the coverage certificate judges).  The two sides of a
  corner of interior angle theta are at most 1/sin(theta/2) times their distance apart along the
  ring, so the sides of a corner of 60 degrees or more never face each other: room corners and
  obstacle corners are not passages.  A sharper wedge is a narrow dead end and is reported.
* ``W_pass`` is the smallest |pq| over facing pairs.  It is computed exactly for polygons: the
  boundary is sampled at every vertex and every ``w/4`` along the edges, and the distance from
  each sample to every boundary edge within ``2 w`` is the exact point-segment distance (the
  distance between two polygonal chains is always attained at a vertex of one of them).
  Ass. 2.4 holds when W_pass > w (strictly, as the paper says "wider than").

As an independent second test (:mod:`.erosion`), A_d is eroded by a disc of radius ``w/2``: if the
erosion of a component of A_d falls apart, or vanishes, a disc of diameter w cannot pass
somewhere, which is a neck narrower than w.  Such a place is reported too if the facing-pair test
has not already found it.

Passages as a roboticist sees them: the narrow chords are grouped into passages, and every
passage is one witness: its narrowest chord, with its width, centre, length, the two boundary
parts it separates and whether a robot of radius r_safe can pass at all.  A passage is a gap
between two boundary parts: chords that join the same two rings (or one ring to itself), whose
ends lie within w of each other and whose directions differ by less than 30 degrees are one
passage; so the gaps on either side of an obstacle, or between neighbouring obstacles, are
separate passages, each with its own width, and a side slot stays apart from the corridor it
opens into.  All are kept, widest first; an erosion neck is listed only when no narrow chord
lies within w of it, and once.

Raster maps are measured on the pixels as drawn (``SearchMap.pixel_free_space``, the exact
outline before simplification): two obstacles that do not touch in the image are at least one
pixel apart there, so no passage between them is narrower than a pixel.  A gap narrower than one
pixel between two parts of *one* ring (one obstacle, or the wall) is a drawing artefact, not a
passage.

``measured`` is W_pass (null when no facing pair is closer than 2 w), ``required`` is w.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import shapely
from shapely.geometry import LineString
from shapely.geometry.base import BaseGeometry

from trisearch.accessibility import Accessibility
from trisearch.assumptions.erosion import _erosion_necks
from trisearch.assumptions.gaps import passages
from trisearch.assumptions.geometry import (
    drawn_free_space,
    outer_rings,
    rings_left_inside,
)
from trisearch.assumptions.local import LocalCovers
from trisearch.assumptions.result import AssumptionResult, Highlight, fmt_len, fmt_xy
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["KAPPA", "MIN_DETOUR", "check_2_4", "facing_chords", "grid_bound_2_4", "passage_width"]

#: Two points of one ring face each other when the way along the ring exceeds KAPPA x distance
KAPPA = 2.0
#: ... and exceeds the distance by at least MIN_DETOUR x w (so a notch must be >= w/2 deep).
MIN_DETOUR = 1.0
#: A stretch of one ring turning by at most this much holds no facing pair (facing_chords).
_PRUNE_TURN = 2.0 * math.acos((1.0 + 1e-6) / KAPPA)
#: Pieces of ring queried as one: at most _PIECE_LEN x w of arc, _PIECE_TURN of turning.
_PIECE_LEN = 0.5
_PIECE_TURN = math.pi / 6.0
#: Search radii tried in turn, as fractions of the reach; facing candidates tried per sample.
#: (Only the speed depends on them: a round's candidates are the nearest of the next one's.
#: From 1/32: the rounds of 1/128 and 1/64 found nothing on a raster map, where no two facing
#: boundary parts are closer than a pixel.)
_ROUNDS = tuple(2.0 ** -k for k in range(5, -1, -1))  # 1/32, 1/16, ..., 1
_TRIES = 4


def passage_width(params: Params) -> float:
    """``w = a + 2 r_safe``, the width every passage must exceed (Ass. 2.4)."""
    return params.a + 2.0 * params.r_safe


def _sample_rings(rings: list[np.ndarray], h: float) -> dict[str, np.ndarray]:
    """Sample every ring at its vertices and every ``h``; the samples' sub-segments too.

    All rings at once; each ring's arc lengths are its own running sum, and its length its
    own sum, computed for the rings of one segment count together (a row of a 2-D array is
    added up as the ring alone would be), so every number is the ring-by-ring loop's."""
    z = np.zeros((0, 2))
    empty = {"p": z, "ring": np.zeros(0, int), "arc": np.zeros(0), "a": z, "b": z,
             "ring_len": np.zeros(0)}
    if not rings:
        return empty
    coords = np.vstack(rings)
    owner_v = np.repeat(np.arange(len(rings)), [len(c) for c in rings])
    inner = np.flatnonzero(owner_v[1:] == owner_v[:-1])  # segment k: vertex k to k + 1
    seg = coords[inner + 1] - coords[inner]
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    keep = seg_len > 0
    c0, seg, seg_len, seg_ring = coords[inner][keep], seg[keep], seg_len[keep], owner_v[inner][keep]
    if not len(seg_len):
        return empty
    start_arc, lengths = _ring_sums(seg_len, seg_ring)
    nsub = np.maximum(1, np.ceil(seg_len / h).astype(int))
    owner = np.repeat(np.arange(len(nsub)), nsub)
    frac = np.arange(len(owner)) - np.repeat(np.cumsum(nsub) - nsub, nsub)
    t = frac / nsub[owner]
    p = c0[owner] + seg[owner] * t[:, None]
    arcs = start_arc[owner] + seg_len[owner] * t
    ring = seg_ring[owner]
    # Sub-segment k runs from sample k to the next sample of the same ring (wrapping).
    nxt = np.arange(len(p)) + 1
    last = np.r_[ring[1:] != ring[:-1], True]
    firsts = np.r_[0, np.flatnonzero(last)[:-1] + 1]
    nxt[last] = firsts
    return {"p": p, "ring": ring, "arc": arcs, "a": p, "b": p[nxt], "ring_len": lengths}


def _ring_sums(seg_len: np.ndarray, seg_ring: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per segment, the length of its ring before it (``cumsum`` of its ring, shifted); per
    ring that has segments, in ring order, its length (``sum``)."""
    rings, first, count = np.unique(seg_ring, return_index=True, return_counts=True)
    start_arc = np.empty(len(seg_len))
    lengths = np.empty(len(rings))
    for n in np.unique(count):  # the rings of n segments as the rows of one array
        which = np.flatnonzero(count == n)
        idx = first[which][:, None] + np.arange(n)[None, :]
        rows = seg_len[idx]
        cum = np.cumsum(rows, axis=1)
        start_arc[idx[:, 0]] = 0.0
        start_arc[idx[:, 1:]] = cum[:, :-1]
        lengths[which] = rows.sum(axis=1)
    return start_arc, lengths


def facing_chords(
    fs: BaseGeometry, w: float, reach: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For every boundary sample of ``fs``, its shortest chord to a facing boundary point.

    Returns ``(p, q, rings)``: the chord from sample ``p[i]`` to the facing point ``q[i]``
    (two ``(k, 2)`` arrays) and the ring numbers of both ends (``(k, 2)``), for the samples that
    have a visible facing point within ``reach``.  The same arrays as
    :func:`_facing_chords_reference` (the explicit form), found with less work:

    * **Pruning the sides of one bend.**  If the tangent of a stretch of ring turns by at most
      ``theta`` in total (theta < pi), every tangent lies within theta/2 of one direction u, so
      the chord between two of its points is at least ``cos(theta/2)`` times the way along the
      ring between them (project the way onto u).  Two such points face each other only if
      that way exceeds ``KAPPA`` times the chord, i.e. only if ``KAPPA cos(theta/2) < 1``: the
      two ends of a stretch turning by at most ``2 arccos(1/KAPPA)`` (120 degrees) never face
      each other, whatever its shape.  Nor do two points less than ``MIN_DETOUR w`` apart along
      the ring.  The ring is cut into pieces (at most w/2 long, turning at most 30 degrees);
      a sample and a piece of its own ring are dropped before any distance is computed when one
      of the two ways between them along the ring turns by at most 120 degrees (less a 1e-6
      margin for rounding) or lies wholly within ``MIN_DETOUR w`` of the sample.  A convex or
      gently curved wall, a pixel speckle or a room corner thus costs nothing.
    * **Nearest first.**  A sample keeps the first visible point among its ``_TRIES`` nearest
      facing candidates; the search radius doubles through ``_ROUNDS`` x ``reach`` and a
      sample whose answer is already decided within a radius (a visible candidate, or
      ``_TRIES`` candidates tried) is not searched further.  Candidates are ordered by
      distance, ties in the order of the sub-segment tree, exactly as in the explicit form.
    """
    s = _sample_rings(rings_left_inside(fs), w / 4.0)
    n = len(s["p"])
    out_q, out_ring = np.zeros((n, 2)), np.full(n, -1)
    if n == 0:
        return np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2), dtype=int)
    s["turn"], s["ring_turn"] = _turning(s)
    pieces = _pieces(s, w)
    segs = shapely.linestrings(np.stack([s["a"], s["b"]], axis=1))
    rank = np.empty(n, dtype=int)  # the order a query of the sub-segment tree returns them in
    rank[shapely.STRtree(segs).query(shapely.box(*shapely.total_bounds(segs)))] = np.arange(n)
    s["rank"], s["segs"] = rank, segs
    shapely.prepare(fs)
    local = LocalCovers(fs)
    todo = np.arange(n)
    for k, frac in enumerate(_ROUNDS):  # pragma: no branch - the last round settles all
        last = k == len(_ROUNDS) - 1
        pi, q, d, qring = _candidates(local.contains_xy, s, pieces, todo, reach * frac, w,
                                      final=last)
        chosen, tried = _first_visible(local.covers, s["p"], pi, q, n)
        found = todo[chosen[todo] >= 0]
        out_q[found], out_ring[found] = q[chosen[found]], qring[chosen[found]]
        settled = (chosen[todo] >= 0) | (tried[todo] >= _TRIES) | last
        todo = todo[~settled]
        if not len(todo):
            break
    ok = out_ring >= 0
    return s["p"][ok], out_q[ok], np.column_stack([s["ring"][ok], out_ring[ok]])


def _turning(s: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Absolute turning of the boundary from its ring's first sample to each sample, and each
    ring's total (the turn at the first sample, closing the ring, is only in the total)."""
    v = s["b"] - s["a"]
    ang = np.arctan2(v[:, 1], v[:, 0])
    ring = s["ring"]
    first = np.flatnonzero(np.r_[True, ring[1:] != ring[:-1]])
    prev = np.arange(len(ang)) - 1
    prev[first] = np.r_[first[1:], len(ang)] - 1
    turn = np.abs((ang - ang[prev] + math.pi) % (2.0 * math.pi) - math.pi)
    total = np.bincount(ring, weights=turn)
    turn[first] = 0.0
    cum = np.cumsum(turn)
    counts = np.diff(np.r_[first, len(ang)])
    return cum - np.repeat(cum[first], counts), total


def _pieces(s: dict[str, np.ndarray], w: float) -> dict[str, np.ndarray]:
    """Runs of consecutive sub-segments of one ring (at most ``_PIECE_LEN w`` of arc and
    ``_PIECE_TURN`` of turning each): their first and last sub-segment, ring and STRtree."""
    ring, arc, turn = s["ring"], s["arc"], s["turn"]
    bins = np.column_stack([np.floor(arc / (_PIECE_LEN * w)), np.floor(turn / _PIECE_TURN)])
    new = np.r_[True, (ring[1:] != ring[:-1]) | np.any(bins[1:] != bins[:-1], axis=1)]
    start = np.flatnonzero(new)
    end = np.r_[start[1:], len(ring)] - 1
    coords = np.insert(s["p"], end + 1, s["b"][end], axis=0)
    lines = shapely.linestrings(coords, indices=np.repeat(np.arange(len(start)),
                                                          end - start + 2))
    return {"start": start, "end": end, "ring": ring[start], "tree": shapely.STRtree(lines)}


def _cannot_face(s: dict[str, np.ndarray], pc: dict[str, np.ndarray], i: np.ndarray,
                 g: np.ndarray, w: float) -> np.ndarray:
    """True where sample ``i`` provably faces no point of piece ``g`` of its own ring (see
    :func:`facing_chords`): a way between them turns little, or stays within MIN_DETOUR w."""
    j0, j1 = pc["start"][g], pc["end"][g]
    same = s["ring"][i] == pc["ring"][g]
    tn = s["turn"]
    direct = tn[np.maximum(i, j1)] - tn[np.minimum(i, j0)]
    gap = np.where(i < j0, tn[j0] - tn[i], np.where(i > j1, tn[i] - tn[j1], 0.0))
    wrap = s["ring_turn"][s["ring"][i]] - gap
    arc, sub_len = s["arc"], np.hypot(*(s["b"] - s["a"]).T)
    far = np.maximum(np.abs(arc[i] - arc[j0]), np.abs(arc[i] - arc[j1] - sub_len[j1]))
    near = far < MIN_DETOUR * w * (1.0 - 1e-9)
    return same & ((np.minimum(direct, wrap) <= _PRUNE_TURN) | near)


def _facing(s: dict[str, np.ndarray], pi: np.ndarray, sj: np.ndarray, w: float
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For pairs (sample ``pi``, sub-segment ``sj``): the nearest point ``q`` of the
    sub-segment, the distance ``d`` to it, and whether the two face each other (other ring, or
    along the ring a detour longer than KAPPA d and than d + MIN_DETOUR w)."""
    p, a, b = s["p"][pi], s["a"][sj], s["b"][sj]
    ab = b - a
    L2 = np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
    q = a + ab * t[:, None]
    d = np.hypot(*(p - q).T)
    same = s["ring"][pi] == s["ring"][sj]
    darc = np.abs(s["arc"][pi] - (s["arc"][sj] + t * np.sqrt(L2)))
    ring_len = s["ring_len"][s["ring"][pi]]
    darc = np.minimum(darc, ring_len - darc)
    facing = ~same | ((darc > KAPPA * d + 1e-9 * max(w, 1.0)) & (darc - d >= MIN_DETOUR * w))
    return q, d, facing


def _candidates(inside: Callable[[np.ndarray, np.ndarray], np.ndarray],
                s: dict[str, np.ndarray], pc: dict[str, np.ndarray], todo: np.ndarray,
                radius: float, w: float, *, final: bool
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Facing candidates ``(sample, q, d, ring of q)`` of the samples ``todo`` within
    ``radius`` (less 1e-9 relative unless ``final``), sorted by sample, distance, tree order;
    ``inside(x, y)`` says which points lie in the interior of A_d."""
    p = s["p"]
    # Pieces whose bounding boxes meet a square of side 2 radius around the sample: every
    # piece within radius (and more; the distances below decide, the same as GEOS's, which
    # is the least over a piece's sub-segments)
    r = radius * (1.0 + 1e-9)
    x, y = p[todo, 0], p[todo, 1]
    ti, g = pc["tree"].query(shapely.box(x - r, y - r, x + r, y + r))
    i = todo[ti]
    keep = ~_cannot_face(s, pc, i, g, w)
    i, g = i[keep], g[keep]
    cnt = pc["end"][g] - pc["start"][g] + 1
    pi = np.repeat(i, cnt)
    sj = np.repeat(pc["start"][g], cnt) + np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt,
                                                                           cnt)
    q, d, facing = _facing(s, pi, sj, w)
    cand = facing & (d <= (radius if final else radius * (1.0 - 1e-9)))
    if final:  # at the edge of the reach, the tree's own distance decides, as in the oracle
        edge = np.flatnonzero(cand & (d > radius * (1.0 - 1e-9)))
        cand[edge] = shapely.dwithin(shapely.points(p[pi[edge]]), s["segs"][sj[edge]], radius)
    idx = np.flatnonzero(cand)
    idx = idx[np.lexsort((s["rank"][sj[idx]], d[idx], pi[idx]))]  # the order they are tried in
    idx = idx[_crossing(inside, p, pi, q, idx)]
    return pi[idx], q[idx], d[idx], s["ring"][sj[idx]]


def _crossing(inside: Callable[[np.ndarray, np.ndarray], np.ndarray], p: np.ndarray,
              pi: np.ndarray, q: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """Which of the candidates ``idx`` (sorted by sample, then in the order they are tried)
    cross A_d: the chord's points at 0.5, 0.01 and 0.99 lie inside (it does not run along the
    boundary).  Tested only about as far as the search looks: per sample, in waves of
    ``_TRIES`` less its crossings so far, times 1, 2, 4, ... (fewer waves when many candidates
    run along the boundary), until ``_TRIES`` of its candidates cross.  A crossing found past
    the ``_TRIES``-th changes nothing: :func:`_first_visible` tries the first ``_TRIES`` only,
    and a sample with ``_TRIES`` crossing candidates is settled whatever follows."""
    ok = np.zeros(len(idx), dtype=bool)
    if not len(idx):
        return ok
    smp = pi[idx]
    first = np.r_[True, smp[1:] != smp[:-1]]
    pos = np.arange(len(idx)) - np.maximum.accumulate(np.where(first, np.arange(len(idx)), 0))
    _, owner = np.unique(smp, return_inverse=True)
    owner = owner.reshape(-1)
    nxt = np.zeros(int(owner.max()) + 1, dtype=int)  # per sample: first position not tested
    passed = np.zeros_like(nxt)
    untested = np.arange(len(idx))
    widen = 1  # a sample still short of _TRIES crossings tests twice as many next time
    while True:
        width = np.maximum(_TRIES - passed, 0) * widen
        o = owner[untested]
        wave = untested[(width[o] > 0) & (pos[untested] < nxt[o] + width[o])]
        if not len(wave):
            return ok
        live = wave
        for t_in in (0.5, 0.01, 0.99):
            c = idx[live]
            inner = p[pi[c]] + (q[c] - p[pi[c]]) * t_in
            live = live[inside(inner[:, 0], inner[:, 1])]
        ok[live] = True  # a crossing past the _TRIES-th of its sample is never tried
        nxt += width
        passed += np.bincount(owner[live], minlength=len(passed))
        untested = untested[pos[untested] >= nxt[owner[untested]]]
        widen *= 2


def _first_visible(covers: Callable[[np.ndarray], np.ndarray], p: np.ndarray, pi: np.ndarray,
                   q: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Per sample: the first of its candidates (sorted, at most ``_TRIES`` tried) whose chord
    A_d covers (``covers(lines)``), or -1; and how many candidates it has."""
    alive = np.ones(len(pi), dtype=bool)
    done = np.zeros(n, dtype=bool)
    best = np.full(n, -1)
    for _ in range(_TRIES):  # the nearest facing point may be hidden; try the next few
        idx = np.flatnonzero(alive & ~done[pi])
        if len(idx) == 0:
            break
        first = idx[np.r_[True, pi[idx][1:] != pi[idx][:-1]]]
        lines = shapely.linestrings(np.stack([p[pi[first]], q[first]], axis=1))
        vis = covers(lines)
        done[pi[first[vis]]] = True
        best[pi[first[vis]]] = first[vis]
        alive[first[~vis]] = False
    return best, np.bincount(pi, minlength=n)


def _facing_chords_reference(
    fs: BaseGeometry, w: float, reach: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`facing_chords` computed the explicit way: every sample against every sub-segment
    within ``reach``, nothing pruned (quadratic on dense rings).  The oracle of the pruned form:
    tests demand the same arrays from both."""
    h = w / 4.0
    s = _sample_rings(rings_left_inside(fs), h)
    p = s["p"]
    empty = (np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2), dtype=int))
    if len(p) == 0:
        return empty
    segs = shapely.linestrings(np.stack([s["a"], s["b"]], axis=1))
    tree = shapely.STRtree(segs)
    pi, sj = tree.query(shapely.points(p), predicate="dwithin", distance=reach)
    q, d, facing = _facing(s, pi, sj, w)
    shapely.prepare(fs)
    cand = facing & (d <= reach)
    for t_in in (0.5, 0.01, 0.99):  # the chord crosses A_d, it does not run along its boundary
        inner = p[pi] + (q - p[pi]) * t_in
        cand &= shapely.contains_xy(fs, inner[:, 0], inner[:, 1])
    pi, q, d, qring = pi[cand], q[cand], d[cand], s["ring"][sj][cand]
    if len(pi) == 0:
        return empty
    order = np.lexsort((d, pi))
    pi, q, d, qring = pi[order], q[order], d[order], qring[order]
    # the visibility step is not pruned, and asks GEOS of the whole A_d
    best, _ = _first_visible(lambda lines: shapely.covers(fs, lines), p, pi, q, len(p))
    ok = best >= 0
    rings = np.column_stack([s["ring"][ok], qring[best[ok]]])
    return p[ok], q[best[ok]], rings


def _ring_names(fs: BaseGeometry, search_map: SearchMap) -> list[str]:
    """A name for each ring of ``rings_left_inside(fs)``: the obstacles it bounds, and the wall
    for an outer ring (a ring that bounds no obstacle is a hole of A: the wall too)."""
    coords = rings_left_inside(fs)
    rings = shapely.linestrings(np.vstack(coords), indices=np.repeat(
        np.arange(len(coords)), [len(c) for c in coords])) if coords else np.zeros(0, object)
    obs = list(search_map.obstacles)
    hits: list[list[int]] = [[] for _ in rings]
    if obs and len(rings):
        ri, k = shapely.STRtree(obs).query(rings, predicate="intersects")
        near = shapely.distance(shapely.boundary(np.asarray(obs, dtype=object)[k]), rings[ri])
        keep = near < 1e-9 * np.maximum(1.0, shapely.length(rings[ri]))
        for r, o in sorted(zip(ri[keep].tolist(), k[keep].tolist(), strict=True)):
            hits[r].append(o)
    out = []
    for hit, outer in zip(hits, outer_rings(fs), strict=True):
        parts = [search_map.obstacle_label(o) for o in hit]
        out.append(" + ".join((["the wall (boundary of A)"] if outer or not hit else []) + parts))
    return out


def _chords(fs: BaseGeometry, w: float, res: float | None) -> tuple[np.ndarray, ...]:
    """Facing chords ``(p, q, rings, d)`` for width ``w``, without sub-pixel artefacts between
    parts of one ring on raster maps (resolution ``res``)."""
    p, q, rings = facing_chords(fs, w, 2.0 * w)
    d = np.hypot(*(p - q).T) if len(p) else np.zeros(0)
    if res is not None and len(d):
        keep = ~((rings[:, 0] == rings[:, 1]) & (d < res * (1.0 - 1e-9)))
        p, q, rings, d = p[keep], q[keep], rings[keep], d[keep]
    return p, q, rings, d


def grid_bound_2_4(fs: BaseGeometry, params: Params, res: float | None, *,
                   a_start: float | None = None) -> float | None:
    """The largest grid size ``a <= a_start`` (default ``params.a``) below which the facing-pair
    test of 2.4 holds, r_safe fixed.

    With ``f(a) = W_pass(a) - 2 r_safe`` (W_pass measured with ``w = a + 2 r_safe``; a smaller
    ``a`` lets more parts of one ring face each other, so ``f`` does not grow as ``a`` shrinks),
    2.4 holds at ``a`` iff ``a < f(a)``.  Starting at ``a_start``, ``a <- f(a)`` until it is
    stable; the result is a supremum (2.4 holds for every ``a`` below it, not at it).  Returns
    ``a_start`` itself when 2.4 already holds there (the bound is then at least that), and
    ``None`` when no ``a > 0`` works (a passage narrower than 2 r_safe).
    """
    a = params.a if a_start is None else float(a_start)
    for _ in range(16):
        w = a + 2.0 * params.r_safe
        _, _, _, d = _chords(fs, w, res)
        if not len(d) or float(d.min()) > w * (1.0 + 1e-12):
            return a
        bound = float(d.min()) - 2.0 * params.r_safe
        if bound <= 0:
            return None
        if bound >= a * (1.0 - 1e-12):
            return bound
        a = bound
    return a


def _narrowest(p: np.ndarray, q: np.ndarray, d: np.ndarray, bad: np.ndarray,
               groups: list[np.ndarray]) -> tuple[np.ndarray, list[LineString], np.ndarray]:
    """Per passage (chords ``bad[g]``): its narrowest chord (the first of the narrowest, in
    chord order), that chord as a LineString, and how far the chords' midpoints spread (the
    passage's length), for all passages at once."""
    if not groups:
        return np.zeros(0, dtype=int), [], np.zeros(0)
    sizes = np.array([len(g) for g in groups])
    starts = np.cumsum(sizes) - sizes
    idx = bad[np.concatenate(groups)]
    grp = np.repeat(np.arange(len(groups)), sizes)
    low = np.minimum.reduceat(d[idx], starts)
    at_low = np.flatnonzero(d[idx] == low[grp])
    k = idx[at_low[np.unique(grp[at_low], return_index=True)[1]]]
    mids = (p[idx] + q[idx]) / 2.0
    spread = np.maximum.reduceat(mids, starts, axis=0) - np.minimum.reduceat(mids, starts, axis=0)
    chords = list(shapely.linestrings(np.stack([p[k], q[k]], axis=1)))
    return k, chords, np.hypot(spread[:, 0], spread[:, 1])


def check_2_4(
    search_map: SearchMap, params: Params, *, acc: Accessibility | None = None
) -> AssumptionResult:
    """Ass. 2.4: W_pass > a + 2 r_safe, between any two facing parts of the boundary of A_d.

    Parameters
    ----------
    search_map, params
        The map and the parameters (a, r_safe).
    acc
        Unused; accepted so that every check has the same signature.

    Returns
    -------
    AssumptionResult
        ``measured`` = W_pass (m), ``required`` = a + 2 r_safe; one witness per narrow passage
        (its narrowest chord), widest first; ``places`` gives, for each, its width, centre,
        length, the boundary parts it separates and whether a robot of radius r_safe fits.
    """
    w = passage_width(params)
    fs = drawn_free_space(search_map)
    res = search_map.raster_resolution
    p, q, rings, d = _chords(fs, w, res)
    measured = float(d.min()) if len(d) else None
    names = _ring_names(fs, search_map)
    bad = np.flatnonzero(d <= w * (1.0 + 1e-12))
    found: list[tuple[float, LineString, dict]] = []
    groups = passages(p[bad], q[bad], rings[bad], w)
    ks, chords, spans = _narrowest(p, q, d, bad, groups)
    centres = shapely.get_coordinates(shapely.centroid(np.asarray(chords, dtype=object)))
    # the passages' numbers as Python floats at once (the same values, without numpy scalars)
    for dk, pk, qk, rk, chord, span, (cx, cy) in zip(
            d[ks].tolist(), p[ks].tolist(), q[ks].tolist(), rings[ks].tolist(), chords,
            spans.tolist(), centres.tolist(), strict=True):
        parts = sorted({names[r] for r in rk})  # one ring pair per passage
        found.append((dk, chord, {
            "kind": "passage", "width": dk, "centre": [cx, cy], "chord": [pk, qk],
            "length": span, "between": parts, "passable": dk >= 2.0 * params.r_safe,
            "text": f"{fmt_len(dk)} m at {fmt_xy(cx, cy)} between {' and '.join(parts)}"
                    + ("" if dk >= 2.0 * params.r_safe else " (a robot cannot pass at all)"),
        }))
    found.sort(key=lambda t: -t[0])  # widest first: the real passages before the artefacts
    witnesses: list[BaseGeometry] = [f[1] for f in found]
    places = [f[2] for f in found]
    necks = _erosion_necks(fs, w)
    if necks:  # a neck at a narrow chord is that passage; one neck is listed once
        geoms = np.asarray([geom for geom, _ in necks], dtype=object)
        near = np.zeros(len(necks), dtype=bool)  # within w of a narrow chord: all asked at once
        if len(bad):
            chords = shapely.linestrings(np.stack([p[bad], q[bad]], axis=1))
            near[shapely.STRtree(chords).query(geoms, predicate="dwithin", distance=w)[0]] = True
        keys = shapely.to_wkb(shapely.normalize(geoms[~near]))
        seen: set[bytes] = set()
        for (geom, why), key in zip([n for n, c in zip(necks, near, strict=True) if not c], keys,
                                    strict=True):
            if key in seen:
                continue
            seen.add(key)
            witnesses.append(geom)
            c = geom.centroid
            places.append({"kind": "neck", "width": None, "centre": [c.x, c.y], "text": why})
    ok = not witnesses
    wtxt = f"w = a + 2 r_safe = {fmt_len(w)} m"
    highlights = ()
    if len(d):
        k = int(np.argmin(d))
        highlights = (Highlight(f"2.4 narrowest {fmt_len(d[k])} m",
                                LineString([tuple(p[k]), tuple(q[k])])),)
    if ok:
        if measured is None:
            detail = (f"no two facing boundary parts of A_d are closer than 2w = "
                      f"{fmt_len(2 * w)} m; {wtxt}; eroding A_d by w/2 leaves it in one piece")
        else:
            c = highlights[0].geometry.centroid
            detail = (f"narrowest passage {fmt_len(measured)} m at {fmt_xy(c.x, c.y)} > {wtxt} "
                      f"(facing boundary parts of A_d, incl. necks and dead ends); eroding by "
                      f"w/2 keeps A_d in one piece")
    else:
        shown = [pl["text"] for pl in places[:3]]
        more = f", {len(places) - 3} more" if len(places) > 3 else ""
        narrow = f"; narrowest {fmt_len(measured)} m" if measured is not None else ""
        detail = (f"{len(places)} passage(s) not wider than {wtxt} (widest first): "
                  + ", ".join(shown) + more + narrow)
    if res is not None:
        detail += f"; gaps under one pixel ({fmt_len(res)} m) within one obstacle are ignored"
    return AssumptionResult.make(
        "2.4", "passages wider than a + 2 r_safe", ok, measured, w, witnesses, detail, "m",
        tolerance=0.0, places=places, highlights=highlights,
        to_change="" if ok else _to_change_2_4(fs, params, res, places),
    )


def _to_change_2_4(fs: BaseGeometry, params: Params, res: float | None,
                   places: list[dict]) -> str:
    """The range of a (and r_safe) under which 2.4 would hold on this map, computed."""
    from trisearch.assumptions.domain import advise

    two_r = 2.0 * params.r_safe
    widths = [pl["width"] for pl in places if pl.get("width") is not None]
    shut = [wd for wd in widths if wd < two_r]
    if shut:
        open_w = [wd for wd in widths if wd >= two_r]
        rest = ""
        if open_w:
            adv = advise('a', '<', min(open_w) - two_r, params)
            rest = (f"; among the passable ones {adv.replace('no a helps', 'no grid size fits')}"
                    if adv.startswith("no ") else f"; among the passable ones 2.4 needs {adv}")
        opener = advise('r_safe', '<', max(shut) / 2, params)
        opener = f": {opener}" if opener.startswith("no ") else f", or {opener}"
        return (f"no grid size helps: {len(shut)} gap(s) are narrower than 2 r_safe = "
                f"{fmt_len(two_r)} m (no robot passes them; close them in the map{opener})"
                f"{rest}")
    bound = grid_bound_2_4(fs, params, res)
    if bound is None:
        return (f"no grid size helps: a passage is narrower than 2 r_safe = {fmt_len(two_r)} m")
    other = advise('r_safe', '<', (bound + two_r - params.a) / 2, params)
    other = (f"; with a = {fmt_len(params.a)} m {other}" if other.startswith("no ") else
             f" (or {other} with a = {fmt_len(params.a)} m)")
    return (f"2.4 holds for {advise('a', '<', bound, params)} with r_safe = "
            f"{fmt_len(params.r_safe)} m{other}")
