"""Offside lines (doc §6), marking geometry, tackle probability (doc §5.5) and the field value's shape."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from team.tactics.field_value import field_value
from team.tactics.mark import mark_point, mark_target
from team.tactics.offside import (
    cap_at_offside,
    is_offside_position,
    offside_applies,
    offside_line_for_them,
    offside_line_for_us,
)
from team.tactics.tackle import danger_at, tackle_probability, tackle_worth_it

# ---- offside ---------------------------------------------------------------------------------------------


def test_offside_line_for_us_is_second_last_opponent_ball_or_halfway():
    opps = [51.0, 30.0, 20.0, 5.0]  # goalie deepest, second-last at 30
    assert offside_line_for_us(opps, ball_x=10.0) == 30.0
    assert offside_line_for_us(opps, ball_x=35.0) == 35.0  # ball ahead of the defence
    assert offside_line_for_us([-5.0, -10.0, -20.0], ball_x=-30.0) == 0.0  # never inside our half
    # one opponent seen: the unseen ones may stand deeper, so the seen one is the line
    assert offside_line_for_us([25.0], ball_x=0.0) == 25.0
    assert offside_line_for_us([], ball_x=3.0) == 52.5


def test_offside_line_for_them_mirrors_ours():
    ours = [-51.0, -30.0, -20.0, 0.0]
    assert offside_line_for_them(ours, ball_x=-10.0) == -30.0
    assert offside_line_for_them(ours, ball_x=-40.0) == -40.0
    assert offside_line_for_them([5.0, 10.0], ball_x=20.0) == 0.0


def test_cap_at_offside_line():
    assert cap_at_offside(40.0, 5.0, line=30.0) == (29.5, 5.0)
    assert cap_at_offside(40.0, 5.0, line=30.0, margin=1.0) == (29.0, 5.0)
    assert cap_at_offside(20.0, -3.0, line=30.0) == (20.0, -3.0)  # onside targets are kept
    assert is_offside_position(30.1, 30.0) and not is_offside_position(30.0, 30.0)


def test_offside_exempt_restarts():
    assert offside_applies("play_on") and offside_applies("free_kick_our")
    for mode in ("goal_kick_our", "kick_in_our", "corner_kick_our"):
        assert not offside_applies(mode)


# ---- marking --------------------------------------------------------------------------------------------

pos = st.tuples(st.floats(-50, 50), st.floats(-33, 33))


@settings(max_examples=200, deadline=None)
@given(o=pos, dist=st.floats(0.5, 5.0))
def test_mark_point_is_on_segment_to_our_goal(o, dist):
    ox, oy = o
    gx, gy = -52.5, 0.0
    mx, my = mark_point(ox, oy, dist)
    seg = math.hypot(gx - ox, gy - oy)
    cross = (gx - ox) * (my - oy) - (gy - oy) * (mx - ox)
    assert abs(cross) <= 1e-6 * max(1.0, seg)
    # between the opponent and the goal, at `dist` from the opponent (or the goal if closer)
    assert math.hypot(mx - ox, my - oy) == pytest.approx(min(dist, seg), abs=1e-6)
    assert math.hypot(mx - gx, my - gy) <= seg + 1e-9


def test_mark_target_picks_the_dangerous_nearby_opponent():
    opps = [(9, -30.0, 5.0), (10, 10.0, 0.0), (11, -20.0, -25.0)]
    tx, ty, unum = mark_target(-25.0, 0.0, opps, ball_x=-20.0, ball_y=10.0)
    assert unum == 9  # nearest to our goal and to the ball, within reach
    assert (tx, ty) == pytest.approx(mark_point(-30.0, 5.0))
    assert tx < -30.0  # goal-side
    assert mark_target(-25.0, 0.0, opps, -20.0, 10.0, taken=[9]) is None  # the others are > 15 m away
    tx, ty, unum = mark_target(-25.0, 0.0, opps, -20.0, 10.0, taken=[9], radius=30.0)
    assert unum == 11  # no. 10 is 35 m away
    assert mark_target(40.0, 30.0, opps, 0.0, 0.0, radius=5.0) is None


# ---- tackle (doc §5.5) ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("bx", "by", "body", "foul", "expected"),
    [
        (1.0, 0.5, 0.0, False, 1 - (1.0 / 2.0) ** 6 - (0.5 / 1.25) ** 6),
        (1.5, 0.0, 0.0, False, 1 - 0.75**6),
        (0.0, 1.0, 90.0, False, 1 - 0.5**6),  # facing +y: the ball 1 m straight ahead
        (1.0, 0.5, 0.0, True, 1 - 0.5**10 - 0.4**10),  # intentional foul exponent 10
        (-0.5, 0.0, 0.0, False, 0.0),  # behind: tackle_back_dist 0 fails at once
        (2.5, 0.0, 0.0, False, 0.0),  # beyond tackle_dist
        (0.5, 1.3, 0.0, False, 0.0),  # beyond tackle_width
    ],
)
def test_tackle_probability_formula(bx, by, body, foul, expected):
    assert tackle_probability(0.0, 0.0, body, bx, by, foul=foul) == pytest.approx(max(0.0, expected))


def test_tackle_probability_is_translation_invariant():
    a = tackle_probability(0.0, 0.0, 30.0, 1.2 * math.cos(math.radians(40)), 1.2 * math.sin(math.radians(40)))
    b = tackle_probability(10.0, -7.0, 30.0, 10.0 + 1.2 * math.cos(math.radians(40)),
                           -7.0 + 1.2 * math.sin(math.radians(40)))
    lx, ly = 1.2 * math.cos(math.radians(10)), 1.2 * math.sin(math.radians(10))
    assert a == pytest.approx(b) == pytest.approx(1 - (lx / 2) ** 6 - (ly / 1.25) ** 6)


def test_tackle_worth_it():
    assert not tackle_worth_it(0.99, opponent_controls=False, we_reach_first=False)
    assert not tackle_worth_it(0.99, opponent_controls=True, we_reach_first=True)
    assert tackle_worth_it(0.85, True, False)
    assert not tackle_worth_it(0.5, True, False, danger=0.0)
    assert tackle_worth_it(0.5, True, False, danger=danger_at(-45.0, 0.0))
    assert danger_at(-50.0, 0.0) == 1.0 and danger_at(40.0, 0.0) == 0.0


# ---- field value ----------------------------------------------------------------------------------------


def test_field_value_shape():
    xs = [-50.0, -30.0, -10.0, 0.0, 10.0, 30.0, 45.0, 52.0]
    vals = [field_value(x, 0.0) for x in xs]
    assert all(a < b for a, b in itertools.pairwise(vals))  # closer to their goal is better
    for x in (-20.0, 0.0, 30.0):
        assert field_value(x, 0.0) > field_value(x, 15.0) > field_value(x, 30.0)  # central is better
    assert field_value(-40.0, 0.0) < field_value(-34.0, 0.0) - 0.1  # own penalty area penalised
    assert field_value(53.0, 0.0) == 0.0 and field_value(0.0, -34.5) == 0.0
    assert all(0.0 <= field_value(x, y) <= 1.0 for x in range(-52, 53, 4) for y in range(-34, 35, 4))
    # by their goal line out wide (a sliver of goal to shoot at) the ball is worth less than in front of goal
    assert field_value(49.0, -16.0) < field_value(44.0, -5.0) - 0.1
    assert field_value(51.0, -15.0) < field_value(41.5, 0.0)
    # the goal angle itself: the mouth seen from the penalty spot is 2 atan(7.01 / 11)
    from team.tactics.field_value import goal_angle
    assert goal_angle(41.5, 0.0) == pytest.approx(2.0 * math.atan2(7.01, 11.0))
    assert goal_angle(52.5, 3.0) == 0.0 and goal_angle(50.0, -16.0) < 0.3


def test_should_tackle_from_a_snapshot():
    from team.tactics import Snapshot
    from team.tactics.tackle import should_tackle

    # opponent has the ball 1.5 m in front of us, near our goal: p = 1 - 0.75^6 = 0.822 -> tackle
    s = Snapshot(x=-45.0, y=0.0, ball_x=-43.5, ball_y=0.0, body=0.0, opponents=[(9, -43.0, 0.5)])
    ok, p = should_tackle(s)
    assert ok and p == pytest.approx(1 - 0.75**6)
    # the same ball behind us: impossible
    s = Snapshot(x=-45.0, y=0.0, ball_x=-46.5, ball_y=0.0, body=0.0, opponents=[(9, -47.0, 0.5)])
    assert should_tackle(s) == (False, 0.0)
    # nobody near the ball (it is ours to take): no tackle
    s = Snapshot(x=0.0, y=0.0, ball_x=1.5, ball_y=0.0, body=0.0, opponents=[(9, 10.0, 0.0)])
    assert should_tackle(s)[0] is False


@settings(max_examples=60, deadline=None)
@given(dist=st.floats(3.0, 45.0))
def test_a_pass_arrives_at_helios_like_speed(dist: float) -> None:
    """Stepping the ball by the doc's decay (0.94) from pass_speed: it covers the distance and arrives at
    1.2-2.0 m/cycle, faster for longer passes (helios' completed passes arrived at ~1.7 m/cycle)."""
    from team.tactics.candidates import pass_speed

    def arrival(d: float) -> float:
        v, s = pass_speed(d, 0.94), 0.0
        while s + v < d:
            s, v = s + v, v * 0.94
        return v - (d - s) * 0.06  # the speed when the ball is at d (linear within the last step)

    end = arrival(dist)
    assert 1.2 - 0.2 <= end <= 2.0 + 1e-9
    assert arrival(min(dist + 5.0, 45.0)) >= end - 1e-9


def test_the_value_rises_faster_in_their_half() -> None:
    """Gains per metre towards their goal (centre line) are larger in their half than in ours, and in their
    half a ball 15 m further up is worth clearly more (x 20 -> 35: at least 1.45 times)."""
    gain_ours = field_value(-10.0, 0.0) - field_value(-25.0, 0.0)
    gain_theirs = field_value(35.0, 0.0) - field_value(20.0, 0.0)
    assert gain_theirs > 1.5 * gain_ours
    assert field_value(35.0, 0.0) >= 1.45 * field_value(20.0, 0.0)


def test_depth_out_wide_counts_only_with_an_open_goal_mouth() -> None:
    """Beyond their box line out wide, running on towards the byline gains (almost) nothing and cutting inside
    gains more (our wingers ran to x 51, |y| 16-20, valued above (40, 10), and held the ball there)."""
    for y in (16.0, 20.0, 25.0):
        assert field_value(51.0, y) - field_value(36.0, y) < 0.06
    inside, deeper = field_value(42.0, 12.0), field_value(48.0, 20.0)
    assert inside > deeper + 0.05
    assert field_value(51.0, 16.0) < field_value(40.0, 10.0) - 0.05
    assert field_value(49.0, -16.0) < field_value(41.5, -8.0)


# ---- foul risk: rcssserver's charge rule (Referee::checkFoul) ---------------------------------------------


def _server_charge(tackler: tuple[float, float], ball: tuple[float, float], opp: tuple[float, float],
                   opp_body: float, kickable: float) -> bool:
    """checkFoul's geometry transcribed step by step: kickable, nearer than the ball, the relative vector
    rotated by minus the tackler->ball angle in front (x >= 0) within the two sizes (+ our noise margin)
    sideways, and the opponent's body within pi/2 of that angle."""
    from team.tactics.tackle import FOUL_MARGIN, FOUL_SIZES

    if math.dist(opp, ball) > kickable:
        return False
    ball_dist2 = (ball[0] - tackler[0]) ** 2 + (ball[1] - tackler[1]) ** 2
    ball_angle = math.atan2(ball[1] - tackler[1], ball[0] - tackler[0])
    rx, ry = opp[0] - tackler[0], opp[1] - tackler[1]
    if rx * rx + ry * ry > ball_dist2:
        return False
    c, s = math.cos(-ball_angle), math.sin(-ball_angle)
    x, y = rx * c - ry * s, rx * s + ry * c
    if x < 0.0 or abs(y) > FOUL_SIZES + FOUL_MARGIN:
        return False
    rel = math.radians(opp_body) - ball_angle
    diff = math.atan2(math.sin(rel), math.cos(rel))
    return abs(diff) <= math.pi * 0.5


@pytest.mark.parametrize(("opp", "body", "risk"), [
    ((-44.6, 0.1), 0.0, True),     # between us and the ball, facing away from us (tackling through him)
    ((-44.6, 0.1), 180.0, False),  # the same spot facing us
    ((-44.6, 1.5), 0.0, False),    # beside the line to the ball
    ((-43.5, 0.0), 0.0, False),    # beyond the ball
    ((-45.5, 0.0), 0.0, False),    # behind us
])
def test_foul_risk_hand_cases(opp: tuple[float, float], body: float, risk: bool) -> None:
    from team.tactics.tackle import foul_risk

    assert foul_risk(-45.0, 0.0, -43.9, 0.0, [(*opp, body)], kickable=1.2) is risk
    # an unseen body counts as facing away, so only the geometry decides then
    geometric = risk or body == 180.0
    assert foul_risk(-45.0, 0.0, -43.9, 0.0, [(*opp, None)], kickable=1.2) is geometric


@settings(max_examples=300, deadline=None)
@given(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0), st.floats(-1.5, 1.5), st.floats(-1.5, 1.5),
       st.floats(-180.0, 180.0))
def test_foul_risk_matches_the_servers_rule(bx: float, by: float, ox: float, oy: float, body: float) -> None:
    from team.tactics.tackle import foul_risk

    if math.hypot(bx, by) < 1e-3:
        return
    # measure-zero boundaries (rounding decides them differently in the two formulations) are skipped
    along = (ox * bx + oy * by) / math.hypot(bx, by)
    near_edge = (abs(along) < 1e-6 or abs(math.hypot(ox, oy) - math.hypot(bx, by)) < 1e-6
                 or abs(math.dist((ox, oy), (bx, by)) - 1.0) < 1e-6
                 or abs(abs((body - math.degrees(math.atan2(by, bx)) + 180.0) % 360.0 - 180.0) - 90.0) < 1e-6)
    if near_edge:
        return
    expected = _server_charge((0.0, 0.0), (bx, by), (ox, oy), body, 1.0)
    assert foul_risk(0.0, 0.0, bx, by, [(ox, oy, body)], 1.0) is expected


def test_should_tackle_refuses_a_charge_in_our_area_only():
    from team.tactics import Snapshot
    from team.tactics.tackle import should_tackle

    # the dribbler between us and the ball, his back to us: a charge. In our box: no; at midfield: yes
    for x0, ok in ((-45.0, False), (-5.0, True)):
        s = Snapshot(x=x0, y=0.0, ball_x=x0 + 1.1, ball_y=0.0, body=0.0, opponents=[(9, x0 + 0.4, 0.1)])
        assert should_tackle(s)[0] is ok, x0
