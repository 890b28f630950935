"""The engine's loop at its edges (issue 27, survivors of the fresh mutation sample seed
982380): a loop whose movement phase allows no checks records none."""

from __future__ import annotations

import json

import pytest

from trisearch.algorithm import simulate, trace_lines
from trisearch.maps import load_builtin
from trisearch.params import Params


@pytest.mark.parametrize("params,algorithm", [
    (Params(max_bfs_checks=2), "s3"),        # a fixed budget: no movement-phase checks
    (Params(max_bfs_checks=None), "s3"),     # unbounded: nothing is ever unfinished
    (Params(), "s3-choose-budget"),          # the variant without them
])
def test_no_movement_phase_checks_are_recorded_where_none_are_allowed(params, algorithm) -> None:
    """§3.2's checks during the movement happen only with the ``auto`` budget and the paper's
    variants: otherwise every loop records 0 for every robot, and the trace says nothing."""
    r = simulate(load_builtin("paper-fig1"), params, robots=3, seed=2, algorithm=algorithm,
                 max_loops=12)
    moving = [rec for rec in r.records if rec.stop is None]
    assert moving and all(rec.move_checks == (0, 0, 0) for rec in moving)
    assert not any("move_checks" in json.loads(line) for line in trace_lines(r))


def test_movement_phase_checks_are_recorded_where_a_search_ran_over() -> None:
    """The counterpart: with a budget of 1 check per second of choose phase, some search runs
    over and goes on during the movement; only robots whose search ran over count checks."""
    params = Params(check_rate=10.0)  # auto: floor((t_c - t_p) * 10) = 1 check to choose
    r = simulate(load_builtin("paper-fig1"), params, robots=3, seed=2, max_loops=30)
    moving = [rec for rec in r.records if rec.stop is None]
    assert any(any(rec.move_checks) for rec in moving)
    for rec in moving:
        for branch, n in zip(rec.branches, rec.move_checks, strict=True):
            assert n == 0 or branch == "route_incomplete", (rec.loop, rec.branches)
