"""The repulsion of Def. 2.3 (from [Yang, 2017d]), in exact integer arithmetic.

p_i,ave(k) is the average of the choices of the communication neighbours that chose earlier and
the positions of those that have not chosen yet.  d_cu,pi,ave(k) is the distance from p_i,ave(k)
to an unvisited sensing neighbour; V_umax,i(k) is the set of those at maximal distance.

Distances are compared exactly: on the T grid the squared distance between lattice points
(i, j) is a^2 (di^2 + di dj + dj^2), rotation and origin do not matter, and for the mean of n
lattice points n^2 d^2 = Q(n v - S) with S the sum, an integer.  So ties are exact ties and the
Markov chain sees the same maximisers as the simulator.

Example
-------
>>> repulsion_maximisers([(1, 0), (-1, 0), (0, 1)], [(2, 0)])
((-1, 0),)
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from trisearch.grid import Vertex

__all__ = ["average_position", "lattice_sq_norm", "repulsion_distances_sq",
           "repulsion_maximisers"]


def lattice_sq_norm(di: int, dj: int) -> int:
    """Squared length of the lattice vector (di, dj) in units of a^2."""
    return di * di + di * dj + dj * dj


def average_position(points: Sequence[Vertex]) -> tuple[Fraction, Fraction]:
    """p_i,ave(k) in lattice coordinates (Def. 2.3)."""
    n = len(points)
    if n == 0:
        raise ValueError("average_position: no points (no communication neighbour)")
    return (Fraction(sum(p[0] for p in points), n), Fraction(sum(p[1] for p in points), n))


def repulsion_distances_sq(candidates: Sequence[Vertex], points: Sequence[Vertex]) -> list[int]:
    """n^2 d_cu,pi,ave(k)^2 / a^2 for every candidate (Def. 2.3), n = len(points); exact."""
    n = len(points)
    si = sum(p[0] for p in points)
    sj = sum(p[1] for p in points)
    return [lattice_sq_norm(n * v[0] - si, n * v[1] - sj) for v in candidates]


def repulsion_maximisers(candidates: Sequence[Vertex],
                         points: Sequence[Vertex]) -> tuple[Vertex, ...]:
    """V_umax,i(k) (Def. 2.3): the candidates farthest from p_i,ave(k), in candidate order.

    ``points`` are the earlier neighbours' choices and the later neighbours' positions; with no
    points (no communication neighbour) there is no repulsion and the result is empty.
    """
    if not points or not candidates:
        return ()
    d = repulsion_distances_sq(candidates, points)
    best = max(d)
    return tuple(v for v, dv in zip(candidates, d, strict=True) if dv == best)
