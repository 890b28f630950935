"""Run a sweep's specs serially, in a process pool, or on a Dask cluster.

Every executor hands each finished run to ``on_result`` in the main process, which stores it
in its own transaction.  A run's result depends only on its spec (its seed), never on which
worker ran it or in which order, so ``--jobs`` and ``--scheduler`` do not change the table.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait

from trisearch.errors import InputError
from trisearch.sweep.plan import RunSpec
from trisearch.sweep.runner import RunContext, run_spec
from trisearch.sweep.store import RunRow

__all__ = ["execute"]

OnResult = Callable[[RunRow], None]


def _serial(ctx: RunContext, specs: Sequence[RunSpec], on_result: OnResult) -> None:
    for spec in specs:
        on_result(run_spec(ctx, spec))


def _pool(ctx: RunContext, specs: Sequence[RunSpec], on_result: OnResult, jobs: int) -> None:
    # A bounded window of futures keeps memory flat on long sweeps.
    window = 4 * jobs
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        pending: set[Future[RunRow]] = set()
        it = iter(specs)
        for spec in it:
            pending.add(pool.submit(run_spec, ctx, spec))
            if len(pending) >= window:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    on_result(f.result())
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in done:
                on_result(f.result())


def _dask(ctx: RunContext, specs: Sequence[RunSpec], on_result: OnResult, address: str) -> None:
    try:
        from distributed import Client, as_completed
    except ImportError:  # pragma: no cover - dask is an optional dependency
        raise InputError("--scheduler needs dask.distributed: pip install 'trisearch[dask]'"
                         ) from None
    try:
        client = Client(address, timeout="20s")
    except (OSError, TimeoutError) as exc:
        raise InputError(f"--scheduler {address}: cannot connect ({exc})") from None
    try:
        ctx_future = client.scatter(ctx, broadcast=True)
        futures = client.map(run_spec, [ctx_future] * len(specs), list(specs), pure=False)
        for f in as_completed(futures):
            on_result(f.result())
    finally:
        client.close()


def execute(ctx: RunContext, specs: Sequence[RunSpec], on_result: OnResult, *, jobs: int = 1,
            scheduler: str | None = None) -> None:
    """Run every spec and hand each result to ``on_result`` as it finishes."""
    if jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {jobs}")
    if scheduler:
        _dask(ctx, specs, on_result, scheduler)
    elif jobs == 1 or len(specs) <= 1:
        _serial(ctx, specs, on_result)
    else:
        _pool(ctx, specs, on_result, jobs)
