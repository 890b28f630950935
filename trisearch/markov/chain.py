"""Theorem 3.1's chain, built exactly: every reachable joint state and its one-loop transitions.

The algorithm is not copied here.  For every state the engine itself runs one loop
(:meth:`Engine.step`) with a *scripted chooser*: robots choose in the engine's choosing order,
each from the support of the engine's own :class:`~trisearch.algorithm.choose.Choice`, which
is uniform (eq. (1)).  A depth-first enumeration replays the loop once per combination of the
robots' sequential choices (a later robot sees the earlier choices, so its support may depend on
them); a combination's probability is the product of ``1 / |support|``.  A state whose loop
stops (eq. (2) or (3), or "undetectable") is absorbing: it gets a self-loop of probability 1.
Explicit robot failures (faults.py) are part of the state (states.py); a run that cannot go on
then has recurrent states that never absorb (the ``deadlock`` stop of a run needs its history,
which a state does not hold).

Probabilities are exact: each row is stored as integer numerators over one common
denominator, and the row sums are checked to be exactly 1.

Example
-------
>>> from trisearch.markov.examples import example
>>> chain = build_chain(*example("path-4"), robots=1, algorithm="s1", situation=2)
>>> chain.n_states, chain.n_absorbing
(10, 2)
"""

from __future__ import annotations

import gc
import math
import time
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from trisearch.algorithm.choose import Choice
from trisearch.algorithm.faults import Faults
from trisearch.algorithm.loop import Engine
from trisearch.algorithm.variants import Variant, get_variant
from trisearch.algorithm.world import World
from trisearch.errors import InputError
from trisearch.grid import Vertex
from trisearch.maps.model import SearchMap
from trisearch.markov.states import StateCodec, StateKey, template
from trisearch.params import Params

__all__ = ["MarkovChain", "StateSpaceTooLarge", "build_chain", "chain_from_engine",
           "check_chain_engine", "cut_mask", "loop_distribution"]

#: Stop reasons whose absorbing states mean "all targets detected" (Theorem 3.1).
SUCCESS = ("targets", "explored")
#: chain_from_engine reports its progress every this many expanded states.
PROGRESS_EVERY = 500


class StateSpaceTooLarge(InputError):
    """The exploration passed ``max_states`` (or ``max_seconds``): refused, not hung."""


@dataclass
class MarkovChain:
    """A finite DTMC over loops; state 0 is the initial state.

    ``indptr``/``indices``/``numer`` are the rows in CSR form: row ``s`` goes to
    ``indices[indptr[s]:indptr[s+1]]`` with probabilities ``numer[...] / denom[s]``.
    ``stop[s]`` is the stop reason of an absorbing state (a key of ``loop.STOP_REASONS``),
    else ``None``.
    """

    states: list[StateKey]
    indptr: np.ndarray
    indices: np.ndarray
    numer: np.ndarray
    denom: np.ndarray
    stop: list[str | None]
    algorithm: str
    situation: int
    robots: int
    map_name: str = "map"
    symmetry: bool = True
    seconds: float = 0.0
    leaves: int = 0  # loops run by the engine during exploration
    info: dict[str, object] = field(default_factory=dict)
    #: expected seconds of a loop from each state (t_c + the slowest move, §3.3; 0 when
    #: absorbing), when built with ``seconds=True`` (headings kept in the states); else None
    loop_seconds: np.ndarray | None = None
    #: built to this many loops (breadth-first depth), else None (the whole chain): a state
    #: first reached at depth ``horizon`` that does not stop keeps no outgoing transitions (a
    #: self-loop of probability 1, not absorbing, in ``cut``).  Every path of at most
    #: ``horizon`` loops from the start, and its probability, is the whole chain's, so a
    #: property bounded by ``horizon`` loops (F<=k, U<=k, C<=k with k <= horizon) is exact.
    horizon: int | None = None
    #: mask of the states cut at the horizon (None without a horizon)
    cut: np.ndarray | None = None

    @property
    def n_states(self) -> int:
        """Number of reachable states."""
        return len(self.states)

    @property
    def n_transitions(self) -> int:
        """Number of non-zero transition probabilities (self-loops of absorbing states too)."""
        return int(self.indices.size)

    @property
    def absorbing(self) -> np.ndarray:
        """Boolean mask of absorbing states."""
        return np.array([s is not None for s in self.stop], dtype=bool)

    @property
    def n_absorbing(self) -> int:
        """Number of absorbing states."""
        return int(self.absorbing.sum())

    @property
    def probabilities(self) -> np.ndarray:
        """Transition probabilities as floats, aligned with ``indices``."""
        counts = np.diff(self.indptr)
        return self.numer / np.repeat(self.denom, counts)

    def row(self, s: int) -> list[tuple[int, Fraction]]:
        """Successors of state ``s`` with exact probabilities."""
        a, b = int(self.indptr[s]), int(self.indptr[s + 1])
        d = int(self.denom[s])
        return [(int(self.indices[k]), Fraction(int(self.numer[k]), d)) for k in range(a, b)]

    def matrix(self):  # type: ignore[no-untyped-def]
        """The transition matrix P as a ``scipy.sparse.csr_matrix``."""
        from scipy.sparse import csr_matrix

        n = self.n_states
        return csr_matrix((self.probabilities, self.indices, self.indptr), shape=(n, n))

    def edges(self) -> list[tuple[int, int]]:
        """All (source, target) pairs with positive probability."""
        src = np.repeat(np.arange(self.n_states), np.diff(self.indptr))
        return list(zip(src.tolist(), self.indices.tolist(), strict=True))


def loop_distribution(engine: Engine) -> tuple[str | None, list[tuple[Engine, int]]]:
    """All outcomes of one loop from ``engine``'s state: ``(stop, [(engine after, 1/p), ...])``.

    ``engine`` is not changed.  Each outcome is one combination of the robots' sequential
    choices, enumerated depth first by replaying :meth:`Engine.step` with a choice script;
    its probability is ``1 / denominator``.  If the loop stops, the list is empty and ``stop``
    is the reason.
    """
    codec = StateCodec(template(engine), symmetry=False)
    key = codec.key(engine)
    stop, leaves = _expand(codec.restore, key)
    return stop, leaves


def _expand(restore: Callable[[StateKey], Engine], key: StateKey
            ) -> tuple[str | None, list[tuple[Engine, int]]]:
    leaves: list[tuple[Engine, int]] = []
    stack: list[tuple[int, ...]] = [()]
    while stack:
        script = stack.pop()
        eng = restore(key)
        taken: list[int] = []
        sizes: list[int] = []
        fresh: list[int] = []

        def chooser(_k: int, _i: int, c: Choice, script: tuple[int, ...] = script,
                    taken: list[int] = taken, sizes: list[int] = sizes,
                    fresh: list[int] = fresh) -> int:
            n = len(c.support)
            d = len(taken)
            if d < len(script):
                v = script[d]
            else:
                v = 0
                fresh.append(n)
            taken.append(v)
            sizes.append(n)
            return v

        rec = eng.step(chooser)
        if rec.stop is not None:
            if script:  # pragma: no cover - a loop replays its draws deterministically
                raise RuntimeError("a replayed loop stopped after its first run did not")
            return rec.stop, []
        den = math.prod(sizes)
        leaves.append((eng, den))
        base = len(script)
        for off, n in enumerate(fresh):
            d = base + off
            prefix = tuple(taken[:d])
            for alt in range(1, n):
                stack.append(prefix + (alt,))
    return None, leaves


def check_chain_engine(engine: Engine, max_states: int | None,
                       horizon: int | None = None) -> None:
    """The errors both explorers give: a bad ``max_states`` or ``horizon``, drawn faults
    (failure rates and lost messages)."""
    if max_states is not None and (isinstance(max_states, bool) or max_states < 1):
        raise InputError(f"max_states must be a positive integer or None, got {max_states!r}")
    if horizon is not None and (isinstance(horizon, bool) or not isinstance(horizon, int)
                                or horizon < 0):
        raise InputError(f"horizon must be a non-negative integer or None, got {horizon!r}")
    faults = getattr(engine, "faults", None)
    if faults is not None and (faults.fail_rate > 0 or faults.message_loss > 0):
        raise InputError("the exact chain takes explicit failures only (--fail ROBOT@LOOP:MODE); "
                         "failure rates and lost messages are drawn per loop, which its states "
                         "do not hold")


def chain_from_engine(engine: Engine, *, max_states: int | None = 200_000,
                      max_seconds: float | None = None, symmetry: bool = True,
                      seconds: bool = False, map_name: str | None = None,
                      clock: Callable[[], float] = time.perf_counter,
                      on_progress: Callable[[int, int], None] | None = None,
                      horizon: int | None = None) -> MarkovChain:
    """Explore every state reachable from ``engine``'s current state (breadth first).

    ``engine`` is not changed; its loop cap is ignored (the chain has none).  Raises
    :class:`StateSpaceTooLarge` when more than ``max_states`` states are found or the
    exploration runs longer than ``max_seconds`` on ``clock`` (wall time by default;
    ``time.process_time`` measures CPU time, steadier on a loaded machine).  The cyclic
    garbage collector is paused meanwhile (the states are acyclic; it would rescan them all).
    ``on_progress(expanded, found)`` is called every ``PROGRESS_EVERY`` expanded states.
    ``seconds=True`` keeps every robot's heading in the states and fills
    :attr:`MarkovChain.loop_seconds` (the reward ``seconds``).  ``horizon=k`` builds the
    chain to breadth-first depth k only (:attr:`MarkovChain.horizon`): exact for properties
    bounded by k loops.
    """
    check_chain_engine(engine, max_states, horizon)
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        return _explore(engine, max_states, max_seconds, symmetry, map_name, clock,
                        on_progress, seconds, horizon)
    finally:
        if was_enabled:
            gc.enable()


def _explore(engine: Engine, max_states: int | None, max_seconds: float | None,
             symmetry: bool, map_name: str | None, clock: Callable[[], float],
             on_progress: Callable[[int, int], None] | None = None,
             seconds: bool = False, horizon: int | None = None) -> MarkovChain:
    t0 = clock()
    codec = StateCodec(template(engine), symmetry=symmetry, keep_headings=seconds)
    key0 = codec.key(engine)
    index: dict[StateKey, int] = {key0: 0}
    states: list[StateKey] = [key0]
    stop: list[str | None] = []
    indptr = [0]
    indices: list[int] = []
    numer: list[int] = []
    denom: list[int] = []
    leaves_run = 0
    loop_seconds: list[float] = []
    depth = [0]  # breadth-first depth: the fewest loops from the start
    cut: list[int] = []
    queue: deque[int] = deque([0])
    restore, keyf = codec.restore, codec.key
    while queue:
        s = queue.popleft()  # states are numbered in BFS order, so s == len(stop)
        reason, leaves = _expand(restore, states[s])
        if on_progress is not None and s % PROGRESS_EVERY == 0:
            on_progress(s, len(states))
        leaves_run += max(1, len(leaves))
        stop.append(reason)
        if reason is None and horizon is not None and depth[s] >= horizon:
            cut.append(s)  # reached at the horizon: its successors lie beyond it
            leaves = []
        if not leaves:  # absorbing, or cut
            indices.append(s)
            numer.append(1)
            denom.append(1)
            indptr.append(len(indices))
            loop_seconds.append(0.0)
            continue
        L = math.lcm(*(d for _, d in leaves))
        if seconds:  # order-free, so that the compiled explorer gets the same float
            loop_seconds.append(math.fsum(eng.time * (L // d) for eng, d in leaves) / L)
        row: dict[int, int] = {}
        for eng, d in leaves:
            k = keyf(eng)
            t = index.get(k)
            if t is None:
                t = len(states)
                index[k] = t
                states.append(k)
                depth.append(depth[s] + 1)
                queue.append(t)
                if max_states is not None and len(states) > max_states:
                    raise StateSpaceTooLarge(
                        f"the chain has more than {max_states} states (explored "
                        f"{len(stop)} of {len(states)} found so far); raise --max-states or "
                        f"use a smaller map or fewer robots")
            row[t] = row.get(t, 0) + L // d
        if sum(row.values()) != L:  # pragma: no cover - a broken enumeration
            raise RuntimeError(f"state {s}: transition probabilities sum to "
                               f"{Fraction(sum(row.values()), L)}, not 1")
        g = math.gcd(L, *row.values())
        for t in sorted(row):
            indices.append(t)
            numer.append(row[t] // g)
        denom.append(L // g)
        indptr.append(len(indices))
        if max_seconds is not None and clock() - t0 > max_seconds:
            raise StateSpaceTooLarge(
                f"exploration passed {max_seconds:g} s with {len(states)} states found "
                f"({len(stop)} expanded); the chain is too large for this limit")
    eng = engine
    return MarkovChain(
        states=states, indptr=np.asarray(indptr, dtype=np.int64),
        indices=np.asarray(indices, dtype=np.int64), numer=np.asarray(numer, dtype=np.int64),
        denom=np.asarray(denom, dtype=np.int64), stop=stop, algorithm=eng.variant.name,
        situation=eng.situation, robots=len(eng.robots),
        map_name=map_name or eng.world.map_name, symmetry=codec.symmetry,
        seconds=clock() - t0, leaves=leaves_run, info={"targets": len(eng.world.targets)},
        loop_seconds=np.asarray(loop_seconds) if seconds else None, horizon=horizon,
        cut=None if horizon is None else cut_mask(len(states), cut))


def cut_mask(n: int, members: Sequence[int]) -> np.ndarray:
    """Boolean mask over ``n`` states, True at ``members``."""
    out = np.zeros(n, dtype=bool)
    out[np.asarray(members, dtype=np.int64)] = True
    return out


def build_chain(search_map: SearchMap | World, params: Params | None = None, *, robots: int = 1,
                algorithm: str | Variant = "s3", situation: int = 1,
                starts: Sequence[Vertex] | None = None, max_states: int | None = 200_000,
                max_seconds: float | None = None, symmetry: bool = True,
                seconds: bool = False,
                clock: Callable[[], float] = time.perf_counter,
                faults: Faults | None = None, horizon: int | None = None) -> MarkovChain:
    """The chain of Theorem 3.1 for a map (or a prebuilt :class:`World`) from its start state.

    Parameters are those of :func:`~trisearch.algorithm.loop.simulate`; see
    :func:`chain_from_engine` for the limits.  ``faults``: explicit robot failures only
    (states.py keeps who is down).
    """
    if isinstance(search_map, World):
        world = search_map
    else:
        world = World.build(search_map, params or Params(), robots=robots)
    engine = Engine(world, robots=robots, situation=situation, variant=get_variant(algorithm),
                    starts=starts, faults=faults)
    return chain_from_engine(engine, max_states=max_states, max_seconds=max_seconds,
                             symmetry=symmetry, seconds=seconds, clock=clock, horizon=horizon)
