"""Dribble kick + chase against the noise-free server step of tests/test_intercept.py."""

from __future__ import annotations

import math

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from team.skills.dribble import DribblePlan, dribble_is_safe, dribble_kick, dribble_safety
from team.skills.intercept import OPPONENT_MARGIN, SELF_MARGIN, chase_command
from team.skills.kick import max_first_speed
from tests.test_intercept import (
    Phys,
    ball_step,
    brute_intercept,
    kick_accel,
    parse_command,
    player_step,
)

PH = Phys()
COLLIDE = PH.size + PH.ball_size


def _polar(r: float, deg: float) -> tuple[float, float]:
    return (r * math.cos(math.radians(deg)), r * math.sin(math.radians(deg)))


@st.composite
def dribble_case(draw, spread: float = 60.0):
    body = draw(st.floats(-180.0, 180.0))
    direction = body + draw(st.floats(-spread, spread))
    r, ra = draw(st.floats(COLLIDE + 0.05, PH.kickable - 0.05)), draw(st.floats(-180.0, 180.0))
    bvs, bva = draw(st.floats(0.0, 0.5)), draw(st.floats(-180.0, 180.0))
    pvs, pva = draw(st.floats(0.0, 0.3)), draw(st.floats(-180.0, 180.0))
    px, py = draw(st.floats(-30.0, 30.0)), draw(st.floats(-20.0, 20.0))
    bx, by = _polar(r, ra)
    player = (px, py, *_polar(pvs, pva), body)
    ball = (px + bx, py + by, *_polar(bvs, bva))
    cycles = draw(st.integers(2, 6))
    return player, ball, direction, cycles


def _plan(player, ball, direction, cycles) -> DribblePlan | None:
    return dribble_kick(ball[:2], ball[2:], player[:2], player[2:4], player[4], direction, cycles=cycles)


def _run(player, ball, plan: DribblePlan, horizon: int):
    """Kick, then chase with chase_command; (cycle the ball is kickable again, ball, min distance seen)."""
    ball = ball_step(ball, PH, kick_accel(player, ball, *parse_command(plan.command)[1:], PH))
    player = player_step(player, None, PH)
    closest = math.hypot(ball[0] - player[0], ball[1] - player[1])
    for m in range(1, horizon + 1):
        if math.hypot(ball[0] - player[0], ball[1] - player[1]) <= PH.kickable:
            return m, ball, closest
        cmd = chase_command(ball[:2], ball[2:], player[:2], player[2:4], player[4], margin=SELF_MARGIN)
        player = player_step(player, parse_command(cmd) if cmd else None, PH)
        ball = ball_step(ball, PH)
        closest = min(closest, math.hypot(ball[0] - player[0], ball[1] - player[1]))
    return None, ball, closest


@settings(max_examples=150, deadline=None)
@given(st.one_of(dribble_case(), dribble_case(spread=180.0)))
def test_dribble_is_regained_in_time_without_collision(case):
    player, ball, direction, cycles = case
    plan = _plan(player, ball, direction, cycles)
    assume(plan is not None and plan.n_kicks == 1)
    assert plan.reach_cycle <= cycles
    got, end, closest = _run(player, ball, plan, plan.reach_cycle + 1)
    assert got is not None and got <= plan.reach_cycle, f"regained at {got}, planned {plan.reach_cycle}"
    assert closest >= COLLIDE, f"ball and player collide ({closest:.3f})"
    # The ball went along the direction.
    u = _polar(1.0, direction)
    dx, dy = end[0] - ball[0], end[1] - ball[1]
    s = math.hypot(*plan.velocity)
    assert abs(math.hypot(*plan.velocity) - (plan.velocity[0] * u[0] + plan.velocity[1] * u[1])) < 1e-6
    assert dx * u[0] + dy * u[1] > 0.5 * s  # at least half of the first step gained along the direction


@settings(max_examples=60, deadline=None)
@given(dribble_case())
def test_kick_speed_is_near_the_largest_regainable(case):
    """A clearly faster kick along the same direction cannot be regained in time (oracle brute force)."""
    player, ball, direction, cycles = case
    plan = _plan(player, ball, direction, cycles)
    assume(plan is not None and plan.n_kicks == 1)
    s = math.hypot(*plan.velocity)
    smax = max_first_speed((ball[0] - player[0], ball[1] - player[1]), ball[2:], player[4], direction)
    faster = s + 0.15
    assume(faster <= smax)
    v = _polar(faster, direction)
    b1 = (ball[0] + v[0], ball[1] + v[1], v[0] * PH.ball_decay, v[1] * PH.ball_decay)
    p1 = player_step(player, None, PH)
    assume(math.hypot(b1[0] - p1[0], b1[1] - p1[1]) > COLLIDE + 0.05)  # that kick would hit the body
    opt = brute_intercept(b1, p1, PH, PH.kickable + SELF_MARGIN, horizon=cycles + 2)
    assert 1 + opt >= cycles - 1, f"speed {faster:.2f} regained after {1 + opt}, plan took {s:.2f}"


def test_ball_at_rest_ahead():
    """Ball at rest 0.6 m ahead, facing the direction: one forward kick, regained in exactly k cycles."""
    for k in range(2, 7):
        plan = dribble_kick((0.6, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 0.0, 0.0, cycles=k)
        assert plan is not None and plan.n_kicks == 1 and plan.reach_cycle <= k
        assert plan.kick[1] == 0.0 and plan.velocity[1] == 0.0
        got, _, _ = _run((0.0, 0.0, 0.0, 0.0, 0.0), (0.6, 0.0, 0.0, 0.0), plan, k + 1)
        assert got is not None and got <= k


def test_longer_horizon_kicks_further():
    speeds = [math.hypot(*dribble_kick((0.6, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 0.0, 0.0,
                                       cycles=k).velocity) for k in range(2, 8)]
    assert speeds == sorted(speeds) and speeds[-1] > speeds[0] + 0.2


def test_ball_behind_is_repositioned_first():
    plan = dribble_kick((-0.6, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 0.0, 0.0, cycles=3)
    assert plan is not None and plan.n_kicks >= 2
    # The repositioning kick keeps the ball kickable and out of the body.
    b = ball_step((-0.6, 0.0, 0.0, 0.0), PH, kick_accel((0, 0, 0, 0, 0.0), (-0.6, 0.0, 0, 0), *plan.kick, PH))
    assert COLLIDE <= math.hypot(b[0], b[1]) <= PH.kickable


def test_not_kickable():
    assert dribble_kick((1.2, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 0.0, 0.0) is None


def test_dribble_is_safe_rule():
    assert dribble_is_safe(3, [5, 9], margin=1)
    assert not dribble_is_safe(3, [4, 9], margin=1)
    assert dribble_is_safe(3, [], margin=1)


class _Track:
    def __init__(self, x, y, body=None):
        self.x, self.y, self.vx, self.vy, self.body = x, y, 0.0, 0.0, body


@settings(max_examples=60, deadline=None)
@given(st.floats(-8.0, 8.0), st.floats(-8.0, 8.0), st.floats(-180.0, 180.0), st.integers(2, 5))
def test_safety_agrees_with_the_oracle(ox, oy, obody, cycles):
    """Opponent the oracle brings to the ball by our regain cycle -> unsafe; one that needs longer than our
    cycle + margin -> safe (the model lies within [optimum, optimum + 2])."""
    player, ball = (0.0, 0.0, 0.0, 0.0, 0.0), (0.6, 0.0, 0.0, 0.0)
    plan = _plan(player, ball, 0.0, cycles)
    opp = _Track(ox, oy, obody)
    assume(math.hypot(ox, oy) > 1.5)
    safe, first = dribble_safety(plan, ball[:2], [opp], cycle_margin=2)
    opt = brute_intercept((*ball[:2], *plan.velocity), (ox, oy, 0.0, 0.0, obody), PH,
                          PH.kickable + OPPONENT_MARGIN, horizon=plan.reach_cycle + 5)
    if opt <= plan.reach_cycle:
        assert not safe, f"opponent reaches at {opt}, ours {plan.reach_cycle}, model {first}"
    if opt > plan.reach_cycle + 2:
        assert safe, f"opponent needs {opt}, ours {plan.reach_cycle}, model {first}"


@pytest.mark.live
def test_live_dribble_on_the_real_server(rcssserver, tmp_path):
    """rcssserver 19 with noise off: kick, chase, and the ball is kickable again by the planned cycle."""
    import random

    from tests.test_intercept import LiveField

    rng = random.Random(3)
    late = []
    with LiveField.session(rcssserver, tmp_path) as field:
        for _ in range(8):
            body = rng.uniform(-180.0, 180.0)
            bx, by = _polar(rng.uniform(COLLIDE + 0.1, PH.kickable - 0.1), body + rng.uniform(-90.0, 90.0))
            s, b = field.place((0.0, 0.0, body, 0.0, 0.0), (bx, by, 0.0, 0.0))
            direction = body + rng.uniform(-40.0, 40.0)
            cycles = rng.randint(2, 6)
            plan = _plan(s, b, direction, cycles)
            if plan is None or plan.n_kicks != 1:
                continue
            field.step(plan.command)
            got = None
            for m in range(1, plan.reach_cycle + 2):
                s, b = field.state()
                d = math.hypot(b[0] - s[0], b[1] - s[1])
                assert d >= COLLIDE, f"collision at cycle {m}"
                if d <= PH.kickable:
                    got = m
                    break
                cmd = chase_command(b[:2], b[2:], s[:2], s[2:4], s[4], margin=SELF_MARGIN)
                field.step(cmd or "")
            late.append((got or 99) - plan.reach_cycle)
    print("live dribble: regained - planned", late)
    assert len(late) >= 5 and max(late) <= 0, late
