"""kernel.warm_up, which sweeps, SMC sources and benchmarks/faults.py call before they fork:
it runs the specialisations of run_search the runs will take and the summary's compiled
functions (a single small run leaves those interpreted), and the baselines' loop only when a
baseline is among the runs' algorithms."""

from __future__ import annotations

from typing import Any

import pytest

import trisearch.kernel as kernel
import trisearch.kernel._motion as kmotion
from trisearch.algorithm.faults import Faults, RobotFailure
from trisearch.kernel.engine import KernelResult


def test_warm_up_runs_each_specialisation_and_the_compiled_summary(
        monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[Any] = []
    real_run, real_times = kernel.simulate_kernel, kmotion.nb_move_times
    real_clear, real_coll = KernelResult._clearance, KernelResult._discrete_collisions

    def run(*a: Any, **k: Any) -> KernelResult:
        seen.append(("run", k.get("algorithm", "s3"), k.get("faults") is not None))
        return real_run(*a, **k)

    def times(*a: Any) -> Any:
        seen.append(("motion",))
        return real_times(*a)

    def clear(self: KernelResult, compiled: bool | None = None) -> Any:
        seen.append(("clearance", compiled))
        return real_clear(self, compiled)

    def coll(self: KernelResult, compiled: bool | None = None) -> Any:
        seen.append(("collisions", compiled))
        return real_coll(self, compiled)

    monkeypatch.setattr(kernel, "simulate_kernel", run)
    monkeypatch.setattr(kmotion, "nb_move_times", times)
    monkeypatch.setattr(KernelResult, "_clearance", clear)
    monkeypatch.setattr(KernelResult, "_discrete_collisions", coll)
    monkeypatch.setattr(kernel, "warm_baselines", lambda: seen.append(("baselines",)))
    kernel.warm_up(Faults((RobotFailure(0, 3),)), ["s3", "s3-robust"])
    runs = {s[1:] for s in seen if s[0] == "run"}
    assert runs == {("s3", False), ("s3", True), ("s3-robust", True)}
    assert ("motion",) in seen and ("clearance", True) in seen and ("collisions", True) in seen
    assert ("baselines",) not in seen  # no baseline asked for: their loop is not compiled
    kernel.warm_up(None, ["s3", "lf"])
    assert ("baselines",) in seen
