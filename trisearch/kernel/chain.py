"""The compiled state-space explorer of Theorem 3.1's chain: the same chain, built fast.

:func:`compiled_chain_from_engine` explores the joint states reachable from an engine's state
breadth first, like :func:`trisearch.markov.chain.chain_from_engine` (the oracle, which replays
:meth:`Engine.step`), but every state is a packed int32 record (kernel/_chain_loop.py) and one
compiled call (:func:`~trisearch.kernel._chain_loop.expand`) enumerates all outcomes of the
loop's draws from it on the kernel's own loop phases.  States are told apart by their bytes in
a dict; a packed state holds exactly what a :data:`~trisearch.markov.states.StateKey` holds
(same headings rule, same relabelling of robots), so both explorers find the same states in
the same breadth-first order with the same exact transition probabilities
(``tests/test_markov_compiled.py`` compares them state by state).

Memory per state: its packed bytes (4 bytes per int32: per robot 5 + |route| words, plus
4 + |breadth 1| + |V_a| + |queue| + |found| while a search is open, plus ceil(|V_a| / 32) for
the explored map) + about 100 bytes of dict and list entries; ``MarkovChain.info`` reports the
mean.

>>> from trisearch.markov import build_chain, example
>>> a = build_chain(*example("path-4"), robots=1, algorithm="s1", situation=2)
>>> b = build_chain_compiled(*example("path-4"), robots=1, algorithm="s1", situation=2)
>>> (a.n_states, a.numer.tolist(), a.denom.tolist()) == (b.n_states, b.numer.tolist(),
...                                                      b.denom.tolist())
True
"""

from __future__ import annotations

import gc
import math
import time
from array import array
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from trisearch.algorithm.loop import Engine
from trisearch.algorithm.variants import Variant, get_variant
from trisearch.algorithm.world import World
from trisearch.errors import InputError
from trisearch.grid import Vertex
from trisearch.kernel._bfs import adjacency32
from trisearch.kernel._chain_loop import expand
from trisearch.kernel.engine import _move_rate, _ready, _variant_code
from trisearch.kernel.world import KernelWorld
from trisearch.maps.model import SearchMap
from trisearch.markov.chain import (
    PROGRESS_EVERY,
    MarkovChain,
    StateSpaceTooLarge,
    check_chain_engine,
    cut_mask,
)
from trisearch.markov.states import StateKey, headings_matter
from trisearch.params import Params

__all__ = ["CompiledSpace", "build_chain_compiled", "compile_notice",
           "compiled_chain_from_engine", "compiled_refusal"]


def compiled_refusal(engine: Engine) -> str | None:
    """Why the compiled explorer cannot build ``engine``'s chain (None: it can): it has no
    failures and no s3-robust rules; markov.chain.chain_from_engine has both."""
    if getattr(engine, "faults", None) is not None and engine.faults.active:
        return "the compiled explorer has no failures: use --explorer explicit (or auto)"
    if getattr(engine.variant, "robust", False):
        return (f"the compiled explorer has no {engine.variant.name} rules: use --explorer "
                "explicit (or auto)")
    return None


@dataclass
class CompiledSpace:
    """The arrays :func:`expand` reads for one engine's world, variant and parameters, and
    the translation between packed states and :data:`StateKey` s."""

    engine: Engine
    symmetry: bool = True
    keep_headings: bool = False

    def __post_init__(self) -> None:
        eng = self.engine
        kw = KernelWorld.from_world(eng.world)
        self.kworld = kw
        self.n = kw.n
        self.W = (self.n + 31) // 32
        self.Wt = (kw.n_targets + 31) // 32 if eng.situation == 1 else 0
        self.n_targets = kw.n_targets if eng.situation == 1 else 0
        self.headings = self.keep_headings or headings_matter(eng)
        self.vertices: list[Vertex] = [(int(i), int(j)) for i, j in kw.lattice]
        self.ids = {v: k for k, v in enumerate(self.vertices)}
        order = sorted(range(self.n), key=lambda k: self.vertices[k])
        self.rank = np.empty(self.n, np.int64)
        self.rank[np.asarray(order, dtype=np.int64)] = np.arange(self.n)
        table, trans = kw.motion_tables()
        self.table, self.trans = table, trans
        # heading codes (0: initial, 1 + d: direction d) -> the reference's float heading
        floats = [0.0] + [math.atan2(y, x) for x, y in _edge_vectors(eng)]
        self.hfloat = floats
        self.hcanon = np.array([floats.index(f) for f in floats], dtype=np.int64)
        p = eng.world.params
        budget = p.bfs_budget
        xs, ys = kw.coordinates()
        self._args = (self.symmetry, self.headings, self.hcanon, self.rank, xs, ys,
                      kw.lattice, *adjacency32(kw), *kw.components(), kw.key_x,
                      kw.key_y, kw.det_ptr, kw.det_idx, self.n_targets, eng.situation,
                      _variant_code(eng.variant),
                      -1 if budget is None else int(budget), float(p.r_c), float(p.r_so),
                      table, trans, _move_rate(p, eng.variant), float(p.t_c))
        m = len(eng.robots)
        self.m = m
        leaves = 4096
        self.out = np.zeros(leaves * (m * (4 * self.n + 16 + self.W) + self.Wt), np.int32)
        self.offsets = np.zeros(leaves + 1, np.int64)
        self.dens = np.zeros(leaves, np.int64)
        self.secs = np.zeros(leaves)
        self.codes = np.zeros(0, np.int64)
        self.counts = np.zeros(0, np.int64)

    def expand(self, states: list[bytes], probe_from: int | None = None) -> int:
        """:func:`expand` on as many of ``states`` as the buffers hold (grown until one
        fits); returns how many were expanded (``codes``, ``counts`` and the leaf buffers).
        ``states[probe_from:]`` are only probed (stop or code 4, no leaves)."""
        probe = len(states) if probe_from is None else probe_from
        lens = np.fromiter((len(x) for x in states), dtype=np.int64, count=len(states))
        soff = np.zeros(len(states) + 1, np.int64)
        np.cumsum(lens // 4, out=soff[1:])
        flat = np.frombuffer(b"".join(states), dtype=np.int32)
        if self.codes.shape[0] < len(states):
            self.codes = np.zeros(len(states), np.int64)
            self.counts = np.zeros(len(states), np.int64)
        while True:
            done = expand(flat, soff, len(states), self.m, self.n, self.W, self.Wt,
                          *self._args, self.out, self.offsets, self.dens, self.secs,
                          self.codes, self.counts, probe)
            if done > 0:
                return done
            k = 2 * self.dens.shape[0]
            self.out = np.zeros(2 * self.out.shape[0], np.int32)
            self.offsets = np.zeros(k + 1, np.int64)
            self.dens = np.zeros(k, np.int64)
            self.secs = np.zeros(k)

    # -- engine -> packed ----------------------------------------------------------------------
    def pack(self, engine: Engine) -> np.ndarray:
        """The packed state of ``engine`` between two loops (the order of StateCodec.key)."""
        ids = self.ids
        robots = list(engine.robots)
        if self.symmetry and len({r.position for r in robots}) == len(robots):
            robots.sort(key=lambda r: r.position)
        out: list[int] = []
        for r in robots:
            h = 0
            if self.headings:
                if r.heading not in self.hfloat:
                    raise InputError(f"robot {r.index}: heading {r.heading!r} is not a lattice "
                                     "direction (the compiled explorer holds those only)")
                h = int(self.hcanon[self.hfloat.index(r.heading)])
            out += [ids[r.position], int(r.flag), h, len(r.route)]
            out += [ids[v] for v in r.route]
            p = r.progress
            if p is None:
                out.append(0)
            else:
                father = [-2] * self.n
                for v, f in p.father.items():
                    father[ids[v]] = -1 if f is None else ids[f]
                out += [1, ids[p.origin], len(p.first), *(ids[v] for v in p.first), *father,
                        len(p.queue), *(ids[v] for v in p.queue), len(p.found),
                        *(ids[v] for v in p.found)]
            out += _bitset([ids[v] for v in r.knowledge.visited], self.W)
        if self.Wt:
            out += _bitset(list(engine.found), self.Wt)
        return np.asarray(out, dtype=np.int64).astype(np.int32)

    # -- packed -> key -------------------------------------------------------------------------
    def key(self, st: bytes | np.ndarray) -> StateKey:
        """The :data:`StateKey` that markov/states.StateCodec gives the same state."""
        a = np.frombuffer(st, dtype=np.int32) if isinstance(st, bytes) else st
        a = a.tolist()
        V, n = self.vertices, self.n
        c = 0
        robots = []
        raw = []
        for _ in range(self.m):
            pos, flag, h, L = a[c:c + 4]
            c += 4
            route = tuple(V[v] for v in a[c:c + L])
            c += L
            pk = None
            if a[c]:
                origin, F = a[c + 1], a[c + 2]
                c += 3
                first = tuple(V[v] for v in a[c:c + F])
                c += F
                father = a[c:c + n]
                c += n
                Q = a[c]
                queue = tuple(V[v] for v in a[c + 1:c + 1 + Q])
                c += 1 + Q
                K = a[c]
                found = tuple(V[v] for v in a[c + 1:c + 1 + K])
                c += 1 + K
                items = {V[v]: (None if f == -1 else V[f]) for v, f in enumerate(father)
                         if f != -2}
                depth = {}
                for v in items:
                    d, x = 0, v
                    while items[x] is not None:
                        x, d = items[x], d + 1
                    depth[v] = d
                pk = (V[origin], first, tuple(sorted(items.items())), queue,
                      tuple(sorted(depth.items())), found)
            else:
                c += 1
            visited = frozenset(V[v] for v in _members(a[c:c + self.W]))
            c += self.W
            raw.append((V[pos], bool(flag), route, pk, visited,
                        self.hfloat[h] if self.headings else 0.0))
        found_t = frozenset(_members(a[c:c + self.Wt])) if self.Wt else frozenset()
        for pos, flag, route, pk, visited, h in raw:
            robots.append((pos, flag, route, pk, visited, found_t, h))
        return (tuple(robots), found_t)


def _edge_vectors(engine: Engine) -> tuple[tuple[float, float], ...]:
    from trisearch.algorithm.motion import edge_vectors

    return edge_vectors(engine.world.grid)


def _bitset(members: list[int], words: int) -> list[int]:
    out = [0] * words
    for v in members:
        out[v >> 5] |= 1 << (v & 31)
    return [w - (1 << 32) if w >= 1 << 31 else w for w in out]  # as int32


def _members(words: list[int]) -> list[int]:
    return [32 * k + b for k, w in enumerate(words) for b in range(32) if (w >> b) & 1]


class PackedStates(Sequence):
    """The chain's states as packed bytes, decoded to :data:`StateKey` s on access."""

    def __init__(self, space: CompiledSpace, packed: list[bytes]) -> None:
        self.space = space
        self.packed = packed

    def __len__(self) -> int:
        return len(self.packed)

    def __getitem__(self, s):  # type: ignore[no-untyped-def, override]
        if isinstance(s, slice):
            return [self.space.key(p) for p in self.packed[s]]
        return self.space.key(self.packed[s])

    def positions_and_found(self) -> tuple[list[tuple[int, ...]], list[frozenset[int]]]:
        """Per state, the robots' vertex ids and the found target indices (what the labels
        ``collision`` and ``found_T`` read), without decoding whole StateKeys."""
        sp = self.space
        m, n, W, Wt = sp.m, sp.n, sp.W, sp.Wt
        positions, found = [], []
        for st in self.packed:
            a = array("i", st)
            c = 0
            pos = []
            for _ in range(m):
                pos.append(a[c])
                c += 4 + a[c + 3]
                if a[c]:
                    c += 3 + a[c + 2] + n
                    c += 1 + a[c]
                    c += 1 + a[c]
                else:
                    c += 1
                c += W
            positions.append(tuple(pos))
            found.append(frozenset(_members(a[c:c + Wt].tolist())) if Wt else frozenset())
        return positions, found


_STOPS = {1: "targets", 2: "explored", 3: "undetectable", 4: None}
#: states expanded per compiled call
BATCH = 512


def compile_notice() -> str | None:
    """The one line to show before a compiled exploration whose explorer is not in numba's
    cache yet (the first after an install or a change of the kernel), or None."""
    if _ready(expand):
        return None
    return "compiling the chain explorer, once (cached afterwards) ..."


def compiled_chain_from_engine(engine: Engine, *, max_states: int | None = 200_000,
                               max_seconds: float | None = None, symmetry: bool = True,
                               seconds: bool = False, map_name: str | None = None,
                               clock: Callable[[], float] = time.perf_counter,
                               on_progress: Callable[[int, int], None] | None = None,
                               horizon: int | None = None) -> MarkovChain:
    """markov.chain.chain_from_engine on the compiled explorer: the same chain (the same
    states in the same order, the same exact probabilities), the same limits and errors.

    ``seconds=True`` keeps every robot's heading in the state (as markov.chain does with
    ``seconds``) and fills ``MarkovChain.loop_seconds``, the expected length of a loop from
    each state (t_c + the slowest move, §3.3).  ``horizon=k``: the chain to breadth-first
    depth k only (markov.chain.MarkovChain.horizon).
    """
    check_chain_engine(engine, max_states, horizon)
    why = compiled_refusal(engine)
    if why is not None:
        raise InputError(why)
    space = CompiledSpace(engine, symmetry=symmetry, keep_headings=seconds)
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        return _explore(space, engine, max_states, max_seconds, seconds, map_name, clock,
                        on_progress, horizon)
    finally:
        if was_enabled:
            gc.enable()


def _explore(space: CompiledSpace, engine: Engine, max_states: int | None,
             max_seconds: float | None, seconds: bool, map_name: str | None,
             clock: Callable[[], float],
             on_progress: Callable[[int, int], None] | None,
             horizon: int | None = None) -> MarkovChain:
    t0 = clock()
    st0 = space.pack(engine).tobytes()
    index: dict[bytes, int] = {st0: 0}
    packed: list[bytes] = [st0]
    stop: list[str | None] = []
    # the rows are C arrays of int64 (8 bytes per entry, not a Python int object each);
    # states are numbered in BFS order, so their depth (the fewest loops from the start)
    # never decreases; with a horizon a batch holds states of one depth
    ends = [1]  # ends[d]: the end of depth d (known once depth d - 1 is expanded)
    cut = array("q")
    try:
        return _breadth_first(space, engine, index, packed, stop, max_states, max_seconds,
                              seconds, map_name, clock, on_progress, horizon, ends, cut, t0)
    except StateSpaceTooLarge as exc:
        if horizon is None:
            raise
        sizes = np.diff([0, *ends]).tolist()
        growth = f" (x{sizes[-1] / sizes[-2]:.2g} in the last loop)" if len(sizes) > 2 else ""
        raise StateSpaceTooLarge(
            f"{exc}; building to horizon {horizon}, states per loop 0..{len(sizes) - 1}: "
            f"{', '.join(map(str, sizes))}{growth}") from None


def _breadth_first(space: CompiledSpace, engine: Engine, index: dict[bytes, int],
                   packed: list[bytes], stop: list[str | None], max_states: int | None,
                   max_seconds: float | None, seconds: bool, map_name: str | None,
                   clock: Callable[[], float],
                   on_progress: Callable[[int, int], None] | None, horizon: int | None,
                   ends: list[int], cut: array, t0: float) -> MarkovChain:
    """The exploration loop of :func:`_explore` (``ends``: the ends of the depths found)."""
    indptr, indices, numer, denom = array("q", [0]), array("q"), array("q"), array("q")
    loop_seconds = array("d")
    leaves_run = 0
    lcm, gcd, fsum = math.lcm, math.gcd, math.fsum
    s = 0  # the next state to expand
    while s < len(packed):
        end, probe = s + BATCH, None
        if horizon is not None:
            if s >= ends[-1]:
                ends.append(len(packed))
            end = min(end, ends[-1])
            probe = 0 if len(ends) - 1 >= horizon else None
        compiling = not expand.signatures  # numba compiles (or loads) it in this call
        t_call = clock()
        done = space.expand(packed[s:end], probe)
        if compiling:  # the compile is not the exploration's time (nor its limit's)
            t0 += clock() - t_call
        codes, counts = space.codes[:done].tolist(), space.counts[:done].tolist()
        offs = (space.offsets[:sum(counts) + 1] * 4).tolist()
        dens_all = space.dens[:len(offs) - 1].tolist()
        secs_all = space.secs[:len(offs) - 1].tolist() if seconds else []
        buf = space.out[:space.offsets[len(offs) - 1]].tobytes()
        k0 = 0
        for b in range(done):
            if on_progress is not None and s % PROGRESS_EVERY == 0:
                on_progress(s, len(packed))
            nl = counts[b]
            leaves_run += max(1, nl)
            if codes[b]:
                stop.append(_STOPS[codes[b]])
                if codes[b] == 4:
                    cut.append(s)
                indices.append(s)
                numer.append(1)
                denom.append(1)
                indptr.append(len(indices))
                loop_seconds.append(0.0)
                s += 1
                continue
            stop.append(None)
            if nl == 1:  # one outcome: probability 1
                key = buf[offs[k0]:offs[k0 + 1]]
                t = index.get(key)
                if t is None:
                    t = _new(key, index, packed, max_states, len(stop))
                indices.append(t)
                numer.append(1)
                denom.append(1)
                indptr.append(len(indices))
                if seconds:
                    loop_seconds.append(secs_all[k0])
                k0 += 1
                s += 1
                continue
            dens = dens_all[k0:k0 + nl]
            L = lcm(*dens)
            row: dict[int, int] = {}
            for k in range(k0, k0 + nl):
                key = buf[offs[k]:offs[k + 1]]
                t = index.get(key)
                if t is None:
                    t = _new(key, index, packed, max_states, len(stop))
                row[t] = row.get(t, 0) + L // dens_all[k]
            if seconds:
                loop_seconds.append(fsum(x * (L // d) for x, d in
                                         zip(secs_all[k0:k0 + nl], dens, strict=True)) / L)
            k0 += nl
            g = gcd(L, *row.values())
            for t in sorted(row):
                indices.append(t)
                numer.append(row[t] // g)
            denom.append(L // g)
            indptr.append(len(indices))
            s += 1
        if max_seconds is not None and clock() - t0 > max_seconds:
            raise StateSpaceTooLarge(
                f"exploration passed {max_seconds:g} s with {len(packed)} states found "
                f"({len(stop)} expanded); the chain is too large for this limit")
    mean_bytes = sum(len(p) for p in packed) / len(packed)
    as_np = np.frombuffer
    return MarkovChain(
        states=PackedStates(space, packed),  # type: ignore[arg-type]
        indptr=as_np(indptr, dtype=np.int64).copy(), indices=as_np(indices, dtype=np.int64).copy(),
        numer=as_np(numer, dtype=np.int64).copy(), denom=as_np(denom, dtype=np.int64).copy(),
        stop=stop, algorithm=engine.variant.name, situation=engine.situation,
        robots=len(engine.robots), map_name=map_name or engine.world.map_name,
        symmetry=space.symmetry, seconds=clock() - t0, leaves=leaves_run,
        info={"targets": len(engine.world.targets), "explorer": "compiled",
              "state_bytes": round(mean_bytes, 1)},
        loop_seconds=as_np(loop_seconds, dtype=np.float64).copy() if seconds else None,
        horizon=horizon, cut=None if horizon is None else cut_mask(len(packed), cut))


def _new(key: bytes, index: dict[bytes, int], packed: list[bytes], max_states: int | None,
         expanded: int) -> int:
    """Number a newly found state (refused past ``max_states``)."""
    t = len(packed)
    index[key] = t
    packed.append(key)
    if max_states is not None and t >= max_states:
        raise StateSpaceTooLarge(
            f"the chain has more than {max_states} states (explored {expanded} of "
            f"{len(packed)} found so far); raise --max-states or use a smaller map or fewer "
            f"robots")
    return t


def build_chain_compiled(search_map: SearchMap | World, params: Params | None = None, *,
                         robots: int = 1, algorithm: str | Variant = "s3", situation: int = 1,
                         starts: Sequence[Vertex] | None = None,
                         max_states: int | None = 200_000, max_seconds: float | None = None,
                         symmetry: bool = True, seconds: bool = False,
                         clock: Callable[[], float] = time.perf_counter,
                         horizon: int | None = None) -> MarkovChain:
    """markov.chain.build_chain on the compiled explorer (same parameters, same chain)."""
    if isinstance(search_map, World):
        world = search_map
    else:
        world = World.build(search_map, params or Params(), robots=robots)
    engine = Engine(world, robots=robots, situation=situation, variant=get_variant(algorithm),
                    starts=starts)
    return compiled_chain_from_engine(engine, max_states=max_states, max_seconds=max_seconds,
                                      symmetry=symmetry, seconds=seconds, clock=clock,
                                      horizon=horizon)
