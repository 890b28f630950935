"""From a run's failure messages to a verdict (:mod:`trisearch.verdict`) on one property.

A property's check (:mod:`trisearch.verify.checks`) says what went wrong in a run; whether that
is a *failure* of the algorithm depends on two more things:

* **the cut**: a run stopped by its loop cap below the theorem's bound
  (:func:`~trisearch.verify.checks.absorption_bound`) has not shown anything about completeness
  or absorption: *inconclusive* (the cap, the bound, the progress, ``--max-loops``);
* **the promise**: Theorem 3.1 promises a property only on maps that meet its assumptions.
  :data:`NEEDS` lists, per property, the assumption checks (:mod:`trisearch.assumptions`) it
  rests on; when one of them fails on the map (with this case's starts and the parameters),
  the property is *not promised* there, and the broken checks are named with measured and
  required values.  Ass. 2.8 is judged by what it exists to guarantee, the coverage certificate
  (a rectangular room breaks 2.8 literally at every corner and is still searched completely);
  the certificate only bears on the *detection* part of completeness (situation II's "every
  point of A_d within r_st of a visited vertex" and targets that no vertex can sense).

* **the stop cut**: robots that failed and stay where they stopped (faults.py) can cut V_a so
  that part of it (or a target) is out of every working robot's reach; no algorithm can then
  finish: completeness and absorption are *not promised*, the cut named
  (:mod:`trisearch.verify.stop_cut`).

The checks are computed lazily, once per map (2.2 once per start set), and only when a run
breaks a property: a verification on which everything holds costs no check.
"""

from __future__ import annotations

from typing import Any

from trisearch.maps.model import SearchMap
from trisearch.params import Params
from trisearch.verdict import Broken, Cut, Outcome, judge
from trisearch.verify.checks import absorption_bound

__all__ = ["NEEDS", "Promises", "cut_of", "judge_run"]

#: property -> the assumption checks (ids) Theorem 3.1 needs for it.
NEEDS: dict[str, tuple[str, ...]] = {
    "completeness": ("2.1", "2.2", "2.4", "2.5", "2.6", "2.7"),
    "absorption": ("2.1", "2.2", "2.4", "2.7"),
    "collision-free-discrete": ("2.7",),
    "collision-free-continuous": ("2.7", "M.1"),
}

#: The properties a run stopped by its cap says nothing about.
NEED_THE_END = ("completeness", "absorption")

#: Completeness messages that are about detection (then the coverage certificate is needed).
_DETECTION = ("coverage certificate fails", "every accessible vertex visited but some targets")


def cut_of(result: Any) -> Cut | None:
    """The :class:`~trisearch.verdict.Cut` of a run stopped by a loop cap below the bound
    (``None`` when it ended by itself, or ran to the bound and still did not end)."""
    if result.terminated or result.loops < result.max_loops:
        return None
    bound = absorption_bound(result)
    if result.max_loops >= bound:
        return None
    return Cut(cap=int(result.max_loops), bound=int(bound), loops=int(result.loops),
               visited=int(result.visited), V_a=int(result.V_a),
               found=len(result.targets_found),
               targets=int(result.targets_total) if result.situation == 1 else 0)


class Promises:
    """The assumption checks of one map under one parameter set, computed when first asked.

    ``acc`` is the map's :class:`~trisearch.accessibility.Accessibility` if already known.
    """

    def __init__(self, search_map: SearchMap, params: Params, acc: Any = None) -> None:
        self.search_map = search_map
        self.params = params
        self.acc = acc
        self._map: dict[str, Any] | None = None
        self._starts: dict[tuple, Any] = {}

    def _map_checks(self) -> dict[str, Any]:
        if self._map is None:
            from trisearch.assumptions import check_all

            self._map = {r.id: r for r in check_all(self.search_map, self.params,
                                                    acc=self.acc)}
        return self._map

    def _check_2_2(self, case_map: SearchMap) -> Any:
        key = tuple(case_map.starts)
        if key not in self._starts:
            from dataclasses import replace

            from trisearch.accessibility import start_vertices
            from trisearch.assumptions import check_2_2

            acc = self.acc
            if acc is not None:  # the same V_a, this case's starts
                acc = replace(acc, starts=start_vertices(case_map, acc.grid))
            self._starts[key] = check_2_2(case_map, self.params, acc=acc)
        return self._starts[key]

    def stop_cut(self, case_map: SearchMap, result: Any) -> tuple[Broken, ...]:
        """The stop cut of a run with robots that stay, as a broken condition (or none)."""
        report = getattr(result, "fault_report", None) or {}
        if not any(mode == "stay" for _i, _k, mode in report.get("failed", ())):
            return ()
        from trisearch.algorithm.world import World
        from trisearch.verify.stop_cut import stop_cut

        world = World.build(case_map, self.params, robots=result.robots)
        cut = stop_cut(world, result)
        return () if cut is None else (cut.broken(),)

    def broken(self, ids: tuple[str, ...], case_map: SearchMap) -> tuple[Broken, ...]:
        """The checks among ``ids`` that fail on ``case_map`` (this map with a case's starts
        and targets), in the order of ``ids``."""
        out = []
        for cid in ids:
            r = self._check_2_2(case_map) if cid == "2.2" else self._map_checks().get(cid)
            if r is not None and not r.holds:
                out.append(Broken(r.id, r.name, r.measured, r.required, r.unit))
        return tuple(out)


def _needs(name: str, failures: list[str]) -> tuple[str, ...]:
    ids = NEEDS[name]
    if name == "completeness" and any(f.startswith(_DETECTION) or _DETECTION[1] in f
                                      for f in failures):
        ids = (*ids, "coverage")
    return ids


def judge_run(case_map: SearchMap, result: Any, failures: dict[str, list[str]],
              promises: Promises) -> dict[str, Outcome]:
    """Property name -> its :class:`~trisearch.verdict.Outcome` on this run, from the
    ``failures`` of :func:`~trisearch.verify.onmap.check_case`."""
    cut = cut_of(result)
    out: dict[str, Outcome] = {}
    for name, msgs in failures.items():
        if not msgs:
            out[name] = judge(msgs)
            continue
        c = cut if name in NEED_THE_END else None
        broken = () if c is not None else promises.broken(_needs(name, msgs), case_map)
        if c is None and name in NEED_THE_END:
            broken = (*broken, *promises.stop_cut(case_map, result))
        out[name] = judge(msgs, cut=c, broken=broken)
    return out
