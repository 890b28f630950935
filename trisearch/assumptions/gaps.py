"""Narrow chords of Ass. 2.4 grouped into passages: a passage is a gap between two boundary
parts (see :mod:`trisearch.assumptions.passage`).  :func:`passages` finds the neighbours in
cells, :func:`passages_reference` is the explicit form that tests compare it with."""

from __future__ import annotations

import math

import numpy as np

from trisearch.maps.components import min_labels

__all__ = ["PASSAGE_TURN_DEG", "passages", "passages_reference"]

#: Chords of one passage: both ends within w of each other, directions within this angle.
PASSAGE_TURN_DEG = 30.0
#: Chords whose neighbours :func:`passages` finds at once.
_PAIR_CHUNK = 512


def passages(p: np.ndarray, q: np.ndarray, rings: np.ndarray, radius: float
              ) -> list[np.ndarray]:
    """Indices of chords grouped into passages.

    A passage is a gap between two boundary parts: two chords belong to one passage when they
    join the *same two rings* (an obstacle and the wall, two obstacles, or one ring facing
    itself), both their ends are within ``radius`` of each other (maximum norm; chords between
    two rings compared end on the same ring to end on the same ring, chords of one ring in
    either order) and they cross in nearly the same direction (within ``PASSAGE_TURN_DEG``):
    the chord slides along both sides of one gap.  So the gaps around an obstacle, or between
    the legs of a row of furniture, are separate passages, each with its own width; a chord
    across the mouth of a side slot runs across the chords of the corridor it opens into, so a
    slot and its corridor stay two passages.  Passages are numbered by their first chord.

    The pairs are found ``_PAIR_CHUNK`` chords at a time (sorted by x, so a chunk is a strip of
    the map) in five coordinates, the chord's ends and its ring pair (pairs ``4 radius`` apart,
    so no two chords of different pairs are ever within ``radius``): the candidates are the
    chords of the same ring pair whose first end lies in one of the 3 x 3 cells (side just over
    ``radius``) around this one's, and the exact maximum norm decides (the pairs a k-d tree
    with ``p = inf`` finds, without importing scipy).  They are folded into component labels at
    once: memory stays bounded on a speckled map.  :func:`passages_reference` is the explicit
    form.
    """
    n = len(p)
    if n == 0:
        return []
    a, b, key, same = _canonical(p, q, rings, radius)
    fwd = np.column_stack([a, b, key])
    tree = np.vstack([fwd, np.column_stack([b, a, key])[same]])
    back = np.r_[np.arange(n), np.flatnonzero(same)]  # tree row -> chord
    pair = np.rint(key / (4.0 * radius)).astype(np.int64)
    cells = _Cells(tree[:, :2], pair[back], radius)
    u = b - a
    u /= np.maximum(np.hypot(u[:, 0], u[:, 1]), 1e-300)[:, None]
    cos_turn = math.cos(math.radians(PASSAGE_TURN_DEG))
    label = np.arange(n)
    order = np.lexsort((fwd[:, 1], fwd[:, 0]))
    for chunk in np.array_split(order, -(-n // _PAIR_CHUNK)):
        ci, rows = cells.near(fwd[chunk, :2], pair[chunk])
        close = np.max(np.abs(fwd[chunk[ci]] - tree[rows]), axis=1) <= radius
        i, j = chunk[ci[close]], back[rows[close]]
        same_way = np.abs(np.einsum("ij,ij->i", u[i], u[j])) >= cos_turn
        label = min_labels(n, label[i[same_way]], label[j[same_way]])[label]
    return _numbered(label)


class _Cells:
    """Points (``xy``, one group number each) bucketed in square cells of side a little over
    ``radius``: :meth:`near` lists, for query points, every point of their group whose x and y
    both lie within ``radius`` (and some more; the caller decides by the exact distance)."""

    def __init__(self, xy: np.ndarray, group: np.ndarray, radius: float) -> None:
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        # a cell a little over radius, so two points within radius are in neighbouring cells
        # despite the rounding of x / side; at most 2^20 cells a side (the key fits in int64)
        big = float(np.max(np.abs(np.r_[lo, hi])))
        self.side = max(radius * (1.0 + 1e-6), big * 2.0 ** -28,
                        float(np.max(hi - lo)) * 2.0 ** -20)
        self.lo = np.floor(lo / self.side).astype(np.int64) - 2
        self.span = np.floor(hi / self.side).astype(np.int64) + 3 - self.lo
        key = self._key(np.floor(xy / self.side).astype(np.int64), group)
        self.order = np.argsort(key, kind="stable")
        self.sorted = key[self.order]

    def _key(self, cell: np.ndarray, group: np.ndarray) -> np.ndarray:
        c = cell - self.lo
        return (group * self.span[0] + c[:, 0]) * self.span[1] + c[:, 1]

    def near(self, xy: np.ndarray, group: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pairs ``(query index, point index)`` of points in the 3 x 3 cells around each query
        point, of its group."""
        cell = np.floor(xy / self.side).astype(np.int64)
        qs, ps = [], []
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                key = self._key(cell + np.array([dx, dy]), group)
                lo = np.searchsorted(self.sorted, key, side="left")
                cnt = np.searchsorted(self.sorted, key, side="right") - lo
                qi = np.repeat(np.arange(len(xy)), cnt)
                at = np.repeat(lo - np.cumsum(cnt) + cnt, cnt) + np.arange(int(cnt.sum()))
                qs.append(qi)
                ps.append(self.order[at])
        return np.concatenate(qs), np.concatenate(ps)


def _canonical(p: np.ndarray, q: np.ndarray, rings: np.ndarray, radius: float
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Chords ``(a, b)`` with ``a`` on the lower-numbered ring, a coordinate per ring pair
    (``4 radius`` apart), and which chords join a ring to itself."""
    swap = rings[:, 0] > rings[:, 1]
    a, b = np.where(swap[:, None], q, p), np.where(swap[:, None], p, q)
    lo, hi = rings.min(axis=1), rings.max(axis=1)
    pair = np.unique(np.column_stack([lo, hi]), axis=0, return_inverse=True)[1].reshape(-1)
    return a, b, pair * (4.0 * radius), lo == hi


def _numbered(label: np.ndarray) -> list[np.ndarray]:
    """Chord indices per component of ``label``, components in the order of their first chord."""
    n = len(label)
    first = np.full(label.max() + 1, n)
    np.minimum.at(first, label, np.arange(n))
    rank = np.argsort(np.argsort(first))  # component number in the order of its first chord
    comp = rank[label]
    order = np.argsort(comp, kind="stable")  # each component's chords in ascending order
    return np.split(order, np.cumsum(np.bincount(comp))[:-1])


def passages_reference(p: np.ndarray, q: np.ndarray, rings: np.ndarray, radius: float
                        ) -> list[np.ndarray]:
    """:func:`passages` the explicit way: every two chords compared by the rule itself
    (quadratic; the oracle of the tree form)."""
    n = len(p)
    if n == 0:
        return []
    cos_turn = math.cos(math.radians(PASSAGE_TURN_DEG))
    parent = list(range(n))

    def root(k: int) -> int:
        while parent[k] != k:
            k = parent[k]
        return k

    for i in range(n):
        for j in range(i + 1, n):
            if sorted(rings[i]) != sorted(rings[j]):
                continue
            ui, uj = q[i] - p[i], q[j] - p[j]
            ui, uj = ui / max(float(np.hypot(*ui)), 1e-300), uj / max(float(np.hypot(*uj)), 1e-300)
            if abs(float(ui @ uj)) < cos_turn:
                continue
            if rings[i][0] == rings[j][0]:
                ends = [(p[j], q[j])] + ([(q[j], p[j])] if rings[j][0] == rings[j][1] else [])
            else:
                ends = [(q[j], p[j])]
            if any(max(np.abs(p[i] - e0).max(), np.abs(q[i] - e1).max()) <= radius
                   for e0, e1 in ends):
                parent[root(j)] = root(i)
    return _numbered(np.array([root(k) for k in range(n)]))
