"""The differential check: the kernel's run against the reference's, loop by loop.

:func:`compare_runs` runs both engines on one world with the same algorithm, robots,
situation and seed, and returns the first difference as a message (``None`` when the runs are
the same): positions at every loop, the stop loop and reason, then the search time and every
member of the JSON summary, bit for bit (the targets found, collisions, clearance, distances,
the ``faults`` member: both engines compute the same floats in the same order).  Faults
(failures, fail rate, message loss) are given to both engines alike.  The property
suite (``properties/test_differential.py``) and ``benchmarks/kernel.py`` call it.
"""

from __future__ import annotations

import json

from trisearch.algorithm.faults import Faults
from trisearch.algorithm.loop import RunResult, simulate
from trisearch.algorithm.world import World
from trisearch.kernel.engine import KernelResult, simulate_kernel
from trisearch.kernel.world import KernelWorld

__all__ = ["compare_runs", "first_difference"]


def first_difference(ref: RunResult, ker: KernelResult) -> str | None:
    """The first way ``ker`` differs from ``ref`` (module docstring), or None."""
    kw = ker.kworld
    ref_pos = [rec.positions for rec in ref.records]
    if ker.positions.shape[0] != len(ref_pos):
        return (f"the reference stops after {len(ref_pos) - 1} loops ({ref.reason}), the kernel "
                f"after {ker.positions.shape[0] - 1} ({ker.stop})")
    for k, positions in enumerate(ref_pos):
        got = tuple(kw.vertex(int(v)) for v in ker.positions[k])
        if got != positions:
            robots = [i for i in range(len(got)) if got[i] != positions[i]]
            return (f"loop {k}: robot(s) {robots[:5]} at {[got[i] for i in robots[:5]]} in the "
                    f"kernel, {[positions[i] for i in robots[:5]]} in the reference")
    if ref.search_time != ker.search_time:
        return f"search time {ref.search_time!r} s (reference) vs {ker.search_time!r} s (kernel)"
    a = json.loads(json.dumps(ref.summary()))
    b = json.loads(json.dumps(ker.summary()))
    for key in a:
        if a[key] != b.get(key):
            return f"{key}: {str(a[key])[:200]} (reference) vs {str(b.get(key))[:200]} (kernel)"
    if set(b) != set(a):
        return f"summary keys: {sorted(a)} (reference) vs {sorted(b)} (kernel)"
    return None


def compare_runs(world: World, *, algorithm: str, robots: int, situation: int, seed: int,
                 max_loops: int | None = None, kworld: KernelWorld | None = None,
                 faults: Faults | None = None
                 ) -> tuple[str | None, RunResult, KernelResult]:
    """Run both engines and return (first difference or None, reference run, kernel run)."""
    ref = simulate(None, world=world, algorithm=algorithm, robots=robots, situation=situation,
                   seed=seed, max_loops=max_loops, faults=faults)
    kw = kworld if kworld is not None else KernelWorld.from_world(world)
    ker = simulate_kernel(None, kworld=kw, algorithm=algorithm, robots=robots,
                          situation=situation, seed=seed, max_loops=max_loops, faults=faults)
    return first_difference(ref, ker), ref, ker
