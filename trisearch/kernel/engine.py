"""``simulate_kernel``: S1, S2, S3 and the S3 variants on the compiled kernel (kernel/_search.py).

The kernel returns the robots' positions at every loop, the stop and the detections; everything
a summary reports that follows from positions (search time and distances from the motion model,
discrete collisions, continuous-time clearance) is computed here from those arrays, with the
same formulas as the reference (trisearch.segments serves both engines).  ``KernelResult.summary``
is the JSON of ``trisearch run --json``, equal to the reference's
(``properties/test_differential.py``).  Faults (:class:`~trisearch.algorithm.faults.Faults`:
failures that vanish or stay, a fail rate, message loss) run in the kernel with the reference's
draws; a vanished robot leaves the collision counts and the clearance from its failure on
(loop.Engine.presence / clearance).

>>> from trisearch.maps import load_builtin
>>> r = simulate_kernel(load_builtin("paper-fig1"), robots=3, seed=1)
>>> r.terminated, len(r.targets_found)
(True, 9)
"""

from __future__ import annotations

import math
import mmap
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from trisearch.algorithm.clearance import Clearance
from trisearch.algorithm.faults import NO_FAULTS, Faults
from trisearch.algorithm.result import STOP_REASONS, default_max_loops, run_summary
from trisearch.algorithm.variants import Variant, get_variant
from trisearch.algorithm.world import World, resolve_starts
from trisearch.draws import check_seed
from trisearch.errors import InputError
from trisearch.grid import Vertex
from trisearch.kernel._bfs import _MARK, adjacency32
from trisearch.kernel._search import FAIL_CODES, STOP_CODES, run_search
from trisearch.kernel.world import KernelWorld
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["KernelResult", "simulate_kernel"]


@dataclass
class KernelResult:
    """Outcome of one kernel run; ``summary()`` matches ``RunResult.summary()``."""

    algorithm: str
    situation: int
    robots: int
    seed: int
    kworld: KernelWorld
    positions: np.ndarray  # (loops + 1, robots) vertex ids, p_i(k)
    stop: str
    found: np.ndarray  # (targets, 3): loop, robot, vertex id (-1: not found)
    max_loops: int
    variant: Variant
    starts_generated: bool
    faults: Faults = NO_FAULTS
    failed_at: np.ndarray | None = None  # (robots,) loop of each robot's failure, -1: none
    fail_mode: np.ndarray | None = None  # (robots,) FAIL_CODES of each robot, 0: working
    messages_lost: int = 0
    sums: tuple[float, np.ndarray, int] | None = None  # run_search's search time, distances,
    #                                                     vertices stood on
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def loops(self) -> int:
        """Number of loops with a move (the reference's ``loops``)."""
        return int(self.positions.shape[0] - 1)

    @property
    def terminated(self) -> bool:
        return self.stop in ("targets", "explored")

    @property
    def params(self) -> Params:
        return self.kworld.params

    # the attribute names of RunResult, for the CLI's summaries
    @property
    def map_name(self) -> str:
        return self.kworld.map_name

    @property
    def map_source(self) -> str:
        return self.kworld.map_source

    @property
    def grid(self) -> object:
        return self.kworld.grid

    @property
    def reason(self) -> str:
        return STOP_REASONS.get(self.stop, self.stop)

    @property
    def targets_total(self) -> int:
        return self.kworld.n_targets

    @property
    def visited(self) -> int:
        """Vertices of V_a stood on by some robot."""
        if self.sums is not None:
            return int(self.sums[2])
        if "visited" not in self._cache:
            self._cache["visited"] = int(np.unique(self.positions).shape[0])
        return self._cache["visited"]

    @property
    def V_a(self) -> int:
        return self.kworld.n

    @property
    def visited_fraction(self) -> float:
        return self.visited / self.V_a if self.V_a else 0.0

    @property
    def starts(self) -> list[Vertex]:
        return [(a, b) for a, b in self.kworld.lattice[self.positions[0]].tolist()]

    def _motion(self) -> tuple[np.ndarray, np.ndarray]:
        """(t_rot, t_trans) of every move (kernel/_motion.py): numba's, or for a small run
        whose compiled one numba has not made yet, numpy's (the same floats)."""
        if "motion" not in self._cache:
            from trisearch.kernel._motion import move_times, nb_move_times

            table, trans = self.kworld.motion_tables()
            small = self.positions.size <= _INTERPRETED_MOVES and not _ready(nb_move_times)
            self._cache["motion"] = (move_times if small else nb_move_times)(
                self.positions, self.kworld.lattice, table, trans)
        return self._cache["motion"]

    @property
    def search_time(self) -> float:
        """Σ over loops of t_c + the slowest robot's rotation + translation (§3.3)."""
        if self.sums is not None:
            return float(self.sums[0])
        t_rot, t_trans = self._motion()
        if t_rot.shape[0] == 0:
            return 0.0
        # a cumulative sum adds in loop order, as the reference does
        return float(np.cumsum(self.params.t_c + np.max(t_rot + t_trans, axis=1))[-1])

    @property
    def distances(self) -> list[float]:
        """Distance travelled by every robot (m), summed in loop order."""
        from trisearch.kernel._motion import nb_move_lengths

        if self.sums is not None:
            return self.sums[1].tolist()
        xs, ys = self.kworld.coordinates()
        return nb_move_lengths(self.positions, xs, ys).tolist()

    @property
    def clearance(self) -> Clearance:
        """Continuous-time clearance (clearance.py, shared with the reference), on the loops
        the compiled prefilter keeps."""
        if "clearance" not in self._cache:
            self._cache["clearance"] = self._clearance()
        return self._cache["clearance"]

    def _clearance(self, compiled: bool | None = None) -> Clearance:
        """clearance.clearance compiled (kernel/_clearance.py), on the same floats; for a
        small run whose compiled clearance numba has not made yet (``compiled`` None), the
        reference's own (``compiled`` False): the same result without ~15 s of compiling."""
        from trisearch.algorithm.clearance import _TOUCH
        from trisearch.kernel._clearance import nb_clearance_scan, pairs_kernel

        pos, params = self.positions, self.params
        threshold = 2.0 * params.r_rob
        if self.robots < 2 or pos.shape[0] < 2:
            return Clearance(math.inf, -1, 0.0, (-1, -1), 0, threshold)
        gone = self._until()  # a robot that vanishes at the start of loop k is absent from k on
        pairs = pairs_kernel(self.robots)  # kernel/_clearance.candidate_pairs
        if compiled is None:
            compiled = (pos.shape[0] * self.robots * (self.robots - 1) > _INTERPRETED_PAIRS
                        or _ready(pairs) and _ready(nb_clearance_scan))
        if not compiled:
            return self._clearance_interpreted(gone)
        xs, ys = self.kworld.coordinates()
        ks, ps, bs = pairs(xs, ys, pos, threshold, _TOUCH, gone)
        if len(ks) == 0:
            return Clearance(math.inf, -1, 0.0, (-1, -1), 0, threshold)
        t_rot, t_trans = self._motion()
        best, k, i, j, tau, overlaps = nb_clearance_scan(
            ks, ps, bs, xs, ys, pos, t_rot, t_trans, gone, float(params.t_c),
            float(params.v_max), float(params.acc_max), threshold, _TOUCH)
        if k < 0:
            return Clearance(math.inf, -1, 0.0, (-1, -1), int(overlaps), threshold)
        return Clearance(float(best), int(k), float(tau), (int(i), int(j)), int(overlaps),
                         threshold)

    def _clearance_interpreted(self, gone: np.ndarray) -> Clearance:
        """algorithm/clearance.clearance itself on this run's moves (loop.Engine.clearance)."""
        from trisearch.algorithm.clearance import clearance

        xy, pos = self.kworld.xy, self.positions
        t_rot, t_trans = self._motion()
        present = np.arange(pos.shape[0] - 1)[:, None] < gone[None, :]
        return clearance(xy[pos[:-1]], xy[pos[1:]], self.params, t_rot=t_rot, t_trans=t_trans,
                         present=None if present.all() else present)

    def _until(self) -> np.ndarray:
        """:meth:`_gone` as int64, a number past every loop for every robot when none
        vanished (the ``gone`` of the compiled collisions and clearance), made once."""
        if "until" not in self._cache:
            gone = self._gone()
            self._cache["until"] = (np.full(self.robots, self.positions.shape[0] + 1, np.int64)
                                    if gone is None else gone.astype(np.int64))
        return self._cache["until"]

    def _gone(self) -> np.ndarray | None:
        """loop.Engine._vanished: the loop at whose start each robot vanished (a number past
        every loop for the others), or None when no robot vanished."""
        if (not self.faults.active or self.fail_mode is None or self.failed_at is None
                or not np.any(self.fail_mode == 2)):  # without faults no robot fails
            return None
        return np.where(self.fail_mode == 2, self.failed_at, self.positions.shape[0] + 1)

    @property
    def fault_report(self) -> dict[str, Any] | None:
        """loop.Engine.fault_report: the ``faults`` member of the summary (None without
        faults)."""
        if not self.faults.active or self.failed_at is None or self.fail_mode is None:
            return None
        down = [i for i in range(self.robots) if self.fail_mode[i] != 0]
        return {
            "model": self.faults.to_dict(),
            "failed": [[i, int(self.failed_at[i]), FAIL_CODES[int(self.fail_mode[i])]]
                       for i in down],
            "working_at_end": self.robots - len(down),
            "messages_lost": int(self.messages_lost),
        }

    @property
    def collisions(self) -> dict[str, int]:
        """Discrete collisions of the paths plus continuous-time overlaps (vanished robots
        leave them: loop.Engine.presence)."""
        d = self._discrete_collisions()
        over = self.clearance.overlaps
        return {"same_vertex": d[0], "swap": d[1], "follow": d[2], "overlap": over,
                "total": d[0] + d[1] + over}

    def _discrete_collisions(self, compiled: bool | None = None) -> tuple[int, int, int]:
        """(same_vertex, swap, follow): kernel/_checks.nb_discrete_collisions, or for a small
        run whose compiled one numba has not made yet (``compiled`` None), the reference's
        checks.discrete_collisions itself (``compiled`` False)."""
        from trisearch.kernel._checks import nb_discrete_collisions

        pos = self.positions
        if self.robots == 1:  # no pair: nothing can collide
            return 0, 0, 0
        if compiled is None:
            compiled = pos.size > _INTERPRETED_MOVES or _ready(nb_discrete_collisions)
        if not compiled:
            from trisearch.algorithm.checks import discrete_collisions

            gone = self._gone()
            present = None if gone is None else \
                (np.arange(pos.shape[0])[None, :] <= gone[:, None]).tolist()
            d = discrete_collisions(pos.T.tolist(), present=present)
            return d["same_vertex"], d["swap"], d["follow"]
        same, swap, follow = nb_discrete_collisions(pos, max(self.kworld.n, 1), self._until())
        return int(same), int(swap), int(follow)

    @property
    def targets_found(self) -> list[dict[str, Any]]:
        kw = self.kworld
        out = []
        for t in range(self.found.shape[0]):
            k, i, v = (int(x) for x in self.found[t])
            if k < 0:
                continue
            tx, ty = kw.targets[t]
            vx, vy = (float(c) for c in kw.xy[v])
            out.append({"target": t, "loop": k, "robot": i, "vertex": list(kw.vertex(v)),
                        "distance_m": round(float(np.hypot(tx - vx, ty - vy)), 6)})
        return out

    def paths(self) -> list[list[Vertex]]:
        """Every robot's vertices p_i(0..K) as lattice coordinates."""
        lat = self.kworld.lattice
        return [[(int(a), int(b)) for a, b in lat[self.positions[:, i]]]
                for i in range(self.robots)]

    def summary(self) -> dict[str, Any]:
        """The JSON of ``trisearch run --json``: the reference's :func:`run_summary`."""
        return run_summary(self)


def _variant_code(v: Variant) -> np.ndarray:
    return np.array([v.repulsion, v.bfs, v.ordered, v.head_on == "wait", v.ties == "first",
                     v.breadth_one_checks], dtype=np.uint8)


_MODE_CODES = {name: code for code, name in FAIL_CODES.items()}


def _fault_arrays(faults: Faults, robots: int) -> tuple[Any, ...] | None:
    """run_search's ``faults`` for ``faults``: None without faults (their code is not compiled
    then), else (fail_loop, fail_mode, fail_rate, rate_mode, loss, fixed_from): the explicit
    failures per robot, the fail rate and its mode, the message loss, and the loop from which
    loop.Engine._check_fixed_point runs (only with explicit failures and nothing random: after
    the last failure; -1: never)."""
    if not faults.active:
        return None
    fail_loop = np.full(robots, -1, np.int64)
    fail_mode = np.zeros(robots, np.int64)
    for f in faults.failures:
        fail_loop[f.robot] = f.loop
        fail_mode[f.robot] = _MODE_CODES[f.mode]
    fixed_from = -1
    if faults.fail_rate <= 0 and faults.message_loss <= 0:
        fixed_from = max(f.loop for f in faults.failures)
    return (fail_loop, fail_mode, float(faults.fail_rate), _MODE_CODES[faults.rate_mode],
            float(faults.message_loss), fixed_from)


def _move_rate(p: Params, v: Variant) -> float:
    """Checks per second of an unfinished search in the movement phase (Params.move_checks):
    the check rate with the ``auto`` budget and a variant that searches on, else 0."""
    return float(p.check_rate) if v.move_search and p.max_bfs_checks == "auto" else 0.0


#: loops x ordered robot pairs up to which a run's clearance may be the interpreted one
_INTERPRETED_PAIRS = 20_000
#: positions (loops x robots) up to which a run's motion times and discrete collisions may
#: be the interpreted ones
_INTERPRETED_MOVES = 20_000


def _ready(dispatcher: Any) -> bool:
    """Whether numba has ``dispatcher`` compiled in this process or in its cache (remembered
    once true: asking costs more than a small run's summary)."""
    if dispatcher in _READY:
        return True
    if getattr(dispatcher, "signatures", True):
        _READY.add(dispatcher)
        return True
    try:
        return bool(dispatcher._cache._cache_file._load_index())
    except Exception:  # a numba without these internals: take the compiled one
        return True


#: dispatchers :func:`_ready` found compiled
_READY: set[Any] = set()


def _lazy_zeros(shape: tuple[int, ...], dtype: type) -> np.ndarray:
    """Zeros that take memory page by page as they are written: an anonymous mmap when large
    (numba's zeros write every page; numpy's ask for 2 MB huge pages, so that one write
    takes 2 MB)."""
    size = math.prod(shape) * np.dtype(dtype).itemsize
    if size < 1 << 22:
        return np.zeros(shape, dtype)
    return np.frombuffer(mmap.mmap(-1, size), dtype).reshape(shape)


def workspace(m: int, n: int, csize: np.ndarray) -> tuple[np.ndarray, ...]:
    """run_search's per-robot arrays for m robots on n vertices whose components have
    ``csize`` vertices: visited, bits, log, bfs (marks zero), route (kernel/_search.py), as
    :func:`_lazy_zeros` (at 10^6 vertices only the pages a robot's knowledge and searches
    reach count), and ``ccount`` (every component untouched, kernel/_knowledge.py)."""
    ccount = np.empty((m, csize.shape[0]), np.int64)
    ccount[:] = csize
    return (_lazy_zeros((m, n), np.uint8), _lazy_zeros((m, (n + 63) // 64), np.uint64),
            _lazy_zeros((m, n), np.int32), _lazy_zeros((m, 4, n), np.int32),
            _lazy_zeros((m, n), np.int32), ccount)


#: workspaces of at most this many bytes are kept per world and robot count and reused: a
#: small run costs as much in fresh pages (page faults, unmapping) as in its search
_POOLED = 1 << 22
_WORKSPACE_BYTES = 1 + 4 + 16 + 4  # per robot and vertex: visited, log, bfs, route


def _take_workspace(kworld: KernelWorld, m: int) -> tuple[np.ndarray, ...]:
    """:func:`workspace` for m robots on ``kworld``: a small one is taken from the world's
    pool (give it back with :func:`_give_workspace`) and reset to a fresh one's state
    (visited, bits and BFS marks zero, every component untouched; the log, the route and the
    other BFS planes are written before they are read)."""
    _comp, csize = kworld.components()
    pool = kworld._derived.setdefault("workspaces", {})
    ws = pool.pop(m, None)  # taken out: a run that starts meanwhile makes its own
    if ws is None:
        return workspace(m, kworld.n, csize)
    visited, bits, _log, bfs, _route, ccount = ws
    visited.fill(0)
    bits.fill(0)
    bfs[:, _MARK].fill(0)
    ccount[:] = csize
    return ws


def _give_workspace(kworld: KernelWorld, m: int, ws: tuple[np.ndarray, ...]) -> None:
    """Keep a small workspace for the next run on ``kworld`` with m robots."""
    if m * kworld.n * _WORKSPACE_BYTES <= _POOLED:
        kworld._derived.setdefault("workspaces", {})[m] = ws


def simulate_kernel(search_map: SearchMap | None, params: Params | None = None, *,
                    algorithm: str | Variant = "s3", robots: int = 3, situation: int = 1,
                    seed: int = 0, max_loops: int | None = None, world: World | None = None,
                    kworld: KernelWorld | None = None,
                    starts: list[Vertex] | None = None,
                    faults: Faults | None = None) -> KernelResult:
    """loop.simulate on the compiled kernel: the same run, ``faults`` included.

    Give a map (and parameters), a prebuilt reference ``world``, or a prebuilt ``kworld``.
    """
    faults = NO_FAULTS if faults is None else faults
    if not isinstance(faults, Faults):
        raise InputError(f"faults must be a Faults object, got {type(faults).__name__}")
    if isinstance(robots, bool) or not isinstance(robots, int) or robots < 1:
        raise InputError(f"robots must be a positive integer, got {robots!r}")
    seed = check_seed(seed)
    variant = get_variant(algorithm)
    if kworld is None:
        if world is None:
            if search_map is None:
                raise InputError("simulate_kernel: give a search_map, a world or a kworld")
            world = World.build(search_map, params or Params(), robots=robots)
        kworld = KernelWorld.from_world(world)
    if kworld.world is not None:
        start_ids = kworld.ids(resolve_starts(kworld.world, robots, situation, starts))
    else:
        if situation not in (1, 2):
            raise InputError(f"situation must be 1 or 2, got {situation!r}")
        if starts is not None:
            start_ids = kworld.ids(list(starts))
        elif robots > len(kworld.starts):
            raise InputError(f"{kworld.map_source or kworld.map_name}: {robots} robots but the "
                             f"map has only {len(kworld.starts)} start places")
        else:
            start_ids = kworld.starts[:robots].copy()
        if len(set(start_ids.tolist())) != robots:
            raise InputError("two robots share a start vertex (Ass. 2.2: different vertices)")
    faults.check_robots(robots)
    p = kworld.params
    cap = max(1000, 100 * kworld.n) if max_loops is None else max_loops
    if kworld.world is not None and max_loops is None:
        cap = default_max_loops(kworld.world, robots)
    budget = p.bfs_budget
    table, trans = kworld.motion_tables()
    xs, ys = kworld.coordinates()
    comp, _csize = kworld.components()
    ws = _take_workspace(kworld, robots)
    indptr, indices = adjacency32(kworld)
    hist, stop, f_loop, f_robot, f_vertex, mode, failed_at, lost, t, dist, stood = run_search(
        xs, ys, kworld.lattice, indptr, indices, kworld.key_x, kworld.key_y, kworld.det_ptr,
        kworld.det_idx, kworld.n_targets, np.asarray(start_ids, np.int64), situation,
        _variant_code(variant), -1 if budget is None else int(budget), float(p.r_c),
        float(p.r_so), seed, cap, table, trans, _move_rate(p, variant),
        _fault_arrays(faults, robots), float(p.t_c),
        int(variant.silent_loops) if variant.silent_loops > 0 else None, *ws, comp)
    _give_workspace(kworld, robots, ws)
    found = np.stack([f_loop, f_robot, f_vertex], axis=1) if kworld.n_targets else \
        np.zeros((0, 3), np.int64)
    return KernelResult(algorithm=variant.name, situation=situation, robots=robots, seed=seed,
                        kworld=kworld, positions=hist, stop=STOP_CODES[int(stop)] or "running",
                        found=found, max_loops=cap, variant=variant,
                        starts_generated=kworld.starts_generated, faults=faults,
                        failed_at=failed_at, fail_mode=mode, messages_lost=int(lost),
                        sums=(float(t), dist, int(stood)))
