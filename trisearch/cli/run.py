"""``trisearch run``: one search on a map (S1, S2 or S3), with a summary, trace and pictures."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from trisearch.algorithm.variants import VARIANTS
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
from trisearch.cli.engine_choice import ENGINE_HELP, choose_engine
from trisearch.cli.fault_args import (
    add_fault_arguments,
    faults_from_args,
    format_faults,
)
from trisearch.cli.options import (
    add_algorithms,
    add_engine,
    add_json,
    add_robots,
    add_seed,
    add_situations,
)
from trisearch.cli.progress import Progress, add_quiet_argument, show_progress
from trisearch.errors import InputError
from trisearch.io import atomic_path, atomic_write, check_scale
from trisearch.params import Params

if TYPE_CHECKING:  # the reference engine is imported by a run that takes it
    from trisearch.algorithm.loop import RunResult

__all__ = ["register", "run", "format_summary"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "run", help="run the search (S3 by default) and summarise it",
        description="Run the distributed search on a map and print loops, search time, "
        "targets found, coverage, collisions and distances.  Robots are numbered from 0 "
        "(robot 0 is the paper's rob_1).  A map without start points (e.g. a ROS map) gets "
        "the N accessible vertices nearest the bottom-right corner of its bounding box.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="examples:\n  trisearch run --builtin paper-fig1 --robots 3 --plot routes.png\n"
        "  trisearch run --builtin paper-fig1 --situation 2 --fail 0@20:vanish --json")
    add_map_arguments(p)
    add_start_target_arguments(p)
    add_algorithms(p, default="s3", many=False, command="run", choices=sorted(VARIANTS),
                   help="s3 (default: the paper's eq. (1)), s1, s2, our variants s3-replan, "
                   "s3-first-tie, s3-v1, s3-robust (robots that stop are worked around), or "
                   "s3-unordered (broken on purpose, for tests)")
    add_robots(p, default=3, many=False, command="run",
               help="number of robots (3, the team of the paper's Figure 6)")
    add_situations(p, default=1, many=False, command="run",
                   help="1: number of targets known, stop by eq. (2); 2: unknown, eq. (3)")
    add_seed(p, help="random seed (0)")
    p.add_argument("--max-loops", type=int, default=None, metavar="N",
                   help="safety cap on loops (default 100 |V_a|, at least 1000)")
    add_engine(p, default="auto", auto=True, help=ENGINE_HELP)
    add_json(p, help="print the summary as JSON")
    add_quiet_argument(p, help="no progress and no notes on stderr (a bar is drawn while "
                       "--plot draws, when stderr is a terminal)")
    p.add_argument("--trace", type=Path, metavar="FILE", help="write a JSON Lines trace")
    p.add_argument("--plot", type=Path, metavar="FILE.png",
                   help="draw the routes of all robots (like Figure 6)")
    p.add_argument("--plot-robot", nargs=2, metavar=("I", "FILE.png"),
                   help="draw the route of robot I (like Figure 5)")
    p.add_argument("--plot-zoom", metavar="XMIN,YMIN,XMAX,YMAX",
                   help="draw only this window of the map (metres) in the routes pictures")
    add_param_arguments(p)
    add_fault_arguments(p)
    p.set_defaults(func=run)


def _metres(r: RunResult, vertex: object) -> str:
    """A lattice vertex as world coordinates in metres, ``(x, y)``."""
    x, y = r.grid.point(tuple(vertex))  # type: ignore[arg-type]
    return f"({x:.2f}, {y:.2f})"


def format_summary(r: RunResult) -> str:
    """The human summary: positions in metres (lattice indices only in ``--json``, where
    ``vertex`` and ``starts`` are lattice coordinates ``[i, j]``)."""
    sit = "I" if r.situation == 1 else "II"
    lines = [f"map {r.map_name}: {r.algorithm.upper()}, {r.robots} robot(s), situation {sit}, "
             f"seed {r.seed}"]
    if r.starts_generated:
        lines.append("starts: the map has none; used the accessible vertices nearest the "
                     "bottom-right corner, at (m): " + ", ".join(_metres(r, s) for s in r.starts))
    lines.append(f"terminated: {'yes' if r.terminated else 'NO'} ({r.reason})")
    lines.append(f"loops: {r.loops}    search time: {r.search_time:.1f} s")
    lines.append(f"targets found: {len(r.targets_found)} of {r.targets_total}")
    for f in r.targets_found:
        lines.append(f"  target {f['target']}: loop {f['loop']}, robot {f['robot']} at "
                     f"{_metres(r, f['vertex'])} m, {f['distance_m']:.2f} m away")
    lines.append(f"visited: {r.visited} of {r.V_a} accessible vertices "
                 f"({100 * r.visited_fraction:.1f}%)")
    c = r.collisions
    lines.append(f"collisions: {c['total']} (same vertex {c['same_vertex']}, swaps {c['swap']},"
                 f" overlapping discs mid-move {c.get('overlap', 0)}; checked from positions "
                 f"and the motion profiles)")
    clear = r.clearance
    if clear is not None and clear.loop >= 0:
        apart = clear.min_distance >= clear.overlap_threshold
        lines.append(f"closest approach of two robot centres: {clear.min_distance:.3f} m "
                     f"(robots {clear.robots[0]} and {clear.robots[1]}, loop {clear.loop}); "
                     + (f"the discs never overlapped (they would below 2 r_rob = "
                        f"{clear.overlap_threshold:.3f} m)" if apart else
                        f"the discs OVERLAPPED (below 2 r_rob = "
                        f"{clear.overlap_threshold:.3f} m)"))
    lines.append("distance per robot (m): " + ", ".join(f"{i}: {d:.1f}"
                                                      for i, d in enumerate(r.distances)))
    faults = format_faults(getattr(r, "fault_report", None))
    if faults:
        lines.append(faults)
    return "\n".join(lines)


def _warn_if_collisions_not_guaranteed(params: Params) -> None:
    """Collision-freedom rests on Ass. 2.5 (r_so) and 2.7 (r_c): say so when they fail."""
    broken = []
    if params.r_so < params.a + params.r_safe - 1e-12:
        broken.append(f"Ass. 2.5 (r_so = {params.r_so} < a + r_safe)")
    if params.r_c < 2 * params.a + params.e - 1e-12:
        broken.append(f"Ass. 2.7 (r_c = {params.r_c} < 2a + e)")
    if broken:
        print(f"trisearch run: warning: {' and '.join(broken)} fail; robots may not see each "
              f"other in time and collisions become possible (they are counted)",
              file=sys.stderr)


def _warn_if_motion_clearance_fails(params: Params) -> None:
    """Our assumption M.1 (sqrt(3)/2 a >= 2 r_rob): warn, one line, when it fails."""
    from trisearch.assumptions.motion import check_motion_clearance

    r = check_motion_clearance(None, params)
    if not r.holds:
        print(f"trisearch run: warning: motion clearance M.1 fails (sqrt(3)/2 a = "
              f"{r.measured:.4g} m < 2 r_rob = {r.required:.4g} m): robots' discs can overlap "
              f"mid-move, and the run's collision count includes such overlaps", file=sys.stderr)


def _snapped(args: argparse.Namespace, search_map, params: Params):  # type: ignore[no-untyped-def]
    """The map's own starts moved to their nearest grid vertices, as check, verify and report
    do and as --start X,Y does; the move is said on stderr (unless --quiet)."""
    from trisearch.maps.model import snap_starts, snap_text

    snapped, dists = snap_starts(search_map, params.a)
    note = snap_text(search_map, snapped, dists)
    if note and not getattr(args, "quiet", False):
        print(note, file=sys.stderr)
    return snapped


def run(args: argparse.Namespace) -> int:
    search_map = map_from_args(args)
    params = params_from_args(args)
    search_map = starts_targets_from_args(args, search_map, params)
    if args.situation == 1 and not search_map.targets:
        raise InputError(f"{search_map.source or search_map.name}: situation I needs targets, "
                         f"and the map has none: give --target X,Y (repeatable) or use "
                         f"--situation 2")
    check_scale(search_map, params)
    search_map = _snapped(args, search_map, params)
    if args.robots < 1:
        raise InputError(f"--robots must be >= 1, got {args.robots}")
    if args.max_loops is not None and args.max_loops < 1:
        raise InputError(f"--max-loops must be >= 1, got {args.max_loops}")
    check_output_file(args.trace, "--trace")
    check_output_file(args.plot, "--plot", suffixes=PLOT_SUFFIXES)
    robot_plot = None
    if args.plot_robot:
        try:
            robot_plot = (int(args.plot_robot[0]), Path(args.plot_robot[1]))
        except ValueError:
            raise InputError(f"--plot-robot: I must be an integer, got "
                             f"{args.plot_robot[0]!r}") from None
        if not 0 <= robot_plot[0] < args.robots:
            raise InputError(f"--plot-robot: robot must be in 0..{args.robots - 1}, "
                             f"got {robot_plot[0]}")
        check_output_file(robot_plot[1], "--plot-robot", suffixes=PLOT_SUFFIXES)
    zoom = None
    if args.plot_zoom is not None:
        from trisearch.plotting.routes import parse_zoom

        zoom = parse_zoom(args.plot_zoom)
    faults = faults_from_args(args, args.robots)
    _warn_if_collisions_not_guaranteed(params)
    _warn_if_motion_clearance_fails(params)
    engine, said = choose_engine(args.engine, search_map, params, args.robots)
    if engine == "kernel":
        return _run_kernel(args, search_map, params, robot_plot, faults, zoom, said)
    from trisearch.algorithm import World, simulate
    from trisearch.algorithm.trace import trace_lines

    world = World.build(search_map, params, robots=args.robots,
                        acc=_accessibility(search_map, params, args))
    if not world.starts_generated and args.robots > len(world.starts):
        raise InputError(f"{search_map.source or search_map.name}: {args.robots} robots but the "
                         f"map has only {len(world.starts)} start places")
    result = simulate(search_map, params, algorithm=args.algorithm, robots=args.robots,
                      situation=args.situation, seed=args.seed, max_loops=args.max_loops,
                      world=world, faults=faults)
    if args.trace:
        atomic_write(args.trace, "\n".join(trace_lines(result)) + "\n", flag="--trace")
    if args.plot or robot_plot:
        with _drawing(args, robot_plot) as bar:
            bar.stage("loading matplotlib")
            from trisearch.plotting.routes import plot_routes

            va = sorted(world.V_a)
            if args.plot:
                bar.stage(f"drawing {args.plot}")
                with atomic_path(args.plot, flag="--plot") as tmp:
                    plot_routes(search_map, result, tmp, accessible=va, zoom=zoom)
            if robot_plot:
                bar.stage(f"drawing {robot_plot[1]}")
                with atomic_path(robot_plot[1], flag="--plot-robot") as tmp:
                    plot_routes(search_map, result, tmp, robot=robot_plot[0], accessible=va,
                                zoom=zoom)
    if args.json:
        print(json.dumps(result.summary(), indent=2))
    else:
        print(format_summary(result))
    return 0


def _run_kernel(args: argparse.Namespace, search_map, params: Params,  # type: ignore
                robot_plot, faults, zoom, said: str | None = None) -> int:
    """``--engine kernel``: the compiled engine on the array world (no networkx graph); its
    pictures are drawn from its positions (a kernel trace: no branch is marked)."""
    from trisearch.kernel import KernelWorld, compile_notice, simulate_kernel

    kworld = KernelWorld.build(search_map, params, robots=args.robots,
                               max_vertices=args.max_vertices)
    if said:  # --engine auto picked the kernel
        print(f"trisearch run: {said}", file=sys.stderr, flush=True)
    notice = compile_notice(faults, args.algorithm)
    if notice:
        print(notice, file=sys.stderr, flush=True)
    result = simulate_kernel(None, kworld=kworld, algorithm=args.algorithm,
                             robots=args.robots, situation=args.situation, seed=args.seed,
                             max_loops=args.max_loops, faults=faults)
    if args.trace:
        from trisearch.kernel.trace import write_kernel_trace

        write_kernel_trace(result, args.trace)
    if args.plot or robot_plot:
        with _drawing(args, robot_plot) as bar:
            bar.stage("loading matplotlib")
            from trisearch.kernel.trace import kernel_trace_lines
            from trisearch.plotting.movie import movie_from_trace
            from trisearch.plotting.routes import plot_movie_routes

            va = sorted(kworld.vertex(v) for v in range(kworld.n))
            movie = movie_from_trace(kernel_trace_lines(result), search_map, accessible=va)
            pictures = [(args.plot, None, "--plot")]
            if robot_plot:
                pictures.append((robot_plot[1], robot_plot[0], "--plot-robot"))
            for path, robot, flag in pictures:
                if path:
                    bar.stage(f"drawing {path}")
                    with atomic_path(path, flag=flag) as tmp:
                        plot_movie_routes(search_map, movie, tmp, robot=robot, zoom=zoom)
    if args.json:
        print(json.dumps(result.summary(), indent=2))
    else:
        print(format_summary(result))  # type: ignore[arg-type]
    return 0


def _drawing(args: argparse.Namespace, robot_plot: object) -> Progress:
    """A bar over the pictures' stages (matplotlib's import and each picture: seconds)."""
    return Progress(show_progress(args), desc="run: pictures",
                    total=1 + bool(args.plot) + bool(robot_plot), unit="stage")


def _accessibility(search_map, params, args):  # type: ignore[no-untyped-def]
    from trisearch.accessibility import accessibility

    return accessibility(search_map, params, max_vertices=args.max_vertices)
