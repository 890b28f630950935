"""The report's pictures (matplotlib, Agg), each written as a PNG file.

* :func:`map_figure` — the map, grid, accessible vertices, starts, targets and every
  violated assumption (the picture of ``trisearch check --plot``);
* :func:`coverage_figure` — coverage fraction against loops and against seconds;
* :func:`uncovered_figure` — the uncovered part of A_d at chosen moments and at the end;
* :func:`search_time_figure` — mean search time with 95 % CI (and the exact E[T] if known).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from trisearch.accessibility import Accessibility  # noqa: E402
from trisearch.algorithm.loop import RunResult  # noqa: E402
from trisearch.maps.model import SearchMap  # noqa: E402
from trisearch.plotting.check import plot_check  # noqa: E402
from trisearch.plotting.mapview import draw_geometry, draw_map, save_figure  # noqa: E402
from trisearch.report.coverage import CoverageCurve  # noqa: E402

__all__ = ["BAND_FROM", "LINESTYLE", "STYLE", "coverage_figure", "map_figure",
           "properties_figure", "search_time_figure", "uncovered_figure"]

#: Colour and marker per algorithm (as ``trisearch compare``'s figures).
STYLE = {"s3": ("#d62728", "o"), "s2": ("#1f77b4", "s"), "s1": ("#2ca02c", "^")}
#: Line style and width per algorithm, so that overlapping curves stay apart.
LINESTYLE = {"s3": ("-", 1.4), "s2": ("--", 1.6), "s1": (":", 2.4)}
#: From this many runs per algorithm on, coverage is drawn as a median and a band.
BAND_FROM = 5


def _style(alg: str) -> tuple[str, str]:
    return STYLE.get(alg, ("black", "o"))


def map_figure(search_map: SearchMap, acc: Accessibility, results: Sequence[object],
               path: Path) -> None:
    """The map with every violation drawn where it is (``trisearch check --plot``)."""
    plot_check(search_map, acc, results, path)


def _same_curves(a: Sequence[CoverageCurve], b: Sequence[CoverageCurve]) -> bool:
    return len(a) == len(b) and all(
        np.array_equal(x.loops, y.loops) and np.array_equal(x.fraction, y.fraction)
        for x, y in zip(a, b, strict=True))


def _step_on(xs: np.ndarray, ys: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """The step function (xs, ys) (held after its end) sampled on ``grid``."""
    idx = np.searchsorted(xs, grid, side="right") - 1
    return np.where(idx >= 0, ys[np.clip(idx, 0, len(ys) - 1)], 0.0)


def _draw_family(ax: Any, cs: Sequence[CoverageCurve], axis: str, label: str) -> None:
    """Few runs: one step line each; many (>= BAND_FROM): the median and the 10-90 % band."""
    alg = cs[0].algorithm
    colour, marker = _style(alg)
    ls, lw = LINESTYLE.get(alg, ("-", 1.4))
    xs_of = (lambda c: c.loops) if axis == "loops" else (lambda c: c.seconds)
    if len(cs) < BAND_FROM:
        for n, c in enumerate(cs):
            ax.step(xs_of(c), 100 * c.fraction, where="post", color=colour, linestyle=ls,
                    linewidth=lw, alpha=0.85, label=label if n == 0 else None)
            ax.plot(xs_of(c)[-1:], 100 * c.fraction[-1:], marker=marker, color=colour,
                    markersize=5, linestyle="none")
        return
    top = max(float(xs_of(c)[-1]) for c in cs)
    grid = np.unique(np.concatenate([xs_of(c) for c in cs] + [np.array([top])]))
    table = np.array([_step_on(xs_of(c), 100 * c.fraction, grid) for c in cs])
    lo, med, hi = np.percentile(table, [10, 50, 90], axis=0)
    ax.fill_between(grid, lo, hi, step="post", color=colour, alpha=0.18, linewidth=0)
    ax.step(grid, med, where="post", color=colour, linestyle=ls, linewidth=lw, label=label)
    ends = np.array([float(xs_of(c)[-1]) for c in cs])
    ax.plot([np.median(ends)], [np.median([100 * c.final for c in cs])], marker=marker,
            color=colour, markersize=6, linestyle="none")


def coverage_figure(curves: Sequence[CoverageCurve], path: Path, *, robots: int,
                    situation: int, map_name: str = "") -> None:
    """Coverage fraction of A_d against loops (left) and seconds (right), per algorithm.

    Distinct line styles as well as colours (S1 dotted, S2 dashed, S3 solid); with
    ``BAND_FROM`` runs or more per algorithm, the median and the 10-90 % band of the runs
    instead of one line each; symmetric-log x axes when runs reach past 200 loops; an
    algorithm whose curves are identical to another's says so in the legend (S1 and S2 are
    the same rule with one robot: no repulsion without a neighbour).
    """
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    algs = list(dict.fromkeys(c.algorithm for c in curves))
    fam = {a: [c for c in curves if c.algorithm == a] for a in algs}
    for alg in algs:
        cs = fam[alg]
        twin = next((b.upper() for b in algs if b != alg and algs.index(b) < algs.index(alg)
                     and _same_curves(fam[b], cs)), None)
        what = "median, 10-90 % band" if len(cs) >= BAND_FROM else "one line per run"
        label = f"{alg.upper()} ({len(cs)} run{'s' if len(cs) != 1 else ''}, {what})" + (
            f" = {twin}, identical runs" if twin else "")
        for ax, axis in ((axes[0], "loops"), (axes[1], "seconds")):
            _draw_family(ax, cs, axis, label)
    axes[0].set_xlabel("loop k")
    axes[1].set_xlabel("time (s)")
    axes[0].set_ylabel("A_d within r_st of a visited vertex (%)")
    longest = max((int(c.loops[-1]) for c in curves), default=0)
    if longest > 200:  # long runs: logarithmic beyond the first 10 loops
        per_loop = max((float(c.seconds[-1]) / max(int(c.loops[-1]), 1) for c in curves),
                       default=1.0)
        axes[0].set_xscale("symlog", linthresh=10, linscale=0.5)
        axes[1].set_xscale("symlog", linthresh=max(per_loop, 1e-3) * 10, linscale=0.5)
        axes[0].set_xlabel("loop k (logarithmic beyond 10)")
        axes[1].set_xlabel("time (s, logarithmic beyond about 10 loops)")
    else:
        axes[0].xaxis.set_major_locator(MaxNLocator(integer=True))
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
        ax.set_ylim(0, 102)
        ax.set_xlim(left=0)
    axes[0].legend(fontsize=8, loc="lower right")
    where = f"{map_name}: " if map_name else ""
    fig.suptitle(f"{where}coverage with {robots} robot{'s' if robots != 1 else ''}, situation "
                 f"{'I' if situation == 1 else 'II'} (marker: end of the run"
                 f"{', median' if any(len(v) >= BAND_FROM for v in fam.values()) else ''})",
                 fontsize=11)
    save_figure(fig, path)


def uncovered_figure(search_map: SearchMap, acc: Accessibility,
                     rows: Sequence[tuple[RunResult, CoverageCurve]], path: Path, *,
                     robots: int) -> None:
    """One row per run (algorithm), one panel per snapshot: the uncovered part of A_d (red),
    the vertices visited so far (blue) and the robots (green squares)."""
    ncol = max(len(c.snapshots) for _, c in rows)
    minx, miny, maxx, maxy = search_map.area.bounds
    aspect = (maxy - miny) / max(maxx - minx, 1e-9)
    w = 3.2
    fig, axes = plt.subplots(len(rows), ncol, figsize=(w * ncol, w * aspect * len(rows) + 0.9),
                             squeeze=False)
    free = search_map.free_space
    for r, (run, curve) in enumerate(rows):
        visited_at: dict[tuple[int, int], int] = {}
        for rec in run.records:
            for v in rec.positions:
                visited_at.setdefault(v, rec.loop)
        times = np.concatenate([[0.0], np.cumsum([rec.duration for rec in run.records])])
        for col, (lp, covered) in enumerate(sorted(curve.snapshots.items())):
            ax = axes[r][col]
            ax.set_aspect("equal")
            draw_map(ax, search_map, None, show_grid=False)
            uncovered = free.difference(covered)
            draw_geometry(ax, uncovered, color="#e31a1c", alpha=0.75, zorder=4)
            vis = [v for v, k in visited_at.items() if k <= lp]
            if vis:
                pts = acc.grid.points(vis)
                ax.scatter(pts[:, 0], pts[:, 1], s=1.5, color="#3182bd", zorder=5)
            pos = acc.grid.points(list(run.records[min(lp, len(run.records) - 1)].positions))
            ax.scatter(pos[:, 0], pos[:, 1], marker="s", s=14, color="#31a354",
                       edgecolor="black", linewidth=0.4, zorder=6)
            left = uncovered.area if uncovered.area > 1e-9 * free.area else 0.0
            frac = 1.0 - left / free.area if free.area else 0.0
            end = " (end)" if lp == run.loops else ""
            ax.set_title(f"{run.algorithm.upper()} loop {lp}{end}, {times[lp]:.0f} s\n"
                         f"{100 * frac:.1f}% covered, {left:.3g} m² not",
                         fontsize=8)
            ax.set_xticks([])
            ax.set_yticks([])
        for col in range(len(curve.snapshots), ncol):
            axes[r][col].axis("off")
    fig.suptitle(f"{search_map.name}: uncovered part of A_d (red) with {robots} robot"
                 f"{'s' if robots != 1 else ''}, seed {rows[0][1].seed}; blue: visited "
                 f"vertices, green: robots", fontsize=10)
    save_figure(fig, path)


def search_time_figure(stats: Sequence[Mapping[str, Any]], path: Path, *,
                       situation: int, map_name: str = "") -> None:
    """Mean search time (loops, seconds) with 95 % CI against robots; exact E[T] as a cross.

    Line styles as well as colours; a logarithmic time axis when the means span more than a
    factor of 30."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.0))
    algs = sorted({str(s["algorithm"]) for s in stats})
    for alg in algs:
        colour, marker = _style(alg)
        rows = sorted((s for s in stats if s["algorithm"] == alg), key=lambda s: s["robots"])
        xs = np.array([s["robots"] for s in rows], dtype=float)
        for ax, metric in ((axes[0], "loops"), (axes[1], "seconds")):
            ys = np.array([s[f"mean_{metric}"] for s in rows], dtype=float)
            lo = np.array([s[f"ci_{metric}"][0] if s[f"ci_{metric}"] else y
                           for s, y in zip(rows, ys, strict=True)], dtype=float)
            hi = np.array([s[f"ci_{metric}"][1] if s[f"ci_{metric}"] else y
                           for s, y in zip(rows, ys, strict=True)], dtype=float)
            ls, lw = LINESTYLE.get(alg, ("-", 1.4))
            ax.errorbar(xs, ys, yerr=[ys - lo, hi - ys], color=colour, marker=marker,
                        capsize=3, linewidth=lw, linestyle=ls,
                        label=f"{alg.upper()} (mean, 95% CI)")
            if metric == "loops":
                ex = [(s["robots"], s["exact_loops"]) for s in rows
                      if s.get("exact_loops") is not None]
                if ex:
                    ax.scatter([e[0] for e in ex], [e[1] for e in ex], marker="x", s=60,
                               color=colour, label=f"{alg.upper()} exact E[T]")
    for ax, metric, key in ((axes[0], "loops", "mean_loops"), (axes[1], "s", "mean_seconds")):
        means = [float(s[key]) for s in stats if float(s[key]) > 0]
        if means and max(means) / min(means) > 30:
            ax.set_yscale("log")
            ax.set_ylabel(f"search time ({metric}, log scale)")
        else:
            ax.set_ylim(bottom=0)  # a t interval may reach below 0; search times cannot
            ax.set_ylabel(f"search time ({metric})")
        ax.set_xlabel("number of robots")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    counts = ", ".join(str(m) for m in sorted({int(s["robots"]) for s in stats}))
    where = f"{map_name}: " if map_name else ""
    fig.suptitle(f"{where}search time, situation {'I' if situation == 1 else 'II'}, "
                 f"robots {counts}", fontsize=11)
    save_figure(fig, path)


def properties_figure(verification: Mapping[str, Any], path: Path) -> None:
    """Examples tried per property test, coloured by outcome."""
    tests = verification["tests"]
    colours = {"passed": "#2ca02c", "failed": "#d62728", "error": "#d62728",
               "skipped": "#bbbbbb", "holds": "#2ca02c", "fails": "#d62728",
               "not promised": "#ff7f0e", "inconclusive": "#bbbbbb"}  # trisearch.verdict
    fig, ax = plt.subplots(figsize=(9, 0.9 + 0.32 * max(1, len(tests))))
    names = [t["nodeid"].split("::")[-1][:60] for t in tests]
    vals = [float(t.get("examples") or 0) for t in tests]
    ys = list(range(len(tests)))[::-1]
    ax.barh(ys, [max(v, 0.5) for v in vals], color=[colours[t["outcome"]] for t in tests])
    for y, t, v in zip(ys, tests, vals, strict=True):
        fe = t.get("failed_examples") or 0
        ax.text(max(v, 0.5), y, f" {t['outcome']}" + (f", {fe} failed" if fe else ""),
                va="center", fontsize=7)
    ax.set_yticks(ys)
    ax.set_yticklabels(names, fontsize=7)
    ax.set_xlabel("examples tried")
    if any(v > 0 for v in vals):
        ax.set_xscale("symlog", linthresh=1)
    ax.set_title(f"property runs ({verification.get('profile', '?')} profile)", fontsize=10)
    ax.grid(axis="x", alpha=0.3)
    save_figure(fig, path)
