"""``trisearch verify MAP``: hypothesis-driven properties on one (a user's) map.

Every example is one run (:class:`~trisearch.verify.cases.Case` drawn by
:func:`trisearch.strategies.runs_on`), and every property of :data:`PROPERTIES` is checked on
it: completeness (Theorem 3.1), discrete and continuous-time collision-freedom, absorption
within the stated loop bound.  ``hypothesis.target()`` steers the search towards the smallest
separation of two robots, the longest stall (loops without a new vertex) and the longest
search; the worst case of each is kept and written as a directory that ``trisearch replay``
re-runs.  The first failing property stops the search; hypothesis shrinks the failing case and
the shrunk one is written as a counterexample directory (map with its starts and targets,
parameters, seed, trace, picture).
"""

from __future__ import annotations

import math
import shutil
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from trisearch.algorithm.faults import Faults
from trisearch.algorithm.loop import RunResult
from trisearch.verdict import Outcome, Tally, Verdict, exit_code, worst
from trisearch.verify.cases import Case, case_metrics, run_case
from trisearch.verify.checks import CHECKS, absorption_bound
from trisearch.verify.judge import Promises, judge_run

__all__ = ["PROPERTIES", "CaseJudge", "MapVerification", "PropertyResult", "WorstCase",
           "check_case", "judge_case", "verify_into", "verify_map"]

#: The properties checked on every example (keys of :data:`trisearch.verify.checks.CHECKS`).
PROPERTIES = ("completeness", "collision-free-discrete", "collision-free-continuous",
              "absorption")

#: What each worst case is steered by: label -> (metric, "min" or "max", the property it tests).
WORST = {"closest approach": ("separation", "min", "collision-free-continuous"),
         "longest stall": ("stall", "max", "absorption"),
         "longest search": ("loops", "max", "absorption")}


@dataclass
class PropertyResult:
    """How one property fared: examples checked, the verdicts of the examples
    (:mod:`trisearch.verdict`), the failures of the shrunk failing case and its
    counterexample directory."""

    name: str
    examples: int = 0
    failures: list[str] = field(default_factory=list)
    counterexample: str | None = None
    tally: Tally = field(default_factory=Tally)

    @property
    def verdict(self) -> Verdict:
        """*fails* when a counterexample was found, else the worst verdict of the examples."""
        if self.failures:
            return Verdict.FAILS
        return self.tally.verdict

    @property
    def holds(self) -> bool:
        """It held on every example."""
        return self.verdict is Verdict.HOLDS

    @property
    def shown(self) -> Outcome:
        """The evidence behind the verdict (the shrunk failure, or the first example that
        was inconclusive / not promised)."""
        if self.failures:
            return Outcome(Verdict.FAILS, tuple(self.failures))
        return self.tally.first.get(self.verdict, Outcome(Verdict.HOLDS))

    @property
    def count(self) -> int:
        """How many examples had the verdict shown."""
        return self.tally.counts.get(self.verdict, 0) if not self.failures else 1

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        shown = self.shown.to_dict()
        return {"property": self.name, "verdict": self.verdict.value, "holds": self.holds,
                "examples": self.examples,
                "verdict_counts": {v.value: n for v, n in self.tally.counts.items()},
                "reason": shown["reason"], "failures": self.failures,
                "messages": shown["messages"], "not_promised_by": shown["not_promised_by"],
                "cut": shown["cut"], "counterexample": self.counterexample}


@dataclass
class WorstCase:
    """The most extreme value of a metric seen, the case behind it and its directory."""

    label: str
    metric: str
    value: float
    case: Case
    directory: str | None = None


@dataclass
class MapVerification:
    """Everything ``verify_map`` found."""

    map_name: str
    examples: int
    properties: dict[str, PropertyResult]
    worst: dict[str, WorstCase]
    bound: int = 0  # the absorption bound at the largest robot count seen
    max_loops_cap: int = 0
    faults: str = ""  # the fault model of every example (Faults.describe), "" without faults
    components: list[dict[str, Any]] = field(default_factory=list)  # accessible components
    components_note: str = ""  # which component is searched and what is dropped ("" if one)
    raised: int = 0  # examples whose loop cap was raised (extend_cap) before they were judged

    @property
    def verdict(self) -> Verdict:
        """The worst verdict of the properties (:func:`trisearch.verdict.worst`)."""
        return worst(p.verdict for p in self.properties.values())

    def exit_status(self, *, strict: bool = False) -> int:
        """The exit status of ``verify`` (:func:`trisearch.verdict.exit_code`)."""
        return exit_code((p.verdict for p in self.properties.values()), strict=strict)

    @property
    def passed(self) -> bool:
        """No property fails or is inconclusive (each holds, or is not promised on this map)."""
        return self.exit_status() == 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "map": self.map_name, "examples": self.examples, "verdict": self.verdict.value,
            "exit_status": self.exit_status(), "passed": self.passed,
            "properties": [p.to_dict() for p in self.properties.values()],
            "worst": [{"label": w.label, "metric": w.metric, "value": _finite(w.value),
                       "case": w.case.describe(), "directory": w.directory,
                       "replay": f"trisearch replay {w.directory}" if w.directory else None}
                      for w in self.worst.values()],
            "absorption_bound": self.bound, "loop_cap": self.max_loops_cap,
            **({"cap_raised_in": self.raised} if self.raised else {}),
            "faults": self.faults or None,
            **({"components": self.components, "components_note": self.components_note}
               if self.components else {}),
        }


def _finite(x: float) -> float | None:
    return None if math.isinf(x) else round(x, 6)


def check_case(case: Case, result: RunResult | None = None, *,
               engine: str | None = None) -> dict[str, list[str]]:
    """Run ``case`` (unless its ``result`` is given) and check every property on it: property
    name -> failure messages (empty when it holds)."""
    result = result if result is not None else run_case(case, engine=engine)
    return {name: CHECKS[name](case.search_map, result) for name in PROPERTIES}


def judge_case(case: Case, promises: Promises, result: RunResult | None = None, *,
               engine: str | None = None) -> dict[str, Outcome]:
    """Run ``case`` (unless its ``result`` is given), check every property and judge it:
    property name -> :class:`~trisearch.verdict.Outcome` (holds, fails, not promised on this
    map, or inconclusive: cut by the loop cap).  ``promises`` holds the map's assumption
    checks (:class:`~trisearch.verify.judge.Promises`, computed once when first needed)."""
    result = result if result is not None else run_case(case, engine=engine)
    return judge_run(case.search_map, result, check_case(case, result), promises)


class CaseJudge:
    """Judge cases on one map in your own tests (the pytest plugin's ``trisearch_judge``).

    Calling it with a case runs the case, judges every property and returns the outcomes;
    a property that *fails* raises :class:`AssertionError` naming it, one that is *not
    promised* on this map or *inconclusive* (cut by the loop cap) issues a
    :class:`~trisearch.verdict.VerdictWarning` saying why (with ``strict``, *not promised*
    raises too).  The map's assumption checks are computed once, when first needed.
    """

    def __init__(self, space: Any, *, strict: bool = False, engine: str | None = None) -> None:
        self.space = space
        self.strict = strict
        self.engine = engine
        self.promises = Promises(space.search_map, space.params, space.acc)

    def __call__(self, case: Case, result: RunResult | None = None) -> dict[str, Outcome]:
        import warnings

        from trisearch.verdict import VerdictWarning

        if result is None:
            result = run_case(case, engine=self.engine, world=self.space.world(case.search_map))
        outcomes = judge_case(case, self.promises, result)
        bad = {n: o for n, o in outcomes.items() if o.verdict is Verdict.FAILS or (
            self.strict and o.verdict is Verdict.NOT_PROMISED)}
        if bad:
            raise AssertionError(f"{case.describe()}: " + "; ".join(
                f"{n} {o.verdict.value}: {o.reason()}" for n, o in bad.items()))
        for n, o in outcomes.items():
            if o.verdict in (Verdict.NOT_PROMISED, Verdict.INCONCLUSIVE):
                warnings.warn(f"{n} {o.verdict.value}: {o.reason()}", VerdictWarning,
                              stacklevel=2)
        return outcomes


class _Search:
    """State of one verification: counts, worst cases, the last counterexample written."""

    def __init__(self, out: Path, engine: str | None, progress: Callable[[str], None],
                 promises: Promises, shown_root: Path | None = None) -> None:
        self.out = out
        self.shown_root = shown_root if shown_root is not None else out
        self.promises = promises
        self.engine = engine
        self.progress = progress
        self.props = {n: PropertyResult(n) for n in PROPERTIES}
        self.worst: dict[str, tuple[float, Case, RunResult]] = {}
        self.examples = 0
        self.failing: tuple[str, Case, RunResult, list[str]] | None = None
        self.failed_all: dict[str, list[str]] = {}  # every property the failing case breaks
        self.written: Path | None = None
        self.bound = 0
        self.cap = 0
        self.extend = 0  # how many times a cut run may be re-run with a 10x cap
        self.raised = 0  # examples whose cap was raised

    def _run(self, case: Case, space: Any) -> tuple[Case, RunResult]:
        """Run ``case``; while it is cut by its cap below the bound (and ``extend`` allows),
        run it again with the next cap (:attr:`trisearch.verdict.Cut.suggested_cap`)."""
        from dataclasses import replace

        from trisearch.verify.judge import cut_of

        world = space.world(case.search_map)
        result = run_case(case, engine=self.engine, world=world)
        tries, raised = self.extend, False
        while tries > 0 and (cut := cut_of(result)) is not None:
            case, tries, raised = replace(case, max_loops=cut.suggested_cap), tries - 1, True
            result = run_case(case, engine=self.engine, world=world)
        self.raised += raised
        return case, result

    def example(self, case: Case, space: Any) -> None:
        from hypothesis import target

        self.progress(f"example {self.examples + 1}: running {case.describe()} ...")
        case, result = self._run(case, space)
        self.examples += 1
        self.bound = max(self.bound, absorption_bound(result))
        self.cap = max(self.cap, result.max_loops)
        metrics = case_metrics(result)
        if math.isfinite(metrics["separation"]):
            target(-metrics["separation"], label="smallest separation (negated)")
        target(metrics["stall"], label="longest stall")
        target(metrics["loops"], label="longest search")
        for label, (metric, sense, _) in WORST.items():
            value = metrics[metric]
            old = self.worst.get(label)
            better = old is None or (value < old[0] if sense == "min" else value > old[0])
            if math.isfinite(value) and better:
                self.worst[label] = (value, case, result)
        outcomes = judge_case(case, self.promises, result)
        for n in PROPERTIES:
            self.props[n].examples += 1
            self.props[n].tally.add(outcomes[n])
        failed = {n: list(o.messages) for n, o in outcomes.items()
                  if o.verdict is Verdict.FAILS}
        notes = "".join(f"; {v.label} {', '.join(names)}" for v in
                        (Verdict.FAILS, Verdict.INCONCLUSIVE, Verdict.NOT_PROMISED)
                        for names in [[n for n, o in outcomes.items() if o.verdict is v]]
                        if names)
        self.progress(f"example {self.examples}: {case.describe()}: {result.loops} loops"
                      + notes)
        if failed:
            name = next(iter(failed))
            self.failing = (name, case, result, failed[name])
            self.failed_all = failed
            self._write_failure()
            raise AssertionError(f"{name} fails: " + "; ".join(failed[name]))

    def _write_failure(self) -> None:
        from trisearch.verify.counterexample import write_counterexample

        name, case, result, failures = self.failing  # type: ignore[misc]
        result = _with_records(case, result)
        path = write_counterexample(self.out / "counterexamples", name, case.search_map,
                                    case.params, result, failures, algorithm=case.algorithm,
                                    seed=case.seed,
                                    shown_root=self.shown_root / "counterexamples")
        if self.written is not None and self.written != path and self.written.exists():
            shutil.rmtree(self.written)  # an earlier, less shrunk example of this search
        self.written = path


def verify_map(space: Any, *, robots: tuple[int, int] = (1, 4),
               algorithms: tuple[str, ...] = ("s1", "s2", "s3"),
               situations: tuple[int, ...] = (1, 2), starts: str = "auto",
               targets: str = "auto", examples: int = 50, seed: int = 0,
               out: str | Path = "verify-out", engine: str | None = None,
               progress: Callable[[str], None] | None = None,
               write_worst: bool = True, faults: Faults | None = None,
               drawn_failure: str | None = None,
               max_loops: int | None = None, force: bool = False,
               extend_cap: int = 0) -> MapVerification:
    """Verify the properties on ``space`` (a :class:`~trisearch.strategies.MapSpace`).

    Examples are drawn by :func:`~trisearch.strategies.runs_on`; the search is reproducible
    from ``seed``.  Failures and (with ``write_worst``) the worst cases are written under
    ``out``, through its ledger (:mod:`trisearch.verify.output`: a directory holding files
    trisearch did not write is refused unless ``force``; such files are never replaced).
    ``faults`` (every case's robot failures and lost messages), ``drawn_failure`` (one robot
    per case fails at a drawn loop in this mode) and ``max_loops`` go to
    :func:`~trisearch.strategies.runs_on`.  See the module docstring.
    """
    from trisearch.io import build_dir
    from trisearch.verify.output import prepare, publish

    out = Path(out)
    prepare(out, force=force)
    with build_dir(out) as tmp:
        found = verify_into(tmp, out, space, robots=robots, algorithms=algorithms,
                             situations=situations, starts=starts, targets=targets,
                             examples=examples, seed=seed, engine=engine, progress=progress,
                             write_worst=write_worst, faults=faults,
                             drawn_failure=drawn_failure, max_loops=max_loops,
                             extend_cap=extend_cap)
        publish(tmp, out, force=force)
    return found


def verify_into(tmp: Path, out: Path, space: Any, *, robots: tuple[int, int],
                 algorithms: tuple[str, ...], situations: tuple[int, ...], starts: str,
                 targets: str, examples: int, seed: int, engine: str | None,
                 progress: Callable[[str], None] | None, write_worst: bool,
                 faults: Faults | None, drawn_failure: str | None,
                 max_loops: int | None, extend_cap: int = 0) -> MapVerification:
    """:func:`verify_map`, writing into the build directory ``tmp`` the files that will be
    read from ``out`` (the paths it returns are under ``out``); no ledger, no checks of
    ``out``: for a caller that installs ``tmp`` itself (``report`` does)."""
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import seed as hseed

    from trisearch.strategies import runs_on

    def shown(path: Path) -> str:
        return str(out / path.relative_to(tmp))

    promises = Promises(space.search_map, space.params, space.acc)
    search = _Search(tmp, engine, progress or (lambda s: None), promises, shown_root=out)
    search.extend = extend_cap
    strategy = runs_on(space, robots=robots, algorithms=algorithms, situations=situations,
                       starts=starts, targets=targets, faults=faults,
                       drawn_failure=drawn_failure, max_loops=max_loops)

    @hseed(seed)
    @settings(max_examples=examples, database=None, deadline=None, derandomize=False,
              suppress_health_check=list(HealthCheck), report_multiple_bugs=False,
              phases=[Phase.generate, Phase.target, Phase.shrink])
    @given(strategy)
    def search_all(case: Case) -> None:
        search.example(case, space)

    try:
        search_all()
    except AssertionError:
        pass
    props = search.props
    if search.failing is not None:
        for name, failures in search.failed_all.items():  # the shrunk case breaks all these
            props[name].failures = failures
            props[name].counterexample = shown(search.written) if search.written else None
    worst: dict[str, WorstCase] = {}
    for label, (value, case, result) in search.worst.items():
        metric, _, prop = WORST[label]
        directory = None
        if write_worst:
            directory = shown(_write_worst(tmp / "worst", label, prop, case, result,
                                           shown_root=out / "worst"))
        worst[label] = WorstCase(label, metric, value, case, directory)
    from trisearch.accessibility import components, components_text

    comps = components(space.acc)
    return MapVerification(space.search_map.name, search.examples, props, worst, search.bound,
                           search.cap, _fault_text(faults, drawn_failure),
                           [c.to_json() for c in comps] if len(comps) > 1 else [],
                           components_text(space.acc, has_starts=bool(space.search_map.starts)),
                           search.raised)


def _fault_text(faults: Faults | None, drawn: str | None) -> str:
    """The fault model of a verification in words ("" without faults)."""
    parts = [faults.describe()] if faults is not None and faults.active else []
    if drawn:
        parts.append(f"one drawn robot {'stays' if drawn == 'stay' else 'vanishes'} at a "
                     f"drawn loop")
    return "; ".join(parts)


def _with_records(case: Case, result: RunResult) -> RunResult:
    """The run with its loop records (a kernel run is re-run on the reference: the same run,
    as the differential property proves, and the one ``trisearch replay`` checks)."""
    if getattr(result, "records", None) is None:
        return run_case(case, engine="reference")
    return result


def _write_worst(root: Path, label: str, prop: str, case: Case, result: RunResult, *,
                 shown_root: Path | None = None) -> Path:
    """A replayable directory for a worst case (the property holds on it)."""
    from trisearch.verify.counterexample import write_counterexample

    result = _with_records(case, result)
    return write_counterexample(root, prop, case.search_map, case.params, result,
                                CHECKS[prop](case.search_map, result), algorithm=case.algorithm,
                                seed=case.seed, name=label.replace(" ", "-"),
                                shown_root=shown_root)
