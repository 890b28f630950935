"""A run as a movie: every loop's positions, branches and motions, read from a trace.

:func:`movie_from_trace` reads the loop records of a trace (the dicts of a ``.jsonl`` file, or
:func:`movie_from_result` for a run in memory) *defensively*: a missing member is read as
empty, and a branch name this module does not know is drawn as ``"other"``.  The motion of
each robot inside a loop is rebuilt with :class:`trisearch.algorithm.motion.Move` from the
recorded rotation and translation times, or planned by :func:`plan_move` when the trace
records only positions (a kernel trace) (§3.3: t_c of choosing, then rotation, then a
trapezoidal translation), so :meth:`Movie.pose` gives the continuous-time position that the
routes picture, the animation and the HTML player all draw.

Example
-------
>>> from trisearch.algorithm import simulate
>>> from trisearch.maps import load_builtin
>>> m = load_builtin("paper-fig1")
>>> movie = movie_from_result(simulate(m, robots=2, situation=1, seed=1, max_loops=5), m)
>>> len(movie.loops), movie.robots
(5, 2)
"""

from __future__ import annotations

import bisect
import math
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from trisearch.algorithm.loop import RunResult
from trisearch.algorithm.motion import Move, plan_move
from trisearch.algorithm.trace import ReplayError, read_trace, trace_lines
from trisearch.grid import TriGrid, Vertex
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["BRANCH_KINDS", "KIND_LABELS", "LoopFrame", "Movie", "branch_kind",
           "movie_from_result", "movie_from_trace"]

#: Branch of eq. (1) (``trisearch.algorithm.choose.BRANCHES``) -> what the pictures draw.
BRANCH_KINDS = {"u": "explore", "umax": "explore", "v": "visited", "v_no_route": "visited",
                "route": "bfs", "stay": "wait", "route_incomplete": "wait",
                "route_blocked": "wait", "no_route": "wait", "failed": "failed"}

#: Legend text of each kind.
KIND_LABELS = {"explore": "to an unvisited vertex (V_u / V_umax)",
               "visited": "to a visited vertex (V_v)", "bfs": "along a BFS route (S3, §3.2)",
               "wait": "waits (stays at p_i(k))", "other": "other branch",
               "step": "a step (the trace records no branch)",
               "failed": "failed (a broken robot: trisearch.algorithm.faults)"}


def branch_kind(name: object) -> str:
    """The drawn kind of a branch name; unknown names (a newer engine) are ``"other"``, and
    a step whose trace records no branch (a kernel trace) is a plain ``"step"``."""
    if name in ("", None):
        return "step"
    return BRANCH_KINDS.get(str(name), "other")


@dataclass(frozen=True)
class LoopFrame:
    """One loop k: where the robots are, what they chose, how they move."""

    loop: int
    start_time: float  # seconds since the search began
    duration: float
    positions: tuple[Vertex, ...]
    choices: tuple[Vertex, ...]
    kinds: tuple[str, ...]
    branches: tuple[str, ...]
    moves: tuple[Move, ...]
    detections: tuple[tuple[int, int], ...] = ()


@dataclass
class Movie:
    """A whole run, loop by loop, with what is needed to draw it."""

    map_name: str
    algorithm: str
    robots: int
    situation: int
    seed: int | None
    params: Params
    grid: TriGrid
    loops: list[LoopFrame]
    targets: tuple[tuple[float, float], ...]
    found: list[dict[str, Any]] = field(default_factory=list)
    accessible: tuple[Vertex, ...] = ()
    final_positions: tuple[Vertex, ...] = ()

    @property
    def total_time(self) -> float:
        """Seconds from the start to the end of the last loop."""
        if not self.loops:
            return 0.0
        last = self.loops[-1]
        return last.start_time + last.duration

    def loop_at(self, t: float) -> int:
        """Index of the loop running at time ``t`` (clamped to the run)."""
        starts = [f.start_time for f in self.loops]
        return max(0, min(bisect.bisect_right(starts, t) - 1, len(self.loops) - 1))

    def pose(self, robot: int, loop: int, t: float) -> tuple[float, float, float]:
        """(x, y, heading) of ``robot`` ``t`` seconds into ``loop`` (§3.3 timeline)."""
        if not self.loops:
            x, y = self.grid.point(self.final_positions[robot])
            return (x, y, 0.0)
        frame = self.loops[loop]
        move = frame.moves[robot]
        return move.pose(t - self.params.t_c) if t > self.params.t_c else (
            move.start[0], move.start[1], move.heading0)

    def poses_at(self, t: float) -> list[tuple[float, float, float]]:
        """Every robot's (x, y, heading) at time ``t`` since the start."""
        k = self.loop_at(t)
        local = t - self.loops[k].start_time if self.loops else 0.0
        return [self.pose(i, k, local) for i in range(self.robots)]

    def first_visits(self) -> dict[Vertex, int]:
        """Vertex -> the first loop at whose start a robot stood on it."""
        out: dict[Vertex, int] = {}
        for f in self.loops:
            for v in f.positions:
                out.setdefault(v, f.loop)
        for v in self.final_positions:
            out.setdefault(v, len(self.loops))
        return out


def _vertex(v: object) -> Vertex:
    a, b = v  # type: ignore[misc]
    return (int(a), int(b))


def _moves(grid: TriGrid, params: Params, positions: Sequence[Vertex],
           ends: Sequence[Vertex], times: Sequence[Sequence[float]],
           headings: list[float]) -> tuple[Move, ...]:
    """The §3.3 moves of one loop, headings carried over from the loop before; a trace
    without motion times (a kernel trace) gets them from :func:`plan_move`."""
    out = []
    for i, (p, q) in enumerate(zip(positions, ends, strict=True)):
        (x0, y0), (x1, y1) = grid.point(p), grid.point(q)
        h0 = headings[i]
        if i < len(times):
            t_rot, t_trans = float(times[i][0]), float(times[i][1])
        else:
            planned = plan_move((x0, y0), (x1, y1), h0, params)
            t_rot, t_trans = planned.t_rot, planned.t_trans
        if p == q:
            t_rot = t_trans = 0.0
        h1 = math.atan2(y1 - y0, x1 - x0) if (p != q and t_rot > 0) else h0
        out.append(Move((x0, y0), (x1, y1), h0, h1, t_rot, t_trans, params.omega_max,
                        params.alpha_max, params.v_max, params.acc_max))
        headings[i] = h1
    return tuple(out)


def _choices(items: Sequence[dict[str, Any]], n: int) -> tuple[Vertex, ...] | None:
    """p(k+1) of loop record ``n``: recorded, else the next record's positions."""
    d = items[n]
    if d.get("stop") is not None:
        return None
    if d.get("choices"):
        return tuple(_vertex(v) for v in d["choices"])
    if n + 1 < len(items) and items[n + 1].get("positions"):
        return tuple(_vertex(v) for v in items[n + 1]["positions"])
    return None


def _frames(items: Sequence[dict[str, Any]], grid: TriGrid, params: Params,
            robots: int) -> tuple[list[LoopFrame], tuple[Vertex, ...]]:
    frames: list[LoopFrame] = []
    headings = [0.0] * robots
    clock = 0.0
    last: tuple[Vertex, ...] = ()
    for n, d in enumerate(items):
        pos = tuple(_vertex(v) for v in d.get("positions", ()))
        last = pos
        choices = _choices(items, n)
        if choices is None or len(choices) != len(pos):
            break
        branches = tuple(str(b) for b in d.get("branches") or ()) or ("",) * len(pos)
        kinds = tuple("failed" if b == "failed" else "wait" if c == p else branch_kind(b)
                      for p, c, b in zip(pos, choices, branches, strict=False))
        moves = _moves(grid, params, pos, choices, d.get("moves") or (), headings)
        duration = float(d.get("duration", params.t_c + max((m.duration for m in moves),
                                                             default=0.0)))
        frames.append(LoopFrame(int(d.get("loop", len(frames))), clock, duration, pos,
                                choices, kinds, branches, moves,
                                tuple((int(a), int(b)) for a, b in d.get("detections") or ())))
        clock += duration
        last = choices
    return frames, last


def movie_from_trace(trace: Iterable[Any], search_map: SearchMap, *,
                     accessible: Iterable[Vertex] = (), source: str | None = None) -> Movie:
    """A :class:`Movie` from a trace (path, JSON lines or dicts) and its map.

    Every member drawn is checked first (:func:`trisearch.io.check_drawn_trace`): a trace
    that was never re-run (``replay --no-check``) is refused with one line naming the line
    and member, never drawn into a traceback.  ``source`` names the trace in that line."""
    from trisearch.io import check_drawn_trace, shown_path

    items = read_trace(trace)  # type: ignore[arg-type]
    if source is None:
        source = shown_path(trace) if isinstance(trace, (str, os.PathLike)) else "trace"
    check_drawn_trace(items, source=source, error=ReplayError)
    header = items[0]
    params = Params.from_mapping(header["params"], source="trace header")
    grid = _grid(search_map, params)
    robots = int(header.get("robots", len(header.get("starts", ()))))
    loops = [d for d in items[1:] if d.get("type") == "loop"]
    results = [d for d in items[1:] if d.get("type") == "result"]
    frames, final = _frames(loops, grid, params, robots)
    summary = results[-1] if results else {}
    found = [f for f in summary.get("targets_found") or [] if isinstance(f, dict)]
    variant = header.get("variant") or {}
    return Movie(str(header.get("map", search_map.name)), str(variant.get("name", "?")),
                 robots, int(header.get("situation", 1)), header.get("seed"), params, grid,
                 frames, tuple(tuple(t) for t in search_map.targets), found,
                 tuple(accessible), final)  # type: ignore[arg-type]


def movie_from_result(result: RunResult, search_map: SearchMap, *,
                      accessible: Iterable[Vertex] = ()) -> Movie:
    """A :class:`Movie` of a run in memory (through its trace, so both read the same)."""
    return movie_from_trace(trace_lines(result), search_map, accessible=accessible)


def _grid(search_map: SearchMap, params: Params) -> TriGrid:
    return search_map.grid(params.a)
