"""The public hypothesis strategies: eager validation, and assumptions by construction."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis.errors import InvalidArgument

from trisearch.assumptions import check_all
from trisearch.strategies import VIOLABLE, Environment, environments, violating

INVALID_CALLS = [
    (environments, {"min_cells": 0}),
    (environments, {"min_cells": 5, "max_cells": 2}),
    (environments, {"min_cells": 1.5}),
    (environments, {"robots": 0}),
    (environments, {"robots": (3, 1)}),
    (environments, {"robots": "2"}),
    (environments, {"targets": (-1, 2)}),
    (environments, {"params": object()}),
    (violating, {"assumption": "2.3"}),
    (violating, {"assumption": "9.9"}),
]


@pytest.mark.parametrize("fn,kwargs", INVALID_CALLS)
def test_invalid_arguments_raise_eagerly(fn: object, kwargs: dict) -> None:
    with pytest.raises(InvalidArgument):
        fn(**kwargs)  # type: ignore[operator]


@settings(max_examples=25)
@given(environments(max_cells=12, robots=(1, 4), targets=(0, 3)))
def test_environments_satisfy_every_assumption(env: Environment) -> None:
    results = check_all(env.search_map, env.params)
    failed = {r.id: r.detail for r in results if not r.holds}
    assert not failed
    assert len(env.search_map.starts) == env.robots


@pytest.mark.parametrize("assumption", VIOLABLE)
def test_violating_breaks_exactly_one(assumption: str) -> None:
    @settings(max_examples=8)
    @given(violating(assumption, max_cells=10))
    def inner(env: Environment) -> None:
        results = {r.id: r for r in check_all(env.search_map, env.params)}
        broken = {k for k, r in results.items() if not r.holds and k != "coverage"}
        assert broken == {assumption}, {k: results[k].detail for k in broken}

    inner()
