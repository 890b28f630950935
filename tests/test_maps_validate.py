"""SearchMap.validate asks every obstacle at once and, when one is bad, names the first bad
one as the one-by-one check did (issue 23: the speckle map's 2 879 obstacles)."""

from __future__ import annotations

import math

import pytest
from shapely.geometry import LineString, Polygon, box

from trisearch.errors import MapError
from trisearch.maps.model import SearchMap


def _map(*obstacles: object) -> SearchMap:
    return SearchMap(area=box(0, 0, 20, 20), obstacles=tuple(obstacles), source="m.geojson")


def test_many_good_obstacles_pass() -> None:
    obs = [box(x, y, x + 0.5, y + 0.5) for x in range(1, 19, 2) for y in range(1, 19, 2)]
    assert _map(*obs).validate().obstacles == tuple(obs)


@pytest.mark.parametrize(("bad", "said"), [
    (Polygon([(5, 5), (6, 6), (6, 5), (5, 6)]), "obstacle 1: invalid polygon"),
    (Polygon([(5, 5), (6, math.nan), (6, 5)]), "obstacle 1: coordinate"),
    (Polygon(), "obstacle 1: polygon is empty"),
    (LineString([(5, 5), (6, 6)]), "obstacle 1: expected a polygon, got LineString"),
])
def test_the_first_bad_obstacle_is_named(bad: object, said: str) -> None:
    with pytest.raises(MapError, match=f"m.geojson: {said}"):
        _map(box(1, 1, 2, 2), bad, Polygon([(9, 9), (10, 10), (10, 9), (9, 10)])).validate()


def test_overlapping_obstacles_are_named_in_order() -> None:
    with pytest.raises(MapError, match="obstacle 1 and obstacle 2 overlap"):
        _map(box(1, 1, 2, 2), box(5, 5, 7, 7), box(6, 6, 8, 8), box(6.5, 6.5, 9, 9)).validate()
    _map(box(1, 1, 2, 2), box(2, 1, 3, 2)).validate()  # touching is not refused here
