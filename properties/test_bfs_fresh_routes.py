"""A resumed breadth-first search never offers a route to a vertex already visited (§3.2).

"Even if it is generated, the target unvisited vertex may become a visited one based on the
updated explored map in step 3.  In these two situations, rob_i still needs to generate the
path" (§3.2).  On every loop of random runs with budgets small enough that searches are cut
short and resumed (often across the movement phase, ``Params.move_checks``), every route a
robot may draw must end at a vertex unvisited in *that robot's* explored map at the moment it
chooses.  The property reads the map from the engine's state through the chooser hook (the
moment the draw is made), not by calling the choose rule again.  The compiled kernel is held
to the same runs position for position on the same examples (the differential property's
comparison), so it offers only what the reference offers.

Before the fix (commit 730346a) this property failed: found vertices of a resumed search were
kept without a second look (`benchmarks/stale_routes.py` counts such offers).

spec: §3.2, Def. 2.4
"""

from __future__ import annotations

from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from properties._support import n_examples
from trisearch.algorithm.choose import Choice
from trisearch.algorithm.loop import Engine
from trisearch.algorithm.world import World
from trisearch.kernel import simulate_kernel
from trisearch.strategies import Environment, corridor_environments, environments

pytestmark = pytest.mark.spec("§3.2", "Def. 2.4")

def _builtin(name: str, robots: int) -> Environment:
    from trisearch.maps import load_builtin
    from trisearch.params import Params

    return Environment(load_builtin(name), Params(), robots)


#: generated rooms and corridors, and -- steered toward the dangerous case, long searches cut
#: short while neighbours share maps -- the paper's 30 x 30 map and the corridor map with
#: many robots (on small generated maps a search rarely outlives a map exchange)
ENVS = st.one_of(environments(max_cells=8, robots=(1, 6)),
                 corridor_environments(rooms=(2, 4), robots=(2, 4)),
                 st.builds(_builtin, st.just("paper-fig1"), st.integers(2, 8)),
                 st.builds(_builtin, st.just("corridor"), st.integers(2, 3)))  # 3 starts
ALGORITHMS = st.sampled_from(["s3", "s3-replan", "s3-first-tie", "s3-choose-budget"])
#: check rates giving choose-phase budgets of 1, 2 and 10 checks (t_c - t_p = 0.05 s), so that
#: searches are cut short, resumed, and go on through movement phases
RATES = st.sampled_from([20.0, 40.0, 200.0])


def route_ends(choice: Choice) -> list:
    """The end vertex of every option of a ``route`` choice (options drawn uniformly)."""
    if choice.routes:
        return [r[-1] if r else s for s, r in zip(choice.support, choice.routes, strict=True)]
    return [choice.route[-1] if choice.route else choice.support[0]] * len(choice.support)


def stale_offers(env: Environment, algorithm: str, situation: int, seed: int,
                 max_loops: int = 400) -> tuple[list[tuple[int, int, tuple]], Engine]:
    """Every (loop, robot, end) of a route option whose end the robot already visited."""
    world = World.build(env.search_map, env.params, robots=env.robots)
    eng = Engine(world, robots=env.robots, situation=situation, variant=algorithm, seed=seed,
                 max_loops=max_loops)
    bad: list[tuple[int, int, tuple]] = []

    def chooser(k: int, i: int, c: Choice) -> int:
        if c.branch == "route":
            visited = eng.robots[i].knowledge.visited
            bad.extend((k, i, v) for v in route_ends(c) if v in visited)
        return eng.sample(k, i, c)

    eng.run(chooser)
    return bad, eng


@settings(max_examples=n_examples(30), deadline=None)
@given(env=ENVS, algorithm=ALGORITHMS, situation=st.sampled_from([1, 2]), rate=RATES,
       seed=st.integers(0, 2**32 - 1))
def test_no_route_to_a_visited_vertex_in_either_engine(env: Environment, algorithm: str,
                                                        situation: int, rate: float,
                                                        seed: int) -> None:
    env = replace(env, params=env.params.replace(check_rate=rate))
    bad, eng = stale_offers(env, algorithm, situation, seed)
    assert not bad, f"routes offered to visited vertices (loop, robot, end): {bad[:5]}"
    kernel = simulate_kernel(None, world=eng.world, algorithm=algorithm, robots=env.robots,
                             situation=situation, seed=seed, max_loops=eng.max_loops)
    assert kernel.paths() == [list(r.path) for r in eng.robots]
    assert kernel.stop == eng.stop


def test_the_issue_example_draws_only_unvisited_ends() -> None:
    """paper-fig1, 3 robots, seed 1: at loop 98 robot 2 at lattice (4, 14) drew among three
    routes, one ending at (6, 14), visited in its own map (issue 19).  Now no offer is stale,
    and the run still searches the whole map."""
    from trisearch.maps import load_builtin
    from trisearch.params import Params

    env = Environment(load_builtin("paper-fig1"), Params(), 3)
    bad, eng = stale_offers(env, "s3", 1, 1, max_loops=10**5)
    assert bad == [] and eng.stop == "targets"
