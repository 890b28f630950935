"""§1, "the system can still work after some robots are broken": what holds under faults, and
where it stops holding (the model is :mod:`trisearch.algorithm.faults`).

What holds (properties):

* robots that **vanish** (at any loops, any of them but one): completeness (Theorem 3.1) and
  discrete and continuous-time collision-freedom, for S1, S2, S3, in random environments and
  in rooms joined by one-lane corridors;
* robots that **stay** as static obstacles are never run into (collision-freedom holds: they
  are sensed within r_so);
* **lost messages** (position, map and choice messages, up to half of them): completeness.

What does not (searches that must find a counterexample, shrink it and replay it):

* a robot that **stays** breaks completeness.  The shrunk case is not even a corridor: the
  robot fails before anybody heard where it stood, so its vertex is unvisited in every working
  robot's explored map and can never be visited; S3's robots route to it and wait forever (a
  fixed point).  And in a one-lane corridor a robot that stays where it stopped cuts V_a in
  two: the search finds such a case (the stopped robot's vertex separates V_a, unvisited
  vertices lie behind it, and no working robot is there);
* **lost choice messages** break collision-freedom: two robots that do not hear each other's
  choice can choose the same vertex.

spec: §1 broken robots
"""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from properties._support import check_property, n_examples, run_env
from trisearch.algorithm.faults import Faults, RobotFailure
from trisearch.algorithm.world import World
from trisearch.cli.main import main
from trisearch.strategies import Environment, corridor_environments, environments

pytestmark = pytest.mark.spec("§1 broken robots")

ALGORITHMS = st.sampled_from(["s1", "s2", "s3"])
SEEDS = st.integers(0, 2**32 - 1)


def _search(examples: int, phases: tuple[Phase, ...] = (Phase.generate, Phase.shrink)
            ) -> settings:
    """The settings of a search that must find a counterexample (reproducible: derandomized)."""
    return settings(max_examples=examples, database=None, derandomize=True, deadline=None,
                    suppress_health_check=list(HealthCheck), report_multiple_bugs=False,
                    phases=list(phases))


def failures(data: st.DataObject, robots: int, mode: str, *, survivors: int = 1,
             last_loop: int = 60) -> Faults:
    """1 to ``robots - survivors`` robots fail, each at a drawn loop, in ``mode``."""
    who = data.draw(st.lists(st.integers(0, robots - 1), unique=True, min_size=1,
                             max_size=robots - survivors), label="failing robots")
    return Faults(tuple(RobotFailure(i, data.draw(st.integers(0, last_loop), label="loop"), mode)
                        for i in who))


def _all_hold(env: Environment, algorithm: str, situation: int, seed: int, faults: Faults,
              props: tuple[str, ...], max_loops: int | None = None) -> None:
    result = run_env(env, algorithm, situation, seed, max_loops, faults)
    for prop in props:
        check_property(prop, env, algorithm, situation, seed, result=result, faults=faults)


COMPLETE_AND_SAFE = ("completeness", "collision-free-discrete", "collision-free-continuous")


@settings(max_examples=n_examples(30))
@given(env=environments(max_cells=6, robots=(2, 6), targets=(1, 3)), algorithm=ALGORITHMS,
       situation=st.sampled_from([1, 2]), seed=SEEDS, data=st.data())
def test_vanished_robots_leave_the_search_complete_and_collision_free(
        env: Environment, algorithm: str, situation: int, seed: int,
        data: st.DataObject) -> None:
    _all_hold(env, algorithm, situation, seed, failures(data, env.robots, "vanish"),
              COMPLETE_AND_SAFE)


@settings(max_examples=n_examples(15))
@given(env=corridor_environments(rooms=(2, 3), robots=(2, 4)), algorithm=ALGORITHMS,
       situation=st.sampled_from([1, 2]), seed=SEEDS, data=st.data())
def test_vanished_robots_in_one_lane_corridors(env: Environment, algorithm: str, situation: int,
                                               seed: int, data: st.DataObject) -> None:
    _all_hold(env, algorithm, situation, seed, failures(data, env.robots, "vanish"),
              COMPLETE_AND_SAFE)


@settings(max_examples=n_examples(25))
@given(env=environments(max_cells=5, robots=(2, 6), targets=(1, 2)), algorithm=ALGORITHMS,
       situation=st.sampled_from([1, 2]), seed=SEEDS, data=st.data())
def test_robots_that_stay_are_never_run_into(env: Environment, algorithm: str, situation: int,
                                             seed: int, data: st.DataObject) -> None:
    # they may stop the search (below): the runs are capped, the collisions checked throughout
    _all_hold(env, algorithm, situation, seed, failures(data, env.robots, "stay"),
              ("collision-free-discrete", "collision-free-continuous"), max_loops=300)


@settings(max_examples=n_examples(25))
@given(env=environments(max_cells=6, robots=(2, 6), targets=(1, 3)), algorithm=ALGORITHMS,
       situation=st.sampled_from([1, 2]), seed=SEEDS, loss=st.floats(0.0, 0.5))
def test_lost_messages_leave_the_search_complete(env: Environment, algorithm: str,
                                                 situation: int, seed: int,
                                                 loss: float) -> None:
    check_property("completeness", env, algorithm, situation, seed,
                   faults=Faults(message_loss=loss))


def _expect_counterexample(search, prop: str, root: Path,
                           capsys: pytest.CaptureFixture) -> Path:
    """Run a search that must fail ``prop``; the one kept (shrunk) directory replays with
    exit 1 and still fails."""
    with pytest.raises(AssertionError, match=f"{prop} fails"):
        search()
    dirs = [d for d in root.iterdir() if d.is_dir() and d.name.startswith(f"{prop}-")]
    assert len(dirs) == 1, dirs
    capsys.readouterr()
    assert main(["replay", str(dirs[0])]) == 1
    assert "still fails" in capsys.readouterr().out
    return dirs[0]


def test_a_robot_that_stays_breaks_completeness(tmp_path: Path,
                                                capsys: pytest.CaptureFixture) -> None:
    @_search(200)
    @given(env=corridor_environments(rooms=(2, 3), robots=(2, 3)), seed=SEEDS,
           data=st.data())
    def search(env: Environment, seed: int, data: st.DataObject) -> None:
        faults = failures(data, env.robots, "stay")
        check_property("completeness", env, "s3", 1, seed, faults=faults, root=tmp_path,
                       max_loops=2000)

    d = _expect_counterexample(search, "completeness", tmp_path, capsys)
    import json

    run = json.loads((d / "run.json").read_text())
    assert run["faults"]["failures"] and run["faults"]["failures"][0][2] == "stay"


def _cut_behind(env: Environment, faults: Faults, result) -> bool:  # type: ignore[no-untyped-def]
    """The stopped robot's vertex separates V_a, some part behind it was never visited, and no
    working robot is in that part."""
    world = World.build(env.search_map, env.params, robots=env.robots)
    graph = nx.Graph((v, w) for v, nb in world.adjacency.items() for w in nb)
    visited = set().union(*result.paths)
    down = {i for i, _k, mode in result.fault_report["failed"] if mode == "stay"}
    working = {result.paths[i][-1] for i in range(env.robots) if i not in down}
    for i in down:
        v = result.paths[i][-1]
        rest = graph.copy()
        rest.remove_node(v)
        for part in nx.connected_components(rest):
            if part - visited and not part & working:
                return True
    return False


def test_a_robot_stopped_in_a_one_lane_corridor_cuts_V_a() -> None:
    found: list[tuple[Environment, Faults, int]] = []

    @_search(300, (Phase.generate,))
    @given(env=corridor_environments(rooms=(2, 3), robots=(2, 3), corridor_length=(2, 4)),
           seed=SEEDS, data=st.data())
    def search(env: Environment, seed: int, data: st.DataObject) -> None:
        faults = failures(data, env.robots, "stay", last_loop=40)
        result = run_env(env, "s3", 2, seed, 2000, faults)
        if not result.terminated and _cut_behind(env, faults, result):
            found.append((env, faults, seed))
            raise AssertionError("cut")

    with pytest.raises(AssertionError, match="cut"):
        search()
    env, faults, seed = found[-1]
    # the same run again: not complete, and the unvisited part lies behind the stopped robot
    result = run_env(env, "s3", 2, seed, 2000, faults)
    assert result.visited < result.V_a and _cut_behind(env, faults, result)


def test_lost_choice_messages_break_collision_freedom(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture) -> None:
    @_search(200)
    @given(env=environments(max_cells=3, robots=(2, 6)), seed=SEEDS,
           loss=st.floats(0.05, 0.5))
    def search(env: Environment, seed: int, loss: float) -> None:
        check_property("collision-free-discrete", env, "s3", 2, seed,
                       faults=Faults(message_loss=loss), root=tmp_path)

    _expect_counterexample(search, "collision-free-discrete", tmp_path, capsys)
