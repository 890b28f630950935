"""The boundary of what any search can do when robots stop where they stand (faults.py, "stay").

A robot that stays is a static obstacle for ever: its vertex can be stood on by nobody else.
If the stopped robots' vertices S cut V_a, so that some part of V_a - S holds no working robot,
no algorithm can visit that part; in situation I a target detectable only from S or from such a
part can never be found.  Completeness is then *not promised* (trisearch.verdict), whatever the
variant: :func:`stop_cut` finds and names the cut, :func:`judge_completeness` turns a run's
completeness check into a verdict.

What is promised is the rest: with V_a - S connected (every working robot in it, trivially) and,
in situation I, every target detectable from a vertex of V_a - S, variant ``s3-robust``
(algorithm/robust.py) must be complete (properties/test_robust.py).

Example
-------
>>> from trisearch.algorithm.faults import Faults, RobotFailure
>>> from trisearch.algorithm.loop import simulate
>>> from trisearch.algorithm.world import World
>>> from trisearch.maps import load_builtin
>>> from trisearch.params import Params
>>> w = World.build(load_builtin("corridor"), Params(), robots=2)
>>> stop_cut(w, simulate(None, world=w, robots=2, algorithm="s3-robust", max_loops=50)) is None
True
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx

from trisearch.algorithm.loop import RunResult
from trisearch.algorithm.world import World
from trisearch.grid import Vertex
from trisearch.maps.model import SearchMap
from trisearch.verdict import Broken, Outcome, judge
from trisearch.verify.checks import check_completeness

__all__ = ["StopCut", "judge_completeness", "stop_cut"]


@dataclass(frozen=True)
class StopCut:
    """Stopped robots' vertices that keep part of V_a (or of the targets) from every working
    robot."""

    stopped: tuple[Vertex, ...]  # the vertices of the robots that stay (S)
    parts: int  # connected parts of V_a - S
    behind: frozenset[Vertex]  # vertices of V_a - S in parts with no working robot
    targets: tuple[int, ...]  # situation I: targets not detectable from the working parts

    def text(self) -> str:
        """One line naming the cut."""
        s = ", ".join(str(v) for v in self.stopped)
        out = (f"robots stopped at {s} split V_a into {self.parts} part(s); "
               f"{len(self.behind)} vertex(es) lie where no working robot is")
        if self.behind:
            out += f" (e.g. {min(self.behind)})"
        if self.targets:
            out += f"; target(s) {list(self.targets)} detectable from no working part"
        return out

    def broken(self) -> Broken:
        """The cut as the broken condition of a *not promised* verdict."""
        return Broken(id="stop cut", name=self.text(),
                      measured=len(self.behind) + len(self.targets), required=0,
                      unit="vertices and targets out of reach")


def stop_cut(world: World, result: RunResult) -> StopCut | None:
    """The cut the robots that stay make at the end of ``result`` (a reference RunResult or
    a KernelResult), or None when V_a - S is connected and (situation I) every target is
    detectable from it: then completeness is promised (for s3-robust).  A run with no working
    robot has no cut (nothing is claimed)."""
    report = result.fault_report or {}
    down = {int(i): mode for i, _k, mode in report.get("failed", ())}
    paths = result.paths() if callable(result.paths) else result.paths  # kernel: a method
    stopped = {paths[i][-1] for i, mode in down.items() if mode == "stay"}
    working = {paths[i][-1] for i in range(result.robots) if i not in down}
    if not stopped or not working:
        return None
    graph = nx.Graph()
    graph.add_nodes_from(v for v in world.V_a if v not in stopped)
    graph.add_edges_from((v, w) for v in graph for w in world.adjacency[v] if w not in stopped)
    parts = list(nx.connected_components(graph))
    reach = set().union(*(p for p in parts if p & working))
    behind = frozenset(graph.nodes - reach)
    unseen: tuple[int, ...] = ()
    if result.situation == 1:
        seen = {t for v in reach for t in world.detects[v]}
        unseen = tuple(t for t in range(len(world.targets)) if t not in seen)
    if len(parts) <= 1 and not unseen:
        return None
    return StopCut(tuple(sorted(stopped)), len(parts), behind, unseen)


def judge_completeness(search_map: SearchMap, world: World, result: RunResult) -> Outcome:
    """Completeness (verify.checks.check_completeness) of a run with robots that stay, as a
    verdict: *holds*, *not promised* (a :class:`StopCut`, named) or *fails*."""
    cut = stop_cut(world, result)
    return judge(check_completeness(search_map, result),
                 broken=[cut.broken()] if cut is not None else [])
