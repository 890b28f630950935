"""``maps.components.min_labels`` and the cells of ``gaps.passages`` give what scipy gave.

``check`` no longer imports scipy (issue 23: about 1 s of CPU on every map): touching obstacles
are grouped and narrow chords joined into passages by numpy.  The groups must be scipy's.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from trisearch.assumptions import gaps
from trisearch.maps.components import component_labels, min_labels


@pytest.mark.parametrize("seed", range(6))
def test_min_labels_are_scipys_components(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 400))
    m = int(rng.integers(0, 2 * n))
    u, v = rng.integers(0, n, m), rng.integers(0, n, m)  # self-loops and repeats included
    got = min_labels(n, u, v)
    _, comp = connected_components(coo_matrix((np.ones(m), (u, v)), shape=(n, n)),
                                   directed=False)
    first = {}
    for k, c in enumerate(comp):
        first.setdefault(int(c), k)
    assert got.tolist() == [first[int(c)] for c in comp]
    assert component_labels(n, u, v).tolist() == comp.tolist()  # kernel/world.py's labels
    assert min_labels(3, np.zeros(0, int), np.zeros(0, int)).tolist() == [0, 1, 2]


def _grouping(p: np.ndarray, q: np.ndarray, rings: np.ndarray, w: float) -> list[list[int]]:
    return [g.tolist() for g in gaps.passages(p, q, rings, w)]


def _reference(p: np.ndarray, q: np.ndarray, rings: np.ndarray, w: float) -> list[list[int]]:
    return [g.tolist() for g in gaps.passages_reference(p, q, rings, w)]


@pytest.mark.parametrize("offset", [0.0, 1e6])
def test_chords_exactly_w_apart_are_one_passage(offset: float) -> None:
    """Ends exactly ``w`` apart (in the maximum norm) are neighbours, a hair more are not; far
    from the origin too (the cells' rounding)."""
    w = 0.5
    x = offset + np.array([0.0, 0.5, 1.0 + 1e-9 * max(offset, 1.0), 3.0])
    p = np.column_stack([x, np.zeros(4)])
    q = np.column_stack([x, np.full(4, 0.4)])
    rings = np.array([[0, 1]] * 4)
    assert np.max(np.abs(p[1] - p[0])) == w
    got = _grouping(p, q, rings, w)
    assert got == _reference(p, q, rings, w)
    assert got == [[0, 1], [2], [3]]


@pytest.mark.parametrize("seed", range(4))
def test_random_chords_group_as_the_explicit_form(seed: int) -> None:
    """Many chords of a few ring pairs (one ring facing itself among them) on a lattice of
    0.05 m, so that distances of exactly w occur."""
    rng = np.random.default_rng(seed)
    n = 300
    p = np.round(rng.uniform(0, 6, (n, 2)) / 0.05) * 0.05
    q = p + np.round(rng.normal(0, 0.4, (n, 2)) / 0.05) * 0.05
    rings = rng.integers(0, 3, (n, 2))
    w = 0.3
    assert _grouping(p, q, rings, w) == _reference(p, q, rings, w)


def test_the_kernel_worlds_components_are_scipys() -> None:
    """KernelWorld.components (the frontier count of kernel/_knowledge.py): scipy's labels of
    the accessible graph and their sizes, on a built-in map."""
    from trisearch.kernel.world import KernelWorld
    from trisearch.maps import load_builtin
    from trisearch.params import Params

    kw = KernelWorld.build(load_builtin("tb3-sandbox"), Params(), robots=1)
    n = kw.n
    graph = coo_matrix((np.ones(kw.indices.shape[0]),
                        (np.repeat(np.arange(n), np.diff(kw.indptr)), kw.indices)), shape=(n, n))
    _count, comp = connected_components(graph, directed=False)
    got, sizes = kw.components()
    assert got.tolist() == comp.tolist() and sizes.tolist() == np.bincount(comp).tolist()
