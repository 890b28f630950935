"""The fuzz property of issue 14 on a large budget.

    python benchmarks/fuzz.py [--count 100000] [--seed 0] [--timeout 10] [--memory-mb 3072]
                              [--cli-every 200] [--save DIR]

Every input -- a structural or byte-level mutant of a GeoJSON, WKT or ROS YAML map, a PGM
image, a TOML parameter file, a trace, a counterexample ``run.json``, an SQLite store, a ROS
``trisearch:`` block, a trace drawn as ``replay --no-check`` draws it, or a map whose names
must land as text in the player and the Markdown (see :mod:`trisearch._hostile`) -- must
either work or be refused with one line: no traceback, no
hang over ``--timeout`` seconds, no memory over ``--memory-mb`` (the address-space limit of the
worker process, so a blow-up is a ``MemoryError``, counted as a failure).  Every
``--cli-every``-th map also goes through the whole ``trisearch check`` (exit 0/1, or 2 with one
line on stderr).  The run is one worker process (the machine is shared); the summary gives the
count, the wall time, the outcomes per kind and every distinct failure.  Exit 1 on a failure.
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import io
import multiprocessing as mp
import random
import resource
import sys
import tempfile
import time
from pathlib import Path


def _cli_check(kind: str, payload: bytes, workdir: Path, seconds: float) -> str:
    """'' if ``trisearch check`` obeys the rule on this map, else why not."""
    from trisearch._hostile import seeds, time_limit
    from trisearch.cli.main import main

    path = workdir / ("cli.geojson" if kind == "geojson" else "cli.wkt" if kind == "wkt"
                      else "cli.yaml")
    if kind == "pgm":
        (workdir / "fuzz.pgm").write_bytes(payload)
        path.write_bytes(seeds()["yaml"])
    else:
        if kind == "yaml":
            (workdir / "fuzz.pgm").write_bytes(seeds()["pgm"])
        path.write_bytes(payload)
    err = io.StringIO()
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err), \
                time_limit(seconds):
            code = main(["check", str(path), "--json", "--max-vertices", "20000"])
    except BaseException as exc:  # noqa: BLE001 - anything escaping main breaks the rule
        return f"cli: {type(exc).__name__}: {str(exc)[:200]}"
    text = err.getvalue()
    if code not in (0, 1, 2) or (code == 2 and text.count("\n") != 1):
        return f"cli: exit {code}, stderr {text[:300]!r}"
    return ""


def _worker(args: argparse.Namespace, queue: mp.Queue) -> None:
    limit = args.memory_mb * 2**20
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    from trisearch._hostile import KINDS, attempt, judge, mutate, seeds

    seeds()  # build the seeds once, outside the timing of the inputs
    rnd = random.Random(args.seed)
    outcomes: collections.Counter[tuple[str, str]] = collections.Counter()
    failures: dict[str, tuple[str, bytes]] = {}
    slowest = (0.0, "")
    maps: collections.Counter[str] = collections.Counter()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as d:
        work = Path(d)
        for n in range(args.count):
            kind = KINDS[n % len(KINDS)]
            payload = mutate(kind, rnd)
            t = time.perf_counter()
            result = attempt(kind, payload, work, seconds=args.timeout)
            dt = time.perf_counter() - t
            slowest = max(slowest, (dt, kind))
            outcomes[(kind, result.outcome)] += 1
            verdict = judge(result)
            why = verdict.reason
            if kind in ("geojson", "wkt", "yaml", "pgm"):
                maps[kind] += 1
                if verdict.ok and args.cli_every and maps[kind] % args.cli_every == 0:
                    why = _cli_check(kind, payload, work, args.timeout)
                    outcomes[(kind, "cli")] += 1
            if why:
                key = f"{kind}: {why.strip().splitlines()[-1][:160]}"
                failures.setdefault(key, (why, payload))
            if (n + 1) % 10_000 == 0:
                print(f"  {n + 1} inputs, {time.perf_counter() - t0:.0f} s, "
                      f"{len(failures)} distinct failures", file=sys.stderr, flush=True)
    queue.put({"count": args.count, "seconds": time.perf_counter() - t0,
               "outcomes": dict(outcomes), "failures": failures, "slowest": slowest,
               "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024})


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=100_000, help="inputs (default 100000)")
    ap.add_argument("--seed", type=int, default=0, help="random seed of the mutations")
    ap.add_argument("--timeout", type=float, default=10.0, help="T: seconds per input (10)")
    ap.add_argument("--memory-mb", type=int, default=3072, help="M: address space (3072)")
    ap.add_argument("--cli-every", type=int, default=200,
                    help="also run `trisearch check` on every N-th map (200; 0 = never)")
    ap.add_argument("--save", type=Path, metavar="DIR", help="write each failing input here")
    args = ap.parse_args()
    queue: mp.Queue = mp.get_context("fork").Queue()
    proc = mp.get_context("fork").Process(target=_worker, args=(args, queue))
    t0 = time.perf_counter()
    proc.start()
    report = None
    while proc.is_alive() or not queue.empty():
        with contextlib.suppress(Exception):
            report = queue.get(timeout=1.0)
            break
    proc.join()
    if report is None:
        print(f"the fuzz worker died (exit {proc.exitcode}) after "
              f"{time.perf_counter() - t0:.0f} s")
        return 1
    print(f"{report['count']} inputs in {report['seconds']:.1f} s "
          f"({report['count'] / report['seconds']:.0f}/s), seed {args.seed}, T = "
          f"{args.timeout:g} s, M = {args.memory_mb} MiB; worker peak "
          f"{report['peak_mib']:.0f} MiB; slowest input {report['slowest'][0]:.2f} s "
          f"({report['slowest'][1]})")
    kinds = sorted({k for k, _ in report["outcomes"]})
    print(f"{'kind':>11} {'works':>7} {'refused':>8} {'crash':>6} {'hang':>5} {'cli':>5}")
    for k in kinds:
        row = [report["outcomes"].get((k, o), 0) for o in ("works", "refused", "crash",
                                                              "hang", "cli")]
        print(f"{k:>11} " + " ".join(f"{v:>{w}}" for v, w in zip(row, (7, 8, 6, 5, 5),
                                                                   strict=True)))
    failures = report["failures"]
    print(f"{len(failures)} distinct failures")
    for n, (key, (why, payload)) in enumerate(sorted(failures.items())):
        print(f"- {key}")
        if args.save:
            args.save.mkdir(parents=True, exist_ok=True)
            (args.save / f"failure-{n}.bin").write_bytes(payload)
            (args.save / f"failure-{n}.txt").write_text(why)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
