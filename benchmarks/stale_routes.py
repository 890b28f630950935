"""How many S3 runs offer a robot a route to a vertex already visited in its own map (issue 19).

For every run (robots 1..13 x seeds 0..3 = 52 runs on ``paper-fig1``, situation I, by default)
each choice of branch ``route`` is inspected at the moment it is made, through the engine's
chooser hook: every option's route end is looked up in the choosing robot's explored map as it
is then.  Prints the runs with at least one stale offer, the stale offers and the offers.

    python benchmarks/stale_routes.py [--map paper-fig1] [--robots 13] [--seeds 4]
"""

from __future__ import annotations

import argparse
import time

from trisearch.algorithm.loop import Engine
from trisearch.algorithm.world import World
from trisearch.maps import load_builtin
from trisearch.params import Params


def route_ends(choice) -> list:
    """The end vertex of every option of a ``route`` choice."""
    if choice.routes:
        return [(r[-1] if r else s) for s, r in zip(choice.support, choice.routes, strict=True)]
    return [choice.route[-1] if choice.route else choice.support[0]] * len(choice.support)


def stale_offers(world: World, robots: int, seed: int, algorithm: str = "s3") -> tuple[int, int]:
    """(stale offers, route offers) of one run."""
    eng = Engine(world, robots=robots, situation=1, variant=algorithm, seed=seed)
    counts = [0, 0]

    def chooser(k: int, i: int, c) -> int:
        if c.branch == "route":
            visited = eng.robots[i].knowledge.visited
            ends = route_ends(c)
            counts[0] += sum(1 for v in ends if v in visited)
            counts[1] += len(ends)
        return eng.sample(k, i, c)

    eng.run(chooser)
    return counts[0], counts[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", default="paper-fig1")
    ap.add_argument("--robots", type=int, default=13)
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--algorithm", default="s3")
    a = ap.parse_args()
    world = World.build(load_builtin(a.map), Params(), robots=a.robots)
    t0 = time.process_time()
    runs = bad = stale = offers = 0
    for m in range(1, a.robots + 1):
        for seed in range(a.seeds):
            s, o = stale_offers(world, m, seed, a.algorithm)
            runs += 1
            bad += s > 0
            stale += s
            offers += o
    print(f"{a.map} {a.algorithm}: {bad} of {runs} runs offered a stale route; "
          f"{stale} stale of {offers} route options offered; "
          f"{time.process_time() - t0:.1f} s CPU")


if __name__ == "__main__":
    main()
