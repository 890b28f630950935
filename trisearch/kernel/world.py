"""The world as arrays: CSR adjacency, coordinates, priority keys and detections (kernel input).

:class:`KernelWorld` holds exactly the facts of :class:`~trisearch.algorithm.world.World` in the
form the compiled kernel reads:

===============  ==========================================================================
array            meaning
===============  ==========================================================================
``lattice``      (n, 2) int64: lattice coordinates (i, j) of vertex id ``v`` (ids sorted by
                 (j, i), the reference's order)
``xy``           (n, 2) float64: world coordinates
``indptr``,      CSR adjacency: accessible neighbours of ``v`` are
``indices``      ``indices[indptr[v]:indptr[v+1]]``, in NEIGHBOUR_OFFSETS order (as
                 ``World.adjacency``)
``key_x/key_y``  int64 priority keys ``-round(x / q)``, ``-round(y / q)``, ``q = 1e-9 a``
                 (priority.py)
``det_ptr``,     targets within r_st of ``v``: ``det_idx[det_ptr[v]:det_ptr[v+1]]``
``det_idx``
``starts``       int64 vertex ids of the map's start slots
===============  ==========================================================================

``components()`` adds, once per world, the connected component of every vertex and the
components' sizes (the frontier count of kernel/_knowledge.py).

Memory is linear in n (no Python object per vertex once built).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely

from trisearch.accessibility import DEFAULT_MAX_VERTICES, start_refusal
from trisearch.algorithm.world import World
from trisearch.errors import InputError, TooLargeError
from trisearch.grid import NEIGHBOUR_OFFSETS, TriGrid, Vertex
from trisearch.maps.components import component_labels
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["KernelWorld"]


@dataclass(frozen=True, eq=False)
class KernelWorld:
    """Array form of a :class:`World` (module docstring)."""

    lattice: np.ndarray
    xy: np.ndarray
    indptr: np.ndarray
    indices: np.ndarray
    key_x: np.ndarray
    key_y: np.ndarray
    det_ptr: np.ndarray
    det_idx: np.ndarray
    n_targets: int
    targets: tuple[tuple[float, float], ...]
    starts: np.ndarray
    starts_generated: bool
    params: Params
    map_name: str
    map_source: str
    grid: TriGrid
    world: World | None = None  # the reference World it came from, when it did
    _derived: dict = field(default_factory=dict, repr=False)  # motion tables, coordinates

    @property
    def n(self) -> int:
        """|V_a|."""
        return int(self.lattice.shape[0])

    def motion_tables(self) -> tuple[np.ndarray, np.ndarray]:
        """(turn table, edge translation times) of kernel/_motion.py for this grid and these
        parameters, computed once per world."""
        if "motion" not in self._derived:
            from trisearch.kernel._motion import edge_translation_times, turn_table

            self._derived["motion"] = (turn_table(self.grid, self.params),
                                       edge_translation_times(self.grid, self.params))
        return self._derived["motion"]

    def coordinates(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, y) of every vertex as contiguous arrays, made once per world."""
        if "xy" not in self._derived:
            self._derived["xy"] = (self.xy[:, 0].copy(), self.xy[:, 1].copy())
        return self._derived["xy"]

    def components(self) -> tuple[np.ndarray, np.ndarray]:
        """(comp, size): the connected component of every vertex of the accessible graph
        (``indptr``/``indices``) and every component's vertex count, made once per world (the
        frontier count of kernel/_knowledge.py)."""
        if "components" not in self._derived:
            n = self.n
            comp = component_labels(n, np.repeat(np.arange(n), np.diff(self.indptr)),
                                    self.indices)
            self._derived["components"] = (comp, np.bincount(comp).astype(np.int64))
        return self._derived["components"]

    @classmethod
    def from_world(cls, world: World) -> KernelWorld:
        """The arrays of a reference :class:`World` (same vertex set, same order of neighbours)."""
        order = sorted(world.V_a, key=lambda v: (v[1], v[0]))
        index = {v: k for k, v in enumerate(order)}
        lattice = np.array(order, dtype=np.int64).reshape(-1, 2)
        xy = np.array([world.xy[v] for v in order], dtype=np.float64).reshape(-1, 2)
        indptr = np.zeros(len(order) + 1, dtype=np.int64)
        flat: list[int] = []
        det_ptr = np.zeros(len(order) + 1, dtype=np.int64)
        det: list[int] = []
        for k, v in enumerate(order):
            flat.extend(index[w] for w in world.adjacency[v])
            indptr[k + 1] = len(flat)
            det.extend(world.detects[v])
            det_ptr[k + 1] = len(det)
        q = 1e-9 * world.params.a
        key_x = np.array([-round(world.xy[v][0] / q) for v in order], dtype=np.int64)
        key_y = np.array([-round(world.xy[v][1] / q) for v in order], dtype=np.int64)
        return cls(lattice=lattice, xy=xy, indptr=indptr,
                   indices=np.array(flat, dtype=np.int64), key_x=key_x, key_y=key_y,
                   det_ptr=det_ptr, det_idx=np.array(det, dtype=np.int64),
                   n_targets=len(world.targets), targets=world.targets,
                   starts=np.array([index[s] for s in world.starts], dtype=np.int64),
                   starts_generated=world.starts_generated, params=world.params,
                   map_name=world.map_name, map_source=world.map_source, grid=world.grid,
                   world=world)

    @classmethod
    def build(cls, search_map: SearchMap, params: Params, *, robots: int = 1,
              max_vertices: int = DEFAULT_MAX_VERTICES) -> KernelWorld:
        """Build the arrays straight from the map (no networkx, no Python object per vertex):
        the same accessible vertices, edges, V_a, detections and starts as
        ``KernelWorld.from_world(World.build(...))`` (tests/test_kernel.py), for maps of
        10^6 vertices and more."""
        search_map.validate()
        grid = search_map.grid(params.a)
        estimate = grid.count_vertices_in_bounds(search_map.area.bounds)
        name = search_map.source or search_map.name
        if estimate > max_vertices:
            raise TooLargeError(
                f"{name}: the map would need about {estimate:,} grid vertices at a = "
                f"{params.a} m, more than the limit {max_vertices:,} (raise it with "
                f"--max-vertices, or use a larger a; are the units metres?)")
        free = search_map.free_space
        ij = grid.vertex_array_in(free, include_boundary=False)
        boundary = free.boundary
        shapely.prepare(boundary)
        pts = ij @ grid._basis.T + np.asarray(grid.origin, dtype=float)
        dist = shapely.distance(boundary, shapely.points(pts)) if len(ij) else np.zeros(0)
        ok = dist >= params.r_safe - 1e-12
        ij, pts, dist = ij[ok], pts[ok], dist[ok]
        edges = _accessible_edges(ij, pts, dist, boundary, params)
        keep = _component(len(ij), edges, _start_ids(search_map, grid, ij))
        if not keep.any():
            raise InputError(f"{name}: no accessible vertex (V_a is empty at a = {params.a}, "
                             f"r_safe = {params.r_safe})")
        return _assemble(search_map, params, grid, ij, pts, edges, keep, robots)

    def ids(self, vertices: list[Vertex] | tuple[Vertex, ...]) -> np.ndarray:
        """Vertex ids of lattice vertices (KeyError-free: raises ValueError if one is absent)."""
        keys = self.lattice[:, 1] * (1 << 32) + self.lattice[:, 0]
        want = np.array([v[1] * (1 << 32) + v[0] for v in vertices], dtype=np.int64)
        pos = np.searchsorted(keys, want)
        ok = (pos < len(keys)) & (keys[np.minimum(pos, len(keys) - 1)] == want)
        if not np.all(ok):
            bad = [vertices[k] for k in np.flatnonzero(~ok)][:3]
            raise ValueError(f"not accessible vertices of V_a: {bad}")
        return pos.astype(np.int64)

    def vertex(self, v: int) -> Vertex:
        """Lattice coordinates of vertex id ``v``."""
        return (int(self.lattice[v, 0]), int(self.lattice[v, 1]))


def _lookup(ij: np.ndarray) -> tuple[np.ndarray, int, int]:
    """A dense id table over the lattice box of ``ij`` (-1 = no vertex), and its offsets."""
    i0, j0 = ij.min(axis=0) - 1
    i1, j1 = ij.max(axis=0) + 1
    table = np.full((j1 - j0 + 1, i1 - i0 + 1), -1, dtype=np.int64)
    table[ij[:, 1] - j0, ij[:, 0] - i0] = np.arange(len(ij))
    return table, int(i0), int(j0)


def _neighbour_ids(ij: np.ndarray, table: np.ndarray, i0: int, j0: int) -> np.ndarray:
    """(n, 6) ids of the six grid neighbours (NEIGHBOUR_OFFSETS order), -1 where absent."""
    out = np.empty((len(ij), 6), dtype=np.int64)
    for k, (di, dj) in enumerate(NEIGHBOUR_OFFSETS):
        out[:, k] = table[ij[:, 1] + dj - j0, ij[:, 0] + di - i0]
    return out


def _accessible_edges(ij: np.ndarray, pts: np.ndarray, dist: np.ndarray,
                      boundary: object, params: Params) -> np.ndarray:
    """(E, 2) accessible edges u < w: both ends accessible and the r_safe capsule in A_d.

    An edge whose ends are both at least r_safe + a/2 from the boundary is accessible without
    a test (every point of it is within a/2 of an end); the others are tested with shapely,
    as accessibility.py does."""
    if len(ij) == 0:
        return np.zeros((0, 2), dtype=np.int64)
    table, i0, j0 = _lookup(ij)
    nb = _neighbour_ids(ij, table, i0, j0)[:, :3]  # each undirected edge once
    u = np.repeat(np.arange(len(ij)), 3)
    w = nb.ravel()
    have = w >= 0
    u, w = u[have], w[have]
    sure = np.minimum(dist[u], dist[w]) >= params.r_safe + 0.5 * params.a + 1e-9
    test = ~sure
    if test.any():
        lines = shapely.linestrings(np.stack([pts[u[test]], pts[w[test]]], axis=1))
        good = shapely.distance(boundary, lines) >= params.r_safe - 1e-12
        sure[np.flatnonzero(test)[good]] = True
    return np.stack([u[sure], w[sure]], axis=1)


def _start_ids(search_map: SearchMap, grid: object, ij: np.ndarray) -> list[int]:
    """Ids (in ``ij``) of the map's start vertices that are accessible."""
    if not search_map.starts or len(ij) == 0:
        return []
    table, i0, j0 = _lookup(ij)
    out = []
    for x, y in search_map.starts:
        v = grid.vertex_at(x, y, tolerance=1e-6 * grid.a)  # type: ignore[attr-defined]
        if v is None:
            continue
        r, c = v[1] - j0, v[0] - i0
        if 0 <= r < table.shape[0] and 0 <= c < table.shape[1] and table[r, c] >= 0:
            out.append(int(table[r, c]))
    return out


def _component(n: int, edges: np.ndarray, starts: list[int]) -> np.ndarray:
    """V_a as a mask: the components of the start vertices, else the largest component."""
    if n == 0:
        return np.zeros(0, dtype=bool)
    labels = component_labels(n, edges[:, 0], edges[:, 1])
    if starts:
        return np.isin(labels, np.unique(labels[starts]))
    sizes = np.bincount(labels)
    return labels == int(np.argmax(sizes))


def _assemble(search_map: SearchMap, params: Params, grid: object, ij: np.ndarray,
              pts: np.ndarray, edges: np.ndarray, keep: np.ndarray, robots: int
              ) -> KernelWorld:
    """The KernelWorld of the kept vertices (ids renumbered, order (j, i) preserved)."""
    new_id = np.cumsum(keep) - 1
    lattice, xy = ij[keep], pts[keep]
    n = len(lattice)
    e = edges[keep[edges[:, 0]] & keep[edges[:, 1]]]
    e = new_id[e]
    table, i0, j0 = _lookup(lattice)
    nb = _neighbour_ids(lattice, table, i0, j0)
    linked = np.zeros((n, 6), dtype=bool)
    for k in range(len(NEIGHBOUR_OFFSETS)):
        if k < 3:
            src, dst = e[:, 0], e[:, 1]
        else:
            src, dst = e[:, 1], e[:, 0]
        hit = nb[src, k] == dst
        linked[src[hit], k] = True
    counts = linked.sum(axis=1)
    indptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    indices = nb[linked].astype(np.int64)  # row-major: NEIGHBOUR_OFFSETS order per vertex
    q = 1e-9 * params.a
    key_x = -np.round(xy[:, 0] / q).astype(np.int64)
    key_y = -np.round(xy[:, 1] / q).astype(np.int64)
    targets = tuple((float(x), float(y)) for x, y in search_map.targets)
    det_ptr, det_idx = _detections(xy, targets, params)
    if search_map.starts:
        starts = _map_starts(search_map, grid, table, i0, j0, n, xy)
        generated = False
    else:
        starts = _default_starts(search_map, lattice, xy, robots)
        generated = True
    return KernelWorld(lattice=lattice, xy=xy, indptr=indptr, indices=indices, key_x=key_x,
                       key_y=key_y, det_ptr=det_ptr, det_idx=det_idx, n_targets=len(targets),
                       targets=targets, starts=starts, starts_generated=generated,
                       params=params, map_name=search_map.name,
                       map_source=search_map.source, grid=grid)  # type: ignore[arg-type]


def _detections(xy: np.ndarray, targets: tuple[tuple[float, float], ...], params: Params
                ) -> tuple[np.ndarray, np.ndarray]:
    """CSR of the targets within r_st (+1e-9 a) of every vertex, in target order."""
    n = len(xy)
    pairs_v: list[np.ndarray] = []
    pairs_t: list[np.ndarray] = []
    lim = params.r_st + 1e-9 * params.a
    for t, (tx, ty) in enumerate(targets):
        near = np.flatnonzero((np.abs(xy[:, 0] - tx) <= lim) & (np.abs(xy[:, 1] - ty) <= lim))
        d = np.hypot(xy[near, 0] - tx, xy[near, 1] - ty)
        v = near[d <= lim]
        pairs_v.append(v)
        pairs_t.append(np.full(len(v), t, dtype=np.int64))
    if not pairs_v:
        return np.zeros(n + 1, dtype=np.int64), np.zeros(0, dtype=np.int64)
    pv, pt = np.concatenate(pairs_v), np.concatenate(pairs_t)
    order = np.lexsort((pt, pv))
    counts = np.bincount(pv, minlength=n)
    return (np.concatenate([[0], np.cumsum(counts)]).astype(np.int64),
            pt[order].astype(np.int64))


def _map_starts(search_map: SearchMap, grid: object, table: np.ndarray, i0: int, j0: int,
                n: int, xy: np.ndarray) -> np.ndarray:
    """The map's start points as vertex ids of V_a; InputError naming a start that is not."""
    out = []
    name = search_map.source or search_map.name
    for k, (x, y) in enumerate(search_map.starts):
        v = grid.vertex_at(x, y, tolerance=1e-6 * grid.a)  # type: ignore[attr-defined]
        r = c = -1
        if v is not None:
            r, c = v[1] - j0, v[0] - i0
        if v is None or not (0 <= r < table.shape[0] and 0 <= c < table.shape[1]) \
                or table[r, c] < 0:
            raise InputError(start_refusal(name, k, (x, y), v is not None,
                                           grid, xy))  # type: ignore[arg-type]
        out.append(int(table[r, c]))
    return np.array(out, dtype=np.int64)


def _default_starts(search_map: SearchMap, lattice: np.ndarray, xy: np.ndarray,
                    robots: int) -> np.ndarray:
    """world.default_starts on arrays: the vertices nearest the bottom-right corner."""
    _, miny, maxx, _ = search_map.area.bounds
    d = np.round(np.hypot(xy[:, 0] - maxx, xy[:, 1] - miny), 9)
    order = np.lexsort((lattice[:, 0], lattice[:, 1], d))
    return order[:robots].astype(np.int64)
