"""The assumptions' promise: whenever Ass. 2.4-2.8 hold, the coverage certificate holds
(every point of A_d within r_st of an accessible vertex).  Tried on environments built to
satisfy them and on ones that break one assumption (which may or may not break coverage).

spec: Ass. 2.4, Ass. 2.5, Ass. 2.6, Ass. 2.7, Ass. 2.8
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from properties._support import n_examples
from trisearch.assumptions import check_all
from trisearch.strategies import VIOLABLE, Environment, environments, violating
from trisearch.verify.counters import record_example

pytestmark = pytest.mark.spec("Ass. 2.4", "Ass. 2.5", "Ass. 2.6", "Ass. 2.7", "Ass. 2.8")

ANY_ENV = st.one_of(environments(max_cells=8),
                    *[violating(a, max_cells=8) for a in VIOLABLE])


@settings(max_examples=n_examples(40))
@given(env=ANY_ENV)
def test_assumptions_imply_coverage(env: Environment) -> None:
    results = {r.id: r for r in check_all(env.search_map, env.params)}
    premises = all(results[f"2.{n}"].holds for n in range(4, 9))
    if premises:
        assert results["coverage"].holds, results["coverage"].detail
    record_example(False)
