"""Example: test the search on *your* map in your own CI, with trisearch's pytest plugin.

    pytest --trisearch-map my_floor.geojson examples/test_my_map.py
    pytest --trisearch-map builtin:paper-fig1 --trisearch-config robot.toml examples/test_my_map.py

The plugin comes with the package (entry point ``pytest11``); its fixtures give the map
(``trisearch_map``), the parameters (``trisearch_params``) and the map's precomputed geometry
(``trisearch_space``), and :func:`trisearch.strategies.runs_on` draws runs on it: admissible
starts near a corner (Ass. 2.2) or the map's own, targets, robot counts, algorithms, seeds.
In this repository the map defaults to ``examples/two_rooms.geojson`` (``trisearch_map`` in
pyproject.toml) and the default test run includes this file.
"""

from __future__ import annotations

from hypothesis import given, settings, target

from trisearch.strategies import runs_on
from trisearch.verdict import Verdict
from trisearch.verify.cases import case_metrics, run_case

RUNS = settings(max_examples=8, database=None, deadline=None)


def test_s3_finds_every_target_without_collision(trisearch_space, trisearch_judge) -> None:
    """Situation I, S3, 1-5 robots from random admissible starts, random detectable targets:
    no property fails (completeness, collision-freedom, absorption).  A property the map does
    not promise (it breaks an assumption) or a run cut by the loop cap is a warning, not a
    failure (``--trisearch-strict``: not promised fails)."""

    @RUNS
    @given(runs_on(trisearch_space, robots=(1, 5), algorithms="s3", situations=1,
                   starts="random", targets="random"))
    def inner(case) -> None:
        trisearch_judge(case)

    inner()


def test_s3_visits_every_accessible_vertex(trisearch_space, trisearch_judge) -> None:
    """Situation II: the robots stop only when every vertex of V_a has been visited; steered
    towards the longest stall.  Whether visiting V_a also detects every point of A_d is a
    property of the map (its coverage certificate): where it fails, completeness is *not
    promised*, and the judge says so instead of failing."""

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
