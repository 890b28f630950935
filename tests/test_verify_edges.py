"""The edges of verify's checks (issue 27, survivors of the fresh mutation sample seed 827048):
a run of exactly the absorption bound's loops holds; the reported worst separation is the
first of equal ones (first loop, first pair, first instant); and the refinement's samples reach
the end of the move, where two robots driving at each other are closest."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from trisearch.algorithm.motion import plan_move
from trisearch.params import Params
from trisearch.verify.checks import absorption_bound, check_absorption
from trisearch.verify.continuous import min_separation

Move = tuple[tuple[float, float], tuple[float, float]]


def _run(loops: list[list[Move]]) -> SimpleNamespace:
    """A stand-in run: in loop k robot i moves from loops[k][i][0] to loops[k][i][1]."""
    p = Params()
    records = [SimpleNamespace(stop=None, loop=k, failed=(),
                               moves=tuple(plan_move(a, b, 0.0, p) for a, b in moves))
               for k, moves in enumerate(loops)]
    return SimpleNamespace(robots=len(loops[0]), params=p, records=records)


@pytest.mark.parametrize("extra,fails", [(-1, False), (0, False), (1, True)])
def test_absorption_within_exactly_the_bound_holds(extra: int, fails: bool) -> None:
    """Theorem 3.1's bound is inclusive: absorbed after exactly the bound's loops passes, one
    loop more fails and names both numbers."""
    run = SimpleNamespace(V_a=10, robots=3, terminated=True, reason="all visited")
    bound = absorption_bound(run)
    assert bound == 80 * 10 * 30 + 10 * 10 * 4
    run.loops = bound + extra
    out = check_absorption(None, run)
    assert out == ([f"absorbed after {bound + 1} loops, more than the bound {bound}"]
                   if fails else [])


def test_absorption_not_reached_is_reported_with_the_reason() -> None:
    run = SimpleNamespace(V_a=1, robots=1, terminated=False, reason="loop cap", loops=3)
    assert check_absorption(None, run) == [
        f"not absorbed after 3 loops (loop cap); bound {absorption_bound(run)}"]


def test_equal_far_pairs_report_the_first_pair_and_loop() -> None:
    """Robots 2 m apart in a row (pairs (0, 1) and (1, 2) both 2 m, beyond 2 r_rob + a): the
    worst is the first pair of the first loop, at its exact segment distance."""
    row = [((0.0, 2.0 * i), (1.0, 2.0 * i)) for i in range(3)]
    sep = min_separation(_run([row, row]))
    assert (sep.lower_bound, sep.sampled, sep.loop, sep.robots, sep.time_in_loop) == \
        (2.0, 2.0, 0, (0, 1), 0.0)


def test_equal_samples_report_the_first_instant() -> None:
    """Two robots driving side by side 1 m apart are 1 m apart at every sample: the reported
    instant is the first, the end of the choose step (t_c), in the first loop."""
    p = Params()
    side = [((0.0, 0.0), (1.0, 0.0)), ((0.0, 1.0), (1.0, 1.0))]
    sep = min_separation(_run([side, side]))
    assert sep.sampled == 1.0 and sep.loop == 0 and sep.robots == (0, 1)
    assert sep.time_in_loop == p.t_c
    assert sep.lower_bound == pytest.approx(1.0 - p.v_max * sep.dt, abs=1e-15)


@pytest.mark.parametrize("dt", [0.01, 0.3])
def test_the_samples_reach_the_end_of_the_move(dt: float) -> None:
    """Robots driving at each other along a line stop 1 m apart: the closest approach is at the
    end of the moves (t_c + the longer duration), which the refinement samples exactly."""
    p = Params()
    head_on = [((0.0, 0.0), (1.0, 0.0)), ((3.0, 0.0), (2.0, 0.0))]
    duration = max(plan_move(a, b, 0.0, p).duration for a, b in head_on)  # robot 1 turns first
    sep = min_separation(_run([head_on]), dt=dt)
    assert sep.sampled == 1.0 and sep.robots == (0, 1) and sep.loop == 0
    assert sep.time_in_loop == pytest.approx(p.t_c + duration, abs=1e-12)
    assert sep.lower_bound == pytest.approx(1.0 - p.v_max * dt, abs=1e-12)


def test_a_target_found_beyond_r_st_is_reported() -> None:
    """Situation I: every target found, but one 'found' from farther than r_st (beyond the
    1e-9 m tolerance): completeness fails naming it; at r_st exactly it holds."""
    from trisearch.verify.checks import check_completeness

    p = Params()

    def run(distance: float) -> SimpleNamespace:
        return SimpleNamespace(fault_report=None, terminated=True, params=p, situation=1,
                               targets_total=2, targets_found=[
                                   {"target": 0, "distance_m": 0.1},
                                   {"target": 1, "distance_m": distance}])

    assert check_completeness(None, run(p.r_st + 1e-9)) == []
    far = p.r_st + 1e-6
    assert check_completeness(None, run(far)) == [f"target 1 'found' {far} m away > r_st"]
