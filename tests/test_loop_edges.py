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


def test_a_stopped_engine_refuses_another_step() -> None:
    from trisearch.algorithm import Engine, World

    world = World.build(load_builtin("paper-fig1"), Params())
    engine = Engine(world, robots=2, situation=1, max_loops=3, seed=0)
    r = engine.run()
    assert engine.finished and r.loops == 3
    with pytest.raises(RuntimeError, match="^the search has already stopped$"):
        engine.step()


@pytest.mark.parametrize("past_the_end", [False, True])
def test_a_chooser_must_return_one_of_the_options(past_the_end: bool) -> None:
    """A chooser (replay's, or a test's) that returns no option of eq. (1) is refused, naming
    the loop, the robot, the option and the number of options."""
    from trisearch.algorithm import Engine, World

    world = World.build(load_builtin("paper-fig1"), Params())
    engine = Engine(world, robots=2, situation=1, seed=0)
    sizes: list[int] = []

    def chooser(k: int, i: int, choice) -> int:  # noqa: ANN001
        sizes.append(len(choice.support))
        return len(choice.support) if past_the_end else -1

    with pytest.raises(RuntimeError) as err:
        engine.step(chooser)
    n = sizes[0] if past_the_end else -1
    assert str(err.value) == f"loop 0 robot 0: chooser returned option {n} of {sizes[0]}"


def test_simulate_needs_a_map_or_a_world_with_the_same_params() -> None:
    from trisearch.algorithm import World
    from trisearch.errors import InputError

    with pytest.raises(InputError, match="^simulate: give a search_map or a prebuilt world$"):
        simulate(None, robots=1)
    world = World.build(load_builtin("paper-fig1"), Params())
    with pytest.raises(InputError, match="^simulate: params differ from the prebuilt world's "):
        simulate(None, Params(v_max=0.5), robots=1, world=world)
    assert simulate(None, Params(), robots=1, world=world, max_loops=2).loops == 2


def test_position_at_a_loop_outside_the_run() -> None:
    r = simulate(load_builtin("paper-fig1"), robots=1, seed=0, max_loops=4)
    for loop in (-1, 4):
        with pytest.raises(ValueError, match=rf"^loop must be in \[0, 4\), got {loop}$"):
            r.position_at(0, loop, 0.0)
    x, y, _ = r.position_at(0, 3, 0.0)  # still during the choose phase: the loop's start
    assert (x, y) == r.records[3].moves[0].start
