"""Run a sweep's specs serially, in a process pool, or on a Dask cluster.

Every executor hands each finished run to ``on_result`` in the main process, which stores it
in its own transaction.  A run's result depends only on its spec (its seed), never on which
worker ran it or in which order, so ``--jobs`` and ``--scheduler`` do not change the table.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait

from trisearch.errors import InputError
from trisearch.io.limits import bounded
from trisearch.sweep.plan import RunSpec
from trisearch.sweep.runner import RunContext, run_spec
from trisearch.sweep.store import RunRow

__all__ = ["execute", "pool_size"]

#: Seconds between a worker's checks that its parent is still alive.
PARENT_POLL = 0.5
#: Runs per Dask task: a kernel run takes milliseconds, so one task per run spent more in
#: the scheduler and in round trips than in the runs.
DASK_CHUNK = 64

OnResult = Callable[[RunRow], None]
#: What a worker does with one spec (picklable: a module-level function or a partial of one).
Task = Callable[[RunContext, RunSpec], RunRow]


def _serial(ctx: RunContext, specs: Sequence[RunSpec], on_result: OnResult,
            task: Task = run_spec) -> None:
    for spec in specs:
        on_result(task(ctx, spec))


def pool_size(jobs: int, runs: int) -> int:
    """Workers for ``runs`` runs with ``--jobs jobs``: never more workers than runs, nor more
    than four per CPU."""
    return max(1, min(jobs, runs, 4 * (os.cpu_count() or 1)))


def _watch_parent(parent: int) -> None:
    """Exit this worker as soon as its parent is gone (e.g. killed with ``kill -9``)."""
    while True:
        time.sleep(PARENT_POLL)
        if os.getppid() != parent:
            os._exit(1)


def _worker_init(parent: int) -> None:
    """In each worker: leave Ctrl-C to the parent, and never outlive it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True,
                     name="trisearch-parent-watch").start()


def _pool(ctx: RunContext, specs: Sequence[RunSpec], on_result: OnResult, jobs: int,
          task: Task = run_spec) -> None:
    # A bounded window of futures keeps memory flat on long sweeps.
    workers = pool_size(jobs, len(specs))
    window = 4 * workers
    pool = ProcessPoolExecutor(max_workers=workers, initializer=_worker_init,
                               initargs=(os.getpid(),))
    try:
        pending: set[Future[RunRow]] = set()
        it = iter(specs)
        for spec in it:
            pending.add(pool.submit(task, ctx, spec))
            if len(pending) >= window:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    on_result(f.result())
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in done:
                on_result(f.result())
    except BaseException:
        # Ctrl-C or an error: stop at once; stored runs stay stored (one transaction each).
        workers_now = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in workers_now:
            proc.terminate()
        raise
    pool.shutdown(wait=True)


def _run_chunk(ctx: RunContext, specs: Sequence[RunSpec], task: Task = run_spec
               ) -> list[RunRow]:
    """Several runs in one task (Dask)."""
    return [task(ctx, spec) for spec in specs]


def _dask(ctx: RunContext, specs: Sequence[RunSpec], on_result: OnResult, address: str,
          task: Task = run_spec) -> None:
    try:
        from distributed import Client, as_completed
    except ImportError:  # pragma: no cover - dask is an optional dependency
        raise InputError("--scheduler needs dask.distributed: pip install 'trisearch[dask]'"
                         ) from None
    try:
        client = Client(address, timeout="20s")
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        reason = bounded(str(exc).splitlines()[0] if str(exc) else type(exc).__name__, 100)
        raise InputError(f"--scheduler {bounded(address)}: cannot connect ({reason}); expected "
                         f"an address like tcp://HOST:8786") from None
    try:
        ctx_future = client.scatter(ctx, broadcast=True)
        chunks = [list(specs[i:i + DASK_CHUNK]) for i in range(0, len(specs), DASK_CHUNK)]
        futures = client.map(_run_chunk, [ctx_future] * len(chunks), chunks,
                             [task] * len(chunks), pure=False)
        for _, rows in as_completed(futures, with_results=True):
            for row in rows:
                on_result(row)
    finally:
        client.close()


def execute(ctx: RunContext, specs: Sequence[RunSpec], on_result: OnResult, *, jobs: int = 1,
            scheduler: str | None = None, task: Task = run_spec) -> None:
    """Run every spec (``task``: :func:`~trisearch.sweep.runner.run_spec`, or another
    picklable function of (context, spec) giving a row) and hand each result to
    ``on_result`` as it finishes."""
    if jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {jobs}")
    if scheduler:
        _dask(ctx, specs, on_result, scheduler, task)
    elif pool_size(jobs, len(specs)) == 1:
        _serial(ctx, specs, on_result, task)
    else:
        _pool(ctx, specs, on_result, jobs, task)
