"""The kernel is the reference, in another form: the same run, loop by loop (ARCHITECTURE rule 1).

Over hypothesis environments -- the assumption-class environments and one-lane corridors of
``trisearch.strategies`` and open floors with pillars of up to ~2 000 vertices that need not
satisfy any assumption (the engines must agree on every map) -- with 1-30 robots, every S1-S3
variant, both situations, varied grid size, communication range and BFS budget (none, 1, 3,
auto), :func:`trisearch.kernel.differential.compare_runs` must find no difference -- also with
faults drawn (explicit failures of both modes, fail rates, message loss; both engines take the
same draws), where a run may end ``failed`` or ``deadlock``.  The first
difference is written as a counterexample directory (``trisearch replay DIR`` re-runs the
reference).  ``test_a_perturbed_kernel_is_caught`` shows the property can fail.

spec: §3.1, kernel
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon, box
from shapely.ops import unary_union

from properties._support import n_examples, report_root
from trisearch.accessibility import accessibility
from trisearch.algorithm.faults import FAIL_MODES, Faults, RobotFailure
from trisearch.algorithm.variants import VARIANTS
from trisearch.algorithm.world import World
from trisearch.kernel import engine as kernel_engine
from trisearch.kernel.differential import compare_runs
from trisearch.maps.model import SearchMap
from trisearch.params import Params
from trisearch.strategies import Environment, corridor_environments, environments
from trisearch.verify.counterexample import write_counterexample
from trisearch.verify.counters import record_example

pytestmark = pytest.mark.spec("§3.1")

_LAST: dict[str, Path] = {}
ALGORITHMS = st.sampled_from([v for v in VARIANTS if v != "s3-unordered"])


@st.composite
def param_sets(draw: st.DrawFn) -> Params:
    """Grid size, communication range and BFS budget varied (ranges as the defaults)."""
    a = draw(st.sampled_from([1.0, 0.8, 1.5]))
    r_safe = 0.3
    r_c = draw(st.sampled_from([2 * a + 0.05, 4.0, 1000.0]))
    budget = draw(st.sampled_from(["auto", None, 1, 3]))
    return Params(a=a, r_safe=r_safe, r_st=a + r_safe, r_so=a + r_safe, r_c=r_c,
                  max_bfs_checks=budget)


@st.composite
def open_floors(draw: st.DrawFn, max_side: float = 45.0, robots: tuple[int, int] = (1, 30)
                ) -> Environment:
    """A rectangle with random rectangular pillars (any assumption may fail), random starts
    anywhere in V_a and random targets."""
    p = draw(param_sets())
    w = draw(st.floats(3.0, max_side))
    h = draw(st.floats(3.0, max_side))
    pillars = []
    for _ in range(draw(st.integers(0, 8))):
        x, y = draw(st.floats(0.0, w)), draw(st.floats(0.0, h))
        pillars.append(box(x, y, x + draw(st.floats(0.2, 4.0)), y + draw(st.floats(0.2, 4.0))))
    free = box(0, 0, w, h).difference(unary_union(pillars)) if pillars else box(0, 0, w, h)
    if free.geom_type != "Polygon":
        free = max(getattr(free, "geoms", [free]), key=lambda g: g.area)
    assume(free.geom_type == "Polygon" and free.area > 4.0)
    points = [(draw(st.floats(0.0, w)), draw(st.floats(0.0, h)))
              for _ in range(draw(st.integers(0, 9)))]
    targets = tuple(q for q in points if free.contains(Point(q)))
    base = SearchMap(area=Polygon(free.exterior), obstacles=tuple(Polygon(r) for r in
                     free.interiors), targets=targets, name="open-floor", source="hypothesis")
    acc = accessibility(base, p)
    vertices = sorted(acc.V_a)
    n = draw(st.integers(*robots))
    assume(len(vertices) >= n)
    picks = draw(st.lists(st.integers(0, len(vertices) - 1), min_size=n, max_size=n,
                          unique=True))
    m = base.with_(starts=tuple(acc.grid.point(vertices[k]) for k in picks))
    return Environment(m.validate(), p, n, (), 0.0)


ENVS = st.one_of(environments(max_cells=8, robots=(1, 6), targets=(0, 3)),
                 corridor_environments(rooms=(2, 6), robots=(2, 8)),
                 open_floors(max_side=12.0, robots=(1, 12)),
                 open_floors())


@st.composite
def fault_models(draw: st.DrawFn, robots: int) -> Faults:
    """Something that can fail: explicit failures (either mode, loops 0-40), a fail rate,
    message loss, or several of them."""
    failures = []
    for i in draw(st.lists(st.integers(0, robots - 1), max_size=min(robots, 3), unique=True)):
        failures.append(RobotFailure(i, draw(st.integers(0, 40)),
                                     draw(st.sampled_from(FAIL_MODES))))
    rate = draw(st.sampled_from([0.0, 0.0, 0.003, 0.02, 0.2]))
    loss = draw(st.sampled_from([0.0, 0.0, 0.05, 0.3, 1.0]))
    if not failures and rate == 0 and loss == 0:
        loss = 0.1
    return Faults(tuple(failures), rate, draw(st.sampled_from(FAIL_MODES)), loss)


def _check(env: Environment, algorithm: str, situation: int, seed: int,
           root: Path | None = None, faults: Faults | None = None) -> None:
    world = World.build(env.search_map, env.params, robots=env.robots)
    cap = 3000 if len(world.V_a) > 300 else None
    if faults is not None:  # a faulty search may never stop: keep the reference's runs short
        cap = 400
    diff, ref, _ker = compare_runs(world, algorithm=algorithm, robots=env.robots,
                                   situation=situation, seed=seed, max_loops=cap,
                                   faults=faults)
    if diff is not None:
        where = root or report_root()
        d = write_counterexample(where, "differential", env.search_map, env.params, ref,
                                 [diff if faults is None else f"{diff} (faults: "
                                  f"{faults.describe()})"], algorithm=algorithm, seed=seed)
        previous = _LAST.get(str(where))
        if previous is not None and previous != d and previous.exists():
            shutil.rmtree(previous)  # an earlier, less shrunk example of this run
        _LAST[str(where)] = d
        record_example(True, str(d))
        raise AssertionError(f"differential fails: {diff} (counterexample: {d})")
    record_example(False)


@settings(max_examples=n_examples(30), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(env=ENVS, algorithm=ALGORITHMS, situation=st.sampled_from([1, 2]),
       seed=st.integers(0, 2**63 - 1))
def test_kernel_run_equals_the_reference_loop_by_loop(env: Environment, algorithm: str,
                                                       situation: int, seed: int) -> None:
    _check(env, algorithm, situation, seed)


@settings(max_examples=n_examples(25), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(env=ENVS, algorithm=ALGORITHMS, situation=st.sampled_from([1, 2]),
       seed=st.integers(0, 2**63 - 1), data=st.data())
def test_kernel_run_with_faults_equals_the_reference(env: Environment, algorithm: str,
                                                     situation: int, seed: int,
                                                     data: st.DataObject) -> None:
    faults = data.draw(fault_models(env.robots), label="faults")
    _check(env, algorithm, situation, seed, faults=faults)


def test_a_perturbed_kernel_is_caught(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The kernel told the wrong BFS tie rule (first instead of random) must be caught."""
    real = kernel_engine._variant_code

    def perturbed(variant):  # type: ignore[no-untyped-def]
        code = real(variant)
        code[4] = 1 - code[4]
        return code

    monkeypatch.setattr(kernel_engine, "_variant_code", perturbed)

    @settings(max_examples=100, database=None, derandomize=True, deadline=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
    @given(env=open_floors(max_side=10.0, robots=(1, 4)), seed=st.integers(0, 2**32))
    def run(env: Environment, seed: int) -> None:
        _check(env, "s3", 2, seed, root=tmp_path)

    with pytest.raises(AssertionError, match="differential fails"):
        run()
    dirs = [d for d in tmp_path.iterdir() if d.name.startswith("differential-")]
    assert dirs and (dirs[0] / "trace.jsonl").stat().st_size > 0


def test_a_kernel_with_swapped_failure_modes_is_caught(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    """The kernel simulating 'stay' as 'vanish' and back (its fault report left right) must
    be caught by the positions or the collisions, not by the report."""
    monkeypatch.setattr(kernel_engine, "_MODE_CODES", {"stay": 2, "vanish": 1})
    monkeypatch.setattr(kernel_engine, "FAIL_CODES", {1: "vanish", 2: "stay"})

    @settings(max_examples=100, database=None, derandomize=True, deadline=None,
              phases=[Phase.generate], report_multiple_bugs=False,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
    @given(env=open_floors(max_side=10.0, robots=(2, 5)), seed=st.integers(0, 2**32),
           loop=st.integers(0, 5))
    def run(env: Environment, seed: int, loop: int) -> None:
        _check(env, "s3", 2, seed, root=tmp_path, faults=Faults((RobotFailure(0, loop),)))

    with pytest.raises(AssertionError, match="differential fails: (loop|the ref|collisions)"):
        run()


ROBUST_ENVS = st.one_of(environments(max_cells=6, robots=(2, 6), targets=(0, 3)),
                        corridor_environments(rooms=(2, 4), robots=(2, 5)))


@st.composite
def stay_failures(draw: st.DrawFn, robots: int) -> Faults:
    """s3-robust's case: 1 to robots - 1 robots stay (loops 0-40), sometimes with lost
    messages (working robots that look silent)."""
    who = draw(st.lists(st.integers(0, robots - 1), min_size=1, max_size=robots - 1,
                        unique=True))
    loss = draw(st.sampled_from([0.0, 0.0, 0.1, 0.5]))
    return Faults(tuple(RobotFailure(i, draw(st.integers(0, 40)), "stay") for i in who),
                  message_loss=loss)


@pytest.mark.spec("s3-robust")
@settings(max_examples=n_examples(15), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(env=ROBUST_ENVS, situation=st.sampled_from([1, 2]), seed=st.integers(0, 2**63 - 1),
       data=st.data())
def test_s3_robust_with_robots_that_stay_equals_the_reference(
        env: Environment, situation: int, seed: int, data: st.DataObject) -> None:
    _check(env, "s3-robust", situation, seed,
           faults=data.draw(stay_failures(env.robots), label="faults"))


@pytest.mark.spec("s3-robust")
def test_a_kernel_with_another_L_is_caught(tmp_path: Path,
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    """The kernel blocking silent vertices one loop later than the reference must be caught."""
    import dataclasses

    from trisearch.algorithm.variants import get_variant

    def later(algorithm):  # type: ignore[no-untyped-def]
        v = get_variant(algorithm)
        return dataclasses.replace(v, silent_loops=v.silent_loops + 1) if v.robust else v

    monkeypatch.setattr(kernel_engine, "get_variant", later)

    @settings(max_examples=100, database=None, derandomize=True, deadline=None,
              phases=[Phase.generate], report_multiple_bugs=False,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
    @given(env=environments(max_cells=4, robots=(2, 4)), seed=st.integers(0, 2**32))
    def run(env: Environment, seed: int) -> None:
        _check(env, "s3-robust", 2, seed, root=tmp_path, faults=Faults((RobotFailure(0, 0),)))

    with pytest.raises(AssertionError, match="differential fails"):
        run()
