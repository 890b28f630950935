"""Every check of the assumption checker in report order (``CHECKS``) and :func:`check_all`
(the package's doc lists them)."""

from __future__ import annotations

from collections.abc import Callable

from trisearch.accessibility import Accessibility, accessibility
from trisearch.assumptions.area import check_2_1
from trisearch.assumptions.coverage import check_coverage
from trisearch.assumptions.curvature import check_2_8
from trisearch.assumptions.geometry import merged, repaired
from trisearch.assumptions.initial import check_2_2
from trisearch.assumptions.motion import check_motion_clearance
from trisearch.assumptions.passage import check_2_4
from trisearch.assumptions.ranges import check_2_3, check_2_5, check_2_6, check_2_7
from trisearch.assumptions.result import AssumptionResult
from trisearch.maps.model import SearchMap
from trisearch.params import Params

__all__ = ["CHECKS", "Check", "check_all"]

Check = Callable[..., AssumptionResult]

#: The checks in report order.
CHECKS: tuple[Check, ...] = (
    check_2_1, check_2_2, check_2_3, check_2_4, check_2_5, check_2_6, check_2_7, check_2_8,
    check_coverage, check_motion_clearance,
)


def check_all(
    search_map: SearchMap, params: Params, *, acc: Accessibility | None = None,
    on_check: Callable[[str], None] | None = None,
) -> list[AssumptionResult]:
    """Run every check: ten results, ids ``2.1`` ... ``2.8``, ``coverage``, then our ``M.1``.

    Parameters
    ----------
    search_map : SearchMap
        The map.
    params : Params
        The parameters.
    acc : Accessibility, optional
        Accessible vertices for this map and these parameters; computed once if not given.
    on_check : callable, optional
        Called with each check's name (``"check_2_4"`` ...) just before it runs (progress).

    A map that was never validated may hold invalid polygons: 2.1 reports them, and the other
    checks run on a copy repaired with ``shapely.make_valid`` (``acc`` is then recomputed).
    Touching obstacles are a 2.1 violation; the other checks judge them merged into one
    obstacle (2.1's ``merged`` field lists the groups), so that a contact is not a passage.
    """
    usable = repaired(search_map)  # 2.1 reports invalid polygons; the others use a repair
    if acc is None or usable is not search_map:
        acc = accessibility(usable, params)
    usable, groups = merged(usable)
    out = []
    for check in CHECKS:
        if on_check is not None:
            on_check(check.__name__)
        r = check(search_map if check is check_2_1 else usable, params, acc=acc)
        if check is check_2_1 and groups:
            r = r.with_(extra={**r.extra, "merged": [
                [search_map.obstacle_label(k) for k in g] for g in groups]},
                detail=r.detail + f"; the other checks treat {len(groups)} group(s) of touching"
                " obstacles as one obstacle each")
        out.append(r)
    return out
