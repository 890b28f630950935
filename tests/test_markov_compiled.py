"""The compiled explorer (kernel/chain.py) builds the explicit explorer's chain (markov/chain.py).

Same states (decoded to StateKeys) in the same breadth-first order, the same exact transition
probabilities (numerators and denominators), the same stops, the same loop counts, and with
``seconds=True`` the same loop seconds, bit for bit: on the built-in examples, every variant,
both situations, 1-3 robots, with and without the relabelling symmetry, with headings that
matter, with budgets that leave searches open, on the trap hunt's examples, and on random
small maps.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from trisearch.algorithm import Engine, World, simulate
from trisearch.errors import InputError
from trisearch.kernel.chain import build_chain_compiled, compiled_chain_from_engine
from trisearch.markov import StateSpaceTooLarge, analyse, build_chain, chain_from_engine, example
from trisearch.markov.chain import MarkovChain
from trisearch.markov.examples import head_on_meeting
from trisearch.markov.hunt import HuntCase, graph_map, hunt_case
from trisearch.markov.states import headings_matter
from trisearch.params import Params

pytestmark = pytest.mark.spec("Compiled chain explorer")

ALGORITHMS = ("s1", "s2", "s3", "s3-replan", "s3-first-tie", "s3-choose-budget")


def assert_same_chain(a: MarkovChain, b: MarkovChain) -> None:
    """Identical chains: states in order, CSR rows, exact probabilities, stops, loop seconds."""
    assert a.n_states == b.n_states
    assert list(a.states) == list(b.states)
    assert a.indptr.tolist() == b.indptr.tolist()
    assert a.indices.tolist() == b.indices.tolist()
    assert a.numer.tolist() == b.numer.tolist()
    assert a.denom.tolist() == b.denom.tolist()
    assert a.stop == b.stop
    assert a.leaves == b.leaves
    assert (a.loop_seconds is None) == (b.loop_seconds is None)
    if a.loop_seconds is not None:
        assert a.loop_seconds.tobytes() == b.loop_seconds.tobytes()


def both(*args: object, **kw: object) -> tuple[MarkovChain, MarkovChain]:
    kw.setdefault("max_states", 6000)
    return build_chain(*args, **kw), build_chain_compiled(*args, **kw)  # type: ignore[arg-type]


CASES = [(name, alg, sit, robots) for name in ("path-3", "path-4", "path-5-target", "path-5-two",
                                                "hexagon", "strip", "room")
         for alg in ALGORITHMS for sit in (1, 2) for robots in (1, 2)]


@pytest.mark.parametrize(("name", "alg", "sit", "robots"), CASES)
def test_examples_give_the_same_chain(name: str, alg: str, sit: int, robots: int) -> None:
    m, p = example(name)
    try:
        a, b = both(m, p, robots=robots, algorithm=alg, situation=sit)
    except StateSpaceTooLarge:
        pytest.skip("too large for the explicit explorer here")
    except InputError:
        pytest.skip("the map has fewer start places")
    assert_same_chain(a, b)


@pytest.mark.parametrize(("alg", "sit"), [("s3", 1), ("s3", 2), ("s1", 2), ("s3-replan", 2)])
def test_three_robots_and_no_symmetry(alg: str, sit: int) -> None:
    m, p = example("room")
    for symmetry in (True, False):
        a, b = both(m, p, robots=3, algorithm=alg, situation=sit, symmetry=symmetry)
        assert_same_chain(a, b)


def test_open_searches_and_headings_that_matter() -> None:
    """A check rate of 0.5/s: one check per movement phase, so the headings are in the
    states (markov/states.headings_matter) and searches stay open across loops."""
    m = graph_map(tuple((i, 0) for i in range(7)) + ((0, 1), (1, 1), (2, 1)), "l-room")
    for params in (Params(check_rate=0.5), Params(max_bfs_checks=1), Params(check_rate=3.0)):
        w = World.build(m, params, robots=2)
        eng = Engine(w, robots=2, situation=2, starts=[(0, 0), (6, 0)])
        a = chain_from_engine(eng, max_states=20000)
        b = compiled_chain_from_engine(eng, max_states=20000)
        assert_same_chain(a, b)
        keys = list(a.states)
        assert any(rk[3] is not None for key in keys for rk in key[0])  # open searches
        if params.check_rate == 0.5:
            assert headings_matter(eng)
            assert len({rk[6] for key in keys for rk in key[0]}) > 1  # headings held


def test_the_trap_hunts_examples() -> None:
    for variant in ("s3", "s3-replan"):  # the head-on meeting: a trap for s3
        a = chain_from_engine(head_on_meeting(variant))
        b = compiled_chain_from_engine(head_on_meeting(variant))
        assert_same_chain(a, b)
        assert analyse(b).absorbing_with_probability_1 is (variant == "s3-replan")
    # the hunt's smallest trap: s3-replan with a starved budget of 2 in a room with a
    # 3-vertex dead end (closing note of issue 19: 43 states, P(absorbed) = 0.875)
    room = tuple((i, j) for i in range(3) for j in range(3)) + ((3, 1), (4, 1), (5, 1))
    for alg in ("s3", "s3-replan"):
        case = HuntCase("rooms", "dead-end", room, 2, ((0, 0), (2, 2)), 2, 2, False, alg)
        a = hunt_case(case, Params(), keep_chain=True).chain
        w = World.build(graph_map(room, "dead-end"), Params(max_bfs_checks=2))
        eng = Engine(w, robots=2, situation=2, variant=alg, starts=[(0, 0), (2, 2)])
        assert a is not None
        assert_same_chain(a, compiled_chain_from_engine(eng))


def test_loop_seconds_are_the_same_and_give_the_mean_search_time() -> None:
    m, p = example("room")
    a, b = both(m, p, robots=2, algorithm="s3", situation=2, seconds=True)
    assert_same_chain(a, b)
    assert b.loop_seconds is not None and (b.loop_seconds[~b.absorbing] > p.t_c).all()
    exact = _expected_reward(b, b.loop_seconds)
    runs = [simulate(m, p, robots=2, algorithm="s3", situation=2, seed=s).search_time
            for s in range(300)]
    se = np.std(runs) / math.sqrt(len(runs))
    assert abs(np.mean(runs) - exact) < 4 * se + 1e-9


def _expected_reward(chain: MarkovChain, reward: np.ndarray) -> float:
    from scipy.sparse import identity
    from scipy.sparse.linalg import spsolve

    t = np.flatnonzero(~chain.absorbing)
    Q = chain.matrix()[t][:, t]
    x = spsolve((identity(t.size, format="csc") - Q).tocsc(), reward[t])
    return float(np.atleast_1d(x)[0])


@st.composite
def small_graphs(draw: st.DrawFn) -> tuple[tuple, int]:
    """A connected set of 4-9 lattice vertices grown from (0, 0) (a random polyhex)."""
    size = draw(st.integers(4, 9))
    vs = [(0, 0)]
    offsets = ((1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1))
    while len(vs) < size:
        v = vs[draw(st.integers(0, len(vs) - 1))]
        d = offsets[draw(st.integers(0, 5))]
        w = (v[0] + d[0], v[1] + d[1])
        if w not in vs:
            vs.append(w)
    return tuple(vs), draw(st.integers(1, 3))


@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.large_base_example])
@given(small_graphs(), st.sampled_from(ALGORITHMS), st.sampled_from((1, 2)),
       st.sampled_from(("auto", None, 1, 2)), st.booleans())
def test_random_small_maps(graph: tuple[tuple, int], alg: str, sit: int,
                           budget: int | str | None, symmetry: bool) -> None:
    vs, robots = graph
    robots = min(robots, len(vs) - 1)
    target = (vs[-1],) if sit == 1 else ()
    p = Params.from_mapping({**Params().to_dict(), "max_bfs_checks": budget})
    w = World.build(graph_map(vs, "random", targets=target), p)
    starts = sorted(w.V_a)[:robots]
    try:
        a, b = both(w, robots=robots, algorithm=alg, situation=sit, starts=starts,
                    symmetry=symmetry, max_states=3000)
    except StateSpaceTooLarge:
        return
    assert_same_chain(a, b)


def test_failures_and_s3_robust_are_refused_and_auto_takes_the_explicit_explorer(
        capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from trisearch.algorithm.faults import Faults, parse_failure
    from trisearch.cli.main import main

    m, p = example("room")
    w = World.build(m, p, robots=2)
    faulty = Engine(w, robots=2, situation=2, faults=Faults(failures=(parse_failure("0@1"),)))
    with pytest.raises(InputError, match="no failures: use --explorer explicit"):
        compiled_chain_from_engine(faulty)
    with pytest.raises(InputError, match="no s3-robust rules"):
        compiled_chain_from_engine(Engine(w, robots=2, situation=2, variant="s3-robust"))
    assert main(["markov", "--example", "room", "--robots", "2", "--situation", "2", "--fail",
                 "0@1:stay", "--no-storm", "--quiet", "--json"]) in (0, 1)  # 1: traps
    assert json.loads(capsys.readouterr().out)["explorer"] == "explicit"
    assert main(["markov", "--example", "room", "--robots", "2", "--situation", "2", "--fail",
                 "0@1:stay", "--no-storm", "--quiet", "--explorer", "compiled"]) == 2
