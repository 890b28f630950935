"""The Correctness part of a report page: property runs, exact and statistical results, spec.

Split out of :mod:`trisearch.report.sections` (which assembles the page); each function takes
the build's :class:`~trisearch.report.context.Context` and returns its blocks.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from trisearch.algorithm.loop import STOP_REASONS
from trisearch.report import correctness
from trisearch.report.context import Context
from trisearch.report.numbers import ci as _ci
from trisearch.report.numbers import fmt as _fmt
from trisearch.report.page import Code, CodeBlock, Figure, Heading, Link, Para, Status, Table

__all__ = ["exact_blocks", "property_blocks", "spec_blocks"]


def property_blocks(ctx: Context) -> list[Any]:
    """The property runs (the verification record)."""
    search_map, params, opts, acc, results = ctx.unpack_map()
    world, runs, curves, stats, exact = ctx.unpack_runs()
    verification, verification_path, spec_items, spec_dir, out = ctx.unpack_records()
    configs, failed, command, sit, map_arg, par_sp = ctx.unpack_words()
    blocks: list[Any] = []
    blocks.append(Heading(3, "Property runs", "properties"))
    counterexample_dirs = ctx.counterexample_dirs
    if verification is None:
        default = "reports/verification.json"
        blocks.append(Para([Status("No verification record was given", None),
                            f" (no --verification FILE given and {default} does not exist), "
                            "so no property result is shown. Produce it with:"]))
        blocks.append(CodeBlock(f"trisearch verify --json-out {default}\n{command} "
                                f"--verification {default}"))
    else:
        tests = verification["tests"]
        nf = sum(1 for t in tests if t["outcome"] in ("failed", "error"))
        blocks.append(Figure("images/properties.png", "property test outcomes",
                             "Examples tried per property test, coloured by outcome.",
                             [str(verification.get("command", "trisearch verify"))]))
        blocks.append(Para([
            f"From {verification_path}: profile {verification.get('profile', '?')}, started "
            f"{verification.get('started', '?')}, {_fmt(verification.get('duration_s'))} s, "
            f"code version {verification.get('code_version', '?')}; ",
            Status(f"{nf} failed", nf == 0), f" of {len(tests)} tests. Command: ",
            Code(str(verification.get("command", "?"))), "."]))
        rows = []
        for t in tests:
            o = t["outcome"]
            expected = o == "passed" and (t.get("failed_examples") or 0) > 0
            links = _counterexample_links(t.get("counterexamples") or [], opts.repo_root,
                                          out, counterexample_dirs, expected=expected)
            rows.append([Code(t["nodeid"]), ", ".join(t.get("spec") or []),
                         Status("passed: its failures are expected (the suite-can-fail "
                                "check)" if expected else o, correctness.outcome_ok(o)),
                         _fmt(t.get("examples")), _fmt(t.get("failed_examples")),
                         _fmt(t.get("duration_s"), 3), links or ""])
        blocks.append(Table(["test", "spec", "outcome", "examples", "failed examples",
                             "seconds", "counterexample directories"], rows,
                            numeric=(3, 4, 5),
                            caption=["Links open the counterexample directories (replay one "
                                     "with ", Code("trisearch replay DIR"),
                                     "); a property keeps only its last, most shrunk "
                                     "counterexample, so the earlier ones are counted, not "
                                     "linked, and temporary directories are not kept."]))
    return blocks


def _counterexample_links(dirs: list[str], root: Path, out: Path, seen: list[str], *,
                          expected: bool = False) -> list[Any]:
    """Relative links to the counterexample directories that exist; the others counted.

    For a test whose failures are expected (the suite-can-fail check), a directory outside
    the repository is a test's temporary one: counted, never linked (its path is not shown)."""
    links: list[Any] = []
    gone = temporary = 0
    for d in dirs:
        p = Path(d)
        absp = p if p.is_absolute() else root / p
        outside = p.is_absolute() and not p.resolve().is_relative_to(root.resolve())
        if not absp.exists() or (expected and outside):
            if p.is_absolute():
                temporary += 1  # a test's temporary directory: its path is not shown
            else:
                gone += 1
            continue
        seen.append(str(d))
        if links:
            links.append(" ")
        links.append(Link(p.name or str(d), os.path.relpath(absp, out.resolve())))
    notes = []
    if gone:
        notes.append(f"{gone} less shrunk, replaced")
    if temporary:
        notes.append(f"{temporary} in a temporary directory, not kept")
    if notes:
        links.append(("; " if links else "") + ", ".join(notes))
    return links


def exact_blocks(ctx: Context) -> list[Any]:
    """Exact (Markov) and statistical results."""
    blocks: list[Any] = [Heading(3, "Exact (Markov) and statistical results", "markov")]
    if ctx.runs:
        blocks.append(Figure(
            "images/search-time.png", "search time", "Mean search time of the runs above "
            "with 95 % confidence intervals (Student t); crosses: the exact E[T] of the "
            "Markov chain where it was computed.", [ctx.command]))
    if not ctx.exact["available"]:
        blocks.append(Para([Status("Exact results not available", None), ": ",
                            ctx.exact["why"], "."]))
    else:
        blocks.append(_markov_table(ctx))
    if ctx.runs:
        blocks.append(_statistics_table(ctx))
    return blocks


def _markov_row(alg: str, m: int, res: dict[str, Any]) -> list[Any]:
    if "exact" not in res:
        return [alg.upper(), str(m), "–", Status("too large", None), "–", "–", "–",
                res.get("too_large", "")]
    e = res["exact"]
    st = res.get("storm")
    storm_txt = (f"E[T] {_fmt(st['expected_loops'], 10)}, P(absorbed) "
                 f"{_fmt(st['absorption_probability'], 10)}" if st else
                 res.get("storm_error", "stormpy not installed"))
    sd = math.sqrt(e["variance"]) if isinstance(e["variance"], float) else e["variance"]
    return [alg.upper(), str(m), str(e["states"]),
            Status(_fmt(e["absorbing_with_probability_1"]), e["absorbing_with_probability_1"]),
            _fmt(e["success_probability"], 10), _fmt(e["expected_loops"], 10), _fmt(sd, 6),
            storm_txt]


def _markov_table(ctx: Context) -> Table:
    opts, exact = ctx.opts, ctx.exact
    rows = [_markov_row(alg, m, exact["results"].get((alg, m), {})) for alg, m in ctx.configs]
    return Table(
        ["algorithm", "robots", "states", "absorbed w.p. 1", "P(all targets found)",
         "E[T] (loops)", "SD[T]", "Storm"], rows,
        caption=f"The exact chain of Theorem 3.1 (trisearch.markov, situation {ctx.sit}), "
        f"tried with at most {opts.markov_max_states} states and "
        f"{opts.markov_max_seconds:g} s each; "
        "raise them with --markov-max-states / --markov-max-seconds; "
        + (f"every chain built is checked again with Storm ({exact['storm']})."
           if exact["storm"] else
           "Storm is not installed (pip install stormpy), so no cross-check."),
        numeric=(2, 4, 5, 6))


def _statistics_table(ctx: Context) -> Table:
    stats = ctx.stats
    rows = []
    for k in ctx.configs:
        s = stats[k]
        rows.append([s["algorithm"].upper(), str(s["robots"]), str(s["n"]),
                     f"{s['mean_loops']:.4g}", _ci(s["ci_loops"]),
                     f"{s['mean_seconds']:.4g}", _ci(s["ci_seconds"]),
                     Status(f"{s['terminated']}/{s['n']}", s["terminated"] == s["n"]),
                     _ci(s["ci_terminated"], 3),
                     Status(f"{s['all_found']}/{s['n']}", s["all_found"] == s["n"]),
                     Status(str(s["collisions"]), s["collisions"] == 0),
                     "; ".join(s["stop_reasons"])])
    return Table(
        ["algorithm", "robots", "runs", "mean loops", "95 % CI", "mean s", "95 % CI",
         "terminated", "95 % CI (Wilson)", "all targets found", "collisions",
         "stop reasons"], rows,
        caption=f"Monte Carlo results of the runs above (situation {ctx.sit}, seeds "
        f"0–{ctx.opts.seeds - 1}). Stop reasons: " + "; ".join(
            f"{k}: {v}" for k, v in STOP_REASONS.items()
            if any(k in s["stop_reasons"] for s in stats.values())) + ".",
        numeric=(2, 3, 5))


def spec_blocks(ctx: Context) -> list[Any]:
    """The spec traceability table."""
    search_map, params, opts, acc, results = ctx.unpack_map()
    world, runs, curves, stats, exact = ctx.unpack_runs()
    verification, verification_path, spec_items, spec_dir, out = ctx.unpack_records()
    configs, failed, command, sit, map_arg, par_sp = ctx.unpack_words()
    blocks: list[Any] = []
    blocks.append(Heading(3, "Spec traceability", "spec"))
    if spec_items is None:
        blocks.append(Para([Status("No spec/ directory found", None),
                            f" (looked for {spec_dir}); run the report from a checkout of "
                            "the repository or pass --spec DIR."]))
    else:
        trace = ctx.trace = correctness.trace_items(spec_items, verification)
        ncomplete = sum(1 for t in trace if t["status"] == "complete")
        rows = []
        for t in trace:
            tests_cell: list[Any] = []
            for name, o in t["tests"]:
                if tests_cell:
                    tests_cell.append("; ")
                tests_cell += [Code(name), " ", Status(o or "not run here",
                                                       correctness.outcome_ok(o or ""))]
            status = Status(t["status"], t["status"] == "complete") if t["status"] in (
                "complete", "pending") else Status(str(t["status"]), None)
            pend = f" (issue {t['pending_issue']})" if t["pending_issue"] else ""
            impl: list[Any] = []
            for name in t["implemented_by"]:
                if impl:
                    impl.append(", ")
                impl.append(Code(name))
            rows.append([t["id"], [status, pend],
                         Status(t["verdict"], True if t["verdict"] == "passed"
                                else False if t["verdict"] == "FAILED" else None),
                         t["statement"], impl, tests_cell])
        blocks.append(Table(
            ["item", "status", "verification", "statement", "implemented by",
             "verified by (outcome in the record)"], rows,
            caption=f"{len(trace)} items from {spec_dir}: {ncomplete} complete, "
            f"{len(trace) - ncomplete} pending."))
    return blocks


