"""The compiled explored map (kernel/_knowledge.py): eq. (3)'s frontier count by components."""

from __future__ import annotations

import random

import numpy as np
import pytest
from shapely.geometry import box

from trisearch.algorithm.knowledge import Knowledge
from trisearch.algorithm.world import World
from trisearch.kernel import KernelWorld
from trisearch.kernel._knowledge import _visit
from trisearch.maps import load_builtin
from trisearch.maps.model import SearchMap
from trisearch.params import Params


def _two_rooms() -> SearchMap:
    """A wall splits the area: V_a has the two start components."""
    return SearchMap(area=box(0, 0, 10, 6), obstacles=(box(4.6, -1, 5.4, 7),),
                     starts=((1.0, 1.0), (9.0, 1.0)), name="two-rooms")


@pytest.mark.parametrize("make", [lambda: load_builtin("paper-fig1"), _two_rooms])
def test_the_open_component_count_is_the_frontier(make) -> None:
    world = World.build(make(), Params(), robots=2)
    kw = KernelWorld.from_world(world)
    comp, csize = kw.components()
    n = kw.n
    order = sorted(world.V_a, key=lambda v: (v[1], v[0]))
    # the graph is symmetric (the count relies on it) and the components are its own
    a = {(v, int(w)) for v in range(n) for w in kw.indices[kw.indptr[v]:kw.indptr[v + 1]]}
    assert all((w, v) in a for v, w in a)
    assert all(comp[v] == comp[w] for v, w in a)
    assert csize.sum() == n and (csize >= 1).all()
    if make is _two_rooms:
        assert csize.shape[0] == 2
    index = {v: k for k, v in enumerate(order)}
    rng = random.Random(3)
    for _trial in range(2):
        visited = np.zeros((1, n), np.uint8)
        bits = np.zeros((1, (n + 63) // 64), np.uint64)
        log = np.zeros((1, n), np.int32)
        loglen = np.zeros(1, np.int64)
        fcount = np.zeros(1, np.int64)
        ccount = np.tile(csize, (1, 1))
        ref = Knowledge()
        # a random walk of learnt vertices over both components, then everything
        seq = [rng.randrange(n) for _ in range(n // 2)] + rng.sample(range(n), n)
        for v in seq:
            _visit(0, v, visited, bits, log, loglen, fcount, comp, ccount)
            ref.visit(order[v], world.adjacency)
            open_comps = {int(comp[index[w]]) for w in ref.frontier}
            assert fcount[0] == len(open_comps)
            assert (fcount[0] == 0) == (not ref.frontier)
        assert loglen[0] == n and fcount[0] == 0


def test_a_reused_workspace_gives_the_fresh_runs() -> None:
    """engine._take_workspace resets a pooled workspace: a run after others on the same world
    (other seeds, another robot count, another algorithm) equals the same run made first."""
    from trisearch.kernel import simulate_kernel

    kw = KernelWorld.from_world(World.build(load_builtin("paper-fig1"), Params(), robots=4))
    first = simulate_kernel(None, kworld=kw, algorithm="s3", robots=4, situation=2, seed=5)
    assert 4 in kw._derived["workspaces"]  # kept for the next run
    for seed, robots, alg in ((6, 4, "s1"), (7, 3, "s3"), (8, 4, "s3")):
        simulate_kernel(None, kworld=kw, algorithm=alg, robots=robots, situation=2, seed=seed)
    again = simulate_kernel(None, kworld=kw, algorithm="s3", robots=4, situation=2, seed=5)
    assert np.array_equal(first.positions, again.positions)
    assert first.summary() == again.summary()
