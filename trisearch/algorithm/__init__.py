"""§3 of the paper: the distributed search algorithm (S3) and its base variants S1, S2.

One room per idea (ARCHITECTURE.md): ``knowledge`` (explored map, T_ki), ``communication``
(N_c, map sharing, broadcasts), ``priority`` (choosing order), ``choose`` (eq. (1)),
``repulsion`` (Def. 2.3), ``bfs`` (§3.2, Def. 2.4), ``stop`` (eqs. (2), (3)), ``motion``
(§3.3), ``loop`` (§3.1 steps 1-7, :class:`Engine`, :func:`simulate`), ``variants`` (S1, S2, S3),
``world`` (the true geometry, precomputed once), ``checks`` (independent collision count),
``trace`` (JSON Lines traces and :func:`replay`).  No module here imports plotting or the CLI.

>>> from trisearch.maps import load_builtin
>>> simulate(load_builtin("paper-fig1"), robots=13, seed=0).collisions["total"]
0
"""

from trisearch.algorithm.choose import Choice, ChoiceView, choose
from trisearch.algorithm.loop import Engine, LoopRecord, RunResult, simulate
from trisearch.algorithm.trace import ReplayError, replay, trace_lines, write_trace
from trisearch.algorithm.variants import VARIANTS, Variant, get_variant
from trisearch.algorithm.world import World

__all__ = [
    "Choice", "ChoiceView", "Engine", "LoopRecord", "ReplayError", "RunResult", "VARIANTS",
    "Variant", "World", "choose", "get_variant", "replay", "simulate", "trace_lines",
    "write_trace",
]
