"""Routes of a run: all robots together (like the paper's Figure 6) or one robot (Figure 5)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from trisearch.algorithm.loop import RunResult  # noqa: E402
from trisearch.errors import InputError  # noqa: E402
from trisearch.maps.model import SearchMap  # noqa: E402
from trisearch.plotting.mapview import draw_map, new_figure, save_figure  # noqa: E402

__all__ = ["plot_routes"]


def plot_routes(search_map: SearchMap, result: RunResult, path: str | Path, *,
                robot: int | None = None) -> None:
    """Draw the routes of every robot (or only ``robot``) over the map and save to ``path``."""
    if robot is not None and not 0 <= robot < result.robots:
        raise InputError(f"--plot-robot: robot must be in 0..{result.robots - 1}, got {robot}")
    fig, ax = new_figure(search_map)
    draw_map(ax, search_map.with_(starts=()), None)
    r_st = result.params.r_st
    for tx, ty in search_map.targets:
        ax.add_patch(Circle((tx, ty), r_st, fill=False, color="#e6550d", linewidth=0.6,
                            linestyle=":", zorder=4))
    cmap = plt.get_cmap("tab20" if result.robots > 10 else "tab10")
    which = range(result.robots) if robot is None else [robot]
    for i in which:
        pts = result.grid.points(result.paths[i])
        colour = cmap(i % cmap.N)
        ax.plot(pts[:, 0], pts[:, 1], color=colour, linewidth=1.1, alpha=0.8, zorder=5,
                label=f"robot {i} ({result.distances[i]:.0f} m)")
        ax.plot(pts[0, 0], pts[0, 1], marker="s", color=colour, markersize=6, zorder=7,
                markeredgecolor="black")
        ax.plot(pts[-1, 0], pts[-1, 1], marker="o", color=colour, markersize=6, zorder=7,
                markeredgecolor="black")
    for f in result.targets_found:
        if robot is None or f["robot"] == robot:
            vx, vy = result.grid.point(tuple(f["vertex"]))
            ax.plot([vx], [vy], marker="+", color="black", markersize=10, zorder=8)
    who = "all robots" if robot is None else f"robot {robot}"
    ax.set_title(f"{result.map_name}: {result.algorithm.upper()}, {result.robots} robots, "
                 f"situation {'I' if result.situation == 1 else 'II'}, seed {result.seed}: "
                 f"route of {who}\n{result.loops} loops, "
                 f"{len(result.targets_found)}/{result.targets_total} targets, "
                 f"{100 * result.visited_fraction:.1f}% of V_a visited "
                 f"(square start, circle end, + finder's vertex)", fontsize=9)
    ax.legend(loc="upper left", fontsize=7, framealpha=0.85)
    save_figure(fig, path)
