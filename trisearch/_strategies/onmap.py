"""Strategies on a *given* map: admissible starts (Ass. 2.2), detectable targets, whole runs.

The map's geometry is computed once, when the strategy is made (:class:`MapSpace`); drawing a
case is then cheap.  The grid origin is fixed first (a map whose origin is its first start
would otherwise move its grid with every drawn start).

Starts are admissible by Ass. 2.2 as :mod:`trisearch.assumptions.initial` measures it: distinct
accessible vertices all within ``D(m)`` (:func:`~trisearch.assumptions.initial.
near_corner_distance`)
of one common corner of A.  Random targets are points of A_d within 0.9 r_st of an accessible
vertex, so every one of them can be detected.  Shrinking goes towards the first corner, the
vertices nearest it, fewer robots, the first algorithm and situation, and seed 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument
from shapely.geometry import Point

from trisearch._strategies.case import Case
from trisearch.accessibility import Accessibility, accessibility
from trisearch.algorithm.faults import FAIL_MODES, NO_FAULTS, Faults, RobotFailure
from trisearch.algorithm.variants import VARIANTS
from trisearch.algorithm.world import World
from trisearch.grid import Vertex
from trisearch.maps.model import Point2, SearchMap
from trisearch.params import Params

__all__ = ["MapSpace", "START_MODES", "TARGET_MODES", "default_params", "runs_on",
           "use_default_params"]

#: The parameters a strategy uses when none is given (None: the paper's, Params()).
_DEFAULT: list[Params | None] = [None]


def default_params() -> Params:
    """The parameters of a strategy given none: those set by :func:`use_default_params` (the
    pytest plugin sets ``--trisearch-config`` / ini ``trisearch_config``), else the paper's."""
    return _DEFAULT[0] if _DEFAULT[0] is not None else Params()


def use_default_params(params: Params | None) -> None:
    """Make ``params`` the default of every strategy (``None``: back to the paper's)."""
    if params is not None and not isinstance(params, Params):
        raise InvalidArgument(f"params={params!r} must be a trisearch.params.Params")
    _DEFAULT[0] = params

#: ``auto``: the map's own starts when it has enough of them, else random admissible ones.
START_MODES = ("auto", "map", "random")
#: ``auto``: the map's own targets when it has any, else random detectable ones.
TARGET_MODES = ("auto", "map", "random")


@dataclass
class MapSpace:
    """The precomputed geometry of one map under one parameter set."""

    search_map: SearchMap
    params: Params
    acc: Accessibility

    @classmethod
    def of(cls, search_map: SearchMap, params: Params | None = None, *,
           max_vertices: int = 1_000_000) -> MapSpace:
        """Validate the map, fix its grid origin and compute V_a once (``params``: default
        :func:`default_params`)."""
        params = params or default_params()
        search_map.validate()
        grid = search_map.grid(params.a)
        fixed = search_map.with_(grid_origin=grid.origin)
        return cls(fixed, params, accessibility(fixed, params, max_vertices=max_vertices))

    @cached_property
    def vertices(self) -> tuple[Vertex, ...]:
        """V_a in lattice order."""
        return tuple(sorted(self.acc.V_a, key=lambda v: (v[1], v[0])))

    def _corner_distances(self, limit: float) -> tuple[np.ndarray, list[np.ndarray]]:
        """Distances (corners x V_a) and, per corner, the vertex indices nearest first; the
        corners are those Ass. 2.2's checker reads for starts within ``limit`` of a corner
        (``area_corners(A, limit / 2)``), so that drawn starts pass that check."""
        from trisearch.assumptions.initial import area_corners

        cache = self.__dict__.setdefault("_corner_cache", {})
        if limit not in cache:
            corners = area_corners(self.search_map.area, limit / 2.0)
            pts = np.asarray([self.acc.grid.point(v) for v in self.vertices], dtype=float)
            d = np.hypot(corners[:, None, 0] - pts[None, :, 0],
                         corners[:, None, 1] - pts[None, :, 1])
            cache[limit] = (d, [np.lexsort((np.arange(len(pts)), row)) for row in d])
        return cache[limit]

    def start_groups(self, m: int) -> list[tuple[Vertex, ...]]:
        """For each corner of A (duplicates merged), the accessible vertices within D(m) of
        it, nearest first; only groups with at least ``m`` vertices."""
        from trisearch.assumptions.initial import near_corner_distance

        if m > len(self.vertices):
            return []
        limit = near_corner_distance(m, self.params)
        d, orders = self._corner_distances(limit)
        groups: list[tuple[Vertex, ...]] = []
        seen: set[frozenset] = set()
        for row, order in zip(d, orders, strict=True):
            group = tuple(self.vertices[k] for k in order if row[k] <= limit)
            if len(group) >= m and frozenset(group) not in seen:
                seen.add(frozenset(group))
                groups.append(group)
        return groups

    def max_robots(self) -> int:
        """The most robots that can start admissibly near one corner (at most 64 tried)."""
        best = 0
        for m in range(1, 65):
            if not self.start_groups(m):
                break
            best = m
        return best

    def world(self, case_map: SearchMap) -> World:
        """The engine's world of ``case_map`` (this map with drawn starts and targets)."""
        from dataclasses import replace

        from trisearch.accessibility import start_vertices

        # V_a is the component of the starts; drawn starts lie in this map's V_a
        acc = replace(self.acc, starts=start_vertices(case_map, self.acc.grid))
        return World.build(case_map, self.params, acc=acc)

    def target_point(self, v: Vertex, angle: float, frac: float) -> Point2:
        """A point ``frac * 0.9 r_st`` from vertex ``v`` at ``angle``, if it lies in A_d; else
        the vertex itself (accessible, hence in A_d)."""
        x, y = self.acc.grid.point(v)
        r = 0.9 * self.params.r_st * frac
        p = (x + r * math.cos(angle), y + r * math.sin(angle))
        if self.search_map.free_space.contains(Point(p)):
            return p
        return (float(x), float(y))


def _range(name: str, value: object, lo: int) -> tuple[int, int]:
    if isinstance(value, int) and not isinstance(value, bool):
        value = (value, value)
    if (not isinstance(value, tuple) or len(value) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)
            or not lo <= value[0] <= value[1]):
        raise InvalidArgument(f"{name}={value!r} must be an int or a (min, max) tuple of ints "
                              f"with {lo} <= min <= max")
    return value


def _choices(name: str, values: object, allowed: tuple) -> tuple:
    if isinstance(values, (str, int)):
        values = (values,)
    values = tuple(values)  # type: ignore[arg-type]
    bad = [v for v in values if v not in allowed]
    if not values or bad:
        raise InvalidArgument(f"{name}={values!r}: choose among {', '.join(map(str, allowed))}")
    return values


def runs_on(search_map: SearchMap | MapSpace, *, params: Params | None = None,
            robots: int | tuple[int, int] = (1, 3),
            algorithms: str | tuple[str, ...] = ("s1", "s2", "s3"),
            situations: int | tuple[int, ...] = (1, 2), starts: str = "auto",
            targets: str = "auto", n_targets: int | tuple[int, int] = (1, 3),
            seeds: st.SearchStrategy[int] | None = None,
            faults: Faults | st.SearchStrategy[Faults] | None = None,
            drawn_failure: str | None = None,
            max_loops: int | None = None) -> st.SearchStrategy[Case]:
    """Random runs on one map: a strategy of :class:`~trisearch.verify.cases.Case`.

    Parameters
    ----------
    search_map : SearchMap or MapSpace
        The map (its geometry is computed now, once).
    params : Params, optional
        Default: :func:`default_params` -- under pytest, the file of ``--trisearch-config``
        (or the ini key ``trisearch_config``), else the paper's defaults.  Ignored when
        ``search_map`` is a MapSpace (it has its own).
    robots : int or (min, max)
        Number of robots; capped by how many can start near one corner (``starts="random"``)
        or by the map's starts (``"map"``).
    algorithms, situations
        Drawn from these (any of the engine's variants; 1 and/or 2).
    starts, targets : {"auto", "map", "random"}
        See :data:`START_MODES` and :data:`TARGET_MODES`.
    n_targets : int or (min, max)
        How many random targets.
    seeds : strategy of int, optional
        Default ``st.integers(0, 2**32 - 1)``.
    faults : Faults or strategy of Faults, optional
        Robot failures and lost messages of every case (:mod:`trisearch.algorithm.faults`;
        default none).  A failure of robot i needs at least i + 1 robots.
    drawn_failure : {"stay", "vanish"}, optional
        Also draw, in every case, one robot and the loop (0 to 2 |V_a|) at which it fails in
        this mode; shrinking goes towards robot 0 and loop 0.
    max_loops : int, optional
        The loop cap of every case (default: the engine's, 100 |V_a|).

    Examples
    --------
    >>> from hypothesis import given, settings
    >>> from trisearch.maps import load_builtin
    >>> from trisearch.verify.cases import run_case
    >>> @settings(max_examples=2, database=None)
    ... @given(runs_on(load_builtin("paper-fig1"), robots=(1, 2), algorithms="s3"))
    ... def check(case):
    ...     assert run_case(case).collisions["total"] == 0
    >>> check()
    """
    space = search_map if isinstance(search_map, MapSpace) else MapSpace.of(search_map, params)
    r_lo, r_hi = _range("robots", robots, 1)
    t_lo, t_hi = _range("n_targets", n_targets, 0)
    algorithms = _choices("algorithms", algorithms, tuple(sorted(VARIANTS)))
    situations = _choices("situations", situations, (1, 2))
    if starts not in START_MODES:
        raise InvalidArgument(f"starts={starts!r}: choose one of {', '.join(START_MODES)}")
    if targets not in TARGET_MODES:
        raise InvalidArgument(f"targets={targets!r}: choose one of {', '.join(TARGET_MODES)}")
    base = space.search_map
    own_starts = len(base.starts)
    use_map_starts = starts == "map" or (starts == "auto" and own_starts >= r_hi)
    if use_map_starts:
        if own_starts < r_lo:
            raise InvalidArgument(f"{base.source or base.name}: the map has {own_starts} starts,"
                                  f" fewer than robots={r_lo}")
        r_hi = min(r_hi, own_starts)
        groups: dict[int, list[tuple[Vertex, ...]]] = {}
    else:
        if r_lo > len(space.vertices):
            raise InvalidArgument(f"{base.source or base.name}: {r_lo} robot(s) but V_a has "
                                  f"only {len(space.vertices)} vertices")
        r_hi = min(r_hi, len(space.vertices))
        groups = {m: space.start_groups(m) for m in range(r_lo, r_hi + 1)}
        usable = [m for m, g in groups.items() if g]
        if not usable or min(usable) != r_lo:
            raise InvalidArgument(f"{base.source or base.name}: {r_lo} robot(s) cannot start "
                                  f"at different accessible vertices near one corner (Ass. 2.2)")
        r_hi = max(m for m in range(r_lo, r_hi + 1) if all(groups[k] for k in range(r_lo, m + 1)))
    use_map_targets = targets == "map" or (targets == "auto" and base.targets)
    seed_strategy = seeds if seeds is not None else st.integers(0, 2**32 - 1)
    fault_strategy = _fault_strategy(faults, r_lo)
    if drawn_failure is not None and drawn_failure not in FAIL_MODES:
        raise InvalidArgument(f"drawn_failure={drawn_failure!r}: choose one of "
                              f"{', '.join(FAIL_MODES)}")
    last_loop = 2 * len(space.vertices)

    @st.composite
    def _case(draw: st.DrawFn) -> Case:
        m = draw(st.integers(r_lo, r_hi))
        if use_map_starts:
            start_pts = base.starts[:m]
        else:
            group = groups[m][draw(st.integers(0, len(groups[m]) - 1))]
            chosen = draw(st.lists(st.sampled_from(group), min_size=m, max_size=m, unique=True))
            start_pts = tuple(tuple(float(c) for c in space.acc.grid.point(v)) for v in chosen)
        if use_map_targets:
            target_pts = base.targets
        else:
            k = draw(st.integers(t_lo, t_hi))
            target_pts = tuple(space.target_point(
                draw(st.sampled_from(space.vertices)), draw(st.floats(0, 2 * math.pi)),
                draw(st.floats(0, 1))) for _ in range(k))
        case_map = base.with_(starts=tuple(start_pts), targets=tuple(target_pts))
        fault = draw(fault_strategy)
        if drawn_failure is not None:
            fixed = {f.robot for f in fault.failures}
            free = [i for i in range(m) if i not in fixed]
            if free:
                extra = RobotFailure(draw(st.sampled_from(free)),
                                     draw(st.integers(0, last_loop)), drawn_failure)
                fault = Faults(fault.failures + (extra,), fault.fail_rate, fault.rate_mode,
                               fault.message_loss)
        fault.check_robots(m)
        return Case(case_map, space.params, draw(st.sampled_from(algorithms)), m,
                    draw(st.sampled_from(situations)), draw(seed_strategy), fault, max_loops)

    return _case()


def _fault_strategy(faults: Faults | st.SearchStrategy[Faults] | None,
                    r_lo: int) -> st.SearchStrategy[Faults]:
    """``faults`` as a strategy; a fixed one must only fail robots every case has."""
    if faults is None:
        return st.just(NO_FAULTS)
    if isinstance(faults, Faults):
        worst = max((f.robot for f in faults.failures), default=-1)
        if worst >= r_lo:
            raise InvalidArgument(f"a failure of robot {worst} needs at least {worst + 1} "
                                  f"robots, but robots can be {r_lo}: raise the minimum")
        return st.just(faults)
    return faults
