"""``trisearch verify``: properties on your map, or the repository's property suites."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from trisearch.cli.common import add_map_arguments, add_param_arguments, params_from_args
from trisearch.cli.fault_args import add_fault_arguments, faults_from_args
from trisearch.cli.options import (
    add_algorithms,
    add_engine,
    add_json,
    add_out,
    add_robots,
    add_runs,
    add_seed,
    add_situations,
    add_start_target_arguments,
    contiguous,
)
from trisearch.cli.progress import add_quiet_argument
from trisearch.errors import InputError
from trisearch.verdict import Verdict, clip

if TYPE_CHECKING:
    from trisearch.verify.onmap import MapVerification, PropertyResult

__all__ = ["format_verification", "register", "run"]

#: Per-test time limit (s) of the thorough profile (pytest-timeout; CI's default is 300 s).
THOROUGH_TIMEOUT = 3600

DESCRIPTION = """\
With a map (MAP or --builtin NAME): run hypothesis-driven properties on that map, from the
installed package. Each example is one search with random admissible starts (Ass. 2.2: distinct
accessible vertices near one corner; or the map's own starts), targets (the map's, or random
detectable ones), robot count, algorithm, situation and seed. Checked on every example:
completeness (Theorem 3.1), discrete and continuous-time collision-freedom, absorption within
the loop bound. hypothesis.target() pushes towards the smallest separation, the longest stall
and the longest search; the worst cases are written under --out with their replay command. A
failure is shrunk and written as a counterexample directory that `trisearch replay DIR`
reproduces.

Without a map: run the repository's property suites (./properties, a checkout is needed) and
write a JSON record of every test (spec ids, outcome, examples, counterexamples). The record
goes to --record FILE (default verify-out/verification.json, so the committed
reports/verification.json changes only when asked: --record reports/verification.json).

Every property ends in one verdict: holds; fails (a run broke it on a map that meets its
assumptions: a counterexample directory, replayable); not promised (the map breaks an
assumption Theorem 3.1 needs for it, named with measured and required values; no
counterexample); inconclusive (a run was cut by the loop cap, --max-loops, below the theorem's
bound: the cap, the bound, how far it got and the cap to try next are printed).

exit status (with a map): 0 every property holds or is not promised, 1 a property fails (with
--strict also: not promised), 2 bad input or usage, 3 inconclusive (raise --max-loops)
exit status (suites): 0 every test passes, 1 a test fails, 2 bad input or usage
"""

EPILOG = """\
examples:
  trisearch verify --builtin paper-fig1 --robots 1-4 --runs 50
  trisearch verify my_floor.geojson --robots 5 --starts map --algorithms s3 --json
  trisearch verify my_floor.geojson --robots 2-4 --algorithms s3 --fail 0@10:vanish
  trisearch verify --profile thorough --record reports/verification.json
"""


def register(sub: argparse._SubParsersAction) -> None:
    from trisearch.algorithm import VARIANTS

    p = sub.add_parser("verify", help="verify properties on a map, or run the property suites",
                       description=DESCRIPTION, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_map_arguments(p)
    g = p.add_argument_group("on a map")
    add_start_target_arguments(g)
    add_robots(g, default="1-4", many=True, command="verify",
               help="robot counts to draw from, N or A-B (default 1-4: small teams, small "
               "counterexamples)")
    add_algorithms(g, default="s1,s2,s3", many=True, command="verify",
                   choices=sorted(VARIANTS),
                   every=sorted(v for v in VARIANTS if v != "s3-unordered"),
                   help="comma-separated algorithms (default s1,s2,s3; 'all': every variant "
                   "but the deliberately broken s3-unordered)")
    add_situations(g, default="1,2", many=True, command="verify",
                   help="1, 2 or 1,2 for both (default: both stop rules are claims to verify); "
                   "'both' is the old spelling of 1,2")
    g.add_argument("--starts", default="auto", choices=("auto", "map", "random"),
                   help="auto (default): the map's starts (or --start's) if there are enough, "
                   "else random admissible ones near a corner")
    g.add_argument("--targets", default="auto", choices=("auto", "map", "random"),
                   help="auto (default): the map's targets (or --target's) if any, else 1-3 "
                   "random")
    add_runs(g, default=50, old=("--examples",),
             help="examples (seeded runs) to try (default 50; --examples is the old name); "
             "hypothesis may stop early when it has tried every distinct case")
    add_seed(g, help="seed of the search: the same seed gives the same examples (0)")
    add_engine(g, default=None,
               help="engine that runs the examples (default $TRISEARCH_ENGINE or "
               "reference); replays always use the reference engine")
    add_out(g, default=Path("verify-out"),
            help="where counterexamples and worst cases go (default verify-out; created with "
            "its parents; it holds the last run's findings and a ledger of them, "
            ".trisearch-files; a directory holding other files is refused)",
            force_help="write into an --out holding files trisearch did not write: only "
            "trisearch's own files are replaced; the others are never touched (a run "
            "that would write over one is refused)")
    add_json(g, help="print the findings as JSON")
    add_quiet_argument(g, help="no progress lines on stderr")
    g.add_argument("--fail-drawn", choices=("stay", "vanish"), default=None, metavar="MODE",
                   help="in every example one robot, drawn by hypothesis, fails at a drawn "
                   "loop in MODE (stay or vanish): the search looks for the failure that "
                   "breaks a property")
    g.add_argument("--max-loops", type=int, default=None, metavar="N",
                   help="loop cap of every example (default 100 |V_a|, at least 1000); a run "
                   "cut by it below the theorem's bound is inconclusive, never a failure")
    g.add_argument("--extend-cap", type=int, default=0, metavar="K",
                   help="a run cut by the loop cap below the theorem's bound is run again with "
                   "10x the cap (at most the bound), up to K times, before it is judged "
                   "(default 0: it is inconclusive)")
    g.add_argument("--component", type=int, default=None, metavar="N",
                   help="on a map without starts, search accessible component N (1 = the "
                   "largest, the default; the report lists them)")
    g.add_argument("--strict", action="store_true",
                   help="a property that is not promised on this map (it breaks an "
                   "assumption) counts as a failure: exit 1")
    add_param_arguments(p)
    add_fault_arguments(p)
    s = p.add_argument_group("the repository's suites (no map)")
    s.add_argument("--profile", choices=["ci", "thorough"], default="ci",
                   help="hypothesis profile (default ci)")
    s.add_argument("--suite", type=Path, default=Path("properties"), metavar="DIR",
                   help="the property suite directory (default ./properties)")
    s.add_argument("--record", "--json-out", dest="record", type=Path,
                   default=Path("verify-out/verification.json"), metavar="FILE",
                   help="where to write the record (default verify-out/verification.json)")
    s.add_argument("-k", metavar="EXPR", help="only tests matching EXPR (as pytest -k)")
    p.set_defaults(func=run)


def _on_map(args: argparse.Namespace) -> int:
    from hypothesis.errors import InvalidArgument

    from trisearch.cli.common import map_from_args, starts_targets_from_args
    from trisearch.strategies import MapSpace
    from trisearch.verify.onmap import verify_map

    robots = contiguous(args.robots, "--robots")
    algorithms, situations = tuple(args.algorithms), tuple(args.situation)
    if args.max_loops is not None and args.max_loops < 1:
        raise InputError(f"--max-loops must be >= 1, got {args.max_loops}")
    if not 0 <= args.extend_cap <= 6:
        raise InputError(f"--extend-cap must be in 0..6 (each step is 10x the loops), got "
                         f"{args.extend_cap}")
    faults = faults_from_args(args)
    from trisearch.verify.output import prepare

    prepare(args.out, force=args.force)  # before any work
    from trisearch.maps.model import snap_starts, snap_text

    params = params_from_args(args)
    given = starts_targets_from_args(args, map_from_args(args), params)
    search_map, dists = snap_starts(given, params.a)  # the map's starts, as --start's
    snap_note = snap_text(given, search_map, dists)
    if snap_note and not args.quiet:
        print(f"trisearch verify: {snap_note}", file=sys.stderr)
    space = MapSpace.of(search_map, params, max_vertices=args.max_vertices)
    if args.component is not None:
        from trisearch.accessibility import pick_component

        if space.search_map.starts:
            raise InputError(f"--component {args.component}: the map has starts, and V_a is "
                             f"their component; --component is for maps without starts")
        space = MapSpace(space.search_map, space.params, pick_component(space.acc,
                                                                        args.component))
    tty = sys.stderr.isatty()

    def progress(line: str) -> None:
        if args.quiet:
            return
        if tty:
            print("\r\033[K" + clip(line, 150), end="", file=sys.stderr, flush=True)
        else:
            print(clip(line, 300), file=sys.stderr, flush=True)

    try:
        found = verify_map(space, robots=robots, algorithms=algorithms, situations=situations,
                           starts=args.starts, targets=args.targets, examples=args.runs,
                           seed=args.seed, out=args.out, engine=args.engine,
                           progress=progress, faults=faults, drawn_failure=args.fail_drawn,
                           max_loops=args.max_loops, force=args.force,
                           extend_cap=args.extend_cap)
    except InvalidArgument as exc:
        raise InputError(str(exc)) from None
    if tty and not args.quiet:
        print("\r\033[K", end="", file=sys.stderr)
    if args.json:
        doc = found.to_dict()
        if snap_note:
            doc["starts_snapped"] = snap_note
        print(json.dumps(doc, indent=2))
    else:
        if snap_note:
            print(snap_note)
        print(format_verification(found, strict=args.strict, asked=args.runs))
    return found.exit_status(strict=args.strict)


#: Width of the wrapped lines of the human report.
WIDTH = 100


def _wrapped(text: str, indent: int) -> list[str]:
    """``text`` wrapped at spaces (never inside a number) to :data:`WIDTH`."""
    import textwrap

    return textwrap.wrap(text, WIDTH, initial_indent=" " * indent,
                         subsequent_indent=" " * (indent + 2), break_long_words=False,
                         break_on_hyphens=False)


def _property_lines(p: PropertyResult) -> list[str]:
    """One property: its verdict and, unless it holds, why (wrapped, never cut)."""
    v = p.verdict
    if v is Verdict.HOLDS:
        return [f"  {v.label:<13} {p.name:<26} {p.examples} example(s)"]
    lines = [f"  {v.label:<13} {p.name:<26} in {p.count} of {p.examples} example(s)"]
    shown = p.shown
    if v is Verdict.FAILS:
        more = len(shown.messages) - 1
        lines += _wrapped(shown.messages[0] + (f" (and {more} more: --json has all)" if more
                                               else ""), 16)
        lines.append(f"                counterexample: {p.counterexample}  (trisearch replay "
                     f"{p.counterexample})" if p.counterexample else
                     "                (no counterexample kept: another property's was)")
    elif v is Verdict.NOT_PROMISED:
        lines += _wrapped("not promised: " + shown.reason() + "; no counterexample (Theorem "
                          "3.1 promises nothing here)", 16)
        lines += _wrapped("what the run shows: " + "; ".join(shown.messages), 16)
    else:
        lines += _wrapped(shown.reason(), 16)
    return lines


def format_verification(found: MapVerification, *, strict: bool = False,
                        asked: int | None = None) -> str:
    """The human report: one verdict per property (:mod:`trisearch.verdict`) with its reason,
    the worst cases with replay commands, and the overall verdict with its exit status;
    ``asked`` (``--runs``) is said beside the examples run when they differ."""
    lines = [f"map {found.map_name}: {found.examples} example(s)" + _asked(found, asked)]
    if found.components_note:
        lines += _wrapped(found.components_note, 2)
    if found.faults:
        lines.append(f"faults in every example: {found.faults} (completeness is claimed while "
                     f"at least one robot works)")
    for p in found.properties.values():
        lines += _property_lines(p)
    lines.append(f"loop cap {found.max_loops_cap} (--max-loops); the theorem's bound on loops "
                 f"to absorption {found.bound}"
                 + (f"; the cap was raised (--extend-cap) in {found.raised} example(s)"
                    if found.raised else ""))
    for w in found.worst.values():
        unit = " m" if w.metric == "separation" else " loops"
        lines.append(f"  worst {w.label}: {w.value:g}{unit} ({w.case.describe()})")
        if w.directory:
            lines.append(f"         trisearch replay {w.directory}")
    code = found.exit_status(strict=strict)
    lines.append(f"verdict: {found.verdict.value} (exit {code}"
                 + ("; --strict counts not promised as a failure" if strict and
                    found.verdict is Verdict.NOT_PROMISED else "") + ")")
    return "\n".join(lines)


def _asked(found: MapVerification, asked: int | None) -> str:
    """Why the examples run differ from --runs: hypothesis stops at the first failure, adds
    examples while it steers towards the worst cases, and stops when no new case is left."""
    if asked is None or asked == found.examples:
        return ""
    if any(p.failures for p in found.properties.values()):
        why = "the search stops at the first failure, then shrinks it"
    elif found.examples > asked:
        why = "hypothesis's targeting phase adds examples towards the worst cases"
    else:
        why = "hypothesis found no more distinct cases to try"
    return f" (--runs {asked}: {why})"


def _suites(args: argparse.Namespace) -> int:
    import pytest

    suite = args.suite.resolve()
    if not suite.is_dir():
        raise InputError(f"--suite {args.suite}: no such directory (run from the repository, "
                         f"or give a map: trisearch verify MAP)")
    from trisearch.io import check_output_file

    if not args.record.parent.exists():
        args.record.parent.mkdir(parents=True, exist_ok=True)
    check_output_file(args.record, "--record")
    settings = {"TRISEARCH_VERIFY_JSON": str(args.record.resolve()),
                "HYPOTHESIS_PROFILE": args.profile, "TRISEARCH_KEEP_COUNTEREXAMPLES": "1",
                "TRISEARCH_VERIFY_COMMAND": " ".join(["trisearch", "verify", *sys.argv[2:]])}
    slow = "; this takes many minutes, each test is listed as it ends" \
        if args.profile == "thorough" else ""
    print(f"trisearch verify: running the property suites in {args.suite} (profile "
          f"{args.profile}{slow}) ...", file=sys.stderr, flush=True)
    verbosity = "-v" if args.profile == "thorough" else "-q"
    argv = [str(suite), "-p", "trisearch.verify.pytest_plugin", verbosity,
            f"--hypothesis-profile={args.profile}", "-p", "no:cacheprovider",
            f"--rootdir={suite.parent}"]
    if args.profile == "thorough":  # 30-50x the examples: the per-test limit of CI (300 s)
        argv.append(f"--timeout={THOROUGH_TIMEOUT}")  # would cut a long property, not a hang
    if args.k:
        argv += ["-k", args.k]
    saved = {k: os.environ.get(k) for k in settings}
    os.environ.update(settings)
    try:
        code = pytest.main(argv)
    finally:  # the caller's environment as it was (verify may run inside another session)
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    print(f"verification record written to {args.record}")
    return 0 if code == 0 else 1 if code == 1 else 2


def run(args: argparse.Namespace) -> int:
    if args.map or args.builtin:
        return _on_map(args)
    return _suites(args)
