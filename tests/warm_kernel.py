"""Fill numba's on-disk cache with the kernel's compiled functions before the test workers start.

    python tests/warm_kernel.py search|others

With pytest-xdist every worker is a fresh process: on a clean clone each one compiled the
same kernel functions (run_search's four specialisations, the baselines' loop, the chain
explorer, the summary's clearance) on its own, a minute or more of CPU per worker.  The root
conftest.py runs the two halves of this script side by side, once, before the workers come up
(``-n 2`` or more only); the workers then load the functions from the cache.  Nothing is
measured here: the tests that need a cold cache make their own (``NUMBA_CACHE_DIR``).
"""

from __future__ import annotations

import sys


def _search() -> None:
    """run_search in its four forms (plain, faults, s3-robust, both) and the compiled summary
    (kernel.warm_up), the clearance's binned pairs (more than FEW_ROBOTS robots) and the move
    lengths."""
    from shapely.geometry import box

    from trisearch.algorithm.faults import Faults, RobotFailure
    from trisearch.kernel import KernelWorld, simulate_kernel, warm_up
    from trisearch.kernel._clearance import FEW_ROBOTS
    from trisearch.kernel._motion import nb_move_lengths
    from trisearch.maps.model import SearchMap
    from trisearch.params import Params

    warm_up(Faults((RobotFailure(0, 1),), message_loss=0.1), ["s3", "s3-robust"])
    warm_up(None, ["s3", "s3-robust"])
    room = SearchMap(area=box(0.0, 0.0, 12.0, 12.0), targets=((11.5, 11.5),), name="warm-up")
    robots = FEW_ROBOTS + 1
    kw = KernelWorld.build(room, Params(), robots=robots)
    result = simulate_kernel(None, kworld=kw, robots=robots, situation=2, seed=0)
    result._clearance(compiled=True)
    nb_move_lengths(result.positions, *kw.coordinates())


def _others() -> None:
    """The baselines' compiled loop (kernel.warm_baselines) and the compiled chain explorer."""
    from trisearch.kernel import warm_baselines
    from trisearch.kernel.chain import build_chain_compiled
    from trisearch.markov import example

    warm_baselines()
    build_chain_compiled(*example("path-4"), robots=1, algorithm="s3", situation=2)


PARTS = {"search": _search, "others": _others}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in PARTS:
        sys.exit(f"usage: python tests/warm_kernel.py {'|'.join(PARTS)}")
    PARTS[sys.argv[1]]()
