"""``trisearch deviations``: each of our deviations from the paper's S3, measured against it.

For every robot count and situation, ``--runs`` seeded runs (seeds 0 .. runs-1, the same for
every configuration) of each configuration below on one map, with the mean loops and search
seconds, their 95 % confidence intervals (Student t) and the relative difference to the
paper's ``s3`` with its 95 % interval (delta method on the ratio of two independent means):

===================  =====================================================================
configuration        what it isolates
===================  =====================================================================
``s3``               the paper's algorithm: eq. (1) waits, random BFS ties, finite budget
``s3-replan``        wait vs replan on a blocked route (our fix of the head-on wait)
``s3-first-tie``     random vs first (lattice order) BFS ties
``s3 budget none``   the BFS budget (Def. 2.4, t_c - t_p + movement phase) vs an unbounded search
``s3-choose-budget`` our first versions' budget rule: t_c - t_p only, breadth 1 counted
``s3-v1``            the first version: replan + first ties + unbounded search
===================  =====================================================================

Runs on the compiled kernel by default (``--engine reference`` gives the same runs, bit for
bit: properties/test_differential.py).

Writes ``OUT.md`` and ``OUT.json`` (default ``reports/paper/deviations``); a file there that
this command did not write is never replaced.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from trisearch.algorithm import World, simulate
from trisearch.cli.common import (
    add_map_arguments,
    add_param_arguments,
    command_line,
    map_from_args,
    params_from_args,
    starts_targets_from_args,
)
from trisearch.cli.options import (
    add_engine,
    add_json,
    add_out,
    add_robots,
    add_runs,
    add_situations,
    add_start_target_arguments,
)
from trisearch.cli.progress import Progress, add_quiet_argument, show_progress
from trisearch.errors import InputError
from trisearch.io import atomic_write, check_output_file
from trisearch.io.escape import md_code
from trisearch.kernel import simulate_kernel
from trisearch.maps import load_builtin
from trisearch.params import Params
from trisearch.sweep.analysis import t_critical

__all__ = ["CONFIGS", "Config", "register", "run_deviations", "summarise", "write_outputs"]

MARK = "<!-- written by trisearch deviations -->"
GENERATOR = "trisearch deviations"


@dataclass(frozen=True)
class Config:
    """One measured configuration: an algorithm name and the BFS budget it runs with."""

    label: str
    algorithm: str
    budget: str  # "map" = the parameters given (default auto), or "none"
    isolates: str


CONFIGS: tuple[Config, ...] = (
    Config("s3", "s3", "map", "the paper's S3 (baseline)"),
    Config("s3-replan", "s3-replan", "map", "wait vs replan (blocked route)"),
    Config("s3-first-tie", "s3-first-tie", "map", "random vs first BFS ties"),
    Config("s3 budget none", "s3", "none", "BFS budget vs none"),
    Config("s3-choose-budget", "s3-choose-budget", "map",
           "budget in t_c - t_p only, breadth 1 counted (ours, first versions)"),
    Config("s3-v1", "s3-v1", "none", "the first version (replan, first ties, no budget)"),
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "deviations", help="measure each of our deviations from the paper's S3",
        description="Measure each of our deviations from the paper's S3 against it on one "
        "map (default paper-fig1): s3-replan (replan instead of eq. (1)'s wait), s3-first-tie "
        "(first instead of random BFS ties), s3 with no BFS budget, s3-choose-budget (our "
        "first versions' budget rule) and s3-v1 (the first version).  Mean loops and seconds "
        "with 95 % CIs and the relative difference to s3; "
        "writes OUT.md and OUT.json.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="example:\n  trisearch deviations --runs 100 --jobs 2")
    add_map_arguments(p)
    add_start_target_arguments(p)
    add_robots(p, default="3,7,13", many=True, command="deviations",
               help="robot counts, N, A-B or a list (3,7,13: three points of the paper's "
               "range 1-13)")
    add_situations(p, default="1,2", many=True, command="deviations", old=("--situations",),
                   help="1, 2 or 1,2 for both (default 1,2: each deviation is measured under "
                   "both stop rules)")
    add_runs(p, default=100, minimum=2, help="runs per cell (100; seeds 0..N-1)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (1)")
    add_engine(p, default="kernel",
               help="kernel (default: compiled, the same runs bit for bit) or reference")
    add_out(p, default=Path("reports/paper/deviations"), metavar="PREFIX",
            help="write PREFIX.md and PREFIX.json (reports/paper/deviations; missing "
            "directories are created)")
    add_json(p, help="print the JSON instead of the table")
    add_quiet_argument(p)
    add_param_arguments(p)
    p.set_defaults(func=run)


# -- running ----------------------------------------------------------------------------------
_WORLDS: dict[tuple[int, str], World] = {}
_SETUP: dict[str, Any] = {}


def _init(search_map: Any, params: Params, engine: str = "kernel") -> None:
    _SETUP.update(map=search_map, params=params, engine=engine)
    _WORLDS.clear()


def _one(task: tuple[str, str, str, int, int, int]
         ) -> tuple[str, int, int, int, float, bool]:
    label, algorithm, budget, robots, situation, seed = task
    params: Params = _SETUP["params"]
    if budget == "none":
        params = Params.from_mapping({**params.to_dict(), "max_bfs_checks": None})
    key = (robots, budget)
    if key not in _WORLDS:
        _WORLDS[key] = World.build(_SETUP["map"], params, robots=robots)
    run = simulate_kernel if _SETUP.get("engine", "kernel") == "kernel" else simulate
    r = run(None, world=_WORLDS[key], algorithm=algorithm, robots=robots, situation=situation,
            seed=seed)
    return label, robots, situation, r.loops, r.search_time, r.terminated


def run_deviations(search_map: Any, params: Params, *, robots: list[int],
                   situations: list[int], runs: int, jobs: int = 1,
                   configs: tuple[Config, ...] = CONFIGS, progress: bool = False,
                   engine: str = "kernel") -> list[tuple]:
    """Every run of every configuration: (label, robots, situation, loops, seconds, ok)."""
    # seed first: the runs so far mix every cell, so the bar's rate (and ETA) is an estimate
    # of the whole job, not of its cheapest cells
    tasks = [(c.label, c.algorithm, c.budget, m, s, seed) for seed in range(runs)
             for c in configs for m in robots for s in situations]
    with Progress(progress, desc="deviations", total=len(tasks), unit="run") as bar:
        if jobs <= 1:
            _init(search_map, params, engine)
            return [_counted(_one(t), bar) for t in tasks]
        with ProcessPoolExecutor(jobs, initializer=_init,
                                 initargs=(search_map, params, engine)) as ex:
            return [_counted(r, bar) for r in
                    ex.map(_one, tasks, chunksize=max(1, min(8, len(tasks) // (8 * jobs))))]


def _counted(row: tuple, bar: Progress) -> tuple:
    bar(text=f"{row[0]} m={row[1]}")
    return row


# -- statistics -------------------------------------------------------------------------------
def _stats(xs: list[float]) -> dict[str, float]:
    n = len(xs)
    mean = sum(xs) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in xs) / (n - 1)) if n > 1 else 0.0
    half = t_critical(n - 1) * sd / math.sqrt(n) if n > 1 else 0.0
    return {"mean": mean, "sd": sd, "se": sd / math.sqrt(n), "ci": [mean - half, mean + half]}


def _relative(a: dict[str, float], b: dict[str, float]) -> dict[str, Any]:
    """(mean_b / mean_a - 1) with a 95 % delta-method interval (independent means)."""
    r = b["mean"] / a["mean"]
    se = r * math.sqrt((a["se"] / a["mean"]) ** 2 + (b["se"] / b["mean"]) ** 2)
    return {"value": r - 1.0, "ci": [r - 1.0 - 1.96 * se, r - 1.0 + 1.96 * se]}


def summarise(rows: list[tuple], configs: tuple[Config, ...] = CONFIGS) -> list[dict[str, Any]]:
    """One entry per (situation, robots, configuration) with means, CIs, relative difference."""
    cells: dict[tuple[int, int, str], list[tuple]] = {}
    for row in rows:
        cells.setdefault((row[2], row[1], row[0]), []).append(row)
    out = []
    for (sit, m, label) in sorted(cells, key=lambda k: (k[0], k[1], [c.label for c in
                                                                    configs].index(k[2]))):
        rs = cells[(sit, m, label)]
        entry: dict[str, Any] = {
            "situation": sit, "robots": m, "config": label, "n": len(rs),
            "unterminated": sum(1 for r in rs if not r[5]),
            "loops": _stats([float(r[3]) for r in rs]),
            "seconds": _stats([float(r[4]) for r in rs])}
        base = cells.get((sit, m, configs[0].label))
        if base is not None and label != configs[0].label:
            for metric, k in (("loops", 3), ("seconds", 4)):
                entry[f"relative_{metric}"] = _relative(
                    _stats([float(r[k]) for r in base]), entry[metric])
        out.append(entry)
    return out


# -- output -----------------------------------------------------------------------------------
def _pct(d: dict[str, Any]) -> str:
    lo, hi = d["ci"]
    star = "" if lo <= 0 <= hi else " *"
    return f"{100 * d['value']:+.1f} % [{100 * lo:+.1f}, {100 * hi:+.1f}]{star}"


def markdown(summary: list[dict[str, Any]], meta: dict[str, Any]) -> str:
    """The table as Markdown (with the command and the reading rule)."""
    lines = [MARK, "# The deviations from the paper's S3, measured", "",
             f"Map {md_code(meta['map'], table=False)}, {meta['runs']} runs per cell "
             f"(seeds 0..{meta['runs'] - 1}, "
             f"the same for every configuration), {meta['seconds']:.0f} s with "
             f"{meta['jobs']} job(s) on the {meta.get('engine', 'reference')} engine. "
             f"Command: {md_code(meta['command'], table=False)}.", "",
             "Mean loops and mean search time (seconds, §3.3 motion model) with 95 % "
             "confidence intervals (Student t); relative difference to `s3` in the same row "
             "group with its 95 % interval (delta method); `*` = the interval excludes 0.", ""]
    configs = {c.label: c for c in CONFIGS}
    lines += ["| sit. | robots | configuration | isolates | n | loops [95 % CI] | vs s3 (loops) "
              "| seconds [95 % CI] | vs s3 (seconds) | not terminated |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for e in summary:
        lo, hi = e["loops"]["ci"]
        slo, shi = e["seconds"]["ci"]
        rl = _pct(e["relative_loops"]) if "relative_loops" in e else "baseline"
        rs = _pct(e["relative_seconds"]) if "relative_seconds" in e else "baseline"
        iso = configs[e["config"]].isolates if e["config"] in configs else ""
        lines.append(f"| {'I' if e['situation'] == 1 else 'II'} | {e['robots']} | "
                     f"`{e['config']}` | {iso} | {e['n']} | {e['loops']['mean']:.1f} "
                     f"[{lo:.1f}, {hi:.1f}] | {rl} | {e['seconds']['mean']:.0f} "
                     f"[{slo:.0f}, {shi:.0f}] | {rs} | {e['unterminated']} |")
    return "\n".join(lines) + "\n"


def _check_ours(path: Path) -> None:
    check_output_file(path, "--out")  # a link, FIFO, device or directory is refused
    if not path.exists():
        return
    head = path.read_text(encoding="utf-8", errors="replace")[:4000]
    ours = head.startswith(MARK) if path.suffix == ".md" else f'"{GENERATOR}"' in head
    if not ours:
        raise InputError(f"--out: {path} exists and was not written by trisearch deviations; "
                         f"refusing to replace it")


def _make_parent(prefix: Path) -> None:
    """Create PREFIX's directory (and its parents), as every --out does."""
    from trisearch.io import make_parents

    make_parents(prefix.parent if str(prefix.parent) else Path("."), flag="--out")


def write_outputs(prefix: Path, summary: list[dict[str, Any]], meta: dict[str, Any]) -> None:
    """Write PREFIX.md and PREFIX.json atomically (refusing files we did not write)."""
    md, js = prefix.with_suffix(".md"), prefix.with_suffix(".json")
    _make_parent(prefix)
    for p in (md, js):
        _check_ours(p)
    payload = json.dumps({"generator": GENERATOR, **meta, "cells": summary}, indent=1)
    for p, text in ((md, markdown(summary, meta)), (js, payload + "\n")):
        atomic_write(p, text, flag="--out")


def run(args: argparse.Namespace) -> int:
    """Entry point of ``trisearch deviations``."""
    if args.jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {args.jobs}")
    robots, situations = list(args.robots), list(args.situation)
    search_map = (map_from_args(args) if (args.map or args.builtin)
                  else load_builtin("paper-fig1"))
    params = params_from_args(args)
    search_map = starts_targets_from_args(args, search_map, params)
    _make_parent(args.out)
    for p in (args.out.with_suffix(".md"), args.out.with_suffix(".json")):
        _check_ours(p)
    t0 = time.perf_counter()
    rows = run_deviations(search_map, params, robots=robots, situations=situations,
                          runs=args.runs, jobs=args.jobs, progress=show_progress(args),
                          engine=args.engine)
    summary = summarise(rows)
    meta = {"map": search_map.name, "runs": args.runs, "jobs": args.jobs, "engine": args.engine,
            "robots": robots, "situations": situations,
            "seconds": time.perf_counter() - t0, "command": command_line(args),
            "configs": [c.__dict__ for c in CONFIGS], "params": params.to_dict()}
    write_outputs(args.out, summary, meta)
    if args.json:
        print(json.dumps({"generator": GENERATOR, **meta, "cells": summary}, indent=1))
    else:
        print(markdown(summary, meta), end="")
        print(f"wrote {args.out.with_suffix('.md')} and {args.out.with_suffix('.json')}")
    return 0
