"""The value object of one run to verify, :class:`Case`: the map with its starts and targets,
the parameters, the algorithm, the number of robots, the situation, the seed, the faults and
the loop cap.

It lives low in the house, below the strategies that draw it
(:func:`trisearch.strategies.runs_on`) and the verification that runs it
(:mod:`trisearch.verify.cases`, its public home, which re-exports it with :func:`run_case`);
it needs only the map, the parameters and the algorithm's names.

>>> from trisearch.maps import load_builtin
>>> from trisearch.params import Params
>>> Case(load_builtin("paper-fig1"), Params(), "s3", 2, 1, 5).describe()[:38]
's3, 2 robot(s), situation I, seed 5, s'
"""

from __future__ import annotations

from dataclasses import dataclass

from trisearch.algorithm.faults import NO_FAULTS, Faults
from trisearch.algorithm.variants import get_variant
from trisearch.draws import check_seed
from trisearch.errors import InputError
from trisearch.io import bounded
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["Case"]


@dataclass(frozen=True)
class Case:
    """A run to verify: the map (robot i starts at ``search_map.starts[i]``) and its settings."""

    search_map: SearchMap
    params: Params
    algorithm: str
    robots: int
    situation: int
    seed: int
    faults: Faults = NO_FAULTS  # robot failures and lost messages (algorithm/faults.py)
    max_loops: int | None = None  # the loop cap (default: the engine's)

    def __post_init__(self) -> None:
        """Refuse a case no engine could run, naming the field and its value (InputError)."""
        for name, kind in (("search_map", SearchMap), ("params", Params), ("faults", Faults)):
            if not isinstance(getattr(self, name), kind):
                raise InputError(f"case: {name} must be a {kind.__name__}, got "
                                 f"{bounded(getattr(self, name))}")
        try:
            get_variant(self.algorithm)
        except InputError as exc:
            raise InputError(f"case: algorithm: {exc}") from None
        starts = len(self.search_map.starts)
        if isinstance(self.robots, bool) or not isinstance(self.robots, int) \
                or not 1 <= self.robots <= starts:
            raise InputError(f"case: robots must be an integer in [1, {starts}] (the map's "
                             f"starts), got {bounded(self.robots)}")
        if isinstance(self.situation, bool) or self.situation not in (1, 2):
            raise InputError(f"case: situation must be 1 or 2, got {bounded(self.situation)}")
        check_seed(self.seed, name="case: seed")
        if self.max_loops is not None and (isinstance(self.max_loops, bool) or not isinstance(
                self.max_loops, int) or self.max_loops < 1):
            raise InputError(f"case: max_loops must be a positive integer or None, got "
                             f"{bounded(self.max_loops)}")
        self.faults.check_robots(self.robots)

    def describe(self) -> str:
        """One line: algorithm, robots, situation, seed and the start vertices' points."""
        sit = "I" if self.situation == 1 else "II"
        starts = ", ".join(f"({x:.2f}, {y:.2f})" for x, y in self.search_map.starts)
        faults = f", faults: {self.faults.describe()}" if self.faults.active else ""
        return (f"{self.algorithm}, {self.robots} robot(s), situation {sit}, seed {self.seed}, "
                f"starts {starts}, {len(self.search_map.targets)} target(s){faults}")
