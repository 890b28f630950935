"""Theorem 3.1 exactly: the absorbing Markov chain of the search on a small map.

``build_chain`` explores every reachable joint state with the engine's own choose distributions
(chain.py, states.py; ``trisearch.kernel.chain.build_chain_compiled`` builds the same chain on
the compiled kernel, ~15x faster); ``analyse`` checks absorption by a reverse search and
solves the fundamental matrix (analysis.py); ``storm_check`` asks the Storm model checker for
the same numbers (storm.py, needs ``pip install stormpy``).

>>> from trisearch.markov import analyse, build_chain, example
>>> a = analyse(build_chain(*example("path-4"), robots=1, algorithm="s1", situation=2))
>>> a.absorbing_with_probability_1, a.expected_loops
(True, 5.5)
"""

from trisearch.markov.analysis import ChainAnalysis, analyse, fundamental_matrix
from trisearch.markov.chain import (
    MarkovChain,
    StateSpaceTooLarge,
    build_chain,
    chain_from_engine,
    loop_distribution,
)
from trisearch.markov.examples import EXAMPLES, example
from trisearch.markov.states import StateCodec, describe_state
from trisearch.markov.storm import StormResult, StormUnavailable, storm_check, to_drn

__all__ = [
    "EXAMPLES", "ChainAnalysis", "MarkovChain", "StateCodec", "StateSpaceTooLarge",
    "StormResult", "StormUnavailable", "analyse", "build_chain", "chain_from_engine",
    "describe_state", "example", "fundamental_matrix", "loop_distribution", "storm_check",
    "to_drn",
]
