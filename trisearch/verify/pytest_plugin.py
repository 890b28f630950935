"""A pytest plugin that writes the verification record read by ``trisearch report``.

Enable with ``-p trisearch.verify.pytest_plugin`` and set ``TRISEARCH_VERIFY_JSON`` to the
output path (``trisearch verify`` does both).  One entry per test: node id, the spec ids of its
``@pytest.mark.spec`` marker, outcome, duration, how many examples it executed (counted by the
suites through :mod:`trisearch.verify.counters`), failed examples and counterexample dirs.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any

import pytest

from trisearch import __version__
from trisearch.verify.counters import COUNTS

_RESULTS: dict[str, dict[str, Any]] = {}
_START = [0.0, ""]


def pytest_sessionstart(session: pytest.Session) -> None:
    _START[0] = time.time()
    _START[1] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


def pytest_runtest_logreport(report: pytest.TestReport) -> None:
    entry = _RESULTS.setdefault(report.nodeid, {"nodeid": report.nodeid, "outcome": "passed",
                                                "duration_s": 0.0, "spec": []})
    entry["duration_s"] += report.duration
    if report.failed:
        entry["outcome"] = "failed"
    elif entry["outcome"] != "failed":
        if report.skipped:
            entry["outcome"] = "skipped"
        elif report.when == "call":
            entry["outcome"] = "passed"
    if report.failed and report.when == "call":
        entry["message"] = str(report.longrepr).splitlines()[-1][:500] if report.longrepr else ""


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        ids: list[str] = []
        for mark in item.iter_markers("spec"):
            ids.extend(str(a) for a in mark.args)
        _RESULTS.setdefault(item.nodeid, {"nodeid": item.nodeid, "outcome": "not run",
                                          "duration_s": 0.0, "spec": []})["spec"] = ids


def pytest_deselected(items: list[pytest.Item]) -> None:
    for item in items:
        _RESULTS.pop(item.nodeid, None)


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    out = os.environ.get("TRISEARCH_VERIFY_JSON")
    if not out:
        return
    tests = []
    for nodeid, entry in sorted(_RESULTS.items()):
        c = COUNTS.get(nodeid, {"examples": 0, "failed_examples": 0, "counterexamples": []})
        tests.append({**entry, "duration_s": round(entry["duration_s"], 3),
                      "examples": c["examples"], "failed_examples": c["failed_examples"],
                      "counterexamples": c["counterexamples"]})
    doc = {"profile": os.environ.get("HYPOTHESIS_PROFILE", "ci"), "started": _START[1],
           "duration_s": round(time.time() - _START[0], 3), "code_version": __version__,
           "command": os.environ.get("TRISEARCH_VERIFY_COMMAND", "pytest"),
           "exit_status": int(exitstatus), "tests": tests}
    path = Path(out)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(doc, indent=1))
    tmp.replace(path)
