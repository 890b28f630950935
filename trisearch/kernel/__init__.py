"""The compiled kernel: a second form of trisearch.algorithm (S1-S3) and trisearch.baselines.

The reference (``trisearch.algorithm``) is the oracle; the kernel (numba, ``@njit(cache=True)``)
runs the same algorithms over arrays and must produce the same run for the same map,
parameters, algorithm, robots, situation and seed -- ``properties/test_differential.py``
checks it loop by loop.  Randomness is the shared draw scheme of :mod:`trisearch.draws`.
The baselines (R, RU, RW, LF, LFP) are :func:`simulate_baseline_kernel`, checked by
``properties/test_differential_baselines.py``.
"""

from trisearch.kernel.baselines import simulate_baseline_kernel
from trisearch.kernel.engine import KernelResult, simulate_kernel
from trisearch.kernel.world import KernelWorld

__all__ = ["KernelResult", "KernelWorld", "simulate_baseline_kernel", "simulate_kernel"]


def warm_up() -> None:
    """Compile (or load from the cache) every kernel function once, on a tiny map, so that
    worker processes forked afterwards start with them ready (sweeps call this first)."""
    from shapely.geometry import box

    from trisearch.kernel.baselines import simulate_baseline_kernel
    from trisearch.maps.model import SearchMap
    from trisearch.params import Params

    tiny = SearchMap(area=box(0.0, 0.0, 4.0, 3.0), targets=((3.5, 2.5),), name="warm-up")
    kw = KernelWorld.build(tiny, Params(), robots=2)
    for situation in (1, 2):
        r = simulate_kernel(None, kworld=kw, robots=2, situation=situation, seed=0)
        r.summary()
    from trisearch.algorithm.world import World

    world = World.build(tiny, Params(), robots=2)
    for alg in ("r", "ru", "rw", "lf", "lfp"):
        simulate_baseline_kernel(world, alg, robots=2, situation=2, seed=0, paths=False)


def compile_notice() -> str | None:
    """The one line to show before a kernel run whose compiled search is not in numba's cache
    yet (the first run after an install or a change of the kernel: about 30 s of CPU on a
    2-core machine, benchmarks/kernel.py --jit-only), or None when it is cached or the cache
    cannot be inspected."""
    from trisearch.kernel._search import run_search

    try:
        cached = bool(run_search._cache._cache_file._load_index())
    except Exception:  # a numba without these internals: say nothing rather than guess
        return None
    if cached or run_search.signatures:
        return None
    return "compiling the search kernel, once (cached afterwards), ~30 s of CPU ..."


__all__ += ["compile_notice", "warm_up"]
