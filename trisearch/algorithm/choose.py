"""eq. (1) and Figure 4: the distribution of robot i's next vertex p_i(k+1).

:func:`choose` is a pure function of a :class:`ChoiceView`, which holds everything the robot
knows when its turn comes (§3.1 step 4): its position, its free sensing neighbours N_s,i(k)
(grid neighbours joined by an accessible edge, minus vertices occupied by sensed robots, minus
vertices chosen by higher-priority communication neighbours), its explored map, the points of
Def. 2.3, its flag f_i(k), its route V_r and any unfinished search.  It returns a
:class:`Choice`: a uniform distribution over ``support`` (every case of eq. (1) is uniform over a
set or a single vertex), the branch of eq. (1) taken, and the robot's next flag/route.  The
simulator samples from it; the exact Markov chain enumerates it.

Branches (eq. (1), with the signs restored in PAPER-NOTES):

==================== ============================================================== ========
branch               condition                                                      p(k+1)
==================== ============================================================== ========
``u``                |V_u| != 0, no repulsion (no comm. neighbour, or S1)            c_u, 1/|V_u|
``umax``             |V_u| != 0, repulsion: V_umax (Def. 2.3)                       c_u, 1/|V_umax|
``route``            |V_u| = 0, |V_v| != 0, |V_r| != 0 (S3)                         c_r,i
``route_incomplete`` |V_u| = 0, |V_v| != 0, |V_r| = 0: search over budget (Def. 2.4)  p_i(k)
``stay``             |N_s| = 0                                                      p_i(k)
``v``                |V_u| = 0, |V_v| != 0, no BFS (S1, S2): c_v                    1/|V_v|
``route_blocked``    S3: next route vertex not free: wait (keep route, f = 1)        p_i(k)
                     (s3-robust: after L waits in a row it replans, robust.py)
``no_route``         S3: no unvisited vertex reachable via the free neighbours       p_i(k)
``v_no_route``       s3-replan: no unvisited vertex reachable: c_v                   1/|V_v|
==================== ============================================================== ========

A new route (branch ``route`` after a search) is drawn uniformly among the routes to the
equally near unvisited vertices (``ties="random"``): then ``support`` lists each route's first
vertex (a vertex may repeat: two targets behind one first step) and ``routes`` the rest of each
route, so that option ``n`` has probability ``1/len(support)``.  The engine draws the option
*index* (trisearch.draws); the Markov chain enumerates the indices.
"""

from __future__ import annotations

from collections.abc import Container, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction

from trisearch.algorithm.bfs import BfsProgress, bfs_route, start_bfs
from trisearch.algorithm.repulsion import repulsion_maximisers
from trisearch.algorithm.variants import Variant
from trisearch.grid import Vertex

__all__ = ["BRANCHES", "Choice", "ChoiceView", "choose", "sensing_neighbours",
           "split_neighbours"]

BRANCHES = ("u", "umax", "route", "route_incomplete", "stay", "v", "route_blocked",
            "v_no_route", "no_route")


@dataclass(frozen=True)
class ChoiceView:
    """What robot i knows when it chooses (all inputs of eq. (1)); treat as read-only."""

    position: Vertex  # p_i(k)
    free: tuple[Vertex, ...]  # N_s,i(k) after removing blocked vertices and robot obstacles
    visited: Container[Vertex]  # the explored map (visited vertices)
    adjacency: Mapping[Vertex, Sequence[Vertex]]  # accessible neighbours of visited vertices
    repulsion_points: tuple[Vertex, ...] = ()  # Def. 2.3: earlier choices + later positions
    flag: bool = False  # f_i(k)
    route: tuple[Vertex, ...] = ()  # V_r,i(k-1), the part not yet travelled
    progress: BfsProgress | None = None  # unfinished search (Def. 2.4)
    budget: int | None = None  # checks allowed this loop (t_c - t_p); None = unbounded
    blocked: Container[Vertex] = ()  # s3-robust: vertices never on a route (robust.py)
    waited: int = 0  # s3-robust: loops waited on the route so far, in a row (robust.py)


@dataclass(frozen=True)
class Choice:
    """A uniform distribution over the options ``support`` plus the next flag/route/search."""

    support: tuple[Vertex, ...]
    branch: str
    flag: bool  # f_i(k+1)
    route: tuple[Vertex, ...] = ()  # V_r after taking the step (branch "route", one option)
    progress: BfsProgress | None = None
    checks: int = 0  # BFS checks used this loop
    routes: tuple[tuple[Vertex, ...], ...] = ()  # per option: V_r after the step (ties)

    def outcome(self, index: int) -> tuple[Vertex, tuple[Vertex, ...]]:
        """(p_i(k+1), V_r after the step) of option ``index``."""
        if self.routes:
            return self.support[index], self.routes[index]
        return self.support[index], self.route

    @property
    def distribution(self) -> tuple[tuple[Vertex, Fraction], ...]:
        """((vertex, probability), ...) with exact probabilities, one entry per option."""
        p = Fraction(1, len(self.support))
        return tuple((v, p) for v in self.support)


def sensing_neighbours(position: Vertex, adjacency: Mapping[Vertex, Sequence[Vertex]],
                       occupied: Container[Vertex] = (),
                       taken: Container[Vertex] = ()) -> tuple[Vertex, ...]:
    """sensing_neighbours  # N_s,i(k) (§3.1 steps 1 and 4): grid neighbours joined by an
    accessible edge (blocked ones removed), minus vertices occupied by sensed robots, minus
    vertices chosen by higher-priority communication neighbours; lattice neighbour order."""
    return tuple(w for w in adjacency[position] if w not in occupied and w not in taken)


def split_neighbours(view: ChoiceView) -> tuple[tuple[Vertex, ...], tuple[Vertex, ...]]:
    """(V_u,i(k), V_v,i(k)): unvisited and visited members of N_s,i(k), in N_s order."""
    u = tuple(w for w in view.free if w not in view.visited)
    v = tuple(w for w in view.free if w in view.visited)
    return u, v


def _stay(view: ChoiceView, branch: str, *, flag: bool, route: tuple[Vertex, ...] = (),
          progress: BfsProgress | None = None, checks: int = 0) -> Choice:
    return Choice((view.position,), branch, flag, route, progress, checks)


def _plan(view: ChoiceView, variant: Variant, v_v: tuple[Vertex, ...]) -> Choice:
    """The bottom half of Figure 4 (§3.2): follow, resume or generate the BFS route."""
    route = view.route
    if view.flag and route and route[-1] not in view.visited:
        if route[0] in view.free:
            return Choice((route[0],), "route", True, route[1:])
        if variant.head_on == "wait" and not (variant.robust
                                              and view.waited >= variant.silent_loops):
            return _stay(view, "route_blocked", flag=True, route=route)
    progress = _resumable(view)
    budget = view.budget
    used = 0
    for _attempt in range(2):  # pragma: no branch - the 2nd attempt (afresh) returns or breaks
        left = None if budget is None else budget - used
        if left is not None and left <= 0:  # the search goes on in the movement phase
            progress = progress or start_bfs(view.position, view.free)
            return _stay(view, "route_incomplete", flag=True, progress=progress, checks=used)
        res = bfs_route(view.position, view.free, view.visited, view.adjacency, budget=left,
                        progress=progress, ties=variant.ties,
                        count_first=variant.breadth_one_checks, blocked=view.blocked)
        used += res.checks
        if res.status == "incomplete":
            return _stay(view, "route_incomplete", flag=True, progress=res.progress,
                         checks=used)
        if res.status == "found":
            return _new_route(res.routes, used)
        if progress is not None:  # a resumed search found nothing: restart once, afresh
            progress = None
            continue
        break
    if variant.head_on == "wait" or not v_v:
        return _stay(view, "no_route", flag=False, checks=used)
    return Choice(v_v, "v_no_route", False, (), None, used)


def _resumable(view: ChoiceView) -> BfsProgress | None:
    """The search to resume (unfinished, or finished in the last movement phase: its found
    vertices are re-checked by bfs_route), or None when it is stale (another place, flag down,
    or other free first steps: the resumed route would not be a shortest one)."""
    progress = view.progress
    if progress is not None and (progress.origin != view.position or not view.flag
                                 or tuple(progress.first) != tuple(view.free)):
        return None
    return progress


def _new_route(routes: tuple[tuple[Vertex, ...], ...], checks: int) -> Choice:
    """Branch ``route`` with a freshly found route, one option per nearest unvisited vertex."""
    if len(routes) == 1:
        return Choice((routes[0][0],), "route", True, routes[0][1:], None, checks)
    return Choice(tuple(r[0] for r in routes), "route", True, (), None, checks,
                  tuple(r[1:] for r in routes))


def choose(view: ChoiceView, variant: Variant) -> Choice:
    """eq. (1) / Figure 4 choose  # the distribution of p_i(k+1) (spec "eq. (1)", "§3.2")."""
    if not view.free:  # |N_s,i(k)| = 0: nowhere to go, keep plans
        return _stay(view, "stay", flag=view.flag, route=view.route, progress=view.progress)
    v_u, v_v = split_neighbours(view)
    if v_u:
        if variant.repulsion and view.repulsion_points:
            v_umax = repulsion_maximisers(v_u, view.repulsion_points)
            return Choice(v_umax, "umax", False)
        return Choice(v_u, "u", False)
    if not variant.bfs:
        return Choice(v_v, "v", False)
    return _plan(view, variant, v_v)
