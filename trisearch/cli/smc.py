"""``trisearch smc``: statistical model checking of a property on runs of the search."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from trisearch.cli.common import (
    add_map_arguments,
    add_param_arguments,
    add_start_target_arguments,
    map_from_args,
    params_from_args,
    starts_targets_from_args,
)
from trisearch.cli.fault_args import add_fault_arguments, faults_from_args
from trisearch.cli.options import (
    add_algorithms,
    add_engine,
    add_json,
    add_out,
    add_robots,
    add_runs,
    add_situations,
)
from trisearch.cli.progress import Progress, add_quiet_argument, show_progress
from trisearch.errors import InputError
from trisearch.verdict import EXIT_CODES, Verdict

__all__ = ["register", "run"]

DESCRIPTION = """\
Check a property of the search on runs, with error probabilities you choose, where the exact
chain (trisearch markov) cannot go.  The property has markov --property's syntax and labels:

  P>=0.95 [F<=2000 "done"]        success (eq. (2)/(3)) within 2000 loops, probability >= 0.95
  P>=0.95 [F{"seconds"}<=900 "done"]   ... within 900 s of search time (motion model, §3.3)
  P<=0.0001 [F "collision"]       a collision in a run has probability <= 10^-4
  P>=0.999 [G<=500 !"collision"]  no collision within 500 loops
  P=? [F<=600 "done"]             an estimate with a confidence interval

P>=p / P<p: Wald's sequential test (SPRT) with indifference region (p - delta, p + delta):
it answers "fails" with probability <= --alpha when the truth is >= p + delta, "holds" with
probability <= --beta when it is <= p - delta (for P<p the other way round), and stops as soon
as the evidence decides; "inconclusive" when --max-runs runs did not decide.
P=?: a fixed number of runs (--runs, or the least for --half-width at --confidence, by --interval).

Run i has the seed of the sweep's run i (trisearch compare's scheme) and the runs are read in
index order, so --jobs and --scheduler give the same answer; --db FILE stores every run (a
stopped check resumes).  A run with a collision is written to --out DIR as a counterexample
directory that `trisearch replay DIR` re-runs.
"""

EPILOG = """\
examples:
  trisearch smc --builtin paper-fig1 --robots 3 --property 'P>=0.9 [F<=600 "done"]'
  trisearch smc --builtin paper-fig1 --property 'P=? [F<=400 "done"]' --half-width 0.01 --jobs 2
  trisearch smc floor.yaml --property 'P<=0.001 [F "collision"]' --delta 0.0005 --db smc.db

exit status: 0 holds (or an estimate), 1 fails, 2 bad input or usage, 3 inconclusive
(undecided within the run budget)
"""


def _unit(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1), got {text[:40]!r}"
                                         ) from None
    if not math.isfinite(v) or not 0.0 < v < 1.0:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1), got {text[:40]!r}")
    return v


def register(sub: argparse._SubParsersAction) -> None:
    from trisearch.sweep.runner import ALGORITHMS

    p = sub.add_parser("smc", help="statistical model checking: a property with stated error",
                       description=DESCRIPTION, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_map_arguments(p)
    add_start_target_arguments(p)
    p.add_argument("--property", required=True, metavar="FORMULA",
                   help='e.g. \'P>=0.95 [F<=2000 "done"]\' (see above)')
    add_algorithms(p, default="s3", many=False, command="smc", choices=ALGORITHMS,
                   help="s3 (default), s2, s1, or a baseline")
    add_robots(p, default=3, many=False, command="smc", help="number of robots (3)")
    add_situations(p, default=1, many=False, command="smc",
                   help="1: number of targets known, stop by eq. (2); 2: unknown, eq. (3)")
    t = p.add_argument_group("the test")
    t.add_argument("--alpha", type=_unit, default=0.01, metavar="A",
                   help="SPRT: bound on answering fails when the truth is delta inside (0.01)")
    t.add_argument("--beta", type=_unit, default=0.01, metavar="B",
                   help="SPRT: bound on answering holds when the truth is delta outside (0.01)")
    t.add_argument("--delta", type=_unit, default=0.01, metavar="D",
                   help="SPRT: half-width of the indifference region around the bound (0.01)")
    t.add_argument("--max-runs", type=int, default=100_000, metavar="N",
                   help="SPRT: the run budget (100000)")
    t.add_argument("--confidence", type=_unit, default=0.99, metavar="C",
                   help="the confidence of the interval (0.99)")
    t.add_argument("--half-width", type=_unit, default=None, metavar="W",
                   help="estimate: the interval's half-width (sets the number of runs)")
    add_runs(t, default=None,
             help="estimate: exactly N runs (default none: --half-width sets them)")
    t.add_argument("--interval", choices=("clopper-pearson", "okamoto"),
                   default="clopper-pearson",
                   help="estimate: exact binomial interval (default) or the Chernoff-Hoeffding "
                   "bound (Okamoto), which also sizes the runs")
    x = p.add_argument_group("running")
    x.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (1)")
    x.add_argument("--scheduler", metavar="ADDRESS",
                   help="a Dask scheduler (tcp://HOST:8786) to run on instead")
    x.add_argument("--db", type=Path, default=None, metavar="FILE",
                   help="the sweep store to keep every run in and resume from (default: a "
                   "temporary one)")
    add_engine(x, default="kernel",
               help="kernel (default, compiled) or reference: the same runs")
    add_out(x, default=Path("smc-out"),
            help="where a counterexample goes (a run with a collision; smc-out; created, "
            "with its parents)",
            force_help="write into --out even if it holds files trisearch did not write")
    add_json(p, help="print the result as JSON")
    add_quiet_argument(p)
    add_param_arguments(p)
    add_fault_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from trisearch.io import check_scale, prepare_out_dir
    from trisearch.smc import SmcSettings, check_property, parse_property

    prop = parse_property(args.property)
    search_map = map_from_args(args)
    params = params_from_args(args)
    search_map = starts_targets_from_args(args, search_map, params)
    if args.situation == 1 and not search_map.targets:
        raise InputError(f"{search_map.source or search_map.name}: situation I needs targets, "
                         f"and the map has none: give --target X,Y or use --situation 2")
    check_scale(search_map, params)
    search_map = _snapped(args, search_map, params)
    if args.robots < 1:
        raise InputError(f"--robots must be >= 1, got {args.robots}")
    if prop.quantitative and args.half_width is None and args.runs is None:
        raise InputError("--property P=? [...]: give --half-width W or "
                         "--runs N")
    if prop.label == "collision":
        prepare_out_dir(args.out, flag="--out", force=args.force)
    faults = faults_from_args(args, args.robots)
    settings = SmcSettings(args.alpha, args.beta, args.delta, args.confidence, args.half_width,
                           args.runs, args.interval, args.max_runs)
    with Progress(show_progress(args), desc="smc", unit="run") as bar:
        result = check_property(
            search_map, params, prop, settings=settings, algorithm=args.algorithm,
            robots=args.robots, situation=args.situation, faults=faults, db=args.db,
            jobs=args.jobs, scheduler=args.scheduler, engine=args.engine,
            on_progress=lambda n, total, text: bar(n, total, text))
    if result.first_violation is not None:
        result.counterexample = _counterexample(args, search_map, params, prop, result, faults)
    result.info["map"] = search_map.name
    result.info["config"] = {"algorithm": args.algorithm, "robots": args.robots,
                             "situation": args.situation, "engine": args.engine,
                             "faults": faults.to_dict() if faults.active else None}
    print(json.dumps(result.to_dict(), indent=2) if args.json else format_result(result))
    return 0 if result.verdict is None else EXIT_CODES[Verdict(result.verdict)]


def _snapped(args: argparse.Namespace, search_map, params):  # type: ignore[no-untyped-def]
    """The map's own starts moved to their nearest grid vertices (as ``run`` does)."""
    from trisearch.maps.model import snap_starts, snap_text

    snapped, dists = snap_starts(search_map, params.a)
    note = snap_text(search_map, snapped, dists)
    if note and not args.quiet and not args.json:
        print(note, file=sys.stderr)
    return snapped


def format_result(r) -> str:  # type: ignore[no-untyped-def]
    """The human lines of a result."""
    c = r.info.get("config", {})
    sit = "I" if c.get("situation") == 1 else "II"
    lines = [f"map {r.info.get('map')}: {str(c.get('algorithm')).upper()}, {c.get('robots')} "
             f"robot(s), situation {sit}, {c.get('engine')} engine"]
    lo, hi = r.interval
    if r.method == "sprt":
        e = r.errors
        lines.append(f"property {r.prop.text}: {r.verdict}"
                     + (" (undecided within the run budget)" if r.verdict == "inconclusive"
                        else "")
                     + f" by SPRT, alpha {e['alpha']:g}, beta {e['beta']:g}, indifference region"
                     f" ({e['indifference_region'][0]:g}, {e['indifference_region'][1]:g})")
        note = " (not corrected for the sequential stop)"
    else:
        head = f"property {r.prop.text}: " + (f"{r.verdict} by " if r.verdict else "")
        lines.append(head + f"a fixed-size estimate ({r.errors['interval_method']})")
        note = ""
    lines.append(f"estimate {r.estimate:.4f} ({r.successes} of {r.runs} runs), "
                 f"{100 * r.confidence:g}% interval [{lo:.4f}, {hi:.4f}]{note}")
    lines.append(f"runs: {r.runs} used, {r.computed} computed now; seeds: "
                 f"{', '.join(str(s) for s in r.seeds['first'])}, ... (the sweep's run_seed "
                 f"of each index)")
    if r.counterexample is not None:
        lines.append(f"counterexample (a run with a collision): {r.counterexample}; replay: "
                     f"trisearch replay {r.counterexample}")
    return "\n".join(lines)


def _counterexample(args, search_map, params, prop, result, faults):  # type: ignore
    """The first run with a collision, run again on the reference engine and written as a
    counterexample directory (``trisearch replay DIR`` re-runs and re-checks it)."""
    from trisearch.algorithm.loop import simulate
    from trisearch.io import build_dir, install_tree
    from trisearch.verify.checks import check_continuous_collisions, check_discrete_collisions
    from trisearch.verify.counterexample import write_counterexample

    row = result.first_violation
    if args.algorithm not in ("s1", "s2", "s3"):
        return None  # the baselines have no reference trace to replay
    run = simulate(search_map, params, algorithm=args.algorithm, robots=args.robots,
                   situation=args.situation, seed=row.seed, max_loops=prop.cap, faults=faults)
    name, failures = "collision-free-discrete", check_discrete_collisions(search_map, run)
    if not failures:
        name, failures = "collision-free-continuous", check_continuous_collisions(search_map,
                                                                                  run)
    if not failures:
        print(f"trisearch smc: run {row.run_index} counted {row.collisions} collision(s) but "
              f"the collision checks find none on its rerun; no counterexample written",
              file=sys.stderr)
        return None
    with build_dir(args.out) as tmp:
        path = write_counterexample(Path(tmp) / "counterexamples", name, search_map, params,
                                    run, failures, algorithm=args.algorithm, seed=row.seed,
                                    shown_root=args.out / "counterexamples")
        install_tree(tmp, args.out, flag="--out", force=args.force)
    return args.out / "counterexamples" / path.name
