"""``trisearch replay``: re-run a trace with its recorded choices and check it reproduces."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from trisearch.algorithm import replay
from trisearch.cli.run import format_summary

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "replay", help="re-run a trace (from `trisearch run --trace`) and check it",
        description="Rebuild a run from its JSON Lines trace without the random generator: "
        "every recorded choice must lie in the support eq. (1) gives, and every loop and the "
        "summary must come out the same.  Exit 0 when it reproduces, 2 when it does not.")
    p.add_argument("trace", type=Path, metavar="TRACE", help="a .jsonl trace file")
    p.add_argument("--map", metavar="FILE", help="the map file, if the trace names none "
                   "(built-in maps are found by name)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    search_map = None
    if args.map:
        from trisearch.maps import load_map

        search_map = load_map(args.map)
    result = replay(args.trace, search_map=search_map)
    if args.json:
        print(json.dumps(result.summary(), indent=2))
    else:
        print(format_summary(result))
        print(f"replay: {args.trace} reproduces ({result.loops} loops)")
    return 0
