"""The records and results of a run of §3.1: one :class:`LoopRecord` per loop k, the
:class:`RunResult` of a search and its JSON summary (``trisearch run --json``), shared by the
reference engine (loop.py) and, through :func:`run_summary`, the compiled kernel.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from trisearch.algorithm.clearance import Clearance
from trisearch.algorithm.faults import NO_FAULTS, Faults
from trisearch.algorithm.motion import Move
from trisearch.algorithm.variants import Variant
from trisearch.algorithm.world import World
from trisearch.grid import TriGrid, Vertex
from trisearch.params import Params

__all__ = ["STOP_REASONS", "LoopRecord", "RunResult", "default_max_loops", "run_summary"]

STOP_REASONS = {
    "targets": "all targets found (eq. (2))",
    "explored": "explored map complete, stop signal broadcast (eq. (3))",
    "undetectable": "every accessible vertex visited but some targets never detected",
    "max_loops": "loop cap reached",
    "failed": "every robot has failed",
    "deadlock": "no working robot can ever move again (a fixed point of the loop, with faults)",
}


def default_max_loops(world: World, robots: int) -> int:
    """The safety cap: 100 |V_a| loops (at least 1000)."""
    return max(1000, 100 * len(world.V_a))


@dataclass(frozen=True)
class LoopRecord:
    """Everything that happened in loop k (one line of a trace)."""

    loop: int
    positions: tuple[Vertex, ...]  # p_i(k)
    flags: tuple[bool, ...]  # f_i(k)
    order: tuple[int, ...]  # choosing order
    comm: tuple[tuple[int, ...], ...]  # N_c,i(k)
    learnt: tuple[int, ...]  # vertices learnt from shared maps (step 3)
    detections: tuple[tuple[int, int], ...]  # (robot, target) first detected this loop
    stop: str | None = None  # a key of STOP_REASONS when the search stops in this loop
    choices: tuple[Vertex, ...] = ()  # p_i(k+1), empty when stopped
    supports: tuple[tuple[Vertex, ...], ...] = ()
    branches: tuple[str, ...] = ()
    routes: tuple[tuple[Vertex, ...], ...] = ()  # V_r after the step
    checks: tuple[int, ...] = ()  # BFS checks in the choose phase (t_c - t_p)
    moves: tuple[Move, ...] = ()
    duration: float = 0.0
    failed: tuple[tuple[int, str], ...] = ()  # (robot, mode) of every failed robot (faults.py)
    lost: int = 0  # ad-hoc messages lost in this loop (faults.py)
    move_checks: tuple[int, ...] = ()  # BFS checks in the movement phase (§3.2)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (vertices as [i, j] lists)."""
        d: dict[str, Any] = {
            "type": "loop", "loop": self.loop,
            "positions": [list(p) for p in self.positions],
            "flags": [int(f) for f in self.flags],
            "order": list(self.order),
            "comm": [list(c) for c in self.comm],
            "learnt": list(self.learnt),
            "detections": [list(d) for d in self.detections],
            "stop": self.stop,
        }
        if self.failed:
            d["failed"] = [[i, mode] for i, mode in self.failed]
        if self.lost:
            d["lost"] = self.lost
        if self.stop is None:
            d.update({
                "choices": [list(p) for p in self.choices],
                "supports": [[list(v) for v in s] for s in self.supports],
                "branches": list(self.branches),
                "routes": [[list(v) for v in r] for r in self.routes],
                "checks": list(self.checks),
                "moves": [[round(m.t_rot, 9), round(m.t_trans, 9)] for m in self.moves],
                "duration": round(self.duration, 9),
            })
            if any(self.move_checks):
                d["move_checks"] = list(self.move_checks)
        return d


@dataclass
class RunResult:
    """Outcome of one run (``summary()`` is the JSON of ``trisearch run --json``)."""

    algorithm: str
    situation: int
    robots: int
    seed: int | None
    map_name: str
    loops: int
    search_time: float
    terminated: bool
    reason: str
    targets_total: int
    targets_found: list[dict[str, Any]]
    visited: int
    V_a: int
    collisions: dict[str, int]
    distances: list[float]
    starts: list[Vertex]
    starts_generated: bool
    paths: list[list[Vertex]]
    records: list[LoopRecord]
    grid: TriGrid
    params: Params
    variant: Variant
    max_loops: int
    map_source: str = ""
    clearance: Clearance | None = None
    faults: Faults = NO_FAULTS
    fault_report: dict[str, Any] | None = None  # failures and lost messages, when faults are on

    @property
    def visited_fraction(self) -> float:
        """Fraction of V_a stood on by some robot."""
        return self.visited / self.V_a if self.V_a else 0.0

    def summary(self) -> dict[str, Any]:
        """A JSON-ready summary (no per-loop data): :func:`run_summary`."""
        return run_summary(self)

    def position_at(self, robot: int, loop: int, t: float) -> tuple[float, float, float]:
        """(x, y, heading) of ``robot`` at ``t`` seconds into ``loop`` (§3.3 timeline)."""
        if not 0 <= loop < self.loops:
            raise ValueError(f"loop must be in [0, {self.loops}), got {loop}")
        rec = self.records[loop]
        move = rec.moves[robot]
        if t <= self.params.t_c:
            return (move.start[0], move.start[1], move.heading0)
        return move.pose(t - self.params.t_c)


def run_summary(r: Any) -> dict[str, Any]:
    """The JSON of ``trisearch run --json`` for a run of either engine (a :class:`RunResult`
    or a ``trisearch.kernel.KernelResult``, which has the same attribute names)."""
    out = {
        "map": r.map_name, "algorithm": r.algorithm, "situation": r.situation,
        "robots": r.robots, "seed": r.seed,
        "terminated": r.terminated, "reason": r.reason,
        "loops": r.loops, "search_time_s": round(r.search_time, 6),
        "targets_total": r.targets_total, "targets_found": r.targets_found,
        "visited_vertices": r.visited, "accessible_vertices": r.V_a,
        "visited_fraction": round(r.visited_fraction, 6),
        "collisions": r.collisions,
        "clearance": r.clearance.to_dict() if r.clearance else None,
        "distance_per_robot_m": [round(d, 6) for d in r.distances],
        "starts": [list(s) for s in r.starts],
        "starts_generated": r.starts_generated,
    }
    report = getattr(r, "fault_report", None)
    if report is not None:
        out["faults"] = report
    return out
