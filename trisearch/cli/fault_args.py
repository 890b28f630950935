"""The fault options shared by ``run``, ``verify`` and ``compare`` (trisearch.algorithm.faults)."""

from __future__ import annotations

import argparse
import math

from trisearch.algorithm.faults import FAIL_MODES, Faults, parse_failure

__all__ = ["add_fault_arguments", "faults_from_args", "format_faults"]

FAULTS_HELP = ("A failed robot no longer senses, communicates, detects or moves; in mode 'stay' "
               "it remains a static obstacle that others sense, in mode 'vanish' it is gone. "
               "Lost messages: each position, map or choice message between two robots is "
               "lost with probability P in every loop; broadcasts (targets, stop signal) are "
               "reliable. Faults are drawn from the run's seed; both engines (reference, kernel) "
               "simulate them alike.")


def _probability(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a probability in [0, 1], got "
                                         f"{text[:40]!r}") from None
    if not math.isfinite(v) or not 0.0 <= v <= 1.0:
        raise argparse.ArgumentTypeError(f"expected a probability in [0, 1], got {text[:40]!r}")
    return v


def add_fault_arguments(parser: argparse.ArgumentParser, *, drawn: bool = True) -> None:
    """``--fail ROBOT@LOOP[:MODE]`` (repeatable), ``--fail-mode``, and unless ``drawn`` is
    False (the exact chain) ``--fail-rate``, ``--message-loss``."""
    g = parser.add_argument_group("faults (none by default: the paper's model)", FAULTS_HELP)
    g.add_argument("--fail", action="append", default=[], metavar="ROBOT@LOOP[:MODE]",
                   help="robot ROBOT (from 0) fails at the start of loop LOOP, e.g. 1@20 or "
                   "1@20:vanish (repeatable)")
    g.add_argument("--fail-mode", choices=FAIL_MODES, default="stay",
                   help="mode of a --fail without one, and of --fail-rate failures "
                   "(default stay)")
    if not drawn:
        return
    g.add_argument("--fail-rate", type=_probability, default=0.0, metavar="P",
                   help="every working robot fails with probability P in each loop (0)")
    g.add_argument("--message-loss", type=_probability, default=0.0, metavar="P",
                   help="each ad-hoc message is lost with probability P (0)")


def faults_from_args(args: argparse.Namespace, robots: int | None = None) -> Faults:
    """The :class:`Faults` the options give (``robots``: check the failed robots exist)."""
    failures = tuple(parse_failure(text, mode=args.fail_mode) for text in args.fail)
    faults = Faults(failures, getattr(args, "fail_rate", 0.0), args.fail_mode,
                    getattr(args, "message_loss", 0.0))
    if robots is not None:
        faults.check_robots(robots)
    return faults


def format_faults(report: dict | None) -> str | None:
    """One human line on a run's faults (the summary's ``faults`` member), or None."""
    if not report:
        return None
    failed = ", ".join(f"robot {i} at loop {k} ({'stays' if mode == 'stay' else 'vanishes'})"
                       for i, k, mode in report["failed"]) or "none"
    return (f"faults: failed {failed}; {report['working_at_end']} robot(s) working at the end; "
            f"{report['messages_lost']} message(s) lost")
