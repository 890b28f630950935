"""Lattice automorphisms are symmetries of the map, not of S3: the counterexample (issue 22).

On the 7-vertex hexagon (a centre and its ring) all 12 rotations and reflections of the T
grid send the map onto itself.  If one were a symmetry of the algorithm, the chain from the
image of a start would be the image of the chain, with the same answers.  For S1 with one
robot it is (uniform choices over sets, no order is read); for S3 it is not: the BFS takes
its father nodes in lattice neighbour order and a rotation or reflection changes that order,
so the routes, hence the search time, differ.  So the exact chain lumps by none of them
(markov/symmetry.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from trisearch.algorithm import World
from trisearch.kernel.chain import build_chain_compiled
from trisearch.markov import analyse
from trisearch.markov.hunt import graph_map
from trisearch.markov.symmetry import keeps_the_orders, lattice_automorphisms
from trisearch.params import Params

pytestmark = pytest.mark.spec("Lattice automorphisms are not symmetries")

HEXAGON = ((0, 0), (1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1))


def _answers(world: World, algorithm: str, starts: list) -> tuple[float, np.ndarray]:
    a = analyse(build_chain_compiled(world, robots=len(starts), algorithm=algorithm,
                                     situation=2, starts=starts))
    return a.expected_loops, a.cdf


def _spread(answers: list[tuple[float, np.ndarray]]) -> tuple[float, float]:
    """(largest difference of E[T], of P[T <= k] over k) between the answers."""
    means = [e for e, _ in answers]
    k = max(c.size for _, c in answers)
    cdfs = np.array([np.pad(c, (0, k - c.size), mode="edge") for _, c in answers])
    return max(means) - min(means), float((cdfs.max(axis=0) - cdfs.min(axis=0)).max())


def test_the_hexagon_has_twelve_automorphisms_and_only_the_identity_keeps_the_order() -> None:
    w = World.build(graph_map(HEXAGON, "hexagon"), Params())
    gs = lattice_automorphisms(w)
    assert len(gs) == 12
    assert [g.is_identity for g in gs].count(True) == 1
    assert [keeps_the_orders(g) for g in gs] == [g.is_identity for g in gs]
    assert len(lattice_automorphisms(w, starts=[(1, 0)])) == 2  # identity, mirror in x


def test_s3_answers_change_under_an_automorphism_s1_answers_do_not() -> None:
    w = World.build(graph_map(HEXAGON, "hexagon"), Params())
    gs = lattice_automorphisms(w)
    s1 = _spread([_answers(w, "s1", [g((1, 0))]) for g in gs])
    s3 = _spread([_answers(w, "s3", [g((1, 0))]) for g in gs])
    assert s1[0] < 1e-9 and s1[1] < 1e-9  # S1, one robot: one law of T for every image
    assert s3[0] > 1e-3 and s3[1] > 1e-3  # S3, the counterexample: E[T] 6.4333 to 6.4407
