"""Per-test counts of property examples, filled by the suites, read by the pytest plugin."""

from __future__ import annotations

import os
from collections import defaultdict

__all__ = ["COUNTS", "current_test", "record_example"]

#: nodeid -> {"examples": int, "failed_examples": int, "counterexamples": [dir, ...]}
COUNTS: dict[str, dict] = defaultdict(lambda: {"examples": 0, "failed_examples": 0,
                                               "counterexamples": []})


def current_test() -> str:
    """The node id of the running pytest test ('' outside pytest)."""
    return os.environ.get("PYTEST_CURRENT_TEST", "").rsplit(" (", 1)[0]


def record_example(failed: bool, counterexample: str | None = None) -> None:
    """Count one executed example of the current test."""
    c = COUNTS[current_test()]
    c["examples"] += 1
    if failed:
        c["failed_examples"] += 1
    if counterexample and counterexample not in c["counterexamples"]:
        c["counterexamples"].append(counterexample)
