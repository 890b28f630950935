"""Public hypothesis strategies for random search environments.

>>> from hypothesis import given
>>> from trisearch.strategies import environments
>>> @given(environments(max_cells=6, robots=(1, 3)))
... def test_something(env):
...     assert len(env.search_map.starts) == env.robots

:func:`environments` satisfy every assumption of the paper *by construction*: the free space
is a 4-connected polyomino of square cells of side ``s`` (no diagonal pinches), opened by a
disc of radius ``R`` (``r_st <= R`` and ``2R < s``), which rounds every convex corner to radius
``R`` (Ass. 2.8), keeps every passage at least ``s > a + 2 r_safe`` wide (Ass. 2.4), and leaves
reflex corners sharp (they are not convex from inside A_d).  Enclosed blocked cells become the
obstacles.  Starts are the accessible vertices nearest the lower-left corner of the first cell
(Ass. 2.2); targets are drawn inside free cells, away from their corners.

:func:`violating` breaks exactly one assumption of such an environment.

:func:`runs_on` draws whole runs on a *given* map (a user's): admissible starts (Ass. 2.2),
detectable targets, robot counts, algorithms, situations and seeds.

Shrinking goes towards fewer cells, fewer robots, fewer targets and default parameters.

A strategy given no parameters uses :func:`default_params`: the paper's, or under pytest the
file of ``--trisearch-config`` (or the ini key ``trisearch_config``), which the plugin installs
with :func:`use_default_params`.
"""

from __future__ import annotations

from dataclasses import dataclass

from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument
from shapely.geometry import Point, Polygon, box
from shapely.ops import unary_union

from trisearch._strategies.onmap import MapSpace, default_params, runs_on, use_default_params
from trisearch.accessibility import accessibility
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["Environment", "MapSpace", "VIOLABLE", "corridor_environments", "default_params",
           "environments", "runs_on", "use_default_params", "violating"]

Cell = tuple[int, int]


@dataclass(frozen=True)
class Environment:
    """A generated environment: the map (with ``robots`` starts), the parameters."""

    search_map: SearchMap
    params: Params
    robots: int
    cells: tuple[Cell, ...] = ()
    cell_size: float = 3.0


def _check_range(name: str, value: object, lo: int) -> tuple[int, int]:
    if isinstance(value, int) and not isinstance(value, bool):
        value = (value, value)
    if (not isinstance(value, tuple) or len(value) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
        raise InvalidArgument(f"{name}={value!r} must be an int or a (min, max) tuple of ints")
    if value[0] < lo or value[0] > value[1]:
        raise InvalidArgument(f"{name}={value!r} must satisfy {lo} <= min <= max")
    return value


def _remove_pinches(cells: set[Cell]) -> set[Cell]:
    """Fill one cell of every diagonal-only 2x2 pattern, so free space is never pinched."""
    changed = True
    while changed:
        changed = False
        for (x, y) in sorted(cells):
            for dx in (1, -1):
                diag = (x + dx, y + 1)
                side_a, side_b = (x + dx, y), (x, y + 1)
                if diag in cells and side_a not in cells and side_b not in cells:
                    cells.add(side_a)
                    changed = True
    return cells


def _free_space(cells: set[Cell], size: float, radius: float) -> Polygon:
    raw = unary_union([box(x * size, y * size, (x + 1) * size, (y + 1) * size)
                       for x, y in cells])
    opened = raw.buffer(-radius, quad_segs=32).buffer(radius, quad_segs=32)
    if opened.geom_type != "Polygon":  # cannot happen with no pinches and 2R < s
        opened = max(opened.geoms, key=lambda g: g.area)
    return opened


_RING: tuple[Cell, ...] = ((0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2), (0, 1))


@st.composite
def _polyomino(draw: st.DrawFn, n_cells: int, ring: bool = False) -> set[Cell]:
    cells: list[Cell] = list(_RING) if ring else [(0, 0)]
    present = set(cells)
    while len(cells) < n_cells:
        # grow from a drawn cell in a drawn direction; index 0 / direction 0 shrink simplest
        base = cells[draw(st.integers(0, len(cells) - 1))]
        dx, dy = ((1, 0), (0, 1), (-1, 0), (0, -1))[draw(st.integers(0, 3))]
        new = (base[0] + dx, base[1] + dy)
        if new not in present and not (ring and new == (1, 1)):  # keep the ring's hole
            present.add(new)
            cells.append(new)
    return _remove_pinches(present)


def _build(cells: set[Cell], params: Params, robots: int, target_draws: list[tuple[int, float,
           float]], *, radius: float, size: float, name: str) -> Environment | None:
    free = _free_space(cells, size, radius)
    area = Polygon(free.exterior)
    obstacles = tuple(Polygon(r) for r in free.interiors)
    ordered = sorted(cells)
    origin = ((ordered[0][0] + 0.5) * size, (ordered[0][1] + 0.5) * size)
    targets = []
    for idx, fx, fy in target_draws:
        cx, cy = ordered[idx % len(ordered)]
        targets.append(((cx + fx) * size, (cy + fy) * size))
    base = SearchMap(area=area, obstacles=obstacles, targets=tuple(targets), name=name,
                     grid_origin=origin, source="hypothesis")
    acc = accessibility(base, params)
    corner = Point(ordered[0][0] * size, ordered[0][1] * size)
    by_distance = sorted(acc.V_a, key=lambda v: (Point(acc.grid.point(v)).distance(corner), v))
    if len(by_distance) < robots:
        return None
    starts = tuple(acc.grid.point(v) for v in by_distance[:robots])
    m = base.with_(starts=starts)
    return Environment(search_map=m.validate(), params=params, robots=robots,
                       cells=tuple(ordered), cell_size=size)


def environments(
    *,
    min_cells: int = 1,
    max_cells: int = 8,
    robots: int | tuple[int, int] = (1, 3),
    targets: int | tuple[int, int] = (1, 3),
    params: st.SearchStrategy[Params] | None = None,
    _ring: bool = False,
) -> st.SearchStrategy[Environment]:
    """Random environments that satisfy Assumptions 2.1-2.8 by construction.

    Parameters
    ----------
    min_cells, max_cells : int
        Number of square free cells (side ``s`` >= 3 m) before pinch removal.
    robots, targets : int or (min, max)
        How many starts and targets.
    params : strategy of Params, optional
        Default: :func:`default_params` (the paper's, or pytest's ``--trisearch-config``).
        Parameters whose ranges violate Ass. 2.5-2.7 are rejected with InvalidArgument when drawn.
    """
    if not isinstance(min_cells, int) or not isinstance(max_cells, int) or isinstance(
            min_cells, bool):
        raise InvalidArgument(f"min_cells={min_cells!r} and max_cells={max_cells!r} must be ints")
    if not 1 <= min_cells <= max_cells:
        raise InvalidArgument(f"need 1 <= min_cells <= max_cells, got min_cells={min_cells}, "
                              f"max_cells={max_cells}")
    r_lo, r_hi = _check_range("robots", robots, 1)
    t_lo, t_hi = _check_range("targets", targets, 0)
    if params is not None and not isinstance(params, st.SearchStrategy):
        raise InvalidArgument(f"params={params!r} must be a strategy of Params "
                              f"(wrap a value in st.just)")
    @st.composite
    def _env(draw: st.DrawFn) -> Environment:
        p = draw(params) if params is not None else default_params()
        if p.r_so < p.a + p.r_safe or p.r_st < p.a + p.r_safe or p.r_c < 2 * p.a + p.e:
            raise InvalidArgument(f"drawn params violate Ass. 2.5-2.7: {p}")
        radius = max(p.r_st, p.a) * 1.02
        size = max(3.0 * p.a, 2 * radius + 0.2 * p.a, p.a + 2 * p.r_safe + 0.5 * p.a)
        n = draw(st.integers(min_cells, max_cells))
        cells = draw(_polyomino(n, _ring))
        k = draw(st.integers(t_lo, t_hi))
        tdraws = [(draw(st.integers(0, 10_000)), draw(st.floats(0.25, 0.75)),
                   draw(st.floats(0.25, 0.75))) for _ in range(k)]
        n_robots = draw(st.integers(r_lo, r_hi))
        env = _build(cells, p, n_robots, tdraws, radius=radius, size=size, name="random")
        from hypothesis import assume

        assume(env is not None)  # only when fewer accessible vertices than robots
        return env

    return _env()


@st.composite
def _rooms(draw: st.DrawFn, n_rooms: int) -> tuple[list[Cell], list[tuple[Cell, Cell]]]:
    """A random spanning tree of rooms on a coarse lattice: rooms and the links between them."""
    rooms: list[Cell] = [(0, 0)]
    links: list[tuple[Cell, Cell]] = []
    while len(rooms) < n_rooms:
        base = rooms[draw(st.integers(0, len(rooms) - 1))]
        dx, dy = ((1, 0), (0, 1), (-1, 0), (0, -1))[draw(st.integers(0, 3))]
        new = (base[0] + dx, base[1] + dy)
        if new not in rooms:
            rooms.append(new)
            links.append((base, new))
    return rooms, links


def corridor_environments(
    *,
    rooms: int | tuple[int, int] = (2, 4),
    robots: int | tuple[int, int] = (2, 3),
    targets: int | tuple[int, int] = (1, 2),
    corridor_length: int | tuple[int, int] = (1, 4),
) -> st.SearchStrategy[Environment]:
    """Rooms joined by *one-lane* corridors, satisfying Assumptions 2.1-2.8 by construction.

    Ass. 2.4 asks only W_pass > a + 2 r_safe, and Ass. 2.8 rounds convex corners, which a
    straight corridor between two rooms does not have: so the assumptions allow corridors only
    one vertex wide, where two robots can meet head-on.  Each room is a square of side
    ``s = 2 R + 0.2 a`` opened by radius ``R = 1.02 r_st`` (rounded corners); rooms sit on a
    lattice of pitch ``s + L a`` and adjacent ones are joined, middle to middle, by a corridor
    of width ``a + 2 r_safe + 0.1 a`` (one lane of vertices) and length ``L a``, all from
    :func:`default_params` (the paper's, or pytest's ``--trisearch-config``).
    """
    n_lo, n_hi = _check_range("rooms", rooms, 2)
    r_lo, r_hi = _check_range("robots", robots, 1)
    t_lo, t_hi = _check_range("targets", targets, 0)
    l_lo, l_hi = _check_range("corridor_length", corridor_length, 1)

    @st.composite
    def _env(draw: st.DrawFn) -> Environment:
        p = default_params()
        radius = 1.02 * p.r_st
        side = 2 * radius + 0.2 * p.a
        length = draw(st.integers(l_lo, l_hi)) * p.a
        pitch = side + length
        width = p.a + 2 * p.r_safe + 0.1 * p.a
        cells, links = draw(_rooms(draw(st.integers(n_lo, n_hi))))
        pieces = [box(x * pitch, y * pitch, x * pitch + side, y * pitch + side)
                  .buffer(-radius, quad_segs=32).buffer(radius, quad_segs=32)
                  for x, y in cells]
        for (x0, y0), (x1, y1) in links:
            cx0, cy0 = x0 * pitch + side / 2, y0 * pitch + side / 2
            cx1, cy1 = x1 * pitch + side / 2, y1 * pitch + side / 2
            if y0 == y1:
                pieces.append(box(min(cx0, cx1), cy0 - width / 2, max(cx0, cx1), cy0 + width / 2))
            else:
                pieces.append(box(cx0 - width / 2, min(cy0, cy1), cx0 + width / 2, max(cy0, cy1)))
        free = unary_union(pieces)
        origin = (side / 2, side / 2)  # room (0, 0)'s centre: its corridors' centre lines
        tlist = []
        for _ in range(draw(st.integers(t_lo, t_hi))):
            rx, ry = cells[draw(st.integers(0, len(cells) - 1))]
            fx, fy = draw(st.floats(0.3, 0.7)), draw(st.floats(0.3, 0.7))
            tlist.append((rx * pitch + fx * side, ry * pitch + fy * side))
        base = SearchMap(area=Polygon(free.exterior), obstacles=tuple(Polygon(r) for r in
                         free.interiors), targets=tuple(tlist), name="rooms-and-corridors",
                         grid_origin=origin, source="hypothesis")
        acc = accessibility(base, p)
        corner = Point(cells[0][0] * pitch, cells[0][1] * pitch)
        ranked = sorted(acc.V_a, key=lambda v: (Point(acc.grid.point(v)).distance(corner), v))
        n_robots = draw(st.integers(r_lo, r_hi))
        from hypothesis import assume

        assume(len(ranked) >= n_robots)
        m = base.with_(starts=tuple(acc.grid.point(v) for v in ranked[:n_robots]))
        return Environment(m.validate(), p, n_robots, tuple(cells), side)

    return _env()


#: Assumptions that :func:`violating` can break.
VIOLABLE = ("2.1", "2.4", "2.5", "2.6", "2.7", "2.8")


def violating(assumption: str, **kwargs: object) -> st.SearchStrategy[Environment]:
    """Environments that break exactly ``assumption`` (one of :data:`VIOLABLE`).

    * ``2.1``: an obstacle split into two that touch along a line (the free space grows
      around a ring of cells so that there is an obstacle to split);
    * ``2.4``: a thin wall across a cell leaving a gap narrower than a + 2 r_safe
      (at least 0.2 m, so a point robot could still pass);
    * ``2.5`` / ``2.6`` / ``2.7``: r_so / r_st / r_c just below its bound;
    * ``2.8``: the free space is not opened, so its convex corners stay sharp.

    Other keyword arguments go to :func:`environments`.
    """
    if assumption not in VIOLABLE:
        raise InvalidArgument(f"violating({assumption!r}): choose one of {', '.join(VIOLABLE)}"
                              f" (2.2 and 2.3 hold by construction of every map)")
    base = environments(**kwargs, _ring=assumption == "2.1")  # validates kwargs eagerly

    if assumption in ("2.5", "2.6", "2.7"):
        field = {"2.5": "r_so", "2.6": "r_st", "2.7": "r_c"}[assumption]

        def lower(env: Environment, frac: float) -> Environment:
            p = env.params
            bound = {"r_so": p.a + p.r_safe, "r_st": p.a + p.r_safe,
                     "r_c": 2 * p.a + p.e}[field]
            return Environment(env.search_map, p.replace(**{field: bound * frac}), env.robots,
                               env.cells, env.cell_size)

        return st.builds(lower, base, st.floats(0.5, 0.99))

    @st.composite
    def _broken(draw: st.DrawFn) -> Environment:
        env = draw(base)
        m, p, s = env.search_map, env.params, env.cell_size
        cx, cy = env.cells[draw(st.integers(0, len(env.cells) - 1))]
        if assumption == "2.8":
            cells = set(env.cells)
            raw = unary_union([box(x * s, y * s, (x + 1) * s, (y + 1) * s) for x, y in cells])
            new = m.with_(area=Polygon(raw.exterior),
                          obstacles=tuple(Polygon(r) for r in raw.interiors))
        elif assumption == "2.1":
            from hypothesis import assume

            assume(len(m.obstacles) > 0)
            k = draw(st.integers(0, len(m.obstacles) - 1))
            ob = m.obstacles[k]
            minx, miny, maxx, maxy = ob.bounds
            mid = (minx + maxx) / 2
            halves = (ob.intersection(box(minx - 1, miny - 1, mid, maxy + 1)),
                      ob.intersection(box(mid, miny - 1, maxx + 1, maxy + 1)))
            new = m.with_(obstacles=m.obstacles[:k] + halves + m.obstacles[k + 1:])
        else:  # 2.4: a wall across the cell with one narrow gap
            gap = draw(st.floats(0.2, 0.95)) * (p.a + 2 * p.r_safe)
            y = (cy + 0.5) * s
            x_gap = (cx + 0.5) * s
            cells = set(env.cells)
            x_lo = cx * s if (cx - 1, cy) in cells else cx * s + 0.05 * p.a
            x_hi = (cx + 1) * s if (cx + 1, cy) in cells else (cx + 1) * s - 0.05 * p.a
            wall_l = box(x_lo, y - 0.05, x_gap - gap / 2, y + 0.05)
            wall_r = box(x_gap + gap / 2, y - 0.05, x_hi, y + 0.05)
            walls = [w.intersection(m.area) for w in (wall_l, wall_r)]
            new = m.with_(obstacles=m.obstacles + tuple(w for w in walls if not w.is_empty
                                                        and w.geom_type == "Polygon"))
        keep = [t for t in new.targets if new.free_space.intersects(Point(t))]
        new = new.with_(targets=tuple(keep), starts=tuple(
            pt for pt in new.starts if new.free_space.intersects(Point(pt))))
        from hypothesis import assume

        assume(len(new.starts) == env.robots)
        return Environment(new, p, env.robots, env.cells, s)

    return _broken()
