"""Collision-freedom of S1-S3, in discrete and in continuous time.

Discrete: never two robots on one vertex, never a swap along an edge, never entering a vertex
that another robot occupies at the start of the loop (the rule of §3.1 step 4 in our reading).
Continuous: under the motion model of §3.3 the centres stay >= 2 r_rob apart, with the smallest
distance certified by exact segment distances and sampling every 0.01 s (see
:mod:`trisearch.verify.continuous`).

spec: §3.1 step 4, §3.1 step 7, §3.3
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from properties._support import check_property, n_examples, run_env
from trisearch.strategies import Environment, corridor_environments, environments
from trisearch.verify.continuous import min_separation

pytestmark = pytest.mark.spec("§3.1 step 4", "§3.1 step 7", "§3.3")

ALGORITHMS = st.sampled_from(["s1", "s2", "s3"])
ENVS = st.one_of(environments(max_cells=6, robots=(2, 6)),
                 corridor_environments(rooms=(2, 3), robots=(2, 4)))


@settings(max_examples=n_examples(40))
@given(env=ENVS, algorithm=ALGORITHMS, situation=st.sampled_from([1, 2]),
       seed=st.integers(0, 2**32 - 1))
def test_discrete_collision_free(env: Environment, algorithm: str, situation: int,
                                 seed: int) -> None:
    check_property("collision-free-discrete", env, algorithm, situation, seed)


@settings(max_examples=n_examples(20))
@given(env=ENVS, algorithm=ALGORITHMS, situation=st.sampled_from([1, 2]),
       seed=st.integers(0, 2**32 - 1))
def test_continuous_collision_free(env: Environment, algorithm: str, situation: int,
                                   seed: int) -> None:
    check_property("collision-free-continuous", env, algorithm, situation, seed)


def test_continuous_separation_is_reported_as_a_number() -> None:
    """On paper-fig1 with 13 robots the closest approach is sqrt(3)/2 a (two robots on the
    parallel sides of a rhombus), certified to within v_max dt."""
    from trisearch.maps import load_builtin
    from trisearch.params import Params

    env = Environment(load_builtin("paper-fig1"), Params(), 13)
    sep = min_separation(run_env(env, "s3", 1, 3))
    assert 2 * env.params.r_rob <= sep.lower_bound <= 3 ** 0.5 / 2 + 1e-9
    print(f"closest approach: {sep}")
