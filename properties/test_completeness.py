"""Theorem 3.1, completeness: situation I finds every target (each within r_st of its finder),
situation II visits every accessible vertex and ends with the coverage certificate.
S1, S2, S3; 1 to 6 robots; random environments satisfying Ass. 2.1-2.8 by construction.

spec: Theorem 3.1, eq. (1), eq. (2), eq. (3), §3.4
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from properties._support import check_property, n_examples
from trisearch.strategies import Environment, corridor_environments, environments

pytestmark = pytest.mark.spec("Theorem 3.1", "eq. (2)", "eq. (3)")

ALGORITHMS = st.sampled_from(["s1", "s2", "s3"])
SEEDS = st.integers(0, 2**32 - 1)


@settings(max_examples=n_examples(40))
@given(env=environments(max_cells=6, robots=(1, 6), targets=(1, 3)), algorithm=ALGORITHMS,
       seed=SEEDS)
def test_situation_1_finds_every_target(env: Environment, algorithm: str, seed: int) -> None:
    check_property("completeness", env, algorithm, 1, seed)


@settings(max_examples=n_examples(40))
@given(env=environments(max_cells=6, robots=(1, 6), targets=(0, 2)), algorithm=ALGORITHMS,
       seed=SEEDS)
def test_situation_2_visits_everything_and_covers(env: Environment, algorithm: str,
                                                  seed: int) -> None:
    check_property("completeness", env, algorithm, 2, seed)


@settings(max_examples=n_examples(25))
@given(env=corridor_environments(rooms=(2, 4), robots=(2, 4)), algorithm=ALGORITHMS,
       situation=st.sampled_from([1, 2]), seed=SEEDS)
def test_one_lane_corridors(env: Environment, algorithm: str, situation: int, seed: int) -> None:
    check_property("completeness", env, algorithm, situation, seed)
