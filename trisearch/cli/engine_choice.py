"""``--engine auto``: the reference on small maps, the compiled kernel on big ones.

Both engines give the same run (the differential property), so the choice is one of speed
only.  The kernel starts with a fixed cost (numba's import and its cache, about 2-3 s of CPU,
more on the very first run), the reference costs about 1 s of CPU per 5 000 vertices, more
with more robots; the kernel is picked when the map's estimated size, weighted by the robots,
reaches :data:`KERNEL_FROM`.  Picking the kernel is said on stderr, in one line.
"""

from __future__ import annotations

import math

from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["ENGINE_HELP", "KERNEL_FROM", "choose_engine", "estimated_vertices"]

#: estimated vertices x (1 + robots / 8) from which ``auto`` picks the kernel
KERNEL_FROM = 15_000

ENGINE_HELP = (f"auto (default: the reference on small maps, the compiled kernel from about "
               f"{KERNEL_FROM:,} vertices x (1 + robots/8), which it says on stderr), "
               f"reference (the explicit engine, whose trace records every choice, branch and "
               f"support) or kernel (compiled, the same run, faults included; its trace holds "
               f"positions and replays against the reference)")


def estimated_vertices(search_map: SearchMap, params: Params) -> int:
    """About |V_a|: the map's area over a T-grid vertex's share of it (sqrt(3)/2 a^2)."""
    return int(search_map.area.area / (math.sqrt(3.0) / 2.0 * params.a * params.a))


def choose_engine(requested: str, search_map: SearchMap, params: Params,
                  robots: int) -> tuple[str, str | None]:
    """(engine, the line to say on stderr or None): ``requested`` unless it is ``auto``, then
    the engine by size (module doc).  Only the kernel is said (the reference is the old
    default, and a run that fails on bad input says one line only: the error)."""
    if requested != "auto":
        return requested, None
    n = estimated_vertices(search_map, params)
    if n * (1.0 + robots / 8.0) < KERNEL_FROM:
        return "reference", None
    return "kernel", (f"engine kernel (--engine auto: about {n:,} vertices, {robots} robot(s); "
                      f"the kernel from {KERNEL_FROM:,} x 8/(8 + robots) vertices, "
                      f"--engine reference for the explicit engine)")
