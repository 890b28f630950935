"""Engine speed: S3 on paper-fig1, situations I and II, 1, 3 and 13 robots, a few seeds.

    python benchmarks/engine.py [--seeds N] [--algorithm s3]

Prints wall time per run (the goal is < 1 s) and loops per second.  The geometry (World) is
built once and reported separately: it is shapely work at the edge, not part of the loop.
"""

from __future__ import annotations

import argparse
import statistics
import time

from trisearch.algorithm import World, simulate
from trisearch.maps import load_builtin
from trisearch.params import Params


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--algorithm", default="s3")
    args = ap.parse_args()
    m, p = load_builtin("paper-fig1"), Params()
    t0 = time.perf_counter()
    world = World.build(m, p)
    print(f"geometry (World.build, once per map): {time.perf_counter() - t0:.3f} s")
    print(f"{'situation':>9} {'robots':>6} {'loops(mean)':>11} {'wall/run s':>10} "
          f"{'max wall s':>10} {'loops/s':>9}")
    worst = 0.0
    for situation in (1, 2):
        for robots in (1, 3, 13):
            walls, loops = [], []
            for seed in range(args.seeds):
                t = time.perf_counter()
                r = simulate(m, p, algorithm=args.algorithm, robots=robots,
                             situation=situation, seed=seed, world=world)
                walls.append(time.perf_counter() - t)
                loops.append(r.loops)
                assert r.terminated and r.collisions["total"] == 0
            worst = max(worst, max(walls))
            print(f"{situation:>9} {robots:>6} {statistics.mean(loops):>11.1f} "
                  f"{statistics.mean(walls):>10.3f} {max(walls):>10.3f} "
                  f"{sum(loops) / sum(walls):>9.0f}")
    print(f"slowest run: {worst:.3f} s ({'meets' if worst < 1.0 else 'MISSES'} the 1 s goal)")


if __name__ == "__main__":
    main()
