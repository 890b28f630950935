"""§3.3: rotation then translation with trapezoidal / triangular profiles; loop timing."""

from __future__ import annotations

import math

import pytest

from trisearch.algorithm.motion import (
    loop_duration,
    plan_move,
    profile_kind,
    profile_position,
    profile_time,
    turn_angle,
)
from trisearch.params import Params

P = Params()


def test_triangular_profile() -> None:
    # 1 m at 0.3 m/s^2 never reaches 1.2 m/s (that needs 4.8 m)
    assert profile_kind(1.0, 1.2, 0.3) == "triangular"
    assert profile_time(1.0, 1.2, 0.3) == pytest.approx(2 * math.sqrt(1 / 0.3))
    t = profile_time(1.0, 1.2, 0.3)
    assert profile_position(1.0, 1.2, 0.3, t / 2) == pytest.approx(0.5)


def test_trapezoidal_profile() -> None:
    assert profile_kind(10.0, 1.2, 0.3) == "trapezoidal"
    assert profile_time(10.0, 1.2, 0.3) == pytest.approx(10 / 1.2 + 1.2 / 0.3)
    # after the 4 s ramp: 0.5 * 0.3 * 16 = 2.4 m, then 1.2 m/s
    assert profile_position(10.0, 1.2, 0.3, 4.0) == pytest.approx(2.4)
    assert profile_position(10.0, 1.2, 0.3, 5.0) == pytest.approx(3.6)


def test_boundary_between_profiles_agrees() -> None:
    d = 1.2 ** 2 / 0.3
    assert profile_time(d, 1.2, 0.3) == pytest.approx(2 * math.sqrt(d / 0.3))


@pytest.mark.parametrize("distance", [0.3, 1.0, 4.8, 12.0])
def test_position_is_continuous_and_monotone(distance: float) -> None:
    total = profile_time(distance, 1.2, 0.3)
    ts = [total * k / 2000 for k in range(2001)]
    xs = [profile_position(distance, 1.2, 0.3, t) for t in ts]
    assert xs[0] == 0.0 and xs[-1] == pytest.approx(distance)
    steps = [b - a for a, b in zip(xs, xs[1:], strict=False)]
    assert min(steps) >= -1e-12
    assert max(steps) <= 1.2 * total / 2000 + 1e-9  # never faster than v_max


def test_rotation_profiles_triangular_and_trapezoidal() -> None:
    # omega^2 / alpha = (pi/3)^2 / (pi/2) = 2 pi / 9 rad = 40 degrees
    small = plan_move((0, 0), (math.cos(math.pi / 6), math.sin(math.pi / 6)), 0.0, P)
    assert small.t_rot == pytest.approx(2 * math.sqrt((math.pi / 6) / P.alpha_max))
    big = plan_move((0, 0), (-1.0, 0.0), 0.0, P)
    assert big.t_rot == pytest.approx(math.pi / P.omega_max + P.omega_max / P.alpha_max)


def test_turn_angle_shortest_way() -> None:
    assert turn_angle(0.0, 3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert turn_angle(0.0, math.pi) == pytest.approx(math.pi)
    assert turn_angle(math.pi, -math.pi) == pytest.approx(0.0)


def test_pose_continuity_through_rotation_and_translation() -> None:
    mv = plan_move((0.0, 0.0), (0.5, math.sqrt(3) / 2), 0.0, P)
    assert mv.t_rot > 0 and mv.t_trans > 0
    prev = mv.pose(0.0)
    assert prev == (0.0, 0.0, 0.0)
    n = 4000
    for k in range(1, n + 1):
        t = mv.duration * k / n
        cur = mv.pose(t)
        assert math.hypot(cur[0] - prev[0], cur[1] - prev[1]) <= P.v_max * mv.duration / n + 1e-9
        assert abs(cur[2] - prev[2]) <= P.omega_max * mv.duration / n + 1e-9
        prev = cur
    assert prev[0] == pytest.approx(0.5) and prev[1] == pytest.approx(math.sqrt(3) / 2)
    assert prev[2] == pytest.approx(math.pi / 3)


def test_staying_has_no_motion_and_loop_waits_for_the_slowest() -> None:
    stay = plan_move((1.0, 1.0), (1.0, 1.0), 0.7, P)
    assert stay.duration == 0.0 and stay.pose(5.0) == (1.0, 1.0, 0.7)
    go = plan_move((0.0, 0.0), (1.0, 0.0), math.pi, P)
    assert loop_duration([stay, go], P.t_c) == pytest.approx(P.t_c + go.t_rot + go.t_trans)
    assert loop_duration([stay], P.t_c) == P.t_c


@pytest.mark.parametrize(("heading", "direction"), [(math.pi, 0.0), (0.0, -math.pi),
                                                    (math.pi / 2, -math.pi / 2),
                                                    (3 * math.pi, 0.0)])
def test_a_half_turn_is_plus_pi_never_minus_pi(heading: float, direction: float) -> None:
    """turn_angle's range is (-pi, pi]: a half turn either way is +pi exactly, and just short
    of a half turn the other way stays negative."""
    assert turn_angle(heading, direction) == math.pi
    assert turn_angle(heading, direction - 1e-9) == pytest.approx(math.pi - 1e-9, abs=1e-15)
    assert turn_angle(heading, direction + 1e-9) == pytest.approx(-math.pi + 1e-9, abs=1e-15)
