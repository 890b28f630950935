"""Drawing a map: area, obstacles, grid, accessible vertices, starts, targets."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from shapely.geometry.base import BaseGeometry  # noqa: E402

from trisearch.accessibility import Accessibility  # noqa: E402
from trisearch.maps.model import SearchMap  # noqa: E402

__all__ = ["draw_geometry", "draw_map", "new_figure", "save_figure"]


def new_figure(search_map: SearchMap, *, width: float = 9.0) -> tuple[Figure, Axes]:
    """A figure sized to the map's aspect ratio."""
    minx, miny, maxx, maxy = search_map.area.bounds
    aspect = (maxy - miny) / max(maxx - minx, 1e-9)
    fig, ax = plt.subplots(figsize=(width, max(3.0, min(width * aspect, 14.0)) + 0.6))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return fig, ax


def draw_geometry(ax: Axes, geom: BaseGeometry, **style: object) -> None:
    """Draw any shapely geometry: polygons filled, lines as lines, points as markers."""
    if geom.is_empty:
        return
    kind = geom.geom_type
    if kind in ("MultiPolygon", "MultiLineString", "MultiPoint", "GeometryCollection"):
        for part in geom.geoms:
            draw_geometry(ax, part, **style)
        return
    if kind == "Polygon":
        x, y = geom.exterior.xy
        ax.fill(x, y, **style)
        for ring in geom.interiors:
            hx, hy = ring.xy
            ax.fill(hx, hy, color="white")
    elif kind in ("LineString", "LinearRing"):
        x, y = geom.xy
        line_style = {k: v for k, v in style.items() if k in ("color", "linewidth", "alpha",
                                                               "label", "zorder")}
        ax.plot(x, y, **line_style)
    elif kind == "Point":
        point_style = {k: v for k, v in style.items() if k in ("color", "alpha", "label",
                                                                "zorder")}
        ax.plot([geom.x], [geom.y], marker="x", markersize=9, mew=2, **point_style)


def draw_map(ax: Axes, search_map: SearchMap, acc: Accessibility | None = None, *,
             show_grid: bool = True, show_edges: bool = False) -> None:
    """Area (white on grey), obstacles (black), grid, V_a (blue), starts, targets."""
    minx, miny, maxx, maxy = search_map.area.bounds
    pad = 0.03 * max(maxx - minx, maxy - miny)
    ax.set_xlim(minx - pad, maxx + pad)
    ax.set_ylim(miny - pad, maxy + pad)
    ax.set_facecolor("#d9d9d9")
    draw_geometry(ax, search_map.area, color="white", zorder=0)
    for ob in search_map.obstacles:
        draw_geometry(ax, ob, color="black", zorder=1)
    x, y = search_map.area.exterior.xy
    ax.plot(x, y, color="black", linewidth=1.5, zorder=1)
    if acc is not None:
        pos = acc.graph.nodes
        if show_grid and acc.candidate_vertices:
            pts = acc.grid.points(acc.candidate_vertices)
            ax.scatter(pts[:, 0], pts[:, 1], s=2, color="#aaaaaa", zorder=2,
                       label="grid vertices in A_d")
        if show_edges:
            for u, w in acc.graph.edges:
                (x0, y0), (x1, y1) = pos[u]["pos"], pos[w]["pos"]
                ax.plot([x0, x1], [y0, y1], color="#9ecae1", linewidth=0.4, zorder=2)
        if acc.V_a:
            va = [pos[v]["pos"] for v in acc.V_a]
            ax.scatter([p[0] for p in va], [p[1] for p in va], s=5, color="#3182bd",
                       zorder=3, label=f"accessible V_a ({len(va)})")
    if search_map.starts:
        ax.scatter([p[0] for p in search_map.starts], [p[1] for p in search_map.starts],
                   marker="s", s=30, color="#31a354", zorder=5, label="starts")
    if search_map.targets:
        ax.scatter([p[0] for p in search_map.targets], [p[1] for p in search_map.targets],
                   marker="*", s=140, color="#e6550d", edgecolor="black", linewidth=0.5,
                   zorder=6, label="targets")


def save_figure(fig: Figure, path: str | Path, *, flag: str = "--plot") -> None:
    """Write the figure atomically (:func:`trisearch.io.atomic_path`: a temporary file renamed
    into place with the ordinary mode; a link, FIFO or read-only file there is refused), then
    close it.  No text is read as mathtext: names are drawn as written."""
    from matplotlib.text import Text

    from trisearch.io import atomic_path

    for text in fig.findobj(Text):  # a "$" in a map name is a dollar, never TeX math
        text.set_parse_math(False)
    try:
        with atomic_path(path, flag=flag) as tmp:
            fig.savefig(tmp, dpi=130, bbox_inches="tight",
                        format=None if Path(path).suffix else "png")
    finally:
        plt.close(fig)
