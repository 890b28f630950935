"""Joint states of the search as canonical, hashable keys, and engines restored from them.

The chain of Theorem 3.1 is over *loops*: one transition is one :meth:`Engine.step`.  A state
is the part of an :class:`~trisearch.algorithm.loop.Engine` between two loops that can change
what happens in later loops:

===================  =======================================================================
kept                 why
===================  =======================================================================
position p_i(k)      everything depends on it
flag f_i(k)          choosing order (§3.1 step 1) and route reuse (§3.2)
route V_r            followed while its end is unvisited (§3.2)
BFS progress         resumed next loop when the t_c - t_p budget ran out (Def. 2.4); kept as
                     (origin, breadth 1, father nodes, queue)
explored map         the visited set; the frontier is a function of it (knowledge.py)
known targets T_ki   eq. (2); also which targets were found (``Engine.found`` keys)
===================  =======================================================================

Headings are kept only when they can change a choice (:func:`headings_matter`): a heading
changes how long a loop's movement phase lasts (§3.3), hence how many checks an unfinished
search gets in it (``Params.move_checks``, §3.2); that never changes a choice when even the
shortest movement phase (one edge's translation, no turn) allows a check of every accessible
vertex, as on every map small enough for an exact chain at the default parameters.  Otherwise
every robot's heading is part of its key.  Left out, because no later choice or stop test reads
them: the headings when they do not matter (they change the *seconds* of a loop, never its
choices), the loop counter ``k`` (only the loop cap reads
it; the chain runs without a cap, see :func:`template`), distances, paths, records, the
``BfsProgress.checks`` tally, and who found a target when.  A state is absorbing when the
next :meth:`~trisearch.algorithm.loop.Engine.step` stops; absorbing states are found by
stepping, not by a second copy of the stop rules.

With explicit robot failures (``--fail ROBOT@LOOP:MODE``, faults.py) the key also holds which
robots are down and, while a failure is still to come, the loop counter k (the chain is then
time-homogeneous from the last failure on); robots are labelled (no symmetry).  Variant
``s3-robust`` adds to each robot its blocked vertices, its silence counts and its wait count
(algorithm/robust.py).  Failure rates and lost messages are drawn per loop, which no state
holds: refused (chain.chain_from_engine).

In situation II the known targets are left out too: found targets are broadcast but no choice
and no stop test (eq. (3)) reads them, so states differing only in them are merged (exact).

Symmetry: the loop treats robots alike (the choosing order, communication and sensing depend
on positions and flags, never on the robot's index, except to order two robots on one vertex),
so when all positions differ the robots are sorted in the key.  This lumps states that are
relabellings of each other, which is exact for the number of loops.  ``symmetry=False`` keeps
labelled robots.
"""

from __future__ import annotations

import copy
import sys
from collections import deque
from collections.abc import Hashable
from dataclasses import dataclass, field

from trisearch.algorithm.bfs import BfsProgress
from trisearch.algorithm.knowledge import Knowledge
from trisearch.algorithm.loop import Engine, RobotState
from trisearch.algorithm.motion import profile_time
from trisearch.grid import Vertex

__all__ = ["ProgressKey", "RobotKey", "StateCodec", "StateKey", "describe_state",
           "headings_matter", "template"]

#: (origin, breadth 1, sorted father items, queue) of an unfinished search, or None.
ProgressKey = tuple[Vertex, tuple[Vertex, ...], tuple[tuple[Vertex, Vertex | None], ...],
                    tuple[Vertex, ...], tuple[tuple[Vertex, int], ...], tuple[Vertex, ...]] | None
#: (position, flag, route, progress, visited set, known targets, heading) of one robot; the
#: heading is 0.0 when it cannot change a choice (:func:`headings_matter`); with s3-robust one
#: more member, (blocked set, silence counts, wait count).
RobotKey = tuple[Vertex, bool, tuple[Vertex, ...], ProgressKey, frozenset, frozenset, float]
#: (robot keys, found targets), and with faults (down robots and their modes, loop or -1).
StateKey = tuple  # (tuple[RobotKey, ...], frozenset[, tuple[tuple[tuple[int, str], ...], int]])


def headings_matter(engine: Engine) -> bool:
    """Whether a robot's heading can change a later choice (module docstring): only with the
    movement-phase BFS budget, when the shortest movement phase allows fewer checks than there
    are accessible vertices."""
    params = engine.world.params
    if not engine.variant.move_search or params.max_bfs_checks != "auto":
        return False
    shortest = profile_time(params.a, params.v_max, params.acc_max)
    return params.move_checks(shortest) < len(engine.world.V_a)


def template(engine: Engine) -> Engine:
    """A copy of ``engine`` used as the prototype of restored engines: no loop cap, no records.

    The loop cap (``max_loops``) is the only part of the engine that reads the loop counter;
    the chain is time-homogeneous only without it, so it is lifted (reaching a cap is not a
    stop rule of the paper).
    """
    t = copy.copy(engine)
    t.max_loops = sys.maxsize
    t.records = []
    t.loop = 0
    t.time = 0.0
    t.finished = False
    t.stop = None
    return t


@dataclass
class StateCodec:
    """Turns engines into :data:`StateKey` s and keys back into engines (a snapshot/restore).

    Frozensets are interned, so states that share an explored map share one object, and the
    :class:`Knowledge` of each explored map is built once and copied.
    """

    prototype: Engine
    symmetry: bool = True
    targets: bool | None = None  # keep known targets in keys; None: only in situation I
    keep_headings: bool = False  # headings in keys even when they cannot change a choice
    _sets: dict[frozenset, frozenset] = field(default_factory=dict, repr=False)
    _knowledge: dict[frozenset, Knowledge] = field(default_factory=dict, repr=False)
    headings: bool = field(init=False, default=False)

    def __post_init__(self) -> None:
        self.headings = self.keep_headings or headings_matter(self.prototype)
        faults = self.prototype.faults
        self._faulty = faults.active
        self._last_failure = max((f.loop for f in faults.failures), default=-1)
        if self._faulty:
            self.symmetry = False  # a failure names a robot

    def intern(self, s: frozenset) -> frozenset:
        """The canonical object equal to ``s``."""
        return self._sets.setdefault(s, s)

    # -- engine -> key ----------------------------------------------------------------------
    def key(self, engine: Engine) -> StateKey:
        """The canonical key of ``engine`` between two loops."""
        intern = self.intern
        keep = self.targets if self.targets is not None else engine.situation == 1
        none: frozenset = frozenset()
        robots = []
        for r in engine.robots:
            p = r.progress
            pk: ProgressKey = None
            if p is not None:
                pk = (p.origin, p.first, tuple(sorted(p.father.items())), tuple(p.queue),
                      tuple(sorted((p.depth or {}).items())), p.found)
            kn = r.knowledge
            rk = (r.position, r.flag, r.route, pk, intern(frozenset(kn.visited)),
                  intern(frozenset(kn.targets)) if keep else none,
                  r.heading if self.headings else 0.0)
            if engine.variant.robust:
                rk += ((intern(frozenset(kn.blocked)), tuple(sorted(r.silent.items())),
                        r.waited),)
            robots.append(rk)
        if self.symmetry and len({rk[0] for rk in robots}) == len(robots):
            robots.sort(key=lambda rk: rk[0])
        found = intern(frozenset(engine.found)) if keep else none
        if not self._faulty:
            return (tuple(robots), found)
        loop = engine.loop if engine.loop <= self._last_failure else -1
        return (tuple(robots), found, (tuple(sorted(engine.down.items())), loop))

    # -- key -> engine ----------------------------------------------------------------------
    def knowledge(self, visited: frozenset, targets: frozenset) -> Knowledge:
        """A fresh :class:`Knowledge` with this explored map and these known targets.

        Built once per explored map by :meth:`Knowledge.merge` (so the frontier is the one the
        engine keeps, not a second copy of its rule), then handed out as copies.
        """
        base = self._knowledge.get(visited)
        if base is None:
            adj = self.prototype.world.adjacency
            base = Knowledge()
            base.merge(sorted(visited), adj)
            self._knowledge[visited] = base
        kn = base.copy()
        kn.targets = set(targets)
        return kn

    def restore(self, key: StateKey) -> Engine:
        """A fresh engine in state ``key`` (shares the world and variant of the prototype)."""
        eng = Engine.__new__(Engine)  # a shallow copy of the prototype, cheaper than copy.copy
        eng.__dict__.update(self.prototype.__dict__)
        robots_key, found = key[0], key[1]
        robots = []
        for i, rk in enumerate(robots_key):
            pos, flag, route, pk, visited, targets, heading = rk[:7]
            progress = None
            if pk is not None:
                origin, first, father, queue, depth, found_ = pk
                progress = BfsProgress(origin, first, dict(father), deque(queue), 0,
                                       dict(depth), found_)
            kn = self.knowledge(visited, targets)
            robot = RobotState(i, pos, kn, heading=heading, flag=flag, route=route,
                               progress=progress, path=[pos])
            if len(rk) > 7:  # s3-robust
                blocked, silent, robot.waited = rk[7]
                kn.blocked = set(blocked)
                robot.silent = dict(silent)
            robots.append(robot)
        eng.robots = robots
        eng.found = {t: (0, -1, robots[0].position) for t in found}  # who/when: not state
        eng.records = []
        eng.loop = 0
        if len(key) > 2:  # faults: who is down, and the loop while a failure is to come
            down, loop = key[2]
            eng.down = dict(down)
            eng.failed_at = {i: 0 for i in eng.down}  # when: not state
            eng.loop = loop if loop >= 0 else self._last_failure + 1
        eng.time = 0.0
        eng.finished = False
        eng.stop = None
        return eng


def describe_state(key: Hashable) -> dict[str, object]:
    """A JSON-ready description of a :data:`StateKey` (for reports and counterexamples)."""
    robots_key, found = key[0], key[1]  # type: ignore[index]
    robots = []
    for rk in robots_key:
        pos, flag, route, pk, visited, targets, _heading = rk[:7]
        robots.append({
            "position": list(pos), "flag": int(flag), "route": [list(v) for v in route],
            "searching": pk is not None, "visited": sorted(list(v) for v in visited),
            "targets": sorted(targets),
        })
        if len(rk) > 7:
            robots[-1]["blocked"] = sorted(list(v) for v in rk[7][0])
    out: dict[str, object] = {"robots": robots, "found": sorted(found)}
    if len(key) > 2:  # type: ignore[arg-type]
        out["down"] = [[i, mode] for i, mode in key[2][0]]  # type: ignore[index]
    return out
