"""The breadth-first search of §3.2 and Def. 2.4: the route V_r,i(k) to a nearest unvisited vertex.

Breadth 1 is the robot's free sensing neighbours N_s,i(k) (so robot obstacles and blocked
edges next to the robot are avoided); deeper levels run over the robot's explored map: only
visited vertices are expanded (their accessible neighbours are known), an unvisited vertex ends
the search.  Every discovered vertex records one *father node*; the route is the father chain
from the unvisited vertex back to p_i(k), reversed.  Robots farther away are not obstacles for
the plan: they move.

Order and ties: vertices are checked first-in first-out, breadth 1 in the order given (N_s in
lattice neighbour order), deeper vertices in the lattice neighbour order of their father.  With
``ties="random"`` (the default, the paper's reading: "the random choice is used when there are
equal choices", §3.2) the search finishes the breadth at which the first unvisited vertex is
found -- every vertex of that breadth is checked -- and returns the routes to *all* unvisited
vertices of that breadth (in check order); the robot then draws one uniformly (choose.py).  With
``ties="first"`` (variant ``s3-first-tie``) the first unvisited vertex checked is the target, a
deterministic tie-break in lattice order.  Each vertex keeps one father (the first to reach it),
so there is one route per target.

The check budget (the t_c - t_p limit of §3.2): one *check* is testing the visitation state of
one vertex at breadth 2 or more.  The breadth-1 vertices are the free sensing neighbours, known
visited (that is why the search runs: "As the sensing neighbors are visited, the breadth is
increased to 2"), so they cost no check; they are expanded all the same.  With ``budget`` checks
per loop a search may not finish; then the route is not complete, |V_r,i(k)| = 0 (Def. 2.4), the
robot stays, goes on checking during the loop's movement phase (:func:`continue_search`, §3.2:
"in the movement step it will continue its calculation until the next loop k+1") and the search
resumes next loop from :class:`BfsProgress`.

A resumed search keeps its father tree and frontier, but *re-checks what it found*: a found
vertex that has become visited in the robot's map since (received positions, shared maps of
step 3) is no longer a target (§3.2: "the target unvisited vertex may become a visited one based
on the updated explored map in step 3.  In these two situations, rob_i still needs to generate
the path"): it is dropped and expanded like any visited vertex, and the search goes on from
where it stopped until it finds unvisited ones.  Testing a found vertex again costs no check,
as testing the end of a route being followed costs none (choose.py).  Every checked visited
vertex is expanded, also after the nearest breadth has been found, so that the frontier is
whole when found vertices go stale.

Variant ``s3-robust`` (ours, :mod:`trisearch.algorithm.robust`) passes its *blocked* vertices:
they are never discovered, so they are neither targets nor on a route.

Example
-------
>>> adj = {(0, 0): ((1, 0),), (1, 0): ((0, 0), (2, 0)), (2, 0): ((1, 0),)}
>>> bfs_route((0, 0), [(1, 0)], {(0, 0), (1, 0)}, adj).route
((1, 0), (2, 0))
"""

from __future__ import annotations

from collections import deque
from collections.abc import Container, Mapping, Sequence
from dataclasses import dataclass

from trisearch.grid import Vertex

__all__ = ["BfsProgress", "BfsResult", "bfs_route", "continue_search", "start_bfs"]


@dataclass
class BfsProgress:
    """A breadth-first search in progress (kept across loops when the budget runs out)."""

    origin: Vertex
    first: tuple[Vertex, ...]  # breadth 1: N_s,i(k) when the search started
    father: dict[Vertex, Vertex | None]
    queue: deque[Vertex]
    checks: int = 0  # checks done so far, over all loops
    depth: dict[Vertex, int] | None = None  # breadth of every discovered vertex
    found: tuple[Vertex, ...] = ()  # unvisited vertices found at the nearest breadth so far

    def copy(self) -> BfsProgress:
        """An independent copy (so that :func:`bfs_route` can stay pure)."""
        return BfsProgress(self.origin, self.first, dict(self.father), deque(self.queue),
                           self.checks, dict(self.depth or {}), self.found)


@dataclass(frozen=True)
class BfsResult:
    """Outcome of (a loop's share of) the search.

    ``status`` is ``"found"`` (``routes``: the routes V_r,i(k) to every nearest unvisited vertex,
    one with ``ties="first"``; each non-empty; ``progress``: the finished search, to re-check
    next loop when it was finished during a movement phase), ``"incomplete"`` (budget used up:
    |V_r| = 0 by Def. 2.4, ``progress`` to resume) or ``"none"`` (no unvisited vertex is
    reachable through the free sensing neighbours and the explored map).
    """

    status: str
    routes: tuple[tuple[Vertex, ...], ...] = ()
    progress: BfsProgress | None = None
    checks: int = 0  # checks used in this call

    @property
    def route(self) -> tuple[Vertex, ...]:
        """The first route found (the only one with ``ties="first"``); () if none."""
        return self.routes[0] if self.routes else ()


def start_bfs(origin: Vertex, first_steps: Sequence[Vertex]) -> BfsProgress:
    """A fresh search from ``origin`` whose breadth 1 is ``first_steps`` (N_s,i(k))."""
    father: dict[Vertex, Vertex | None] = {origin: None}
    depth: dict[Vertex, int] = {origin: 0}
    queue: deque[Vertex] = deque()
    for w in first_steps:
        if w not in father:
            father[w] = origin
            depth[w] = 1
            queue.append(w)
    return BfsProgress(origin, tuple(first_steps), father, queue, 0, depth)


def _route(father: Mapping[Vertex, Vertex | None], end: Vertex) -> tuple[Vertex, ...]:
    out = []
    v: Vertex | None = end
    while father[v] is not None:
        out.append(v)
        v = father[v]
    return tuple(reversed(out))


def _recheck(state: BfsProgress, visited: Container[Vertex],
             adjacency: Mapping[Vertex, Sequence[Vertex]],
             blocked: Container[Vertex] = ()) -> list[Vertex]:
    """The found vertices still unvisited; the others are expanded as visited ones (§3.2)."""
    kept = []
    for w in state.found:
        if w in visited:
            _expand(state, w, adjacency, blocked)
        else:
            kept.append(w)
    return kept


def _expand(state: BfsProgress, w: Vertex, adjacency: Mapping[Vertex, Sequence[Vertex]],
            blocked: Container[Vertex] = ()) -> None:
    """Discover w's accessible neighbours (w is visited), except blocked ones (s3-robust):
    father w, breadth one more."""
    father, depth, queue = state.father, state.depth, state.queue
    for x in adjacency[w]:
        if x not in father and x not in blocked:
            father[x] = w
            depth[x] = depth[w] + 1
            queue.append(x)


def bfs_route(origin: Vertex, first_steps: Sequence[Vertex], visited: Container[Vertex],
              adjacency: Mapping[Vertex, Sequence[Vertex]], *, budget: int | None = None,
              progress: BfsProgress | None = None, ties: str = "random",
              count_first: bool = False, blocked: Container[Vertex] = ()) -> BfsResult:
    """§3.2 bfs_route  # V_r,i(k): shortest routes to the nearest unvisited vertices (Def. 2.4).

    One *check* = one vertex of breadth >= 2 taken from the queue and its visitation state
    tested (``count_first``: breadth 1 too, variant ``s3-choose-budget``); at most ``budget``
    checks in this call.  A resumed ``progress`` first drops the
    found vertices that became visited.  ``blocked`` vertices (s3-robust) are never
    discovered; the first steps must not hold any.  Pure: ``progress`` (from an earlier
    call) is copied, never changed.
    """
    state = start_bfs(origin, first_steps) if progress is None else progress.copy()
    father, queue, depth = state.father, state.queue, state.depth
    found = _recheck(state, visited, adjacency, blocked) if state.found else []
    used = 0
    while queue:
        if found and (ties == "first" or depth[queue[0]] > depth[found[0]]):
            break  # the nearest breadth is complete (or, first ties, a target is known)
        w = queue[0]
        free = depth[w] == 0 or (depth[w] == 1 and not count_first)  # known visited
        if not free and budget is not None and used >= budget:
            state.checks += used
            state.found = tuple(found)
            return BfsResult("incomplete", (), state, used)
        queue.popleft()
        used += 0 if free else 1
        if free or w in visited:
            _expand(state, w, adjacency, blocked)
            continue
        found.append(w)
    state.checks += used
    state.found = tuple(found)
    if found:
        return BfsResult("found", tuple(_route(father, w) for w in found), state, used)
    return BfsResult("none", (), None, used)


def continue_search(progress: BfsProgress, visited: Container[Vertex],
                    adjacency: Mapping[Vertex, Sequence[Vertex]], *, budget: int,
                    ties: str = "random", count_first: bool = False,
                    blocked: Container[Vertex] = ()) -> tuple[BfsProgress | None, int]:
    """§3.2 "in the movement step it will continue its calculation until the next loop k+1":
    ``budget`` more checks of an unfinished search over the same explored map.  Returns the
    search to resume next loop (finished or not; its found vertices are re-checked then), or
    None when no unvisited vertex is reachable (next loop searches afresh on the new map), and
    the checks used."""
    res = bfs_route(progress.origin, progress.first, visited, adjacency, budget=budget,
                    progress=progress, ties=ties, count_first=count_first, blocked=blocked)
    return res.progress, res.checks
