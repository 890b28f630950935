"""§3.1: one synchronous loop of all robots (steps 1-7), the engine, and ``simulate``.

One loop k (Figures 2 and 3):

1. every robot sends p_i(k) and f_i(k) to its communication neighbours N_c,i(k) (within r_c);
   received positions are recorded as visited; the choosing order is fixed (priority.py).
2. every robot detects the targets within r_st of p_i(k); found targets are broadcast.
   Situation I: if |T_ki| = |T| (eq. (2)) the search stops (all robots know: broadcast).
3. explored maps are exchanged with communication neighbours (one hop, synchronous).
   Situation II: a robot whose explored map has no unvisited accessible vertex (eq. (3))
   broadcasts a stop signal and the search stops.
4. in choosing order, each robot removes from its sensing neighbours the blocked ones (no
   accessible edge), those occupied now by robots it senses (within r_so) and those chosen by
   higher-priority communication neighbours, giving N_s,i(k);
5. it chooses p_i(k+1) by eq. (1) (choose.py) and
6. sends the choice to its communication neighbours.
7. all robots move at once (motion.py); the loop lasts t_c + the slowest move.  A robot whose
   search ran over the choose phase's budget stays and goes on searching during the movement
   phase (§3.2, ``Params.move_checks``; not in variant ``s3-choose-budget``).

Collision rule (it relies on Ass. 2.5 and 2.7; ``trisearch run`` warns when they fail): a robot
never enters a vertex occupied at the start of the loop (by step 4),
so neither swaps along an edge nor "follow" moves into a vertex being left can happen: the
occupant may not have chosen yet, and with unequal rotation times a follower could reach the
vertex before the leader is clear of it.  Two robots whose choices could coincide are at
most 2a apart, hence communication neighbours by Ass. 2.7 (r_c >= 2a + e), so the later one
always sees the earlier one's choice.

Stopping also happens, honestly reported as not terminated, when the loop cap is reached, or
in situation I when a robot's explored map is complete (every vertex of V_a visited) but some
targets were never detected (they are not within r_st of any accessible vertex).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from trisearch.algorithm.bfs import BfsProgress, continue_search
from trisearch.algorithm.checks import discrete_collisions
from trisearch.algorithm.choose import Choice, ChoiceView, choose, sensing_neighbours
from trisearch.algorithm.clearance import Clearance, clearance
from trisearch.algorithm.communication import (
    broadcast_targets,
    communication_neighbours,
    sensed_robots,
    share_maps,
)
from trisearch.algorithm.faults import NO_FAULTS, Faults
from trisearch.algorithm.knowledge import Knowledge
from trisearch.algorithm.motion import edge_vectors, loop_duration, plan_edge_move
from trisearch.algorithm.priority import choosing_order
from trisearch.algorithm.result import (
    STOP_REASONS,
    LoopRecord,
    RunResult,
    default_max_loops,
    run_summary,
)
from trisearch.algorithm.robust import note_silence, share_blocked, silent_vertices
from trisearch.algorithm.stop import stop_rule_2, stop_rule_3
from trisearch.algorithm.variants import Variant, get_variant
from trisearch.algorithm.world import World, resolve_starts
from trisearch.draws import check_seed, draw_index
from trisearch.errors import InputError
from trisearch.grid import NEIGHBOUR_OFFSETS, Vertex
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["Engine", "LoopRecord", "RobotState", "RunResult", "default_max_loops", "run_summary",
           "simulate"]

Chooser = Callable[[int, int, Choice], int]  # (loop, robot, choice) -> option index


@dataclass
class RobotState:
    """One robot: where it is, its flag f_i, route V_r, search in progress and knowledge."""

    index: int
    position: Vertex
    knowledge: Knowledge
    heading: float = 0.0
    flag: bool = False
    route: tuple[Vertex, ...] = ()
    progress: BfsProgress | None = None
    path: list[Vertex] = field(default_factory=list)
    distance: float = 0.0
    silent: dict[Vertex, int] = field(default_factory=dict)  # s3-robust: loops silent in a row
    waited: int = 0  # s3-robust: loops waited on the route in a row (robust.py)


class Engine:
    """The synchronous multi-robot loop (§3.1), one :meth:`step` per loop k.

    Parameters
    ----------
    world : World
        The precomputed true geometry.
    robots : int
        Number of robots m; robot i starts at ``world.starts[i]`` unless ``starts`` is given.
    situation : 1 or 2
        I: the number of targets is known (stop rule eq. (2)); II: unknown (eq. (3)).
    variant : str or Variant
        ``s1``, ``s2``, ``s3`` (default, the paper's), or a variant of variants.py.
    seed : int
        The run's randomness: robot i's choice in loop k with n > 1 options is option
        ``draw_index(seed, k, i, n)`` of :mod:`trisearch.draws` (one draw per robot and loop,
        independent of the choosing order and of the other robots).
    faults : Faults, optional
        Robot failures and lost messages (:mod:`trisearch.algorithm.faults`); none by default.
    """

    def __init__(self, world: World, *, robots: int = 3, situation: int = 1,
                 variant: str | Variant = "s3", starts: Sequence[Vertex] | None = None,
                 max_loops: int | None = None, seed: int = 0,
                 faults: Faults | None = None) -> None:
        starts = resolve_starts(world, robots, situation, starts)
        self.faults = NO_FAULTS if faults is None else faults
        self.faults.check_robots(len(starts))
        self.down: dict[int, str] = {}  # failed robot -> mode (faults.py)
        self.failed_at: dict[int, int] = {}  # failed robot -> loop of failure
        self.lost = 0
        self._signature: tuple | None = None
        self._fixed = False  # the last loop was a fixed point (only checked with faults)
        self._pending = False  # s3-robust: a silence or a wait is being counted (robust.py)
        self.world = world
        self.variant = get_variant(variant)
        self.situation = situation
        self.seed = check_seed(seed)
        self.max_loops = default_max_loops(world, robots) if max_loops is None else max_loops
        adj = world.adjacency
        self._edges = edge_vectors(world.grid)
        self.robots = [RobotState(i, s, Knowledge.at(s, adj), path=[s])
                       for i, s in enumerate(starts)]
        self.loop = 0
        self.time = 0.0
        self.finished = False
        self.stop: str | None = None
        self.records: list[LoopRecord] = []
        self.found: dict[int, tuple[int, int, Vertex]] = {}  # target -> (loop, robot, vertex)

    # -- sampling ---------------------------------------------------------------------------
    def sample(self, loop: int, robot: int, choice: Choice) -> int:
        """Draw the option of eq. (1) robot ``robot`` takes in ``loop`` (trisearch.draws)."""
        return draw_index(self.seed, loop, robot, len(choice.support))

    # -- one loop ---------------------------------------------------------------------------
    def step(self, chooser: Chooser | None = None) -> LoopRecord:
        """Run loop k (§3.1 steps 1-7) and return its record."""
        if self.finished:
            raise RuntimeError("the search has already stopped")
        world, params = self.world, self.world.params
        adj = world.adjacency
        k = self.loop
        rob = self.robots
        m = len(rob)
        self._fail(k)
        working = [i for i in range(m) if i not in self.down]
        P = [r.position for r in rob]
        xy = [world.xy[p] for p in P]
        flags = [r.flag for r in rob]
        know = [r.knowledge for r in rob]

        # step 1: positions and flags to communication neighbours; choosing order
        comm, sensed = self._links(working, xy)
        heard = self._received(k, "position", comm)
        for i in working:
            for j in heard[i]:
                know[i].visit(P[j], adj)
        grew = self._silence(working, P, sensed, heard) if self.variant.robust else []
        sub = choosing_order([flags[i] for i in working], [xy[i] for i in working],
                             scale=params.a)
        order = [working[n] for n in sub]

        # step 2: detect targets within r_st; broadcast
        detections = []
        new: set[int] = set()
        for i in working:
            for t in world.detects[P[i]]:
                if t not in self.found and t not in new:
                    new.add(t)
                    detections.append((i, t))
                    self.found[t] = (k, i, P[i])
        broadcast_targets(know, new)
        stop = None
        if not working:
            stop = "failed"
        elif self.situation == 1 and any(stop_rule_2(know[i], len(world.targets))
                                         for i in working):
            stop = "targets"

        # step 3: share explored maps; situation II stop signal
        learnt = [0] * m
        if stop is None:
            mapped = self._received(k, "map", comm)
            learnt = share_maps(know, mapped, adj)
            if self.variant.robust:
                self._replan(grew, share_blocked(know, mapped, adj))
            complete = [stop_rule_3(know[i]) for i in working]
            if self.situation == 2 and any(complete):
                stop = "explored"
            elif self.situation == 1 and any(complete):
                stop = "undetectable"
        if stop is None and self._fixed:
            stop = "deadlock"
        if stop is None and k >= self.max_loops:
            stop = "max_loops"
        base = dict(loop=k, positions=tuple(P), flags=tuple(flags), order=tuple(order),
                    comm=tuple(tuple(c) for c in comm), learnt=tuple(learnt),
                    detections=tuple(detections),
                    failed=tuple(sorted(self.down.items())))
        if stop is not None:
            self.finished = True
            self.stop = stop
            rec = LoopRecord(stop=stop, lost=self._lost_now(), **base)
            self.records.append(rec)
            return rec

        chosen, choices = self._choose(k, order, P, comm, heard, sensed, chooser)
        return self._move(chosen, choices, xy, base)

    def _fail(self, k: int) -> None:
        """Robots failing at the start of loop k (faults.py) join ``self.down``."""
        if not self.faults.active:
            return
        for i in range(len(self.robots)):
            if i not in self.down:
                mode = self.faults.failing(self.seed, k, i)
                if mode is not None:
                    self.down[i] = mode
                    self.failed_at[i] = k

    def _silence(self, working: list[int], P: list[Vertex], sensed: list[list[int]],
                 heard: list[list[int]]) -> list[bool]:
        """s3-robust rule 1 (robust.py), step 1: count the loops each sensed obstacle has been
        silent; a vertex silent for L loops is blocked.  Whose blocked set grew."""
        L, adj = self.variant.silent_loops, self.world.adjacency
        grew = [False] * len(self.robots)
        self._pending = False
        for i in working:
            r = self.robots[i]
            r.silent = note_silence(r.silent, silent_vertices(P, sensed[i], heard[i]),
                                    r.knowledge.blocked)
            self._pending = self._pending or bool(r.silent)
            for v, n in r.silent.items():
                if n >= L:
                    grew[i] = r.knowledge.block(v, adj) or grew[i]
        return grew

    def _replan(self, *grown: list[bool]) -> None:
        """s3-robust: a robot whose blocked set grew forgets its route and search."""
        for i, r in enumerate(self.robots):
            if any(g[i] for g in grown if g):
                r.route, r.progress, r.waited = (), None, 0

    def _links(self, working: list[int], xy: list) -> tuple[list[list[int]], list[list[int]]]:
        """N_c,i(k) among working robots, and the robots each working robot senses (working
        ones and failed ones that stay as obstacles); failed robots have neither."""
        m = len(self.robots)
        if len(working) == m:
            return communication_neighbours(xy, self.world.params.r_c), \
                sensed_robots(xy, self.world.params.r_so)
        comm: list[list[int]] = [[] for _ in range(m)]
        sensed: list[list[int]] = [[] for _ in range(m)]
        sub = communication_neighbours([xy[i] for i in working], self.world.params.r_c)
        for n, i in enumerate(working):
            comm[i] = [working[j] for j in sub[n]]
        present = [i for i in range(m) if self.down.get(i) != "vanish"]
        seen = sensed_robots([xy[i] for i in present], self.world.params.r_so)
        for n, i in enumerate(present):
            if i not in self.down:
                sensed[i] = [present[j] for j in seen[n]]
        return comm, sensed

    def _received(self, k: int, kind: str, comm: list[list[int]]) -> list[list[int]]:
        """The neighbours whose ``kind`` message reached each robot (all, without loss)."""
        if self.faults.message_loss <= 0:
            return comm
        got = self.faults.received(self.seed, k, kind, comm)
        self.lost += sum(len(a) - len(b) for a, b in zip(comm, got, strict=True))
        return got

    def _lost_now(self) -> int:
        """Messages lost since the last call (this loop's count)."""
        n, self.lost = self.lost, 0
        return n

    def _choose(self, k: int, order: list[int], P: list[Vertex], comm: list[list[int]],
                heard: list[list[int]], sensed: list[list[int]], chooser: Chooser | None
                ) -> tuple[dict[int, Vertex], list[Choice | None]]:
        """Steps 4-6 in choosing order: N_s,i(k), eq. (1), the choice sent to neighbours."""
        world, params, variant = self.world, self.world.params, self.variant
        adj = world.adjacency
        rob = self.robots
        pick = chooser or self.sample
        told = self._received(k, "choice", comm)
        chosen: dict[int, Vertex] = {}
        choices: list[Choice | None] = [None] * len(rob)
        for i in order:
            r = rob[i]
            occupied = {P[j] for j in sensed[i]}
            if variant.ordered:
                taken = {chosen[j] for j in told[i] if j in chosen}
                points = self._repulsion_points(i, P, comm, heard, told, chosen)
            else:
                taken = set()
                points = tuple(P[j] for j in heard[i])
            blocked = r.knowledge.blocked
            if blocked:  # s3-robust: left out of N_s like a blocked sensing neighbour
                occupied |= blocked
            free = sensing_neighbours(P[i], adj, occupied, taken)
            view = ChoiceView(position=P[i], free=free, visited=r.knowledge.visited,
                              adjacency=adj, repulsion_points=points, flag=r.flag,
                              route=r.route, progress=r.progress,
                              budget=params.bfs_budget, blocked=blocked, waited=r.waited)
            c = choose(view, variant)
            n = pick(k, i, c)
            if not 0 <= n < len(c.support):
                raise RuntimeError(f"loop {k} robot {i}: chooser returned option {n} of "
                                   f"{len(c.support)}")
            v, route = c.outcome(n)
            chosen[i] = v
            choices[i] = c
            r.flag, r.route, r.progress = c.flag, route, c.progress
            r.waited = r.waited + 1 if c.branch == "route_blocked" else 0
            if c.branch == "route_blocked" and variant.robust:
                self._pending = True
        for i in self.down:
            chosen[i] = P[i]
        return chosen, choices

    def _repulsion_points(self, i: int, P: list[Vertex], comm: list[list[int]],
                          heard: list[list[int]], told: list[list[int]],
                          chosen: dict[int, Vertex]) -> tuple[Vertex, ...]:
        """Where robot i believes its communication neighbours will be: the choice a
        neighbour sent, else its position (when that message arrived)."""
        if heard is comm and told is comm:
            return tuple(chosen.get(j, P[j]) for j in comm[i])
        out = []
        for j in comm[i]:
            if j in chosen and j in told[i]:
                out.append(chosen[j])
            elif j in heard[i]:
                out.append(P[j])
        return tuple(out)

    def _move(self, chosen: dict[int, Vertex], choices: list[Choice | None], xy: list,
              base: dict[str, Any]) -> LoopRecord:
        """Step 7: all robots move at once (failed ones stand still); the loop's record."""
        world, params, adj = self.world, self.world.params, self.world.adjacency
        rob = self.robots
        m = len(rob)
        moves = [plan_edge_move(xy[i], world.xy[chosen[i]], self._step(P, chosen[i]),
                                rob[i].heading, params)
                 for i, P in enumerate(r.position for r in rob)]
        duration = loop_duration(moves, params.t_c)
        move_checks = self._search_on(choices, max((mv.duration for mv in moves), default=0.0))
        for i in range(m):
            r = rob[i]
            r.heading = moves[i].heading1
            if chosen[i] != r.position:
                r.distance += moves[i].length
                r.position = chosen[i]
                r.knowledge.visit(r.position, adj)
            r.path.append(r.position)
        self.time += duration
        self.loop += 1
        rec = LoopRecord(
            choices=tuple(chosen[i] for i in range(m)),
            supports=tuple(c.support if c is not None else () for c in choices),
            branches=tuple(c.branch if c is not None else "failed" for c in choices),
            routes=tuple(r.route for r in rob),
            checks=tuple(c.checks if c is not None else 0 for c in choices),
            moves=tuple(moves), duration=duration, lost=self._lost_now(),
            move_checks=move_checks, **base)
        self.records.append(rec)
        self._check_fixed_point(rec)
        return rec

    def _step(self, u: Vertex, v: Vertex) -> tuple[float, float] | None:
        """The world vector of the grid edge u -> v (motion.edge_vectors), None when u = v."""
        if u == v:
            return None
        return self._edges[NEIGHBOUR_OFFSETS.index((v[0] - u[0], v[1] - u[1]))]

    def _search_on(self, choices: list[Choice | None], move_time: float) -> tuple[int, ...]:
        """§3.2 "in the movement step it will continue its calculation until the next loop
        k+1": every robot whose search was unfinished at t_c - t_p (branch
        ``route_incomplete``; it stays) checks ``Params.move_checks(move_time)`` more vertices
        over the map it has now; the checks each robot did."""
        extra = self.world.params.move_checks(move_time) if self.variant.move_search else 0
        done = [0] * len(self.robots)
        if extra <= 0:
            return tuple(done)
        for i, c in enumerate(choices):
            r = self.robots[i]
            if c is None or c.branch != "route_incomplete" or r.progress is None:
                continue
            r.progress, done[i] = continue_search(r.progress, r.knowledge.visited,
                                                  self.world.adjacency, budget=extra,
                                                  ties=self.variant.ties,
                                                  count_first=self.variant.breadth_one_checks,
                                                  blocked=r.knowledge.blocked)
        return tuple(done)

    def _check_fixed_point(self, rec: LoopRecord) -> None:
        """With faults only: the loop is a *fixed point* when the whole state (positions,
        flags, routes, BFS progress, explored maps and known targets, which only grow) is the
        state after the loop before, every working robot's choice was forced (one option) and
        nothing random is left (no fail rate, no message loss, no failure to come).  The next
        loop is then this one again, forever; the search stops as ``deadlock`` instead of
        running to the loop cap (a run without faults never does this: the kernel has no
        such rule)."""
        f = self.faults
        if not f.active or f.fail_rate > 0 or f.message_loss > 0 \
                or any(x.loop > rec.loop for x in f.failures):
            return
        sig = tuple((r.position, r.flag, r.route, len(r.knowledge.visited),
                     len(r.knowledge.targets), _progress_key(r.progress)) for r in self.robots)
        forced = all(len(s) <= 1 for s in rec.supports)
        # s3-robust: a silence or a wait being counted will change the state within L loops
        self._fixed = forced and sig == self._signature and not self._pending
        self._signature = sig

    def run(self, chooser: Chooser | None = None) -> RunResult:
        """Step until the search stops (or the loop cap), then summarise."""
        while not self.finished:
            self.step(chooser)
        return self.result()

    # -- summary ----------------------------------------------------------------------------
    def clearance(self) -> Clearance:
        """Continuous-time clearance of the loops so far (clearance.py), from the moves."""
        moved = [rec.moves for rec in self.records if rec.stop is None and rec.moves]
        m = len(self.robots)
        if not moved or m < 2:
            return clearance(np.zeros((0, m, 2)), np.zeros((0, m, 2)), self.world.params)
        starts = np.array([[mv.start for mv in ms] for ms in moved])
        ends = np.array([[mv.end for mv in ms] for ms in moved])
        t_rot = np.array([[mv.t_rot for mv in ms] for ms in moved])
        t_trans = np.array([[mv.t_trans for mv in ms] for ms in moved])
        present = None
        gone = self._vanished()
        if gone:  # a robot that vanishes at the start of loop k is absent from k's motion on
            present = np.array([[rec.loop < gone.get(i, rec.loop + 1) for i in range(m)]
                                for rec in self.records if rec.stop is None and rec.moves])
        return clearance(starts, ends, self.world.params, t_rot=t_rot, t_trans=t_trans,
                         present=present)

    def presence(self) -> list[list[bool]] | None:
        """``present[i][k]``: robot i stands at ``paths[i][k]`` in the world, None when no
        robot vanished.  A robot that vanishes at the start of loop k still reached
        ``paths[i][k]`` in loop k - 1 (two robots that both end loop k - 1 on one vertex
        collide before one of them vanishes): it is present at k and absent from k + 1 on."""
        gone = self._vanished()
        if not gone:
            return None
        n = len(self.robots[0].path)
        return [[k <= gone.get(i, n) for k in range(n)] for i in range(len(self.robots))]

    def _vanished(self) -> dict[int, int]:
        """Robots that vanished -> the loop at whose start they did."""
        return {i: k for i, k in self.failed_at.items() if self.down[i] == "vanish"}

    def fault_report(self) -> dict[str, Any] | None:
        """What failed and what was lost (the ``faults`` member of the summary), or None
        when the run had no faults."""
        if not self.faults.active:
            return None
        return {
            "model": self.faults.to_dict(),
            "failed": [[i, self.failed_at[i], self.down[i]] for i in sorted(self.down)],
            "working_at_end": len(self.robots) - len(self.down),
            "messages_lost": sum(rec.lost for rec in self.records),
        }

    def result(self) -> RunResult:
        """The :class:`RunResult` so far."""
        world = self.world
        paths = [list(r.path) for r in self.robots]
        visited = set().union(*paths)
        found = []
        for t in sorted(self.found):
            k, i, v = self.found[t]
            tx, ty = world.targets[t]
            vx, vy = world.xy[v]
            found.append({"target": t, "loop": k, "robot": i, "vertex": list(v),
                          "distance_m": round(float(np.hypot(tx - vx, ty - vy)), 6)})
        stop = self.stop or "running"
        clear = self.clearance()
        discrete = discrete_collisions(paths, present=self.presence())
        collisions = {"same_vertex": discrete["same_vertex"], "swap": discrete["swap"],
                      "follow": discrete["follow"], "overlap": clear.overlaps,
                      "total": discrete["total"] + clear.overlaps}
        return RunResult(
            algorithm=self.variant.name, situation=self.situation, robots=len(self.robots),
            seed=self.seed, map_name=world.map_name, loops=self.loop, search_time=self.time,
            terminated=stop in ("targets", "explored"),
            reason=STOP_REASONS.get(stop, stop), targets_total=len(world.targets),
            targets_found=found, visited=len(visited & world.V_a), V_a=len(world.V_a),
            collisions=collisions, clearance=clear,
            distances=[r.distance for r in self.robots],
            starts=[r.path[0] for r in self.robots], starts_generated=world.starts_generated,
            paths=paths, records=list(self.records), grid=world.grid, params=world.params,
            variant=self.variant, max_loops=self.max_loops, map_source=world.map_source,
            faults=self.faults, fault_report=self.fault_report())


def _progress_key(p: BfsProgress | None) -> tuple | None:
    """What identifies a BFS in progress from one loop to the next (its check count grows
    whenever it advances)."""
    if p is None:
        return None
    return (p.origin, p.checks, len(p.queue), p.found)


def simulate(search_map: SearchMap | None, params: Params | None = None, *,
             algorithm: str | Variant = "s3", robots: int = 3, situation: int = 1,
             seed: int = 0, max_loops: int | None = None,
             world: World | None = None, faults: Faults | None = None) -> RunResult:
    """Run one search (§3) and return its result.

    ``seed`` is the run's only randomness (the draw scheme of :mod:`trisearch.draws`): the same
    seed gives the same run.  Pass a prebuilt ``world`` (from :meth:`World.build`) to skip the
    geometry; then ``search_map`` may be ``None`` and the world's parameters are used
    (``params``, if given, must equal them).  ``faults``: robot failures and lost messages
    (:mod:`trisearch.algorithm.faults`), none by default.

    >>> from trisearch.maps import load_builtin
    >>> r = simulate(load_builtin("paper-fig1"), robots=3, seed=1)
    >>> r.terminated, len(r.targets_found), r.collisions["total"]
    (True, 9, 0)
    """
    if isinstance(robots, bool) or not isinstance(robots, int) or robots < 1:
        raise InputError(f"robots must be a positive integer, got {robots!r}")
    if world is None:
        if search_map is None:
            raise InputError("simulate: give a search_map or a prebuilt world")
        world = World.build(search_map, params or Params(), robots=robots)
    elif params is not None and params != world.params:
        raise InputError("simulate: params differ from the prebuilt world's parameters")
    engine = Engine(world, robots=robots, situation=situation, variant=algorithm,
                    max_loops=max_loops, seed=seed, faults=faults)
    return engine.run()
