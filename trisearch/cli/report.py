"""``trisearch report``: a coverage and correctness report, one offline HTML page + Markdown."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from trisearch.cli.common import (
    add_map_arguments,
    add_param_arguments,
    add_start_target_arguments,
    map_from_args,
    param_flags,
    params_from_args,
    starts_targets_from_args,
)
from trisearch.cli.options import (
    add_algorithms,
    add_out,
    add_robots,
    add_runs,
    add_situations,
    contiguous,
    int_list,
)
from trisearch.cli.progress import add_quiet_argument, show_progress
from trisearch.errors import InputError
from trisearch.io import check_scale
from trisearch.io.limits import bounded

__all__ = ["register", "run", "parse_float_list"]

DESCRIPTION = """\
Write a report on a map into DIR: index.html (one self-contained page, pictures embedded,
opens offline), report.md (its Markdown twin, pictures in DIR/images/) and report.json.

It shows the map with every violated assumption drawn; coverage (the fraction of A_d within
r_st of a visited vertex, exact, against loops and seconds) for S1-S3 and the robot counts
asked for, with the uncovered regions at chosen moments and at the end; correctness (the
property record of `trisearch verify`, links to counterexamples, the exact Markov chain where
small enough or Monte Carlo means with 95 % CIs, the spec/ traceability table); and the
parameters, code version and commands behind every figure.

A map that fails its assumptions still gets a report, with a warning at the top.
Engine: the report's runs use the reference engine, not the compiled kernel (unlike compare
and paper): it draws from every loop's record (durations for coverage in seconds, branches
for the players), which only the reference keeps, and it makes few runs; the kernel gives the
same runs (properties/test_differential.py).
exit status: 0 report written, 2 bad input or usage (nothing written)
"""

EPILOG = """\
examples:
  trisearch report --builtin paper-fig1 --out reports/paper-fig1
  trisearch report --builtin tb3-sandbox --config examples/tb3_burger.toml --out tb3
  trisearch report floor.geojson --out floor --robots 1-4 --algorithms s3 --runs 20
  python -m trisearch.report.regenerate      (the committed reports in reports/)
"""

DEFAULT_VERIFICATION = Path("reports/verification.json")


def parse_float_list(text: str, flag: str) -> tuple[float, ...]:
    """``"0.1,0.5"`` to a tuple of floats strictly between 0 and 1."""
    try:
        vals = tuple(sorted({float(x) for x in text.split(",") if x.strip()}))
    except ValueError:
        raise InputError(f"{flag} {bounded(text)}: expected fractions like 0.1,0.25,0.5") from None
    if any(not (0 < v < 1) for v in vals):
        raise InputError(f"{flag} {bounded(text)}: fractions must lie strictly between 0 and 1")
    return vals


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("report", help="write a coverage and correctness report (HTML + Markdown)",
                       description=DESCRIPTION, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_map_arguments(p)
    add_start_target_arguments(p)
    add_out(p, default=None, required=True,
            help="directory to write (created, with its parents; an earlier report there is "
            "replaced; a directory holding other files is refused)",
            force_help="write into an --out holding other files: only the report's own "
            "files are replaced, nothing else is touched (a foreign index.html, report.md, "
            "report.json or file under images/, players/, verify/ is refused first)")
    add_robots(p, default="1,3", many=True, command="report",
               help="robot counts, e.g. 1,3 or 1-4 (default 1,3: one robot and a team, "
               "a page in minutes)")
    add_algorithms(p, default="s1,s2,s3", many=True, command="report",
                   choices=("s1", "s2", "s3"),
                   help="algorithms among s1,s2,s3 (default all three)")
    add_runs(p, default=5, old=("--seeds",),
             help="runs per algorithm and robot count, seeds 0..N-1 (default 5; --seeds is "
             "the old name)")
    add_situations(p, default=2, many=False, command="report",
                   help="1: stop when every target is found (eq. (2)); 2 (default): stop "
                   "when the explored map is complete (eq. (3)), so coverage reaches its end")
    p.add_argument("--moments", default="0.1,0.25,0.5", metavar="LIST",
                   help="fractions of each run at which the uncovered region is drawn "
                   "(default 0.1,0.25,0.5; the end is always drawn)")
    p.add_argument("--checkpoints", type=int, default=60, metavar="N",
                   help="exact coverage evaluations per run for the curves (default 60)")
    p.add_argument("--max-loops", type=int, default=None, metavar="N",
                   help="loop cap per run (default 100 |V_a|, at least 1000)")
    p.add_argument("--verification", type=Path, metavar="FILE",
                   help="a verification to show instead of verifying MAP: the output of "
                   "`trisearch verify MAP --json`, or the suites' record of `trisearch verify "
                   "--record FILE`")
    p.add_argument("--verify-examples", type=int, default=10, metavar="N",
                   help="without --verification: verify MAP with N examples (a bounded "
                   "`trisearch verify MAP`, default 10; its verdicts, counterexamples under "
                   "DIR/verify/); 0: no verification (then "
                   f"{DEFAULT_VERIFICATION} if it exists)")
    p.add_argument("--verify-robots", default=None, metavar="N|A-B", type=int_list,
                   help="robot counts of that verification (default 1 to the largest of "
                   "--robots, at most 4)")
    p.add_argument("--verify-seed", type=int, default=0, metavar="N",
                   help="seed of that verification (default 0)")
    p.add_argument("--spec", type=Path, metavar="DIR",
                   help="the spec/ directory for the traceability table (default ./spec, "
                   "else the checkout holding this package)")
    p.add_argument("--markov-max-states", type=int, default=20_000, metavar="N",
                   help="largest exact Markov chain to build per configuration (20000)")
    p.add_argument("--markov-max-seconds", type=float, default=3.0, metavar="S",
                   help="time limit for building each exact chain (3 s)")
    add_quiet_argument(p)
    add_param_arguments(p)
    p.set_defaults(func=run)


def _map_args(args: argparse.Namespace) -> list[str]:
    return ["--builtin", args.builtin] if args.builtin else [str(args.map)]


def default_spec_dir() -> Path | None:
    """``./spec`` if present, else ``spec/`` of the checkout this package was imported from,
    else the copy an installed package ships (:func:`installed_spec_dir`)."""
    here = Path("spec")
    if here.is_dir():
        return here
    import trisearch

    up = Path(trisearch.__file__).resolve().parent.parent / "spec"
    return up if up.is_dir() else installed_spec_dir(Path(trisearch.__file__))


def installed_spec_dir(package_init: Path) -> Path | None:
    """``<prefix>/share/trisearch/spec`` of an installed package (pyproject's data-files):
    the prefix of the install holding ``package_init`` (``<prefix>/lib/pythonX.Y/site-packages/
    trisearch/__init__.py``), else this interpreter's data path."""
    import sysconfig

    tail = Path("share") / "trisearch" / "spec"
    candidates = [p / tail for p in Path(package_init).resolve().parents[3:5]]
    candidates.append(Path(sysconfig.get_paths()["data"]) / tail)
    return next((c for c in candidates if c.is_dir() and any(c.glob("*.toml"))), None)


def run(args: argparse.Namespace, *, command: str | None = None) -> int:
    from trisearch.report.build import ReportOptions, _prepare_out, build_report

    # Before any work is done: an --out holding other files is refused, and with --force
    # one holding a foreign file the report writes (report.md, ...) is refused too.
    _prepare_out(args.out, getattr(args, "force", False))
    search_map = map_from_args(args)
    params = params_from_args(args)
    search_map = starts_targets_from_args(args, search_map, params)
    from trisearch.maps.model import snap_starts, snap_text

    snapped, dists = snap_starts(search_map, params.a)  # the map's starts, as --start's
    if snap_text(search_map, snapped, dists) and show_progress(args):
        print(f"trisearch report: {snap_text(search_map, snapped, dists)}", file=sys.stderr)
    search_map = snapped
    if args.situation == 1 and not search_map.targets:
        raise InputError(f"{search_map.source or search_map.name}: situation I needs targets, and "
                         f"the map has none: give --target X,Y (repeatable) or use --situation 2")
    check_scale(search_map, params)
    verification = args.verification
    if verification is None and args.verify_examples == 0 and DEFAULT_VERIFICATION.is_file():
        verification = DEFAULT_VERIFICATION
    spec_dir = args.spec if args.spec is not None else default_spec_dir()
    if args.spec is not None and not args.spec.is_dir():
        raise InputError(f"--spec {args.spec}: no such directory")
    if command is None:
        command = "trisearch report " + " ".join(shlex.quote(a) for a in sys.argv[2:]) \
            if len(sys.argv) > 1 and sys.argv[1] == "report" else _rebuild_command(args)
    opts = ReportOptions(
        robots=tuple(args.robots), algorithms=tuple(args.algorithms), seeds=args.runs,
        situation=args.situation,
        moments=parse_float_list(args.moments, "--moments"), checkpoints=args.checkpoints,
        verification=verification, spec_dir=spec_dir,
        markov_max_states=args.markov_max_states, markov_max_seconds=args.markov_max_seconds,
        max_vertices=args.max_vertices, max_loops=args.max_loops, progress=show_progress(args),
        verify_examples=args.verify_examples, verify_seed=args.verify_seed,
        verify_robots=_verify_robots(args.verify_robots),
        command=command, map_args=_map_args(args), param_args=param_flags(args))
    summary = build_report(search_map, params, args.out, opts, force=getattr(args, "force", False))
    ok = summary["assumptions_hold"]
    print(f"report on {search_map.name} written to {args.out}/index.html (and report.md) in "
          f"{summary['seconds']:.1f} s" + ("" if ok else "; the map FAILS some assumptions"))
    return 0


def _verify_robots(values: tuple[int, ...] | None) -> tuple[int, int] | None:
    return None if values is None else contiguous(values, "--verify-robots")


def _rebuild_command(args: argparse.Namespace) -> str:
    """The command line equivalent to ``args`` (when not run from the console script)."""
    parts = ["trisearch", "report", *_map_args(args), "--out", str(args.out),
             "--robots", ",".join(map(str, args.robots)),
             "--algorithms", ",".join(args.algorithms),
             "--runs", str(args.runs), "--situation", str(args.situation)]
    if args.moments != "0.1,0.25,0.5":
        parts += ["--moments", args.moments]
    if args.verification is not None:
        parts += ["--verification", str(args.verification)]
    if args.verify_examples != 10:
        parts += ["--verify-examples", str(args.verify_examples)]
    parts += param_flags(args)
    return " ".join(shlex.quote(p) for p in parts)
