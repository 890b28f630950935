"""The properties the suites verify, as plain functions of a finished run.

Each returns a list of failure messages (empty: the property holds).  The property suites in
``properties/`` call them on random environments, and ``trisearch replay`` calls them again on
a stored counterexample, so a property is written once.
"""

from __future__ import annotations

from collections.abc import Callable

from trisearch.algorithm.loop import RunResult
from trisearch.maps.model import SearchMap
from trisearch.verify.continuous import min_separation

__all__ = ["CHECKS", "absorption_bound", "check_absorption", "check_completeness",
           "check_continuous_collisions", "check_discrete_collisions"]


def vanished(result: RunResult) -> dict[int, int]:
    """Robots that vanished (:mod:`trisearch.algorithm.faults`) -> the loop k they vanished at;
    after loop k they are not in the world and no check counts them (at loop k they still
    stand where their last move, in loop k - 1, took them)."""
    report = getattr(result, "fault_report", None) or {}
    return {int(i): int(k) for i, k, mode in report.get("failed", ()) if mode == "vanish"}


def all_failed(result: RunResult) -> bool:
    """Every robot failed (faults): no completeness is claimed for such a run."""
    report = getattr(result, "fault_report", None)
    return bool(report) and report["working_at_end"] == 0


def check_completeness(search_map: SearchMap, result: RunResult) -> list[str]:
    """Theorem 3.1: situation I finds every target, each within r_st of the robot that found
    it; situation II visits every vertex of V_a and then every point of A_d is within r_st of
    a visited vertex (the coverage certificate).  With faults it is claimed while at least one
    robot works: a run in which every robot failed is not a failure of completeness."""
    out: list[str] = []
    if all_failed(result):
        return out
    if not result.terminated:
        out.append(f"did not terminate: {result.reason} after {result.loops} loops")
    r_st = result.params.r_st
    if result.situation == 1:
        found = {f["target"] for f in result.targets_found}
        missing = sorted(set(range(result.targets_total)) - found)
        if missing:
            out.append(f"targets never found: {missing}")
        for f in result.targets_found:
            if f["distance_m"] > r_st + 1e-9:
                out.append(f"target {f['target']} 'found' {f['distance_m']} m away > r_st")
    else:
        if result.visited != result.V_a:
            out.append(f"visited {result.visited} of {result.V_a} vertices of V_a")
        else:
            # every vertex of V_a was visited, so the certificate over the visited vertices is
            # the coverage certificate of the map (Ass. 2.4-2.8's promise)
            from trisearch.assumptions import check_coverage

            cert = check_coverage(search_map, result.params)
            if not cert.holds:
                out.append(f"coverage certificate fails: {cert.detail}")
    return out


def check_discrete_collisions(search_map: SearchMap, result: RunResult) -> list[str]:
    """Never two robots on one vertex, never a swap along an edge, and (the rule of
    :mod:`trisearch.algorithm.loop`) never entering a vertex that another robot occupies at
    the start of the loop, even while it leaves.  Checked from the recorded positions."""
    out: list[str] = []
    paths = result.paths
    m = len(paths)
    gone = vanished(result)
    for k in range(len(paths[0])):
        live = [i for i in range(m) if gone.get(i, k + 1) >= k]
        here = [paths[i][k] for i in range(m)]
        if len({here[i] for i in live}) < len(live):
            out.append(f"loop {k}: two robots on one vertex {[here[i] for i in live]}")
        if k == 0:
            continue
        before = [paths[i][k - 1] for i in range(m)]
        for i in live:
            if here[i] == before[i]:
                continue
            for j in live:
                if j != i and here[i] == before[j]:
                    kind = "swap" if here[j] == before[i] else "enters a vertex being left"
                    out.append(f"loop {k - 1}: robot {i} {kind} by robot {j} at {here[i]}")
    return out[:10]


def check_continuous_collisions(search_map: SearchMap, result: RunResult) -> list[str]:
    """Under the motion model of §3.3, robot centres stay at least 2 r_rob apart (checked by
    :func:`~trisearch.verify.continuous.min_separation` from the loop records, independently
    of the engine's own clearance; a run without records, e.g. the kernel's, is judged by its
    exact clearance)."""
    need = 2 * result.params.r_rob
    if getattr(result, "records", None) is None:
        c = result.clearance
        if c.min_distance < need - 1e-9:
            return [f"robots come within {c.min_distance:.4f} m < 2 r_rob = {need} m "
                    f"({c.overlaps} overlapping pair-loops; exact clearance)"]
        return []
    sep = min_separation(result)
    if sep.lower_bound < need:
        return [f"robots {sep.robots} come within {sep.lower_bound:.4f} m (certified bound; "
                f"sampled {sep.sampled:.4f} m) < 2 r_rob = {need} m in loop {sep.loop} at "
                f"t = {sep.time_in_loop:.3f} s"]
    return []


def absorption_bound(result: RunResult) -> int:
    """The stated bound on loops to absorption: 80 |V_a| |E_a| + 10 |V_a| (m + 1).

    A random walk covers a connected graph in expected time at most 2 |E| (|V| - 1); by
    Markov's inequality and restarts the probability of needing more than 2^j times that is at
    most 2^-j; 80 |V| |E| is j = 20.  S1-S3 prefer unvisited vertices and so do better; the
    second term allows for robots waiting on each other."""
    n = result.V_a
    edges = 3 * n  # |E| <= 3 |V| on the triangular grid
    return 80 * n * edges + 10 * n * (result.robots + 1)


def check_absorption(search_map: SearchMap, result: RunResult) -> list[str]:
    """Theorem 3.1: the run reaches its absorbing state (a stop rule) within the bound."""
    bound = absorption_bound(result)
    if not result.terminated:
        return [f"not absorbed after {result.loops} loops ({result.reason}); bound {bound}"]
    if result.loops > bound:
        return [f"absorbed after {result.loops} loops, more than the bound {bound}"]
    return []


CHECKS: dict[str, Callable[[SearchMap, RunResult], list[str]]] = {
    "completeness": check_completeness,
    "collision-free-discrete": check_discrete_collisions,
    "collision-free-continuous": check_continuous_collisions,
    "absorption": check_absorption,
}
