"""The blocks of a report page, section by section, and its numbers (report.json).

Each function takes the :class:`Context` of one build (the map, the checks, the runs and
their curves, statistics, exact results, the verification record and the spec) and returns
the blocks of one part of the page (:mod:`trisearch.report.page`).
"""

from __future__ import annotations

import platform
import time
from typing import Any

import numpy as np

from trisearch.params import PARAM_DOCS
from trisearch.report import correctness
from trisearch.report.context import Context
from trisearch.report.correctness_blocks import (
    _counterexample_links,  # noqa: F401 - re-exported (tests reach it here)
    exact_blocks,
    property_blocks,
    spec_blocks,
)
from trisearch.report.guarantees import guarantee_blocks
from trisearch.report.numbers import fmt as _fmt
from trisearch.report.page import (
    Code,
    CodeBlock,
    Figure,
    Heading,
    Nav,
    Para,
    Player,
    Status,
    Table,
    Warning,
)

__all__ = ["SECTIONS", "THRESHOLDS", "Context", "coverage_blocks", "exact_blocks", "map_blocks",
           "page_blocks", "player_blocks", "property_blocks", "provenance_blocks",
           "spec_blocks", "summary_blocks", "summary_json"]

#: Section ids and titles, in page order.
SECTIONS = (("summary", "Summary"), ("map", "The map and its assumptions"),
            ("coverage", "Coverage"), ("correctness", "Correctness"),
            ("provenance", "Parameters, code version and commands"))

THRESHOLDS = (0.5, 0.9, 0.99, 1.0)


def _lib_versions() -> str:
    import matplotlib
    import networkx
    import numpy
    import shapely

    return (f"Python {platform.python_version()}, numpy {numpy.__version__}, shapely "
            f"{shapely.__version__}, networkx {networkx.__version__}, matplotlib "
            f"{matplotlib.__version__}")


def page_blocks(ctx: Context) -> tuple[str, list[Any]]:
    """The page's title and every block, in order."""
    title = f"trisearch report: {ctx.search_map.name}"
    blocks: list[Any] = [Heading(1, title, "top"), Nav([(t, i) for i, t in SECTIONS])]
    blocks += summary_blocks(ctx) + map_blocks(ctx) + coverage_blocks(ctx)
    blocks += player_blocks(ctx)
    blocks += [Heading(2, "Correctness", "correctness")]
    blocks += property_blocks(ctx) + exact_blocks(ctx) + guarantee_blocks(ctx)
    blocks += spec_blocks(ctx)
    blocks += provenance_blocks(ctx)
    return title, blocks


def player_blocks(ctx: Context) -> list[Any]:
    """One embedded HTML player per algorithm (seed 0 of one robot count)."""
    if not ctx.players:
        return []
    blocks: list[Any] = [Heading(3, "Watch a run", "players"), Para(
        "Each player replays seed 0 of one configuration: play, pause, step a loop, or drag "
        "the loop slider; the robots are discs of radius r_rob drawn to scale, moving in "
        "continuous time along the §3.3 motion profiles (rotate, then a trapezoidal "
        "translation); tick the boxes to draw the sensing range r_so and the communication "
        "range r_c. Visited vertices fill in; found targets light up.")]
    for p in ctx.players:
        if p.get("omitted"):
            blocks.append(Para([Status(f"{p['algorithm'].upper()}×{p['robots']}: no player",
                                       None), f" ({p['omitted']})."]))
            continue
        blocks.append(Player(p["file"], f"{p['algorithm'].upper()}, {p['robots']} robots, "
                             f"seed 0", f"{p['algorithm'].upper()} with {p['robots']} "
                             f"robot(s), situation {ctx.sit}, seed 0: {p['loops']} loops.",
                             height=int(p["height"]), commands=[p["command"]]))
    return blocks


def summary_blocks(ctx: Context) -> list[Any]:
    """The title, the warnings and the Summary section."""
    search_map, params, opts, acc, results = ctx.unpack_map()
    world, runs, curves, stats, exact = ctx.unpack_runs()
    verification, verification_path, spec_items, spec_dir, out = ctx.unpack_records()
    configs, failed, command, sit, map_arg, par_sp = ctx.unpack_words()
    blocks: list[Any] = []
    if failed:
        blocks.append(Warning([
            f"This map fails {len(failed)} of its {len(results)} assumption checks (",
            ", ".join(f"Ass. {r.id}" if r.id != "coverage" else "coverage certificate"
                      for r in failed),
            "). The paper's guarantees (Theorem 3.1: the search terminates with every target "
            "found; every point of A_d sensed) are not promised here; the results below are "
            "what the implementation does anyway. Violations are drawn on the map."]))
    if ctx.world_error:
        blocks.append(Warning(["No search could be run on this map: ", ctx.world_error]))
    blocks.append(Heading(2, "Summary", "summary"))
    held = len(results) - len(failed)
    ok_all = not failed
    summ: list[Any] = [
        f"Map {search_map.name}",
        f" ({search_map.source})" if search_map.source else "",
        f": {len(acc.V_a)} accessible vertices (V_a), {len(search_map.targets)} target(s), "
        f"A_d = {search_map.free_space.area:.6g} m². Assumptions: ",
        Status(f"{held}/{len(results)} hold", ok_all), ". "]
    if runs:
        best = []
        for m in opts.robots:
            for alg in opts.algorithms:
                s = stats[(alg, m)]
                best.append(f"{alg.upper()}×{m}: {s['mean_loops']:.4g} loops")
        summ.append(f"Searches (situation {sit}, {opts.seeds} seed(s) each): mean "
                    + "; ".join(best) + ". ")
    if verification is None:
        summ.append(Status("No verification record", None))
        summ.append(" (see Correctness). ")
    elif verification.get("verdict"):  # verify MAP on this map (trisearch.verdict's words)
        summ += ["Verified on this map: ", Status(str(verification["verdict"]),
                                                  correctness.outcome_ok(verification["verdict"])),
                 " (" + "; ".join(f"{t.get('property', t['nodeid'])} {t['outcome']}"
                                  for t in verification["tests"]) + "; see Correctness). "]
    else:
        tests = verification["tests"]
        nf = sum(1 for t in tests if correctness.outcome_ok(t["outcome"]) is False)
        npass = sum(1 for t in tests if correctness.outcome_ok(t["outcome"]))
        summ += ["Property tests: ", Status(f"{npass} passed", None if npass < len(tests)
                                            else True), ", ",
                 Status(f"{nf} failed", nf == 0),
                 f", {len(tests) - npass - nf} skipped (profile "
                 f"{verification.get('profile', '?')}). "]
    blocks.append(Para(summ))
    return blocks


def map_blocks(ctx: Context) -> list[Any]:
    """The map section: the picture and the assumption table."""
    search_map, params, opts, acc, results = ctx.unpack_map()
    world, runs, curves, stats, exact = ctx.unpack_runs()
    verification, verification_path, spec_items, spec_dir, out = ctx.unpack_records()
    configs, failed, command, sit, map_arg, par_sp = ctx.unpack_words()
    blocks: list[Any] = []
    blocks.append(Heading(2, "The map and its assumptions", "map"))
    check_cmd = f"trisearch check {map_arg}{par_sp} --plot map.png"
    blocks.append(Figure(
        "images/map.png", f"map {search_map.name} with its violations",
        ["The area A (white), obstacles (black), grid vertices in A_d (grey), the accessible "
         "vertices V_a (blue), starts (green squares), targets (orange stars) and every "
         "violated assumption drawn where it fails."
         + (" The map has no start points: the runs use the "
            f"{max(opts.robots)} accessible vertices nearest the bottom-right corner "
            "(drawn as starts)."
            if world is not None and world.starts_generated else "")],
        [check_cmd]))
    held = len(results) - len(failed)
    rows = []
    for r in results:
        unit = getattr(r, "unit", "") or ""
        rows.append([Code(r.id), r.name, Status("holds" if r.holds else "VIOLATED", r.holds),
                     _fmt(r.measured), _fmt(r.required), unit,
                     str(len(r.witnesses)) if r.witnesses else "", r.detail])
    blocks.append(Table(["check", "what", "verdict", "measured", "required", "unit",
                         "places", "detail"], rows,
                        caption=["Assumptions 2.1–2.8 and the coverage certificate (",
                                 Code("trisearch check"), f"): {held}/{len(results)} hold."],
                        numeric=(3, 4, 6)))
    return blocks


def coverage_blocks(ctx: Context) -> list[Any]:
    """The coverage section: curves, uncovered regions, thresholds."""
    search_map, params, opts, acc, results = ctx.unpack_map()
    world, runs, curves, stats, exact = ctx.unpack_runs()
    verification, verification_path, spec_items, spec_dir, out = ctx.unpack_records()
    configs, failed, command, sit, map_arg, par_sp = ctx.unpack_words()
    blocks: list[Any] = []
    blocks.append(Heading(2, "Coverage", "coverage"))
    if not runs:
        blocks.append(Para("No search was run, so there is no coverage to show."))
    else:
        blocks.append(Para(
            f"Coverage = the fraction of A_d within r_st = {params.r_st:g} m of a vertex some "
            f"robot has stood on, computed exactly with shapely (union of the discs, clipped "
            f"to A_d; discs as 64-gons circumscribed about the true circle, as in the "
            f"coverage certificate). Situation {sit}; seeds 0–{opts.seeds - 1}; the curve is "
            f"exact at about {opts.checkpoints} checkpoints per run; the thresholds below are "
            f"exact (bisection over first visits)."))
        for m in opts.robots:
            blocks.append(Heading(3, f"{m} robot{'s' if m != 1 else ''}", f"coverage-{m}"))
            blocks.append(Figure(
                f"images/coverage-{m}.png", f"coverage against loops and seconds, {m} robot(s)",
                f"Coverage against loops (left) and seconds (right), {m} robot(s), one line "
                f"per run, {', '.join(a.upper() for a in opts.algorithms)}.",
                [command]))
            moments = ", ".join(f"{100 * x:g} %" for x in sorted(opts.moments))
            blocks.append(Figure(
                f"images/uncovered-{m}.png", f"uncovered regions, {m} robot(s)",
                f"The part of A_d not yet within r_st of a visited vertex (red) at {moments} "
                f"of each run and at its end, seed 0.",
                [command] + [f"trisearch run {map_arg} --algorithm {alg} --robots {m} "
                             f"--situation {opts.situation} --seed 0{par_sp}"
                             for alg in opts.algorithms]))
        rows = []
        for m in opts.robots:
            for alg in opts.algorithms:
                cs = curves[(alg, m)]
                row: list[Any] = [alg.upper(), str(m), str(len(cs))]
                for q in THRESHOLDS:
                    got = [c.reach[q] for c in cs if c.reach[q] is not None]
                    row.append(f"{sum(got) / len(got):.4g}" + ("" if len(got) == len(cs)
                                                              else f" ({len(got)}/{len(cs)})")
                               if got else f"never (0/{len(cs)})")
                got_s = [c.reach_seconds[1.0] for c in cs if c.reach_seconds[1.0] is not None]
                row.append(f"{sum(got_s) / len(got_s):.4g}" if got_s else "–")
                fin = [c.final for c in cs]
                row.append(f"{100 * sum(fin) / len(fin):.4g} %")
                row.append(f"{100 * min(fin):.4g} %")
                rows.append(row)
        blocks.append(Table(
            ["algorithm", "robots", "runs", "loops to 50 %", "to 90 %", "to 99 %",
             "to 100 %", "seconds to 100 %", "final (mean)", "final (min)"], rows,
            caption="First loop at which coverage reaches each fraction (mean over the runs "
            "that reach it; (k/n) when not all do).", numeric=tuple(range(1, 10))))
    return blocks


def provenance_blocks(ctx: Context) -> list[Any]:
    """Parameters, code version and commands."""
    search_map, params, opts, acc, results = ctx.unpack_map()
    world, runs, curves, stats, exact = ctx.unpack_runs()
    verification, verification_path, spec_items, spec_dir, out = ctx.unpack_records()
    configs, failed, command, sit, map_arg, par_sp = ctx.unpack_words()
    blocks: list[Any] = []
    blocks.append(Heading(2, "Parameters, code version and commands", "provenance"))
    pd = params.to_dict()
    blocks.append(Table(["parameter", "value", "meaning"],
                        [[Code(k), _fmt(v, 6), PARAM_DOCS.get(k, "")] for k, v in pd.items()],
                        numeric=(1,)))
    elapsed = time.perf_counter() - ctx.t_start
    version, git, generated = ctx.version, ctx.git, ctx.generated
    blocks.append(Table(["what", "value"], [
        ["code version", f"trisearch {version}" + (f", git {git}" if git else "")],
        ["libraries", _lib_versions()],
        ["map", f"{search_map.name}: {search_map.source or 'in memory'}"
         + (f" — {search_map.description}" if search_map.description else "")],
        ["runs", f"{', '.join(a.upper() for a in opts.algorithms)} × robots "
         f"{', '.join(map(str, opts.robots))} × seeds 0–{opts.seeds - 1}, situation {sit}"
         + (f", at most {opts.max_loops} loops" if opts.max_loops else "")],
        ["generated", f"{generated} in {elapsed:.1f} s"],
    ]))
    blocks.append(Para("Every figure on this page was produced by this command:"))
    blocks.append(CodeBlock(command))
    cmd_rows = [["map.png", Code(ctx.check_cmd)]]
    for m in opts.robots:
        for alg in opts.algorithms:
            cmd_rows.append([f"runs {alg.upper()}×{m}",
                             Code(f"trisearch run {map_arg} --algorithm {alg} --robots {m} "
                                  f"--situation {opts.situation} --seed S{par_sp}   "
                                  f"(S = 0…{opts.seeds - 1})")])
    blocks.append(Table(["figure / data", "equivalent command"], cmd_rows,
                        caption="The same map picture and the same runs (same seeds, same "
                        "numbers) from the other subcommands:"))
    return blocks


def summary_json(ctx: Context) -> dict[str, Any]:
    """The numbers of the page (report.json)."""
    search_map, params, opts, acc, results = ctx.unpack_map()
    world, runs, curves, stats, exact = ctx.unpack_runs()
    verification, verification_path, spec_items, spec_dir, out = ctx.unpack_records()
    configs, failed, command, sit, map_arg, par_sp = ctx.unpack_words()
    pd, trace, world_error = params.to_dict(), ctx.trace, ctx.world_error
    version, git, generated = ctx.version, ctx.git, ctx.generated
    summary = {
        "map": search_map.name, "source": search_map.source, "command": command,
        "code_version": version, "git": git, "generated": generated,
        "seconds": round(time.perf_counter() - ctx.t_start, 3),
        "params": pd, "options": {
            "robots": list(opts.robots), "algorithms": list(opts.algorithms),
            "seeds": opts.seeds, "situation": opts.situation, "moments": list(opts.moments),
            "checkpoints": opts.checkpoints, "verification": str(verification_path or ""),
            "spec": str(spec_dir or "")},
        "assumptions": [r.to_json() for r in results], "assumptions_hold": not failed,
        "world_error": world_error,
        "coverage": {f"{alg},{m}": [{"seed": c.seed, "loops": c.loops,
                                     "seconds": np.round(c.seconds, 3),
                                     "fraction": np.round(c.fraction, 9), "final": c.final,
                                     "reach": {str(q): v for q, v in c.reach.items()}}
                                    for c in curves[(alg, m)]] for alg, m in curves},
        "statistics": {f"{alg},{m}": s for (alg, m), s in stats.items()},
        "exact": {"available": exact["available"], "why": exact["why"],
                  "storm": exact["storm"],
                  "results": {f"{alg},{m}": v for (alg, m), v in exact["results"].items()}},
        "verification": {"tests": len(verification["tests"]), "failed": sum(
            1 for t in verification["tests"] if t["outcome"] in ("failed", "error"))}
        if verification else None,
        "counterexamples": ctx.counterexample_dirs,
        "guarantees": ctx.guarantees,
        "players": ctx.players,
        "spec": [{k: v for k, v in t.items() if k != "statement"} for t in trace]
        if trace is not None else None,
    }
    return summary
