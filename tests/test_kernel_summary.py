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


def test_the_compile_notice_names_the_specialisation_a_run_takes() -> None:
    """run_search is compiled without fault and s3-robust code for a plain run, with it for a
    run that has them (kernel/_search.py): the notice asks for the run's own."""
    from trisearch.kernel import _needed, _notice, _specialisation
    from trisearch.kernel._search import run_search

    simulate_kernel(load_builtin("paper-fig1"), robots=2, seed=0)
    assert (False, False) in {_specialisation(sig) for sig in run_search.signatures}
    lossy = Faults(message_loss=0.1)
    assert _needed(None, ["s3"]) == {(False, False)}
    assert _needed(lossy, ["s3-robust"]) == {(True, True)}
    assert _needed(lossy, ["s1", "s3-robust", "r"]) == {(True, False), (True, True)}
    assert _needed(Faults(), ["s3"]) == {(False, False)}  # no fault can happen
    assert _notice({(False, False)}, {(False, False)}) is None
    said = _notice({(False, False)}, {(True, False)})
    assert said is not None and said.startswith("compiling the search kernel, once")


def test_a_vanished_robots_left_behind_position_bounds_no_clearance() -> None:
    """Robots 0 and 1 stand 5 m apart; robot 2, vanished from the start, was left 1 m from
    robot 0.  The prefilter's attained distance must come from present pairs only (it was 1 m,
    which filtered out the pair 0-1 and left the clearance empty), in both engines."""
    import numpy as np

    from trisearch.algorithm.clearance import _TOUCH, clearance
    from trisearch.kernel._clearance import candidate_pairs

    params = Params()
    still = np.array([[[0.0, 0.0], [5.0, 0.0], [1.0, 0.0]]] * 2)
    present = np.array([[True, True, False]] * 2)
    c = clearance(still, still, params, present=present)
    assert c.min_distance == 5.0 and c.robots == (0, 1) and c.loop == 0
    xs, ys = still[0, :, 0].copy(), still[0, :, 1].copy()
    P = np.array([[0, 1, 2]] * 3, np.int64)
    ks, ps, _bs = candidate_pairs(xs, ys, P, 2.0 * params.r_rob, _TOUCH,
                                  np.array([9, 9, 0], np.int64))
    assert 0 in ps.tolist()  # the pair (0, 1), triu index 0


@pytest.mark.parametrize("algorithm, robots, situation, faults", [
    ("s3", 3, 1, None),
    ("s1", 6, 2, None),
    ("s3-replan", 4, 2, Faults((RobotFailure(1, 7, "vanish"),), message_loss=0.2)),
    ("s3", 5, 2, Faults((RobotFailure(0, 3, "vanish"), RobotFailure(2, 9, "stay")))),
])
def test_the_interpreted_clearance_of_small_runs_equals_the_compiled_one(
        algorithm: str, robots: int, situation: int, faults: Faults | None) -> None:
    """KernelResult._clearance: the reference's clearance on the kernel's moves (small runs
    before the compiled one exists) gives the compiled one's Clearance, and the reference's."""
    world = World.build(load_builtin("paper-fig1"), Params(), robots=robots)
    for seed in range(3):
        ker = simulate_kernel(None, world=world, algorithm=algorithm, robots=robots,
                              situation=situation, seed=seed, faults=faults, max_loops=400)
        fast = ker._clearance(compiled=True)
        assert ker._clearance(compiled=False) == fast
        ref = simulate(None, world=world, algorithm=algorithm, robots=robots,
                       situation=situation, seed=seed, faults=faults, max_loops=400)
        assert fast == ref.clearance


@pytest.mark.parametrize("algorithm, robots, situation, faults", [
    ("s3", 3, 1, None),
    ("s1", 6, 2, None),
    ("s3-replan", 4, 2, Faults((RobotFailure(1, 7, "vanish"),), message_loss=0.2)),
    ("s3", 5, 2, Faults((RobotFailure(0, 3, "vanish"), RobotFailure(2, 9, "stay")))),
])
def test_the_interpreted_motion_and_collisions_of_small_runs_equal_the_compiled_ones(
        algorithm: str, robots: int, situation: int, faults: Faults | None) -> None:
    """kernel/_motion.move_times (numpy) gives nb_move_times' floats bit for bit, and
    KernelResult._discrete_collisions the same counts both ways (small runs use the
    interpreted ones before numba has compiled them), and the reference's."""
    from trisearch.kernel._motion import move_times, nb_move_times

    world = World.build(load_builtin("paper-fig1"), Params(), robots=robots)
    for seed in range(3):
        ker = simulate_kernel(None, world=world, algorithm=algorithm, robots=robots,
                              situation=situation, seed=seed, faults=faults, max_loops=400)
        table, trans = ker.kworld.motion_tables()
        slow = move_times(ker.positions, ker.kworld.lattice, table, trans)
        fast = nb_move_times(ker.positions, ker.kworld.lattice, table, trans)
        for a, b in zip(slow, fast, strict=True):  # bit for bit
            assert a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()
        counts = ker._discrete_collisions(compiled=False)
        assert counts == ker._discrete_collisions(compiled=True)
        ref = simulate(None, world=world, algorithm=algorithm, robots=robots,
                       situation=situation, seed=seed, faults=faults, max_loops=400)
        want = ref.collisions
        assert counts == (want["same_vertex"], want["swap"], want["follow"])
        assert ker.collisions == want


@pytest.mark.parametrize("algorithm, robots, r_c, faults", [
    ("s1", 16, None, None),
    ("s3", 9, 1000.0, None),
    ("s3", 6, None, Faults((RobotFailure(0, 3, "vanish"), RobotFailure(2, 9, "stay")))),
])
def test_the_pairs_of_few_robots_are_the_binned_pairs(algorithm: str, robots: int,
                                                      r_c: float | None,
                                                      faults: Faults | None) -> None:
    """kernel/_clearance: every pair in x order (up to FEW_ROBOTS robots) and the binned
    pairs give the same candidates (loop, pair, bound), bit for bit, in some order."""
    import numpy as np
    from shapely.geometry import box

    from trisearch.algorithm.clearance import _TOUCH
    from trisearch.kernel._clearance import _binned_pairs, _few_pairs
    from trisearch.maps.model import SearchMap

    params = Params() if r_c is None else Params(r_c=r_c)
    world = World.build(SearchMap(area=box(0.0, 0.0, 20.0, 20.0), name="open-20"), params,
                        robots=robots)
    for seed in range(3):
        ker = simulate_kernel(None, world=world, algorithm=algorithm, robots=robots,
                              situation=2, seed=seed, faults=faults, max_loops=300)
        gone = ker._gone()
        gone = (np.full(robots, ker.positions.shape[0] + 1, np.int64) if gone is None
                else gone.astype(np.int64))
        xs, ys = ker.kworld.coordinates()
        got = [_f(xs, ys, ker.positions, 2.0 * params.r_rob, _TOUCH, gone)
               for _f in (_few_pairs, _binned_pairs)]
        few, binned = (sorted(zip(*(a.tolist() for a in g), strict=True)) for g in got)
        assert few == binned and len(few) > 0


def test_the_compiled_scan_of_overlapping_runs_equals_the_reference() -> None:
    """With 2 r_rob above sqrt(3)/2 a (M.1 fails) every candidate whose bound is below 2 r_rob
    is examined (overlaps): the compiled scan, which sorts only the candidates it can examine
    (kernel/_clearance.nb_clearance_scan), gives the reference's Clearance."""
    from shapely.geometry import box

    from trisearch.maps.model import SearchMap

    params = Params(a=1.0, r_rob=0.45, e=0.05, r_safe=0.5, r_st=1.5, r_so=1.5)
    world = World.build(SearchMap(area=box(0.0, 0.0, 12.0, 12.0), name="open-12"), params,
                        robots=6)
    overlaps = 0
    for seed in range(2):
        ker = simulate_kernel(None, world=world, algorithm="s1", robots=6, situation=2,
                              seed=seed, max_loops=200)
        ref = simulate(None, world=world, algorithm="s1", robots=6, situation=2, seed=seed,
                       max_loops=200)
        assert ker._clearance(compiled=True) == ref.clearance
        overlaps += ref.clearance.overlaps
    assert overlaps > 0
