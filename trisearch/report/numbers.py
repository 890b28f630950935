"""Numbers as the report pages write them."""

from __future__ import annotations

import math
from typing import Any

__all__ = ["ci", "fmt"]


def fmt(x: Any, digits: int = 4) -> str:
    """A value for a table cell: ``–`` for none, yes/no, ∞, nan, ``digits`` significant."""
    if x is None:
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        if math.isinf(x):
            return "∞"
        if math.isnan(x):
            return "nan"
        return f"{x:.{digits}g}"
    return str(x)


def ci(interval: tuple[float, float] | None, digits: int = 4) -> str:
    """A confidence interval ``[lo, hi]`` (``–`` for none)."""
    return "–" if interval is None else f"[{interval[0]:.{digits}g}, {interval[1]:.{digits}g}]"
