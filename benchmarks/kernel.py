"""Kernel vs reference: robot-steps per second, scale, growth and JIT compile time.

    python benchmarks/kernel.py [--quick] [--skip-scale] [--json OUT.json]
    python benchmarks/kernel.py --summary-only [--reps N]

Prints, measured in this one process run (CPU time of this process, so that other load on the
machine does not count), interleaved reference/kernel runs with the same seeds:

1. robot-steps/s of the reference and the kernel, S1 and S3, 1 / 4 / 16 robots, situation II,
   on a 30 m x 30 m open map, with r_c = 1000 (shared knowledge) and the default r_c;
   medians over the repetitions and the ratio of the medians;
2. one S3 run, situation II, 100 robots on an open map of about 10^6 accessible vertices:
   build and search time, peak RSS;
3. the growth exponent of kernel search time against V (4 robots, S3, situation II) over
   10^3 ... 10^6 vertices (least squares on log-log);
4. JIT compile time: a fresh cache directory (first run) and the cached second run, each in a
   child process (``trisearch run --engine kernel --json`` on paper-fig1, 3 robots): wall and
   CPU time of the child.

A robot-step is one robot in one loop.  Every kernel run of part 1 is also checked equal to its
reference run (kernel.differential.first_difference).

0. (also alone with ``--summary-only``) the kernel *with its summary* (``run --json``: search
   time, distances, collisions, clearance, visited count): robot-steps per CPU-second of search
   plus summary, S1 and S3, 1 / 4 / 16 robots, both r_c, and the summary's share of the CPU
   time; medians over ``--reps`` seeds.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
from shapely.geometry import box

from trisearch.algorithm.loop import simulate
from trisearch.algorithm.world import World
from trisearch.kernel import KernelWorld, simulate_kernel
from trisearch.kernel.differential import first_difference
from trisearch.maps.model import SearchMap
from trisearch.params import Params


def open_map(side: float) -> SearchMap:
    return SearchMap(area=box(0.0, 0.0, side, side), name=f"open-{side:g}m")


def steps_table(reps: int, robots_list: list[int]) -> list[dict]:
    rows = []
    for r_c in (1000.0, Params().r_c):
        params = Params(r_c=r_c)
        for robots in robots_list:
            world = World.build(open_map(30.0), params, robots=robots)
            kw = KernelWorld.from_world(world)
            simulate_kernel(None, kworld=kw, robots=robots, situation=2, seed=0)  # warm
            for alg in ("s1", "s3"):
                ref_rate, ker_rate = [], []
                for rep in range(reps):
                    t = time.process_time()
                    ref = simulate(None, world=world, algorithm=alg, robots=robots,
                                   situation=2, seed=rep)
                    ref_rate.append(ref.loops * robots / (time.process_time() - t))
                    t = time.process_time()
                    ker = simulate_kernel(None, kworld=kw, algorithm=alg, robots=robots,
                                          situation=2, seed=rep)
                    ker_rate.append(ker.loops * robots / max(time.process_time() - t, 1e-9))
                    diff = first_difference(ref, ker)
                    if diff:
                        raise SystemExit(f"kernel differs from the reference: {diff}")
                row = {"algorithm": alg, "robots": robots, "r_c": r_c, "V": kw.n,
                       "reference_steps_per_s": statistics.median(ref_rate),
                       "kernel_steps_per_s": statistics.median(ker_rate)}
                row["ratio"] = row["kernel_steps_per_s"] / row["reference_steps_per_s"]
                rows.append(row)
                print(f"  {alg} {robots:>2} robots r_c={r_c:<6g} V={kw.n}: reference "
                      f"{row['reference_steps_per_s']:>10,.0f}/s  kernel "
                      f"{row['kernel_steps_per_s']:>12,.0f}/s  ratio {row['ratio']:>7.1f}x",
                      flush=True)
    return rows


def summary_table(reps: int, robots_list: list[int]) -> list[dict]:
    """Part 0: the kernel with its summary (module docstring), compiled as a sweep has it
    (kernel.warm_up: a single small run in a fresh cache would take the interpreted summary)."""
    from trisearch.kernel import warm_up

    warm_up()
    rows = []
    for r_c in (1000.0, Params().r_c):
        params = Params(r_c=r_c)
        for robots in robots_list:
            kw = KernelWorld.build(open_map(30.0), params, robots=robots)
            simulate_kernel(None, kworld=kw, robots=robots, situation=2, seed=0).summary()
            for alg in ("s1", "s3"):
                rates, shares, walls = [], [], []
                for rep in range(reps):
                    w0 = time.perf_counter()
                    t0 = time.process_time()
                    ker = simulate_kernel(None, kworld=kw, algorithm=alg, robots=robots,
                                          situation=2, seed=rep)
                    t1 = time.process_time()
                    ker.summary()
                    t2 = time.process_time()
                    w2 = time.perf_counter()
                    rates.append(ker.loops * robots / max(t2 - t0, 1e-9))
                    walls.append(ker.loops * robots / max(w2 - w0, 1e-9))
                    shares.append((t2 - t1) / max(t2 - t0, 1e-9))
                row = {"algorithm": alg, "robots": robots, "r_c": r_c, "V": kw.n,
                       "steps_per_s_with_summary": statistics.median(rates),
                       "steps_per_wall_s_with_summary": statistics.median(walls),
                       "summary_share": statistics.median(shares)}
                rows.append(row)
                print(f"  {alg} {robots:>2} robots r_c={r_c:<6g}: with summary "
                      f"{row['steps_per_s_with_summary'] / 1e6:>6.2f} M/CPU-s "
                      f"({row['steps_per_wall_s_with_summary'] / 1e6:.2f} M/wall-s), summary "
                      f"{100 * row['summary_share']:>4.0f} % of the CPU time", flush=True)
    return rows


def kernel_only_rate(side: float, robots: int, alg: str, reps: int, r_c: float) -> float:
    kw = KernelWorld.build(open_map(side), Params(r_c=r_c), robots=robots)
    simulate_kernel(None, kworld=kw, algorithm=alg, robots=robots, situation=2, seed=0)
    rates = []
    for rep in range(reps):
        t = time.process_time()
        r = simulate_kernel(None, kworld=kw, algorithm=alg, robots=robots, situation=2,
                            seed=rep)
        rates.append(r.loops * robots / (time.process_time() - t))
    return statistics.median(rates)


def scale_run(side: float, robots: int) -> dict:
    t0, c0 = time.perf_counter(), time.process_time()
    kw = KernelWorld.build(open_map(side), Params(), robots=robots, max_vertices=2_000_000)
    t1, c1 = time.perf_counter(), time.process_time()
    r = simulate_kernel(None, kworld=kw, algorithm="s3", robots=robots, situation=2, seed=1)
    t2, c2 = time.perf_counter(), time.process_time()
    s = r.summary()
    t3, c3 = time.perf_counter(), time.process_time()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return {"V": kw.n, "robots": robots, "loops": r.loops, "reason": s["reason"],
            "visited_fraction": s["visited_fraction"], "build_s": t1 - t0,
            "search_s": t2 - t1, "summary_s": t3 - t2, "total_s": t3 - t0,
            "build_cpu_s": c1 - c0, "search_cpu_s": c2 - c1, "summary_cpu_s": c3 - c2,
            "total_cpu_s": c3 - c0, "peak_rss_mb": rss}


def growth(sides: list[float]) -> dict:
    vs, ts = [], []
    for side in sides:
        kw = KernelWorld.build(open_map(side), Params(), robots=4, max_vertices=2_000_000)
        simulate_kernel(None, kworld=kw, robots=4, situation=2, seed=0)
        t = time.process_time()
        simulate_kernel(None, kworld=kw, robots=4, situation=2, seed=1)
        vs.append(kw.n)
        ts.append(time.process_time() - t)
        print(f"  V = {kw.n:>9,}: {ts[-1]:.3f} s", flush=True)
    slope = float(np.polyfit(np.log(vs), np.log(ts), 1)[0])
    return {"V": vs, "seconds": ts, "exponent": slope}


def compile_times() -> dict:
    cmd = [sys.executable, "-c", "import sys; from trisearch.cli.main import main; "
           "sys.exit(main())", "run", "--builtin", "paper-fig1", "--robots",
           "3", "--engine", "kernel", "--json"]
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("first_run", "cached_run"):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            res = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
            wall = time.perf_counter() - t
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            out[label + "_wall_s"] = round(wall, 2)
            out[label + "_cpu_s"] = round(after.ru_utime - before.ru_utime
                                          + after.ru_stime - before.ru_stime, 2)
            out[label + "_notice"] = res.stderr.strip().splitlines()[-1:] or [""]
    return out


def load() -> str:
    """The machine's load (1, 5, 15 min), printed with every part: other load slows the wall
    time, and the CPU time less."""
    return "load " + ", ".join(f"{x:.2f}" for x in os.getloadavg())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions, smaller scale")
    ap.add_argument("--skip-scale", action="store_true", help="skip the 10^6-vertex run")
    ap.add_argument("--json", metavar="OUT.json", help="also write the figures as JSON")
    ap.add_argument("--summary-only", action="store_true",
                    help="only part 0: the kernel with its summary")
    ap.add_argument("--reps", type=int, default=None, help="repetitions (default 3, 1 quick)")
    ap.add_argument("--jit-only", action="store_true", help="only part 4: JIT compile time")
    ap.add_argument("--scale-only", action="store_true",
                    help="only part 2: the 100-robot run on about 10^6 vertices")
    args = ap.parse_args(argv)
    reps = args.reps or (1 if args.quick else 3)
    out: dict = {}
    print(f"{load()} at the start ({os.cpu_count()} CPUs)", flush=True)
    try:
        return _parts(args, reps, out)
    finally:
        print(f"{load()} at the end", flush=True)


def _parts(args: argparse.Namespace, reps: int, out: dict) -> int:
    if args.jit_only:
        print("4. JIT compile time (child processes)", flush=True)
        out["jit"] = compile_times()
        print("  " + json.dumps(out["jit"]), flush=True)
        return 0
    if args.scale_only:
        side = 300.0 if args.quick else 930.0
        print(f"2. S3, situation II, 100 robots, open {side:g} m x {side:g} m", flush=True)
        simulate_kernel(open_map(10.0), robots=2, seed=0).summary()  # compile outside the clock
        print("  " + json.dumps(scale_run(side, 100)), flush=True)
        return 0
    print(f"0. kernel with its summary, 30 m x 30 m open map, situation II (medians of {reps}, "
          "CPU time)", flush=True)
    out["with_summary"] = summary_table(reps, [1, 4, 16])
    if args.summary_only:
        if args.json:
            with open(args.json, "w", encoding="utf-8") as fh:
                json.dump(out, fh, indent=2)
        return 0
    print("1. robot-steps/s on a 30 m x 30 m open map, situation II (medians of "
          f"{reps}, CPU time)", flush=True)
    out["steps"] = steps_table(reps, [1, 4, 16])
    rate = kernel_only_rate(30.0, 4, "s1", reps, 1000.0)
    print(f"  kernel S1, 4 robots, shared knowledge: {rate:,.0f} robot-steps/s", flush=True)
    out["kernel_s1_shared_4"] = rate
    if not args.skip_scale:
        side = 300.0 if args.quick else 930.0
        print(f"2. S3, situation II, 100 robots, open {side:g} m x {side:g} m", flush=True)
        out["scale"] = scale_run(side, 100)
        print("  " + json.dumps(out["scale"]), flush=True)
        print("3. growth of kernel time with V (4 robots, S3, situation II)", flush=True)
        sides = [30.0, 95.0, 300.0] if args.quick else [30.0, 95.0, 300.0, 930.0]
        out["growth"] = growth(sides)
        print(f"  exponent {out['growth']['exponent']:.2f}", flush=True)
    print("4. JIT compile time (child processes)", flush=True)
    out["jit"] = compile_times()
    print("  " + json.dumps(out["jit"]), flush=True)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(out, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
