"""``trisearch compare``: the paper's comparison (§4.2) as a resumable, parallel sweep."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from trisearch.cli.common import (
    add_map_arguments,
    add_param_arguments,
    add_start_target_arguments,
    command_line,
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
from trisearch.cli.progress import add_quiet_argument, show_progress
from trisearch.errors import InputError
from trisearch.io import build_dir, check_scale, install_tree, prepare_out_dir
from trisearch.sweep.runner import ALGORITHMS, ENGINE_ALGORITHMS

__all__ = ["register", "run", "parse_algorithms"]

DESCRIPTION = """\
Run many seeded searches per (algorithm, robot count, situation) and compare mean search time,
as in §4.2 and Figures 7-9 of the paper. Every finished run is one row of an SQLite database
(--db), committed on its own: a sweep that is stopped (even with kill -9) and started again
with the same arguments skips what is done. Seeds come from the map, the parameters and the
run's coordinates, so the table does not depend on --jobs or --scheduler.
"""

EPILOG = """\
examples:
  trisearch compare --builtin paper-fig1 --algorithms all --robots 1-3 --runs 5 --jobs 2
  trisearch compare --builtin paper-fig1 --algorithms s2,s3 --situation 2 --robots 1-13 \\
      --runs 100 --db sit2.sqlite --out reports/paper/situation2
  trisearch compare my.geojson --algorithms s3 --scheduler tcp://10.0.0.5:8786

algorithms: s3 s2 s1 (the paper's), lfp ru lf rw r (the baselines), or all
"""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("compare", help="compare algorithms over many seeded runs (Figs. 7-9)",
                       description=DESCRIPTION, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_map_arguments(p)
    add_start_target_arguments(p)
    add_param_arguments(p)
    add_algorithms(p, default="all", many=True, command="compare", choices=ALGORITHMS,
                   help="comma-separated list or 'all' (default all: S1-S3 and the "
                   "baselines, as the paper's Figures 7-9)")
    add_robots(p, default="1-13", many=True, command="compare",
               help="robot counts: 1-13, 3, 1,3,5 (default 1-13, the paper's §4.2)")
    add_runs(p, default=100, help="runs per point, seeds derived per run (default 100, as the "
             "paper)")
    add_situations(p, default="1", many=True, command="compare",
                   help="1: known number of targets, 2: unknown (cover everything), or 1,2 "
                   "for both (default 1, as the paper's Figures 7 and 8)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (1)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask distributed cluster at ADDRESS instead of locally")
    p.add_argument("--db", type=Path, default=Path("compare.sqlite"), metavar="FILE",
                   help="SQLite database of runs (default compare.sqlite)")
    add_out(p, default=None,
            help="write figures, the ranking and the verdicts to DIR (created, with its "
            "parents; a directory holding other files is refused)",
            force_help="write into an --out holding other files: only our own files are "
            "replaced")
    p.add_argument("--max-loops", type=int, metavar="N",
                   help="stop a run after N loops and record it as not terminated (default "
                   "100 |V_a|, at least 1000)")
    add_json(p, help="print the summary as JSON")
    add_engine(p, default=None,
               help="kernel (default: compiled, fast) or reference (the explicit engine); "
               "both give the same runs, faults included (the differential property)")
    add_quiet_argument(p, old_spelling=True)
    add_fault_arguments(p)
    p.set_defaults(func=run)


def parse_algorithms(text: str) -> list[str]:
    """``all`` or a comma-separated list of known algorithm names (order kept)."""
    if text.strip().lower() == "all":
        return list(ALGORITHMS)
    names = [t.strip().lower() for t in text.split(",") if t.strip()]
    if not names:
        raise InputError("--algorithms: no algorithm given")
    unknown = [n for n in names if n not in ALGORITHMS]
    if unknown:
        raise InputError(f"--algorithms: unknown {', '.join(unknown)}; known: "
                         f"{', '.join(ALGORITHMS)} or all")
    return list(dict.fromkeys(names))


def run(args: argparse.Namespace) -> int:
    from trisearch.sweep.sweep import run_sweep

    algorithms, robots, situations = list(args.algorithms), list(args.robots), list(args.situation)
    if args.jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {args.jobs}")
    faults = faults_from_args(args, min(robots))
    engine = args.engine or "kernel"
    if faults.active:
        baselines = [a for a in algorithms if a not in ENGINE_ALGORITHMS]
        if baselines:
            raise InputError(f"faults are modelled for S1-S3 only, not for "
                             f"{', '.join(baselines)}: give --algorithms s3,s2,s1")
    if args.out is not None:
        prepare_out_dir(args.out, flag="--out", force=args.force)
    search_map = map_from_args(args)
    params = params_from_args(args)
    search_map = starts_targets_from_args(args, search_map, params)
    if 1 in situations and not search_map.targets:
        raise InputError(f"{search_map.source or search_map.name}: situation I needs targets, and "
                         f"the map has none: give --target X,Y (repeatable) or use --situation 2")
    check_scale(search_map, params)
    outcome = run_sweep(search_map, params, algorithms=algorithms, robots=robots,
                        situations=situations, runs=args.runs, db=args.db, jobs=args.jobs,
                        scheduler=args.scheduler, max_loops=args.max_loops,
                        progress=show_progress(args), engine=engine, faults=faults)
    rows, wall, ran, planned = outcome.rows, outcome.wall_time, outcome.ran, outcome.planned
    from trisearch.sweep.analysis import cells, paper_verdicts

    table = cells(rows)
    verdicts = paper_verdicts(rows)
    if args.out:
        from trisearch.plotting.compare import comparison_figures
        from trisearch.sweep.outputs import write_outputs

        with build_dir(args.out) as tmp:
            figures = comparison_figures(tmp, table, map_name=search_map.name)
            write_outputs(tmp, rows, table, verdicts, search_map=search_map, params=params,
                          figures=figures, command=command_line(args), wall_time=wall,
                          ran=ran, jobs=args.jobs)
            install_tree(tmp, args.out, flag="--out", force=args.force)
    summary = {
        "map": search_map.name, "db": str(args.db), "runs_total": planned,
        "runs_done_now": ran, "runs_skipped": planned - ran,
        "wall_time_s": round(wall, 3),
        "cells": [{"situation": c.situation, "algorithm": c.algorithm, "robots": c.robots,
                   "n": c.n, "mean_loops": round(c.mean_loops, 4),
                   "ci95_loops": [round(x, 4) for x in c.ci("loops")],
                   "mean_seconds": round(c.mean_seconds, 4),
                   "ci95_seconds": [round(x, 4) for x in c.ci("seconds")],
                   "mean_collisions": round(c.collisions, 4), "unterminated": c.unterminated}
                  for c in table.values()],
        "verdicts": [{"claim": v.claim, "metric": v.metric, "verdict": v.verdict,
                      "detail": v.detail} for v in verdicts],
        "faults": faults.to_dict() if faults.active else None,
    }
    if args.json:
        print(json.dumps(summary, indent=1))
    else:
        print(f"{planned} runs ({ran} now, {planned - ran} already in "
              f"{args.db}) in {wall:.1f} s")
        if faults.active:
            stuck = ", ".join(f"{c.algorithm} {c.robots} robot(s) sit {c.situation}: "
                              f"{c.unterminated} of {c.n}" for c in table.values()
                              if c.unterminated)
            print(f"faults in every run: {faults.describe()} ({engine} engine); runs that "
                  f"never stopped (mean loops include them): {stuck or 'none'}")
        print(f"{'sit':>3} {'alg':>4} {'robots':>6} {'n':>4} {'mean loops':>11} "
              f"{'95% CI':>19} {'mean s':>10} {'collisions':>10}")
        for c in table.values():
            lo, hi = c.ci("loops")
            print(f"{c.situation:>3} {c.algorithm:>4} {c.robots:>6} {c.n:>4} "
                  f"{c.mean_loops:>11.1f} [{lo:>8.1f},{hi:>8.1f}] {c.mean_seconds:>10.1f} "
                  f"{c.collisions:>10.2f}")
        for v in verdicts:
            print(f"{v.verdict:>16}  {v.claim} ({v.metric}): {v.detail}")
        if args.out:
            print(f"figures and tables written to {args.out}")
    return 0
