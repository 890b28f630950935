"""One sweep: plan the runs, skip what the database holds, run the rest, return the rows."""

from __future__ import annotations

import hashlib
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from trisearch import __version__
from trisearch.algorithm.faults import Faults
from trisearch.errors import InputError
from trisearch.maps.geojson import to_geojson
from trisearch.maps.model import SearchMap
from trisearch.params import Params
from trisearch.sweep.executors import execute
from trisearch.sweep.plan import map_hash, params_hash, plan_runs
from trisearch.sweep.runner import RunContext
from trisearch.sweep.store import RunRow, SweepStore

__all__ = ["SweepOutcome", "run_sweep"]


@dataclass(frozen=True)
class SweepOutcome:
    """The rows of a sweep (stored earlier or now), how many ran now, and the wall time."""

    rows: list[RunRow]
    planned: int
    ran: int
    wall_time: float


def run_sweep(search_map: SearchMap, params: Params, *, algorithms: list[str],
              robots: list[int], situations: list[int], runs: int, db: Path, jobs: int = 1,
              scheduler: str | None = None, max_loops: int | None = None,
              progress: bool = True, desc: str = "compare",
              engine: str = "kernel", faults: Faults | None = None) -> SweepOutcome:
    """Run every planned run not yet in ``db`` and return all of the sweep's rows.

    ``engine`` (``kernel`` or ``reference``) gives the same rows either way (the differential
    property); the store records which engine made the sweep.  ``faults`` (S1-S3, either
    engine) are part of the store's parameter identity: rows with and without
    faults never mix."""
    from trisearch.algorithm.world import World

    if max_loops is not None and (isinstance(max_loops, bool) or max_loops < 1):
        raise InputError(f"--max-loops must be >= 1, got {max_loops}")

    World.build(search_map, params, robots=max(robots))  # bad starts etc. fail here, early
    if search_map.starts and max(robots) > len(search_map.starts):
        raise InputError(f"--robots: {max(robots)} robots but the map has only "
                         f"{len(search_map.starts)} start places")
    mh, ph = map_hash(search_map), params_hash(params)
    fault_dict = faults.to_dict() if faults is not None and faults.active else None
    if fault_dict is not None:
        ph += "+faults-" + hashlib.sha256(json.dumps(fault_dict, sort_keys=True)
                                          .encode()).hexdigest()[:12]
    store = SweepStore(db, map_name=search_map.name, map_hash=mh, params_hash=ph,
                       code_version=__version__, max_loops=max_loops)
    try:
        specs = plan_runs(f"{mh}|{ph}", algorithms, robots, situations, runs)
        done = store.done_keys()
        todo = [s for s in specs if s.key not in done]
        ctx = RunContext(json.dumps(to_geojson(search_map)), params.to_dict(), mh, max_loops,
                         engine, fault_dict)
        store.record_engine(engine)
        bar = None
        if progress and todo:
            from tqdm import tqdm

            bar = tqdm(total=len(specs), initial=len(specs) - len(todo), unit="run",
                       desc=desc, file=sys.stderr, dynamic_ncols=True)

        def on_result(row: RunRow) -> None:
            store.add(row)
            if bar is not None:
                bar.update(1)

        t0 = time.perf_counter()
        if engine == "kernel" and todo:
            from trisearch.kernel import warm_up

            warm_up()  # compile once here: forked workers inherit the compiled kernel
        try:
            execute(ctx, todo, on_result, jobs=jobs, scheduler=scheduler)
        finally:
            if bar is not None:
                bar.close()
        wall = time.perf_counter() - t0
        keys = {s.key for s in specs}
        rows = [r for r in store.rows()
                if (r.algorithm, r.robots, r.situation, r.run_index) in keys]
    finally:
        store.close()
    return SweepOutcome(rows, len(specs), len(todo), wall)
