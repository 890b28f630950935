"""Live progress on stderr, one helper for every subcommand.

A command that can run more than a few seconds shows a tqdm bar on stderr while it works.  The
bar is shown only when stderr is a terminal and ``--quiet`` is not given, so ``--json`` output
on stdout, a pipe or a log file never sees it.  Every subcommand takes ``--quiet`` (``compare``
and ``paper`` also keep their old spelling ``--no-progress``, hidden).  The core never imports
this module: it takes a plain callback (``on_check``, ``on_progress``) that a bar is passed as.

>>> import argparse
>>> p = argparse.ArgumentParser()
>>> add_quiet_argument(p, old_spelling=True)
>>> show_progress(p.parse_args(["--no-progress"]))
False
"""

from __future__ import annotations

import argparse
import sys
from types import TracebackType
from typing import Any

__all__ = ["QUIET_HELP", "Progress", "add_quiet_argument", "show_progress"]

QUIET_HELP = "no progress on stderr (shown only when stderr is a terminal)"


def add_quiet_argument(parser: argparse.ArgumentParser, *, old_spelling: bool = False,
                       help: str = QUIET_HELP) -> None:
    """Add ``--quiet`` (and, with ``old_spelling``, a hidden ``--no-progress`` alias)."""
    parser.add_argument("--quiet", action="store_true", help=help)
    if old_spelling:
        parser.add_argument("--no-progress", dest="quiet", action="store_true",
                            help=argparse.SUPPRESS)


def _stderr_is_terminal() -> bool:
    try:
        return bool(sys.stderr.isatty())
    except (AttributeError, ValueError, OSError):  # closed or replaced stream
        return False


def show_progress(args: argparse.Namespace) -> bool:
    """Whether to draw progress: not ``--quiet`` and stderr is a terminal."""
    return not getattr(args, "quiet", False) and _stderr_is_terminal()


class Progress:
    """A progress bar on stderr, or nothing at all when not ``enabled``.

    Call it as a callback: ``bar(done=None, total=None, text=None)`` sets the count (or adds one
    when ``done`` is None), the total and a short postfix.  A context manager; closing it
    removes the bar from the terminal.
    """

    def __init__(self, enabled: bool, *, desc: str, total: int | None = None,
                 unit: str = "it") -> None:
        self._bar: Any = None
        self._staged = False
        if enabled:
            from tqdm import tqdm

            self._bar = tqdm(total=total, desc=desc, unit=unit, file=sys.stderr,
                             dynamic_ncols=True, leave=False)

    def __call__(self, done: int | None = None, total: int | None = None,
                 text: str | None = None) -> None:
        bar = self._bar
        if bar is None:
            return
        if total is not None and total != bar.total:
            bar.total = total
        if text is not None:
            bar.set_postfix_str(text, refresh=False)
        bar.update(1 if done is None else done - bar.n)

    def stage(self, name: str) -> None:
        """A callback for work done stage by stage: counts the stage before, shows ``name``."""
        if self._bar is None:
            return
        if self._staged:
            self._bar.update(1)
        self._staged = True
        self._bar.set_postfix_str(name)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()
