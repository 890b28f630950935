"""One parser per shared option: every subcommand adds its options through these helpers.

The same flag means the same thing everywhere.  Where several values make sense (``compare``,
``verify``, ``report``, ``deviations``) ``--robots`` and ``--situation`` take a number, a range
``A-B`` or a list ``1,3,5`` (mixed: ``1,3-5``); where one run is made (``run``, ``markov``)
they take one value and refuse more with one line saying which command takes several.  The
count of seeded runs is ``--runs`` on every command (``verify``'s ``--examples`` and
``report``'s ``--seeds`` are hidden old spellings).  A bad value is refused by the parser, so
the error names the option (``argument --robots: ...``) and exits 2 before any work.

>>> import argparse
>>> p = argparse.ArgumentParser(prog="trisearch run")
>>> add_robots(p, default=3, many=False, command="run", help="robots")
>>> p.parse_args(["--robots", "4"]).robots
4
>>> q = argparse.ArgumentParser(prog="trisearch compare")
>>> add_robots(q, default="1-13", many=True, command="compare", help="robot counts")
>>> q.parse_args(["--robots", "1,3-5"]).robots
(1, 3, 4, 5)
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path

from trisearch.cli.common import add_start_target_arguments
from trisearch.cli.fault_args import add_fault_arguments
from trisearch.cli.progress import add_quiet_argument
from trisearch.io.limits import MAX_ROBOTS, bounded

__all__ = ["ENGINES", "add_algorithms", "add_engine", "add_fault_arguments", "add_json",
           "add_out", "add_quiet_argument", "add_robots", "add_runs", "add_seed",
           "add_situations", "add_start_target_arguments", "contiguous", "int_list"]

#: The engines every ``--engine`` offers (the explicit oracle and its compiled form).
ENGINES = ("reference", "kernel")

#: Which command to use for several values of a one-value option.
_SEVERAL = {"robots": "compare", "situation": "compare or verify", "algorithm": "compare"}


def int_list(text: str, *, what: str = "robot counts", lo: int = 1,
             hi: int = MAX_ROBOTS) -> tuple[int, ...]:
    """``"3"``, ``"1-4"``, ``"1,3,5"`` or ``"1,3-5"`` to sorted distinct ints in [lo, hi]
    (ArgumentTypeError naming the bad part otherwise)."""
    out: set[int] = set()
    for part in str(text).split(","):
        part = part.strip()
        first, sep, last = part.partition("-")
        try:
            a = int(first)
            b = int(last) if sep else a
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {what} like 3, 1-4 or 1,3,5, got {bounded(text, 40)}") from None
        if a > b or a < lo or b > hi:
            raise argparse.ArgumentTypeError(
                f"{bounded(part, 40)}: {what} must lie in {lo}..{hi}, smallest first")
        out.update(range(a, b + 1))
    return tuple(sorted(out))


def contiguous(values: Sequence[int], flag: str) -> tuple[int, int]:
    """``(min, max)`` of counts drawn from a range (hypothesis draws every count between);
    a list with a gap is refused (InputError), as drawing would add the missing counts."""
    from trisearch.errors import InputError

    lo, hi = min(values), max(values)
    if len(values) != hi - lo + 1:
        raise InputError(f"{flag} {','.join(map(str, values))}: counts are drawn from a range; "
                         f"give A-B (e.g. {lo}-{hi}) or one count")
    return lo, hi


def _one_or_many(parse: Callable[[str], tuple], *, many: bool, command: str, name: str,
                 flag: str) -> Callable[[str], object]:
    def convert(text: str) -> object:
        values = parse(text)
        if many:
            return values
        if len(values) != 1:
            raise argparse.ArgumentTypeError(
                f"{command} takes one {name}, got {bounded(text, 40)}; use "
                f"{_SEVERAL.get(flag, 'compare')} for several")
        return values[0]

    convert.__name__ = flag  # argparse names the type in "invalid <name> value"
    return convert


def add_robots(parser: argparse.ArgumentParser | argparse._ArgumentGroup, *,
               default: int | str, many: bool, command: str, help: str) -> None:
    """``--robots``: a count (``many=False``) or counts: N, A-B, or a list 1,3,5."""
    parser.add_argument("--robots", default=default, metavar="N|A-B|LIST" if many else "N",
                        type=_one_or_many(int_list, many=many, command=command,
                                          name="robot count", flag="robots"), help=help)


def _situations(text: str) -> tuple[int, ...]:
    if str(text).strip().lower() == "both":  # the old spelling of 1,2
        return (1, 2)
    try:
        return int_list(text, what="situations", lo=1, hi=2)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(f"expected 1, 2 or 1,2, got "
                                         f"{bounded(text, 40)}") from None


def add_situations(parser: argparse.ArgumentParser | argparse._ArgumentGroup, *,
                   default: int | str, many: bool, command: str, help: str,
                   old: Sequence[str] = ()) -> None:
    """``--situation``: 1 (eq. (2), targets known) or 2 (eq. (3)); with ``many`` also 1,2."""
    parser.add_argument("--situation", *old, dest="situation", default=default,
                        metavar="1|2|1,2" if many else "1|2",
                        type=_one_or_many(_situations, many=many, command=command,
                                          name="situation", flag="situation"), help=help)


def add_algorithms(parser: argparse.ArgumentParser | argparse._ArgumentGroup, *,
                   default: str, many: bool, command: str, choices: Sequence[str],
                   every: Sequence[str] | None = None, help: str) -> None:
    """``--algorithms LIST|all`` (``many``) or ``--algorithm NAME``; the other spelling is
    a hidden alias, so ``run --algorithms s2`` and ``compare --algorithm s2`` both work."""
    known = tuple(choices)
    everything = tuple(every if every is not None else known)

    def parse(text: str) -> tuple[str, ...]:
        if str(text).strip().lower() == "all":
            return everything
        names = tuple(dict.fromkeys(t.strip().lower() for t in str(text).split(",")
                                    if t.strip()))
        bad = [n for n in names if n not in known]
        if not names or bad:
            raise argparse.ArgumentTypeError(
                f"unknown {bounded(', '.join(bad), 60) if bad else '(none given)'}; choose from "
                f"{', '.join(known)}" + (" or all" if many else ""))
        return names

    convert = _one_or_many(parse, many=many, command=command, name="algorithm",
                           flag="algorithm")
    main, other = ("--algorithms", "--algorithm") if many else ("--algorithm", "--algorithms")
    dest = main[2:]
    parser.add_argument(main, dest=dest, default=default, type=convert,
                        metavar="LIST" if many else "NAME", help=help)
    parser.add_argument(other, dest=dest, type=convert, default=argparse.SUPPRESS,
                        help=argparse.SUPPRESS)


def _count(lo: int) -> Callable[[str], int]:
    def runs(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got "
                                             f"{bounded(text, 40)}") from None
        if value < lo:
            raise argparse.ArgumentTypeError(f"must be >= {lo}, got {value}")
        return value

    return runs


def add_runs(parser: argparse.ArgumentParser | argparse._ArgumentGroup, *, default: int | None,
             help: str, old: Sequence[str] = (), minimum: int = 1) -> None:
    """``--runs N``: how many seeded runs (examples, seeds 0..N-1); ``old`` spellings are
    hidden aliases."""
    parser.add_argument("--runs", dest="runs", type=_count(minimum), default=default,
                        metavar="N", help=help)
    for flag in old:
        parser.add_argument(flag, dest="runs", type=_count(minimum), default=argparse.SUPPRESS,
                            help=argparse.SUPPRESS)


def add_seed(parser: argparse.ArgumentParser | argparse._ArgumentGroup, *, help: str,
             flag: str = "--seed", default: int = 0) -> None:
    """``--seed N`` (>= 0): the seed of the run, or of the search for examples."""
    parser.add_argument(flag, type=_count(0), default=default, metavar="N", help=help)


def add_engine(parser: argparse.ArgumentParser | argparse._ArgumentGroup, *,
               default: str | None, help: str, auto: bool = False) -> None:
    """``--engine reference|kernel`` (:data:`ENGINES`; with ``auto``, also ``auto``: chosen
    by the map's size, :mod:`trisearch.cli.engine_choice`)."""
    choices = ("auto", *ENGINES) if auto else ENGINES
    parser.add_argument("--engine", choices=choices, default=default, help=help)


def add_out(parser: argparse.ArgumentParser | argparse._ArgumentGroup, *,
            default: Path | None, help: str, required: bool = False, metavar: str = "DIR",
            force_help: str | None = None) -> None:
    """``--out DIR`` (created with its parents) and ``--force``."""
    parser.add_argument("--out", type=Path, default=default, required=required,
                        metavar=metavar, help=help)
    if force_help is not None:
        parser.add_argument("--force", action="store_true", help=force_help)


def add_json(parser: argparse.ArgumentParser | argparse._ArgumentGroup, *,
             help: str = "print the result as JSON on stdout") -> None:
    """``--json``."""
    parser.add_argument("--json", action="store_true", help=help)
