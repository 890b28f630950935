"""World (algorithm/world.py) at its edges (issue 27): a map without starts gets the vertices
nearest the area's bottom-right corner, a map whose V_a is empty is refused, a prebuilt
accessibility is used as given, and every bad run argument is refused naming it."""

from __future__ import annotations

import math

import pytest

from trisearch.accessibility import accessibility
from trisearch.algorithm.world import World, resolve_starts
from trisearch.errors import InputError
from trisearch.maps import load_builtin
from trisearch.params import Params

CORRIDOR = load_builtin("corridor")
WORLD = World.build(CORRIDOR, Params())


def test_a_map_without_starts_starts_nearest_the_bottom_right_corner() -> None:
    w = World.build(CORRIDOR.with_(starts=()), Params(), robots=3)
    assert w.starts_generated and not WORLD.starts_generated
    _, miny, maxx, _ = CORRIDOR.area.bounds
    far = [math.hypot(w.xy[v][0] - maxx, w.xy[v][1] - miny) for v in w.V_a]
    near = sorted(math.hypot(w.xy[v][0] - maxx, w.xy[v][1] - miny) for v in w.starts)
    assert near == pytest.approx(sorted(far)[:3])
    assert len(set(w.starts)) == 3 and set(w.starts) <= w.V_a
    assert World.build(CORRIDOR.with_(starts=()), Params()).starts == w.starts[:1]


def test_a_map_with_no_accessible_vertex_is_refused() -> None:
    """A 5 m wide corridor has no point 3 m from every wall."""
    with pytest.raises(InputError, match=r"^builtin:corridor: no accessible vertex \(V_a is "
                                         r"empty at a = 1.0, r_safe = 3.0\)$"):
        World.build(CORRIDOR, Params(r_safe=3.0))


def test_a_prebuilt_accessibility_is_used() -> None:
    acc = accessibility(CORRIDOR, Params())
    w = World.build(CORRIDOR, Params(), acc=acc)
    assert w.V_a is acc.V_a and w.adjacency == WORLD.adjacency and w.starts == WORLD.starts


@pytest.mark.parametrize("robots,situation,starts,message", [
    (0, 1, None, "robots must be a positive integer, got 0"),
    (True, 1, None, "robots must be a positive integer, got True"),
    (1.5, 1, None, "robots must be a positive integer, got 1.5"),
    (1, 3, None, "situation must be 1 or 2, got 3"),
    (4, 1, None, "corridor: 4 robots but the map has only 3 start places"),
    (2, 1, [(3, 1)], "need 2 starts, got 1"),
    (1, 1, [(99, 99)], r"start \(99, 99\) is not an accessible vertex of V_a"),
    (2, 1, "same", r"two robots share a start vertex \(Ass. 2.2: different vertices\)"),
])
def test_bad_run_arguments(robots, situation, starts, message) -> None:
    if starts == "same":
        starts = [WORLD.starts[0], WORLD.starts[0]]
    with pytest.raises(InputError, match=f"{message}$"):
        resolve_starts(WORLD, robots, situation, starts)


def test_good_run_arguments() -> None:
    assert resolve_starts(WORLD, 2, 2) == list(WORLD.starts[:2])
    given = [WORLD.starts[2], WORLD.starts[0]]
    assert resolve_starts(WORLD, 2, 1, given) == given
