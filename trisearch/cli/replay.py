"""``trisearch replay``: re-run a trace, or a counterexample directory, and check it."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from trisearch.algorithm import replay
from trisearch.algorithm.trace import read_trace
from trisearch.cli.common import check_output_file
from trisearch.cli.progress import add_quiet_argument, show_progress
from trisearch.cli.run import format_summary
from trisearch.errors import InputError
from trisearch.io import shown_path
from trisearch.params import Params

__all__ = ["register", "run"]

DESCRIPTION = """\
TRACE is a .jsonl trace (from `trisearch run --trace`): the run is rebuilt without the random
generator; every recorded choice must lie in the support eq. (1) gives, and every loop and the
summary must come out the same. Exit 0 when it reproduces, 2 when it does not.

TRACE may also be a counterexample directory written by the property suites
(reports/counterexamples/<property>-<hash>/): the search is run again from its map.geojson,
params.toml and seed, checked against its trace.jsonl, and the property is checked again.
Exit 1 when the property still fails, 0 when it now holds, 2 when it does not reproduce.

Watching it: --animate FILE.gif (or .mp4 when ffmpeg is installed) writes an animation, at
most --max-frames frames (a longer run is drawn every Nth loop; --stride N chooses N,
--substeps S draws S instants per loop so the motion between vertices shows); --html FILE
writes a self-contained player (play, pause, step, loop slider, ranges, continuous motion);
--plot FILE.png draws the routes in time.  Each is written after the trace reproduces.
"""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "replay", help="re-run a trace or a counterexample directory and check it",
        description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("trace", type=Path, metavar="TRACE|DIR",
                   help="a .jsonl trace file, or a counterexample directory")
    p.add_argument("--map", metavar="FILE", help="the map file, if the trace names none "
                   "(built-in maps are found by name)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    _add_view_arguments(p)
    p.set_defaults(func=run)


def _add_view_arguments(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("watching the run")
    g.add_argument("--animate", type=Path, metavar="FILE.gif",
                   help="write an animation (.gif; .mp4 when ffmpeg is installed)")
    g.add_argument("--html", type=Path, metavar="FILE.html",
                   help="write a self-contained HTML player of the run")
    g.add_argument("--plot", type=Path, metavar="FILE.png",
                   help="draw the routes in time (as `trisearch run --plot`)")
    g.add_argument("--stride", type=int, metavar="N",
                   help="animation: draw every Nth loop (default: fit --max-frames)")
    g.add_argument("--substeps", type=int, default=1, metavar="S",
                   help="animation: frames per drawn loop, the motion in between (1)")
    g.add_argument("--max-frames", type=int, default=400, metavar="N",
                   help="animation: refuse more frames than N (400)")
    g.add_argument("--fps", type=float, default=8.0, metavar="F",
                   help="animation: frames per second (8)")
    g.add_argument("--width", type=int, default=560, metavar="PX",
                   help="animation: width in pixels (560)")
    add_quiet_argument(g, help="no progress bar while rendering (shown only when stderr is "
                       "a terminal)")
    g.add_argument("--no-check", action="store_true",
                   help="only draw the trace as recorded, without re-running it (e.g. a trace "
                   "of an older engine); needs --animate, --html or --plot")


def _views(args: argparse.Namespace, trace: Path, search_map: object) -> None:
    """Write the --animate / --html / --plot files of a reproduced trace."""
    if not (args.animate or args.html or args.plot):
        return
    from trisearch.accessibility import accessibility
    from trisearch.plotting.movie import movie_from_trace

    items = read_trace(trace)
    params = Params.from_mapping(items[0]["params"], source=f"{trace} header")
    acc = accessibility(search_map, params)  # type: ignore[arg-type]
    movie = movie_from_trace(items, search_map, accessible=sorted(acc.V_a),  # type: ignore
                             source=shown_path(trace))
    if args.plot:
        from trisearch.plotting.routes import plot_movie_routes

        plot_movie_routes(search_map, movie, args.plot)  # type: ignore[arg-type]
        print(f"replay: routes drawn to {args.plot}")
    if args.html:
        from trisearch.plotting.player import write_player

        size = write_player(movie, search_map, args.html)  # type: ignore[arg-type]
        print(f"replay: player written to {args.html} ({size / 1024:.0f} KiB)")
    if args.animate:
        from trisearch.plotting.animate import animate

        plan = animate(movie, search_map, args.animate, stride=args.stride,  # type: ignore
                       substeps=args.substeps, max_frames=args.max_frames, fps=args.fps,
                       width_px=args.width,
                       progress=show_progress(args))
        print(f"replay: {len(plan.instants)} frames (every {plan.stride} loop(s), "
              f"{plan.substeps} per loop) written to {args.animate}"
              + (f"; {plan.note}" if plan.note else ""))


def _check_view_outputs(args: argparse.Namespace) -> None:
    from trisearch.plotting.animate import check_view_options

    check_view_options(fps=args.fps, width_px=args.width, substeps=args.substeps,
                       max_frames=args.max_frames, stride=args.stride)
    for flag in ("animate", "html", "plot"):
        check_output_file(getattr(args, flag), f"--{flag}")
    if args.animate and args.animate.suffix.lower() not in (".gif", ".mp4"):
        raise InputError(f"--animate {args.animate}: the file must end in .gif or .mp4")
    if args.animate and args.animate.suffix.lower() == ".mp4":
        import shutil

        if shutil.which("ffmpeg") is None:
            raise InputError(f"--animate {args.animate}: MP4 needs ffmpeg, which is not "
                             f"installed; write a .gif instead")


def _counterexample(args: argparse.Namespace) -> int:
    from trisearch.errors import InputError
    from trisearch.io import check_counterexample_run, loads_json, read_text, shown_path
    from trisearch.verify.checks import CHECKS
    from trisearch.verify.counterexample import load_counterexample

    run_json = args.trace / "run.json"
    source = shown_path(run_json)
    run = check_counterexample_run(loads_json(read_text(run_json, what="counterexample record"),
                                              source=source), source=source)
    if run["property"] not in CHECKS:
        raise InputError(f"{source}: unknown property {run['property'][:60]!r}; known: "
                         f"{', '.join(sorted(CHECKS))}")
    from trisearch.algorithm import VARIANTS

    if run["algorithm"] not in VARIANTS:
        raise InputError(f"{source}: unknown algorithm {run['algorithm'][:60]!r}; known: "
                         f"{', '.join(sorted(VARIANTS))}")
    for name in ("map.geojson", "params.toml", "trace.jsonl"):
        if not (args.trace / name).is_file():
            raise InputError(f"{shown_path(args.trace)}: not a counterexample directory (no "
                             f"{name})")
    ce = load_counterexample(args.trace)
    fresh = ce.rerun()
    traced = replay(ce.directory / "trace.jsonl", search_map=ce.search_map)
    if traced.summary() != fresh.summary():
        raise InputError(f"{ce.directory}: re-running the seed does not give the stored trace")
    failures = CHECKS[ce.property](ce.search_map, fresh)
    if args.json:
        print(json.dumps({"property": ce.property, "holds": not failures,
                          "failures": failures, "summary": fresh.summary()}, indent=2))
    else:
        print(format_summary(fresh))
        print(f"replay: {ce.directory} reproduces ({fresh.loops} loops, seed {ce.seed})")
        if failures:
            print(f"property {ce.property} still fails:")
            for f in failures:
                print(f"  - {f}")
        else:
            print(f"property {ce.property} now holds")
    _views(args, ce.directory / "trace.jsonl", ce.search_map)
    return 1 if failures else 0


def _draw_only(args: argparse.Namespace) -> int:
    """--no-check: the views of the trace as recorded (nothing is re-run or checked)."""
    if not (args.animate or args.html or args.plot):
        raise InputError("--no-check: give --animate, --html or --plot (nothing to draw)")
    if args.trace.is_dir():
        from trisearch.verify.counterexample import load_counterexample

        ce = load_counterexample(args.trace)
        _views(args, ce.directory / "trace.jsonl", ce.search_map)
        return 0
    search_map = None
    if args.map:
        from trisearch.maps import load_map

        search_map = load_map(args.map)
    _views(args, args.trace, search_map if search_map is not None else _trace_map(args.trace))
    return 0


def run(args: argparse.Namespace) -> int:
    _check_view_outputs(args)
    if args.no_check:
        return _draw_only(args)
    if args.trace.is_dir():
        return _counterexample(args)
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
    _views(args, args.trace, search_map if search_map is not None else _trace_map(args.trace))
    return 0


def _trace_map(trace: Path) -> object:
    """The map a trace's header names (a built-in or a file)."""
    from trisearch.maps import load_builtin, load_map

    source = str(read_trace(trace)[0].get("map_source") or "")
    if source.startswith("builtin:"):
        return load_builtin(source.split(":", 1)[1])
    if not source:
        raise InputError(f"{trace}: the trace names no map; pass --map FILE")
    return load_map(source)
