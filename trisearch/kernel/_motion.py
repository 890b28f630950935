"""§3.3 motion times of a kernel run, compiled: rotation and translation of every move.

Every move runs along one grid edge, so a robot's heading is one of six lattice directions
(or its initial heading 0): :func:`turn_table` computes, with the reference's own
:func:`~trisearch.algorithm.motion.plan_move` on the lattice vectors of
:func:`~trisearch.algorithm.motion.edge_vectors`, the rotation time from each heading to each
direction once, :func:`edge_translation_times` the translation time of each direction, and
:func:`nb_move_times` looks every move up.  The reference computes each move the same way
(``plan_edge_move``), so the times, and the search times summed from them in loop order, are
bit-identical (properties/test_differential.py).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from trisearch.algorithm.motion import edge_vectors, plan_move
from trisearch.grid import TriGrid
from trisearch.params import Params

__all__ = ["edge_translation_times", "move_times", "nb_move_lengths", "nb_move_step",
           "nb_move_times", "turn_table"]


def turn_table(grid: TriGrid, params: Params) -> np.ndarray:
    """(7, 6) rotation times: row 0 from the initial heading 0, row 1 + d from direction d."""
    vectors = edge_vectors(grid)
    headings = [0.0] + [math.atan2(y, x) for x, y in vectors]
    table = np.zeros((7, 6))
    for h, heading in enumerate(headings):
        for d, (x, y) in enumerate(vectors):
            table[h, d] = plan_move((0.0, 0.0), (x, y), heading, params).t_rot
    return table


def edge_translation_times(grid: TriGrid, params: Params) -> np.ndarray:
    """(6,) translation times of one edge in each lattice direction (§3.3 profile), as
    :func:`~trisearch.algorithm.motion.plan_edge_move` computes them."""
    return np.array([plan_move((0.0, 0.0), v, 0.0, params).t_trans
                     for v in edge_vectors(grid)])


@njit(cache=True)
def _direction(di, dj):
    # NEIGHBOUR_OFFSETS = (1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1)
    if dj == 0:
        return 0 if di == 1 else 3
    if dj == 1:
        return 1 if di == 0 else 2
    return 4 if di == 0 else 5


@njit(cache=True, inline="always")
def nb_move_step(u, v, state, lattice, table, trans):
    """One move u -> v (u != v) from heading ``state`` (0: initial; 1 + d: direction d):
    (t_rot, t_trans, the new state), as motion.plan_edge_move computes it."""
    d = _direction(lattice[v, 0] - lattice[u, 0], lattice[v, 1] - lattice[u, 1])
    t_rot = table[state, d]
    return t_rot, trans[d], 1 + d if (t_rot > 0 or state == 0) else state


#: _direction as a table: the direction of the lattice step (di, dj) at (di + 1) * 3 + dj + 1
#: (-1: not a step)
_DIRECTIONS = np.full(9, -1, np.int64)
for _d, (_di, _dj) in enumerate(((1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1))):
    _DIRECTIONS[(_di + 1) * 3 + _dj + 1] = _d


@njit(cache=True)
def nb_move_times(positions, lattice, table, trans):
    """(t_rot, t_trans), shape (loops, robots), of every move of positions[k, i]:
    nb_move_step's look-ups, with the direction from :data:`_DIRECTIONS`."""
    loops = positions.shape[0] - 1
    m = positions.shape[1]
    t_rot = np.zeros((max(loops, 0), m))
    t_trans = np.zeros((max(loops, 0), m))
    state = np.zeros(m, np.int64)  # 0: initial heading; 1 + d: last direction d
    for k in range(loops):
        for i in range(m):
            u = positions[k, i]
            v = positions[k + 1, i]
            if u == v:
                continue
            d = _DIRECTIONS[(lattice[v, 0] - lattice[u, 0] + 1) * 3
                            + lattice[v, 1] - lattice[u, 1] + 1]
            s = state[i]
            t_rot[k, i] = table[s, d]
            t_trans[k, i] = trans[d]
            if table[s, d] > 0 or s == 0:
                state[i] = 1 + d
    return t_rot, t_trans


@njit(cache=True)
def nb_move_lengths(positions, xs, ys):
    """Distance travelled by every robot, summed in loop order (as the reference adds)."""
    m = positions.shape[1]
    out = np.zeros(m)
    for k in range(positions.shape[0] - 1):
        for i in range(m):
            u = positions[k, i]
            v = positions[k + 1, i]
            if u != v:
                out[i] += np.hypot(xs[v] - xs[u], ys[v] - ys[u])
    return out


def move_times(positions: np.ndarray, lattice: np.ndarray, table: np.ndarray,
               trans: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`nb_move_times` in numpy, for a small run before numba has compiled it (the
    first run after an install): the same table look-ups, so the same floats; one numpy step
    per loop, vectorised over the robots."""
    loops, m = positions.shape[0] - 1, positions.shape[1]
    t_rot = np.zeros((max(loops, 0), m))
    if loops <= 0:
        return t_rot, np.zeros((0, m))
    step = lattice[positions[1:]].astype(np.int64) - lattice[positions[:-1]]
    di, dj = step[..., 0], step[..., 1]
    d = np.where(dj == 0, np.where(di == 1, 0, 3),  # _direction, element-wise
                 np.where(dj == 1, np.where(di == 0, 1, 2), np.where(di == 0, 4, 5)))
    moved = positions[1:] != positions[:-1]
    t_trans = np.where(moved, trans[d], 0.0)
    state = np.zeros(m, np.int64)  # 0: initial heading; 1 + d: last direction d
    for k in np.flatnonzero(moved.any(axis=1)):
        turn = table[state, d[k]]
        t_rot[k] = np.where(moved[k], turn, 0.0)
        state = np.where(moved[k] & ((turn > 0) | (state == 0)), 1 + d[k], state)
    return t_rot, t_trans
