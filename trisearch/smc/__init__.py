"""Statistical model checking (``trisearch smc``): properties of the search checked on runs,
with stated error bounds, where the exact chain (:mod:`trisearch.markov`) cannot go.

Beside :mod:`trisearch.sweep` (its store and executors); nothing in the core imports it.
"""

from trisearch.smc.check import SmcResult, SmcSettings, check_property
from trisearch.smc.property import Property, parse_property

__all__ = ["Property", "SmcResult", "SmcSettings", "check_property", "parse_property"]
