"""``trisearch markov``: Theorem 3.1's chain built exactly on a small map, checked by us and Storm.

Exit status: 0 when the chain is absorbing with probability 1 and Storm agrees (relative
difference under the tolerance), 1 when a trap exists or the two disagree, 2 for bad input,
including a state space larger than ``--max-states`` (refused, not hung).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

from trisearch.algorithm import VARIANTS, World
from trisearch.cli.common import (
    add_map_arguments,
    add_param_arguments,
    check_output_file,
    map_from_args,
    param_flags,
    params_from_args,
    starts_targets_from_args,
)
from trisearch.cli.fault_args import add_fault_arguments, faults_from_args
from trisearch.cli.options import (
    add_algorithms,
    add_json,
    add_robots,
    add_runs,
    add_situations,
    add_start_target_arguments,
)
from trisearch.cli.progress import Progress, add_quiet_argument, show_progress
from trisearch.errors import InputError

__all__ = ["register", "run_markov", "relative_difference"]

_TOL = 1e-6


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``markov`` subcommand."""
    from trisearch.markov.examples import EXAMPLES

    p = sub.add_parser(
        "markov", help="build the absorbing Markov chain of Theorem 3.1 exactly, check it with "
        "Storm",
        description="Explore every reachable joint state of the search on a small map, with "
        "the exact probabilities of eq. (1), and report: states, transitions, absorbing "
        "states, whether every state can reach absorption, the absorption "
        "probability, the expected number of loops and its variance from the fundamental "
        "matrix, and Storm's values for the same chain side by side.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="examples:\n  trisearch markov --example path-4 --robots 1 --algorithm s1 "
        "--situation 2\n  trisearch markov --example hexagon --robots 2 --json\n"
        "  trisearch markov --example room-6x3 --robots 2 --situation 2 "
        "--property 'P=? [F<=8 \"done\"]'\n"
        "  trisearch markov --example path-4 --export chain --export-format prism\n"
        "  trisearch markov --example hexagon --robots 2 --algorithm s3-robust --situation 2 "
        "--fail 0@0:stay\n\n"
        "examples (--example): " + ", ".join(EXAMPLES))
    add_map_arguments(p)
    p.add_argument("--example", metavar="NAME", choices=sorted(EXAMPLES),
                   help="a tiny built-in test map instead of MAP/--builtin: "
                   + ", ".join(sorted(EXAMPLES)))
    add_start_target_arguments(p)
    add_algorithms(p, default="s3", many=False, command="markov", choices=sorted(VARIANTS),
                   help="s3 (default: the paper's eq. (1)), s1, s2, s3-replan, s3-first-tie, "
                   "s3-v1, s3-robust, s3-unordered")
    add_robots(p, default=1, many=False, command="markov",
               help="number of robots (1: the chain grows exponentially with the team)")
    add_situations(p, default=1, many=False, command="markov",
                   help="1: stop by eq. (2) (targets known); 2: stop by eq. (3)")
    p.add_argument("--max-states", type=int, default=200_000, metavar="N",
                   help="refuse when the chain has more states than N (default 200000)")
    p.add_argument("--max-seconds", type=float, default=120.0, metavar="S",
                   help="refuse when exploring takes longer than S seconds (default 120)")
    p.add_argument("--no-symmetry", action="store_true",
                   help="keep robots labelled (do not lump relabelled states)")
    p.add_argument("--explorer", choices=("auto", "compiled", "explicit"), default="auto",
                   help="compiled (packed states, the kernel's loop, ~40-110 k states/s) or "
                   "explicit (the engine's own Engine.step per outcome, the oracle; both build "
                   "the same chain); auto (default): compiled, explicit with --fail or "
                   "s3-robust (the compiled one has neither)")
    p.add_argument("--horizon", default="auto", metavar="K|auto|none",
                   help="build the chain to K loops only (breadth-first depth K: a state first "
                   "reached at loop K that does not stop becomes a sink labelled \"horizon\"); "
                   "exact for properties bounded by K loops (F<=k, U<=k, C<=k, k <= K), not "
                   "for E[loops], absorption or traps. auto (default): K = the largest bound of "
                   "the --property values when every one is bounded (and no --export/--drn), "
                   "else the whole chain; none: the whole chain")
    p.add_argument("--no-storm", action="store_true", help="skip the Storm cross-check")
    p.add_argument("--drn", metavar="FILE.drn", help="also write the chain in Storm's DRN format")
    p.add_argument("--property", action="append", default=[], metavar="PCTL",
                   help="a PCTL property checked by Storm's own parser and engine (repeatable), "
                   "e.g. 'P=? [F<=40 \"done\"]', 'P>=0.95 [F<=40 \"done\"]', "
                   "'R{\"loops\"}=? [F \"absorbed\"]', 'P=? [F \"collision\"]'; labels: "
                   "init, absorbed, done, trap, collision, found_T (situation I); rewards: "
                   "loops, seconds (R{\"seconds\"}=? [F \"absorbed\"]: the expected search time; "
                   "the chain then holds the headings). A property that is false (P>=p, "
                   "P<p, ...) makes the exit status 1")
    p.add_argument("--export", metavar="PREFIX",
                   help="write the chain, its labels and rewards in an explicit format: "
                   "PREFIX.tra, .lab, .rew (Storm) or PREFIX.tra, .sta, .lab, .srew (PRISM); with "
                   "--seconds also the seconds reward in PREFIX.seconds.rew / .seconds.srew")
    p.add_argument("--seconds", action="store_true",
                   help="keep every robot's heading in the states and offer the reward "
                   "\"seconds\" (the expected length of each state's loop, §3.3) to --export; "
                   "a --property naming R{\"seconds\"} sets this")
    p.add_argument("--plot", metavar="FILE.png",
                   help="draw the exact search-time distribution P[T <= k] beside the ECDF of "
                   "--runs seeded runs of the same configuration, with its 95 %% DKW band")
    add_runs(p, default=200, old=("--mc-runs",),
             help="seeded runs (seeds 0..N-1) for --plot's ECDF (200; --mc-runs is the old "
             "name)")
    p.add_argument("--export-format", choices=("storm", "prism"), default="storm",
                   help="the format of --export (storm: stormpy.build_model_from_explicit reads "
                   "it; prism: prism -importmodel)")
    add_json(p, help="print the result as JSON")
    add_quiet_argument(p)
    add_param_arguments(p)
    add_fault_arguments(p, drawn=False)
    p.set_defaults(func=run_markov)


def relative_difference(a: float, b: float) -> float:
    """|a - b| / max(|a|, |b|) (0 for two equal values, including two infinities)."""
    if a == b:
        return 0.0
    if not (math.isfinite(a) and math.isfinite(b)):
        return math.inf
    return abs(a - b) / max(abs(a), abs(b))


def _fmt(x: float) -> str:
    if not math.isfinite(x):
        return "inf"
    return f"{x:.12g}"


def _horizon(args: argparse.Namespace) -> int | None:
    """--horizon: the breadth-first depth to build the chain to (None: the whole chain)."""
    from trisearch.markov.pctl import property_bound

    h = str(args.horizon).strip().lower()
    if h not in ("auto", "none") and not (h.isdigit() and len(h) < 10):
        raise InputError(f"--horizon must be auto, none or a number of loops >= 0, got "
                         f"{args.horizon!r:.40}")
    if h == "none":
        return None
    bounds = [property_bound(f) for f in args.property]
    if h == "auto":
        if not bounds or args.export or args.drn or None in bounds:
            return None
        return max(bounds)  # type: ignore[type-var]
    k = int(h)
    for f, b in zip(args.property, bounds, strict=True):
        if b is None or b > k:
            need = "the whole chain" if b is None else f"{b} loops"
            raise InputError(f"--horizon {k}: --property {f!r:.60} needs {need} (--horizon "
                             f"none or a larger K)")
    return k


def _pctl(args: argparse.Namespace, chain) -> tuple[list, bool]:  # type: ignore[no-untyped-def]
    """--property values (Storm) and --export files; (values, every qualitative one true)."""
    from trisearch.markov.pctl import check_properties, write_explicit

    if args.export:
        write_explicit(chain, args.export, dialect=args.export_format)
    if not args.property:
        return [], True
    values = check_properties(chain, args.property)
    return values, all(v.value for v in values if isinstance(v.value, bool))


def _plot(args: argparse.Namespace, world, chain, analysis) -> dict | None:  # type: ignore[no-untyped-def]
    """--plot: the exact CDF beside the ECDF of --runs seeded runs (plotting/cdf.py)."""
    if not args.plot:
        return None
    if args.runs < 1 or args.runs > 100_000:
        raise InputError(f"--runs must be in [1, 100000], got {args.runs}")
    check_output_file(args.plot, "--plot")
    if chain.horizon is None and not analysis.absorbing_with_probability_1:
        raise InputError("--plot: the chain has a trap (P(absorbed) < 1): the search time has "
                         "no distribution to draw")
    from trisearch.algorithm.loop import simulate
    from trisearch.plotting.cdf import dkw_epsilon, outside_band, plot_cdf

    loops = [simulate(None, world=world, algorithm=args.algorithm, robots=args.robots,
                      situation=args.situation, seed=seed, faults=faults_from_args(args)).loops
             for seed in range(args.runs)]
    title = (f"{chain.map_name}: {chain.algorithm}, {chain.robots} robot(s), situation "
             f"{chain.situation}"
             + ("" if chain.horizon is None else f", exact to {chain.horizon} loops"))
    plot_cdf(analysis.cdf, loops, args.plot, title=title)
    return {"runs": len(loops), "mean_loops": float(np.mean(loops)),
            "dkw_epsilon": dkw_epsilon(len(loops)),
            "outside_band": outside_band(analysis.cdf, loops)}


def _shown_value(v) -> str:  # type: ignore[no-untyped-def]
    if isinstance(v.value, bool):
        return "true" if v.value else "FALSE"
    bounds = f" (sound bounds [{_fmt(v.bounds[0])}, {_fmt(v.bounds[1])}])" if v.bounds else ""
    return _fmt(v.value) + bounds


def run_markov(args: argparse.Namespace) -> int:
    """Build, analyse, cross-check and print; return the exit status."""
    from trisearch.markov import analyse, chain_from_engine, storm_check
    from trisearch.markov.analysis import trap_report
    from trisearch.markov.examples import example

    if args.robots < 1:
        raise InputError(f"--robots must be >= 1, got {args.robots}")
    if args.max_states < 1:
        raise InputError(f"--max-states must be >= 1, got {args.max_states}")
    if args.max_seconds is not None and not (math.isfinite(args.max_seconds)
                                             and args.max_seconds > 0):
        raise InputError(f"--max-seconds must be a positive number, got {args.max_seconds}")
    if args.example:
        if args.map or args.builtin:
            raise InputError("give only one of MAP, --builtin NAME or --example NAME")
        search_map, params = example(args.example)
        params = params_from_args(args) if param_flags(args) else params
    else:
        search_map, params = map_from_args(args), params_from_args(args)
    search_map = starts_targets_from_args(args, search_map, params)
    from trisearch.accessibility import accessibility
    from trisearch.algorithm.loop import Engine

    world = World.build(search_map, params, robots=args.robots,
                        acc=accessibility(search_map, params, max_vertices=args.max_vertices))
    if not world.starts_generated and args.robots > len(world.starts):
        raise InputError(f"{search_map.source or search_map.name}: {args.robots} robots but the "
                         f"map has only {len(world.starts)} start places")
    check_output_file(args.drn, "--drn")
    engine = Engine(world, robots=args.robots, situation=args.situation,
                    variant=args.algorithm, faults=faults_from_args(args, args.robots))
    t0 = time.perf_counter()
    if show_progress(args):  # progress (this line too) only on a terminal
        print(f"trisearch markov: exploring the chain (at most {args.max_states} states, "
              f"{args.max_seconds:g} s) ...", file=sys.stderr, flush=True)
    from trisearch.kernel.chain import (
        compile_notice,
        compiled_chain_from_engine,
        compiled_refusal,
    )
    from trisearch.markov.pctl import wants_seconds

    explorer = args.explorer
    if explorer == "auto":
        explorer = "explicit" if compiled_refusal(engine) else "compiled"
    explore = compiled_chain_from_engine if explorer == "compiled" else chain_from_engine
    if explorer == "compiled" and (notice := compile_notice()):
        print(f"trisearch markov: {notice}", file=sys.stderr, flush=True)
    horizon = _horizon(args)
    from trisearch.markov.pctl import parse_properties

    parse_properties(args.property)  # a formula Storm cannot parse: refused before exploring
    with Progress(show_progress(args), desc="markov: states expanded", unit="state") as bar:
        chain = explore(
            engine, max_states=args.max_states, max_seconds=args.max_seconds,
            symmetry=not args.no_symmetry,
            seconds=args.seconds or wants_seconds(args.property),
            on_progress=lambda done, found: bar(done, text=f"{found} found"), horizon=horizon)
    if chain.cut is not None and not chain.cut.any():  # nothing cut: the whole chain
        chain.horizon, chain.cut = None, None
    analysis = analyse(chain)
    props, props_hold = _pctl(args, chain)
    mc = _plot(args, world, chain, analysis)
    storm = None
    if not args.no_storm:
        e = analysis.expected_loops
        ks = sorted({1, max(1, math.ceil(e))} if math.isfinite(e) else {1})
        if chain.horizon is not None:
            ks = sorted({min(1, chain.horizon), chain.horizon})
        storm = storm_check(chain, ks=ks, drn_path=args.drn)
    elif args.drn:
        from trisearch.io import atomic_write
        from trisearch.markov.storm import to_drn

        atomic_write(args.drn, to_drn(chain), flag="--drn")
    total = time.perf_counter() - t0
    diffs = {}
    if storm is not None and chain.horizon is None:
        diffs = {
            "absorption_probability": relative_difference(analysis.absorption_probability,
                                                          storm.absorption_probability),
            "expected_loops": relative_difference(analysis.expected_loops,
                                                  storm.expected_loops),
        }
    for k, v in (storm.cdf.items() if storm is not None else ()):
        ours = float(analysis.cdf[min(k, analysis.cdf.size - 1)])
        diffs[f"P(T<={k})"] = abs(ours - v)
    agree = all(d < _TOL for d in diffs.values())
    traps = trap_report(chain, analysis) if analysis.traps.size else []
    ok = (analysis.absorbing_with_probability_1 or chain.horizon is not None) and agree \
        and props_hold and not (mc and mc["outside_band"])
    cut = None if chain.cut is None else int(chain.cut.sum())
    if args.json:
        out = {
            "map": chain.map_name, "algorithm": chain.algorithm, "situation": chain.situation,
            "robots": chain.robots, "symmetry": chain.symmetry, "V_a": len(world.V_a),
            "explorer": explorer, "horizon": chain.horizon, "horizon_states": cut,
            "faults": engine.faults.to_dict() if engine.faults.active else None,
            "ours": analysis.to_dict(), "storm": storm.to_dict() if storm else None,
            "relative_difference": {k: (v if math.isfinite(v) else "inf")
                                    for k, v in diffs.items()},
            "agree": agree, "traps": traps, "properties": [v.to_dict() for v in props],
            "monte_carlo": mc,
            "seconds": {"exploration": round(chain.seconds, 6),
                        "analysis": round(analysis.seconds, 6),
                        "storm": round(storm.seconds, 6) if storm else None,
                        "total": round(total, 6)},
        }
        print(json.dumps(out, indent=2))
        return 0 if ok else 1
    sit = "I" if chain.situation == 1 else "II"
    lines = [f"map {chain.map_name}: {chain.algorithm.upper()}, {chain.robots} robot(s), "
             f"situation {sit}, {len(world.V_a)} accessible vertices"
             + (f"; faults: {engine.faults.describe()}" if engine.faults.active else ""),
             f"states: {chain.n_states}   transitions: {chain.n_transitions}   absorbing "
             f"states: {chain.n_absorbing} ("
             + ", ".join(f"{k} {v}" for k, v in sorted(analysis.stop_reasons.items())) + ")",
             "every state can reach an absorbing state (reverse search): "
             + ("yes" if analysis.absorbing_with_probability_1 else
                f"NO, {analysis.traps.size} trap state(s)")]
    if chain.horizon is not None:
        lines[-1] = (f"built to horizon {chain.horizon} loops: {cut} state(s) first reached at "
                     f"loop {chain.horizon} cut there (label \"horizon\"); exact for "
                     f"properties bounded by {chain.horizon} loops, not for absorption, traps "
                     "or E[loops] (--horizon none: the whole chain)")
    sv = storm
    rows = [] if chain.horizon is not None else [
        ("P(absorbed)", analysis.absorption_probability,
         sv.absorption_probability if sv else None),
        ("P(all targets / map complete)", analysis.success_probability,
         sv.success_probability if sv else None),
        ("E[loops]", analysis.expected_loops, sv.expected_loops if sv else None)]
    if sv:
        for k, v in sv.cdf.items():
            rows.append((f"P(loops <= {k})", float(analysis.cdf[min(k, analysis.cdf.size - 1)]),
                         v))
    lines.append(f"{'':32}{'ours':>22}{'Storm' if sv else '':>22}")
    for name, ours, theirs in rows:
        lines.append(f"{name:32}{_fmt(ours):>22}{_fmt(theirs) if theirs is not None else '':>22}")
    if chain.horizon is None:
        lines.append(f"{'Var[loops]':32}{_fmt(analysis.variance):>22}")
        lines.append(f"{'sd[loops]':32}{_fmt(analysis.std):>22}")
    if sv:
        worst = max(diffs.values()) if diffs else 0.0
        lines.append(f"Storm agrees (relative difference < {_TOL:g}): "
                     f"{'yes' if agree else 'NO'} (largest {worst:.3g}); stormpy {sv.version}")
        if sv.expected_bounds:
            lo, hi = sv.expected_bounds
            lines.append(f"Storm's sound bounds on E[loops]: [{_fmt(lo)}, {_fmt(hi)}]")
    lines += [f"Storm: {v.formula} = {_shown_value(v)}" for v in props]
    if mc:
        lines.append(f"Monte Carlo: {mc['runs']} seeded runs, mean {mc['mean_loops']:.4g} loops; "
                     f"the exact CDF leaves their 95 % DKW band (eps {mc['dkw_epsilon']:.3f}) "
                     f"at {mc['outside_band']} k; drawn in {args.plot}")
    for t in traps:
        d = t["description"]
        pos = ", ".join(str(tuple(r["position"])) for r in d["robots"])  # type: ignore[index]
        lines.append(f"trap: a closed class of {t['class_size']} state(s) reached after "
                     f"{t['loops_from_start']} loop(s); robots at {pos}, stay probability "
                     f"{t['self_loop_probability']:.3g}")
    lines.append(f"time: exploration {chain.seconds:.3f} s ({chain.leaves} loops run), "
                 f"analysis {analysis.seconds:.3f} s"
                 + (f", Storm {sv.seconds:.3f} s" if sv else "")
                 + f", total {total:.3f} s (with imports)")
    print("\n".join(lines))
    return 0 if ok else 1
