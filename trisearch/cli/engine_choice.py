"""``--engine auto``: the reference on small maps, the compiled kernel on big ones.

Both engines give the same run (the differential property), so the choice is one of speed
only.  The kernel starts with a fixed cost (numba's import and its cache, about 2-3 s of CPU,
more on the very first run), the reference costs about 1 s of CPU per 5 000 vertices, more
with more robots; the kernel is picked when the map's estimated size, weighted by the robots,
reaches :data:`KERNEL_FROM`.  The choice is said on stderr, in one line.
"""

from __future__ import annotations

import math
import sys

from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["ENGINE_HELP", "KERNEL_FROM", "choose_engine", "estimated_vertices"]

#: estimated vertices x (1 + robots / 8) from which ``auto`` picks the kernel
KERNEL_FROM = 15_000

ENGINE_HELP = (f"auto (default: the reference on small maps, the compiled kernel from about "
               f"{KERNEL_FROM:,} vertices x (1 + robots/8), said on stderr), reference (the "
               f"explicit engine, whose trace records every choice, branch and support) or "
               f"kernel (compiled, the same run, faults included; its trace holds positions "
               f"and replays against the reference)")


def estimated_vertices(search_map: SearchMap, params: Params) -> int:
    """About |V_a|: the map's area over a T-grid vertex's share of it (sqrt(3)/2 a^2)."""
    return int(search_map.area.area / (math.sqrt(3.0) / 2.0 * params.a * params.a))


def choose_engine(requested: str, search_map: SearchMap, params: Params, robots: int, *,
                  command: str = "run") -> str:
    """``requested`` unless it is ``auto``: then the engine by size (module doc), said on
    stderr."""
    if requested != "auto":
        return requested
    n = estimated_vertices(search_map, params)
    engine = "kernel" if n * (1.0 + robots / 8.0) >= KERNEL_FROM else "reference"
    print(f"trisearch {command}: engine {engine} (--engine auto: about {n:,} vertices, "
          f"{robots} robot(s); the kernel from {KERNEL_FROM:,} x 8/(8 + robots) vertices)",
          file=sys.stderr)
    return engine
