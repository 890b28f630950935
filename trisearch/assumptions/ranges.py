"""Ass. 2.3 (ranges are circular) and Ass. 2.5-2.7 (the ranges are long enough).

These are statements about the parameters, not the map.  2.5-2.7 are plain inequalities,
compared with a relative tolerance of 1e-9 so that the defaults (which sit exactly on the bounds,
e.g. r_st = a + r_safe) are not refused by floating-point rounding.
"""

from __future__ import annotations

from trisearch.accessibility import Accessibility
from trisearch.assumptions.result import AssumptionResult, fmt_len
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["check_2_3", "check_2_5", "check_2_6", "check_2_7", "check_def_2_2"]

_REL_TOL = 1e-9


def _at_least(value: float, bound: float) -> bool:
    return value >= bound - _REL_TOL * max(1.0, abs(bound))


def check_2_3(
    search_map: SearchMap | None = None, params: Params | None = None, *,
    acc: Accessibility | None = None,
) -> AssumptionResult:
    """Ass. 2.3: all ranges and radii are circular.

    True by construction: the model has no other shape.  Sensing and communication ranges are
    Euclidean distances (discs r_st, r_so, r_c), and a robot is a disc of radius r_rob, kept at
    least r_safe from everything (Def. 2.2).  Arguments are accepted only for a uniform signature.
    """
    return AssumptionResult.make(
        "2.3", "ranges and radii are circular", True, None, None, (),
        "true by construction: every range (r_st, r_so, r_c) and radius (r_rob, r_safe) is a disc "
        "of that radius in the model", "", tolerance=None,
    )


def _a_upper(top: float, params: Params) -> str:
    """``a <= top`` as advice inside the domain (:func:`~trisearch.assumptions.domain.advise`)."""
    from trisearch.assumptions.domain import advise

    return advise("a", "<=", top, params)


def _inequality(ident: str, name: str, value: float, bound: float, lhs: str, rhs: str,
                why: str, change: str = "") -> AssumptionResult:
    ok = _at_least(value, bound)
    rel = ">=" if ok else "<"
    return AssumptionResult.make(
        ident, name, ok, value, bound, (),
        f"{lhs} = {fmt_len(value)} m {rel} {rhs} = {fmt_len(bound)} m ({why})", "m",
        tolerance=_REL_TOL * max(1.0, abs(bound)), within_tolerance=ok and value < bound,
        to_change="" if ok else change,
    )


def check_2_5(
    search_map: SearchMap | None, params: Params, *, acc: Accessibility | None = None
) -> AssumptionResult:
    """Ass. 2.5: r_so >= a + r_safe (obstacles at a neighbour vertex's safe disc are seen)."""
    p = params
    return _inequality("2.5", "obstacle sensing range", p.r_so, p.a + p.r_safe, "r_so",
                       "a + r_safe", "a robot senses any obstacle within r_safe of a neighbour",
                       f"2.5 holds for r_so >= {fmt_len(p.a + p.r_safe)} m, or for "
                       f"{_a_upper(p.r_so - p.r_safe, p)}")


def check_2_6(
    search_map: SearchMap | None, params: Params, *, acc: Accessibility | None = None
) -> AssumptionResult:
    """Ass. 2.6: r_st >= a + r_safe (target sensing range)."""
    p = params
    return _inequality("2.6", "target sensing range", p.r_st, p.a + p.r_safe, "r_st",
                       "a + r_safe", "targets near an inaccessible neighbour are still seen",
                       f"2.6 holds for r_st >= {fmt_len(p.a + p.r_safe)} m, or for "
                       f"{_a_upper(p.r_st - p.r_safe, p)}")


def check_2_7(
    search_map: SearchMap | None, params: Params, *, acc: Accessibility | None = None
) -> AssumptionResult:
    """Ass. 2.7: r_c >= 2a + e (robots that may choose the same vertex can talk)."""
    p = params
    return _inequality("2.7", "communication range", p.r_c, 2 * p.a + p.e, "r_c", "2a + e",
                       "two robots that may choose the same vertex can communicate",
                       f"2.7 holds for r_c >= {fmt_len(2 * p.a + p.e)} m, or for "
                       f"{_a_upper((p.r_c - p.e) / 2, p)}")


def check_def_2_2(
    search_map: SearchMap | None, params: Params, *, acc: Accessibility | None = None
) -> AssumptionResult:
    """Def. 2.2: r_safe >= r_rob + e (the safe distance includes the radius and the margin).

    Not one of the nine results of :func:`trisearch.assumptions.check_all` (whose list is fixed):
    :class:`~trisearch.params.Params` refuses parameters that break it (bad input, exit 2), so
    on a valid parameter object this always holds; it is kept as the explicit statement.
    """
    p = params
    return _inequality("def2.2", "safe distance", p.r_safe, p.r_rob + p.e, "r_safe",
                       "r_rob + e", "the safe distance includes the robot radius and the margin")
