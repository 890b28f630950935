"""The picture of ``trisearch check``: map, grid, accessible vertices, violations marked."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from trisearch.accessibility import Accessibility
from trisearch.maps.model import SearchMap
from trisearch.plotting.mapview import draw_geometry, draw_map, new_figure, save_figure

__all__ = ["plot_check"]

_COLOURS = ["#d62728", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#bcbd22",
            "#7f7f7f", "#1f77b4"]


def plot_check(search_map: SearchMap, acc: Accessibility, results: Sequence[object],
               path: str | Path) -> None:
    """Draw the map and every violated assumption's witnesses; write ``path`` (PNG)."""
    fig, ax = new_figure(search_map)
    draw_map(ax, search_map, acc)
    failed = [r for r in results if getattr(r, "holds", True) is False]
    for k, r in enumerate(failed):
        colour = _COLOURS[k % len(_COLOURS)]
        geoms = list(getattr(r, "witness_geometries", ()) or ())
        for n, g in enumerate(geoms):
            draw_geometry(ax, g, color=colour, alpha=0.6, zorder=7,
                          label=f"Ass. {r.id} violated" if n == 0 and r.id != "coverage"
                          else ("not covered" if n == 0 else None))
            if n < 12:
                c = g.representative_point() if g.geom_type != "Point" else g
                ax.annotate(str(r.id), (c.x, c.y), color=colour, fontsize=8, weight="bold",
                            zorder=8, xytext=(3, 3), textcoords="offset points")
    held = sum(1 for r in results if getattr(r, "holds", None) is True)
    ax.set_title(f"{search_map.name}: {held}/{len(results)} checks hold"
                 + (f"; violated: {', '.join(str(r.id) for r in failed)}" if failed else ""))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    save_figure(fig, path)
