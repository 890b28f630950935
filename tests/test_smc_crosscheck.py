"""Cross-check of ``trisearch smc`` against the exact chain (issue 24): on a map where
``trisearch markov`` fits, many sequential tests of a property whose exact value (Storm's) lies
just inside or just outside the threshold -- at the edge of the indifference region, where
Wald's bounds are tight -- answer wrongly no more often than the stated error rates allow.

The runs are the sweep's runs (seed of run i: :func:`trisearch.sweep.plan.run_seed`), read in
index order; test j starts where test j - 1 stopped, so the tests are independent.  The
number of wrong answers among K tests is at most Binomial(K, Wald's bound α/(1-β)); the
assertion allows its 99.9 % quantile.  Small in CI (K = 40); K = 400 in the thorough
profile (``--hypothesis-profile=thorough``) and in the slow test on a 3-robot room.

spec: SMC.crosscheck
"""

from __future__ import annotations

import pytest

from trisearch.smc.property import parse_property
from trisearch.smc.stats import SPRT

pytestmark = pytest.mark.spec("SMC.crosscheck")


def _k_tests(ci: int) -> int:
    from hypothesis import settings

    return 10 * ci if settings.default.max_examples > 100 else ci


def _exact_and_stream(name: str, algorithm: str, situation: int, k: int, n: int):  # type: ignore
    """Storm's P=? [F<=k "done"] on the chain of example ``name``, and the event of runs
    0..n-1 of the sweep on it (the kernel, capped at k)."""
    pytest.importorskip("stormpy")
    from trisearch.kernel import KernelWorld, simulate_kernel
    from trisearch.markov import build_chain
    from trisearch.markov.examples import example
    from trisearch.markov.pctl import check_properties
    from trisearch.sweep.plan import map_hash, params_hash, run_seed

    m, p = example(name)
    robots = len(m.starts)
    chain = build_chain(m, p, robots=robots, algorithm=algorithm, situation=situation)
    [exact] = check_properties(chain, [f'P=? [F<={k} "done"]'])
    kworld = KernelWorld.build(m, p, robots=robots)
    key = f"{map_hash(m)}|{params_hash(p)}"
    prop = parse_property(f'P=? [F<={k} "done"]')

    def event(i: int) -> bool:
        r = simulate_kernel(None, kworld=kworld, algorithm=algorithm, robots=robots,
                            situation=situation, max_loops=k,
                            seed=run_seed(key, algorithm, robots, situation, i))
        return prop.event(r.loops, r.search_time, r.terminated, r.collisions["total"])

    return float(exact.value), _Lazy(event, n)


class _Lazy:
    """Run i's outcome, computed when first asked for (at most ``n`` runs)."""

    def __init__(self, event, n: int) -> None:  # type: ignore[no-untyped-def]
        self.event, self.n, self.done = event, n, []  # type: ignore[var-annotated]

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i: int) -> bool:
        while len(self.done) <= i:
            self.done.append(self.event(len(self.done)))
        return self.done[i]


def _sequential_tests(stream: _Lazy, threshold: float, delta: float, alpha: float,
                      beta: float, upper: bool, k: int) -> list[str]:
    """K SPRTs one after the other on the stream (each from where the last stopped)."""
    out, i = [], 0
    for _ in range(k):
        test = SPRT(threshold, delta, alpha, beta, upper=upper)
        decision = None
        while decision is None:
            assert i < len(stream), "the stream of runs is too short for the tests"
            decision = test.add(stream[i])
            i += 1
        out.append(decision)
    return out


def _check_error_rates(exact: float, stream: _Lazy, k: int, delta: float,
                       alpha: float, beta: float) -> None:
    from scipy.stats import binom

    # just inside: P>=exact-delta holds, the truth at the edge p0 = threshold + delta, so a
    # "fails" is a type-I error (<= alpha); P<exact+delta likewise; and just outside.
    cases = [(exact - delta, True, "fails", alpha / (1 - beta)),
             (exact + delta, False, "fails", alpha / (1 - beta)),
             (exact + delta, True, "holds", beta / (1 - alpha)),
             (exact - delta, False, "holds", beta / (1 - alpha))]
    for threshold, upper, wrong, bound in cases:
        answers = _sequential_tests(stream, threshold, delta, alpha, beta, upper, k)
        errors = answers.count(wrong)
        allowed = int(binom.ppf(0.999, k, bound))
        assert errors <= allowed, (threshold, upper, errors, allowed, k)
        assert errors < k / 2  # and most answers are right: the test is not vacuous


def test_sprt_error_frequency_on_path4_is_within_the_bound() -> None:
    """path-4, one robot, S3, situation II: P(F<=4 "done") = 1/2 exactly."""
    k = _k_tests(40)
    exact, stream = _exact_and_stream("path-4", "s3", 2, 4, 300 * k)
    assert exact == pytest.approx(0.5, abs=1e-12)
    _check_error_rates(exact, stream, k, delta=0.05, alpha=0.1, beta=0.1)


@pytest.mark.slow
def test_sprt_error_frequency_on_a_three_robot_room_is_within_the_bound() -> None:
    """room-6x3, S1, situation I (3 577 states): P(F<=4 "done") ~ 0.708; 400 tests a side."""
    exact, stream = _exact_and_stream("room-6x3", "s1", 1, 4, 120_000)
    assert 0.6 < exact < 0.8
    _check_error_rates(exact, stream, 400, delta=0.05, alpha=0.05, beta=0.05)
