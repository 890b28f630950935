"""§3.3 Move: rotate to face the chosen vertex, then translate one edge, both with trapezoidal
velocity profiles (triangular when the move is too short to reach the top speed).

Timeline of one loop k (all robots synchronised, §3.1 step 4 and §3.3):

    0 .. t_c                       choose (everyone still)
    t_c .. t_c + t_rot,i            robot i rotates (omega_max, alpha_max)
    .. t_c + t_rot,i + t_trans,i    robot i translates one edge a (v_max, acc_max)
    .. duration(k)                  robot i waits at its new vertex

duration(k) = t_c + max_i (t_rot,i + t_trans,i): the next loop starts when the slowest robot
has arrived (synchronised loops; a robot that stays has t_rot = t_trans = 0).  Rotation takes
the shorter way (counter-clockwise for exactly pi).  Initial headings are 0 (the x axis).

Example
-------
>>> round(profile_time(1.0, 1.2, 0.3), 4)   # triangular: 2 sqrt(d / acc)
3.6515
>>> profile_kind(10.0, 1.2, 0.3)
'trapezoidal'
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from trisearch.grid import NEIGHBOUR_OFFSETS, TriGrid
from trisearch.maps.model import Point2
from trisearch.params import Params

__all__ = ["Move", "edge_vectors", "loop_duration", "plan_edge_move", "plan_move", "profile_kind",
           "profile_position", "profile_time", "turn_angle"]


def profile_kind(distance: float, v_max: float, acc: float) -> str:
    """``"none"``, ``"triangular"`` (top speed not reached) or ``"trapezoidal"``."""
    if distance <= 0:
        return "none"
    return "trapezoidal" if distance >= v_max * v_max / acc else "triangular"


def profile_time(distance: float, v_max: float, acc: float) -> float:
    """§3.3: time to cover ``distance`` from rest to rest with speed <= v_max, |accel| <= acc."""
    kind = profile_kind(distance, v_max, acc)
    if kind == "none":
        return 0.0
    if kind == "triangular":
        return 2.0 * math.sqrt(distance / acc)
    return distance / v_max + v_max / acc


def profile_position(distance: float, v_max: float, acc: float, t: float) -> float:
    """§3.3: distance covered ``t`` seconds after the start (clamped to [0, distance])."""
    total = profile_time(distance, v_max, acc)
    if total == 0.0 or t <= 0.0:
        return 0.0
    if t >= total:
        return distance
    if profile_kind(distance, v_max, acc) == "triangular":
        half = total / 2.0
        if t <= half:
            return 0.5 * acc * t * t
        r = total - t
        return distance - 0.5 * acc * r * r
    t1 = v_max / acc
    d1 = 0.5 * acc * t1 * t1
    if t <= t1:
        return 0.5 * acc * t * t
    if t <= total - t1:
        return d1 + v_max * (t - t1)
    r = total - t
    return distance - 0.5 * acc * r * r


def turn_angle(heading: float, direction: float) -> float:
    """Signed shortest rotation from ``heading`` to ``direction``, in (-pi, pi]."""
    d = math.remainder(direction - heading, 2.0 * math.pi)
    if d <= -math.pi + 1e-12:
        d = math.pi
    return d


@dataclass(frozen=True)
class Move:
    """One robot's motion in one loop (times measured from the end of the choose phase)."""

    start: Point2
    end: Point2
    heading0: float
    heading1: float
    t_rot: float
    t_trans: float
    omega_max: float
    alpha_max: float
    v_max: float
    acc_max: float

    @property
    def duration(self) -> float:
        """t_rot + t_trans."""
        return self.t_rot + self.t_trans

    @property
    def length(self) -> float:
        """Distance travelled (0 for a robot that stays)."""
        return math.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])

    def pose(self, t: float) -> tuple[float, float, float]:
        """(x, y, heading) ``t`` seconds after the motion began (clamped)."""
        turn = turn_angle(self.heading0, self.heading1) if self.t_rot > 0 else 0.0
        if t <= self.t_rot:
            done = profile_position(abs(turn), self.omega_max, self.alpha_max, t)
            return (self.start[0], self.start[1], self.heading0 + math.copysign(done, turn))
        s = profile_position(self.length, self.v_max, self.acc_max, t - self.t_rot)
        f = s / self.length if self.length > 0 else 0.0
        return (self.start[0] + f * (self.end[0] - self.start[0]),
                self.start[1] + f * (self.end[1] - self.start[1]), self.heading1)


def plan_move(start: Point2, end: Point2, heading: float, params: Params) -> Move:
    """§3.3 move: rotation to face ``end`` then translation, with the robot's limits."""
    dx, dy = end[0] - start[0], end[1] - start[1]
    length = math.hypot(dx, dy)
    if length == 0.0:
        return Move(start, end, heading, heading, 0.0, 0.0, params.omega_max, params.alpha_max,
                    params.v_max, params.acc_max)
    direction = math.atan2(dy, dx)
    turn = abs(turn_angle(heading, direction))
    t_rot = profile_time(turn, params.omega_max, params.alpha_max) if turn > 1e-12 else 0.0
    t_trans = profile_time(length, params.v_max, params.acc_max)
    return Move(start, end, heading, direction if t_rot > 0 else heading, t_rot, t_trans,
                params.omega_max, params.alpha_max, params.v_max, params.acc_max)


def edge_vectors(grid: TriGrid) -> tuple[Point2, ...]:
    """The world vectors of the six lattice steps (``NEIGHBOUR_OFFSETS`` order)."""
    o = grid.point((0, 0))
    return tuple((p[0] - o[0], p[1] - o[1]) for p in (grid.point(off) for off in NEIGHBOUR_OFFSETS))


def plan_edge_move(start: Point2, end: Point2, step: Point2 | None, heading: float,
                   params: Params) -> Move:
    """§3.3 move along one grid edge whose world vector is ``step`` (None: the robot stays).

    The rotation and translation times, and the new heading, are those of the edge's lattice
    vector (:func:`edge_vectors`), the same floats for every edge of one direction: the
    positions of two vertices differ from that vector by rounding only, and both engines
    (kernel/_motion.py) then compute bit-identical loop times.  ``start``/``end`` are the real
    positions (poses, distances, clearance)."""
    if step is None:
        return plan_move(start, start, heading, params)
    return replace(plan_move((0.0, 0.0), step, heading, params), start=start, end=end)


def loop_duration(moves: list[Move], t_c: float) -> float:
    """§3.3: t_c + the slowest robot's rotation + translation."""
    return t_c + max((m.duration for m in moves), default=0.0)
