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

As an independent second test, A_d is eroded by a disc of radius ``w/2`` (shapely buffer): if the
erosion of a component of A_d falls apart, or vanishes, a disc of diameter w cannot pass
somewhere, which is a neck narrower than w.  Such a place is reported too if the facing-pair test
has not already found it.

``measured`` is W_pass (null when no facing pair is closer than 2 w), ``required`` is w.  Each
witness is the narrowest chord (a LineString across the passage) of one narrow place.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import LineString
from shapely.geometry.base import BaseGeometry

from trisearch.accessibility import Accessibility
from trisearch.assumptions.geometry import free_space, polygons_of, rings_left_inside
from trisearch.assumptions.result import AssumptionResult, fmt_len, fmt_xy
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["KAPPA", "MIN_DETOUR", "check_2_4", "facing_chords", "passage_width"]

#: Two points of one ring face each other when the way along the ring exceeds KAPPA x distance
KAPPA = 2.0
#: ... and exceeds the distance by at least MIN_DETOUR x w (so a notch must be >= w/2 deep).
MIN_DETOUR = 1.0


def passage_width(params: Params) -> float:
    """``w = a + 2 r_safe``, the width every passage must exceed (Ass. 2.4)."""
    return params.a + 2.0 * params.r_safe


def _sample_rings(rings: list[np.ndarray], h: float) -> dict[str, np.ndarray]:
    """Sample every ring at its vertices and every ``h``; the samples' sub-segments too."""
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
        p = c0[owner] + seg[owner] * t[:, None]
        start_arc = np.concatenate([[0.0], np.cumsum(seg_len)[:-1]])
        pts.append(p)
        arc.append(start_arc[owner] + seg_len[owner] * t)
        ring_id.append(np.full(len(p), rid))
        lengths.append(float(seg_len.sum()))
    if not pts:
        z = np.zeros((0, 2))
        return {"p": z, "ring": np.zeros(0, int), "arc": np.zeros(0), "a": z, "b": z,
                "ring_len": np.zeros(0)}
    p = np.vstack(pts)
    ring = np.concatenate(ring_id)
    arcs = np.concatenate(arc)
    # Sub-segment k runs from sample k to the next sample of the same ring (wrapping).
    nxt = np.arange(len(p)) + 1
    last = np.r_[ring[1:] != ring[:-1], True]
    firsts = np.r_[0, np.flatnonzero(last)[:-1] + 1]
    nxt[last] = firsts
    return {"p": p, "ring": ring, "arc": arcs, "a": p, "b": p[nxt],
            "ring_len": np.asarray(lengths)}


def facing_chords(
    fs: BaseGeometry, w: float, reach: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For every boundary sample of ``fs``, its shortest chord to a facing boundary point.

    Returns ``(p, q, rings)``: the chord from sample ``p[i]`` to the facing point ``q[i]``
    (two ``(k, 2)`` arrays) and the ring numbers of both ends (``(k, 2)``), for the samples that
    have a visible facing point within ``reach``.
    """
    h = w / 4.0
    s = _sample_rings(rings_left_inside(fs), h)
    p = s["p"]
    empty = (np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2), dtype=int))
    if len(p) == 0:
        return empty
    segs = shapely.linestrings(np.stack([s["a"], s["b"]], axis=1))
    tree = shapely.STRtree(segs)
    pi, sj = tree.query(shapely.points(p), predicate="dwithin", distance=reach)
    a, b = s["a"][sj], s["b"][sj]
    ab = b - a
    L2 = np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.einsum("ij,ij->i", p[pi] - a, ab) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
    q = a + ab * t[:, None]
    d = np.hypot(*(p[pi] - q).T)
    same = s["ring"][pi] == s["ring"][sj]
    seg_len = np.sqrt(L2)
    darc = np.abs(s["arc"][pi] - (s["arc"][sj] + t * seg_len))
    ring_len = s["ring_len"][s["ring"][pi]]
    darc = np.minimum(darc, ring_len - darc)
    facing = ~same | ((darc > KAPPA * d + 1e-9 * max(w, 1.0)) & (darc - d >= MIN_DETOUR * w))
    mid = (p[pi] + q) / 2.0
    shapely.prepare(fs)
    cand = facing & (d <= reach) & shapely.intersects_xy(fs, mid[:, 0], mid[:, 1])
    pi, q, d, qring = pi[cand], q[cand], d[cand], s["ring"][sj][cand]
    if len(pi) == 0:
        return empty
    order = np.lexsort((d, pi))
    pi, q, d, qring = pi[order], q[order], d[order], qring[order]
    alive = np.ones(len(pi), dtype=bool)
    done = np.zeros(len(p), dtype=bool)
    best = np.full(len(p), -1)
    for _ in range(4):  # the nearest facing point may be hidden; try the next few
        idx = np.flatnonzero(alive & ~done[pi])
        if len(idx) == 0:
            break
        first = idx[np.r_[True, pi[idx][1:] != pi[idx][:-1]]]
        lines = shapely.linestrings(np.stack([p[pi[first]], q[first]], axis=1))
        vis = shapely.covers(fs, lines) | (d[first] == 0)
        done[pi[first[vis]]] = True
        best[pi[first[vis]]] = first[vis]
        alive[first[~vis]] = False
    ok = best >= 0
    rings = np.column_stack([s["ring"][ok], qring[best[ok]]])
    return p[ok], q[best[ok]], rings


def _group(p: np.ndarray, q: np.ndarray, rings: np.ndarray, radius: float) -> list[np.ndarray]:
    """Indices of chords grouped into narrow places: chords between the same two rings that
    come closer than ``radius`` to each other (directly or through others) form one place."""
    if len(p) == 0:
        return []
    lines = shapely.linestrings(np.stack([p, q], axis=1))
    key = np.sort(rings, axis=1)
    groups: list[np.ndarray] = []
    for k in np.unique(key, axis=0):
        members = np.flatnonzero((key == k).all(axis=1))
        sub = lines[members]
        blobs = polygons_of(shapely.union_all(shapely.buffer(sub, radius, quad_segs=2)))
        tree = shapely.STRtree(sub)
        for blob in blobs:
            hit = tree.query(blob, predicate="intersects")
            if len(hit):
                groups.append(members[hit])
    return groups


def _erosion_necks(fs: BaseGeometry, w: float) -> list[tuple[BaseGeometry, str]]:
    """Places where eroding A_d by w/2 splits a component or makes it vanish."""
    out: list[tuple[BaseGeometry, str]] = []
    tiny = 1e-9 * w * w
    eroded = [e for e in polygons_of(fs.buffer(-w / 2.0, quad_segs=16)) if e.area > tiny]
    comps = polygons_of(fs)
    owner = np.full(len(eroded), -1)
    if eroded:
        reps = shapely.point_on_surface(np.asarray(eroded, dtype=object))
        ei, ci = shapely.STRtree(comps).query(reps, predicate="within")
        owner[ei] = ci
    for k, comp in enumerate(comps):
        mine = [eroded[i] for i in np.flatnonzero(owner == k)]
        if not mine:
            c = comp.representative_point()
            out.append((comp, f"the part of A_d at {fmt_xy(c.x, c.y)} is narrower than w "
                              f"everywhere (no disc of diameter w fits)"))
            continue
        if len(mine) == 1:
            continue
        mine.sort(key=lambda e: -e.area)
        tree = shapely.STRtree(mine)
        for j in range(1, len(mine)):
            near = [int(i) for i in tree.query_nearest(mine[j], exclusive=True, all_matches=False)]
            line = shapely.shortest_line(mine[j], mine[near[0]])
            c = line.centroid
            out.append((line, f"eroding A_d by w/2 cuts it near {fmt_xy(c.x, c.y)} (a neck "
                              f"narrower than w)"))
    return out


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
        ``measured`` = W_pass (m), ``required`` = a + 2 r_safe; one witness chord per narrow
        place (see the module docstring for the method).
    """
    w = passage_width(params)
    fs = free_space(search_map)
    reach = 2.0 * w
    p, q, rings = facing_chords(fs, w, reach)
    d = np.hypot(*(p - q).T) if len(p) else np.zeros(0)
    measured = float(d.min()) if len(d) else None
    bad = d <= w * (1.0 + 1e-12)
    witnesses: list[BaseGeometry] = []
    notes: list[tuple[float, str]] = []
    for g in _group(p[bad], q[bad], rings[bad], w / 6.0):
        k = g[np.argmin(d[bad][g])]
        (x0, y0), (x1, y1) = p[bad][k], q[bad][k]
        chord = LineString([(x0, y0), (x1, y1)])
        witnesses.append(chord)
        c = chord.centroid
        notes.append((float(chord.length), f"{fmt_len(chord.length)} m at {fmt_xy(c.x, c.y)}"))
    order = np.argsort([n[0] for n in notes], kind="stable")
    witnesses = [witnesses[i] for i in order]
    notes = [notes[i] for i in order]

    extra = []
    necks = _erosion_necks(fs, w)
    if necks:
        found = shapely.STRtree(witnesses) if witnesses else None
        for geom, why in necks:
            if found is not None and len(found.query(geom, predicate="dwithin", distance=w)):
                continue
            witnesses.append(geom)
            extra.append(why)

    ok = not witnesses
    wtxt = f"w = a + 2 r_safe = {fmt_len(w)} m"
    if ok:
        if measured is None:
            detail = (f"no two facing boundary parts of A_d are closer than 2w = "
                      f"{fmt_len(reach)} m; {wtxt}; eroding A_d by w/2 leaves it in one piece")
        else:
            detail = (f"narrowest passage {fmt_len(measured)} m > {wtxt} (facing boundary parts "
                      f"of A_d, incl. necks and dead ends); eroding by w/2 keeps A_d in one piece")
    else:
        parts = [n[1] for n in notes[:4]]
        if len(notes) > 4:
            parts.append(f"{len(notes) - 4} more")
        txt = f"{len(notes)} passage(s) not wider than {wtxt}: " + ", ".join(parts) if notes \
            else f"{wtxt}"
        if extra:
            txt += "; " + "; ".join(extra[:3])
        detail = txt
    return AssumptionResult.make(
        "2.4", "passages wider than a + 2 r_safe", ok, measured, w, witnesses, detail, "m",
    )
