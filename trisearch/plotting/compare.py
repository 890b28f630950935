"""Figures like the paper's 7-9: mean search time (95 % CI) against the number of robots."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

from trisearch.plotting.mapview import save_figure
from trisearch.sweep.analysis import Cell

__all__ = ["plot_search_time"]

STYLE = {"s3": ("#d62728", "o"), "s2": ("#1f77b4", "s"), "s1": ("#2ca02c", "^"),
         "lfp": ("#9467bd", "v"), "ru": ("#8c564b", "D"), "lf": ("#e377c2", "P"),
         "rw": ("#7f7f7f", "X"), "r": ("#bcbd22", "*")}


def plot_search_time(table: Mapping[tuple[int, str, int], Cell], path: str | Path, *,
                     situation: int, algorithms: Iterable[str], metric: str = "loops",
                     title: str = "") -> None:
    """One line per algorithm: mean ``metric`` with 95 % CI bars, against robots."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    for alg in algorithms:
        cs = sorted((c for k, c in table.items() if k[0] == situation and k[1] == alg),
                    key=lambda c: c.robots)
        if not cs:
            continue
        xs = [c.robots for c in cs]
        ys = [getattr(c, f"mean_{metric}") for c in cs]
        err = [[y - c.ci(metric)[0] for y, c in zip(ys, cs, strict=True)],
               [c.ci(metric)[1] - y for y, c in zip(ys, cs, strict=True)]]
        colour, marker = STYLE.get(alg, ("black", "o"))
        ax.errorbar(xs, ys, yerr=err, color=colour, marker=marker, capsize=3, linewidth=1.2,
                    markersize=5, label=f"{alg.upper()} (n={min(c.n for c in cs)})")
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("number of robots")
    ax.set_ylabel("search time (loops)" if metric == "loops" else "search time (s)")
    ax.set_title(title or f"situation {'I' if situation == 1 else 'II'}: mean search time, "
                 f"95 % CI")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, path)
