"""Goals of ``trisearch smc`` (issue 24): how fast a guarantee is decided, and 10^5 runs.

    python benchmarks/smc.py [--jobs 2] [--runs 100000] [--pilot 1000] [--json FILE]

1. ``P>=0.95 [F<=k "done"]`` on paper-fig1, 3 robots, S3, situation I, with k the observed
   99th percentile of the loops of ``--pilot`` pilot runs (sweep run indices from 900 000 on,
   disjoint from the runs the test reads), decided by the SPRT (alpha = beta = 0.01,
   delta = 0.01) with ``--jobs`` processes from an empty store: verdict, runs used, wall and
   CPU seconds.  Goal: decided in <= 30 s on 2 cores.
2. ``P=? [F<=k "done"]`` from ``--runs`` runs (10^5) of the same floor (866 accessible
   vertices) with ``--jobs`` processes, then the same on a local Dask cluster of 2 workers
   (1 thread each): the numbers must be identical.  Goal: <= 5 minutes on 2 cores.

CPU is this process and its reaped children (the pool's workers); a Dask worker's CPU is not
seen (it is a child of the cluster's nanny, killed at close).  The load average before and
after each step is printed beside it (the machine may be shared).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from trisearch.maps import load_builtin  # noqa: E402
from trisearch.params import Params  # noqa: E402
from trisearch.smc import SmcSettings, check_property, parse_property  # noqa: E402


def _cpu() -> float:
    return sum(getattr(resource.getrusage(who), f) for who in (resource.RUSAGE_SELF,
               resource.RUSAGE_CHILDREN) for f in ("ru_utime", "ru_stime"))


def _load() -> str:
    return "/".join(f"{x:.1f}" for x in os.getloadavg())


def _timed(label: str, fn):  # type: ignore[no-untyped-def]
    load0, c0, t0 = _load(), _cpu(), time.perf_counter()
    out = fn()
    wall, cpu = time.perf_counter() - t0, _cpu() - c0
    print(f"{label}: wall {wall:.1f} s, CPU {cpu:.1f} s, load {load0} -> {_load()}",
          flush=True)
    return out, {"wall_s": wall, "cpu_s": cpu, "load_before": load0, "load_after": _load()}


def _pilot_k(n: int) -> tuple[int, float]:
    """The 99th percentile of the loops of n pilot runs (indices 900000..), and its share."""
    import numpy as np

    from trisearch.kernel import KernelWorld, simulate_kernel
    from trisearch.sweep.plan import map_hash, params_hash, run_seed

    m, p = load_builtin("paper-fig1"), Params()
    kw = KernelWorld.build(m, p, robots=3)
    key = f"{map_hash(m)}|{params_hash(p)}"
    loops = []
    for i in range(900_000, 900_000 + n):
        r = simulate_kernel(None, kworld=kw, robots=3, situation=1,
                            seed=run_seed(key, "s3", 3, 1, i))
        loops.append(r.loops if r.terminated else 10**9)
    k = int(np.percentile(loops, 99, method="higher"))
    return k, float(np.mean(np.array(loops) <= k))


def _numbers(r) -> dict:  # type: ignore[no-untyped-def,type-arg]
    d = r.to_dict()
    for key in ("wall_time", "computed_now"):
        d.pop(key)
    return d


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--runs", type=int, default=100_000)
    ap.add_argument("--pilot", type=int, default=1000)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    m = load_builtin("paper-fig1")
    print(f"machine: {os.cpu_count()} CPU(s); load {_load()}", flush=True)
    (k, share), t_pilot = _timed(f"pilot ({args.pilot} runs)", lambda: _pilot_k(args.pilot))
    print(f"k = {k} loops: the 99th percentile of the pilot ({share:.3f} of it done by k)")
    prop = parse_property(f'P>=0.95 [F<={k} "done"]')
    with tempfile.TemporaryDirectory() as tmp:
        r1, t1 = _timed(f"1. {prop.text}, --jobs {args.jobs}", lambda: check_property(
            m, Params(), prop, robots=3, jobs=args.jobs, db=Path(tmp) / "a.sqlite"))
    print(f"   verdict {r1.verdict} after {r1.runs} runs ({r1.computed} computed), estimate "
          f"{r1.estimate:.4f}, interval [{r1.interval[0]:.4f}, {r1.interval[1]:.4f}]; goal "
          f"<= 30 s: {'met' if t1['wall_s'] <= 30 else 'NOT met'}")
    est = parse_property(f'P=? [F<={k} "done"]')
    settings = SmcSettings(runs=args.runs)
    with tempfile.TemporaryDirectory() as tmp:
        r2, t2 = _timed(f"2. {est.text}, {args.runs} runs, --jobs {args.jobs}",
                        lambda: check_property(m, Params(), est, settings=settings, robots=3,
                                               jobs=args.jobs, db=Path(tmp) / "b.sqlite"))
    print(f"   estimate {r2.estimate:.5f}, interval [{r2.interval[0]:.5f}, "
          f"{r2.interval[1]:.5f}]; goal <= 300 s: {'met' if t2['wall_s'] <= 300 else 'NOT met'}")
    import distributed

    with tempfile.TemporaryDirectory() as tmp, distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        r3, t3 = _timed("3. the same on a LocalCluster of 2 workers",
                        lambda: check_property(m, Params(), est, settings=settings, robots=3,
                                               scheduler=c.scheduler_address,
                                               db=Path(tmp) / "c.sqlite"))
    same = _numbers(r3) == _numbers(r2)
    print(f"   estimate {r3.estimate:.5f}: identical to --jobs {args.jobs}: "
          f"{'yes' if same else 'NO'}; goal <= 300 s: "
          f"{'met' if t3['wall_s'] <= 300 else 'NOT met'}")
    if args.json:
        args.json.write_text(json.dumps({
            "k": k, "pilot": {"runs": args.pilot, "share_done_by_k": share, **t_pilot},
            "sprt": {**_numbers(r1), **t1}, "estimate": {**_numbers(r2), **t2},
            "dask": {**_numbers(r3), **t3}, "dask_identical": same}, indent=1))
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
