"""Tiny maps whose chains are small enough to derive by hand or to print whole.

Default parameters (a = 1 m, r_st = r_so = 1.3 m, r_c = 2.05 m).  The paths are one vertex wide:
they break Ass. 2.4 (W_pass = 1 m < a + 2 r_safe), on purpose, because that is where the
choices are few enough to count and where head-on waits (``s3`` (literal eq. (1))) can trap robots.
The hexagon and the strip satisfy the geometry of a tiny room.

>>> m, p = example("path-4")
>>> m.starts
((1.0, 0.0),)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from shapely.geometry import Point, box

from trisearch.errors import InputError
from trisearch.maps.model import Point2, SearchMap
from trisearch.params import Params

if TYPE_CHECKING:
    from trisearch.algorithm.loop import Engine

__all__ = ["EXAMPLES", "example", "head_on_meeting", "path_map", "room_map"]


def path_map(n: int, starts: Sequence[float] = (0.0,), targets: Sequence[Point2] = (),
             name: str | None = None) -> SearchMap:
    """A path of ``n`` vertices (0,0)..(n-1,0) along the x axis; starts given by x."""
    return SearchMap(area=box(-0.5, -0.5, n - 0.5, 0.5),
                     starts=tuple((float(x), 0.0) for x in starts), targets=tuple(targets),
                     name=name or f"path-{n}", grid_origin=(0.0, 0.0))


def room_map(width: float, height: float, robots: int = 1,
             targets: Sequence[Point2] = (), name: str | None = None) -> SearchMap:
    """A ``width`` x ``height`` m room with corners rounded to 1.02 r_st (Ass. 2.8), grid origin
    at (1.5, 1.5), and ``robots`` starts at the accessible vertices nearest its lower-left
    corner (Ass. 2.2), as :func:`trisearch.strategies.environments` builds one cell."""
    from trisearch.accessibility import accessibility

    p = Params()
    radius = 1.02 * p.r_st
    if min(width, height) <= 2 * radius:
        raise InputError(f"room_map: width and height must exceed {2 * radius:g} m")
    area = box(radius, radius, width - radius, height - radius).buffer(radius, quad_segs=32)
    base = SearchMap(area=area, targets=tuple(targets), grid_origin=(1.5, 1.5),
                     name=name or f"room-{width:g}x{height:g}")
    acc = accessibility(base, p)
    corner = Point(0.0, 0.0)
    near = sorted(acc.V_a, key=lambda v: (round(Point(acc.grid.point(v)).distance(corner), 9),
                                          v))
    if robots > len(near):
        raise InputError(f"room_map: {robots} robots but only {len(near)} accessible vertices")
    return base.with_(starts=tuple(acc.grid.point(v) for v in near[:robots]))


def _hexagon() -> SearchMap:
    # a disc of radius 1.4 around (0, 0): the centre and its six neighbours (7 vertices)
    return SearchMap(area=Point(0.0, 0.0).buffer(1.4, quad_segs=32), starts=((1.0, 0.0),
                     (0.5, 0.8660254037844386)), targets=((-1.2, 0.0),), name="hexagon",
                     grid_origin=(0.0, 0.0))


def _strip() -> SearchMap:
    # two rows of the T grid: (0,0)..(3,0) and (0,1)..(3,1), 8 vertices
    return SearchMap(area=box(-0.45, -0.45, 4.0, 1.25), starts=((3.0, 0.0), (3.5, 0.8660254)),
                     targets=((0.5, 0.9),), name="strip", grid_origin=(0.0, 0.0))


#: name -> (description, builder)
EXAMPLES: dict[str, tuple[str, Callable[[], SearchMap]]] = {
    "path-3": ("3-vertex path, 1 start at an end, no target", lambda: path_map(3)),
    "path-4": ("4-vertex path, 1 start at the second vertex, no target",
               lambda: path_map(4, starts=(1.0,))),
    "path-5-target": ("5-vertex path, start at the second vertex, a target seen only from "
                      "the far end", lambda: path_map(5, starts=(1.0,), targets=((4.4, 0.0),),
                                                      name="path-5-target")),
    "path-5-two": ("5-vertex path, 2 starts at the second and fourth vertex, no target",
                   lambda: path_map(5, starts=(1.0, 3.0), name="path-5-two")),
    "hexagon": ("7 vertices (a centre and its ring), 2 starts, 1 target", _hexagon),
    "strip": ("two rows of 4 vertices, 2 starts, 1 target", _strip),
    "room": ("a 3 m x 3 m room (7 vertices), 3 starts, 1 target",
             lambda: room_map(3.0, 3.0, 3, targets=((2.2, 2.0),), name="room")),
    "room-6x3": ("a 6 m x 3 m room (16 vertices), 3 starts, 2 targets",
                 lambda: room_map(6.0, 3.0, 3, targets=((5.2, 2.1), (2.0, 2.2)),
                                  name="room-6x3")),
}


def example(name: str) -> tuple[SearchMap, Params]:
    """The example map ``name`` (see :data:`EXAMPLES`) and its parameters."""
    try:
        _, build = EXAMPLES[name]
    except KeyError:
        raise InputError(f"unknown example {name!r}; choose one of {', '.join(EXAMPLES)}"
                         ) from None
    return build().validate(), Params()


def head_on_meeting(variant: str = "s3") -> Engine:
    """The hand-made head-on meeting: robots at 3 and 4 of a 9-vertex corridor, both knowing
    vertices 1..7 and each on a route through the other (flag up).  Under eq. (1)'s wait
    (``s3``) it is a trap: both wait for ever; ``s3-replan`` escapes."""
    from trisearch.algorithm.loop import Engine
    from trisearch.algorithm.world import World

    world = World.build(path_map(9, starts=(3.0, 4.0)), Params())
    eng = Engine(world, robots=2, situation=2, variant=variant)
    for r in eng.robots:
        for i in range(1, 8):
            r.knowledge.visit((i, 0), world.adjacency)
        r.flag = True
    eng.robots[0].route = ((4, 0), (5, 0), (6, 0), (7, 0), (8, 0))
    eng.robots[1].route = ((3, 0), (2, 0), (1, 0), (0, 0))
    return eng
