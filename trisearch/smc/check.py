"""One statistical check of a property on a map: runs from the sweep, decided in index order.

Run ``i`` is the sweep's run ``i`` (:func:`trisearch.sweep.plan.run_seed`: its seed is a hash
of the map, the parameters (faults included), algorithm, robots, situation and ``i``), stored
in the sweep's SQLite store and computed by its executors (serial, ``--jobs N`` processes, a
Dask ``--scheduler``).  Runs are computed in batches of growing size; the sequential test reads
the outcomes of runs 0, 1, 2, ... in index order and stops at the first index where it decides,
so the answer never depends on which worker finished first, nor on the batch sizes, nor on
what the store held already (a stopped check resumes from it).  Runs a batch computed beyond
the deciding index are stored but not used (:mod:`trisearch.smc.runs`).
"""

from __future__ import annotations

import math
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from trisearch.algorithm.faults import Faults
from trisearch.errors import InputError
from trisearch.maps.model import SearchMap
from trisearch.params import Params
from trisearch.smc.property import Property
from trisearch.smc.runs import RunSource
from trisearch.smc.stats import (
    SPRT,
    clopper_pearson,
    clopper_pearson_runs,
    okamoto_runs,
    okamoto_width,
)
from trisearch.sweep.store import RunRow

__all__ = ["SmcResult", "SmcSettings", "check_property"]

#: The first batch of runs (later batches double, up to :data:`MAX_BATCH`).
FIRST_BATCH = 64
MAX_BATCH = 16384
#: Seeds listed in a result (the first runs'; the scheme gives every other).
SHOWN_SEEDS = 5

Progress = Callable[[int, int, str], None]  # (runs read, run budget, running estimate text)


@dataclass(frozen=True)
class SmcSettings:
    """The test: SPRT (``alpha``, ``beta``, ``delta``) for ``P>=p``/``P<p``, or a fixed-size
    estimate (``runs``, or ``width`` with ``confidence``, by ``interval``) for ``P=?``; a
    bounded property is estimated too when ``width`` or ``runs`` is given."""

    alpha: float = 0.01
    beta: float = 0.01
    delta: float = 0.01
    confidence: float = 0.99
    width: float | None = None
    runs: int | None = None
    interval: str = "clopper-pearson"  # or "okamoto": what fixes the size of an estimate
    max_runs: int = 100_000

    def method(self, prop: Property) -> str:
        """``sprt`` or ``estimate``."""
        return "estimate" if prop.quantitative or self.width or self.runs else "sprt"

    def fixed_runs(self) -> int:
        """The size of an estimate."""
        if self.runs is not None:
            return self.runs
        if self.width is None:
            raise InputError("P=? needs --half-width W or --runs N")
        if self.interval == "okamoto":
            return okamoto_runs(self.confidence, self.width)
        return clopper_pearson_runs(self.confidence, self.width)


@dataclass
class SmcResult:
    """The answer: verdict (holds / fails / inconclusive: undecided within the run budget;
    None for ``P=?``), estimate, interval, runs used, error bounds, seeds."""

    prop: Property
    method: str
    verdict: str | None
    runs: int
    successes: int
    interval: tuple[float, float]
    confidence: float
    errors: dict[str, Any]
    seeds: dict[str, Any]
    computed: int = 0
    wall_time: float = 0.0
    first_violation: RunRow | None = None
    counterexample: Path | None = None
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def estimate(self) -> float:
        return self.successes / self.runs if self.runs else math.nan

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``trisearch smc --json`` (no wall times but ``wall_time``)."""
        return {"property": self.prop.text, "method": self.method, "verdict": self.verdict,
                "estimate": self.estimate, "interval": list(self.interval),
                "confidence": self.confidence, "runs": self.runs,
                "successes": self.successes, "errors": self.errors, "seeds": self.seeds,
                "counterexample": str(self.counterexample) if self.counterexample else None,
                "computed_now": self.computed, "wall_time": self.wall_time, **self.info}


def check_property(search_map: SearchMap, params: Params, prop: Property, *,
                   settings: SmcSettings | None = None, algorithm: str = "s3",
                   robots: int = 3, situation: int = 1, faults: Faults | None = None,
                   db: str | Path | None = None, jobs: int = 1, scheduler: str | None = None,
                   engine: str = "kernel", on_progress: Progress | None = None) -> SmcResult:
    """Check ``prop`` on runs of the search on ``search_map`` (module docstring).

    ``db`` is the sweep store the runs go to and are resumed from (a temporary one when
    None).  ``on_progress(read, budget, text)`` is told each batch's running estimate.

    >>> from trisearch.maps import load_builtin
    >>> from trisearch.smc.property import parse_property
    >>> r = check_property(load_builtin("paper-fig1"), Params(),
    ...                    parse_property('P>=0.5 [F<=600 "done"]'))  # doctest: +SKIP
    >>> r.verdict  # doctest: +SKIP
    'holds'
    """
    settings = settings or SmcSettings()
    _check_settings(settings)
    _check_configuration(search_map, params, robots, jobs, engine)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="trisearch-smc-") as tmp:
        source = RunSource(search_map, params, algorithm, robots, situation,
                           Path(db) if db is not None else Path(tmp) / "smc.sqlite",
                           prop.cap, prop.label == "collision", faults, jobs, scheduler,
                           engine)
        if settings.method(prop) == "sprt":
            result = _sprt(source, prop, settings, on_progress)
        else:
            result = _estimate(source, prop, settings, on_progress)
    result.computed, result.wall_time = source.computed, time.perf_counter() - t0
    result.seeds = _seeds(search_map, params, faults, algorithm, robots, situation,
                          source.rows[:result.runs])
    return result


def _check_configuration(search_map: SearchMap, params: Params, robots: int, jobs: int,
                         engine: str) -> None:
    """Bad starts, too many robots, --jobs or --engine: refused before any run."""
    from trisearch.algorithm.world import World

    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {jobs!r:.40}")
    if engine not in ("kernel", "reference"):
        raise InputError(f"--engine must be kernel or reference, got {engine!r:.40}")
    World.build(search_map, params, robots=robots)
    if search_map.starts and robots > len(search_map.starts):
        raise InputError(f"--robots: {robots} robots but the map has only "
                         f"{len(search_map.starts)} start places")


def _check_settings(s: SmcSettings) -> None:
    from trisearch.io.limits import MAX_RUNS

    for name in ("max_runs", "runs"):
        v = getattr(s, name)
        if v is not None and (isinstance(v, bool) or not isinstance(v, int)
                              or not 1 <= v <= MAX_RUNS):
            flag = "--max-runs" if name == "max_runs" else "--runs"
            raise InputError(f"{flag} must be in 1..{MAX_RUNS}, got {v!r:.40}")
    if s.interval not in ("clopper-pearson", "okamoto"):
        raise InputError(f"--interval must be clopper-pearson or okamoto, got {s.interval!r:.40}")


def _batches(budget: int) -> list[int]:
    """Run counts after each batch: 64, 128, 256, ... (steps at most MAX_BATCH), budget."""
    out, n, step = [], 0, FIRST_BATCH
    while n < budget:
        n = min(budget, n + step)
        out.append(n)
        step = min(MAX_BATCH, 2 * step)
    return out


def _running(m: int, n: int) -> str:
    return f"estimate {m / n:.4f} ({m}/{n})" if n else "no runs yet"


def _sprt(source: RunSource, prop: Property, s: SmcSettings, on_progress: Progress | None
          ) -> SmcResult:
    test = SPRT(float(prop.threshold), s.delta, s.alpha, s.beta, upper=prop.upper)  # type: ignore
    decision, violation = None, None
    for n in _batches(s.max_runs):
        for row in source.upto(n)[test.runs:]:
            ok = _outcome(prop, row)
            violation = violation or _violation(prop, row)
            decision = test.add(ok)
            if decision:
                break
        if on_progress:
            on_progress(test.runs, s.max_runs, _running(test.successes, test.runs))
        if decision:
            break
    t, d = float(prop.threshold), s.delta  # type: ignore[arg-type]
    errors = {"alpha": s.alpha, "beta": s.beta, "delta": s.delta,
              "indifference_region": [t - d, t + d],
              "meaning": f"P(answer fails | p {'>=' if prop.upper else '<='} "
                         f"{t + d if prop.upper else t - d:g}) <= {s.alpha:g}, P(answer holds | "
                         f"p {'<=' if prop.upper else '>='} {t - d if prop.upper else t + d:g})"
                         f" <= {s.beta:g}; no bound inside the indifference region",
              "interval_note": "Clopper-Pearson interval of the runs used, at --confidence, "
                               "not corrected for the sequential stop"}
    return SmcResult(prop, "sprt", decision or "inconclusive", test.runs, test.successes,
                     clopper_pearson(test.successes, test.runs, s.confidence), s.confidence,
                     errors, {}, first_violation=violation,
                     info={"budget": s.max_runs, "llr": test.llr})


def _estimate(source: RunSource, prop: Property, s: SmcSettings, on_progress: Progress | None
              ) -> SmcResult:
    n_total = s.fixed_runs()
    m, read, violation = 0, 0, None
    for n in _batches(n_total):
        for row in source.upto(n)[read:]:
            m += _outcome(prop, row)
            violation = violation or _violation(prop, row)
        read = n
        if on_progress:
            on_progress(n, n_total, _running(m, n))
    eps = okamoto_width(n_total, s.confidence)
    p = m / n_total
    cp = clopper_pearson(m, n_total, s.confidence)
    interval = cp if s.interval == "clopper-pearson" else (max(0.0, p - eps), min(1.0, p + eps))
    verdict = None
    if not prop.quantitative:
        t = float(prop.threshold)  # type: ignore[arg-type]
        above, below = interval[0] > t, interval[1] < t
        verdict = ("holds" if (above if prop.upper else below) else
                   "fails" if (below if prop.upper else above) else "inconclusive")
    errors = {"confidence": s.confidence, "interval_method": s.interval,
              "okamoto_half_width": eps,
              "meaning": f"P(p outside the interval) <= {1 - s.confidence:.6g}"}
    return SmcResult(prop, "estimate", verdict, n_total, m, interval, s.confidence, errors, {},
                     first_violation=violation, info={"clopper_pearson": list(cp)})


def _outcome(prop: Property, row: RunRow) -> bool:
    return prop.event(row.loops, row.seconds, row.terminated, row.collisions)


def _violation(prop: Property, row: RunRow) -> RunRow | None:
    """The row, when it shows a collision (a safety property broken in this run)."""
    return row if prop.label == "collision" and row.collisions > 0 else None


def _seeds(search_map: SearchMap, params: Params, faults: Faults | None, algorithm: str,
           robots: int, situation: int, rows: list[RunRow]) -> dict[str, Any]:
    """How the seeds are made, and the first ones (every seed is in the store too)."""
    return {"scheme": "run i: seed = sha256(map hash|params hash|algorithm|robots|situation|i) "
                      ">> 1 (trisearch.sweep.plan.run_seed), runs read in index order from 0",
            "first": [r.seed for r in rows[:SHOWN_SEEDS]],
            "last": rows[-1].seed if rows else None}
