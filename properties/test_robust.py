"""The boundary of §1's robustness claim for robots that stop where they stand ("stay"), and
our variant s3-robust (trisearch.algorithm.robust) on the promised side of it.

* **promised**: when the stopped robots' vertices S leave V_a - S connected and, in
  situation I, every target detectable from V_a - S (trisearch.verify.stop_cut), s3-robust is
  complete under stay failures, at any loops, of all robots but one, in random environments
  and in rooms joined by one-lane corridors; and collision-free.
* **not promised**: a search finds runs whose stopped robots cut V_a (a part without a working
  robot): the verdict is *not promised*, never *fails*, and the cut is named.

spec: s3-robust
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from properties._support import check_property, n_examples, run_env
from properties.test_faults import _search, failures
from trisearch.algorithm.world import World
from trisearch.strategies import Environment, corridor_environments, environments
from trisearch.verdict import Verdict
from trisearch.verify.stop_cut import judge_completeness, stop_cut

pytestmark = pytest.mark.spec("s3-robust")

SEEDS = st.integers(0, 2**32 - 1)


def _promised_complete(env: Environment, situation: int, seed: int, data: st.DataObject) -> None:
    faults = failures(data, env.robots, "stay")
    result = run_env(env, "s3-robust", situation, seed, None, faults)
    world = World.build(env.search_map, env.params, robots=env.robots)
    if stop_cut(world, result) is not None:
        return  # not promised: the cut property below
    for prop in ("completeness", "collision-free-discrete", "collision-free-continuous"):
        check_property(prop, env, "s3-robust", situation, seed, result=result, faults=faults)


@settings(max_examples=n_examples(25))
@given(env=environments(max_cells=5, robots=(2, 5), targets=(1, 3)),
       situation=st.sampled_from([1, 2]), seed=SEEDS, data=st.data())
def test_s3_robust_is_complete_when_the_stopped_robots_cut_nothing(
        env: Environment, situation: int, seed: int, data: st.DataObject) -> None:
    _promised_complete(env, situation, seed, data)


@settings(max_examples=n_examples(12))
@given(env=corridor_environments(rooms=(2, 3), robots=(2, 4)),
       situation=st.sampled_from([1, 2]), seed=SEEDS, data=st.data())
def test_s3_robust_is_complete_in_corridors_when_the_stopped_robots_cut_nothing(
        env: Environment, situation: int, seed: int, data: st.DataObject) -> None:
    _promised_complete(env, situation, seed, data)


def test_a_cut_is_found_named_and_not_promised() -> None:
    found: list = []

    @_search(300)
    @given(env=corridor_environments(rooms=(2, 3), robots=(2, 3), corridor_length=(2, 4)),
           seed=SEEDS, data=st.data())
    def search(env: Environment, seed: int, data: st.DataObject) -> None:
        faults = failures(data, env.robots, "stay", last_loop=40)
        result = run_env(env, "s3-robust", 2, seed, 2000, faults)
        world = World.build(env.search_map, env.params, robots=env.robots)
        outcome = judge_completeness(env.search_map, world, result)
        if outcome.verdict is not Verdict.HOLDS:
            found.append((outcome, stop_cut(world, result)))
            raise AssertionError("not complete")

    with pytest.raises(AssertionError, match="not complete"):
        search()
    outcome, cut = found[-1]
    assert outcome.verdict is Verdict.NOT_PROMISED, outcome.reason()  # never "fails"
    assert cut is not None and cut.behind and cut.parts >= 2
    assert "stop cut" in outcome.reason() and str(cut.stopped[0]) in outcome.reason()
