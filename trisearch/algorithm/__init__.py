"""§3 of the paper: the distributed search algorithm (S3) and its base variants S1, S2.

One room per idea (ARCHITECTURE.md): ``knowledge`` (explored map, T_ki), ``communication``
(N_c, map sharing, broadcasts), ``priority`` (choosing order), ``choose`` (eq. (1)),
``repulsion`` (Def. 2.3), ``bfs`` (§3.2, Def. 2.4), ``stop`` (eqs. (2), (3)), ``motion``
(§3.3), ``loop`` (§3.1 steps 1-7, :class:`Engine`, :func:`simulate`), ``variants`` (S1, S2, S3),
``world`` (the true geometry, precomputed once), ``checks`` (independent collision count),
``trace`` (JSON Lines traces and :func:`replay`).  No module here imports plotting or the CLI.
The names below are imported from their modules on first use: the compiled kernel takes
``variants``, ``faults``, ``world`` and ``result`` without the reference engine.

>>> from trisearch.algorithm import simulate
>>> from trisearch.maps import load_builtin
>>> simulate(load_builtin("paper-fig1"), robots=13, seed=0).collisions["total"]
0
"""

from __future__ import annotations

import importlib
from typing import Any

#: every public name of the package, and the module that holds it
_HOMES = {
    "Choice": "choose", "ChoiceView": "choose", "choose": "choose",
    "Engine": "loop", "LoopRecord": "loop", "RunResult": "loop", "simulate": "loop",
    "ReplayError": "trace", "replay": "trace", "trace_lines": "trace", "write_trace": "trace",
    "VARIANTS": "variants", "Variant": "variants", "get_variant": "variants",
    "World": "world",
}

__all__ = [
    "Choice", "ChoiceView", "Engine", "LoopRecord", "ReplayError", "RunResult", "VARIANTS",
    "Variant", "World", "choose", "get_variant", "replay", "simulate", "trace_lines",
    "write_trace",
]


def __getattr__(name: str) -> Any:
    """A public name, imported from its module on first use (module doc)."""
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{_HOMES[name]}"), name)
    globals()[name] = value
    return value
