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
from trisearch.sweep.plan import RunSpec, map_hash, params_hash, plan_runs
from trisearch.sweep.runner import RunContext
from trisearch.sweep.store import RunRow, SweepStore

__all__ = ["SweepOutcome", "run_sweep"]

#: Seconds between looks at the store while other sweeps compute the runs they claimed.
WAIT_POLL_S = 0.5
#: Batches a sweep claims its runs in (so that sweeps started together share them).
ROUNDS = 8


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
        ctx = RunContext(json.dumps(to_geojson(search_map)), params.to_dict(), mh, max_loops,
                         engine, fault_dict)
        store.record_engine(engine)
        t0 = time.perf_counter()
        ran = _run_shared(store, ctx, specs, jobs=jobs, scheduler=scheduler,
                          progress=progress, desc=desc, engine=engine)
        wall = time.perf_counter() - t0
        keys = {s.key for s in specs}
        rows = [r for r in store.rows()
                if (r.algorithm, r.robots, r.situation, r.run_index) in keys]
    finally:
        store.release()
        store.close()
    return SweepOutcome(rows, len(specs), ran, wall)


def _run_shared(store: SweepStore, ctx: RunContext, specs: list[RunSpec], *, jobs: int,
                scheduler: str | None, progress: bool, desc: str, engine: str) -> int:
    """Compute the runs of ``specs`` the store lacks, in claimed batches, sharing them with
    any other sweep on the same store; wait for the runs others claimed.  Returns how many
    this process computed."""
    done = store.done_keys()
    todo = [s for s in specs if s.key not in done]
    batch = max(4 * jobs, -(-len(todo) // ROUNDS))
    bar = None
    if progress and todo:
        from tqdm import tqdm

        bar = tqdm(total=len(specs), initial=len(specs) - len(todo), unit="run",
                   desc=desc, file=sys.stderr, dynamic_ncols=True)

    def on_result(row: RunRow) -> None:
        store.add(row)
        if bar is not None:
            bar.update(1)

    ran, warmed = 0, False
    try:
        while todo:
            claimed = set(store.claim([s.key for s in todo], batch))
            mine = [s for s in todo if s.key in claimed]
            if mine:
                if engine == "kernel" and not warmed:
                    from trisearch.kernel import warm_up

                    # compile once here (the runs' specialisations): forked workers inherit it
                    warm_up(Faults.from_dict(ctx.faults) if ctx.faults else None,
                            {s.algorithm for s in todo})
                    warmed = True
                execute(ctx, mine, on_result, jobs=jobs, scheduler=scheduler)
                ran += len(mine)
            else:
                others = store.claimed_elsewhere(s.key for s in todo)
                if not others:
                    continue  # their owners are gone (or they are stored now): claim again
                if bar is not None:
                    owner = next(iter(others.values())).split(":")
                    bar.set_postfix_str(f"waiting for {len(others)} run(s) of pid "
                                        f"{owner[-2]}", refresh=False)
                time.sleep(WAIT_POLL_S)  # another sweep computes these: wait for them
            done = store.done_keys()
            todo = [s for s in todo if s.key not in done]
            if bar is not None:
                bar.n = len(specs) - len(todo)
                bar.refresh()
    finally:
        if bar is not None:
            bar.close()
    return ran
