"""What has been verified: the property record, the spec/ traceability, Markov or statistics.

* :func:`load_verification` reads the JSON that ``trisearch verify --json-out FILE`` writes
  (never invents a number: a missing file is reported as missing);
* :func:`load_spec` reads the ``[[item]]`` tables of ``spec/*.toml``;
* :func:`trace_items` joins the two: per paper item, its status and the outcome of each test
  that verifies it;
* :func:`exact_results` asks :mod:`trisearch.markov` for the exact chain of Theorem 3.1 where
  the state space is small enough (and Storm, when stormpy is installed);
* :func:`run_statistics` summarises Monte Carlo runs: means and 95 % confidence intervals.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from trisearch.algorithm.loop import STOP_REASONS
from trisearch.errors import InputError
from trisearch.io import bounded, loads_json, loads_toml, read_text, shown_path
from trisearch.verdict import clip

__all__ = ["PROPERTY_SPEC", "bootstrap_mean_ci", "exact_results", "load_spec",
           "load_verification", "outcome_ok", "record_from_verify", "run_statistics",
           "trace_items", "wilson"]

#: Test outcomes of the suites' record, and the verdicts of ``verify MAP`` (trisearch.verdict).
_OUTCOMES = ("passed", "failed", "skipped", "error", "holds", "fails", "not promised",
             "inconclusive")

#: The spec items each property of ``verify MAP`` bears on.
PROPERTY_SPEC = {"completeness": ["Theorem 3.1", "verify MAP (ours)", "verdicts (ours)"],
                 "collision-free-discrete": ["§3.1 step 4", "verify MAP (ours)",
                                             "verdicts (ours)"],
                 "collision-free-continuous": ["§3.3", "M.1", "verify MAP (ours)",
                                               "verdicts (ours)"],
                 "absorption": ["Theorem 3.1", "verify MAP (ours)", "verdicts (ours)"]}


def outcome_ok(outcome: str) -> bool | None:
    """How an outcome or verdict is coloured: True good (passed, holds), None neither
    (skipped, not promised, inconclusive, not run), False bad (failed, error, fails)."""
    if outcome in ("passed", "holds"):
        return True
    if outcome in ("failed", "error", "fails"):
        return False
    return None


def record_from_verify(doc: dict[str, Any], *, source: str, command: str = "",
                       seconds: float | None = None) -> dict[str, Any]:
    """The verification record (the suites' format, one "test" per property) of a
    ``trisearch verify MAP --json`` document: each property's verdict is its outcome."""
    tests = []
    for n, p in enumerate(doc.get("properties", [])):
        if not isinstance(p, dict) or not isinstance(p.get("property"), str) or \
                p.get("verdict") not in _OUTCOMES:
            raise InputError(f"{source}: properties[{n}] needs 'property' and a 'verdict' "
                             f"among holds, fails, not promised, inconclusive")
        ce = p.get("counterexample")
        counts = p.get("verdict_counts") or {}
        reason = str(p.get("reason") or "")
        tests.append({
            "nodeid": f"verify MAP: {p['property']}" + (f" ({clip(reason, 240)})" if reason
                                                         else ""),
            "property": p["property"],
            "outcome": p["verdict"], "spec": PROPERTY_SPEC.get(p["property"], []),
            "duration_s": 0.0, "examples": int(p.get("examples") or 0),
            "failed_examples": sum(int(v) for k, v in counts.items()
                                   if k != "holds" and isinstance(v, int)),
            "counterexamples": [ce] if isinstance(ce, str) else [],
            "message": reason})
    return {"profile": f"verify MAP ({doc.get('examples', '?')} examples)",
            "started": doc.get("started", "?"), "duration_s": seconds,
            "code_version": doc.get("code_version", "?"),
            "command": command or doc.get("command") or "trisearch verify MAP --json",
            "exit_status": doc.get("exit_status"), "verdict": doc.get("verdict"),
            "tests": tests, "verify_map": doc}
_REASON_KEYS = {text: key for key, text in STOP_REASONS.items()}


def load_verification(path: Path) -> dict[str, Any]:
    """The verification record at ``path``, checked for the fields the report uses."""
    data = loads_json(read_text(path, what="verification record"),
                      source=f"--verification {shown_path(path)}")
    if isinstance(data, dict) and isinstance(data.get("properties"), list) and \
            "verdict" in data and "tests" not in data:  # the output of verify MAP --json
        data = record_from_verify(data, source=f"--verification {shown_path(path)}")
    if not isinstance(data, dict) or not isinstance(data.get("tests"), list):
        raise InputError(f"--verification {path}: expected an object with a 'tests' list "
                         f"(the record of `trisearch verify --record FILE`) or the output of "
                         f"`trisearch verify MAP --json`")
    for n, t in enumerate(data["tests"]):
        if not isinstance(t, dict) or not isinstance(t.get("nodeid"), str):
            raise InputError(f"--verification {path}: tests[{n}] has no 'nodeid'")
        if t.get("outcome") not in _OUTCOMES:
            raise InputError(f"--verification {path}: tests[{n}] ({bounded(t['nodeid'])}): "
                             f"outcome {bounded(t.get('outcome'))} is not one of "
                             f"{', '.join(_OUTCOMES)}")
        for key in ("spec", "counterexamples"):
            if not isinstance(t.get(key, []), list):
                raise InputError(f"--verification {path}: tests[{n}].{key} is not a list")
    return data


def load_spec(spec_dir: Path) -> list[dict[str, Any]]:
    """Every ``[[item]]`` of ``spec_dir/*.toml`` (with ``_file``), in file order."""
    items: list[dict[str, Any]] = []
    for path in sorted(spec_dir.glob("*.toml")):
        data = loads_toml(read_text(path, what="spec file"), source=shown_path(path))
        listed = data.get("item", [])
        if not isinstance(listed, list):
            raise InputError(f"{shown_path(path)}: 'item' must be an array of tables "
                             f"([[item]]), got {bounded(listed)}")
        for n, item in enumerate(listed):
            if isinstance(item, dict) and "id" in item:
                for key in ("verified_by", "implemented_by"):
                    if not isinstance(item.get(key, []), list):
                        raise InputError(f"{shown_path(path)}: item {n} ({bounded(item['id'])})"
                                         f": '{key}' must be a list, got "
                                         f"{bounded(item[key])}")
                items.append({**item, "id": str(item["id"]), "_file": path.name})
    return items


def trace_items(items: Sequence[dict[str, Any]],
                verification: dict[str, Any] | None) -> list[dict[str, Any]]:
    """Per spec item: id, section, statement, implemented_by, status, and its tests — those
    in ``verified_by`` and those the verification record tags with the id — each with its
    outcome in the record (``None`` when the record does not include it)."""
    tests = verification.get("tests", []) if verification else []
    by_node = {t["nodeid"]: t for t in tests}
    rows = []
    for it in items:
        names = [str(v) for v in it.get("verified_by", [])]
        for t in tests:
            if it["id"] in (t.get("spec") or []) and t["nodeid"] not in names:
                names.append(t["nodeid"])
        checks = [(n, by_node[n]["outcome"] if n in by_node else None) for n in names]
        ran = [o for _, o in checks if o is not None]
        if not ran:
            verdict = "not in the record"
        elif any(outcome_ok(o) is False for o in ran):
            verdict = "FAILED"
        elif all(outcome_ok(o) for o in ran):
            verdict = "passed"
        elif any(o in ("not promised", "inconclusive") for o in ran):
            verdict = "; ".join(sorted({o for o in ran if o in ("not promised",
                                                                "inconclusive")}))
        else:
            verdict = "partly skipped"
        rows.append({
            "id": it["id"], "section": it.get("section", ""), "file": it.get("_file", ""),
            "statement": " ".join(str(it.get("statement", "")).split()),
            "implemented_by": [str(x) for x in it.get("implemented_by", [])],
            "status": it.get("status", "?"), "pending_issue": it.get("pending_issue"),
            "tests": checks, "verdict": verdict,
        })
    return rows


def wilson(k: int, n: int) -> tuple[float, float] | None:
    """95 % Wilson interval for a proportion k / n."""
    if n <= 0:
        return None
    z = 1.96
    p = k / n
    den = 1 + z * z / n
    mid = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, mid - half), min(1.0, mid + half))


#: Resamples of the bootstrap intervals (fixed generator seed: the report is reproducible).
BOOTSTRAP_RESAMPLES = 4000


def bootstrap_mean_ci(xs: Sequence[float], *, level: float = 0.95,
                      resamples: int = BOOTSTRAP_RESAMPLES) -> tuple[float, float] | None:
    """Percentile bootstrap interval of the mean (``None`` for fewer than two values).

    Search times are positive and skewed; a Student t interval then reaches below zero
    (issue 14 saw ``[-208.7, 2.466e+04]`` loops).  The bootstrap interval is made of means of
    resamples of the data, so it always lies within ``[min(xs), max(xs)]``.

    >>> lo, hi = bootstrap_mean_ci([1.0, 1.0, 1.0, 1.0, 100.0])
    >>> 1.0 <= lo <= hi <= 100.0
    True
    """
    import numpy as np

    n = len(xs)
    if n < 2:
        return None
    data = np.asarray(xs, dtype=float)
    rng = np.random.default_rng(20260101)
    means = data[rng.integers(0, n, size=(resamples, n))].mean(axis=1)
    tail = (1.0 - level) / 2.0 * 100.0
    lo, hi = np.percentile(means, [tail, 100.0 - tail])
    return float(max(lo, data.min())), float(min(hi, data.max()))


def _mean_ci(xs: Sequence[float]) -> tuple[float, float, tuple[float, float] | None]:
    n = len(xs)
    mean = sum(xs) / n
    if n < 2:
        return mean, 0.0, None
    sd = math.sqrt(sum((x - mean) ** 2 for x in xs) / (n - 1))
    return mean, sd, bootstrap_mean_ci(xs)


def run_statistics(runs: Sequence[Any], finals: Sequence[float]) -> dict[str, Any]:
    """Monte Carlo summary of runs of one (algorithm, robots): loops and seconds (mean, SD,
    95 % percentile bootstrap interval, which respects the data's range), terminated and
    all-targets-found proportions (95 % Wilson), coverage."""
    n = len(runs)
    ml, sl, cl = _mean_ci([float(r.loops) for r in runs])
    ms, ss, cs = _mean_ci([float(r.search_time) for r in runs])
    term = sum(1 for r in runs if r.terminated)
    found = sum(1 for r in runs if len(r.targets_found) == r.targets_total)
    collisions = sum(int(r.collisions.get("total", 0)) for r in runs)
    return {
        "algorithm": runs[0].algorithm, "robots": runs[0].robots, "n": n,
        "seeds": [r.seed for r in runs],
        "mean_loops": ml, "sd_loops": sl, "ci_loops": cl,
        "mean_seconds": ms, "sd_seconds": ss, "ci_seconds": cs,
        "terminated": term, "ci_terminated": wilson(term, n),
        "all_found": found, "ci_all_found": wilson(found, n),
        "collisions": collisions,
        "mean_final_coverage": sum(finals) / n if n else 0.0,
        "min_final_coverage": min(finals) if finals else 0.0,
        "stop_reasons": sorted({_REASON_KEYS.get(r.reason, r.reason) for r in runs}),
    }


def exact_results(world: Any, configs: Sequence[tuple[str, int]], *, situation: int,
                  max_states: int, max_seconds: float) -> dict[str, Any]:
    """The exact chain (Theorem 3.1) per (algorithm, robots) where it is small enough.

    Returns ``{"available": bool, "why": str, "storm": str, "results": {(alg, m): {...}}}``;
    each result has ``exact`` (the analysis as a dict) or ``too_large`` (the reason), and
    ``storm`` (Storm's values) where stormpy is installed.  Configurations are tried by
    robot count, then algorithm; once one chain passes the limit, those with as many robots
    or more are not tried (they would take the time limit each, for the same answer).
    """
    try:
        from trisearch.markov import (
            StateSpaceTooLarge,
            StormUnavailable,
            analyse,
            build_chain,
            storm_check,
        )
    except ImportError as exc:
        return {"available": False, "why": f"trisearch.markov is not importable ({exc})",
                "storm": "", "results": {}}
    try:
        import stormpy  # noqa: F401

        storm = f"stormpy {getattr(sys.modules['stormpy'], '__version__', '?')}"
    except ImportError:
        storm = ""
    out: dict[tuple[str, int], dict[str, Any]] = {}
    first_failure: tuple[str, int] | None = None
    for alg, m in sorted(configs, key=lambda c: (c[1], c[0])):
        if first_failure is not None and m >= first_failure[1]:
            a0, m0 = first_failure
            out[(alg, m)] = {"too_large": f"not tried: the {a0.upper()} chain with {m0} "
                             f"robot(s) on this map already passed the limit"}
            continue
        try:
            chain = build_chain(world, robots=m, algorithm=alg, situation=situation,
                                max_states=max_states, max_seconds=max_seconds)
        except StateSpaceTooLarge as exc:
            first_failure = first_failure or (alg, m)
            out[(alg, m)] = {"too_large": str(exc)}
            continue
        a = analyse(chain, distribution=False)
        res: dict[str, Any] = {"exact": a.to_dict(), "build_seconds": chain.seconds}
        if storm:
            try:
                res["storm"] = storm_check(chain).to_dict()
            except StormUnavailable as exc:  # pragma: no cover - stormpy half-installed
                res["storm_error"] = str(exc)
            except Exception as exc:  # noqa: BLE001 - report, never crash the page
                res["storm_error"] = f"{type(exc).__name__}: {exc}"
        out[(alg, m)] = res
    return {"available": True, "why": "", "storm": storm, "results": out}
