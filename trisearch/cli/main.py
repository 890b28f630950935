"""The ``trisearch`` console script.

Exit status: 0 success (``check``: every assumption holds), 1 an assumption is violated or a
property fails, 2 bad input or usage (one line on stderr, never a traceback).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from trisearch import __version__
from trisearch.errors import InputError

__all__ = ["main", "build_parser", "short_usage", "usage_hint"]

#: Subcommand modules, each with ``register(subparsers)`` setting ``func`` on its parser.
SUBCOMMANDS = ("check", "run", "replay", "verify", "markov", "compare", "paper", "report",
               "params", "deviations", "init-tests", "smc")

EPILOG = """\
examples:
  trisearch check --builtin paper-fig1          do the paper's assumptions hold on this map?
  trisearch check my_building.yaml --plot v.png  a ROS map; violations drawn on a picture
  trisearch run --builtin paper-fig1 --robots 3 --plot routes.png
                                                run S3 and draw the routes (like Figure 6)
  trisearch replay trace.jsonl                  re-run a trace (or a counterexample directory)
  trisearch compare --builtin paper-fig1 --robots 1-3 --runs 5 --jobs 2
                                                the paper's comparison (Figures 7-9)
  trisearch report --builtin paper-fig1 --out r/   an HTML page: map, coverage, correctness
  trisearch params                              the parameters, their defaults and sources
  trisearch init-tests my_tests                 the pytest plugin's example test file

exit status: 0 ok, 1 an assumption violated, 2 bad input or usage
"""


class _Parser(argparse.ArgumentParser):
    """Every parser of the console script: no abbreviated options (``--start`` never means
    ``--starts``), and a usage error is one line naming the option and the fix, then
    ``see PROG --help`` (exit 2)."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]

    def error(self, message: str) -> None:  # type: ignore[override]
        print(f"{self.prog}: error: {message}{usage_hint(self, message)}; see {self.prog} "
              f"--help", file=sys.stderr)
        raise SystemExit(2)


def usage_hint(parser: argparse.ArgumentParser, message: str) -> str:
    """The fix for a usage error, or "": how to pass a negative value, the option meant."""
    import difflib
    import re

    missing = re.match(r"argument (--[\w-]+)(?:/[\w-]+)*: expected one argument", message)
    if missing:
        flag = missing.group(1)
        example = "-6.3,-9.5" if flag in ("--start", "--target") else "-1"
        return (f" (a value beginning with '-' is written {flag}={example}, with '=')")
    unknown = re.match(r"unrecognized arguments: (\S+)", message)
    if unknown:
        flags = [s for a in parser._actions for s in a.option_strings
                 if a.help != argparse.SUPPRESS]
        close = difflib.get_close_matches(unknown.group(1).split("=")[0], flags, n=1)
        if close:
            return f" (did you mean {close[0]}?)"
    return ""


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argument parser with every available subcommand (or only the subcommand ``only``:
    ``trisearch check MAP`` then does not import the engines the other commands load)."""
    parser = _Parser(
        prog="trisearch",
        description="Yang's distributed multi-robot search (S3) on the triangular grid: "
        "check a map against the paper's assumptions, run the search, verify the claims.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"trisearch {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in SUBCOMMANDS if only is None else (only,):
        try:
            module = importlib.import_module(f"trisearch.cli.{name.replace('-', '_')}")
        except ModuleNotFoundError as exc:
            if exc.name == f"trisearch.cli.{name.replace('-', '_')}":
                continue  # subcommand not built yet
            raise
        module.register(sub)
    return parser


def short_usage(parser: argparse.ArgumentParser) -> str:
    """What a bare ``trisearch`` prints: four lines (the full help is ``--help``)."""
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return "\n".join(["usage: trisearch [-h] [--version] COMMAND ...",
                      f"commands: {', '.join(sub.choices)}",
                      "trisearch COMMAND --help explains one; trisearch --help shows examples",
                      "trisearch: error: no command given"])


def _safe_streams() -> None:
    """Let stdout/stderr print anything (a lone surrogate in a name is escaped, not fatal)."""
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            try:
                reconfigure(errors="backslashreplace")
            except (ValueError, OSError):  # pragma: no cover - a closed or odd stream
                pass


def _silence_stdout() -> None:
    """After a broken pipe: point stdout at /dev/null so the interpreter's final flush is quiet."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):  # pragma: no cover
        pass


def _say(message: str) -> None:
    try:
        print(message, file=sys.stderr)
    except (OSError, ValueError):  # pragma: no cover - stderr gone too
        pass


def _parse(parser: argparse.ArgumentParser, argv: list[str] | None) -> argparse.Namespace:
    """Parse; an unknown option is said by the subcommand's parser, which knows the options
    meant (``did you mean --robots?``)."""
    args, extra = parser.parse_known_args(argv)
    if extra:
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        sub.choices.get(getattr(args, "command", None) or "", parser).error(
            f"unrecognized arguments: {' '.join(extra)}")
    return args


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status.

    A closed output pipe (``trisearch ... | head``) ends the command quietly with status 141,
    as a Unix tool killed by SIGPIPE; Ctrl-C ends it with 130; an OS error on a file the
    command was asked to read or write is one line and status 2, like any other bad input, and
    so is a usage error (returned, not raised; ``--help`` and ``--version`` exit 0).
    """
    _safe_streams()
    words = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(words[0] if words and words[0] in SUBCOMMANDS else None)
    try:
        args = _parse(parser, argv)
    except SystemExit as exc:  # a usage error (said in one line): the status, like any error
        if exc.code == 2:
            return 2
        raise  # --help, --version
    args.argv = words
    if not getattr(args, "func", None):
        _say(short_usage(parser))
        return 2
    try:
        status = int(args.func(args) or 0)
        sys.stdout.flush()
        return status
    except BrokenPipeError:
        _silence_stdout()
        return 141
    except InputError as exc:
        _say(f"trisearch {args.command}: error: {' '.join(str(exc).splitlines())}")
        return 2
    except OSError as exc:
        from trisearch.io import bounded, describe_os_error

        where = f"{bounded(exc.filename, 200)}: " if getattr(exc, "filename", None) else ""
        _say(f"trisearch {args.command}: error: {where}{describe_os_error(exc)}")
        return 2
    except KeyboardInterrupt:
        _say("trisearch: interrupted")
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
