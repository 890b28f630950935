"""``trisearch check``: do the paper's assumptions 2.1-2.8 hold on a map?"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from trisearch.accessibility import accessibility, components_text, pick_component
from trisearch.cli.common import (
    PLOT_SUFFIXES,
    add_map_arguments,
    add_param_arguments,
    add_start_target_arguments,
    check_output_file,
    map_from_args,
    params_from_args,
    starts_targets_from_args,
)
from trisearch.cli.progress import Progress, add_quiet_argument, show_progress
from trisearch.errors import InputError
from trisearch.io import check_scale

if TYPE_CHECKING:
    from trisearch.assumptions.result import AssumptionResult

__all__ = ["register", "run"]

#: Places printed per check by default (the same as trisearch.assumptions.result.MAX_WITNESSES,
#: not imported here because the checker is the slow import).
MAX_WITNESSES = 100

DESCRIPTION = """\
Check a map against the paper's assumptions 2.1-2.8 and the coverage certificate (every point
of the free area A_d within r_st of an accessible vertex). For each: holds or not, the measured
and required value, where it fails, and a one-line explanation.

exit status: 0 all hold, 1 at least one violated, 2 bad input or usage
"""

EPILOG = """\
examples:
  trisearch check --builtin paper-fig1
  trisearch check building.yaml --plot violations.png     (a ROS map_server map)
  trisearch check floor.geojson --r-st 1.5 --json
  trisearch check examples/small_warehouse.yaml --config examples/tb3_burger.toml --suggest
  trisearch check building.yaml --start 1.0,-3.0 --start 1.35,-3.0 --target 4,5

A holds value marked * holds only within the stated tolerance.
"""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("check", help="check a map against the paper's assumptions",
                       description=DESCRIPTION, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_map_arguments(p)
    add_start_target_arguments(p)
    add_param_arguments(p)
    p.add_argument("--json", action="store_true",
                   help="print a JSON list of results (id, holds, measured, required, "
                   "tolerance, within_tolerance, witness_count, witnesses, places, to_change, "
                   "highlights, detail; coverage also has V_a)")
    p.add_argument("--plot", metavar="FILE.png", type=Path,
                   help="draw the map, grid, accessible vertices, violations and margins")
    p.add_argument("--max-witnesses", type=int, default=MAX_WITNESSES, metavar="N",
                   help=f"print at most N places per check (default {MAX_WITNESSES}); all are "
                   "counted and all are in --json")
    add_quiet_argument(p)
    p.add_argument("--component", type=int, default=None, metavar="N",
                   help="on a map without starts, check V_a = accessible component N (1 = the "
                   "largest, the default; the header lists them)")
    p.add_argument("--suggest", action="store_true",
                   help="print the largest grid size a, and the matching ranges of r_st, r_so "
                   "and r_c, for which every check holds on this map (or why none exists)")
    p.set_defaults(func=run)


def _fmt(value: object) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return "inf" if math.isinf(value) else f"{value:.4g}"
    return str(value)


#: Maps spanning more grid vertices than this get a line on stderr before the (long) check.
LARGE_MAP_VERTICES = 100_000


def _print_result(r: AssumptionResult, limit: int) -> None:
    unit = r.unit or ""
    holds = _fmt(r.holds) + ("*" if r.within_tolerance else "")
    print(f"  {r.id:9} {holds:5} {_fmt(r.measured):>10} {_fmt(r.required):>10} "
          f"{_fmt(r.tolerance):>9}  {r.detail}{' [' + unit + ']' if unit else ''}")
    pad = " " * 12
    if r.within_tolerance:
        print(f"{pad}* holds only within the tolerance: measured {_fmt(r.measured)} < required "
              f"{_fmt(r.required)}, by less than {_fmt(r.tolerance)}")
    if not r.holds and r.places:
        for place in r.places[:limit]:
            print(f"{pad}- {place.get('text', '')}")
        if len(r.places) > limit:
            print(f"{pad}  ... {len(r.places)} places in all, {limit} shown (--max-witnesses; "
                  "--json has all)")
    if not r.holds and r.to_change:
        print(f"{pad}to change: {r.to_change}")


def _origin_text(search_map: object, acc: object) -> str:
    """Where the grid's origin comes from: the map, the first start (so other starts move the
    grid: check with the starts the run will use), or the lower-left corner of A."""
    x, y = acc.grid.origin  # type: ignore[attr-defined]
    if search_map.grid_origin is not None:  # type: ignore[attr-defined]
        why = "set by the map"
    elif search_map.starts:  # type: ignore[attr-defined]
        why = ("the first start's (the map sets none): these results hold for these starts; "
               "other starts move the grid, check with the starts the run will use")
    else:
        why = ("the lower-left corner of A (the map sets none and has no starts): starts given "
               "later move the grid, check with them")
    return f"({x:.6g}, {y:.6g}), {why}"


def run(args: argparse.Namespace) -> int:
    search_map = map_from_args(args)
    params = params_from_args(args)
    search_map = starts_targets_from_args(args, search_map, params)
    check_scale(search_map, params)
    from trisearch.maps.model import snap_starts, snap_text

    snapped, dists = snap_starts(search_map, params.a)  # the map's starts, as --start's
    snap_note = snap_text(search_map, snapped, dists)
    moves = [{"start": k, "from": list(p), "to": list(q), "distance_m": d}
             for k, (p, q, d) in enumerate(zip(search_map.starts, snapped.starts, dists,
                                               strict=True)) if d > 0]
    search_map = snapped
    if args.max_vertices < 1:
        raise InputError(f"--max-vertices must be >= 1, got {args.max_vertices}")
    if args.max_witnesses < 0:
        raise InputError(f"--max-witnesses must be >= 0, got {args.max_witnesses}")
    check_output_file(args.plot, "--plot", suffixes=PLOT_SUFFIXES)
    from trisearch.assumptions import CHECKS, check_all  # the checker is the slow import

    estimate = search_map.grid(params.a).count_vertices_in_bounds(search_map.area.bounds)
    if estimate > LARGE_MAP_VERTICES and estimate <= args.max_vertices:
        print(f"trisearch check: {search_map.name[:60]} spans about {estimate:,} grid vertices; "
              f"checking 2.1-2.8 and the coverage certificate may take a while ...",
              file=sys.stderr, flush=True)
    with Progress(show_progress(args), desc="check", total=len(CHECKS) + 1,
                  unit="stage") as bar:
        bar.stage("accessibility")
        acc = accessibility(search_map, params, max_vertices=args.max_vertices)
        if args.component is not None:
            if search_map.starts:
                raise InputError(f"--component {args.component}: the map has starts, and V_a is "
                                 f"their component; --component is for maps without starts")
            acc = pick_component(acc, args.component)
        results = check_all(search_map, params, acc=acc, on_check=bar.stage)
    if moves:  # 2.2 judges the snapped starts: its JSON says where they came from
        results = [r.with_(extra={**r.extra, "starts_snapped": moves}) if r.id == "2.2" else r
                   for r in results]
    if args.suggest:
        from trisearch.assumptions.suggest import suggest

        advice = suggest(search_map, params)
        if args.json:
            print(json.dumps(advice.to_json(), indent=1, allow_nan=False))
        else:
            print(f"grid origin {_origin_text(search_map, acc)}")
            print(advice.text())
        return 0 if advice.all_hold else 1
    if args.plot is not None:
        from trisearch.io import atomic_path
        from trisearch.plotting.check import plot_check

        with atomic_path(args.plot, flag="--plot") as tmp:
            plot_check(search_map, acc, results, tmp)
    ok = all(r.holds for r in results)
    if args.json:
        # one write, as the other commands print JSON: json.dump writes each of its ~10^6
        # pieces on its own, a system call each where stdout is unbuffered (PYTHONUNBUFFERED)
        print(json.dumps([r.to_json() for r in results], indent=1, allow_nan=False))
    else:
        print(f"map {search_map.name} ({search_map.source or 'in memory'})")
        if search_map.description:
            print(f"  {search_map.description}")
        if snap_note:
            print(f"  {snap_note}")
        print(f"  grid origin {_origin_text(search_map, acc)}")
        print(f"  grid a = {params.a} m; {len(acc.candidate_vertices)} vertices in A_d, "
              f"{len(acc.accessible_vertices)} accessible, |V_a| = {len(acc.V_a)}; "
              f"{len(search_map.starts)} starts, {len(search_map.targets)} targets")
        comps = components_text(acc, has_starts=bool(search_map.starts))
        if comps:
            print(f"  {comps}")
        print(f"  {'check':9} {'holds':5} {'measured':>10} {'required':>10} {'tolerance':>9}"
              "  detail")
        for r in results:
            _print_result(r, args.max_witnesses)
        failed = [r.id for r in results if not r.holds]
        near = [r.id for r in results if r.within_tolerance]
        print(f"{len(results) - len(failed)}/{len(results)} hold"
              + (f" ({', '.join(near)} only within the tolerance, marked *)" if near else "")
              + (f"; violated: {', '.join(failed)}" if failed else ""))
        if args.plot is not None:
            print(f"picture written to {args.plot}")
    return 0 if ok else 1
