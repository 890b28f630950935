"""The compiled kernel: its draws, its array world and its runs against the reference."""

from __future__ import annotations

import json
import random
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Polygon, box

from trisearch.algorithm.checks import discrete_collisions
from trisearch.algorithm.loop import simulate
from trisearch.algorithm.trace import ReplayError, replay
from trisearch.algorithm.world import World
from trisearch.cli.main import main
from trisearch.draws import draw_index, draw_uniform
from trisearch.kernel import KernelWorld, simulate_kernel
from trisearch.kernel._draws import nb_draw_index, nb_draw_uniform
from trisearch.kernel.differential import first_difference
from trisearch.kernel.trace import write_kernel_trace
from trisearch.maps import load_builtin
from trisearch.maps.model import SearchMap
from trisearch.params import Params


def test_compiled_draws_equal_the_documented_scheme() -> None:
    rng = random.Random(7)
    for _ in range(3000):
        seed, loop, robot = rng.randrange(2**63), rng.randrange(10**9), rng.randrange(10**4)
        n, stream = rng.randrange(1, 10**6), rng.randrange(8)
        assert nb_draw_index(seed, loop, robot, n, stream) == draw_index(seed, loop, robot, n,
                                                                         stream)
        assert nb_draw_uniform(seed, loop, robot, stream) == draw_uniform(seed, loop, robot,
                                                                          stream)


ARRAYS = ("lattice", "indptr", "indices", "key_x", "key_y", "det_ptr", "det_idx", "starts")


def _pillars() -> SearchMap:
    area = box(0, 0, 14, 9)
    obstacles = (box(3, 2, 4.2, 6.5), box(7, 0.5, 9.5, 1.4), Polygon([(10, 5), (12, 7),
                                                                      (11, 8)]))
    return SearchMap(area=area, obstacles=obstacles, targets=((1.0, 8.0), (13.0, 1.0)),
                     name="pillars")


@pytest.mark.parametrize("make", [lambda: load_builtin("paper-fig1"),
                                  lambda: load_builtin("tb3-sandbox"), _pillars])
@pytest.mark.parametrize("params", [Params(), Params(a=0.7, r_st=1.0, r_so=1.0)])
def test_native_array_world_equals_the_reference_world(make, params: Params) -> None:
    m = make()
    try:
        world = World.build(m, params, robots=3)
    except Exception as exc:  # the same refusal from both builders
        with pytest.raises(type(exc)):
            KernelWorld.build(m, params, robots=3)
        return
    a, b = KernelWorld.from_world(world), KernelWorld.build(m, params, robots=3)
    for name in ARRAYS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.allclose(a.xy, b.xy, rtol=0, atol=1e-12)
    assert a.n == len(world.V_a) and a.n_targets == len(world.targets)


def test_the_bfs_adjacency_is_the_worlds_as_int32_made_once() -> None:
    """run_search and the chain explorer read the adjacency as int32 (kernel/_bfs.py)."""
    from trisearch.kernel._bfs import adjacency32

    kw = KernelWorld.build(_pillars(), Params(), robots=3)
    indptr, indices = adjacency32(kw)
    assert indptr.dtype == indices.dtype == np.int32
    assert np.array_equal(indptr, kw.indptr) and np.array_equal(indices, kw.indices)
    assert adjacency32(kw)[1] is indices


@pytest.mark.parametrize("algorithm", ["s1", "s2", "s3"])
@pytest.mark.parametrize("robots", [1, 3, 13])
@pytest.mark.parametrize("situation", [1, 2])
def test_kernel_json_equals_the_reference(algorithm: str, robots: int, situation: int) -> None:
    world = World.build(load_builtin("paper-fig1"), Params(), robots=robots)
    kw = KernelWorld.from_world(world)
    for seed in (0, 11):
        ref = simulate(None, world=world, algorithm=algorithm, robots=robots,
                       situation=situation, seed=seed)
        ker = simulate_kernel(None, kworld=kw, algorithm=algorithm, robots=robots,
                              situation=situation, seed=seed)
        assert first_difference(ref, ker) is None
        a, b = json.loads(json.dumps(ref.summary())), json.loads(json.dumps(ker.summary()))
        assert abs(a.pop("search_time_s") - b.pop("search_time_s")) <= 1e-6
        assert a == b


def test_first_difference_reports_a_changed_run() -> None:
    world = World.build(load_builtin("paper-fig1"), Params(), robots=3)
    ref = simulate(None, world=world, robots=3, seed=1)
    ker = simulate_kernel(None, world=world, robots=3, seed=2)
    assert first_difference(ref, ker) is not None


def test_kernel_trace_replays_against_the_reference_and_tampering_is_caught(
        tmp_path: Path) -> None:
    r = simulate_kernel(load_builtin("paper-fig1"), robots=3, situation=2, seed=4)
    path = tmp_path / "k.jsonl"
    write_kernel_trace(r, path)
    assert replay(path).loops == r.loops
    lines = path.read_text().splitlines()
    loop = json.loads(lines[5])
    loop["positions"][0][0] += 1
    lines[5] = json.dumps(loop)
    bad = tmp_path / "bad.jsonl"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(ReplayError, match="loop 4"):
        replay(bad)


def test_run_engine_kernel_cli_matches_reference(capsys: pytest.CaptureFixture) -> None:
    out = []
    for engine in ("reference", "kernel"):
        assert main(["run", "--builtin", "paper-fig1", "--robots", "3", "--seed", "2",
                     "--json", "--engine", engine]) == 0
        out.append(json.loads(capsys.readouterr().out))
    assert abs(out[0].pop("search_time_s") - out[1].pop("search_time_s")) <= 1e-6
    assert out[0] == out[1]


def test_run_engine_kernel_human_summary_equals_reference(
        capsys: pytest.CaptureFixture) -> None:
    out = []
    for engine in ("reference", "kernel"):
        assert main(["run", "--builtin", "paper-fig1", "--robots", "3", "--seed", "4",
                     "--engine", engine]) == 0
        out.append(capsys.readouterr().out)
    assert out[0] == out[1] and "closest approach" in out[0]


def test_kernel_refuses_bad_arguments() -> None:
    m = load_builtin("paper-fig1")
    from trisearch.errors import InputError

    with pytest.raises(InputError, match="robots"):
        simulate_kernel(m, robots=0)
    with pytest.raises(InputError, match="seed"):
        simulate_kernel(m, robots=1, seed=-1)
    with pytest.raises(InputError, match="situation"):
        simulate_kernel(m, robots=1, situation=3)


def test_compiled_clearance_candidates_equal_the_numpy_ones() -> None:
    from trisearch.algorithm.clearance import _TOUCH, candidate_pairs
    from trisearch.kernel._clearance import candidate_pairs as compiled

    rng = np.random.default_rng(5)
    for spread in (3.0, 40.0):
        starts = rng.uniform(0, spread, size=(30, 12, 2))
        steps = rng.uniform(-1, 1, size=(30, 12, 2))
        ends = starts + steps * (rng.random((30, 12, 1)) < 0.7)
        a = candidate_pairs(starts, ends, 0.5)
        # the compiled form reads moves P[k] -> P[k + 1] of vertex ids: one id per point
        n_loops, m = starts.shape[:2]
        xs = np.concatenate([starts[..., 0].ravel(), ends[..., 0].ravel()])
        ys = np.concatenate([starts[..., 1].ravel(), ends[..., 1].ravel()])
        ids = np.arange(2 * n_loops * m).reshape(2, n_loops, m)
        # loop k moves from P[2k] to P[2k + 1]; keep only the even rows' candidates
        P = np.empty((2 * n_loops, m), np.int64)
        P[0::2], P[1::2] = ids[0], ids[1]
        ks, ps, bs = compiled(xs, ys, P, 0.5, _TOUCH, np.full(m, 2 * n_loops + 1, np.int64))
        even = ks % 2 == 0
        b = (ks[even] // 2, ps[even], bs[even])
        key = lambda c: sorted(zip(c[0].tolist(), c[1].tolist(), strict=True))  # noqa: E731
        assert key(a) == key(b) and len(key(a)) > 0
        assert np.allclose(np.sort(a[2]), np.sort(b[2]), rtol=0, atol=1e-12)


def test_compiled_discrete_collisions_equal_the_checks() -> None:
    from trisearch.kernel._checks import nb_discrete_collisions

    rng = np.random.default_rng(4)
    for _ in range(300):
        pos = rng.integers(0, 6, size=(rng.integers(1, 8), rng.integers(1, 6)))
        paths = [[(int(v), 0) for v in pos[:, i]] for i in range(pos.shape[1])]
        d = discrete_collisions(paths)
        never = np.full(pos.shape[1], pos.shape[0] + 1, np.int64)
        assert nb_discrete_collisions(pos, 6, never) == (d["same_vertex"], d["swap"],
                                                         d["follow"])
        # robots vanishing at random loops (loop.Engine.presence: present up to that loop)
        gone = rng.integers(0, pos.shape[0] + 2, size=pos.shape[1]).astype(np.int64)
        present = [[k <= gone[i] for k in range(pos.shape[0])] for i in range(pos.shape[1])]
        d = discrete_collisions(paths, present=present)
        assert nb_discrete_collisions(pos, 6, gone) == (d["same_vertex"], d["swap"],
                                                        d["follow"])
