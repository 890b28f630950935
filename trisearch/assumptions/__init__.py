"""The assumption checker: Ass. 2.1-2.8 of the paper, and the coverage certificate.

One function per assumption, each ``check_X(search_map, params, *, acc=None)`` returning an
:class:`AssumptionResult` (id, name, holds, measured, required, witnesses, detail, unit):

=============  ======================================================  ======================
check          what                                                    module
=============  ======================================================  ======================
``2.1``        A, obstacles well-formed; obstacles disjoint (touching   :mod:`.area`
               is a violation); A_d connected
``2.2``        starts on distinct accessible grid vertices near a       :mod:`.initial`
               corner; one shared grid
``2.3``        ranges circular (true by construction)                  :mod:`.ranges`
``2.4``        every passage, neck and dead end wider than a + 2 r_safe :mod:`.passage`
``2.5``-``2.7``  r_so, r_st >= a + r_safe; r_c >= 2a + e               :mod:`.ranges`
``2.8``        convex boundary radius of curvature >= r_st             :mod:`.curvature`
``coverage``   every point of A_d within r_st of a vertex of V_a       :mod:`.coverage`
``M.1``        ours, not the paper's: sqrt(3)/2 a >= 2 r_rob (robots'  :mod:`.motion`
               discs stay apart mid-move)
=============  ======================================================  ======================

``CHECKS`` and ``check_all`` are :mod:`.checker`'s.  Every name here is imported on first use:
a search run imports :mod:`.motion` alone for its M.1 warning, not the whole checker.

>>> from trisearch.assumptions import check_all
>>> from trisearch.maps import load_builtin
>>> from trisearch.params import Params
>>> results = check_all(load_builtin("paper-fig1"), Params())
>>> [r.id for r in results][-3:], all(r.holds for r in results)
(['2.8', 'coverage', 'M.1'], True)
"""

from __future__ import annotations

import importlib
from typing import Any

#: every public name of the package, and the module that holds it
_HOMES = {
    "Accessibility": "trisearch.accessibility", "accessibility": "trisearch.accessibility",
    "check_2_1": "trisearch.assumptions.area", "check_coverage": "trisearch.assumptions.coverage",
    "check_2_8": "trisearch.assumptions.curvature", "merged": "trisearch.assumptions.geometry",
    "repaired": "trisearch.assumptions.geometry", "check_2_2": "trisearch.assumptions.initial",
    "check_motion_clearance": "trisearch.assumptions.motion",
    "check_2_4": "trisearch.assumptions.passage", "check_2_3": "trisearch.assumptions.ranges",
    "check_2_5": "trisearch.assumptions.ranges", "check_2_6": "trisearch.assumptions.ranges",
    "check_2_7": "trisearch.assumptions.ranges",
    "AssumptionResult": "trisearch.assumptions.result", "CHECKS": "trisearch.assumptions.checker",
    "Check": "trisearch.assumptions.checker", "check_all": "trisearch.assumptions.checker",
    "SearchMap": "trisearch.maps.model", "Params": "trisearch.params",
}

__all__ = [
    "CHECKS",
    "AssumptionResult",
    "check_2_1",
    "check_2_2",
    "check_2_3",
    "check_2_4",
    "check_2_5",
    "check_2_6",
    "check_2_7",
    "check_2_8",
    "check_all",
    "check_coverage",
    "check_motion_clearance",
]


def __getattr__(name: str) -> Any:
    """A public name, imported from its module on first use (module doc)."""
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOMES[name]), name)
    globals()[name] = value
    return value
