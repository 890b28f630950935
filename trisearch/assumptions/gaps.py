"""Narrow chords of Ass. 2.4 grouped into passages: a passage is a gap between two boundary
parts (see :mod:`trisearch.assumptions.passage`).  :func:`passages` finds the neighbours with a
tree, :func:`passages_reference` is the explicit form that tests compare it with."""

from __future__ import annotations

import math

import numpy as np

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
    so no two chords of different pairs are ever within ``radius``), and folded into component
    labels at once: memory stays bounded on a speckled map.  :func:`passages_reference` is
    the explicit form.
    """
    n = len(p)
    if n == 0:
        return []
    from scipy.sparse import coo_matrix  # scipy is a slow import: only when there are chords
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    a, b, key, same = _canonical(p, q, rings, radius)
    fwd = np.column_stack([a, b, key])
    tree = cKDTree(np.vstack([fwd, np.column_stack([b, a, key])[same]]))
    back = np.r_[np.arange(n), np.flatnonzero(same)]  # tree row -> chord
    u = b - a
    u /= np.maximum(np.hypot(u[:, 0], u[:, 1]), 1e-300)[:, None]
    cos_turn = math.cos(math.radians(PASSAGE_TURN_DEG))
    label = np.arange(n)
    order = np.lexsort((fwd[:, 1], fwd[:, 0]))
    for chunk in np.array_split(order, -(-n // _PAIR_CHUNK)):
        pairs = cKDTree(fwd[chunk]).sparse_distance_matrix(tree, radius, p=np.inf,
                                                           output_type="ndarray")
        i, j = chunk[pairs["i"]], back[pairs["j"]]
        same_way = np.abs(np.einsum("ij,ij->i", u[i], u[j])) >= cos_turn
        graph = coo_matrix((np.ones(int(same_way.sum())),
                            (label[i[same_way]], label[j[same_way]])), shape=(n, n))
        label = connected_components(graph, directed=False)[1][label]
    return _numbered(label)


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
