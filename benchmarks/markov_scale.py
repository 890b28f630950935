"""Scale of the exact chain (issue 5, item 8): the largest state space built within a budget.

    python benchmarks/markov_scale.py [--budget 60] [--algorithm s3] [--situation 2]
                                      [--robots 1 2 3] [--storm]

For 1, 2 and 3 robots, rooms of growing size (rounded rectangles, see
``trisearch.markov.examples.room_map``) are explored until exploration passes the budget
twice in a row; the table lists every room tried and the summary the largest chain completed
within the budget (states, transitions, seconds).  Exploration is the engine's own loop, run
once per combination of choices (``loops run``); the analysis (networkx reachability + sparse
LU) is timed separately.
"""

from __future__ import annotations

import argparse
import os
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=float, default=60.0, help="seconds per chain (60)")
    ap.add_argument("--algorithm", default="s3")
    ap.add_argument("--situation", type=int, default=2, choices=(1, 2))
    ap.add_argument("--robots", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--max-states", type=int, default=3_000_000)
    ap.add_argument("--far-target", action="store_true",
                    help="put one target in the corner opposite the starts (use with "
                    "--situation 1: the search stops when it is seen)")
    ap.add_argument("--rooms", type=int, nargs=2, default=(0, len(ROOMS)), metavar=("FROM", "TO"),
                    help="only rooms FROM..TO-1 of the ladder")
    ap.add_argument("--storm", action="store_true", help="also time the Storm check")
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu",
                    help="what the budget measures: process CPU time (default; steady on a "
                    "shared machine) or wall time")
    args = ap.parse_args()
    params = Params()
    clock = time.process_time if args.clock == "cpu" else time.perf_counter
    print(f"{args.algorithm.upper()}, situation {args.situation}"
          f"{', one far target' if args.far_target else ''}, budget {args.budget:g} s "
          f"{args.clock} time per chain; {os.cpu_count()} CPUs, load average "
          f"{os.getloadavg()[0]:.1f}")
    head = (f"{'robots':>6} {'room m':>9} {'V_a':>4} {'states':>9} {'transitions':>11} "
            f"{'loops run':>10} {'cpu s':>7} {'wall s':>7} {'states/s':>9} {'analyse s':>9} "
            f"{'E[loops]':>10}" + (f" {'Storm s':>8}" if args.storm else ""))
    print(head)
    best: dict[int, tuple] = {}
    for robots in args.robots:
        misses = 0
        for w, h in ROOMS[args.rooms[0]:args.rooms[1]]:
            far = ((w - 1.2, h - 1.2),) if args.far_target else ()
            m = room_map(float(w), float(h), robots, targets=far)
            world = World.build(m, params)
            t0, c0 = time.perf_counter(), time.process_time()
            try:
                chain = build_chain(world, robots=robots, algorithm=args.algorithm,
                                    situation=args.situation, max_states=args.max_states,
                                    max_seconds=args.budget, clock=clock)
            except StateSpaceTooLarge as exc:
                print(f"{robots:>6} {w:>4g}x{h:<4g} {len(world.V_a):>4}  over budget: "
                      f"{exc}", flush=True)
                misses += 1
                if misses == 2:
                    break
                continue
            misses = 0
            explore, cpu = time.perf_counter() - t0, time.process_time() - c0
            t1 = time.perf_counter()
            a = analyse(chain, distribution=False)
            an = time.perf_counter() - t1
            row = (f"{robots:>6} {w:>4g}x{h:<4g} {len(world.V_a):>4} {chain.n_states:>9} "
                   f"{chain.n_transitions:>11} {chain.leaves:>10} {cpu:>7.2f} {explore:>7.2f} "
                   f"{chain.n_states / max(cpu, 1e-9):>9.0f} {an:>9.2f} "
                   f"{a.expected_loops:>10.4f}")
            if args.storm:
                s = storm_check(chain)
                row += f" {s.seconds:>8.2f}"
            print(row, flush=True)
            if robots not in best or chain.n_states > best[robots][2]:
                best[robots] = (f"{w:g}x{h:g}", len(world.V_a), chain.n_states,
                                chain.n_transitions, cpu, explore)
    print()
    print(f"largest chain within {args.budget:g} s ({args.clock} time)")
    print(f"{'robots':>6} {'room m':>9} {'V_a':>4} {'states':>9} {'transitions':>11} "
          f"{'cpu s':>7} {'wall s':>7}")
    for robots, (room, nv, n, t, c, wall) in sorted(best.items()):
        print(f"{robots:>6} {room:>9} {nv:>4} {n:>9} {t:>11} {c:>7.2f} {wall:>7.2f}")


if __name__ == "__main__":
    main()
