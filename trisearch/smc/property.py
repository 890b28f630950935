"""The properties ``trisearch smc`` checks: a small part of ``markov --property``'s language.

The syntax and the labels are those of :mod:`trisearch.markov.pctl` (Storm's PCTL), restricted
to what one simulated run shows:

=====================================  =========================================================
formula                                the event of one run
=====================================  =========================================================
``P>=p [F<=k "done"]``                 the search stops with success (eq. (2)/(3)) within k
                                       loops (``>``, ``<=``, ``<`` alike; the indifference
                                       region of the test makes strictness immaterial)
``P=? [F "done"]``                     the same, unbounded (up to the run's safety cap); ``P=?``
                                       asks for an estimate instead of a verdict
``P>=p [F{"seconds"}<=T "done"]``      success within T seconds of search time (§3.3's motion
                                       model); ``F{"loops"}<=k`` is ``F<=k``
``P<=p [F<=k "collision"]``            a collision (same vertex, swap or overlapping discs
                                       mid-move, as ``run`` counts them) within k loops
``P>=p [G<=k !"collision"]``           no collision within k loops (``G !"collision"``:
                                       in the whole run)
=====================================  =========================================================

The labels ``init``, ``absorbed``, ``trap`` and ``found_T`` belong to the exact chain
(``markov --property``) only: a run's stored row does not show them.  Storm's grammar has no
bounded ``G``: :meth:`Property.storm` writes ``G<=k !"l"`` as the complement ``F<=k "l"``
(``P>=p [G<=k !"l"]`` is ``P<=1-p [F<=k "l"]``), so every property here has a Storm formula
that means the same on the chain (``tests/test_smc_property.py``).

>>> p = parse_property('P>=0.9 [F<=600 "done"]')
>>> p.op, p.threshold, p.bound, p.label, p.cap
('>=', 0.9, 600, 'done', 600)
>>> parse_property('P>=0.99 [G<=50 !"collision"]').storm()
('P<=0.01 [F<=50 "collision"]', True)
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from trisearch.errors import InputError
from trisearch.io.limits import bounded

__all__ = ["CHAIN_ONLY_LABELS", "LABELS", "Property", "parse_property"]

#: The labels a run shows (markov/pctl.py's ``done`` and ``collision``).
LABELS = ("done", "collision")
#: The labels of the exact chain that a run's row does not show.
CHAIN_ONLY_LABELS = ("init", "absorbed", "trap", "found_T")
#: The largest bound (loops or seconds) accepted.
MAX_BOUND = 10**9

_NUM = r"(\d+(?:\.\d*)?(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)"
_HEAD = re.compile(rf"^\s*P\s*(?:(=)\s*\?|(>=|<=|>|<)\s*{_NUM})\s*\[(.*)\]\s*$", re.S)
_PATH = re.compile(r'^\s*(F|G)\s*(?:(\{\s*"([^"]*)"\s*\})?\s*<=\s*' + _NUM + r')?\s*'
                   r'(!?)\s*"([^"]*)"\s*$', re.S)
_EXAMPLE = "P>=0.9 [F<=600 \"done\"]"


@dataclass(frozen=True)
class Property:
    """One parsed property: ``P op threshold [temporal<=bound label]``.

    ``op`` is ``"=?"`` for an estimate (``threshold`` None); ``temporal`` ``"F"`` (eventually
    ``label``) or ``"G"`` (always not ``label``); ``bound`` None when unbounded, in ``unit``
    ``"loops"`` or ``"seconds"``."""

    text: str
    op: str
    threshold: float | None
    temporal: str
    label: str
    bound: float | int | None
    unit: str = "loops"

    @property
    def quantitative(self) -> bool:
        """``P=?``: an estimate is asked for, not a verdict."""
        return self.op == "=?"

    @property
    def upper(self) -> bool:
        """The property holds when the probability is high (``>=``, ``>``)."""
        return self.op in (">=", ">")

    @property
    def cap(self) -> int | None:
        """The loop cap the runs need (a loop bound caps them; else the run's default)."""
        return int(self.bound) if self.unit == "loops" and self.bound is not None else None

    def event(self, loops: int, seconds: float, terminated: bool, collisions: int) -> bool:
        """Whether one run (its stored row, run with :attr:`cap`) satisfies the path formula."""
        if self.label == "done":
            if not terminated:
                return False
            if self.bound is None:
                return True
            return loops <= self.bound if self.unit == "loops" else seconds <= self.bound
        hit = collisions > 0  # the run was capped at the bound: every collision counted is in it
        return hit if self.temporal == "F" else not hit

    def _path(self, temporal: str, neg: bool) -> str:
        if self.bound is None:
            b = ""
        elif self.unit == "loops":
            b = f"<={int(self.bound)}"
        else:
            b = f'{{"seconds"}}<={self.bound:g}'
        return f'{temporal}{b} {"!" if neg else ""}"{self.label}"'

    def storm(self) -> tuple[str, bool]:
        """The Storm formula meaning the same, and whether its path formula is the complement
        of ours: ``G`` is written as its complement (Storm's grammar has no bounded G, and
        its engine refuses ``G !false``, what markov/pctl.py makes of a label no state
        carries): ``P=? [G<=k !"l"]`` is ``1 - P=? [F<=k "l"]``, ``P>=p [G<=k !"l"]`` is
        ``P<=1-p [F<=k "l"]``."""
        if self.temporal == "F":
            path = self._path("F", False)
            head = self.op if self.quantitative else self.op + _num(self.threshold)
            return f"P{head} [{path}]", False
        path = self._path("F", False)
        if self.quantitative:
            return f"P=? [{path}]", True
        flipped = {">=": "<=", ">": "<", "<=": ">=", "<": ">"}[self.op]
        return f"P{flipped}{_num(1 - float(self.threshold))} [{path}]", True  # type: ignore


def _num(x: float | None) -> str:
    return f"{round(float(x), 12):.12g}"  # type: ignore[arg-type]


def _fail(text: str, why: str) -> InputError:
    return InputError(f"--property {bounded(text, 80)}: {why}")


def parse_property(text: object) -> Property:
    """``text`` as a :class:`Property`, or :class:`InputError` naming what is wrong."""
    if not isinstance(text, str) or not text.strip() or len(text) > 500:
        raise InputError(f"--property: expected a formula such as '{_EXAMPLE}', got "
                         f"{bounded(text, 80)}")
    head = _HEAD.match(text)
    if head is None:
        raise _fail(text, f"expected P>=p [...], P<p [...] or P=? [...], e.g. '{_EXAMPLE}'")
    eq, op, num, body = head.groups()
    threshold = None
    if not eq:
        threshold = float(num)
        if not 0.0 < threshold < 1.0:
            raise _fail(text, f"the probability bound must lie strictly between 0 and 1, "
                              f"got {num}")
    path = _PATH.match(body)
    if path is None:
        raise _fail(text, 'expected F "label", F<=k "label", F{"seconds"}<=T "label" or '
                          'G<=k !"label" inside the brackets')
    temporal, reward, reward_name, bnum, neg, label = path.groups()
    unit = _unit(text, reward, reward_name)
    _check_label(text, label, temporal, neg)
    bound = _bound(text, bnum, unit, label)
    return Property(text.strip(), "=?" if eq else op, threshold, temporal, label, bound, unit)


def _unit(text: str, reward: str | None, name: str | None) -> str:
    if reward is None:
        return "loops"
    if name not in ("loops", "seconds"):
        raise _fail(text, f"unknown bound {bounded(name, 30)}; bounds are in \"loops\" "
                          f"(F<=k) or \"seconds\" (F{{\"seconds\"}}<=T)")
    return str(name)


def _check_label(text: str, label: str, temporal: str, neg: str) -> None:
    if label not in LABELS:
        chain = label in CHAIN_ONLY_LABELS or re.fullmatch(r"found_\d+", label)
        why = ("is a label of the exact chain only (trisearch markov --property)" if chain
               else "is not a label")
        raise _fail(text, f"{bounded(label, 30)} {why}; smc observes {', '.join(LABELS)}")
    if temporal == "F" and neg:
        raise _fail(text, 'F takes a label ("done", "collision"), not its negation')
    if temporal == "G" and (not neg or label != "collision"):
        raise _fail(text, 'G is for safety: write G<=k !"collision" (or F<=k "done")')


def _bound(text: str, num: str | None, unit: str, label: str) -> float | int | None:
    if num is None:
        if unit == "seconds":
            raise _fail(text, 'F{"seconds"} needs a bound, e.g. F{"seconds"}<=600')
        return None
    value = float(num)
    if not math.isfinite(value) or value > MAX_BOUND:
        raise _fail(text, f"the bound must be at most {MAX_BOUND:g}, got {num}")
    if unit == "seconds":
        if label != "done":
            raise _fail(text, 'a bound in seconds is for "done" only (a run records the '
                              'time of its end, not of each collision): bound it in loops')
        if value <= 0:
            raise _fail(text, f"the bound in seconds must be > 0, got {num}")
        return value
    if value != int(value) or value < 1:
        raise _fail(text, f"a bound in loops must be a whole number >= 1, got {num}")
    return int(value)
