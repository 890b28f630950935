"""The compiled kernel: a second form of trisearch.algorithm (S1-S3) and trisearch.baselines.

The reference (``trisearch.algorithm``) is the oracle; the kernel (numba, ``@njit(cache=True)``)
runs the same algorithms over arrays and must produce the same run for the same map,
parameters, algorithm, robots, situation and seed -- ``properties/test_differential.py``
checks it loop by loop.  Randomness is the shared draw scheme of :mod:`trisearch.draws`.
The baselines (R, RU, RW, LF, LFP) are :func:`simulate_baseline_kernel`, checked by
``properties/test_differential_baselines.py``.
"""

import inspect
from collections.abc import Iterable
from typing import Any

from trisearch.algorithm.faults import Faults
from trisearch.algorithm.variants import Variant
from trisearch.kernel.engine import KernelResult, simulate_kernel
from trisearch.kernel.world import KernelWorld

__all__ = ["KernelResult", "KernelWorld", "simulate_baseline_kernel", "simulate_kernel"]


def __getattr__(name: str) -> Any:
    """``simulate_baseline_kernel`` on first use: a search run does not import the baselines
    (trisearch.baselines and their compiled loop, ~0.2 s of a start)."""
    if name == "simulate_baseline_kernel":
        from trisearch.kernel.baselines import simulate_baseline_kernel

        return simulate_baseline_kernel
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def warm_up(faults: Faults | None = None, algorithms: Iterable[str | Variant] = ()) -> None:
    """Compile (or load from the cache) the kernel functions that runs with ``faults`` and
    ``algorithms`` take, once, on a tiny map, so that worker processes forked afterwards start
    with them ready (sweeps call this first): the fault-free search and the specialisations of
    run_search (kernel/_search.py) for ``faults`` or s3-robust's code; the summary's compiled
    motion times, collisions and clearance (up to FEW_ROBOTS robots), which a single small run
    leaves interpreted (KernelResult) but many runs repay; and the baselines' loop when one of
    ``algorithms`` is a baseline (:func:`warm_baselines`)."""
    from shapely.geometry import box

    from trisearch.algorithm.faults import RobotFailure
    from trisearch.maps.model import SearchMap
    from trisearch.params import Params

    algorithms = list(algorithms)
    tiny = SearchMap(area=box(0.0, 0.0, 4.0, 3.0), targets=((3.5, 2.5),), name="warm-up")
    kw = KernelWorld.build(tiny, Params(), robots=2)
    for situation in (1, 2):
        r = simulate_kernel(None, kworld=kw, robots=2, situation=situation, seed=0)
        r.summary()
    _warm_summary(r)
    faulty = Faults((RobotFailure(0, 1),), message_loss=0.1)
    for flags in sorted(_needed(faults, algorithms) - {(False, False)}):
        simulate_kernel(None, kworld=kw, algorithm="s3-robust" if flags[1] else "s3", robots=2,
                        situation=2, seed=0, faults=faulty if flags[0] else None).summary()
    from trisearch.kernel.baselines import _ALG

    if any(isinstance(a, str) and a in _ALG for a in algorithms):
        warm_baselines()


def warm_baselines() -> None:
    """The baselines' compiled loop (one function for R, RU, RW, LF, LFP), compiled or loaded
    on a tiny map."""
    from shapely.geometry import box

    from trisearch.algorithm.world import World
    from trisearch.kernel.baselines import _ALG, simulate_baseline_kernel
    from trisearch.maps.model import SearchMap
    from trisearch.params import Params

    tiny = SearchMap(area=box(0.0, 0.0, 4.0, 3.0), targets=((3.5, 2.5),), name="warm-up")
    world = World.build(tiny, Params(), robots=2)
    for alg in _ALG:
        simulate_baseline_kernel(world, alg, robots=2, situation=2, seed=0, paths=False)


def _warm_summary(r: KernelResult) -> None:
    """The summary's compiled functions, compiled (or loaded) on run ``r`` of two robots."""
    from trisearch.kernel._motion import nb_move_times

    table, trans = r.kworld.motion_tables()
    nb_move_times(r.positions, r.kworld.lattice, table, trans)
    r._discrete_collisions(compiled=True)
    r._clearance(compiled=True)


def _needed(faults: Faults | None, algorithms: Iterable[str | Variant]) -> set[tuple[bool, bool]]:
    """The (faults, s3-robust) specialisations of run_search that runs with ``faults`` and
    ``algorithms`` take (the S1-S3 family; others do not run on run_search)."""
    from trisearch.algorithm.variants import VARIANTS, get_variant

    faulty = faults is not None and faults.active
    robust = {get_variant(a).silent_loops > 0 for a in algorithms
              if not isinstance(a, str) or a in VARIANTS}
    return {(faulty, r) for r in robust or {False}}


def _specialisation(signature: tuple) -> tuple[bool, bool]:
    """(faults, s3-robust) of one of run_search's compiled signatures: which of its
    ``faults`` and ``silent_loops`` arguments are not None."""
    from numba.core import types

    from trisearch.kernel._search import run_search

    names = list(inspect.signature(run_search.py_func).parameters)
    return tuple(not isinstance(signature[names.index(a)], types.NoneType)  # type: ignore
                 for a in ("faults", "silent_loops"))


def compile_notice(faults: Faults | None = None,
                   algorithm: str | Variant = "s3") -> str | None:
    """The one line to show before a kernel run whose compiled search is not in numba's cache
    yet (the first run after an install or a change of the kernel; its specialisation with
    faults or s3-robust's code is compiled the first time such a run comes:
    benchmarks/kernel.py --jit-only), or None when it is cached or the cache cannot be
    inspected."""
    from trisearch.kernel._search import run_search

    try:
        have = [key[0] for key in run_search._cache._cache_file._load_index()]
        have += list(run_search.signatures)
        ready = {_specialisation(sig) for sig in have}
    except Exception:  # a numba without these internals: say nothing rather than guess
        return None
    return _notice(ready, _needed(faults, [algorithm]))


def _notice(ready: set[tuple[bool, bool]], want: set[tuple[bool, bool]]) -> str | None:
    """compile_notice's line for the specialisations ``want`` when ``ready`` are compiled."""
    if want <= ready:
        return None
    # measured on a 2-core machine: 10-11 s quiet, 20-35 s under load (benchmarks/README.md)
    cost = "~10-30 s" if want == {(False, False)} else "~10-35 s"
    return f"compiling the search kernel, once (cached afterwards), {cost} of CPU ..."


__all__ += ["compile_notice", "warm_baselines", "warm_up"]
