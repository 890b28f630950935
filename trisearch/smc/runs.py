"""The runs of a check: the sweep's runs 0, 1, 2, ... from its store, computed by its executors.

Run ``i`` is the sweep's run ``i``: :class:`~trisearch.sweep.plan.RunSpec` with the seed
:func:`~trisearch.sweep.plan.run_seed` of the key ``map hash|params hash`` (faults included,
as ``compare`` makes it), in a :class:`~trisearch.sweep.store.SweepStore` pinned to the map,
the parameters, the code version and the loop cap.  Runs are added to the store in one
transaction per chunk (:data:`CHUNK` rows or :data:`FLUSH_S` seconds), not one per run: at
10^5 runs an fsync each would cost more than the runs.

A property about ``done`` does not need a run's collisions, whose continuous-time part (the
clearance of §3.3's motion) costs ten times the run itself on the kernel: such runs are
stored with ``collisions = -1`` (not computed) under the parameter identity
``...+smc-nocollisions``, so they never mix with the rows of ``compare`` or of a collision
property, which hold every column.
"""

from __future__ import annotations

import functools
import hashlib
import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from trisearch import __version__
from trisearch.algorithm.faults import Faults
from trisearch.maps.geojson import to_geojson
from trisearch.maps.model import SearchMap
from trisearch.params import Params
from trisearch.sweep.plan import RunSpec, map_hash, params_hash, run_seed
from trisearch.sweep.runner import ENGINE_ALGORITHMS, RunContext, kernel_world, run_spec
from trisearch.sweep.store import RunRow, SweepStore

__all__ = ["RunSource", "run_outcome"]

#: Rows added to the store per transaction, at most; and seconds between additions.
CHUNK = 2048
FLUSH_S = 2.0


def run_outcome(ctx: RunContext, spec: RunSpec, *, collisions: bool = True) -> RunRow:
    """The row of one run, as :func:`~trisearch.sweep.runner.run_spec` gives it; with
    ``collisions=False`` on the kernel (S1-S3), without computing the collisions (-1)."""
    if collisions or ctx.engine != "kernel" or spec.algorithm not in ENGINE_ALGORITHMS:
        return run_spec(ctx, spec)
    from trisearch.kernel import simulate_kernel

    t0 = time.perf_counter()
    r = simulate_kernel(None, kworld=kernel_world(ctx, spec.robots),  # type: ignore[arg-type]
                        algorithm=spec.algorithm, robots=spec.robots, situation=spec.situation,
                        seed=spec.seed, max_loops=ctx.max_loops,
                        faults=Faults.from_dict(ctx.faults))
    return RunRow(spec.algorithm, spec.robots, spec.situation, spec.index, spec.seed, r.loops,
                  float(r.search_time), -1, len(r.targets_found), float(r.visited_fraction),
                  bool(r.terminated), time.perf_counter() - t0)


@dataclass
class RunSource:
    """Runs 0..n-1 of one configuration, from the store or computed (:meth:`upto`)."""

    search_map: SearchMap
    params: Params
    algorithm: str
    robots: int
    situation: int
    db: Path
    cap: int | None
    collisions: bool
    faults: Faults | None = None
    jobs: int = 1
    scheduler: str | None = None
    engine: str = "kernel"
    rows: list[RunRow] = field(default_factory=list)
    computed: int = 0

    def __post_init__(self) -> None:
        mh, ph = map_hash(self.search_map), params_hash(self.params)
        fault_dict = self.faults.to_dict() if self.faults is not None and self.faults.active \
            else None
        if fault_dict is not None:  # as trisearch.sweep.sweep.run_sweep makes it
            ph += "+faults-" + hashlib.sha256(json.dumps(fault_dict, sort_keys=True)
                                              .encode()).hexdigest()[:12]
        self.key = f"{mh}|{ph}"
        self.ctx = RunContext(json.dumps(to_geojson(self.search_map)), self.params.to_dict(),
                              mh, self.cap, self.engine, fault_dict)
        self._identity: dict[str, Any] = {
            "map_name": self.search_map.name, "map_hash": mh, "code_version": __version__,
            "params_hash": ph if self.collisions else ph + "+smc-nocollisions",
            "max_loops": self.cap}

    def spec(self, i: int) -> RunSpec:
        """Run ``i`` (its seed by the sweep's scheme)."""
        return RunSpec(self.algorithm, self.robots, self.situation, i,
                       run_seed(self.key, self.algorithm, self.robots, self.situation, i))

    def upto(self, n: int) -> list[RunRow]:
        """Runs 0..n-1 in index order (computing those the store lacks)."""
        if n > len(self.rows):
            self._fill(n)
        return self.rows[:n]

    def _fill(self, n: int) -> None:
        from trisearch.sweep.executors import execute

        store = SweepStore(self.db, **self._identity)
        try:
            store.record_engine(self.engine)
            done = store.done_keys()
            todo = [self.spec(i) for i in range(len(self.rows), n)]
            todo = [s for s in todo if s.key not in done]
            if todo:
                self._warm()
                buffer: list[RunRow] = []
                last = [time.monotonic()]

                def on_result(row: RunRow) -> None:
                    buffer.append(row)
                    if len(buffer) >= CHUNK or time.monotonic() - last[0] > FLUSH_S:
                        store.add_many(buffer)
                        buffer.clear()
                        last[0] = time.monotonic()

                try:
                    execute(self.ctx, todo, on_result, jobs=self.jobs, scheduler=self.scheduler,
                            task=functools.partial(run_outcome, collisions=self.collisions))
                finally:
                    store.add_many(buffer)  # what finished is kept, even on Ctrl-C
                self.computed += len(todo)
            wanted = {self.spec(0).key[:3]}
            rows = [r for r in store.rows(situation=self.situation)
                    if (r.algorithm, r.robots, r.situation) in wanted and r.run_index < n]
        finally:
            store.close()
        self.rows = sorted(rows, key=lambda r: r.run_index)

    def _warm(self) -> None:
        """Compile the kernel and build its world here once: forked workers inherit both."""
        if self.engine == "kernel" and self.algorithm in ENGINE_ALGORITHMS:
            from trisearch.kernel import warm_up

            warm_up(self.faults, [self.algorithm])
            kernel_world(self.ctx, self.robots)
