"""``trisearch check --suggest``: the largest grid size a for which every check holds.

r_rob, e and r_safe are the robot's and stay fixed; the grid size ``a`` and the ranges r_st,
r_so and r_c are chosen.  The bounds, each computed on the map:

* 2.4: ``a < a_24`` where ``a_24`` is the fixed point of ``a = W_pass(a) - 2 r_safe``
  (:func:`~trisearch.assumptions.passage.grid_bound_2_4`, started at ``CAP_FACTOR`` times the
  given a or half the smaller side of the map, whichever is less); none exists when a passage
  is narrower than 2 r_safe;
* 2.8 with 2.6: ``a + r_safe <= r_st <= R_28`` where ``R_28`` is the largest r_st at which 2.8
  holds (:func:`~trisearch.assumptions.curvature.max_r_st_2_8`), so ``a <= R_28 - r_safe``;
* our M.1: ``a >= 4/sqrt(3) r_rob``; 2.2 (starts given): ``a >= a_22``, where D(a) reaches the
  starts' distance to their best corner;
* 2.5 and 2.7 then only ask ``r_so >= a + r_safe`` and ``r_c >= 2a + e``.

The suggestion is verified by running every check at the suggested values (a rounded down to
three significant digits, r_st at the top of its range); the verdicts are part of the answer,
so a failure that no bound above covers (coverage, the erosion test of 2.4) is reported, not
hidden.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from trisearch.assumptions.curvature import max_r_st_2_8
from trisearch.assumptions.geometry import drawn_free_space, free_space, merged, repaired
from trisearch.assumptions.passage import grid_bound_2_4
from trisearch.assumptions.result import AssumptionResult, fmt_len
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["CAP_FACTOR", "Suggestion", "suggest"]

#: The search for the largest a starts at CAP_FACTOR times the given a (or half the map's
#: smaller side, if less): a suggestion is never more than that.
CAP_FACTOR = 4.0


@dataclass(frozen=True)
class Suggestion:
    """The answer of :func:`suggest`.

    Attributes
    ----------
    a_max : float or None
        The largest grid size (a supremum when ``a_max_strict``), ``None`` when none exists.
    a_max_strict : bool
        Whether ``a`` must stay strictly below ``a_max`` (2.4 is a strict inequality).
    a_min : float
        The smallest grid size M.1 and 2.2 allow.
    a : float or None
        The suggested value (``a_max`` rounded down to three significant digits).
    ranges : dict
        ``r_st`` ``[low, high]``, ``r_so`` and ``r_c`` lower bounds, at the suggested ``a``.
    bounds : list of str
        Each bound with its source, and which one binds.
    why_none : str
        When no a exists: why.
    verified : list of AssumptionResult
        Every check run at the suggestion (empty when none exists).
    """

    a_max: float | None
    a_max_strict: bool
    a_min: float
    a: float | None
    ranges: dict[str, Any] = field(default_factory=dict)
    bounds: tuple[str, ...] = ()
    why_none: str = ""
    verified: tuple[AssumptionResult, ...] = ()
    params: dict[str, float] = field(default_factory=dict)
    flags: str = ""

    @property
    def all_hold(self) -> bool:
        """Whether every check holds at the suggested values."""
        return bool(self.verified) and all(r.holds for r in self.verified)

    def to_json(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"a_max": self.a_max, "a_max_strict": self.a_max_strict, "a_min": self.a_min,
                "a": self.a, "ranges": self.ranges, "bounds": list(self.bounds),
                "why_none": self.why_none or None, "all_hold": self.all_hold,
                "params": self.params, "flags": self.flags or None,
                "verified": [{"id": r.id, "holds": r.holds, "measured": r.measured,
                              "required": r.required} for r in self.verified]}

    def text(self) -> str:
        """The human answer."""
        lines = ["suggestion (r_rob, e, r_safe fixed; a, r_st, r_so, r_c chosen):"]
        lines += [f"  {b}" for b in self.bounds]
        if self.a_max is None or self.a is None:
            lines.append(f"no grid size a makes every assumption hold: {self.why_none}")
            return "\n".join(lines)
        rel = "<" if self.a_max_strict else "<="
        r = self.ranges
        lo, hi = r["r_st"]
        r_st = (f"r_st in [{fmt_len(lo)}, {fmt_len(hi)}] m" if hi is not None
                else f"r_st >= {fmt_len(lo)} m")
        lines.append(f"largest grid size: a {rel} {fmt_len(self.a_max)} m (and a >= "
                     f"{fmt_len(self.a_min)} m); suggested a = {fmt_len(self.a)} m with {r_st}, "
                     f"r_so >= {fmt_len(r['r_so'])} m, r_c >= {fmt_len(r['r_c'])} m")
        bad = [v for v in self.verified if not v.holds]
        if bad:
            lines.append("checked at the suggestion: " + "; ".join(
                f"{v.id} still fails ({v.to_change or v.detail[:120]})" for v in bad))
        else:
            lines.append(f"checked at the suggestion: all {len(self.verified)} checks hold")
        if self.flags:
            lines.append(f"check it: trisearch check MAP {self.flags}")
        return "\n".join(lines)


def _round_down(x: float) -> float:
    if x <= 0 or not math.isfinite(x):
        return x
    scale = 10.0 ** (math.floor(math.log10(x)) - 2)
    down = math.floor(x / scale) * scale
    return down if down < x else down - scale


def _a_for_2_2(search_map: SearchMap, params: Params) -> float:
    """The smallest a at which the starts are near a corner (0 when there are no starts)."""
    from trisearch.assumptions.initial import check_2_2

    if not search_map.starts:
        return 0.0
    r = check_2_2(search_map, params)
    if r.measured is None or not math.isfinite(r.measured):
        return 0.0
    m = len(search_map.starts)
    k = 2.0 * math.sqrt(2.0 * math.sqrt(3.0) * m / math.pi) + 1.0
    return max(0.0, (r.measured - math.sqrt(2.0) * params.r_safe) / k)


def suggest(search_map: SearchMap, params: Params) -> Suggestion:
    """The largest a (and matching r_st, r_so, r_c) for which every check holds on the map.

    Parameters
    ----------
    search_map : SearchMap
        The map (with its starts, if any).
    params : Params
        r_rob, e and r_safe are kept; the others are chosen.

    Returns
    -------
    Suggestion
        The bounds, the suggestion and every check run at it (see the module docstring).
    """
    from trisearch.assumptions import check_2_1, check_all

    r21 = check_2_1(search_map)
    if not r21.holds:
        return Suggestion(None, False, 0.0, None, why_none=f"2.1 fails and no parameter fixes "
                          f"it ({r21.detail[:160]})")
    usable, _ = merged(repaired(search_map))
    fs = free_space(usable)
    res = usable.raster_resolution
    minx, miny, maxx, maxy = usable.area.bounds
    cap = min(min(maxx - minx, maxy - miny) / 2.0, CAP_FACTOR * params.a)
    bounds: list[str] = []
    a24 = grid_bound_2_4(drawn_free_space(usable), params, res, a_start=cap)  # as 2.4 measures
    if a24 is None:
        r24 = usable  # the narrowest passage, for the message
        from trisearch.assumptions import check_2_4

        why = check_2_4(r24, params.replace(a=min(params.a, cap))).to_change
        return Suggestion(None, True, 0.0, None, why_none=f"2.4: {why}")
    bounds.append(f"2.4: a < {fmt_len(a24)} m (W_pass - 2 r_safe, facing-pair width"
                  + (f", the search starts at {fmt_len(cap)} m)" if a24 >= cap else ")"))
    hi = a24 + params.r_safe  # no larger r_st is needed for the largest a
    r28 = max_r_st_2_8(fs, params.replace(r_st=hi), res)
    if r28 is None:
        return Suggestion(None, True, 0.0, None, tuple(bounds),
                          why_none="2.8 fails at every r_st the check can read (sharp convex "
                          "corners); round them, or judge by the coverage certificate")
    if r28 >= hi * (1.0 - 1e-12):
        a28 = math.inf
        bounds.append(f"2.8: holds at r_st = {fmt_len(hi)} m = a_24 + r_safe (not binding)")
    else:
        a28 = r28 - params.r_safe
        bounds.append(f"2.8 with 2.6: a <= r_st - r_safe <= {fmt_len(a28)} m (2.8 holds for "
                      f"r_st <= {fmt_len(r28)} m, bisection)")
    a_m1 = 4.0 / math.sqrt(3.0) * params.r_rob
    a_22 = _a_for_2_2(usable, params)
    bounds.append(f"M.1 (ours): a >= 4/sqrt(3) r_rob = {fmt_len(a_m1)} m"
                  + (f"; 2.2: a >= {fmt_len(a_22)} m (starts near a corner)" if a_22 else ""))
    strict = a24 <= a28
    a_max = min(a24, a28)
    a_min = max(a_m1, a_22)
    bounds.append(f"binding upper bound: {'2.4' if strict else '2.8 with 2.6'}")
    if a_max <= a_min or (not strict and a_max < a_min):
        upper = (f"2.4 needs a < {fmt_len(a24)} m" if strict else
                 f"2.8 with 2.6 needs a <= {fmt_len(a28)} m")
        lower = (f"M.1 needs a >= 4/sqrt(3) r_rob = {fmt_len(a_m1)} m" if a_m1 >= a_22 else
                 f"2.2 needs a >= {fmt_len(a_22)} m (the starts near a corner)")
        return Suggestion(None, strict, a_min, None, tuple(bounds),
                          why_none=f"{upper}, but {lower}: the checks {'2.4' if strict else '2.8'}"
                          f" and {'M.1' if a_m1 >= a_22 else '2.2'} conflict, by "
                          f"{fmt_len(a_min - a_max)} m (a smaller robot, wider passages, or "
                          f"rounder corners)")
    a = _round_down(a_max) if strict else min(a_max, max(_round_down(a_max), a_min))
    a = max(a, a_min)
    chosen = params.replace(a=a, r_st=max(r28, a + params.r_safe), r_so=a + params.r_safe,
                            r_c=2.0 * a + params.e)
    ranges = {"r_st": [a + params.r_safe, r28 if math.isfinite(a28) else None],
              "r_so": a + params.r_safe,
              "r_c": 2.0 * a + params.e}
    chosen = _printable(chosen, a + params.r_safe)
    moved, snap = _snapped_starts(search_map, chosen.a)
    verified = tuple(check_all(moved, chosen))
    flags = [f"--{k.replace('_', '-')} {getattr(chosen, k):g}" for k in ("a", "r_st", "r_so",
                                                                          "r_c")]
    if snap > 0:
        flags += [f"--start {x:g},{y:g}" for x, y in moved.starts]
        bounds.append(f"2.2: at a = {fmt_len(chosen.a)} m the starts move to the nearest grid "
                      f"vertex, at most {fmt_len(snap)} m (the --start flags below)")
    return Suggestion(a_max, strict, a_min, a, ranges, tuple(bounds), verified=verified,
                      params={k: getattr(chosen, k) for k in ("a", "r_st", "r_so", "r_c")},
                      flags=" ".join(flags))


def _up(x: float) -> float:
    """``x`` rounded up at six significant digits (so ``--x`` printed with %g keeps it)."""
    return float(f"{math.nextafter(x, math.inf) * (1 + 5e-7):.6g}") if x > 0 else x


def _printable(chosen: Params, r_st_low: float) -> Params:
    """``chosen`` with values that survive being printed with six digits: the lower bounds
    (r_so, r_c) rounded up, r_st kept within its range."""
    r_st = max(float(f"{chosen.r_st:.6g}"), _up(r_st_low))
    return chosen.replace(r_st=r_st, r_so=_up(chosen.r_so), r_c=_up(chosen.r_c))


def _snapped_starts(search_map: SearchMap, a: float) -> tuple[SearchMap, float]:
    """The map with its starts moved to the nearest vertex of the grid of side ``a`` (as
    ``--start`` does), and the largest move (0 when none moved or there are none)."""
    if not search_map.starts:
        return search_map, 0.0
    grid = search_map.grid(a)
    pts = [grid.point(grid.nearest_vertex(x, y)) for x, y in search_map.starts]
    pts = [(float(f"{x:.6g}"), float(f"{y:.6g}")) for x, y in pts]
    snap = max(math.hypot(x - u, y - v) for (x, y), (u, v) in zip(search_map.starts, pts,
                                                                  strict=True))
    if snap <= 1e-9 * a:
        return search_map, 0.0
    origin = search_map.grid_origin or pts[0]
    return search_map.with_(starts=tuple(pts), grid_origin=origin), snap
