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

__all__ = ["STYLE", "coverage_figure", "map_figure", "search_time_figure", "uncovered_figure"]

#: Colour and marker per algorithm (as ``trisearch compare``'s figures).
STYLE = {"s3": ("#d62728", "o"), "s2": ("#1f77b4", "s"), "s1": ("#2ca02c", "^")}


def _style(alg: str) -> tuple[str, str]:
    return STYLE.get(alg, ("black", "o"))


def map_figure(search_map: SearchMap, acc: Accessibility, results: Sequence[object],
               path: Path) -> None:
    """The map with every violation drawn where it is (``trisearch check --plot``)."""
    plot_check(search_map, acc, results, path)


def coverage_figure(curves: Sequence[CoverageCurve], path: Path, *, robots: int,
                    situation: int) -> None:
    """Coverage fraction of A_d against loops (left) and seconds (right), one line per run."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    seen: set[str] = set()
    for c in curves:
        colour, marker = _style(c.algorithm)
        label = None
        if c.algorithm not in seen:
            seen.add(c.algorithm)
            n = sum(1 for d in curves if d.algorithm == c.algorithm)
            label = f"{c.algorithm.upper()} ({n} run{'s' if n != 1 else ''})"
        for ax, xs in ((axes[0], c.loops), (axes[1], c.seconds)):
            ax.step(xs, 100 * c.fraction, where="post", color=colour, alpha=0.75,
                    linewidth=1.1, label=label)
            ax.plot(xs[-1:], 100 * c.fraction[-1:], marker=marker, color=colour,
                    markersize=5)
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
    fig.suptitle(f"coverage with {robots} robot{'s' if robots != 1 else ''}, situation "
                 f"{'I' if situation == 1 else 'II'} (marker: end of the run)", fontsize=11)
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
    fig.suptitle(f"uncovered part of A_d (red) with {robots} robot"
                 f"{'s' if robots != 1 else ''}, seed {rows[0][1].seed}; blue: visited "
                 f"vertices, green: robots", fontsize=10)
    save_figure(fig, path)


def search_time_figure(stats: Sequence[Mapping[str, object]], path: Path, *,
                       situation: int) -> None:
    """Mean search time (loops, seconds) with 95 % CI against robots; exact E[T] as a cross."""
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
            ax.errorbar(xs, ys, yerr=[ys - lo, hi - ys], color=colour, marker=marker,
                        capsize=3, linewidth=1.2, label=f"{alg.upper()} (mean, 95% CI)")
            if metric == "loops":
                ex = [(s["robots"], s["exact_loops"]) for s in rows
                      if s.get("exact_loops") is not None]
                if ex:
                    ax.scatter([e[0] for e in ex], [e[1] for e in ex], marker="x", s=60,
                               color=colour, label=f"{alg.upper()} exact E[T]")
    for ax, metric in ((axes[0], "loops"), (axes[1], "s")):
        ax.set_ylim(bottom=0)  # a t interval may reach below 0; search times cannot
        ax.set_xlabel("number of robots")
        ax.set_ylabel(f"search time ({metric})")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"search time, situation {'I' if situation == 1 else 'II'}", fontsize=11)
    save_figure(fig, path)
