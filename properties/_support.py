"""Shared machinery of the property suites: run a search, check a property, and on failure
write a counterexample report (only the last, i.e. shrunk, example of each property is kept).

Reports go to ``$TRISEARCH_COUNTEREXAMPLES`` (default ``reports/counterexamples``).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from trisearch.algorithm.faults import Faults
from trisearch.algorithm.loop import RunResult, simulate
from trisearch.strategies import Environment
from trisearch.verify.cases import simulator
from trisearch.verify.checks import CHECKS
from trisearch.verify.counterexample import write_counterexample
from trisearch.verify.counters import record_example

ROOT = Path(__file__).resolve().parent.parent


def n_examples(ci: int) -> int:
    """Examples for a property: ``ci`` in the default profile, at least 1000 (50 x ci) in the
    ``thorough`` one (any profile whose max_examples exceeds 100)."""
    from hypothesis import settings

    return max(1000, 50 * ci) if settings.default.max_examples > 100 else ci
_LAST: dict[tuple[str, str], Path] = {}


def report_root() -> Path:
    return Path(os.environ.get("TRISEARCH_COUNTEREXAMPLES", ROOT / "reports" / "counterexamples"))


def run_env(env: Environment, algorithm: str, situation: int, seed: int,
            max_loops: int | None = None, faults: Faults | None = None) -> RunResult:
    """One run on the engine named by ``$TRISEARCH_ENGINE`` (default: the reference), faults
    included: both engines simulate them alike (the kernel's faults are proven equal by
    properties/test_differential.py)."""
    run = simulate if not os.environ.get("TRISEARCH_ENGINE") else simulator()
    return run(env.search_map, env.params, algorithm=algorithm, robots=env.robots,
               situation=situation, seed=seed, max_loops=max_loops, faults=faults)


def check_property(prop: str, env: Environment, algorithm: str, situation: int, seed: int, *,
                   root: Path | None = None, max_loops: int | None = None,
                   result: RunResult | None = None, faults: Faults | None = None
                   ) -> RunResult:
    """Run (unless ``result`` is given) and check ``prop``; on failure write the report and
    raise AssertionError."""
    result = result if result is not None else run_env(env, algorithm, situation, seed,
                                                       max_loops, faults)
    failures = CHECKS[prop](env.search_map, result)
    if not failures:
        record_example(False)
    if failures:
        where = root or report_root()
        key = (str(where), prop)
        previous = _LAST.get(key)
        if getattr(result, "records", None) is None:  # a kernel run: its trace is the
            # reference's, the same run (properties/test_differential.py)
            result = simulate(env.search_map, env.params, algorithm=algorithm,
                              robots=env.robots, situation=situation, seed=seed,
                              max_loops=max_loops, faults=faults)
        path = write_counterexample(where, prop, env.search_map, env.params, result, failures,
                                    algorithm=algorithm, seed=seed)
        if previous is not None and previous != path and previous.exists():
            shutil.rmtree(previous)  # an earlier, less shrunk example of this run
        _LAST[key] = path
        record_example(True, str(path.relative_to(ROOT)) if path.is_relative_to(ROOT)
                       else str(path))
        raise AssertionError(f"{prop} fails ({path}): " + "; ".join(failures))
    return result
