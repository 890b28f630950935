"""One verification case on a user's map, how to run it, and what to measure on the run.

A :class:`Case` is everything that decides a run: the map *with* its starts and targets, the
parameters, the algorithm, the number of robots, the situation and the seed.  Its map is what a
counterexample directory stores, so ``trisearch replay DIR`` re-runs exactly the same search.

Which engine runs a case is one knob, :func:`run_case`'s ``engine`` (default: the environment
variable ``TRISEARCH_ENGINE``, else ``reference``): ``reference`` is :mod:`trisearch.algorithm`,
``kernel`` the compiled form in :mod:`trisearch.kernel` when it is built (it must expose a
``simulate`` with the signature of :func:`trisearch.algorithm.simulate`; the differential
properties prove it gives the same runs).  Counterexamples are always replayed with the
reference engine.

>>> from trisearch.maps import load_builtin
>>> from trisearch.params import Params
>>> m = load_builtin("paper-fig1")
>>> c = Case(m, Params(), "s3", 2, 1, 5)
>>> r = run_case(c)
>>> r.terminated, stall_length(r) < r.loops
(True, True)
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

from trisearch._strategies.case import Case
from trisearch.algorithm.loop import RunResult
from trisearch.errors import InputError

__all__ = ["ENGINES", "Case", "KernelRun", "case_metrics", "run_case", "simulator", "stall_length"]

#: The engines a case can run on.
ENGINES = ("reference", "kernel")


class KernelRun:
    """A kernel result seen as the checks of :mod:`trisearch.verify.checks` read a run: the
    summary's fields, the paths and the exact clearance; no per-loop ``records`` (``None``),
    so a trace or picture of it is made by re-running the case on the reference."""

    records = None

    def __init__(self, result: Any) -> None:
        s = result.summary()
        self.kernel = result
        self.situation, self.robots, self.params = result.situation, result.robots, result.params
        paths = result.paths() if callable(result.paths) else result.paths
        self.paths, self.loops, self.terminated = paths, result.loops, result.terminated
        self.targets_found, self.max_loops = s["targets_found"], result.max_loops
        self.clearance, self.collisions = result.clearance, s["collisions"]
        self.visited, self.V_a = s["visited_vertices"], s["accessible_vertices"]
        self.reason, self.targets_total = s["reason"], s["targets_total"]
        self.faults, self.fault_report = result.faults, s.get("faults")
        self.summary = result.summary


def _engine_name(engine: str | None) -> str:
    """``engine``, else ``$TRISEARCH_ENGINE``, else ``reference``."""
    return engine or os.environ.get("TRISEARCH_ENGINE", "reference")


def simulator(engine: str | None = None) -> Callable[..., RunResult]:
    """The ``simulate`` function of ``engine`` (default ``$TRISEARCH_ENGINE``, else
    ``reference``); :class:`InputError` for an unknown or unavailable engine."""
    engine = _engine_name(engine)
    if engine == "reference":
        from trisearch.algorithm.loop import simulate

        return simulate
    if engine == "kernel":
        try:
            from trisearch.kernel import simulate_kernel
        except ImportError as exc:
            raise InputError(f"engine 'kernel': trisearch.kernel cannot be imported here "
                             f"({exc}); use --engine reference") from None

        def kernel_simulate(*args: Any, **kwargs: Any) -> KernelRun:
            return KernelRun(simulate_kernel(*args, **kwargs))

        return kernel_simulate  # type: ignore[return-value]
    raise InputError(f"engine {engine!r}: choose one of {', '.join(ENGINES)}")


def run_case(case: Case, *, engine: str | None = None, world: Any = None) -> RunResult:
    """Run ``case`` on ``engine`` (module doc); ``world`` is a prebuilt
    :class:`~trisearch.algorithm.World` of exactly this map and parameters, if any."""
    extra: dict[str, Any] = {"max_loops": case.max_loops}
    if case.faults.active:
        extra["faults"] = case.faults
    simulate = simulator(engine)
    if world is not None:
        return simulate(None, algorithm=case.algorithm, robots=case.robots,
                        situation=case.situation, seed=case.seed, world=world, **extra)
    return simulate(case.search_map, case.params, algorithm=case.algorithm, robots=case.robots,
                    situation=case.situation, seed=case.seed, **extra)


def stall_length(result: RunResult) -> int:
    """The longest run of consecutive loops in which no robot stood on a vertex that no robot
    had stood on before (0 when every loop reaches a new vertex)."""
    seen: set = set()
    longest = current = 0
    steps = len(result.paths[0]) if result.paths else 0
    for k in range(steps):
        new = False
        for path in result.paths:
            if path[k] not in seen:
                seen.add(path[k])
                new = True
        if new or k == 0:
            current = 0
        else:
            current += 1
            longest = max(longest, current)
    return longest


def case_metrics(result: RunResult) -> dict[str, float]:
    """What the search is steered by: ``separation`` (closest approach of two robot centres,
    m, the engine's exact clearance when it has one; infinite with one robot), ``stall``
    (:func:`stall_length`) and ``loops``."""
    from trisearch.verify.continuous import min_separation

    clear = getattr(result, "clearance", None)
    sep = clear.min_distance if clear is not None else min_separation(result).lower_bound
    return {"separation": sep, "stall": float(stall_length(result)),
            "loops": float(result.loops)}
