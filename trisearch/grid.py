"""The equilateral triangular ("T") grid of the paper (§1, §2).

Vertices carry integer lattice coordinates ``(i, j)``.  With side ``a``, origin ``o`` and
orientation ``theta`` (the direction of the first lattice axis, radians, counter-clockwise from
the x axis) the vertex ``(i, j)`` sits at::

    o + R(theta) @ (a * (i + j / 2),  a * j * sqrt(3) / 2)

so ``(1, 0)`` and ``(0, 1)`` are the two unit lattice vectors, 60 degrees apart.  Every vertex
has six neighbours at distance ``a`` (:data:`NEIGHBOUR_OFFSETS`).

Example
-------
>>> g = TriGrid(a=2.0)
>>> g.point((1, 0))
(2.0, 0.0)
>>> g.nearest_vertex(1.1, 1.6)
(0, 1)
>>> sorted(g.neighbours((0, 0)))[:2]
[(-1, 0), (-1, 1)]
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

if TYPE_CHECKING:  # networkx only where a graph is made (0.5 s of a kernel run's start)
    import networkx as nx

__all__ = ["NEIGHBOUR_OFFSETS", "SQRT3", "TriGrid", "Vertex"]

Vertex = tuple[int, int]
SQRT3 = math.sqrt(3.0)

#: Lattice offsets of the six neighbours, counter-clockwise starting along the first axis.
NEIGHBOUR_OFFSETS: tuple[Vertex, ...] = ((1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1))


@dataclass(frozen=True)
class TriGrid:
    """An equilateral triangular grid of side ``a`` (the paper's "T grid pattern", §2).

    Parameters
    ----------
    a : float
        Side length of every triangle, i.e. the length of one move.
    origin : (float, float)
        World coordinates of vertex ``(0, 0)``.
    orientation : float
        Angle of the first lattice axis in radians, counter-clockwise from the x axis.
    """

    a: float = 1.0
    origin: tuple[float, float] = (0.0, 0.0)
    orientation: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.a) and self.a > 0):
            raise ValueError(f"grid side a must be a positive finite number, got a={self.a!r}")
        if not all(math.isfinite(c) for c in self.origin):
            raise ValueError(f"grid origin must be finite, got origin={self.origin!r}")
        if not math.isfinite(self.orientation):
            raise ValueError(f"grid orientation must be finite, got {self.orientation!r}")

    # -- vertex <-> point -------------------------------------------------------------------
    @property
    def _basis(self) -> np.ndarray:
        """2x2 matrix whose columns are the world vectors of lattice steps (1,0) and (0,1)."""
        c, s = math.cos(self.orientation), math.sin(self.orientation)
        rot = np.array([[c, -s], [s, c]])
        local = np.array([[1.0, 0.5], [0.0, SQRT3 / 2.0]]) * self.a
        return rot @ local

    def point(self, v: Vertex) -> tuple[float, float]:
        """World coordinates of vertex ``v``."""
        x, y = self.points([v])[0]
        return (float(x), float(y))

    def points(self, vertices: Iterable[Vertex]) -> np.ndarray:
        """World coordinates of many vertices, as an ``(n, 2)`` array."""
        ij = np.asarray(list(vertices), dtype=float).reshape(-1, 2)
        return ij @ self._basis.T + np.asarray(self.origin, dtype=float)

    def lattice_coordinates(self, x: float, y: float) -> tuple[float, float]:
        """Fractional lattice coordinates ``(i, j)`` of a world point."""
        inv = np.linalg.inv(self._basis)
        i, j = inv @ (np.array([x, y], dtype=float) - np.asarray(self.origin, dtype=float))
        return (float(i), float(j))

    def nearest_vertex(self, x: float, y: float) -> Vertex:
        """The vertex nearest to the world point ``(x, y)`` (ties broken by lattice order)."""
        fi, fj = self.lattice_coordinates(x, y)
        base_i, base_j = math.floor(fi), math.floor(fj)
        candidates = [(base_i + di, base_j + dj) for di in (0, 1) for dj in (0, 1)]
        pts = self.points(candidates)
        d = np.hypot(pts[:, 0] - x, pts[:, 1] - y)
        return candidates[int(np.argmin(d))]

    def vertex_at(self, x: float, y: float, *, tolerance: float | None = None) -> Vertex | None:
        """The vertex at ``(x, y)`` within ``tolerance`` (default ``1e-6 * a``), else ``None``."""
        tol = 1e-6 * self.a if tolerance is None else tolerance
        v = self.nearest_vertex(x, y)
        px, py = self.point(v)
        return v if math.hypot(px - x, py - y) <= tol else None

    # -- neighbourhood ----------------------------------------------------------------------
    @staticmethod
    def neighbours(v: Vertex) -> list[Vertex]:
        """The six grid neighbours of ``v`` (counter-clockwise from the first axis)."""
        i, j = v
        return [(i + di, j + dj) for di, dj in NEIGHBOUR_OFFSETS]

    @staticmethod
    def are_neighbours(u: Vertex, v: Vertex) -> bool:
        """Whether ``u`` and ``v`` are joined by a grid edge."""
        return (v[0] - u[0], v[1] - u[1]) in NEIGHBOUR_OFFSETS

    # -- regions ----------------------------------------------------------------------------
    def vertices_in(self, geometry: BaseGeometry, *, include_boundary: bool = True) -> list[Vertex]:
        """All vertices lying in ``geometry`` (on its boundary too unless told otherwise).

        Sorted by ``(j, i)``: rows from bottom to top, then along the row.
        """
        ij = self.vertex_array_in(geometry, include_boundary=include_boundary)
        return [(int(i), int(j)) for i, j in ij]

    def vertex_array_in(self, geometry: BaseGeometry, *, include_boundary: bool = True
                        ) -> np.ndarray:
        """:meth:`vertices_in` as an ``(n, 2)`` int64 array (no Python object per vertex)."""
        if geometry.is_empty:
            return np.zeros((0, 2), dtype=np.int64)
        minx, miny, maxx, maxy = geometry.bounds
        corners = [
            self.lattice_coordinates(x, y) for x in (minx, maxx) for y in (miny, maxy)
        ]
        i0 = math.floor(min(c[0] for c in corners)) - 1
        i1 = math.ceil(max(c[0] for c in corners)) + 1
        j0 = math.floor(min(c[1] for c in corners)) - 1
        j1 = math.ceil(max(c[1] for c in corners)) + 1
        ii, jj = np.meshgrid(np.arange(i0, i1 + 1), np.arange(j0, j1 + 1))
        ij = np.column_stack([ii.ravel(), jj.ravel()]).astype(np.int64)
        pts = ij @ self._basis.T + np.asarray(self.origin, dtype=float)
        if include_boundary:
            inside = shapely.intersects_xy(geometry, pts[:, 0], pts[:, 1])
        else:
            inside = shapely.contains_xy(geometry, pts[:, 0], pts[:, 1])
        chosen = ij[inside]
        order = np.lexsort((chosen[:, 0], chosen[:, 1]))
        return chosen[order]

    def count_vertices_in_bounds(self, bounds: tuple[float, float, float, float]) -> int:
        """An upper estimate of the vertex count in a bounding box (to refuse huge maps early)."""
        minx, miny, maxx, maxy = bounds
        cell = self.a * self.a * SQRT3 / 2.0  # area per vertex
        return int(((maxx - minx) + 2 * self.a) * ((maxy - miny) + 2 * self.a) / cell) + 1

    def rectangle(self, columns: int, rows: int) -> list[Vertex]:
        """``rows`` x ``columns`` vertices in offset rows, row ``r`` shifted by ``(r % 2) * a/2``.

        This is the layout of :func:`networkx.triangular_lattice_graph` (and of the paper's
        Figure 1, "30 * 30 vertices").
        """
        out = []
        for r in range(rows):
            for c in range(columns):
                out.append((c - (r // 2), r))
        return out

    # -- export -----------------------------------------------------------------------------
    def graph(self, vertices: Iterable[Vertex]) -> nx.Graph:
        """The grid graph induced on ``vertices``; nodes carry ``pos`` (world coordinates)."""
        import networkx as nx

        vs = list(dict.fromkeys(vertices))
        g = nx.Graph()
        pts = self.points(vs) if vs else np.zeros((0, 2))
        for v, p in zip(vs, pts, strict=True):
            g.add_node(v, pos=(float(p[0]), float(p[1])))
        present = set(vs)
        for v in vs:
            for w in self.neighbours(v):
                if w in present:
                    g.add_edge(v, w)
        return g
