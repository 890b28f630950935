"""The kernel's summary sums kept during the run (search time, distances, vertices stood on)
equal the same sums recomputed from its positions afterwards (kernel/engine.py), and the
reference's."""

from __future__ import annotations

from dataclasses import replace

import pytest

from trisearch.algorithm.faults import Faults, RobotFailure
from trisearch.algorithm.loop import simulate
from trisearch.algorithm.world import World
from trisearch.kernel import simulate_kernel
from trisearch.maps import load_builtin
from trisearch.params import Params


@pytest.mark.parametrize("algorithm, robots, situation, faults", [
    ("s3", 3, 1, None),
    ("s1", 5, 2, None),
    ("s3-replan", 4, 2, Faults((RobotFailure(1, 7, "vanish"),), message_loss=0.2)),
    ("s2", 2, 2, Faults(fail_rate=0.01)),
])
def test_running_sums_equal_the_sums_from_positions(algorithm: str, robots: int,
                                                    situation: int, faults: Faults | None
                                                    ) -> None:
    world = World.build(load_builtin("paper-fig1"), Params(), robots=robots)
    ker = simulate_kernel(None, world=world, algorithm=algorithm, robots=robots,
                          situation=situation, seed=4, faults=faults, max_loops=500)
    assert ker.sums is not None
    slow = replace(ker, sums=None, _cache={})
    assert ker.search_time == slow.search_time
    assert ker.distances == slow.distances
    assert ker.visited == slow.visited
    ref = simulate(None, world=world, algorithm=algorithm, robots=robots, situation=situation,
                   seed=4, faults=faults, max_loops=500)
    assert (ker.search_time, ker.distances, ker.visited) == (ref.search_time, ref.distances,
                                                             ref.visited)


def test_the_compile_notice_shows_only_with_a_cold_cache(tmp_path) -> None:  # type: ignore
    """A fresh numba cache directory: the notice; after a run in this process: none."""
    import os
    import subprocess
    import sys

    from trisearch.kernel import compile_notice

    code = "from trisearch.kernel import compile_notice; print(compile_notice())"
    cold = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path)), check=True)
    assert cold.stdout.startswith("compiling the search kernel, once")
    simulate_kernel(load_builtin("paper-fig1"), robots=2, seed=0)
    assert compile_notice() is None
