"""Checks on the built chain: absorption, N = (I - Q)^-1, moments, the time law.

* **Absorption**: every state that can reach an absorbing state is found by a reverse search
  from the absorbing states (scipy.sparse.csgraph).  The others are *traps*: a trap is
  reachable from the start (every state is), so absorption then has probability < 1 and
  Theorem 3.1 fails for this chain; the closed classes among the traps are the counterexample.
* **Expected loops and variance** (no traps): with Q the transient block of P and
  N = (I - Q)^-1, t = N 1 and Var = (2N - I) t - t*t, each from one sparse LU factorisation
  (``scipy.sparse.linalg.splu`` in the states' breadth-first order), never by inverting.
* **Distribution of the absorption time** T (the number of loops, ``RunResult.loops``):
  P(T <= k) by pushing the start distribution through P.

Example
-------
>>> from trisearch.markov import build_chain, example
>>> a = analyse(build_chain(*example("path-4"), robots=1, algorithm="s1", situation=2))
>>> round(a.variance, 9), float(a.cdf[4])
(6.25, 0.5)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import networkx as nx
import numpy as np

from trisearch.markov.chain import SUCCESS, MarkovChain
from trisearch.markov.states import describe_state

__all__ = ["ChainAnalysis", "analyse", "fundamental_matrix", "reachability", "trap_report"]


@dataclass
class ChainAnalysis:
    """What :func:`analyse` found (values are for the initial state 0)."""

    n_states: int
    n_transitions: int
    n_absorbing: int
    traps: np.ndarray  # states from which no absorbing state is reachable
    trap_classes: list[list[int]]  # closed classes of traps (bottom SCCs)
    absorption_probability: float  # P(F absorbed)
    success_probability: float  # P(F absorbed by eq. (2) or (3)): every target detected
    expected_loops: float  # E[T], inf when absorption probability < 1
    variance: float  # Var[T]
    cdf: np.ndarray  # cdf[k] = P(T <= k)
    expected_per_state: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    stop_reasons: dict[str, int] = field(default_factory=dict)  # absorbing states per reason
    seconds: float = 0.0
    #: the chain's horizon (MarkovChain.horizon): then only ``cdf`` (to k = horizon) is known;
    #: absorption, traps and the moments are not (nan, no traps listed)
    horizon: int | None = None

    @property
    def absorbing_with_probability_1(self) -> bool:
        """Every reachable state can reach an absorbing state (so absorption w.p. 1); False
        for a chain cut at a horizon (undecided)."""
        return self.traps.size == 0 and self.horizon is None

    @property
    def std(self) -> float:
        """Standard deviation of T."""
        v = self.variance
        return math.sqrt(v) if math.isfinite(v) or math.isnan(v) else math.inf

    def to_dict(self) -> dict[str, object]:
        """JSON-ready summary (without per-state vectors)."""
        def num(x: float) -> float | str | None:
            return None if math.isnan(x) else x if math.isfinite(x) else "inf"

        return {
            "states": self.n_states, "transitions": self.n_transitions,
            "absorbing_states": self.n_absorbing, "stop_reasons": self.stop_reasons,
            "trap_states": int(self.traps.size),
            "trap_classes": [len(c) for c in self.trap_classes],
            "absorbing_with_probability_1": self.absorbing_with_probability_1,
            "absorption_probability": num(self.absorption_probability),
            "success_probability": num(self.success_probability),
            "expected_loops": num(self.expected_loops), "variance": num(self.variance),
            "cdf": [float(x) for x in self.cdf],
            "seconds": round(self.seconds, 6), "horizon": self.horizon,
        }


def reachability(chain: MarkovChain) -> np.ndarray:
    """Boolean mask: which states can reach an absorbing state (a breadth-first search from
    the absorbing states over the reversed edges, scipy.sparse.csgraph: linear in the
    transitions, for chains of 10^6 states)."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import breadth_first_order

    n = chain.n_states
    src = np.repeat(np.arange(n, dtype=np.int64), np.diff(chain.indptr))
    sinks = np.flatnonzero(chain.absorbing)
    # reversed edges t -> s, plus a virtual state n with an edge to every absorbing state
    rows = np.concatenate([chain.indices, np.full(sinks.size, n, dtype=np.int64)])
    cols = np.concatenate([src, sinks])
    g = csr_matrix((np.ones(rows.size, dtype=np.int8), (rows, cols)), shape=(n + 1, n + 1))
    order = breadth_first_order(g, n, directed=True, return_predecessors=False)
    mask = np.zeros(n + 1, dtype=bool)
    mask[order] = True
    return mask[:n]


def _trap_classes(chain: MarkovChain, traps: np.ndarray) -> list[list[int]]:
    if traps.size == 0:
        return []
    g = nx.DiGraph()
    g.add_nodes_from(traps.tolist())
    tset = set(traps.tolist())
    g.add_edges_from((s, t) for s, t in chain.edges() if s in tset)
    cond = nx.condensation(g)
    out = [sorted(cond.nodes[c]["members"]) for c in cond if cond.out_degree(c) == 0]
    return sorted(out, key=lambda c: c[0])


def analyse(chain: MarkovChain, *, distribution: bool = True, tail: float = 1e-12,
            horizon: int = 100_000) -> ChainAnalysis:
    """Absorption, E[T], Var[T] and P(T <= k) for ``chain`` (see module docstring).

    The distribution is computed until P(T > k) among absorbable mass is below ``tail`` or
    for ``horizon`` loops; ``distribution=False`` skips it.  A chain cut at a horizon
    (MarkovChain.horizon) gives its exact P(T <= k) for k <= its horizon only.
    """
    if chain.horizon is not None:
        return _analyse_to_horizon(chain, min(horizon, chain.horizon), distribution)
    from scipy.sparse import identity
    from scipy.sparse.linalg import splu

    t0 = time.perf_counter()
    n = chain.n_states
    P = chain.matrix()
    absorbing = chain.absorbing
    good = reachability(chain)
    traps = np.flatnonzero(~good)
    success = np.array([s in SUCCESS for s in chain.stop], dtype=bool)
    trans = np.flatnonzero(good & ~absorbing)  # transient states that can be absorbed
    pos = np.full(n, -1, dtype=np.int64)
    pos[trans] = np.arange(trans.size)
    expected = np.zeros(n)
    var0 = 0.0
    if absorbing[0]:
        p_abs, p_succ, e0 = 1.0, float(success[0]), 0.0
    elif not good[0]:
        p_abs, p_succ, e0 = 0.0, 0.0, math.inf
    else:
        Pt = P[trans]
        Q = Pt[:, trans].tocsc()
        # the states are numbered breadth first, so most transitions go forward and I - Q is
        # nearly triangular: its own order fills less than COLAMD's and factors much faster
        # (2 robots, 5.25x4.5 m room, 2 280 821 states: 7.3 M vs 8.9 M entries in L + U,
        # 1.9 s vs 32.6 s CPU)
        lu = splu((identity(trans.size, format="csc") - Q).tocsc(), permc_spec="NATURAL")
        b = lu.solve(np.asarray(Pt[:, np.flatnonzero(absorbing)].sum(axis=1)).ravel())
        bs = lu.solve(np.asarray(Pt[:, np.flatnonzero(success)].sum(axis=1)).ravel())
        p_abs, p_succ = float(b[0]), float(bs[0])
        if traps.size == 0:
            t = lu.solve(np.ones(trans.size))
            x = lu.solve(t)
            v = 2.0 * x - t - t * t
            expected[trans] = t
            e0, var0 = float(t[0]), float(max(v[0], 0.0))
        else:
            expected[:] = math.inf
            expected[absorbing] = 0.0
            e0, var0 = math.inf, math.inf
    if traps.size:
        expected[traps] = math.inf
        var0 = math.inf
    if p_abs > 1.0 - 1e-12 and traps.size == 0:
        p_abs = 1.0
    cdf = _cdf(P, absorbing, good, tail=tail, horizon=horizon) if distribution else np.zeros(0)
    return ChainAnalysis(
        n_states=n, n_transitions=chain.n_transitions, n_absorbing=int(absorbing.sum()),
        traps=traps, trap_classes=_trap_classes(chain, traps), absorption_probability=p_abs,
        success_probability=p_succ, expected_loops=e0, variance=var0, cdf=cdf,
        expected_per_state=expected, stop_reasons=_reasons(chain),
        seconds=time.perf_counter() - t0)


def _reasons(chain: MarkovChain) -> dict[str, int]:
    """Absorbing states per stop reason."""
    reasons: dict[str, int] = {}
    for s in chain.stop:
        if s is not None:
            reasons[s] = reasons.get(s, 0) + 1
    return reasons


def _analyse_to_horizon(chain: MarkovChain, k: int, distribution: bool) -> ChainAnalysis:
    """P(T <= j), j <= k, of a chain cut at a horizon >= k: every path of at most k loops is
    the whole chain's (markov/chain.MarkovChain.horizon); nothing else is known."""
    t0 = time.perf_counter()
    absorbing = chain.absorbing
    everywhere = np.ones(chain.n_states, dtype=bool)
    cdf = (_cdf(chain.matrix(), absorbing, everywhere, tail=0.0, horizon=k) if distribution
           else np.zeros(0))
    nan = math.nan
    return ChainAnalysis(
        n_states=chain.n_states, n_transitions=chain.n_transitions,
        n_absorbing=int(absorbing.sum()), traps=np.zeros(0, dtype=np.int64), trap_classes=[],
        absorption_probability=nan, success_probability=nan, expected_loops=nan,
        variance=nan, cdf=cdf, expected_per_state=np.full(chain.n_states, nan),
        stop_reasons=_reasons(chain), seconds=time.perf_counter() - t0,
        horizon=chain.horizon)


def _cdf(P, absorbing: np.ndarray, good: np.ndarray, *, tail: float,  # type: ignore[no-untyped-def]
         horizon: int) -> np.ndarray:
    """cdf[k] = P(T <= k) from state 0, until the absorbable mass left is below ``tail``."""
    PT = P.T.tocsr()
    v = np.zeros(P.shape[0])
    v[0] = 1.0
    live = good & ~absorbing
    out = [float(v[absorbing].sum())]
    for _ in range(horizon):
        if v[live].sum() <= tail:
            break
        v = PT @ v
        out.append(float(v[absorbing].sum()))
    return np.asarray(out)


def fundamental_matrix(chain: MarkovChain, *, max_states: int = 4000
                       ) -> tuple[np.ndarray, np.ndarray]:
    """(N, transient) with N = (I - Q)^-1 dense over the ``transient`` state indices.

    Only for small chains without traps (N is dense); raises ``ValueError`` otherwise.
    """
    absorbing = chain.absorbing
    trans = np.flatnonzero(~absorbing)
    if trans.size > max_states:
        raise ValueError(f"fundamental_matrix: {trans.size} transient states > {max_states}")
    if not reachability(chain).all():
        raise ValueError("fundamental_matrix: the chain has traps, I - Q is singular")
    P = chain.matrix().toarray()
    Q = P[np.ix_(trans, trans)]
    return np.linalg.inv(np.eye(trans.size) - Q), trans


def trap_report(chain: MarkovChain, analysis: ChainAnalysis, *, limit: int = 3
                ) -> list[dict[str, object]]:
    """The counterexample: for up to ``limit`` closed trap classes, their size, one state of
    each (decoded), the probability of staying in that state, and a shortest path to it."""
    g = nx.DiGraph()
    g.add_edges_from(chain.edges())
    out = []
    for cls in analysis.trap_classes[:limit]:
        s = cls[0]
        stay = next((float(p) for t, p in chain.row(s) if t == s), 0.0)
        path = nx.shortest_path(g, 0, s)
        out.append({"class_size": len(cls), "state": s, "self_loop_probability": stay,
                    "loops_from_start": len(path) - 1, "description":
                    describe_state(chain.states[s])})
    return out
