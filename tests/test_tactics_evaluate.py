"""Reach-time evaluation against a brute-force step simulation of the ball (doc §5.1: pos += v; v *= decay),
ball-path helpers against stepping, one-kick capacity against the doc's kick formula."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from team.tactics import Snapshot
from team.tactics.candidates import kick_accel, max_speed_along
from team.tactics.evaluate import (
    NEVER,
    Evaluator,
    Reacher,
    cycles_to_travel,
    exit_distance,
    speed_for_arrival,
    success_from_margin,
    travel,
)


def ball_steps(bx, by, ux, uy, v0, horizon, decay=0.94):
    """(t, x, y) of the ball after each cycle t = 1..horizon, stepped as the doc says."""
    x, y, vx, vy = bx, by, v0 * ux, v0 * uy
    for t in range(1, horizon + 1):
        x += vx
        y += vy
        vx *= decay
        vy *= decay
        yield t, x, y


def brute_first(r: Reacher, bx, by, ux, uy, v0, horizon, decay=0.94):
    """Step the ball cycle by cycle; the player reaches it when within radius + speed * (t - delay).

    Returns the cycle minus the fraction of a cycle to spare at that moment (slack / speed, at most 1)."""
    for t, x, y in ball_steps(bx, by, ux, uy, v0, horizon, decay):
        reach = r.speed * (t - r.delay) + r.radius
        dist = math.hypot(x - r.x, y - r.y)
        if reach >= 0 and dist <= reach:
            return t - min(1.0, (reach - dist) / r.speed)
    return NEVER


def tie_gap(r: Reacher, bx, by, ux, uy, v0, horizon, decay=0.94) -> float:
    """Least |distance - reach| over the cycles: near 0 the verdict is a rounding (the two sums differ)."""
    return min(abs(math.hypot(x - r.x, y - r.y) - (r.speed * (t - r.delay) + r.radius))
               for t, x, y in ball_steps(bx, by, ux, uy, v0, horizon, decay))


def ev0() -> Evaluator:
    return Evaluator(Snapshot(x=0.0, y=0.0, ball_x=0.5, ball_y=0.0))


coord = st.floats(-40, 40, allow_nan=False)


def test_a_ball_rolling_exactly_onto_a_player_who_cannot_move_yet_is_reached() -> None:
    """Reach radius 0 at that cycle and the ball on him: reached (an exact tie both sides compute exactly)."""
    r = Reacher(3, 1.0, 0.0, 1.0, 1.0, 2.0, None)
    got = ev0().first_reach(r, 0.0, 0.0, 1.0, 0.0, 1.0, 1)
    assert got < NEVER
    assert got == pytest.approx(brute_first(r, 0.0, 0.0, 1.0, 0.0, 1.0, 1), abs=1e-9)


@settings(max_examples=300, deadline=None)
@given(px=coord, py=coord, ang=st.floats(-180, 180), v0=st.floats(0.3, 3.0), horizon=st.integers(1, 40),
       speed=st.floats(0.5, 1.05), radius=st.floats(0.5, 2.5), delay=st.sampled_from([0.0, 0.5, 1.0, 2.0]))
def test_first_reach_equals_brute_force(px, py, ang, v0, horizon, speed, radius, delay):
    ux, uy = math.cos(math.radians(ang)), math.sin(math.radians(ang))
    r = Reacher(3, px, py, speed, radius, delay, None)
    assume(tie_gap(r, 0.0, 0.0, ux, uy, v0, horizon) > 1e-9)  # session 27: hypothesis hit an exact tie
    got = ev0().first_reach(r, 0.0, 0.0, ux, uy, v0, horizon)
    assert got == pytest.approx(brute_first(r, 0.0, 0.0, ux, uy, v0, horizon), abs=1e-9)


@settings(max_examples=100, deadline=None)
@given(pts=st.lists(st.tuples(coord, coord), min_size=1, max_size=8), ang=st.floats(-180, 180),
       v0=st.floats(0.3, 3.0))
def test_first_of_is_the_minimum(pts, ang, v0):
    ux, uy = math.cos(math.radians(ang)), math.sin(math.radians(ang))
    rs = [Reacher(i + 1, x, y, 1.0, 1.085, 0.5, None) for i, (x, y) in enumerate(pts)]
    assume(all(tie_gap(r, 0.0, 0.0, ux, uy, v0, 30) > 1e-9 for r in rs))  # as in first_reach's test: no draws
    t, who = ev0().first_of(rs, 0.0, 0.0, ux, uy, v0, 30)
    times = [brute_first(r, 0.0, 0.0, ux, uy, v0, 30) for r in rs]
    assert t == pytest.approx(min(times), abs=1e-9)
    if t < NEVER:
        assert times[who - 1] == pytest.approx(t, abs=1e-9)


def test_travel_and_cycles_match_stepping():
    v, s = 2.0, 0.0
    for t in range(1, 30):
        s += v
        v *= 0.94
        assert travel(2.0, t) == pytest.approx(s)
        assert cycles_to_travel(s, 2.0) == pytest.approx(t)
    assert math.isinf(cycles_to_travel(2.0 / 0.06 + 0.1, 2.0))  # farther than the ball ever rolls
    assert travel(1.0, 10_000) == pytest.approx(1 / 0.06)  # ~16.7 m per 1.0 of speed (doc §5.3)
    assert travel(speed_for_arrival(20.0, 12), 12) == pytest.approx(20.0)


def test_exit_distance():
    assert exit_distance(0.0, 0.0, 1.0, 0.0) == pytest.approx(52.5)
    assert exit_distance(0.0, 0.0, 0.0, -1.0) == pytest.approx(34.0)
    c = math.sqrt(0.5)
    assert exit_distance(40.0, 30.0, c, c) == pytest.approx(4.0 / c)


def test_success_from_margin_is_monotone_and_bounded():
    vals = [success_from_margin(m) for m in range(-5, 8)]
    assert all(a < b for a, b in itertools.pairwise(vals))
    assert success_from_margin(-2.0) == pytest.approx(0.5)
    assert success_from_margin(1.0, center=1.0, scale=0.8) == pytest.approx(0.5)
    assert success_from_margin(-1e9) >= 0.0 and success_from_margin(1e9) <= 1.0


def test_kick_accel_doc_example():
    # doc §5.3: kick 100 0 at gap 0.515, ball straight ahead: 2.7 * (1 - 0.25 * 0.515 / 0.7) = 2.20
    d = 0.3 + 0.085 + 0.515
    snap = Snapshot(x=0.0, y=0.0, ball_x=d, ball_y=0.0, body=0.0)
    assert kick_accel(snap) == pytest.approx(2.7 * (1 - 0.25 * 0.515 / 0.7))
    # ball at 90 deg to the body, touching: 2.7 * (1 - 0.25 * 90 / 180)
    snap = Snapshot(x=0.0, y=0.0, ball_x=0.0, ball_y=0.385, body=0.0)
    assert kick_accel(snap) == pytest.approx(2.7 * (1 - 0.125))


@settings(max_examples=200, deadline=None)
@given(ang=st.floats(-180, 180), a=st.floats(0.5, 2.7), bvx=st.floats(-2, 2), bvy=st.floats(-2, 2))
def test_max_speed_along_is_on_the_accel_circle(ang, a, bvx, bvy):
    ux, uy = math.cos(math.radians(ang)), math.sin(math.radians(ang))
    s = max_speed_along(ux, uy, a, bvx, bvy)
    # brute force over speeds: the largest s in [0, 3] with |s u - v| <= a (reachable in one kick); near
    # tangency the answer jumps, so bracket it between the brute force for a slightly smaller and larger a
    def brute(acc):
        ok = [i / 1000 for i in range(3001) if math.hypot(i / 1000 * ux - bvx, i / 1000 * uy - bvy) <= acc]
        return max(ok) if ok else 0.0

    assert brute(a - 1e-6) - 2e-3 <= s <= brute(a + 1e-6) + 2e-3
    if s > 0.0:
        assert math.hypot(s * ux - bvx, s * uy - bvy) <= a + 1e-9


@settings(max_examples=150, deadline=None)
@given(pts=st.lists(st.tuples(coord, coord, st.floats(-0.5, 0.5), st.floats(-0.5, 0.5),
                              st.floats(-180, 180)), min_size=1, max_size=6),
       ang=st.floats(-180, 180), v0=st.floats(0.3, 3.0), horizon=st.integers(1, 30))
def test_pruning_never_drops_a_player_the_skill_model_lets_reach(pts, ang, v0, horizon):
    """first_of with skill_intercept equals calling skill_intercept on every opponent (no wrong prune)."""
    from team.tactics import PlayerInfo
    from team.tactics.reach import skill_intercept

    opps = [PlayerInfo(i + 1, x, y, 1.0, vx, vy, body) for i, (x, y, vx, vy, body) in enumerate(pts)]
    snap = Snapshot(x=-50.0, y=-30.0, ball_x=0.0, ball_y=0.0, opponents=opps)
    fn = skill_intercept(snap)
    ev = Evaluator(snap, fn)
    ux, uy = math.cos(math.radians(ang)), math.sin(math.radians(ang))
    t, _ = ev.first_of(ev.opps, 0.0, 0.0, ux, uy, v0, horizon)
    direct = [fn(p, 0.0, 0.0, v0 * ux, v0 * uy, horizon) for p in snap.opponents]
    times = [max(float(d), 1.0) for d in direct if d is not None and d <= horizon]
    assert t == (min(times) if times else NEVER)
