"""One verdict vocabulary for every place that judges a property: ``verify MAP``, the pytest
plugin, ``report`` and their JSON.

A property checked on runs on a map ends in one of four verdicts:

==================  ===========================================================  =========
verdict             meaning                                                      exit code
==================  ===========================================================  =========
``holds``           it held on every example                                     0
``not promised``    a run broke it, but the map (with its parameters and           0
                    starts) breaks an assumption Theorem 3.1 needs for it:
                    nothing was promised; each broken check is named with its
                    measured and required values (no counterexample is written)
``inconclusive``    a run was cut by a loop cap below the theorem's bound before   3
                    it could show the property (the cap, the bound, how far the
                    run got and the option that goes further are given)
``fails``           a run broke it on a map that meets its assumptions: a          1
                    counterexample (a replayable directory)
==================  ===========================================================  =========

Bad input or usage exits with 2 (:data:`EXIT_BAD_INPUT`).  ``strict`` turns *not promised*
into a failure (exit 1).  The verdict of several properties (or examples) is the worst one, in
the order holds < not promised < inconclusive < fails.

>>> worst([Verdict.HOLDS, Verdict.NOT_PROMISED]).value
'not promised'
>>> exit_code([Verdict.HOLDS, Verdict.INCONCLUSIVE]), exit_code([Verdict.NOT_PROMISED],
...                                                              strict=True)
(3, 1)
>>> clip("coverage fails at (3.873, 7.77)", 30)
'coverage fails at (3.873 …'

This module is low in the house: it imports nothing of trisearch.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

__all__ = ["EXIT_BAD_INPUT", "EXIT_CODES", "EXIT_STATUS_TEXT", "Broken", "Cut", "Outcome",
           "Tally", "Verdict", "VerdictWarning", "clip", "exit_code", "judge", "worst"]


class VerdictWarning(UserWarning):
    """Issued (by the pytest plugin's judge) for a property that is *not promised* or
    *inconclusive* on a run: not a failure, and not silently a pass either."""


class Verdict(str, Enum):
    """The four verdicts (the value is the word printed and stored in JSON)."""

    HOLDS = "holds"
    NOT_PROMISED = "not promised"
    INCONCLUSIVE = "inconclusive"
    FAILS = "fails"

    @property
    def label(self) -> str:
        """How a verdict is printed in a table: ``holds`` quietly, the others in capitals."""
        return self.value if self is Verdict.HOLDS else self.value.upper()


#: Severity order of :func:`worst`.
_ORDER = (Verdict.HOLDS, Verdict.NOT_PROMISED, Verdict.INCONCLUSIVE, Verdict.FAILS)

#: The exit status of each verdict (without ``strict``).
EXIT_CODES = {Verdict.HOLDS: 0, Verdict.NOT_PROMISED: 0, Verdict.FAILS: 1,
              Verdict.INCONCLUSIVE: 3}

#: Bad input or usage.
EXIT_BAD_INPUT = 2

#: The exit statuses in words, for --help texts and the README.
EXIT_STATUS_TEXT = ("exit status: 0 every property holds or is not promised on this map (it "
                    "breaks an assumption the property needs), 1 a property fails (with "
                    "--strict also: not promised), 2 bad input or usage, 3 inconclusive (a "
                    "run was cut by a loop cap below the theorem's bound; raise --max-loops)")


def worst(verdicts: Iterable[Verdict]) -> Verdict:
    """The most severe verdict of ``verdicts`` (``holds`` when there are none)."""
    return max(verdicts, key=_ORDER.index, default=Verdict.HOLDS)


def exit_code(verdicts: Iterable[Verdict], *, strict: bool = False) -> int:
    """The exit status of a command whose properties ended in ``verdicts``."""
    v = worst(verdicts)
    if strict and v is Verdict.NOT_PROMISED:
        return EXIT_CODES[Verdict.FAILS]
    return EXIT_CODES[v]


_NUMBERISH = re.compile(r"[\w.+\-/^%·]")


def clip(text: str, width: int) -> str:
    """``text`` shortened to at most ``width`` characters at a word boundary, never inside a
    number or word; an ellipsis marks the cut (``text`` itself when it fits)."""
    if len(text) <= width:
        return text
    cut = max(0, width - 1)
    while cut > 0 and (_NUMBERISH.match(text[cut - 1]) and _NUMBERISH.match(text[cut])):
        cut -= 1
    head = text[:cut].rstrip(" ,;:(")
    if not head:  # one word longer than width: keep it whole rather than cut it
        m = re.match(r"\S+", text)
        head = m.group(0) if m else text
    return text if head == text else head + " …"


def _num(x: float | int | None) -> str:
    if x is None:
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return f"{x:.4g}" if isinstance(x, float) else str(x)


@dataclass(frozen=True)
class Broken:
    """An assumption check that fails on the map: why a property is *not promised*."""

    id: str
    name: str
    measured: float | int | None
    required: float | int | None
    unit: str = ""

    def text(self) -> str:
        """``"coverage (every point of A_d within r_st of V_a): measured 0.0307 m^2, required
        0 m^2"``."""
        u = f" {self.unit}" if self.unit and self.unit != "count" else ""
        return (f"{self.id} ({self.name}): measured {_num(self.measured)}{u}, required "
                f"{_num(self.required)}{u}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (non-finite numbers as null)."""
        def clean(x: float | int | None) -> float | int | None:
            return None if isinstance(x, float) and not math.isfinite(x) else x

        return {"id": self.id, "name": self.name, "measured": clean(self.measured),
                "required": clean(self.required), "unit": self.unit}


@dataclass(frozen=True)
class Cut:
    """A run stopped by its loop cap before it absorbed, the cap below the theorem's bound:
    why a property is *inconclusive*, and how far the run got."""

    cap: int
    bound: int
    loops: int
    visited: int
    V_a: int
    found: int = 0
    targets: int = 0
    option: str = "--max-loops"

    @property
    def suggested_cap(self) -> int:
        """The next cap to try: ten times this one, at most the bound."""
        return min(self.bound, 10 * self.cap)

    def text(self) -> str:
        """The cap, the bound, the progress and the option that goes further, in one line."""
        got = f"visited {self.visited} of {self.V_a} vertices of V_a"
        if self.targets:
            got += f", found {self.found} of {self.targets} target(s)"
        return (f"cut by the loop cap {self.cap} after {self.loops} loops, below the "
                f"theorem's bound of {self.bound} loops ({got}); go further with "
                f"{self.option} {self.suggested_cap}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"cap": self.cap, "bound": self.bound, "loops": self.loops,
                "visited": self.visited, "V_a": self.V_a, "targets_found": self.found,
                "targets": self.targets,
                "go_further": f"{self.option} {self.suggested_cap}"}


@dataclass(frozen=True)
class Outcome:
    """The verdict on one property in one example (or over many), with its evidence:
    ``messages`` (what the run showed), ``broken`` (for *not promised*), ``cut`` (for
    *inconclusive*)."""

    verdict: Verdict
    messages: tuple[str, ...] = ()
    broken: tuple[Broken, ...] = ()
    cut: Cut | None = None

    def reason(self) -> str:
        """Why, in one line (empty when it holds)."""
        if self.verdict is Verdict.INCONCLUSIVE and self.cut is not None:
            return self.cut.text()
        if self.verdict is Verdict.NOT_PROMISED:
            names = "; ".join(b.text() for b in self.broken)
            return f"the map breaks {names}"
        return "; ".join(self.messages)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form: verdict, reason, messages, broken checks, cut."""
        return {"verdict": self.verdict.value, "reason": self.reason(),
                "messages": list(self.messages),
                "not_promised_by": [b.to_dict() for b in self.broken],
                "cut": self.cut.to_dict() if self.cut else None}


def judge(failures: Iterable[str], *, cut: Cut | None = None,
          broken: Iterable[Broken] = ()) -> Outcome:
    """The verdict on a property from one run.

    ``failures``: what the property's check found wrong (none: *holds*).  ``cut``: the run was
    stopped by a cap below the bound and the property needs the run to end (then
    *inconclusive*: the cut run says nothing).  ``broken``: the assumption checks the property
    needs that fail on this map (then *not promised*).  Otherwise *fails*.
    """
    msgs = tuple(failures)
    if not msgs:
        return Outcome(Verdict.HOLDS)
    if cut is not None:
        return Outcome(Verdict.INCONCLUSIVE, msgs, cut=cut)
    b = tuple(broken)
    if b:
        return Outcome(Verdict.NOT_PROMISED, msgs, broken=b)
    return Outcome(Verdict.FAILS, msgs)


@dataclass
class Tally:
    """The verdicts of one property over many examples: counts and the first outcome of each
    verdict (the evidence shown)."""

    counts: dict[Verdict, int] = field(default_factory=dict)
    first: dict[Verdict, Outcome] = field(default_factory=dict)

    def add(self, outcome: Outcome) -> None:
        """Count one example's outcome."""
        self.counts[outcome.verdict] = self.counts.get(outcome.verdict, 0) + 1
        self.first.setdefault(outcome.verdict, outcome)

    @property
    def verdict(self) -> Verdict:
        """The worst verdict seen."""
        return worst(self.counts)

    @property
    def shown(self) -> Outcome:
        """The outcome behind the verdict (the first example that had it)."""
        return self.first.get(self.verdict, Outcome(Verdict.HOLDS))
