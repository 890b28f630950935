"""``cli.jsontext.dumps`` writes what ``json.dumps(obj, indent=1, allow_nan=False)`` writes.

``check --json`` uses it (issue 23: the speckle map's 5.8 MB of JSON); the text must be the
standard library's, character for character, and what the standard library refuses is still
refused.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from trisearch.cli.jsontext import dumps


def _random_value(rng: np.random.Generator, depth: int = 0) -> object:
    kind = int(rng.integers(0, 11 if depth < 4 else 6))
    if kind == 0:
        return float(rng.choice([0.0, -0.0, 1e-7, 5e-324, 1e300, -2.5, 0.1 + 0.2, 1e16, 123.0]))
    if kind == 1:
        return float(rng.normal() * 10 ** int(rng.integers(-8, 9)))
    if kind == 2:
        return int(rng.integers(-10**6, 10**6))
    if kind == 3:
        return [None, True, False][int(rng.integers(0, 3))]
    if kind == 4:
        return "".join(rng.choice(list('ab "\\\n\t/<>&\u00e9\u2028\U0001f600\x00'),
                                  int(rng.integers(0, 8))))
    if kind == 5:
        return np.float64(rng.normal())  # a float subclass: json writes float.__repr__
    if kind in (6, 7):  # a point, a ring of points
        pts = [[float(x), float(y)] for x, y in rng.normal(size=(int(rng.integers(0, 4)), 2))]
        return pts[0] if kind == 6 and pts else pts
    if kind == 8:
        return tuple(_random_value(rng, depth + 1) for _ in range(int(rng.integers(0, 4))))
    if kind == 9:
        return [_random_value(rng, depth + 1) for _ in range(int(rng.integers(0, 5)))]
    return {f"k{i}\u00e9\"": _random_value(rng, depth + 1) for i in range(int(rng.integers(0, 5)))}


@pytest.mark.parametrize("seed", range(20))
def test_the_text_is_jsons(seed: int) -> None:
    rng = np.random.default_rng(seed)
    value = [_random_value(rng) for _ in range(30)]
    assert dumps(value) == json.dumps(value, indent=1, allow_nan=False)


def test_scalars_empty_containers_and_what_json_refuses() -> None:
    for value in (1.5, "x", None, True, 7, [], {}, [[]], {"a": {}}, [1.0, 2], (1.0, 2.0)):
        assert dumps(value) == json.dumps(value, indent=1, allow_nan=False)
    assert dumps({1: "a", 2.5: True}) == json.dumps({1: "a", 2.5: True}, indent=1)
    for bad in ([1.0, math.nan], {"a": math.inf}, [[0.0, -math.inf]]):
        with pytest.raises(ValueError):
            dumps(bad)
    with pytest.raises(TypeError):
        dumps({"a": object()})
    with pytest.raises(TypeError):
        dumps([np.int64(3)])  # json does not write numpy integers either
