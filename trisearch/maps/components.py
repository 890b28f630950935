"""Connected components of an undirected graph given as an edge list, in numpy (union by the
smaller index, then pointer jumping): what ``scipy.sparse.csgraph.connected_components`` gives,
without importing scipy (about 1 s of CPU time that ``check`` would pay on every map)."""

from __future__ import annotations

import numpy as np

__all__ = ["component_labels", "min_labels"]


def min_labels(n: int, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """For each of the nodes ``0 .. n-1``, the smallest node of its component, where the edges
    join ``u[k]`` and ``v[k]``.

    >>> min_labels(5, np.array([3, 1]), np.array([1, 4])).tolist()
    [0, 1, 2, 1, 1]
    """
    parent = np.arange(n)
    u, v = np.asarray(u, dtype=np.int64), np.asarray(v, dtype=np.int64)
    while True:
        pu, pv = parent[u], parent[v]
        differ = pu != pv
        if not differ.any():
            return parent
        u, v = u[differ], v[differ]
        pu, pv = pu[differ], pv[differ]
        np.minimum.at(parent, np.maximum(pu, pv), np.minimum(pu, pv))
        while True:  # pointer jumping until every node points at a root
            nxt = parent[parent]
            if np.array_equal(nxt, parent):
                break
            parent = nxt


def component_labels(n: int, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Every node's component numbered 0, 1, ... in the order of the components' smallest
    nodes (the labels ``scipy.sparse.csgraph.connected_components`` gives).

    >>> component_labels(5, np.array([3, 1]), np.array([1, 4])).tolist()
    [0, 1, 2, 1, 1]
    """
    return np.unique(min_labels(n, u, v), return_inverse=True)[1].astype(np.int64)
