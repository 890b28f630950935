"""Scale of the exact chain (issue 22): the largest state space built within a CPU budget.

    python benchmarks/markov_scale.py [--budget 60] [--explorer compiled|explicit]
                                      [--robots 1 2 3] [--no-symmetry] [--storm]
                                      [--algorithm s3] [--situation 2] [--rooms FROM TO]

For each robot count, rooms of growing size (rounded rectangles, see
``trisearch.markov.examples.room_map``) are explored until one passes the budget; every chain
is built in a child process of its own (so that its peak RSS is its own), and the table lists
states, transitions, states per CPU-second, CPU and wall seconds, the child's peak RSS, the
mean packed bytes per state (compiled explorer), the analysis time (reachability + sparse LU)
and E[loops]; ``--storm`` adds Storm's E[loops] and its difference from ours.  The machine's
load average is printed before and after.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import resource
import sys
import time

from trisearch.algorithm import World
from trisearch.markov import StateSpaceTooLarge, analyse, build_chain, storm_check
from trisearch.markov.examples import room_map
from trisearch.params import Params

#: (width, height) in metres: one room per number of accessible vertices, 7 to 69.
ROOMS = ((3, 3), (3.75, 3), (4.5, 3), (3.75, 3.75), (5.25, 3), (4.5, 3.75), (6, 3),
         (5.25, 3.75), (4.5, 4.5), (7.5, 3), (6, 3.75), (5.25, 4.5), (6.75, 3.75), (9, 3),
         (7.5, 3.75), (6, 4.5), (10.5, 3), (6.75, 4.5), (6.75, 5.25), (9, 3.75), (6, 6),
         (7.5, 5.25), (6.75, 6), (8.25, 4.5), (10.5, 3.75), (7.5, 6), (9, 4.5), (12, 3.75),
         (8.25, 6), (10.5, 4.5), (10.5, 5.25), (9, 6), (12, 4.5), (10.5, 6), (12, 6))


def _one(args: argparse.Namespace, robots: int, w: float, h: float, conn) -> None:  # type: ignore[no-untyped-def]
    """Build and analyse one chain (in a child process); send back what was measured."""
    far = ((w - 1.2, h - 1.2),) if args.far_target else ()
    world = World.build(room_map(float(w), float(h), robots, targets=far), Params())
    out: dict[str, object] = {"V_a": len(world.V_a)}
    kw = dict(robots=robots, algorithm=args.algorithm, situation=args.situation,
              max_states=args.max_states, max_seconds=args.budget, clock=time.process_time,
              symmetry=not args.no_symmetry)
    if args.explorer == "compiled":
        from trisearch.kernel.chain import build_chain_compiled as build
    else:
        build = build_chain
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        chain = build(world, **kw)
    except StateSpaceTooLarge as exc:
        out["refused"] = str(exc)
        out["cpu"] = time.process_time() - c0
        conn.send(out)
        return
    out.update(states=chain.n_states, transitions=chain.n_transitions,
               cpu=time.process_time() - c0, wall=time.perf_counter() - t0,
               bytes=chain.info.get("state_bytes"))
    t1 = time.process_time()
    a = analyse(chain, distribution=False)
    out.update(analyse=time.process_time() - t1, expected=a.expected_loops)
    if args.storm and chain.n_states <= args.storm_max:
        s = storm_check(chain)
        out.update(storm=s.seconds, storm_diff=abs(s.expected_loops - a.expected_loops))
    out["rss"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    conn.send(out)


def _measure(args: argparse.Namespace, robots: int, w: float, h: float) -> dict:
    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    p = ctx.Process(target=_one, args=(args, robots, w, h, child))
    p.start()
    child.close()
    try:
        res = parent.recv()
    except EOFError:
        res = {"refused": f"the child process died (exit {p.exitcode})"}
    p.join()
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=float, default=60.0, help="CPU seconds per chain (60)")
    ap.add_argument("--explorer", choices=("compiled", "explicit"), default="compiled")
    ap.add_argument("--algorithm", default="s3")
    ap.add_argument("--situation", type=int, default=2, choices=(1, 2))
    ap.add_argument("--robots", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--max-states", type=int, default=20_000_000)
    ap.add_argument("--no-symmetry", action="store_true",
                    help="keep labelled robots (no relabelling lumping)")
    ap.add_argument("--far-target", action="store_true",
                    help="put one target in the corner opposite the starts (use with "
                    "--situation 1: the search stops when it is seen)")
    ap.add_argument("--rooms", type=int, nargs=2, default=(0, len(ROOMS)), metavar=("FROM", "TO"),
                    help="only rooms FROM..TO-1 of the ladder")
    ap.add_argument("--storm", action="store_true", help="also check E[loops] with Storm")
    ap.add_argument("--storm-max", type=int, default=4_000_000,
                    help="Storm only on chains up to this many states")
    args = ap.parse_args()
    c_start, w_start = time.process_time(), time.perf_counter()
    print(f"{args.algorithm.upper()}, situation {args.situation}, {args.explorer} explorer, "
          f"symmetry {'off' if args.no_symmetry else 'on'}"
          f"{', one far target' if args.far_target else ''}, budget {args.budget:g} s CPU per "
          f"chain; {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f} "
          f"(python {sys.version.split()[0]})")
    head = (f"{'robots':>6} {'room m':>9} {'V_a':>4} {'states':>9} {'transitions':>11} "
            f"{'states/s':>9} {'cpu s':>7} {'wall s':>7} {'RSS MB':>7} {'B/state':>7} "
            f"{'analyse s':>9} {'E[loops]':>12}" + (f" {'Storm s':>8} {'|diff|':>8}"
                                                  if args.storm else ""))
    print(head, flush=True)
    best: dict[int, dict] = {}
    children_cpu = 0.0
    for robots in args.robots:
        for w, h in ROOMS[args.rooms[0]:args.rooms[1]]:
            r = _measure(args, robots, w, h)
            children_cpu += float(r.get("cpu", 0.0)) + float(r.get("analyse", 0.0))
            room = f"{w:g}x{h:g}"
            if "refused" in r:
                print(f"{robots:>6} {room:>9} {r.get('V_a', '?'):>4}  over budget: "
                      f"{r['refused']}", flush=True)
                break
            bytes_ = f"{r['bytes']:>7.0f}" if r.get("bytes") else f"{'-':>7}"
            row = (f"{robots:>6} {room:>9} {r['V_a']:>4} {r['states']:>9} {r['transitions']:>11} "
                   f"{r['states'] / max(r['cpu'], 1e-9):>9.0f} {r['cpu']:>7.2f} "
                   f"{r['wall']:>7.2f} {r['rss']:>7.0f} {bytes_} {r['analyse']:>9.2f} "
                   f"{r['expected']:>12.6f}")
            if "storm" in r:
                row += f" {r['storm']:>8.2f} {r['storm_diff']:>8.1e}"
            print(row, flush=True)
            if robots not in best or r["states"] > best[robots]["states"]:
                best[robots] = {**r, "room": room}
    print()
    print(f"largest chain within {args.budget:g} s CPU")
    print(f"{'robots':>6} {'room m':>9} {'V_a':>4} {'states':>9} {'transitions':>11} "
          f"{'cpu s':>7} {'wall s':>7} {'RSS MB':>7}")
    for robots, r in sorted(best.items()):
        print(f"{robots:>6} {r['room']:>9} {r['V_a']:>4} {r['states']:>9} {r['transitions']:>11} "
              f"{r['cpu']:>7.2f} {r['wall']:>7.2f} {r['rss']:>7.0f}")
    print(f"\nwhole ladder: {time.perf_counter() - w_start:.1f} s wall, "
          f"{time.process_time() - c_start + children_cpu:.1f} s CPU (chains and analyses), "
          f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
