"""Heading off a dribbler (team.tactics.block). Oracles: a numerical gradient of the stated field value, a
step-by-step simulation of full-power dashes (doc §5.1: accel then decay), and hand geometry."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from team.skills import intercept as ic
from team.tactics import block as bk

MM = ic.DEFAULT_MODEL


def field_value(x: float, y: float) -> float:
    return -x + max(0.0, bk.DANGER_RADIUS - math.hypot(x - bk.GOAL_X, y))


@given(st.floats(-50.0, 50.0), st.floats(-33.0, 33.0))
def test_the_dribble_direction_climbs_the_field_value(x: float, y: float) -> None:
    """The direction is the normalised gradient of -x + max(0, R - |p - goal|), checked by central
    differences away from the kink at distance R and from the goal centre itself."""
    d = math.hypot(x - bk.GOAL_X, y)
    if abs(d - bk.DANGER_RADIUS) < 0.01 or d < 0.5:
        return
    h = 1e-4
    gx = (field_value(x + h, y) - field_value(x - h, y)) / (2 * h)
    gy = (field_value(x, y + h) - field_value(x, y - h)) / (2 * h)
    n = math.hypot(gx, gy)
    ux, uy = bk.dribble_direction(x, y)
    assert math.hypot(ux, uy) == pytest.approx(1.0)
    assert (ux, uy) == pytest.approx((gx / n, gy / n), abs=1e-5)


def test_far_out_the_dribbler_heads_for_our_goal_line_and_near_it_for_the_goal() -> None:
    assert bk.dribble_direction(10.0, 25.0) == pytest.approx((-1.0, 0.0))
    ux, uy = bk.dribble_direction(-35.0, 20.0)
    assert ux < 0.0 and uy < 0.0  # cuts inside towards the goal


def test_the_path_moves_at_dribble_speed_and_stops_before_the_goal_line() -> None:
    path = bk.dribble_path(-20.0, 10.0, 60)
    prev = (-20.0, 10.0)
    for x, y in path[:10]:
        assert math.hypot(x - prev[0], y - prev[1]) == pytest.approx(bk.DRIBBLE_SPEED)
        prev = (x, y)
    assert all(x >= bk.STOP_X and abs(y) <= bk.PITCH_Y for x, y in path)
    dists = [math.hypot(x - bk.GOAL_X, y) for x, y in path]
    assert all(b <= a + 1e-9 for a, b in itertools.pairwise(dists))
    assert path[-1][0] == pytest.approx(bk.STOP_X)


def dashes_needed(dist: float) -> int:
    """Full-power dashes from rest until ``dist`` is within the kickable radius: simulated cycle by cycle."""
    pos, vel, k = 0.0, 0.0, 0
    while pos < dist - MM.radius:
        vel += MM.accel
        pos += vel
        vel *= MM.decay
        k += 1
    return k


@given(st.floats(0.0, 40.0), st.floats(-math.pi, math.pi))
def test_cycles_to_a_point_match_simulated_dashes(dist: float, ang: float) -> None:
    """A blocker at rest facing the point: as many cycles as simulated straight full-power dashes."""
    b = bk.Blocker(1, 0.0, 0.0, 0.0, 0.0, math.degrees(ang), MM.reach, MM.radius)
    px, py = dist * math.cos(ang), dist * math.sin(ang)
    assert bk.cycles_to(b, px, py) == dashes_needed(dist)


def test_facing_away_costs_a_turn() -> None:
    facing = bk.Blocker(1, 0.0, 0.0, 0.0, 0.0, 0.0, MM.reach, MM.radius)
    away = facing._replace(body=180.0)
    assert bk.cycles_to(away, 10.0, 0.0) == bk.cycles_to(facing, 10.0, 0.0) + 1
    unknown = facing._replace(body=None)
    assert bk.cycles_to(unknown, 10.0, 0.0) == bk.cycles_to(facing, 10.0, 0.0)


def blocker(unum: int, x: float, y: float, body: float | None = None) -> bk.Blocker:
    return bk.Blocker(unum, x, y, 0.0, 0.0, body, MM.reach, MM.radius)


def test_the_goal_side_defender_heads_off_not_the_one_beside_the_dribbler() -> None:
    """Dribbler on the ball at (-10, 0): a defender 20 m goal-side on his line meets him on the way; one 7 m
    behind and beside him (nearest to the ball, the old chaser) could only catch him up later."""
    beside = blocker(6, -5.0, 5.0)
    goal_side = blocker(4, -30.0, 0.0)
    unum, (px, py) = bk.best_blocker((-10.0, 0.0), 0, [beside, goal_side])
    assert unum == 4
    assert -30.0 < px < -10.0 and py == pytest.approx(0.0, abs=1e-6)
    # the meeting point: the dribbler's time there is the first that the defender can make
    when = round((-10.0 - px) / bk.DRIBBLE_SPEED)
    assert bk.cycles_to(goal_side, px, py) <= when
    earlier = (px + bk.DRIBBLE_SPEED, py)
    assert bk.cycles_to(goal_side, *earlier) > when - 1
    alone = bk.best_blocker((-10.0, 0.0), 0, [beside])
    assert alone is not None and alone[1][0] < px


def test_nobody_in_time_means_no_block() -> None:
    far = blocker(5, 30.0, 30.0)
    assert bk.best_blocker((-10.0, 0.0), 0, [far]) is None
    assert bk.best_blocker((-10.0, 0.0), 0, []) is None


def test_a_later_opponent_leaves_more_time() -> None:
    """The opponent gets the ball in 8 cycles, not now: a defender too late at opp_cycle 0 is in time."""
    d = blocker(3, -10.0, 12.0)
    assert bk.best_blocker((-10.0, 0.0), 0, [d]) != bk.best_blocker((-10.0, 0.0), 8, [d])
    unum, (px, _py) = bk.best_blocker((-10.0, 0.0), 8, [d])
    assert unum == 3 and px > -10.0 - 8 * bk.DRIBBLE_SPEED


def test_a_ball_rolling_out_is_headed_off_on_the_pitch() -> None:
    """Where they get the ball lies beyond the touchline: every block point is on the pitch."""
    for b in (blocker(2, -10.0, 33.0), blocker(3, -30.0, 20.0)):  # in time for the start itself / later
        got = bk.best_blocker((-10.0, 38.0), 6, [b])
        assert got is not None
        assert abs(got[1][0]) <= bk.PITCH_X and abs(got[1][1]) <= bk.PITCH_Y
