"""Robot faults and lost messages (§1: "the system can still work after some robots are broken").

The paper claims robustness but models no fault; this module is our model of one, so that the
claim can be tested (spec item "§1 broken robots").  Nothing here is on by default: a run
without :class:`Faults` is the paper's.

**Robot failures.**  A robot *fails* at the start of a loop k (before step 1) and stays failed.
A failed robot no longer senses, communicates, detects, chooses or moves; its explored map is
lost with it.  Two modes:

* ``vanish`` -- the robot is gone (carried away, or it fell through a hole): nobody senses it,
  its vertex is free;
* ``stay`` -- the robot stops where it is and is a *static obstacle*: the working robots within
  r_so sense it (§3.1 step 4 removes its vertex from their sensing neighbours) but receive
  nothing from it.  In a one-lane corridor it can cut V_a in two.

Failures are given explicitly (:class:`RobotFailure`: robot i fails at loop k) or by a *rate*
p: in every loop, each working robot fails with probability p (mode ``rate_mode``), drawn as
``draw_uniform(seed, k, i, FAIL_STREAM) < p`` (:mod:`trisearch.draws`).

**Lost messages.**  With probability ``message_loss`` each ad-hoc message from robot j to a
communication neighbour i is lost, independently per loop, pair and kind: the position and
flag of step 1 (i then neither records p_j as visited nor uses it for repulsion), the explored
map of step 3, and the choice of step 6 (i then neither avoids p_j(k+1) nor is repelled by it
-- two robots can then choose the same vertex: a collision, and it is counted).  Message
(kind, j -> i) in loop k is lost when ``draw_uniform(seed, k, j, LOSS_STREAM[kind] + i) <
message_loss``.  Broadcasts (found targets, the situation-II stop signal: "broadcasting mode",
§4.2) are assumed reliable; sensing robots within r_so is a sensor, not a message, and is never
lost.  The choosing order is unchanged: a robot whose higher-priority neighbour's choice was
lost chooses as if that neighbour had not chosen yet.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from trisearch.draws import draw_uniform
from trisearch.errors import InputError

__all__ = ["FAIL_MODES", "FAIL_STREAM", "LOSS_KINDS", "LOSS_STREAM", "Faults", "RobotFailure",
           "parse_failure"]

#: the two failure modes (module docstring)
FAIL_MODES = ("vanish", "stay")
#: the draw stream of the failure-rate draws (S1-S3 choices use stream 0)
FAIL_STREAM = 1 << 32
#: the three ad-hoc messages that can be lost, in loop order
LOSS_KINDS = ("position", "map", "choice")
#: the first draw stream of each kind of message; the receiver's index is added to it
LOSS_STREAM = {"position": 2 << 32, "map": 3 << 32, "choice": 4 << 32}

_FAIL_RE = re.compile(r"^\s*(\d{1,9})\s*@\s*(\d{1,12})\s*(?::\s*([a-z]+)\s*)?$")


@dataclass(frozen=True, order=True)
class RobotFailure:
    """Robot ``robot`` fails at the start of loop ``loop``, mode ``mode`` (``--fail R@K:MODE``)."""

    robot: int
    loop: int
    mode: str = "stay"

    def __post_init__(self) -> None:
        for name in ("robot", "loop"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise InputError(f"failure: {name} must be a non-negative integer, got "
                                 f"{_shown(v)}")
        if self.mode not in FAIL_MODES:
            raise InputError(f"failure: mode must be one of {', '.join(FAIL_MODES)}, got "
                             f"{_shown(self.mode)}")

    def __str__(self) -> str:
        return f"{self.robot}@{self.loop}:{self.mode}"


def parse_failure(text: str, *, mode: str = "stay") -> RobotFailure:
    """``"R@K"`` or ``"R@K:MODE"`` as a :class:`RobotFailure` (``mode`` when none is given).

    >>> parse_failure("2@10:vanish")
    RobotFailure(robot=2, loop=10, mode='vanish')
    """
    m = _FAIL_RE.match(text) if isinstance(text, str) else None
    if m is None:
        raise InputError(f"--fail: expected ROBOT@LOOP or ROBOT@LOOP:MODE (e.g. 1@20:stay), "
                         f"got {_shown(text)}")
    return RobotFailure(int(m.group(1)), int(m.group(2)), m.group(3) or mode)


def _probability(v: Any, name: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
            or not 0.0 <= v <= 1.0:
        raise InputError(f"{name} must be a probability in [0, 1], got {_shown(v)}")
    return float(v)


def _shown(v: Any) -> str:
    s = repr(v)
    return s if len(s) <= 40 else s[:40] + "..."


@dataclass(frozen=True)
class Faults:
    """Which robots fail when, and how often messages are lost (module docstring)."""

    failures: tuple[RobotFailure, ...] = ()
    fail_rate: float = 0.0
    rate_mode: str = "stay"
    message_loss: float = 0.0
    _by_robot: dict[int, RobotFailure] = field(default_factory=dict, init=False, compare=False,
                                               repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.failures, (tuple, list)):
            raise InputError(f"failures must be a tuple of RobotFailure objects, got "
                             f"{_shown(self.failures)}")
        for k, f in enumerate(self.failures):
            if not isinstance(f, RobotFailure):
                raise InputError(f"failures[{k}] must be a RobotFailure, got {_shown(f)}")
        fs = tuple(sorted(self.failures))
        object.__setattr__(self, "failures", fs)
        object.__setattr__(self, "fail_rate", _probability(self.fail_rate, "fail rate"))
        object.__setattr__(self, "message_loss",
                           _probability(self.message_loss, "message loss"))
        if self.rate_mode not in FAIL_MODES:
            raise InputError(f"fail rate mode must be one of {', '.join(FAIL_MODES)}, got "
                             f"{_shown(self.rate_mode)}")
        by: dict[int, RobotFailure] = {}
        for f in fs:
            if f.robot in by:
                raise InputError(f"--fail: robot {f.robot} is given more than one failure")
            by[f.robot] = f
        object.__setattr__(self, "_by_robot", by)

    @property
    def active(self) -> bool:
        """True when anything can fail or be lost."""
        return bool(self.failures) or self.fail_rate > 0 or self.message_loss > 0

    def check_robots(self, robots: int) -> None:
        """Every explicit failure names one of ``robots`` robots (else :class:`InputError`)."""
        for f in self.failures:
            if f.robot >= robots:
                raise InputError(f"--fail {f}: robot {f.robot} does not exist (robots are "
                                 f"numbered 0..{robots - 1})")

    def failing(self, seed: int, loop: int, robot: int) -> str | None:
        """The mode in which working robot ``robot`` fails at the start of ``loop``, or None."""
        f = self._by_robot.get(robot)
        if f is not None and f.loop == loop:
            return f.mode
        if self.fail_rate > 0 and draw_uniform(seed, loop, robot, FAIL_STREAM) < self.fail_rate:
            return self.rate_mode
        return None

    def delivered(self, seed: int, loop: int, kind: str, sender: int, receiver: int) -> bool:
        """Whether message ``kind`` from ``sender`` reaches ``receiver`` in ``loop``."""
        if self.message_loss <= 0:
            return True
        h = draw_uniform(seed, loop, sender, LOSS_STREAM[kind] + receiver)
        return h >= self.message_loss

    def received(self, seed: int, loop: int, kind: str,
                 neighbours: Sequence[Sequence[int]]) -> list[list[int]]:
        """For every receiver i, the neighbours j whose ``kind`` message reached i."""
        if self.message_loss <= 0:
            return [list(nb) for nb in neighbours]
        return [[j for j in nb if self.delivered(seed, loop, kind, j, i)]
                for i, nb in enumerate(neighbours)]

    def to_dict(self) -> dict[str, Any]:
        """JSON form (the ``faults`` member of a trace header)."""
        return {"failures": [[f.robot, f.loop, f.mode] for f in self.failures],
                "fail_rate": self.fail_rate, "rate_mode": self.rate_mode,
                "message_loss": self.message_loss}

    def describe(self) -> str:
        """One line for humans, e.g. ``robot 1 stays at loop 20; messages lost 10 %``."""
        parts = [f"robot {f.robot} {'vanishes' if f.mode == 'vanish' else 'stays'} at loop "
                 f"{f.loop}" for f in self.failures]
        if self.fail_rate > 0:
            parts.append(f"each robot fails ({self.rate_mode}) with probability "
                         f"{self.fail_rate:g} per loop")
        if self.message_loss > 0:
            parts.append(f"each message lost with probability {self.message_loss:g}")
        return "; ".join(parts) or "no faults"

    @classmethod
    def from_dict(cls, d: Any, *, source: str = "faults") -> Faults:
        """Inverse of :meth:`to_dict`; a malformed value raises :class:`InputError`."""
        if d is None:
            return cls()
        if not isinstance(d, Mapping):
            raise InputError(f"{source}: must be an object, got {_shown(d)}")
        unknown = sorted(set(d) - {"failures", "fail_rate", "rate_mode", "message_loss"})
        if unknown:
            raise InputError(f"{source}: unknown member {_shown(unknown[0])}")
        raw = d.get("failures", [])
        if not isinstance(raw, list) or len(raw) > 10_000:
            raise InputError(f"{source}: failures must be a list of [robot, loop, mode]")
        failures = []
        for item in raw:
            if not isinstance(item, list) or len(item) != 3:
                raise InputError(f"{source}: a failure must be [robot, loop, mode], got "
                                 f"{_shown(item)}")
            failures.append(RobotFailure(*item))
        try:
            return cls(tuple(failures), d.get("fail_rate", 0.0), d.get("rate_mode", "stay"),
                       d.get("message_loss", 0.0))
        except InputError as exc:
            raise InputError(f"{source}: {exc}") from None


NO_FAULTS = Faults()
