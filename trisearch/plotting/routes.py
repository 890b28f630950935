"""Routes of a run in time: all robots together (like the paper's Figure 6) or one (Figure 5).

Each step p_i(k) -> p_i(k+1) is a segment coloured by its loop k (a colour bar beside the map),
with arrows for the direction of travel; steps along an S3 breadth-first route are overdrawn
dashed in black; the vertices where a robot waited are ringed (red: its route was blocked or
it had no free neighbour; blue: its breadth-first search ran over the loop's budget; bigger
rings: more loops waited); the accessible vertices no robot visited are drawn as grey
crosses; targets are numbered, ringed with their sensing range r_st, and labelled with the
loop and robot that found them.  Line widths, wait rings and arrow counts scale with the
number of steps and the grid side, so that a run of thousands of loops on a building-size map
stays legible; ``zoom`` draws only a window of the map.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.colors import ListedColormap, Normalize  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from trisearch.algorithm.loop import RunResult  # noqa: E402
from trisearch.errors import InputError  # noqa: E402
from trisearch.grid import Vertex  # noqa: E402
from trisearch.maps.model import SearchMap  # noqa: E402
from trisearch.plotting.mapview import draw_map, new_figure, save_figure  # noqa: E402
from trisearch.plotting.movie import KIND_LABELS, Movie, movie_from_result  # noqa: E402

__all__ = ["CMAP", "WAIT_COLOURS", "parse_zoom", "plot_movie_routes", "plot_routes"]

#: The colour scale of time (loop k): plasma without its palest end (legible on white).
CMAP = ListedColormap(plt.get_cmap("plasma")(np.linspace(0.0, 0.86, 256)), name="loops")
_TARGET = "#e6550d"


def parse_zoom(text: str, flag: str = "--plot-zoom") -> tuple[float, float, float, float]:
    """``"XMIN,YMIN,XMAX,YMAX"`` (metres) to a window; :class:`InputError` when malformed."""
    try:
        x0, y0, x1, y1 = (float(v) for v in text.split(","))
    except ValueError:
        raise InputError(f"{flag} {text[:60]!r}: expected XMIN,YMIN,XMAX,YMAX in metres") \
            from None
    if not (x0 < x1 and y0 < y1):
        raise InputError(f"{flag} {text[:60]!r}: need XMIN < XMAX and YMIN < YMAX")
    return (x0, y0, x1, y1)


def plot_routes(search_map: SearchMap, result: RunResult, path: str | Path, *,
                robot: int | None = None, accessible: Iterable[Vertex] = (),
                zoom: tuple[float, float, float, float] | None = None) -> None:
    """Draw the routes of every robot (or only ``robot``) in time and save to ``path``.

    Parameters
    ----------
    search_map, result
        The map and a run on it.
    path
        The PNG to write.
    robot
        Draw only this robot's route (``--plot-robot``).
    accessible
        V_a; those never visited are drawn as grey crosses (none drawn when empty).
    zoom
        (xmin, ymin, xmax, ymax) in metres: draw only this window.
    """
    if robot is not None and not 0 <= robot < result.robots:
        raise InputError(f"--plot-robot: robot must be in 0..{result.robots - 1}, got {robot}")
    movie = movie_from_result(result, search_map, accessible=accessible)
    plot_movie_routes(search_map, movie, path, robot=robot, zoom=zoom)


def _steps(movie: Movie, robot: int) -> tuple[np.ndarray, np.ndarray, list[str],
                                               dict[str, Counter]]:
    """Segments (n, 2, 2) of the robot's moves, their loops and kinds, and its waits per
    vertex: ``"search"`` (its breadth-first search ran over the loop's budget, Def. 2.4) or
    ``"blocked"`` (any other wait: route blocked, no free neighbour, ...)."""
    segs, loops, kinds = [], [], []
    waits: dict[str, Counter] = {"search": Counter(), "blocked": Counter()}
    for f in movie.loops:
        p, q = f.positions[robot], f.choices[robot]
        if p == q:
            branch = f.branches[robot] if robot < len(f.branches) else ""
            if branch != "failed":  # a broken robot does not wait: it is gone or an obstacle
                waits["search" if branch == "route_incomplete" else "blocked"][p] += 1
            continue
        segs.append([movie.grid.point(p), movie.grid.point(q)])
        loops.append(f.loop)
        kinds.append(f.kinds[robot])
    return (np.array(segs, dtype=float).reshape(-1, 2, 2), np.array(loops, dtype=float),
            kinds, waits)


#: Ring colour of each kind of wait.
WAIT_COLOURS = {"search": "#1f78b4", "blocked": "#d62728"}


def _points_per_metre(ax: Axes) -> float:
    fig = ax.figure
    x0, x1 = ax.get_xlim()
    return ax.get_position().width * fig.get_figwidth() * 72.0 / max(x1 - x0, 1e-9)


def _widths(n_segments: int) -> float:
    """Thinner lines for longer runs: 1.6 pt for a few dozen steps, 0.35 pt for thousands."""
    return float(np.clip(12.0 / np.sqrt(max(n_segments, 1)), 0.35, 1.6))


def _draw_robot(ax: Axes, movie: Movie, robot: int, norm: Normalize, lw: float,
                arrows: int, show_number: bool) -> int:
    segs, loops, kinds, waits = _steps(movie, robot)
    cmap = CMAP
    if len(segs):
        ax.add_collection(LineCollection(segs, array=loops, cmap=cmap, norm=norm,
                                         linewidths=lw, zorder=5, capstyle="round"))
        bfs = segs[[k == "bfs" for k in kinds]]
        if len(bfs):
            ax.add_collection(LineCollection(bfs, colors="black", linewidths=max(lw * 0.7, 0.3),
                                             linestyles=(0, (2, 2)), zorder=6))
        other = segs[[k == "other" for k in kinds]]
        if len(other):
            ax.add_collection(LineCollection(other, colors="#e7298a", linewidths=lw * 1.5,
                                             zorder=6))
        step = max(1, len(segs) // max(arrows, 1))
        pick = segs[step // 2::step]
        mid = pick.mean(axis=1)
        d = pick[:, 1] - pick[:, 0]
        ax.quiver(mid[:, 0], mid[:, 1], d[:, 0], d[:, 1], loops[step // 2::step], cmap=cmap,
                  norm=norm, angles="xy", scale_units="xy", scale=2.2, pivot="mid",
                  width=0.0035, headwidth=4, headlength=4.5, zorder=7)
    base = float(np.clip(0.45 * movie.params.a * _points_per_metre(ax), 2.0, 9.0))
    for sub, counts in waits.items():
        if not counts:
            continue
        pts = movie.grid.points(list(counts))
        n = np.array(list(counts.values()), dtype=float)
        sizes = (base * (1.0 + 0.35 * np.log2(n))) ** 2
        ax.scatter(pts[:, 0], pts[:, 1], s=sizes, facecolors="none",
                   edgecolors=WAIT_COLOURS[sub], linewidths=min(0.9, lw + 0.2), alpha=0.8,
                   zorder=8)
    first = movie.loops[0].positions[robot] if movie.loops else movie.final_positions[robot]
    last = movie.final_positions[robot] if movie.final_positions else first
    for v, marker in ((first, "s"), (last, "o")):
        x, y = movie.grid.point(v)
        ax.plot([x], [y], marker=marker, color="white", markeredgecolor="black",
                markersize=7, zorder=9)
        if show_number:
            ax.annotate(str(robot), (x, y), fontsize=6, ha="center", va="center", zorder=10)
    return len(segs)


def _draw_targets(ax: Axes, movie: Movie, robot: int | None) -> None:
    r_st = movie.params.r_st
    by_target = {int(f["target"]): f for f in movie.found if "target" in f}
    for n, (tx, ty) in enumerate(movie.targets):
        f = by_target.get(n)
        ax.add_patch(Circle((tx, ty), r_st, fill=False, color=_TARGET, linewidth=0.7,
                            linestyle=":", zorder=4))
        found = f is not None and (robot is None or f.get("robot") == robot)
        ax.plot([tx], [ty], marker="*", markersize=13, zorder=11,
                color=_TARGET if f is not None else "white", markeredgecolor="black",
                markeredgewidth=0.6)
        text = f"T{n}" + (f": loop {f.get('loop')}, robot {f.get('robot')}" if f else
                          ": not found")
        ax.annotate(text, (tx, ty), xytext=(6, 5), textcoords="offset points", fontsize=7,
                    weight="bold" if found else "normal", zorder=12,
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.75))
        if f is not None and found and "vertex" in f:
            vx, vy = movie.grid.point(tuple(f["vertex"]))
            ax.plot([vx], [vy], marker="+", color="black", markersize=9, mew=1.4, zorder=11)


def _draw_unvisited(ax: Axes, movie: Movie) -> int:
    seen = movie.first_visits()
    left = [v for v in movie.accessible if v not in seen]
    if left:
        pts = movie.grid.points(left)
        ax.scatter(pts[:, 0], pts[:, 1], marker="x", s=9, color="#969696", linewidths=0.7,
                   zorder=3)
    return len(left)


def _legend(ax: Axes, movie: Movie, unvisited: int, kinds: set[str]) -> None:
    handles = [
        Line2D([], [], color=CMAP(0.6), lw=2, label="route p_i(k) → p_i(k+1), "
               "colour = loop k; arrows: direction"),
        Line2D([], [], color="black", lw=1, ls=(0, (2, 2)),
               label=KIND_LABELS["bfs"] + (" (none)" if "bfs" not in kinds else "")),
        Line2D([], [], ls="none", marker="o", mfc="none", mec=WAIT_COLOURS["blocked"], ms=7,
               label="waited here: route blocked / no free neighbour (bigger: more loops)"),
        Line2D([], [], ls="none", marker="o", mfc="none", mec=WAIT_COLOURS["search"], ms=7,
               label="waited here: BFS over the loop's budget (Def. 2.4)"),
        Line2D([], [], ls="none", marker="s", mfc="white", mec="black", ms=7,
               label="start (robot number)"),
        Line2D([], [], ls="none", marker="o", mfc="white", mec="black", ms=7,
               label="end (robot number)"),
        Line2D([], [], ls="none", marker="*", mfc=_TARGET, mec="black", ms=11,
               label="target found (T#: loop, robot)"),
        Line2D([], [], ls="none", marker="*", mfc="white", mec="black", ms=11,
               label="target not found"),
        Line2D([], [], color=_TARGET, lw=0.8, ls=":",
               label=f"target sensing range r_st = {movie.params.r_st:g} m"),
        Line2D([], [], ls="none", marker="+", color="black", ms=9, mew=1.4,
               label="finder's vertex"),
    ]
    if not movie.targets:
        handles = [h for h in handles if "target" not in h.get_label()
                   and "finder" not in h.get_label()]
    if "other" in kinds:
        handles.insert(2, Line2D([], [], color="#e7298a", lw=2, label=KIND_LABELS["other"]))
    if movie.accessible:
        handles.append(Line2D([], [], ls="none", marker="x", color="#969696", ms=5,
                              label=f"accessible, never visited ({unvisited})"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.16, 1.0), fontsize=7,
              framealpha=0.9)


def plot_movie_routes(search_map: SearchMap, movie: Movie, path: str | Path, *,
                      robot: int | None = None,
                      zoom: Sequence[float] | None = None) -> None:
    """:func:`plot_routes` for a :class:`~trisearch.plotting.movie.Movie` (e.g. a trace)."""
    fig, ax = new_figure(search_map, width=9.0)
    draw_map(ax, search_map.with_(starts=(), targets=()), None)
    unvisited = _draw_unvisited(ax, movie)
    which = list(range(movie.robots)) if robot is None else [robot]
    norm = Normalize(0, max(len(movie.loops) - 1, 1))
    total = sum(len(_steps(movie, i)[0]) for i in which)
    lw = _widths(total)
    kinds = {k for f in movie.loops for i in which for k in (f.kinds[i],)}
    for i in which:
        _draw_robot(ax, movie, i, norm, lw, arrows=max(8, 60 // len(which)),
                    show_number=len(which) > 1 or robot is not None)
    _draw_targets(ax, movie, robot)
    if zoom is not None:
        ax.set_xlim(zoom[0], zoom[2])
        ax.set_ylim(zoom[1], zoom[3])
    bar = fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=CMAP), ax=ax, fraction=0.035,
                       pad=0.02)
    bar.set_label("loop k")
    _legend(ax, movie, unvisited, kinds)
    who = "all robots" if robot is None else f"robot {robot}"
    found = len(movie.found)
    visited = len(movie.first_visits())
    share = f", {100 * visited / len(movie.accessible):.1f}% of V_a visited" \
        if movie.accessible else ""
    ax.set_title(f"{movie.map_name}: {movie.algorithm.upper()}, {movie.robots} robot"
                 f"{'s' if movie.robots != 1 else ''}, situation "
                 f"{'I' if movie.situation == 1 else 'II'}, seed {movie.seed}: route of {who}\n"
                 f"{len(movie.loops)} loops ({movie.total_time:.0f} s), {found}/"
                 f"{len(movie.targets)} targets found{share}", fontsize=9)
    save_figure(fig, path)
