"""Built-in maps, loadable by name: ``paper-fig1``, ``tb3-sandbox`` and ``corridor``.

``paper-fig1`` is a *reconstruction* of the paper's Figure 1 (the figure is only a picture):
30 x 30 vertices of a T grid with a = 1 m, six thin walls that obey Ass. 2.4 (every passage at
least 2.6 m wide, more than a + 2 r_safe = 1.6 m with the default parameters), thirteen start
vertices at the bottom-right corner (the "only known entrance"; robot i takes start i) and nine
evenly spread targets.  The outer corners are rounded with radius 1.4 m (>= the default
r_st = 1.3 m) so that Ass. 2.8 holds; the figure does not settle that detail.

``tb3-sandbox`` is the TurtleBot3 "world" arena, a real ROS map_server occupancy grid taken
unchanged from the navigation2 project (Apache-2.0; see ``data/TB3_SANDBOX_SOURCE.md``).
"""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources

from shapely.geometry import box

from trisearch.errors import MapError
from trisearch.grid import SQRT3
from trisearch.maps.model import SearchMap

__all__ = ["BUILTIN_MAPS", "load_builtin", "paper_fig1"]

_ROW = SQRT3 / 2.0  # row spacing for a = 1


def _hwall(y: float, x0: float, x1: float, t: float = 0.2) -> object:
    return box(x0, y - t / 2, x1, y + t / 2)


def _vwall(x: float, y0: float, y1: float, t: float = 0.2) -> object:
    return box(x - t / 2, y0, x + t / 2, y1)


def paper_fig1() -> SearchMap:
    """The reconstruction of Figure 1 (see the module docstring)."""
    margin, radius = 0.7, 1.4
    xmin, xmax = -margin, 29.5 + margin
    ymin, ymax = -margin, 29 * _ROW + margin
    area = box(xmin + radius, ymin + radius, xmax - radius, ymax - radius).buffer(
        radius, quad_segs=32
    )
    walls = {
        "wall W1": _hwall(10.5 * _ROW, 3.0, 13.0),
        "wall W2": _hwall(20.5 * _ROW, 8.0, 20.0),
        "wall W3": _vwall(17.25, 3.0, 13.0),
        "wall W4": _vwall(24.25, 12.0, 22.0),
        "wall W5": _vwall(5.25, 14.0, 22.0),
        "wall W6": _hwall(6.5 * _ROW, 20.5, 26.5),
    }
    starts = []
    for row, columns in ((0, range(29, 24, -1)), (1, range(29, 25, -1)), (2, range(29, 25, -1))):
        for c in columns:
            starts.append((c + 0.5 * (row % 2), row * _ROW))
    targets = [(x, y) for y in (4.0, 12.5, 21.5) for x in (4.0, 14.5, 25.5)]
    return SearchMap(
        area=area,
        obstacles=tuple(walls.values()),
        obstacle_names=tuple(walls),
        starts=tuple(starts),
        targets=tuple(targets),
        name="paper-fig1",
        description=(
            "A reconstruction (not the original) of Figure 1 of Yang's paper: 30 x 30 vertices "
            "(a = 1 m), six thin walls obeying Ass. 2.4, 13 starts at the bottom-right corner, "
            "nine evenly spread targets; corners rounded with radius 1.4 m."
        ),
        source="builtin:paper-fig1",
        grid_origin=(0.0, 0.0),
    ).validate()


def tb3_sandbox() -> SearchMap:
    """The TurtleBot3 world arena from navigation2 (a real ROS map)."""
    from trisearch.maps.rosmap import load_rosmap

    path = resources.files("trisearch.maps") / "data" / "tb3_sandbox.yaml"
    with resources.as_file(path) as p:
        m = load_rosmap(p)
    return m.with_(
        name="tb3-sandbox",
        source="builtin:tb3-sandbox",
        description=(
            "TurtleBot3 'world' arena (hexagonal room, nine pillars), a ROS map_server map "
            "from navigation2's nav2_bringup/maps (Apache-2.0)."
        ),
    )


def corridor() -> SearchMap:
    """Two rooms joined by a one-lane corridor (``data/corridor.geojson``; see its
    description): every assumption holds, and a robot that stops in the corridor cuts V_a."""
    from trisearch.maps.geojson import load_geojson

    path = resources.files("trisearch.maps") / "data" / "corridor.geojson"
    with resources.as_file(path) as p:
        m = load_geojson(p)
    return m.with_(name="corridor", source="builtin:corridor")


BUILTIN_MAPS: dict[str, Callable[[], SearchMap]] = {
    "paper-fig1": paper_fig1,
    "tb3-sandbox": tb3_sandbox,
    "corridor": corridor,
}


def load_builtin(name: str) -> SearchMap:
    """Load a built-in map by name (``paper-fig1``, ``tb3-sandbox``, ``corridor``)."""
    try:
        factory = BUILTIN_MAPS[name]
    except KeyError:
        raise MapError(
            f"unknown built-in map {name!r}; choose one of {', '.join(BUILTIN_MAPS)}"
        ) from None
    return factory()
