"""The choosing order of §3.1 step 1.

Robot j chooses before robot i (has higher priority) when f_j(k) = 1 and f_i(k) = 0; on equal
flags, when p_jx > p_ix, or p_jx = p_ix and p_jy > p_iy (world coordinates, compared to
1e-9 a so that a rotated grid does not split equal coordinates by rounding noise).

The rule is pairwise between communication neighbours; because it is a strict total order on
(flag, x, y), processing all robots in one sorted sequence gives every robot exactly the
choices of its higher-priority neighbours before it chooses, as the distributed protocol does.
Two robots on one vertex (only possible in a deliberately broken variant) are ordered by index.
"""

from __future__ import annotations

from collections.abc import Sequence

from trisearch.maps.model import Point2

__all__ = ["choosing_order", "has_priority", "priority_key"]


def priority_key(flag: bool, xy: Point2, index: int = 0, *, scale: float = 1.0) -> tuple:
    """Sort key: smaller sorts first = chooses earlier (§3.1 step 1)."""
    q = 1e-9 * scale
    return (0 if flag else 1, -round(xy[0] / q), -round(xy[1] / q), index)


def has_priority(flag_j: bool, xy_j: Point2, flag_i: bool, xy_i: Point2, *,
                 scale: float = 1.0) -> bool:
    """§3.1 step 1: whether rob_j chooses before rob_i (flag, then larger x, then larger y)."""
    return priority_key(flag_j, xy_j, scale=scale)[:3] < priority_key(flag_i, xy_i,
                                                                       scale=scale)[:3]


def choosing_order(flags: Sequence[bool], points: Sequence[Point2], *,
                   scale: float = 1.0) -> list[int]:
    """§3.1 step 1: robot indices in choosing order (highest priority first)."""
    return sorted(range(len(points)),
                  key=lambda i: priority_key(flags[i], points[i], i, scale=scale))
