"""Theorem 3.1 under attack (issue 10): an exhaustive hunt for a reachable trap of the paper's s3.

    python benchmarks/trap_hunt.py [--quick] [--robots 2 3 4] [--budgets auto none 2]
                                   [--algorithms s3 s3-replan ...]
                                   [--size 19] [--polyhex 6] [--time-limit SECONDS]
                                   [--out FILE.json]

For every map of the families of :mod:`trisearch.markov.hunt` (one-lane paths and rings,
two-lane ladders, hexagonal rooms with one-lane corridors, every polyhex up to 6 vertices),
every robot count, every start set (all of them on maps of <= 7 vertices, else every set
allowed by our reading of Ass. 2.2's "near a corner"), both situations and each BFS budget
(auto = the default: t_c - t_p, then the movement phase; none; and 2 to stress Def. 2.4's
unfinished searches) and each algorithm asked for (``s3`` by default), the exact chain is built
from the engine's own loop and searched for trap states
(a reachable state from which no absorbing state is reachable: a non-absorbing closed class,
absorption probability < 1).  A trap found is cross-checked with Storm and listed first.

Prints the coverage table (maps, start sets, chains, states, CPU seconds, traps per family,
robots, situation and budget) and writes it to ``reports/trap_hunt.json`` (``--quick``: a
few seconds, small maps only, written to ``--out`` only when given).  The full run took
26 min wall (6 CPU min) on a shared 2-core machine.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections import defaultdict
from pathlib import Path

from trisearch.markov import analyse, storm_check
from trisearch.markov.analysis import trap_report
from trisearch.markov.hunt import FAMILIES, HuntRecord, hunt

ROOT = Path(__file__).resolve().parent.parent
GENERATOR = "benchmarks/trap_hunt.py"


def _budget(text: str) -> int | str | None:
    if text.lower() in ("none", "auto"):
        return None if text.lower() == "none" else "auto"
    return int(text)


def parse(argv: list[str] | None = None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small maps only (seconds)")
    ap.add_argument("--explorer", choices=("explicit", "compiled"), default="explicit",
                    help="the chain explorer (both build the same chain; compiled: faster "
                    "on large chains)")
    ap.add_argument("--families", nargs="+", default=[f for f, _ in FAMILIES],
                    choices=[f for f, _ in FAMILIES])
    ap.add_argument("--size", type=int, default=19, help="largest |V_a| of a family map (19)")
    ap.add_argument("--polyhex", type=int, default=6, help="every polyhex up to N vertices (6)")
    ap.add_argument("--robots", type=int, nargs="+", default=[2, 3, 4])
    ap.add_argument("--situations", type=int, nargs="+", default=[1, 2], choices=(1, 2))
    ap.add_argument("--budgets", type=_budget, nargs="+", default=["auto", None, 2],
                    help="BFS budget (max_bfs_checks): auto = the paper's rule (t_c - t_p, then "
                    "the movement phase), an integer N = N checks per loop, none = unbounded "
                    "(auto none 2: the default, none, and a stress budget)")
    ap.add_argument("--algorithms", nargs="+", default=["s3"],
                    help="s3 (default) and/or variants (s3-replan, s3-first-tie, ...)")
    ap.add_argument("--all-starts-up-to", type=int, default=7,
                    help="every start set on maps of at most N vertices (7)")
    ap.add_argument("--max-states", type=int, default=100_000,
                    help="refuse (and count as not covered) chains larger than this (100000)")
    ap.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                    help="stop starting new chains after this many seconds")
    ap.add_argument("--out", type=Path, default=None,
                    help="JSON report (default reports/trap_hunt.json; none with --quick)")
    args = ap.parse_args(argv)
    if args.quick:
        args.size, args.polyhex, args.robots = min(args.size, 8), min(args.polyhex, 4), \
            [r for r in args.robots if r <= 3]
        args.budgets = args.budgets[:2]
        args.families = [f for f in args.families if f != "rooms"]
    if args.out is None and not args.quick:
        args.out = ROOT / "reports" / "trap_hunt.json"
    return args


def coverage(records: list[HuntRecord]) -> list[dict[str, object]]:
    """One row per (family, robots, situation, budget)."""
    groups: dict[tuple, list[HuntRecord]] = defaultdict(list)
    for r in records:
        c = r.case
        groups[(c.algorithm, c.family, c.robots, c.situation,
                "none" if c.budget is None else c.budget)].append(r)
    rows = []
    for (alg, fam, m, sit, b), rs in sorted(groups.items(),
                                            key=lambda kv: tuple(map(str, kv[0]))):
        rows.append({
            "algorithm": alg, "family": fam, "robots": m, "situation": sit, "budget": b,
            "maps": len({r.case.map_name for r in rs}),
            "start_sets": len({(r.case.map_name, r.case.starts) for r in rs}),
            "corner_start_sets": len({(r.case.map_name, r.case.starts) for r in rs
                                      if r.case.corner}),
            "chains": len(rs), "refused": sum(1 for r in rs if r.refused),
            "states": sum(r.states for r in rs), "max_states": max(r.states for r in rs),
            "trap_chains": sum(1 for r in rs if r.trap_states),
            "cpu_seconds": round(sum(r.seconds for r in rs), 3)})
    return rows


def trap_details(rec: HuntRecord) -> dict[str, object]:
    """The trap, decoded, with Storm's opinion of the same chain."""
    chain = rec.chain
    assert chain is not None
    a = analyse(chain, distribution=False)
    out: dict[str, object] = {
        "map": rec.case.map_name, "vertices": [list(v) for v in rec.case.vertices],
        "robots": rec.case.robots, "starts": [list(s) for s in rec.case.starts],
        "situation": rec.case.situation, "budget": rec.case.budget,
        "near_corner": rec.case.corner, "states": chain.n_states,
        "trap_states": rec.trap_states, "absorption_probability": a.absorption_probability,
        "traps": trap_report(chain, a)}
    try:
        s = storm_check(chain)
        out["storm"] = s.to_dict()
    except Exception as exc:  # noqa: BLE001 - reported, not hidden
        out["storm"] = f"not run: {exc}"
    return out


def table(rows: list[dict[str, object]]) -> str:
    head = (f"{'algorithm':<16} {'family':<8} {'robots':>6} {'sit':>3} {'budget':>6} "
            f"{'maps':>5} {'starts':>7} "
            f"{'corner':>7} {'chains':>7} {'refused':>7} {'states':>10} {'max st':>7} "
            f"{'cpu s':>8} {'traps':>5}")
    lines = [head]
    for r in rows:
        lines.append(f"{r['algorithm']:<16} {r['family']:<8} {r['robots']:>6} "
                     f"{r['situation']:>3} "
                     f"{r['budget']!s:>6} {r['maps']:>5} {r['start_sets']:>7} "
                     f"{r['corner_start_sets']:>7} {r['chains']:>7} {r['refused']:>7} "
                     f"{r['states']:>10} {r['max_states']:>7} {r['cpu_seconds']:>8.1f} "
                     f"{r['trap_chains']:>5}")
    return "\n".join(lines)


def write_report(path: Path, payload: dict[str, object]) -> None:
    """Write the JSON report; a file there not written by this command is never replaced."""
    if path.exists() and f'"{GENERATOR}"' not in path.read_text(errors="replace")[:2000]:
        raise SystemExit(f"trap_hunt: {path} exists and was not written by {GENERATOR}; "
                         f"refusing to replace it")
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(payload, indent=1) + "\n")
    os.replace(tmp, path)


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    if args.out is not None and not args.out.parent.is_dir():
        print(f"trap_hunt: directory {args.out.parent} does not exist", file=sys.stderr)
        return 2
    t0, c0 = time.perf_counter(), time.process_time()
    deadline = None if args.time_limit is None else time.monotonic() + args.time_limit
    traps: list[HuntRecord] = []

    def on_record(rec: HuntRecord) -> None:
        if rec.trap_states:
            traps.append(rec)
            print(f"TRAP: {rec.case}", flush=True)

    build = None
    if args.explorer == "compiled":
        from trisearch.kernel.chain import build_chain_compiled as build
    records = hunt(args.families, size=args.size, robots=args.robots,
                   situations=args.situations, budgets=args.budgets,
                   max_states=args.max_states, deadline=deadline,
                   all_starts_up_to=args.all_starts_up_to, polyhex_up_to=args.polyhex,
                   on_record=on_record, algorithms=args.algorithms,
                   **({"build": build} if build is not None else {}))
    rows = coverage(records)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    totals = {"maps": len({r.case.map_name for r in records}),
              "start_sets": len({(r.case.map_name, r.case.robots, r.case.starts)
                                 for r in records}),
              "chains": len(records), "refused": sum(1 for r in records if r.refused),
              "states": sum(r.states for r in records),
              "trap_chains": len(traps), "wall_seconds": round(wall, 1),
              "cpu_seconds": round(cpu, 1),
              "stopped_by_time_limit": deadline is not None and time.monotonic() > deadline}
    print(table(rows))
    print(f"\ntotal: {totals['maps']} maps, {totals['start_sets']} (map, robots, start set) "
          f"combinations, {totals['chains']} chains ({totals['refused']} refused as too "
          f"large), {totals['states']} states explored, {totals['trap_chains']} with a trap; "
          f"{wall:.0f} s wall, {cpu:.0f} s CPU"
          + (" (stopped by --time-limit)" if totals["stopped_by_time_limit"] else ""))
    details = [trap_details(r) for r in traps[:5]]
    if args.out is not None:
        payload = {"generator": GENERATOR, "command": "python " + " ".join(
            ["benchmarks/trap_hunt.py", *(argv if argv is not None else sys.argv[1:])]),
                   "algorithms": args.algorithms, "families": args.families, "size": args.size,
                   "polyhex_up_to": args.polyhex, "robots": args.robots,
                   "situations": args.situations,
                   "budgets": ["none" if b is None else b for b in args.budgets],
                   "all_starts_up_to": args.all_starts_up_to, "max_states": args.max_states,
                   "explorer": args.explorer,
                   "totals": totals, "coverage": rows, "traps": details}
        write_report(args.out, payload)
        print(f"wrote {args.out}")
    return 1 if traps else 0


if __name__ == "__main__":
    sys.exit(main())
