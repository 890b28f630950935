"""A chain built to a horizon of k loops is exact for properties bounded by k loops.

``horizon=k`` (MarkovChain.horizon) keeps the breadth-first prefix of the whole chain: the
states at depth <= k, the same rows for those of depth < k, and the states first reached at
depth k that do not stop cut to sinks.  Checked for every k on small maps, both explorers:
the truncated chain is that prefix, P(T <= j) for j <= k is the whole chain's, and Storm's
P=? [F<=k "done"] and [!"collision" U<=k "done"] on it equal Storm's on the whole chain.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from trisearch.cli.main import main
from trisearch.errors import InputError
from trisearch.kernel.chain import build_chain_compiled
from trisearch.markov import analyse, build_chain, example
from trisearch.markov.chain import MarkovChain
from trisearch.markov.pctl import check_properties, property_bound

pytestmark = pytest.mark.spec("Chain built to a horizon")

CASES = [("hexagon", "s3", 2, 1), ("strip", "s3", 2, 1), ("room", "s1", 2, 1),
         ("room-6x3", "s3", 1, 1), ("room-6x3", "s3-replan", 2, 2), ("path-5-target", "s2", 1, 1),
         ("room", "s3", 2, 3)]


def depths(chain: MarkovChain) -> np.ndarray:
    """Breadth-first depth of every state (states are numbered in BFS order)."""
    d = np.full(chain.n_states, -1)
    d[0] = 0
    for s in range(chain.n_states):
        for t in chain.indices[chain.indptr[s]:chain.indptr[s + 1]]:
            if d[t] < 0:
                d[t] = d[s] + 1
    return d


def assert_prefix(cut: MarkovChain, full: MarkovChain, depth: np.ndarray, k: int) -> None:
    n = int((depth <= k).sum())
    assert cut.n_states == n and list(cut.states) == list(full.states)[:n]
    assert cut.horizon == k and cut.cut is not None
    for s in range(n):
        if depth[s] < k or full.absorbing[s]:
            assert cut.row(s) == full.row(s) and cut.stop[s] == full.stop[s]
            assert not cut.cut[s]
        else:  # first reached at loop k, does not stop: a sink outside "absorbed"
            assert cut.cut[s] and cut.stop[s] is None and cut.row(s) == [(s, 1)]


@pytest.mark.parametrize(("name", "alg", "sit", "robots"), CASES)
def test_truncated_chain_is_the_prefix_and_keeps_the_bounded_law(name: str, alg: str, sit: int,
                                                                  robots: int) -> None:
    m, p = example(name)
    kw = {"robots": robots, "algorithm": alg, "situation": sit, "max_states": 20_000}
    full = build_chain_compiled(m, p, **kw)
    depth = depths(full)
    cdf = analyse(full, horizon=int(depth.max()) + 2).cdf
    for k in range(int(depth.max()) + 2):
        a = build_chain_compiled(m, p, horizon=k, **kw)
        b = build_chain(m, p, horizon=k, **kw)
        assert_prefix(a, full, depth, k)
        assert_prefix(b, full, depth, k)
        assert a.indptr.tolist() == b.indptr.tolist() and a.numer.tolist() == b.numer.tolist()
        assert a.cut.tolist() == b.cut.tolist()
        law = analyse(a).cdf
        assert law.size <= k + 1
        full_law = np.concatenate([cdf, np.full(k + 2, cdf[-1])])[:law.size]
        assert np.allclose(law, full_law, rtol=0, atol=1e-12)
        if law.size < k + 1:  # stopped early: everything absorbed by then
            assert law[-1] == pytest.approx(1.0)


@pytest.mark.parametrize(("name", "alg", "sit", "robots"), CASES[:4])
def test_storm_gives_the_whole_chains_bounded_values(name: str, alg: str, sit: int,
                                                     robots: int) -> None:
    m, p = example(name)
    kw = {"robots": robots, "algorithm": alg, "situation": sit, "max_states": 20_000}
    full = build_chain_compiled(m, p, **kw)
    top = int(depths(full).max()) + 1
    for k in range(top + 1):
        props = [f'P=? [F<={k} "done"]', f'P=? [!"collision" U<={k} "done"]',
                 f'P=? [F<={k} "absorbed"]', f'R{{"loops"}}=? [C<={k}]']
        whole = [v.value for v in check_properties(full, props)]
        cut = [v.value for v in check_properties(build_chain_compiled(m, p, horizon=k, **kw),
                                                 props)]
        assert cut == pytest.approx(whole, abs=1e-9)


def test_property_bounds() -> None:
    assert property_bound('P=? [F<=60 "done"]') == 60
    assert property_bound('P>=0.95 [!"collision" U<=7 "done"]') == 7
    assert property_bound('R{"loops"}=? [C<=5]') == 5
    assert property_bound('P=? [X F<=3 P>0.5 [F<=4 "found_0"]]') == 8
    assert property_bound('P=? [F[2,9] "done"]') == 9
    for unbounded in ('P=? [F "done"]', 'P=? [G !"collision"]', 'R{"loops"}=? [F "absorbed"]',
                      'P=? [F<=2.5 "done"]', 'LRA=? ["done"]', 'P=? [F<1e3 "done"]'):
        assert property_bound(unbounded) is None


def test_markov_command_builds_to_the_property_bound(capsys) -> None:  # type: ignore[no-untyped-def]
    base = ["markov", "--example", "room-6x3", "--situation", "2", "--quiet", "--json"]
    assert main([*base, "--property", 'P=? [F<=6 "done"]']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["horizon"] == 6 and out["horizon_states"] > 0
    assert out["ours"]["expected_loops"] is None and len(out["ours"]["cdf"]) == 7
    assert out["storm"]["cdf"]["6"] == pytest.approx(out["properties"][0]["value"], abs=1e-9)
    assert out["agree"] is True
    assert main([*base, "--property", 'P=? [F<=6 "done"]', "--horizon", "none"]) == 0
    whole = json.loads(capsys.readouterr().out)
    assert whole["horizon"] is None
    assert whole["properties"][0]["value"] == pytest.approx(out["properties"][0]["value"],
                                                            abs=1e-9)
    assert whole["ours"]["cdf"][6] == pytest.approx(out["ours"]["cdf"][6], abs=1e-12)
    assert main([*base, "--property", 'P=? [F<=40 "done"]']) == 0  # nothing cut: whole chain
    assert json.loads(capsys.readouterr().out)["horizon"] is None


@pytest.mark.parametrize(("flags", "message"), [
    (["--horizon", "x"], "--horizon must be auto, none or a number"),
    (["--horizon", "3", "--property", 'P=? [F<=4 "done"]'], "needs 4 loops"),
    (["--horizon", "3", "--property", 'P=? [F "done"]'], "needs the whole chain"),
    (["--horizon", "3", "--property", 'P=? [F<=3 "trap"]'], "label \"trap\" needs the whole"),
    (["--property", 'P=? [G<=3 !"collision"]', "--max-seconds", "0.001"], "cannot parse it"),
])
def test_bad_horizons_are_one_line_errors(capsys, flags: list[str], message: str) -> None:  # type: ignore[no-untyped-def]
    assert main(["markov", "--example", "room-6x3", "--situation", "2", "--quiet",
                 *flags]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_unlabelled_collision_is_declared_to_storm() -> None:
    chain = build_chain_compiled(*example("room"), robots=2, algorithm="s3", situation=2)
    assert not any(len({r[0] for r in key[0]}) < 2 for key in chain.states)
    values = check_properties(chain, ['P=? [G !"collision"]', 'P=? [F "collision"]',
                                      'P=? [!"collision" U "done"]'])
    assert [v.value for v in values] == pytest.approx([1.0, 0.0, 1.0], abs=1e-12)


def test_bad_horizon_in_the_api() -> None:
    with pytest.raises(InputError, match="horizon must be a non-negative integer"):
        build_chain_compiled(*example("room"), robots=1, situation=2, horizon=-1)
