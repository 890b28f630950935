"""The report's guarantees: ``trisearch smc`` on each configuration of the report.

For every (algorithm, robots) of the page, the property ``P>=0.9 [F<=k "done"]`` is checked by
Wald's SPRT (alpha = beta = 0.01, indifference region 0.9 +- 0.05, at most
:data:`MAX_RUNS` runs) on the compiled kernel, with k twice the most loops of the report's own
runs of that configuration, rounded up to a multiple of 50.  One table: property, verdict,
estimate, interval, runs, and the ``trisearch smc`` command that gives the same numbers.
"""

from __future__ import annotations

import math
import shlex
from typing import Any

from trisearch.errors import InputError
from trisearch.report.numbers import fmt as _fmt
from trisearch.report.page import Code, Heading, Para, Status, Table

__all__ = ["compute_guarantees", "guarantee_blocks"]

#: The run budget of each check, and the test's parameters.
MAX_RUNS = 2000
ALPHA = BETA = 0.01
DELTA = 0.05
THRESHOLD = 0.9


def _property(ctx: Any, alg: str, m: int) -> str | None:
    runs = ctx.runs.get((alg, m))
    if not runs:
        return None
    k = 50 * math.ceil(2 * max(max(r.loops for r in runs), 1) / 50)
    return f'P>={THRESHOLD:g} [F<={k} "done"]'


def compute_guarantees(ctx: Any) -> list[dict[str, Any]]:
    """One statistical check per configuration that has runs (module docstring)."""
    from trisearch.smc import SmcSettings, check_property, parse_property

    settings = SmcSettings(alpha=ALPHA, beta=BETA, delta=DELTA, max_runs=MAX_RUNS)
    out = []
    for alg, m in ctx.configs:
        text = _property(ctx, alg, m)
        if text is None:
            continue
        row: dict[str, Any] = {"algorithm": alg, "robots": m, "property": text,
                               "command": _command(ctx, alg, m, text)}
        try:
            r = check_property(ctx.search_map, ctx.params, parse_property(text),
                               settings=settings, algorithm=alg, robots=m,
                               situation=ctx.opts.situation)
        except InputError as exc:
            row["error"] = str(exc)
        else:
            row.update(verdict=r.verdict, estimate=r.estimate, interval=list(r.interval),
                       runs=r.runs)
        out.append(row)
    return out


def _command(ctx: Any, alg: str, m: int, text: str) -> str:
    return (f"trisearch smc {ctx.map_arg}{ctx.par_sp} --algorithm {alg} --robots {m} "
            f"--situation {ctx.opts.situation} --property {shlex.quote(text)} --alpha {ALPHA:g} "
            f"--beta {BETA:g} --delta {DELTA:g} --max-runs {MAX_RUNS}")


def guarantee_blocks(ctx: Any) -> list[Any]:
    """The guarantees table (nothing when no configuration has runs)."""
    rows = getattr(ctx, "guarantees", None)
    if not rows:
        return []
    blocks: list[Any] = [Heading(3, "Statistical guarantees", "guarantees"), Para(
        f"trisearch smc on each configuration: Wald's sequential test of the property with "
        f"alpha = beta = {ALPHA:g} and indifference region {THRESHOLD:g} ± {DELTA:g} (it "
        f"answers fails with probability <= {ALPHA:g} when the truth is >= "
        f"{THRESHOLD + DELTA:g}, holds with probability <= {BETA:g} when it is <= "
        f"{THRESHOLD - DELTA:g}); k is twice the most loops of this report's runs of the "
        f"configuration, rounded up to 50; the interval is Clopper–Pearson at 99 % of the "
        f"runs used (not corrected for the sequential stop); at most {MAX_RUNS} runs.")]
    table = []
    for g in rows:
        if "error" in g:
            table.append([g["algorithm"].upper(), str(g["robots"]), g["property"],
                          Status("not checked", None), "–", "–", g["error"][:120]])
            continue
        lo, hi = g["interval"]
        verdict = g["verdict"]
        table.append([g["algorithm"].upper(), str(g["robots"]), g["property"],
                      Status(verdict, True if verdict == "holds" else
                             False if verdict == "fails" else None),
                      _fmt(g["estimate"], 4), f"[{_fmt(lo, 4)}, {_fmt(hi, 4)}]",
                      str(g["runs"])])
    blocks.append(Table(["algorithm", "robots", "property", "verdict", "estimate",
                         "interval", "runs"], table, ["The first row again: ",
                                                      Code(rows[0]["command"])], (4, 6)))
    return blocks
