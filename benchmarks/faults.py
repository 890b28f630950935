"""What faults do to the search: terminated runs, collisions and loops, per fault scenario.

    python benchmarks/faults.py [--runs 100] [--jobs 2] [--max-loops 5000] [--json FILE]
                                [--engine kernel|reference] [--algorithms s3,s3-replan,s3-robust]

On the built-in maps paper-fig1 and corridor (two rooms, a one-lane corridor, every assumption
holds on it), with
3 robots, for S3 and the variants s3-replan and s3-robust (ours, algorithm/robust.py),
situations I and II, seeds 0..runs-1: no faults;
robot 0 vanishes at loop 20; robot 0 stays at loop 20; robot 0 stays at loop 0 (before anybody
heard where it stood); 10 % and 30 % of messages lost. Prints, per cell, the share of runs that
terminated (a stop rule held) with its 95 % Wilson interval, how they ended otherwise, the
share with a collision (Wilson), and the mean loops of the terminated runs with a 95 %
percentile-bootstrap interval (report/correctness.py); of the runs that did not terminate, how
many the stopped robots had cut (V_a minus their vertices disconnected, or a target seen only
from there: *not promised* for any algorithm, trisearch/verify/stop_cut.py). Then the cost of
robustness without faults: s3-robust minus s3, loops per seed (paired), mean with a bootstrap
interval, and how many runs were identical. Runs on the compiled kernel by default (the same
runs as the reference, faults included: properties/test_differential.py), ``--engine
reference`` on the explicit engine; the loop cap is the same for every run and printed, with
the wall and CPU time (this process and its workers).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from trisearch.algorithm.faults import Faults, RobotFailure  # noqa: E402
from trisearch.report.correctness import bootstrap_mean_ci, wilson  # noqa: E402

SCENARIOS = {
    "none": Faults(),
    "robot 0 vanishes at loop 20": Faults((RobotFailure(0, 20, "vanish"),)),
    "robot 0 stays at loop 20": Faults((RobotFailure(0, 20, "stay"),)),
    "robot 0 stays at loop 0": Faults((RobotFailure(0, 0, "stay"),)),
    "10 % of messages lost": Faults(message_loss=0.1),
    "30 % of messages lost": Faults(message_loss=0.3),
}
MAPS = {"paper-fig1": "builtin:paper-fig1", "corridor": "builtin:corridor"}
ALGORITHMS = ("s3", "s3-replan", "s3-robust")


def _cell(job: tuple[str, str, str, int, int, int, str]) -> dict:
    from trisearch.algorithm.loop import simulate
    from trisearch.algorithm.world import World
    from trisearch.kernel import KernelWorld, simulate_kernel
    from trisearch.maps import load_builtin, load_map
    from trisearch.params import Params
    from trisearch.verify.stop_cut import stop_cut

    map_name, scenario, algorithm, situation, runs, cap, engine = job
    src = MAPS[map_name]
    smap = load_builtin(src.split(":", 1)[1]) if src.startswith("builtin:") else load_map(src)
    world = World.build(smap, Params(), robots=3)
    kworld = KernelWorld.from_world(world) if engine == "kernel" else None
    ends: Counter = Counter()
    collided, loops, every, cut = 0, [], [], 0
    for seed in range(runs):
        if kworld is not None:
            r = simulate_kernel(None, kworld=kworld, robots=3, situation=situation, seed=seed,
                                algorithm=algorithm, max_loops=cap, faults=SCENARIOS[scenario])
        else:
            r = simulate(None, world=world, robots=3, situation=situation, seed=seed,
                         algorithm=algorithm, max_loops=cap, faults=SCENARIOS[scenario])
        ends[r.reason] += 1
        collided += r.collisions["total"] > 0
        every.append(r.loops)
        if r.terminated:
            loops.append(r.loops)
        elif stop_cut(world, r) is not None:
            cut += 1  # not promised: the stopped robots cut V_a (verify/stop_cut.py)
    return {"map": map_name, "scenario": scenario, "algorithm": algorithm,
            "situation": situation, "runs": runs,
            "terminated": len(loops) / runs, "ci_terminated": wilson(len(loops), runs),
            "ends": dict(ends), "unfinished_cut": cut,
            "with_collision": collided / runs, "ci_collision": wilson(collided, runs),
            "mean_loops_terminated": sum(loops) / len(loops) if loops else None,
            "ci_loops_terminated": bootstrap_mean_ci([float(x) for x in loops]),
            "loops": every}


def _pct(ci: tuple[float, float] | None) -> str:
    return "" if ci is None else f"[{100 * ci[0]:.0f},{100 * ci[1]:.0f}]"


def _print_rows(rows: list[dict]) -> None:
    print(f"{'map':<11} {'scenario':<28} {'alg':<10} sit  term% [95% CI]  coll% [CI]   "
          f"loops [95% CI]      other ends")
    for r in rows:
        other = {k: v for k, v in r["ends"].items() if not k.startswith(("all targets",
                                                                         "explored map"))}
        short = ", ".join(f"{v} {k.split(' (')[0]}" for k, v in other.items())
        if other:
            short += f"; {r['unfinished_cut']} of them cut (not promised)"
        ml = f"{r['mean_loops_terminated']:.0f}" if r["mean_loops_terminated"] else "-"
        cl = r["ci_loops_terminated"]
        ml += f" [{cl[0]:.0f},{cl[1]:.0f}]" if cl else ""
        print(f"{r['map']:<11} {r['scenario']:<28} {r['algorithm']:<10} {r['situation']:>3} "
              f"{100 * r['terminated']:>5.0f} {_pct(r['ci_terminated']):<9} "
              f"{100 * r['with_collision']:>4.0f} {_pct(r['ci_collision']):<7} {ml:<17}  "
              f"{short}")


def cost_without_faults(rows: list[dict]) -> list[dict]:
    """s3-robust minus s3 without faults, per map and situation: loops per seed (paired)."""
    by = {(r["map"], r["situation"], r["algorithm"]): r["loops"] for r in rows
          if r["scenario"] == "none"}
    out = []
    for (m, sit, alg), robust in sorted(by.items()):
        if alg != "s3-robust" or (m, sit, "s3") not in by:
            continue
        diff = [float(a - b) for a, b in zip(robust, by[(m, sit, "s3")], strict=True)]
        out.append({"map": m, "situation": sit, "runs": len(diff),
                    "mean_extra_loops": sum(diff) / len(diff),
                    "ci_extra_loops": bootstrap_mean_ci(diff),
                    "identical_loops": sum(d == 0 for d in diff)})
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--max-loops", type=int, default=5000)
    ap.add_argument("--json", type=Path)
    ap.add_argument("--engine", choices=("kernel", "reference"), default="kernel",
                    help="kernel (default: compiled, the same runs) or reference")
    ap.add_argument("--algorithms", default=",".join(ALGORITHMS),
                    help="comma-separated subset of " + ", ".join(ALGORITHMS)
                    + " (default all; issue 21's 2 400 runs: --runs 50 --algorithms s3,s3-replan)")
    args = ap.parse_args(argv)
    algorithms = tuple(a for a in args.algorithms.split(",") if a)
    bad = [a for a in algorithms if a not in ALGORITHMS]
    if bad or not algorithms:
        ap.error(f"--algorithms: unknown algorithm {bad[0] if bad else '(none)'!r}; "
                 f"choose from {', '.join(ALGORITHMS)}")
    jobs = [(m, s, a, sit, args.runs, args.max_loops, args.engine) for m in MAPS
            for s in SCENARIOS for a in algorithms for sit in (1, 2)]
    t0 = time.perf_counter()
    if args.engine == "kernel":
        from trisearch.kernel import warm_up

        # compiled (or loaded) once here, with and without faults: forked workers inherit it
        warm_up(SCENARIOS["10 % of messages lost"], algorithms)
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(_cell, jobs))
    wall = time.perf_counter() - t0
    cpu = sum(getattr(resource.getrusage(who), f) for who in (resource.RUSAGE_SELF,
              resource.RUSAGE_CHILDREN) for f in ("ru_utime", "ru_stime"))
    print(f"{len(jobs) * args.runs} runs on the {args.engine} engine, 3 robots, loop cap "
          f"{args.max_loops}, {wall:.0f} s wall, {cpu:.0f} s CPU, load "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    _print_rows(rows)
    cost = cost_without_faults(rows)
    print("cost of robustness without faults (s3-robust minus s3, same seeds):")
    for c in cost:
        ci = c["ci_extra_loops"]
        print(f"  {c['map']:<11} situation {c['situation']}: {c['mean_extra_loops']:+.1f} loops "
              f"per run [95% CI {ci[0]:+.1f}, {ci[1]:+.1f}], {c['identical_loops']} of "
              f"{c['runs']} runs took the same loops" if ci else
              f"  {c['map']} situation {c['situation']}: {c['mean_extra_loops']:+.1f} loops")
    if args.json:
        args.json.write_text(json.dumps({"command": "python benchmarks/faults.py "
                                         + " ".join(argv or sys.argv[1:]),
                                         "engine": args.engine, "wall_s": round(wall, 1),
                                         "cpu_s": round(cpu, 1), "load": os.getloadavg(),
                                         "rows": rows, "cost_without_faults": cost}, indent=1)
                             + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
