"""The s3-replan livelock of our old budget rule: rebuild its exact chain, cross-check with
Storm, draw it, and show that the paper's budget rule removes it.

    python benchmarks/livelock.py [DIR]

(DIR defaults to reports/counterexamples/markov-s3-replan-livelock.)

Reads DIR/chain.json (the shrunk counterexample the property suite wrote), builds the exact
chain of s3-replan under our first versions' budget rule (checks only in t_c - t_p, breadth 1
counted: where the livelock was found), of s3-replan and s3 under the paper's rule (breadth 1
free, the search going on through the movement phase), and of s3-replan without a BFS budget;
prints absorption probabilities ours and Storm's, and writes
DIR/picture.png (the map, the accessible vertices, the starts and the robots in one trap state)
and DIR/README.md.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import shapely.wkt

from trisearch.accessibility import accessibility
from trisearch.algorithm.variants import Variant
from trisearch.maps.model import SearchMap
from trisearch.markov import analyse, build_chain
from trisearch.markov.storm import storm_check
from trisearch.params import Params

#: s3-replan with our first versions' budget rule (the rule of s3-choose-budget)
OLD_RULE = Variant("s3-replan+choose-budget", head_on="replan", move_search=False,
                   breadth_one_checks=True)


def load(directory: Path) -> tuple[SearchMap, dict]:
    d = json.loads((directory / "chain.json").read_text(encoding="utf-8"))
    m = SearchMap(area=shapely.wkt.loads(d["area"]), starts=tuple(map(tuple, d["starts"])),
                  name="s3-replan-livelock", grid_origin=tuple(d["grid_origin"]))
    return m, d


def main(argv: list[str]) -> int:
    directory = Path(argv[0] if argv else "reports/counterexamples/markov-s3-replan-livelock")
    m, d = load(directory)
    lines = []
    for alg, budget in ((OLD_RULE, "auto"), ("s3-replan", "auto"), ("s3", "auto"),
                        ("s3-replan", "none")):
        p = Params.from_mapping({**d["params"], "max_bfs_checks": budget})
        chain = build_chain(m, p, robots=2, algorithm=alg, situation=2)
        ours = analyse(chain, distribution=False)
        storm = storm_check(chain)
        name = alg if isinstance(alg, str) else alg.name
        line = (f"{name}, BFS budget {budget}: {ours.n_states} states, P(absorbed) ours "
                f"{ours.absorption_probability:.12f}, Storm {storm.absorption_probability:.12f}, "
                f"trap classes {[len(c) for c in ours.trap_classes]}")
        print(line)
        lines.append(line)
    _picture(m, d, directory / "picture.png")
    (directory / "README.md").write_text(
        "# s3-replan under our old budget rule could livelock (a reachable trap)\n\n"
        "Found by `properties/test_markov_properties.py::test_one_lane_corridors_no_trap_from_"
        "the_starts` (thorough profile): two rooms joined by a one-lane corridor, two robots, "
        "situation II, our first versions' BFS budget (10 checks per loop in t_c - t_p only, "
        "the breadth-1 neighbours counted as checks). Our variant `s3-replan` "
        "plans again when its route is blocked; with a budget its search stays open across "
        "loops and restarts whenever its free first steps change, and the two robots kept "
        "changing each other's. The exact chain has reachable closed classes that never "
        "absorb. Under the paper's budget rule (breadth 1 is known visited and free; the "
        "search goes on through the movement phase, §3.2) a search here fits one loop's "
        "budget: `s3-replan` and the paper's `s3` absorb with probability 1. Made by "
        "`python benchmarks/livelock.py`:\n\n" + "\n".join(f"- {x}" for x in lines) +
        "\n\n![map and one trap state](picture.png)\n", encoding="utf-8")
    return 0


def _picture(m: SearchMap, d: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from trisearch.plotting.mapview import draw_map, new_figure, save_figure

    p = Params.from_mapping(d["params"])
    acc = accessibility(m, p)
    fig, ax = new_figure(m, width=6.0)
    draw_map(ax, m, acc)
    trap = d["traps"][0]["description"]["robots"] if d.get("traps") else []
    for k, r in enumerate(trap):
        x, y = acc.grid.point(tuple(r["position"]))
        ax.plot([x], [y], "o", ms=14, mfc="none", mec="crimson", mew=2,
                label="robots in a trap state" if k == 0 else None)
    ax.set_title("s3-replan, old budget rule: a reachable livelock (situation II, 2 robots)")
    ax.legend(loc="upper left", fontsize=8)
    save_figure(fig, path)


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
