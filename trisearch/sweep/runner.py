"""One run of a sweep: spec in, stored row out.  Picklable, so it runs in any process."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from trisearch.maps.geojson import loads_geojson
from trisearch.maps.model import SearchMap
from trisearch.params import Params
from trisearch.sweep.plan import RunSpec
from trisearch.sweep.store import RunRow

__all__ = ["ALGORITHMS", "RunContext", "kernel_world", "run_spec"]

#: Every algorithm a sweep can run: the paper's S1-S3 on the engine, and the baselines.
ALGORITHMS = ("s3", "s2", "s1", "lfp", "ru", "lf", "rw", "r")
ENGINE_ALGORITHMS = ("s1", "s2", "s3")


@dataclass(frozen=True)
class RunContext:
    """What every worker needs: the map as GeoJSON text and the parameters (picklable)."""

    map_geojson: str
    params: dict[str, Any]
    map_hash: str
    max_loops: int | None = None
    engine: str = "kernel"  # "kernel" (compiled) or "reference": the same runs, by either
    faults: dict[str, Any] | None = None  # Faults.to_dict() (S1-S3 only, either engine)


_WORLDS: dict[tuple[str, int], object] = {}
_KWORLDS: dict[tuple[str, int], object] = {}


def _world(ctx: RunContext, robots: int) -> object:
    from trisearch.algorithm.world import World

    key = (ctx.map_hash, robots)
    if key not in _WORLDS:
        search_map: SearchMap = loads_geojson(ctx.map_geojson, source="sweep map")
        _WORLDS.clear() if len(_WORLDS) > 64 else None
        _WORLDS[key] = World.build(search_map, Params(**ctx.params), robots=robots)
    return _WORLDS[key]


def _kworld(ctx: RunContext, robots: int) -> object:
    from trisearch.kernel import KernelWorld

    key = (ctx.map_hash, robots)
    if key not in _KWORLDS:
        _KWORLDS.clear() if len(_KWORLDS) > 64 else None
        _KWORLDS[key] = KernelWorld.from_world(_world(ctx, robots))  # type: ignore[arg-type]
    return _KWORLDS[key]


def kernel_world(ctx: RunContext, robots: int) -> object:
    """The compiled kernel's world of ``ctx`` for ``robots`` robots, built once per process."""
    return _kworld(ctx, robots)


def run_spec(ctx: RunContext, spec: RunSpec) -> RunRow:
    """Run ``spec`` and return its row (the result depends on the spec alone)."""
    t0 = time.perf_counter()
    world = _world(ctx, spec.robots)
    if spec.algorithm in ENGINE_ALGORITHMS and ctx.engine == "kernel":
        from trisearch.algorithm.faults import Faults
        from trisearch.kernel import simulate_kernel

        r = simulate_kernel(None, kworld=_kworld(ctx, spec.robots),  # type: ignore[arg-type]
                            algorithm=spec.algorithm, robots=spec.robots,
                            situation=spec.situation, seed=spec.seed, max_loops=ctx.max_loops,
                            faults=Faults.from_dict(ctx.faults))
        loops, seconds, collisions = r.loops, r.search_time, r.collisions["total"]
        found, coverage, terminated = len(r.targets_found), r.visited_fraction, r.terminated
    elif spec.algorithm in ENGINE_ALGORITHMS:
        from trisearch.algorithm.faults import Faults
        from trisearch.algorithm.loop import simulate

        r = simulate(None, None, algorithm=spec.algorithm, robots=spec.robots,  # type: ignore
                     situation=spec.situation, seed=spec.seed, world=world,  # type: ignore
                     max_loops=ctx.max_loops, faults=Faults.from_dict(ctx.faults))
        loops, seconds, collisions = r.loops, r.search_time, r.collisions["total"]
        found, coverage, terminated = len(r.targets_found), r.visited_fraction, r.terminated
    else:
        if ctx.engine == "kernel":
            from trisearch.kernel import simulate_baseline_kernel

            b = simulate_baseline_kernel(world, spec.algorithm, robots=spec.robots,  # type: ignore
                                         situation=spec.situation, seed=spec.seed,
                                         max_loops=ctx.max_loops, paths=False)
        else:
            from trisearch.baselines import simulate_baseline

            b = simulate_baseline(world, spec.algorithm, robots=spec.robots,  # type: ignore
                                  situation=spec.situation, seed=spec.seed,
                                  max_loops=ctx.max_loops)
        loops, seconds, collisions = b.loops, b.search_time, b.collisions
        found, coverage, terminated = b.targets_found, b.visited_fraction, b.terminated
    return RunRow(spec.algorithm, spec.robots, spec.situation, spec.index, spec.seed, loops,
                  float(seconds), int(collisions), int(found), float(coverage),
                  bool(terminated), time.perf_counter() - t0)
