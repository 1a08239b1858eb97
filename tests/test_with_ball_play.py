"""With-ball play over several cycles, on constructed states: a dribble is collected at its target (not
re-kicked at once), a multi-kick plan is carried through, the ball never runs through the dribbler's body,
shots that need a second kick pay for the delay, and holding is limited. Oracles: the kick formula of the
protocol doc (tests/test_behaviors.kick_result) and the ball model pos += v, v *= 0.94."""

from __future__ import annotations

import dataclasses
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from team.behaviors import with_ball as wb
from team.tactics import Snapshot
from team.tactics.candidates import DRIBBLE_CYCLES, generate
from team.tactics.decide import decide_with_ball, rank_actions
from team.tactics.evaluate import Evaluator
from team.tactics.shoot import shot_success
from team.tactics.snapshot import PlayerInfo
from tests.test_behaviors import agent, cmd_of, kick_result, view

GOALIE = PlayerInfo(1, 51.0, 0.0, 1.0, 0.0, 0.0, 180.0, True)


def _after_kick(bx: float, by: float, vx: float, vy: float) -> tuple[tuple[float, float], ...]:
    return (bx + vx, by + vy), (vx * 0.94, vy * 0.94)


def test_dribbles_are_valued_where_the_dribbler_collects_the_ball() -> None:
    snap = Snapshot(x=0.0, y=0.0, ball_x=0.6, ball_y=0.0, opponents=(PlayerInfo(4, 25.0, 10.0),))
    dribbles = [a for a in rank_actions(snap) if a.kind == "dribble"]
    assert dribbles
    for a in dribbles:
        # collected no earlier than the dribble's length, near its end point (not "at my feet next cycle")
        assert a.receive_cycle >= DRIBBLE_CYCLES
        assert math.hypot(a.receive_at[0] - a.target[0], a.receive_at[1] - a.target[1]) < 1.5


@settings(max_examples=200, deadline=None)
@given(r=st.floats(0.4, 1.05), ang=st.floats(-180.0, 180.0), body=st.floats(-180.0, 180.0),
       vx=st.floats(-0.5, 0.5), vy=st.floats(-0.5, 0.5))
def test_a_dribble_never_sends_the_ball_through_the_body_nor_behind_it(r: float, ang: float, body: float,
                                                                       vx: float, vy: float) -> None:
    bx, by = r * math.cos(math.radians(ang)), r * math.sin(math.radians(ang))
    snap = Snapshot(x=0.0, y=0.0, vx=vx, vy=vy, body=body, ball_x=bx, ball_y=by)
    for c in generate(snap):
        if c.kind != "dribble":
            continue
        # one step later: ball at b + v0 u, player at p + v (doc: both move, then collide when overlapping)
        nx, ny = bx + c.ux * c.speed - vx, by + c.uy * c.speed - vy
        assert math.hypot(nx, ny) > 0.3 + 0.085
        # and never behind the body (unseen ground, and a turn before the run)
        off = abs((math.degrees(math.atan2(c.uy, c.ux)) - body + 180.0) % 360.0 - 180.0)
        assert off <= 90.0 + 1e-9


@settings(max_examples=100, deadline=None)
@given(bx=st.floats(25.0, 45.0), by=st.floats(-15.0, 15.0), gy=st.floats(-6.0, 6.0),
       gx=st.floats(40.0, 52.0), d1=st.floats(0.0, 3.0), d2=st.floats(0.0, 3.0))
def test_a_later_shot_is_never_likelier_to_score(bx: float, by: float, gy: float, gx: float, d1: float,
                                                  d2: float) -> None:
    snap = Snapshot(x=bx - 0.6, y=by, ball_x=bx, ball_y=by, opponents=(dataclasses.replace(GOALIE, x=gx),))
    ev = Evaluator(snap)
    lo, hi = sorted((d1, d2))
    assert shot_success(ev, bx, by, gy, 3.0, hi)[0] <= shot_success(ev, bx, by, gy, 3.0, lo)[0] + 1e-12


def test_ball_behind_the_shooter_gives_a_full_speed_two_kick_shot() -> None:
    # behind the body the one-kick rate is lowest: one kick cannot make a real shot from here
    snap = Snapshot(x=38.0, y=0.0, body=0.0, ball_x=37.4, ball_y=0.0, opponents=(GOALIE,))
    shots = [c for c in generate(snap) if c.kind == "shoot"]
    assert any(c.kicks == 2 and c.speed == pytest.approx(3.0) for c in shots)
    assert all(c.speed < 2.4 for c in shots if c.kicks == 1)
    assert decide_with_ball(snap).kind == "shoot"


def test_no_hold_when_holding_is_not_allowed() -> None:
    # an opponent in front, nobody to pass to: holding is what it would do
    snap = Snapshot(x=-20.0, y=0.0, ball_x=-19.4, ball_y=0.0,
                    opponents=(PlayerInfo(9, -15.0, 0.0), PlayerInfo(10, -17.0, 3.0)))
    assert decide_with_ball(snap, allow_hold=False).kind != "hold"


def test_a_multi_kick_shot_is_carried_through_without_deciding_anew(monkeypatch: pytest.MonkeyPatch) -> None:
    a = agent(9)
    px, py, body = 38.0, 0.0, 0.0
    bx, by = 37.4, 0.0
    cmds = a.decide_view(view(x=px, y=py, body=body, ball=(bx, by), opponents=(GOALIE,)))
    assert a.last_action == "shoot"
    name, args = cmd_of(cmds)
    assert name == "kick"
    ball, vel = _after_kick(bx, by, *kick_result(px, py, body, bx, by, *args))
    assert math.hypot(ball[0] - px, ball[1] - py) < 1.085  # the first kick keeps the ball in reach

    def no_decision(*_a: object, **_k: object) -> None:
        raise AssertionError("decided anew in the middle of a kick plan")

    monkeypatch.setattr(wb, "choose", no_decision)
    cmds = a.decide_view(view(x=px, y=py, body=body, ball=ball, ball_vel=vel, opponents=(GOALIE,)))
    name, args = cmd_of(cmds)
    assert name == "kick" and a.last_action == "shoot"
    # the plan's second kick sends the ball towards the goal mouth, fast
    vx, vy = kick_result(px, py, body, ball[0], ball[1], *args, ball_vel=vel)
    assert vx > 2.0 and abs(ball[1] + vy * (52.5 - ball[0]) / vx) < 7.01


def test_a_shot_one_kick_can_nearly_make_is_one_kick() -> None:
    """One kick gives 2.89 of the 3.0 wanted (ball 0.5 m ahead, rolling on at 0.3): a shot takes that kick;
    any other kind keeps the planner's exactness and goes round the body (three kicks) for the last 0.11."""
    from team.skills.kick import KickParams, max_first_speed

    kp = KickParams()
    ball, vel = (0.5, 0.0), (0.3, 0.0)
    one = max_first_speed(ball, vel, 0.0, 0.0, kp)
    assert kp.speed_max - wb.SHOT_TOLERANCE < one < kp.speed_max - 0.05
    for kind, kicks in (("shoot", 1), ("pass", 3)):
        act = wb.Action(kind, (52.5, 0.0), kp.speed_max, 0.0)
        cmd, n = wb.kick_step(act, 0.0, 0.0, 0.0, 0.0, 0.0, ball, vel, kp, single=False)
        assert n == kicks, kind
        if kind == "shoot":  # and that kick is the full one along the shot
            vx, vy = kick_result(0.0, 0.0, 0.0, *ball, *(float(a) for a in cmd[6:-1].split()), ball_vel=vel)
            assert vx == pytest.approx(one, abs=0.01) and abs(vy) < 0.01


def test_one_multi_kick_action_takes_at_most_three_kicks(monkeypatch: pytest.MonkeyPatch) -> None:
    """A plan that, replanned each cycle, always wants more kicks (the ball going round the shooter): the
    action's third kick is a single kick, and the fourth cycle decides anew."""
    from team.agent import INTENT_MAX_KICKS

    calls: list[bool] = []
    chosen: list[int] = []
    real_choose = wb.choose

    def endless(*args: object) -> tuple[str, int]:
        calls.append(bool(args[-1]))
        return "(kick 10 90)", 1 if args[-1] else 3

    def counting(*args: object, **kw: object) -> object:
        chosen.append(len(calls))
        return real_choose(*args, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(wb, "kick_step", endless)
    monkeypatch.setattr(wb, "choose", counting)
    a = agent(9)
    for _ in range(INTENT_MAX_KICKS + 1):
        a.decide_view(view(x=38.0, y=0.0, body=0.0, ball=(37.4, 0.0), opponents=(GOALIE,)))
    assert a.last_action == "shoot"
    assert calls == [False] * (INTENT_MAX_KICKS - 1) + [True, False]
    assert chosen == [0, INTENT_MAX_KICKS]  # decided at the first kick and after the forced single one


def test_after_a_dribble_kick_the_dribbler_runs_after_the_ball() -> None:
    a = agent(9)
    px, py, body, pvx = 0.0, 0.0, 0.0, 0.5  # running forward with the ball
    bx, by = 0.6, 0.0
    opp = (PlayerInfo(4, 25.0, 10.0),)
    cmds = a.decide_view(view(x=px, y=py, vx=pvx, body=body, ball=(bx, by), opponents=opp))
    assert a.last_action == "dribble"
    name, args = cmd_of(cmds)
    assert name == "kick"
    ball, vel = _after_kick(bx, by, *kick_result(px, py, body, bx, by, *args))
    px, pvx = px + pvx, pvx * 0.4
    assert math.hypot(ball[0] - px, ball[1] - py) < 1.085  # still kickable: the old agent kicked again here
    name, args = cmd_of(a.decide_view(view(x=px, y=py, vx=pvx, body=body, ball=ball, ball_vel=vel,
                                           opponents=opp)))
    assert name == "dash" and args[0] > 50.0 and a.last_action == "dribble_run"


def _rolls_in(bx: float, by: float, vx: float, vy: float) -> bool:
    """Brute force: step the ball (pos += v, v *= 0.94) until it stops or crosses x = 52.5."""
    for _ in range(300):
        nx, ny = bx + vx, by + vy
        if nx >= 52.5:
            y_line = by + (ny - by) * (52.5 - bx) / (nx - bx)
            return abs(y_line) < 7.01
        bx, by, vx, vy = nx, ny, vx * 0.94, vy * 0.94
    return False


@settings(max_examples=300, deadline=None)
@given(bx=st.floats(20.0, 52.0), by=st.floats(-30.0, 30.0), vx=st.floats(-3.0, 3.0), vy=st.floats(-3.0, 3.0))
def test_goes_in_agrees_with_stepping_the_ball(bx: float, by: float, vx: float, vy: float) -> None:
    from team.agent import goes_in

    got = goes_in((bx, by), (vx, vy))
    # goes_in keeps 0.2 m off the posts: a ball it accepts must roll in; one it refuses may only graze a post
    if got:
        assert _rolls_in(bx, by, vx, vy)
    elif _rolls_in(bx, by, vx, vy):
        line_y = by + vy / vx * (52.5 - bx)
        assert abs(line_y) > 7.01 - 0.2 - 1e-9 or vx / 0.06 < 52.5 - bx + 1.0


def test_nobody_of_ours_touches_our_shot_on_its_way_in() -> None:
    a = agent(9)
    # the ball passes right by us towards the middle of their goal, fast
    cmds = a.decide_view(view(x=45.0, y=0.5, body=0.0, ball=(44.6, 0.0), ball_vel=(2.2, 0.0),
                              opponents=(GOALIE,)))
    name, _ = cmd_of(cmds)
    assert a.last_action == "let_in" and name != "kick"
    # the same ball going wide is played
    a = agent(9)
    a.decide_view(view(x=45.0, y=0.5, body=0.0, ball=(44.6, 0.0), ball_vel=(2.2, 2.2), opponents=(GOALIE,)))
    assert a.last_action != "let_in"


@settings(max_examples=40, deadline=None)
@given(x=st.floats(-40.0, 40.0), y=st.floats(-25.0, 25.0), ox=st.floats(-8.0, 8.0), oy=st.floats(-8.0, 8.0))
def test_kind_risk_moves_success_by_its_sign(x: float, y: float, ox: float, oy: float) -> None:
    """The per-kind margin correction (KIND_RISK) takes cycles off (a negative one adds them): an action of
    a kind with a positive risk never becomes likelier to succeed, a negative risk never less likely."""
    import team.tactics.decide as dec

    snap = Snapshot(x=x, y=y, ball_x=x + 0.6, ball_y=y, teammates=(PlayerInfo(7, x + 10.0, y + 5.0),),
                    opponents=(PlayerInfo(4, x + ox, y + oy), GOALIE))
    with_risk = {(a.kind, a.target, round(a.speed, 6)): a.success for a in rank_actions(snap)}
    saved = dec.KIND_RISK
    try:
        dec.KIND_RISK = {}
        without = {(a.kind, a.target, round(a.speed, 6)): a.success for a in rank_actions(snap)}
    finally:
        dec.KIND_RISK = saved
    assert with_risk.keys() == without.keys()
    for k, p in with_risk.items():
        risk = saved.get(k[0], 0.0)
        if risk >= 0.0:
            assert p <= without[k] + 1e-12, k
        else:
            assert p >= without[k] - 1e-12, k
    assert any(with_risk[k] < without[k] for k in with_risk if saved.get(k[0], 0.0) > 0.0)


def test_a_shot_that_cannot_go_in_says_so() -> None:
    """Session 26's winger by their goal line (48.3, -17.4): a shot at the far side of the mouth runs too flat
    to the line (shoot.MIN_APPROACH) and has no chance with nobody to block it; its reason said "nobody can
    block" beside p 0. The check is the rule itself: |cos| of the path to the line's normal below the
    limit."""
    from team.tactics.shoot import MIN_APPROACH

    snap = Snapshot(x=47.7, y=-17.5, ball_x=48.3, ball_y=-17.4, body=34.0)
    shots = [a for a in rank_actions(snap) if a.kind == "shoot"]
    flat = [a for a in shots if (52.5 - 48.3) / math.hypot(52.5 - 48.3, a.target[1] + 17.4) < MIN_APPROACH]
    assert flat
    for a in flat:
        assert a.success == 0.0 and "cannot go in from here" in a.reason, a.reason
    assert any("cannot go in" not in a.reason for a in shots)  # the near-post shots are on
