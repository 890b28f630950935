"""Test the search on *your* map in your own CI, with trisearch's pytest plugin.

Written by ``trisearch init-tests DIR`` (the same file is ``examples/test_my_map.py`` in the
repository).  Run it with your map and your robot's parameters:

    pytest DIR --trisearch-map my_floor.yaml --trisearch-config my_robot.toml
    pytest DIR --trisearch-map builtin:tb3-sandbox --trisearch-config my_robot.toml

(``trisearch params --toml`` prints a parameter file to start from.)  The plugin comes with the
package (entry point ``pytest11``).  Its fixtures give the map (``trisearch_map``), the
parameters (``trisearch_params``), the map's precomputed geometry (``trisearch_space``) and a
judge (``trisearch_judge``); :func:`trisearch.strategies.runs_on` draws runs on a map:
admissible starts near a corner (Ass. 2.2) or the map's own, targets, robot counts, algorithms,
seeds.  Every strategy given no parameters uses those of ``--trisearch-config``.  The test API:

* ``run_case(case)`` runs one drawn case and returns its result (loops, collisions, ...);
* ``check_case(case, result)`` checks every property on it: name -> failure messages;
* ``case_metrics(result)`` gives what a search can be steered by (``hypothesis.target``):
  ``separation`` (m), ``stall`` (loops without a new vertex) and ``loops``;
* ``trisearch_judge(case)`` runs and judges a case in the verdicts of ``trisearch verify``: a
  property that fails fails the test; one the map does not promise (it breaks an assumption)
  or a run cut by the loop cap is a ``VerdictWarning`` (``--trisearch-strict``: not promised
  fails).
"""

from __future__ import annotations

from hypothesis import given, settings, target

from trisearch.strategies import runs_on
from trisearch.verdict import Verdict
from trisearch.verify.cases import case_metrics, run_case
from trisearch.verify.onmap import check_case

RUNS = settings(max_examples=8, database=None, deadline=None)


def test_s3_finds_every_target_without_collision(trisearch_space, trisearch_judge) -> None:
    """Situation I, S3, 1-5 robots from random admissible starts, random detectable targets:
    no property fails (completeness, collision-freedom, absorption)."""

    @RUNS
    @given(runs_on(trisearch_space, robots=(1, 5), algorithms="s3", situations=1,
                   starts="random", targets="random"))
    def inner(case) -> None:
        trisearch_judge(case)

    inner()


def test_s3_visits_every_accessible_vertex(trisearch_space, trisearch_judge) -> None:
    """Situation II: the robots stop only when every vertex of V_a has been visited; steered
    towards the longest stall.  Where the map's coverage certificate fails, completeness is
    *not promised*, and the judge says so instead of failing."""

    @RUNS
    @given(runs_on(trisearch_space, robots=(2, 5), algorithms=("s2", "s3"), situations=2,
                   starts="random"))
    def inner(case) -> None:
        result = run_case(case)
        target(case_metrics(result)["stall"], label="longest stall")
        outcomes = trisearch_judge(case, result)
        assert result.terminated and result.visited == result.V_a, result.reason
        assert result.collisions["total"] == 0
        assert outcomes["completeness"].verdict in (Verdict.HOLDS, Verdict.NOT_PROMISED)

    inner()


def test_no_collision_on_the_map_as_given(trisearch_map) -> None:
    """``runs_on`` straight on the map (its grid under ``--trisearch-config``): the
    collision-freedom properties hold in discrete and continuous time."""

    @settings(max_examples=4, database=None, deadline=None)
    @given(runs_on(trisearch_map, robots=(1, 3), algorithms="s3", situations=2,
                   starts="random"))
    def inner(case) -> None:
        failures = check_case(case, run_case(case))
        assert not failures["collision-free-discrete"], failures
        assert not failures["collision-free-continuous"], failures

    inner()
