"""Playing behaviour on constructed world states (no socket): chase, kick, shoot, kick-off distance, goalie
catch, set-play taker, offside cap, marking. Oracles: the protocol doc's kick, catch and movement formulas
(§5.1, §5.3, §5.4, §6) and hand geometry, never the code under test."""

from __future__ import annotations

import itertools
import math
import random
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from team.agent import Agent, View
from team.behaviors import goalie as gk
from team.behaviors import setplay as sp
from team.behaviors import situation as sit
from team.behaviors import without_ball as nb
from team.tactics.snapshot import PlayerInfo

HOME = np.array(
    [[-50, 0], [-35, -12], [-35, 12], [-36, -4], [-36, 4], [-20, 0], [-18, -20], [-18, 20],
     [-3, 0], [-5, -25], [-5, 25]],
    dtype=float,
)  # fmt: skip
KICKABLE = 0.3 + 0.085 + 0.7


class Linear:
    def __init__(self, gain: float = 0.5) -> None:
        self.gain = gain

    def positions(self, ball: tuple[float, float]) -> np.ndarray:
        return HOME + self.gain * np.asarray(ball, dtype=float)


def agent(unum: int, goalie: bool = False) -> Agent:
    forms = {"before_kick_off": Linear(0.0), "normal": Linear()}
    return Agent(forms, unum=unum, goalie=goalie, positioning_only=False)


def view(**kw: object) -> View:
    base = dict(play_mode="play_on", side="l", x=0.0, y=0.0, vx=0.0, vy=0.0, body=0.0, neck=0.0,
                ball=(0.0, 0.0), ball_vel=(0.0, 0.0), view_width="narrow")  # fmt: skip
    base.update(kw)
    return View(**base)  # type: ignore[arg-type]


def cmd_of(cmds: list[str]) -> tuple[str, list[float]]:
    m = re.match(r"\((\w+)\s*([^)]*)\)", cmds[0])
    assert m, cmds
    return m.group(1), [float(a) for a in m.group(2).split()]


def mate(unum: int, x: float, y: float, goalie: bool = False) -> PlayerInfo:
    return PlayerInfo(unum, x, y, 1.0, 0.0, 0.0, 0.0, goalie)


def kick_result(px: float, py: float, body: float, bx: float, by: float, power: float, d: float,
                ball_vel: tuple[float, float] = (0.0, 0.0)) -> tuple[float, float]:
    """Ball velocity after a kick (doc §5.3: effective power, 2.7 accel cap, 3.0 speed cap), no noise."""
    dist = math.hypot(bx - px, by - py)
    gap = dist - 0.3 - 0.085
    rel = math.degrees(math.atan2(by - py, bx - px)) - body
    rel = abs((rel + 180.0) % 360.0 - 180.0)
    ep = power * 0.027 * (1.0 - 0.25 * rel / 180.0 - 0.25 * gap / 0.7)
    ep = min(ep, 2.7)
    a = math.radians(body + d)
    vx, vy = ball_vel[0] + ep * math.cos(a), ball_vel[1] + ep * math.sin(a)
    s = math.hypot(vx, vy)
    if s > 3.0:
        vx, vy = vx * 3.0 / s, vy * 3.0 / s
    return vx, vy


# ---- chasing ------------------------------------------------------------------------------------------

def test_free_ball_near_me_and_i_am_fastest_means_chase() -> None:
    a = agent(7)
    v = view(x=-10.0, y=0.0, body=0.0, ball=(-4.0, 0.5), teammates=(mate(6, -30.0, 0.0),),
             opponents=(PlayerInfo(9, 20.0, 0.0),))
    name, args = cmd_of(a.decide_view(v))
    assert a.last_action == "chase"
    assert name == "dash" and args[0] > 50.0 and abs(args[1]) < 10.0  # straight at the ball ahead


def test_a_much_nearer_teammate_chases_and_i_keep_my_place() -> None:
    a = agent(7)
    v = view(x=-10.0, y=0.0, ball=(10.0, 0.0), teammates=(mate(9, 9.0, 0.0),))
    a.decide_view(v)
    assert a.last_action != "chase"


# ---- with the ball ------------------------------------------------------------------------------------

@settings(max_examples=20, deadline=None)
@given(y=st.floats(-8.0, 8.0), body=st.floats(-60.0, 60.0))
def test_kickable_ball_and_open_goal_means_a_kick_into_the_goal(y: float, body: float) -> None:
    a = agent(11)
    px, py = 38.0, y
    bx, by = px + 0.6 * math.cos(math.radians(body)), py + 0.6 * math.sin(math.radians(body))
    cmds = a.decide_view(view(x=px, y=py, body=body, ball=(bx, by)))
    name, args = cmd_of(cmds)
    assert name == "kick", cmds
    if a.last_action == "shoot":
        vx, vy = kick_result(px, py, body, bx, by, *args)
        assert vx > 0.0
        t = (52.5 - bx) / vx  # straight-line crossing (decay does not change the direction)
        assert abs(by + vy * t) < 7.01, (vx, vy)
        assert math.hypot(vx, vy) > 1.5  # a real shot, not a tap


def test_positioning_only_never_kicks_nor_chases() -> None:
    forms = {"before_kick_off": Linear(0.0), "normal": Linear()}
    a = Agent(forms, unum=11, positioning_only=True)
    cmds = a.decide_view(view(x=38.0, y=0.0, ball=(38.6, 0.0)))
    assert cmd_of(cmds)[0] in ("dash", "turn")


def test_positioning_only_comes_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    from team.agent import POSITIONING_ENV

    forms = {"before_kick_off": Linear(0.0), "normal": Linear()}
    monkeypatch.setenv(POSITIONING_ENV, "1")
    assert Agent(forms, unum=3).positioning_only
    monkeypatch.setenv(POSITIONING_ENV, "0")
    assert not Agent(forms, unum=3).positioning_only


# ---- their kick-off -----------------------------------------------------------------------------------

@pytest.mark.parametrize("unum", range(2, 12))
def test_their_kick_off_targets_are_outside_the_centre_circle_in_our_half(unum: int) -> None:
    a = agent(unum)
    a.decide_view(view(play_mode="kick_off_r", x=-3.0, y=1.0, ball=(0.0, 0.0)))
    tx, ty = a.last_target
    assert math.hypot(tx, ty) > 9.15 and tx < 0.0


# ---- goalie -------------------------------------------------------------------------------------------

def in_catch_area(px: float, py: float, body: float, d: float, bx: float, by: float) -> bool:
    """Doc §5.4: rectangle along body + D, 0..1.2 long, |lateral| <= 0.5 (D clamped to +-90)."""
    d = max(-90.0, min(90.0, d))
    a = math.radians(body + d)
    rx, ry = bx - px, by - py
    along = rx * math.cos(a) + ry * math.sin(a)
    lateral = -rx * math.sin(a) + ry * math.cos(a)
    return 0.0 <= along <= 1.2 and abs(lateral) <= 0.5


@settings(max_examples=40, deadline=None)
@given(ang=st.floats(-180.0, 180.0), r=st.floats(0.2, 1.0), body=st.floats(-180.0, 180.0))
def test_goalie_catches_a_catchable_ball_in_its_area(ang: float, r: float, body: float) -> None:
    a = agent(1, goalie=True)
    px, py = -48.0, 2.0
    bx, by = px + r * math.cos(math.radians(ang)), py + r * math.sin(math.radians(ang))
    cmds = a.decide_view(view(x=px, y=py, body=body, ball=(bx, by), ball_vel=(-0.5, 0.0)))
    name, args = cmd_of(cmds)
    if name == "catch":
        assert in_catch_area(px, py, body, args[0], bx, by)
    else:  # only when the ball is out of the reachable rectangle (behind the goalie's shoulder line)
        rel = (ang - body + 180.0) % 360.0 - 180.0
        out_of_reach = not any(in_catch_area(px, py, body, d, bx, by) for d in (-90.0, 90.0))
        assert (abs(rel) > 90.0 and out_of_reach) or name == "kick"


def test_goalie_does_not_catch_outside_its_area_or_after_a_teammates_pass() -> None:
    a = agent(1, goalie=True)
    cmds = a.decide_view(view(x=-30.0, y=0.0, ball=(-29.5, 0.0)))
    assert cmd_of(cmds)[0] != "catch"
    b = agent(1, goalie=True)
    # a teammate at (-39.6, 0) kicks the resting ball towards the goalie (and says so); it rolls to him
    team = (mate(2, -39.6, 0.0),)
    b.decide_view(view(x=-48.0, y=0.0, ball=(-40.0, 0.0), teammates=team))
    bx, vx = -40.0, -1.3
    cmds: list[str] = []
    while bx > -47.4:
        bx += vx
        vx *= 0.94
        cmds = b.decide_view(view(x=-48.0, y=0.0, ball=(bx, 0.0), ball_vel=(vx, 0.0), teammates=team,
                                  mate_kick_time=0))  # fmt: skip
        assert cmd_of(cmds)[0] != "catch", bx
    # the same ball kicked by an opponent is caught
    c = agent(1, goalie=True)
    opp = (PlayerInfo(9, -39.6, 0.0),)
    c.decide_view(view(x=-48.0, y=0.0, ball=(-40.0, 0.0), opponents=opp))
    bx, vx = -40.0, -1.3
    names = []
    while bx > -47.4:
        bx += vx
        vx *= 0.94
        names.append(cmd_of(c.decide_view(view(x=-48.0, y=0.0, ball=(bx, 0.0), ball_vel=(vx, 0.0),
                                                opponents=opp)))[0])
    assert "catch" in names


def test_goalie_guard_point_is_on_the_ball_goal_line_and_in_front_of_the_goal() -> None:
    for ball in ((0.0, 0.0), (-30.0, 20.0), (-40.0, -10.0), (-50.0, 30.0)):
        gx, gy = gk.guard_point(ball)
        assert -52.5 < gx <= -44.5 and abs(gy) <= 8.01
        # between the goal mouth and the ball: the ball-side of the goal line, towards the ball
        assert (ball[1] - 0.0) * gy >= 0.0


def test_catch_dir_none_when_out_of_reach() -> None:
    assert gk.catch_dir(-48.0, 0.0, 0.0, (-46.0, 0.0)) is None
    assert gk.catch_dir(-48.0, 0.0, 0.0, (-47.0, 0.0)) == pytest.approx(0.0)


# ---- our restart: the nearest player goes to the ball and kicks in time ------------------------------

def step(x: float, y: float, vx: float, vy: float, body: float, cmd: str) -> tuple[float, ...]:
    """Doc §5.1 movement (type 0, effort 1): dash accel, speed cap 1.05, decay 0.4; turn / (1 + 5 v)."""
    n = cmd.strip("()").split()
    speed = math.hypot(vx, vy)
    if n[0] == "dash":
        p, d = float(n[1]), float(n[2]) if len(n) > 2 else 0.0
        a = abs(d)
        rate = 1.0 - 0.6 * a / 90.0 if a <= 90.0 else 0.4 + 0.3 * (a - 90.0) / 90.0
        acc = min(1.0, p * 0.006 * rate)
        ang = math.radians(body + d)
        vx, vy = vx + acc * math.cos(ang), vy + acc * math.sin(ang)
        s = math.hypot(vx, vy)
        if s > 1.05:
            vx, vy = vx * 1.05 / s, vy * 1.05 / s
    elif n[0] == "turn":
        body = (body + float(n[1]) / (1.0 + 5.0 * speed) + 180.0) % 360.0 - 180.0
    return x + vx, y + vy, vx * 0.4, vy * 0.4, body


@pytest.mark.parametrize("mode", ["free_kick_l", "kick_in_l", "corner_kick_l", "indirect_free_kick_l"])
def test_our_restart_nearest_player_goes_to_the_ball_and_kicks_within_the_limit(mode: str) -> None:
    a = agent(8)
    ball = (10.0, 20.0) if mode != "corner_kick_l" else (51.5, 33.0)
    x, y, vx, vy, body = ball[0] - 12.0, ball[1] - 6.0, 0.0, 0.0, 90.0
    mates = (mate(7, ball[0] - 25.0, ball[1] - 20.0), mate(9, ball[0] + 5.0, ball[1] - 25.0))
    kicked = None
    for cycle in range(100):
        cmds = a.decide_view(view(play_mode=mode, x=x, y=y, vx=vx, vy=vy, body=body, ball=ball,
                                  teammates=mates))
        name, _ = cmd_of(cmds)
        if name == "kick":
            assert math.hypot(ball[0] - x, ball[1] - y) <= KICKABLE
            kicked = cycle
            break
        x, y, vx, vy, body = step(x, y, vx, vy, body, cmds[0])
    assert kicked is not None and kicked < 80  # well before drop_ball_time (100 cycles)


def test_the_holder_looks_at_the_teammate_he_knows_least() -> None:
    """Holding the ball at his feet (opponents 8 m ahead, nothing better to do) the neck turns to the
    teammate known least that it can bring into view, not to the ball straight ahead; when every teammate is
    well known it sweeps; a kick (opponents 3 m away: a pass) keeps the eyes on the ball."""
    stale = PlayerInfo(9, -5.0, 20.0, 0.3)  # 104 deg left of a body facing +x
    fresh = PlayerInfo(7, -10.0, -5.0, 1.0)

    def opps(d: float) -> tuple[PlayerInfo, ...]:
        return tuple(PlayerInfo(u, d, y, 1.0) for u, y in ((4, -4.0), (5, 0.0), (6, 4.0)))

    a = agent(8)
    v = view(ball=(0.6, 0.0), teammates=(stale, fresh), opponents=opps(8.0))
    cmds = a.decide_view(v)
    assert a.last_action == "hold" and cmds[0] == "(turn 0)", cmds
    assert _neck_dir(v, cmds) == pytest.approx(89.9)
    a = agent(8)
    sweep = set()
    for _ in range(3):
        v = view(ball=(0.6, 0.0), teammates=(fresh,), opponents=opps(8.0), neck=0.0)
        cmds = a.decide_view(v)
        assert a.last_action == "hold", cmds
        sweep.add(round(_neck_dir(v, cmds)))
    assert sweep == {0, 90, -90}
    a = agent(8)
    v = view(ball=(0.6, 0.0), teammates=(stale, fresh), opponents=opps(3.0))
    cmds = a.decide_view(v)
    assert a.last_action == "pass" and _neck_dir(v, cmds) < 60.0, cmds


def test_a_chaser_with_time_looks_once_at_the_opponent_he_knows_least_near_his_take_point() -> None:
    """A pass rolling to us, 5+ cycles away and seen this cycle: the neck turns to the opponent known least
    within 20 m of where we take it (not to the ball), and next cycle, the ball not seen, back to the ball.
    Opponents known well, or stale ones far from the take point, get no look."""
    ball, vel = (-14.0, 0.0), (1.6, 0.0)  # rolls to us along +x
    stale = PlayerInfo(4, 6.0, -12.0, 0.3)  # behind-left of a player facing the ball
    far = PlayerInfo(5, 30.0, 25.0, 0.2)  # stale too, but 40 m from the take point
    body = 180.0

    def first(opps: tuple[PlayerInfo, ...], seen_ago: int) -> tuple[str | None, float]:
        a = agent(9)
        v = view(ball=ball, ball_vel=vel, body=body, opponents=opps, ball_seen_ago=seen_ago)
        cmds = a.decide_view(v)
        return a.last_action, _neck_dir(v, cmds)

    def bearing(px: float, py: float) -> float:
        return math.degrees(math.atan2(py, px)) % 360.0

    action, head = first((stale, far), 0)
    assert action == "chase"
    assert abs((head - bearing(6.0, -12.0) + 180.0) % 360.0 - 180.0) < 30.0  # in the narrow view cone
    ball_bearing = bearing(ball[0], ball[1])
    for opps, seen_ago in (((stale, far), 1), ((PlayerInfo(4, 6.0, -12.0, 1.0), far), 0), ((far,), 0)):
        action, head = first(opps, seen_ago)
        assert action == "chase"
        assert abs((head - ball_bearing + 180.0) % 360.0 - 180.0) < 10.0, (opps, seen_ago, head)


def test_the_holder_alternates_the_opponent_and_the_teammate_he_knows_least() -> None:
    """Holding with a stale opponent 8 m off and a stale teammate: one cycle the neck goes to the opponent,
    the next to the teammate (session 29's hold look)."""
    opp_stale = PlayerInfo(4, 4.0, -7.0, 0.3)
    mate_stale = PlayerInfo(9, -5.0, 20.0, 0.3)
    opps = (PlayerInfo(5, 8.0, 0.0, 1.0), PlayerInfo(6, 8.0, 4.0, 1.0), opp_stale)
    a = agent(8)
    heads = set()
    for _ in range(2):
        v = view(ball=(0.6, 0.0), teammates=(mate_stale,), opponents=opps)
        cmds = a.decide_view(v)
        assert a.last_action == "hold", cmds
        heads.add(round(_neck_dir(v, cmds)))
    to_opp = round(math.degrees(math.atan2(-7.0, 4.0)))
    assert len(heads) == 2 and min(abs(h - to_opp) for h in heads) <= 1 and max(heads) > 60


def test_a_ball_rolling_in_is_watched_not_the_teammates() -> None:
    """The ball 1.5 m away and rolling in (not yet kickable): the neck stays on it (session 20's "scan"
    looked away from such balls and lost the kick-off pass)."""
    stale = PlayerInfo(9, -5.0, 20.0, 0.3)
    a = agent(8)
    v = view(ball=(1.0, -1.2), ball_vel=(-0.3, 0.3), teammates=(stale,))
    cmds = a.decide_view(v)
    assert a.last_action != "hold"
    ball_dir = math.degrees(math.atan2(-1.2 + 0.3, 1.0 - 0.3))
    assert _neck_dir(v, cmds) == pytest.approx(ball_dir, abs=5.0), cmds


@pytest.mark.parametrize("mode", ["free_kick_l", "kick_in_l", "goal_kick_l"])
def test_our_restart_taker_looks_round_while_he_waits(mode: str) -> None:
    """Our taker at the ball while he waits: a normal view and the neck sweeping both sides, not the narrow
    cone on the ball at his feet (kick-ins in our half went to helios first 62 % of the time, mostly as
    clears to "nobody of ours"; session 20). He still kicks in time."""
    goalie = mode == "goal_kick_l"
    a = agent(1 if goalie else 4, goalie=goalie)
    ball = (-47.0, 9.16) if goalie else (-30.0, -34.0) if mode == "kick_in_l" else (-25.0, -10.0)
    x, y, body, neck = ball[0] - 0.5, ball[1], 0.0, 0.0
    mates = (mate(6, -10.0, 0.0), mate(9, 0.0, -20.0))
    necks, views, kicked = [], set(), None
    for cycle in range(sp.LATEST + 5):
        cmds = a.decide_view(view(play_mode=mode, x=x, y=y, body=body, neck=neck, ball=ball, teammates=mates,
                                  time=cycle))
        if cmds[0].startswith("(kick"):
            kicked = cycle
            break
        assert a.last_action == "wait", (cycle, a.last_action, cmds)
        for c in cmds[1:]:
            if c.startswith("(turn_neck"):
                neck += float(c[11:-1])
            elif c.startswith("(change_view"):
                views.add(c[13:-1])
        necks.append(neck)
        body = 0.0
    assert kicked is not None and kicked <= sp.LATEST
    assert views == {"normal"} and max(necks) >= 80.0 and min(necks) <= -80.0, (views, necks)


def test_not_the_nearest_means_no_restart_kick() -> None:
    a = agent(8)
    cmds = a.decide_view(view(play_mode="free_kick_l", x=9.5, y=20.0, ball=(10.0, 20.0),
                              teammates=(mate(7, 10.2, 20.0),)))
    assert cmd_of(cmds)[0] != "kick"


def test_the_kick_off_taker_is_fixed_by_role() -> None:
    takers = [u for u in range(2, 12) if agent(u).kick_off_taker == u]
    assert takers == [int(np.argmin(np.hypot(HOME[1:, 0], HOME[1:, 1]))) + 2]


# ---- without the ball -----------------------------------------------------------------------------------

def test_waiting_forward_is_capped_at_the_offside_line() -> None:
    a = agent(9)
    opps = (PlayerInfo(1, 50.0, 0.0, goalie=True), PlayerInfo(2, 12.0, 0.0), PlayerInfo(3, 14.0, 5.0))
    # ball at our midfield, teammate 8 has it: our ball; the formation target of 9 is -3 + 0.5*20 = 7 ...
    # ... moved to x = 30 by a large gain formation
    forms = {"before_kick_off": Linear(0.0), "normal": Linear(2.0)}
    b = Agent(forms, unum=9, positioning_only=False)
    for ag in (a, b):
        ag.decide_view(view(x=5.0, y=0.0, ball=(20.0, 0.0), teammates=(mate(8, 20.3, 0.0),), opponents=opps))
        tx, _ = ag.last_target
        line = max(sorted((o.x for o in opps), reverse=True)[1], 20.0, 0.0)  # second-last opponent / ball
        assert tx <= line - 0.5 + 1e-9, (tx, line)


def test_one_defender_marks_goal_side_of_a_dangerous_opponent() -> None:
    opp = PlayerInfo(9, -30.0, -12.0)
    ball = (-10.0, 10.0)
    marking = []
    for unum in range(2, 12):
        a = agent(unum)
        # every player at its formation target, the ball with an opponent: their ball
        hx, hy = HOME[unum - 1] + 0.5 * np.asarray(ball)
        a.decide_view(view(x=float(hx), y=float(hy), ball=ball, opponents=(opp, PlayerInfo(7, -10.5, 10.0)),
                           teammates=(mate(8, -30.0, 25.0),)))
        if a.last_action == "mark":
            marking.append((unum, a.last_target))
    assert len(marking) == 1, marking
    unum, (tx, ty) = marking[0]
    # the marker is the defender (kick-off spot behind x = -15) whose formation target is nearest the opponent
    markers = [u for u in range(2, 12) if HOME[u - 1][0] < -15.0]
    targets = {u: HOME[u - 1] + 0.5 * np.asarray(ball) for u in markers}
    assert unum == min(markers, key=lambda u: math.hypot(*(targets[u] - (opp.x, opp.y))))
    # goal-side: nearer our goal centre than the opponent, within 2 m of him
    assert math.hypot(tx + 52.5, ty) < math.hypot(opp.x + 52.5, opp.y)
    assert math.hypot(tx - opp.x, ty - opp.y) < 2.0


def test_situation_split_and_formation_names() -> None:
    assert sit.split("free_kick_l", "l") == ("free_kick", True)
    assert sit.split("goal_kick_their", "l") == ("goal_kick", False)
    assert sit.split("goal_r_2", "l") == ("goal", False)
    assert sit.split("play_on", "r") == ("play_on", None)
    assert sit.formation_situation("kick_in", True, True) == "kick_in_our"
    assert sit.formation_situation("offside", True, False) == "setplay_their"  # we offended: their free kick
    assert sit.formation_situation("goalie_catch_ball", False, False) == "setplay_their"  # their catch
    assert sit.formation_situation("goalie_catch_ball", True, True, goalie_ball=True) == "goalie_catch_our"
    assert sit.formation_situation("play_on", None, False) == "defense"
    forms = {"normal": 1, "setplay_our": 2}
    assert sit.resolve(forms, "kick_in_our") == 2 and sit.resolve(forms, "goal_kick_their") == 1


def test_view_narrows_near_the_ball() -> None:
    a = agent(7)
    cmds = a.decide_view(view(x=0.0, y=0.0, ball=(3.0, 0.0), view_width="normal"))
    assert "(change_view narrow)" in cmds
    cmds = a.decide_view(view(x=0.0, y=0.0, ball=(40.0, 0.0), view_width="narrow"))
    assert "(change_view normal)" in cmds


def test_after_our_kick_an_unseen_ball_is_where_the_kick_sent_it() -> None:
    """The world model learns of our kick only from the next sighting; until then the agent must not kick
    the (believed, stale) ball at its feet again."""
    a = agent(11)
    v = view(x=38.0, y=0.0, body=0.0, ball=(38.6, 0.0))
    first = a.decide_view(v)
    assert cmd_of(first)[0] == "kick"
    stale = v._replace(ball_seen_ago=1)  # same belief, not seen this cycle
    again = a.decide_view(stale)
    assert cmd_of(again)[0] != "kick"


@pytest.mark.parametrize("ball", [(-30.0, 0.0), (20.0, 0.0)])
def test_an_exhausted_player_still_moves(ball: tuple[float, float]) -> None:
    """At stamina below the recovery threshold (0.3 * 8000) the stamina policy allows no dash; once the
    stamina capacity is spent (v19) it never recovers, so the agent must still move (slowly), not freeze."""
    a = agent(7)
    v = view(x=-40.0, y=20.0, ball=ball, stamina=2300.0, capacity=0.0,
             teammates=(mate(9, ball[0] - 1.0, 0.0),))
    name, args = cmd_of(a.decide_view(v))
    if name == "turn":  # facing first is fine; the next cycle must move
        name, args = cmd_of(a.decide_view(v._replace(body=v.body + args[0])))
    assert name == "dash" and 0.0 < args[0] <= 45.0


def test_an_exhausted_restart_taker_still_goes_to_the_ball() -> None:
    """Stamina under the recovery threshold with capacity left (the policy allows no dash): our kick-off
    taker must still reach the ball, or the kick-off ends in drop_ball."""
    a = agent(9)  # HOME[8] = (-3, 0) is the nearest kick-off spot to the centre
    assert a.kick_off_taker == 9
    name, args = cmd_of(a.decide_view(view(play_mode="kick_off_l", x=-8.0, y=0.0, ball=(0.0, 0.0),
                                           stamina=2300.0)))
    assert name == "dash" and args[0] > 0.0


def test_a_backup_takes_the_kick_off_when_the_designated_taker_does_not() -> None:
    """The designated kick-off taker (9) stands still (e.g. no stamina left): after a while the nearest other
    field player goes to the ball and kicks before the 100-cycle limit."""
    a = agent(11)  # HOME[10] = (-5, 25)
    mates = (mate(9, -3.0, 0.0), mate(10, -5.0, -29.0), mate(6, -28.0, 0.0))
    x, y, vx, vy, body = -5.0, 25.0, 0.0, 0.0, -90.0
    kicked = None
    for cycle in range(100):
        cmds = a.decide_view(view(play_mode="kick_off_l", x=x, y=y, vx=vx, vy=vy, body=body, ball=(0.0, 0.0),
                                  teammates=mates))
        if cmd_of(cmds)[0] == "kick":
            kicked = cycle
            break
        x, y, vx, vy, body = step(x, y, vx, vy, body, cmds[0])
    assert kicked is not None and kicked < 95


# ---- stamina: never below the recovery threshold, no net loss on calm moves ---------------------------

def server_stamina(stamina: float, recovery: float, effort: float, cmd: str) -> tuple[float, float, float]:
    """Doc §5.1 stamina step (type 0, capacity to spare): dash cost P (2P backwards), then the
    recovery/effort drops at or below 0.3 * 8000 and the recovery of recovery * 45."""
    n = cmd.strip("()").split()
    if n[0] == "dash":
        p = float(n[1])
        stamina -= 2.0 * -p if p < 0 else p
    if stamina <= 2400.0:
        recovery, effort = max(0.5, recovery - 0.002), max(0.6, effort - 0.005)
    stamina = min(8000.0, stamina + recovery * 45.0)
    return stamina, recovery, effort


@pytest.mark.parametrize("ball", [(-44.0, 10.0), (-20.0, 0.0)])
def test_a_long_chase_near_our_goal_never_drains_the_recovery(ball: tuple[float, float]) -> None:
    """A chaser running 300 cycles after a ball kept out of his reach (the opponents' dribble) near our goal
    stays above the recovery threshold: recovery and effort never drop (doc §5.1)."""
    a = agent(2)
    x, y, vx, vy, body = -30.0, 0.0, 0.0, 0.0, 180.0
    stamina, recovery, effort = 3000.0, 1.0, 1.0
    for _ in range(300):
        v = view(x=x, y=y, vx=vx, vy=vy, body=body, ball=(x + (ball[0] - x) * 0.2, y + 3.0),
                 ball_vel=(0.0, 0.0), stamina=stamina, effort=effort)
        cmd = a.decide_view(v)[0]
        x, y, vx, vy, body = step(x, y, vx, vy, body, cmd)
        x, y = -30.0, 0.0  # keep him where the ball stays out of reach
        stamina, recovery, effort = server_stamina(stamina, recovery, effort, cmd)
    assert recovery == 1.0 and effort == 1.0 and stamina > 2400.0


def test_calm_moves_below_free_stamina_cost_no_more_than_the_recovery() -> None:
    """Far from the ball, below STAMINA_FREE, walking to the formation spot loses no stamina net."""
    a = agent(10)  # a forward far from a ball in our corner
    x, y, vx, vy, body = 30.0, 25.0, 0.0, 0.0, 180.0
    stamina, recovery, effort = 5000.0, 1.0, 1.0
    for _ in range(60):
        v = view(x=x, y=y, vx=vx, vy=vy, body=body, ball=(-45.0, -25.0), stamina=stamina, effort=effort,
                 teammates=(mate(2, -44.0, -24.0),))
        cmd = a.decide_view(v)[0]
        x, y, vx, vy, body = step(x, y, vx, vy, body, cmd)
        stamina, recovery, effort = server_stamina(stamina, recovery, effort, cmd)
        assert stamina >= 5000.0 - 1e-6, cmd
    assert math.hypot(x - 30.0, y - 25.0) > 5.0  # ... and he did move


def test_urgent_move_power_tapers_with_the_stamina() -> None:
    """A presser near our goal (an urgent move): full power with stamina to spare, less and less towards the
    recovery threshold, never more than the stamina above it."""
    powers = []
    for stamina in (8000.0, 5000.0, 4000.0, 3500.0, 3000.0, 2600.0, 2460.0):
        a = agent(2)
        name, args = cmd_of(a.decide_view(view(x=-46.0, y=-2.0, body=52.0, ball=(-40.0, 5.0),
                                               stamina=stamina, teammates=(mate(3, -39.0, 5.0),),
                                               opponents=(PlayerInfo(9, -40.3, 5.0),
                                                          PlayerInfo(8, -35.0, -12.0)))))
        assert name == "dash" and a.last_action != "chase", (stamina, name, a.last_action)
        powers.append(args[0])
        assert args[0] <= stamina - 2400.0
    assert powers[0] == pytest.approx(100.0) and powers[2] == pytest.approx(100.0)
    assert all(p1 >= p2 - 1e-6 for p1, p2 in itertools.pairwise(powers)), powers
    assert powers[4] < 100.0 and powers[-1] <= 60.0


def test_calm_moves_spend_at_most_their_share_of_the_dash_budget() -> None:
    """With the v19 capacity nearly spent, a calm move (far from the ball) uses at most CALM_SHARE of the
    dash power left per remaining cycle ((capacity + stamina above 2400) / cycles left), at any stamina."""
    from team.agent import CALM_MIN, CALM_SHARE

    for stamina, capacity, left in ((8000.0, 30000.0, 1500), (7000.0, 60000.0, 2000), (5000.0, 9000.0, 600)):
        a = agent(10)
        v = view(x=30.0, y=25.0, body=-134.5, ball=(-45.0, -25.0), stamina=stamina, capacity=capacity,
                 half_left=left, teammates=(mate(2, -44.0, -24.0),))
        name, args = cmd_of(a.decide_view(v))
        budget = (capacity + stamina - 2400.0) / left
        assert name == "dash" and args[0] <= max(CALM_MIN, CALM_SHARE * budget) + 1e-6, (stamina, args)


def test_a_defender_in_front_of_his_spot_runs_back_at_full_power() -> None:
    """Ball in our half, a defender (kick-off spot behind x = -15) 15 m in front of his formation spot and
    25 m from the ball: a recovery run, full power although the move is far from the ball."""
    a = agent(4)  # HOME[3] = (-36, -4)
    ball = (-10.0, 20.0)
    tx, ty = HOME[3] + 0.5 * np.asarray(ball)  # (-41, 6)
    x, y = tx + 15.0, ty
    body = math.degrees(math.atan2(ty - y, tx - x))
    name, args = cmd_of(a.decide_view(view(x=x, y=y, body=body, ball=ball, stamina=5000.0,
                                           teammates=(mate(8, -10.5, 19.5),),
                                           opponents=(PlayerInfo(9, -9.0, 20.0),))))
    assert a.last_action == "formation" and name == "dash" and args[0] == pytest.approx(100.0)


def test_guard_point_is_on_the_bisector_and_near_the_line_when_a_shot_can_come() -> None:
    """Independent geometry: the guard point sees both posts at equal angles from the ball (bisector), stays
    between the posts, 1..1.5 m in front of the goal line while the ball is within 20 m of the goal and at
    most 5 m out beyond."""
    for ball in ((-46.0, 8.0), (-40.0, 0.0), (-44.0, -12.0), (-30.0, 20.0), (0.0, 0.0), (-47.0, 3.0)):
        gx, gy = gk.guard_point(ball)
        near = math.hypot(ball[0] + 52.5, ball[1]) <= gk.NEAR_BALL_DIST
        assert -51.5 - 1e-9 <= gx <= (-51.0 if near else -47.5) + 1e-9, (ball, gx)
        assert abs(gy) <= 7.01 + 1e-9, (ball, gy)
        to_g = math.atan2(gy - ball[1], gx - ball[0])
        a_top = math.atan2(7.01 - ball[1], -52.5 - ball[0])
        a_bot = math.atan2(-7.01 - ball[1], -52.5 - ball[0])
        def gap(a: float, b: float) -> float:
            return abs((a - b + math.pi) % (2.0 * math.pi) - math.pi)
        assert abs(gap(to_g, a_top) - gap(to_g, a_bot)) < 1e-6, ball


def _stopped_share(points: list[tuple[float, float]], balls: list[tuple[float, float]], late: int,
                   turned: bool = False) -> float:
    """Share of shots (2.4 and 3.0 m/cycle, every 0.5 m across the mouth) the goalie at rest at points[i],
    facing balls[i] (``turned``: in his guard_body direction), stops by block_dash when he sees the shot
    ``late`` cycles after the kick."""
    ok = n = 0
    for (gx, gy), (bx, by) in zip(points, balls, strict=True):
        body = math.degrees(math.atan2(by - gy, bx - gx))
        if turned:
            body = gk.guard_body(gx, gy, body, (bx, by))
        for speed in (2.4, 3.0):
            for k in range(-13, 14):
                dx, dy = -52.5 - bx, 0.5 * k - by
                d = math.hypot(dx, dy)
                path = gk.shot_path((bx, by), (speed * dx / d, speed * dy / d))
                if not path:
                    continue
                n += 1
                ok += len(path) > late and gk.block_dash(gx, gy, 0.0, 0.0, body, path[late:]) is not None
    return ok / n


def test_guard_points_stop_more_shots_than_standing_further_out() -> None:
    """Shots from in and around our box (detected 0, 1 or 2 cycles late): the goalie at his guard points
    stops clearly more when he sees them late (0.77 and 0.63 of them against 0.74-0.61 and 0.55-0.43), and at
    most 5 % fewer when he sees them at once, than on the same bisectors 3, 4 or 5 m out."""
    balls = [(x, y) for x in (-46.0, -43.0, -40.0, -37.0, -34.0) for y in (-12.0, -6.0, 0.0, 6.0, 12.0)]

    def out(ball: tuple[float, float], depth: float) -> tuple[float, float]:
        a_top = math.atan2(7.01 - ball[1], -52.5 - ball[0])
        a_bot = math.atan2(-7.01 - ball[1], -52.5 - ball[0])
        mid = 0.5 * (a_top + a_bot)
        t = (ball[0] + 52.5 - depth) / -math.cos(mid)
        return (ball[0] + t * math.cos(mid), ball[1] + t * math.sin(mid))

    guard = [gk.guard_point(b) for b in balls]
    for late, lead in ((0, -0.05), (1, 0.03), (2, 0.08)):
        mine = _stopped_share(guard, balls, late)
        for depth in (3.0, 4.0, 5.0):
            other = _stopped_share([out(b, depth) for b in balls], balls, late)
            assert mine >= other + lead, (late, depth, mine, other)


def test_guard_body_points_towards_the_far_post_and_stops_more_shots_than_facing_the_ball() -> None:
    def off(x: float, y: float, body: float, ball: tuple[float, float]) -> float:
        to_ball = math.degrees(math.atan2(ball[1] - y, ball[0] - x))
        return (gk.guard_body(x, y, body, ball) - to_ball + 180.0) % 360.0 - 180.0

    assert off(-51.0, 3.0, 0.0, (-40.0, 10.0)) == pytest.approx(-75.0)  # ball at +y: body turned to -y
    assert off(-51.0, -3.0, 0.0, (-40.0, -10.0)) == pytest.approx(75.0)
    assert off(-51.0, 0.0, 80.0, (-40.0, 1.0)) == pytest.approx(75.0)  # near the centre line: keeps his side
    assert off(-51.0, 0.0, -80.0, (-40.0, 1.0)) == pytest.approx(-75.0)
    balls = [(x, y) for x in (-46.0, -42.0, -38.0, -34.0) for y in (-12.0, -6.0, 6.0, 12.0)]
    guard = [gk.guard_point(b) for b in balls]
    for late in (0, 1, 2):
        assert _stopped_share(guard, balls, late, turned=True) >= _stopped_share(guard, balls, late) + 0.02


def test_goalie_gets_to_a_shot_on_target_before_it_crosses_the_line() -> None:
    """A 2.7 m/cycle shot from 8 m beside the goal at the far half of the goal: the goalie at the near side
    (who cannot win the race to an interception inside his area) reaches the ball's path and catches it
    before it crosses the goal line (doc §5.1 movement, noise-free ball)."""
    ball = (-44.0, 8.0)
    d = math.hypot(-52.5 - ball[0], -4.0 - ball[1])
    vel = (2.7 * (-52.5 - ball[0]) / d, 2.7 * (-4.0 - ball[1]) / d)
    assert gk.shot_path(ball, vel) is not None  # on target
    a = agent(1, goalie=True)
    x, y, vx, vy, body = -51.0, 3.0, 0.0, 0.0, 0.0
    bx, by, bvx, bvy = *ball, *vel
    caught = False
    while bx > -52.5 and not caught:
        cmds = a.decide_view(view(x=x, y=y, vx=vx, vy=vy, body=body, ball=(bx, by), ball_vel=(bvx, bvy),
                                  opponents=(PlayerInfo(9, -43.0, 8.0),)))
        caught = cmd_of(cmds)[0] == "catch" and math.hypot(bx - x, by - y) <= gk.CATCH_LEN
        x, y, vx, vy, body = step(x, y, vx, vy, body, cmds[0])
        bx, by, bvx, bvy = bx + bvx, by + bvy, bvx * 0.94, bvy * 0.94
    assert caught
    assert gk.shot_path((-40.0, 6.0), (-2.6, 1.5)) is None  # wide of the post
    assert gk.shot_path((-40.0, 6.0), (0.5, 0.0)) is None  # going away


def test_only_goal_side_players_press_their_ball() -> None:
    """Their dribbler at (-22, 2) in our half: a field player of ours level with or in front of the ball does
    not step up to press (he would be dribbled past), a goal-side one nearby does."""
    ball = (-22.0, 2.0)
    opps = (PlayerInfo(9, -21.6, 2.0), PlayerInfo(10, -10.0, 15.0))
    chaser = mate(6, -21.0, 1.0)  # nearest, in front of the ball: races for it (not tested here)
    ahead, behind = agent(2), agent(3)
    ahead.decide_view(view(x=-19.0, y=0.0, ball=ball, opponents=opps, teammates=(chaser,)))
    behind.decide_view(view(x=-27.0, y=4.0, ball=ball, opponents=opps, teammates=(chaser,)))
    assert ahead.last_action not in ("press", "head_off")
    assert behind.last_action in ("press", "head_off")  # heading him off is pressing from goal-side too
    px, _ = behind.last_target
    assert px < ball[0]  # the press point is goal-side of the ball


def test_a_player_off_the_pitch_does_not_stop_within_the_loose_radius() -> None:
    """Ball 18 m away (our mate on it), his spot (-18, -33.5) 1.2 m away: inside the pitch that is within the
    loose arrive radius (0.7 m + 1 m per 12 m of ball distance) and he faces the ball; standing 0.5 m beyond
    the touchline he moves to it."""
    ball = (0.0, -28.0)
    mates = (mate(9, 0.4, -28.0),)
    inside, outside = agent(7), agent(7)
    name, args = cmd_of(inside.decide_view(view(x=-18.0, y=-32.3, body=90.0, ball=ball, teammates=mates)))
    to_ball = math.degrees(math.atan2(ball[1] + 32.3, ball[0] + 18.0)) - 90.0
    assert inside.last_target == pytest.approx((-18.0, -33.5))
    assert name == "turn" and args[0] == pytest.approx(to_ball, abs=0.1)  # arrived: faces the ball
    name, _ = cmd_of(outside.decide_view(view(x=-18.0, y=-34.5, body=90.0, ball=ball, teammates=mates)))
    assert outside.last_target == pytest.approx((-18.0, -33.5))
    assert name == "dash"  # facing his spot: runs to it


def test_a_goal_side_defender_heads_the_dribbler_off_on_his_way_to_goal() -> None:
    """Their man on the ball at (-20, 0), one of ours 15 m goal-side, another 4 m behind and beside him: the
    goal-side one runs to a point between the dribbler and our goal (where he meets him), not to the ball."""
    ball = (-19.6, 0.0)
    opps = (PlayerInfo(9, -20.0, 0.0), PlayerInfo(10, 0.0, 15.0))
    a = agent(4)
    a.decide_view(view(x=-35.0, y=0.0, body=0.0, ball=ball, ball_vel=(-0.3, 0.0), opponents=opps,
                       teammates=(mate(6, -17.0, 4.0),)))
    assert a.last_action == "head_off"
    tx, ty = a.last_target
    assert -35.0 < tx < ball[0] - 2.0 and abs(ty) < 1.0
    # the same picture from behind: he is not the one heading him off
    b = agent(6)
    b.decide_view(view(x=-17.0, y=4.0, body=180.0, ball=ball, ball_vel=(-0.3, 0.0), opponents=opps,
                       teammates=(mate(4, -35.0, 0.0),)))
    assert b.last_action != "head_off"


def test_at_our_byline_goal_side_means_nearer_our_goal_centre() -> None:
    """helios dribbled along our goal line and cut inside: their dribbler at (-50, -18) cannot have anybody
    nearer our goal line, so the one of ours between him and the goal (nearer its centre) presses, one
    further from the goal than the ball does not."""
    ball = (-50.0, -18.0)
    opps = (PlayerInfo(9, -50.4, -18.0), PlayerInfo(10, -30.0, 5.0))
    chaser = mate(6, -49.0, -19.5)
    inside, outside = agent(2), agent(3)
    inside.decide_view(view(x=-47.0, y=-12.0, ball=ball, opponents=opps, teammates=(chaser,)))
    outside.decide_view(view(x=-43.0, y=-24.0, ball=ball, opponents=opps, teammates=(chaser,)))
    assert inside.last_action == "press"
    tx, ty = inside.last_target
    assert math.hypot(tx + 52.5, ty) < math.hypot(ball[0] + 52.5, ball[1])  # between the ball and the goal
    assert outside.last_action != "press"


def test_midfielders_mark_too_when_the_ball_is_deep_in_our_half() -> None:
    """A formation whose roles name unum 9 a midfielder: with the ball behind DEEP_MARK_X he marks the man
    that the defenders (kick-off spot behind -15) leave free; with the ball further up he keeps formation."""
    from formations import Role

    class WithRoles(Linear):
        roles = tuple(Role(u, "r", "MF" if u == 9 else "DF" if u < 9 else "FW", "C", 0) for u in range(1, 12))

    def run(ball: tuple[float, float]) -> list[int]:
        # eight dangerous opponents round our box (more than the seven defenders), one on the ball, two more
        # in front of the box
        opps = tuple(PlayerInfo(20 + i, -44.0 + 2.0 * (i % 4), -12.0 + 8.0 * (i // 4) + (i % 4))
                     for i in range(8))
        opps += (PlayerInfo(9, ball[0] + 0.5, ball[1]), PlayerInfo(10, -28.0, 12.0),
                 PlayerInfo(11, -20.0, -6.0))
        marking = []
        for unum in range(2, 12):
            forms = {"before_kick_off": WithRoles(0.0), "normal": WithRoles()}
            a = Agent(forms, unum=unum, positioning_only=False)
            hx, hy = HOME[unum - 1] + 0.5 * np.asarray(ball)
            mates = tuple(mate(u, *(HOME[u - 1] + 0.5 * np.asarray(ball))) for u in range(1, 12) if u != unum)
            a.decide_view(view(x=float(hx), y=float(hy), ball=ball, opponents=opps, teammates=mates))
            if a.last_action == "mark":
                marking.append(unum)
        return marking

    deep = run((-30.0, 0.0))
    assert 9 in deep and all(u <= 9 for u in deep), deep  # (forwards 10, 11 never mark)
    assert 9 not in run((-15.0, 0.0))


def test_the_opponent_on_the_ball_is_left_to_the_chaser_and_the_man_in_the_box_is_marked() -> None:
    # helios' pattern: the ball on our goal line out wide, the cut-back receiver free near the penalty spot
    holder, runner = PlayerInfo(9, -50.5, 20.0), PlayerInfo(10, -42.0, 3.0)
    ball = (-50.0, 19.5)
    targets = [tuple(HOME[r] + 0.5 * np.asarray(ball)) for r in range(11)]
    markers = [r for r in range(1, 11) if HOME[r][0] < -15.0]
    marks = nb.assign_marks(targets, markers, (holder, runner), ball)
    assert len(marks) == 1
    ((_row, (tx, ty)),) = marks.items()
    assert math.hypot(tx - runner.x, ty - runner.y) < 2.0  # goal-side of the runner, not out at the ball
    assert math.hypot(tx + 52.5, ty) < math.hypot(runner.x + 52.5, runner.y)
    # an opponent 2 m or more off the ball is no holder: then he is the most dangerous and is marked
    far = PlayerInfo(9, -47.0, 17.0)
    marks = nb.assign_marks(targets, markers, (far, runner), ball)
    assert any(math.hypot(tx - far.x, ty - far.y) < 2.0 for tx, ty in marks.values())


def test_the_chaser_tackles_a_dribbler_in_reach_in_front_of_him() -> None:
    # the only one of ours near: he is the chaser; the ball 1.15 m ahead (out of kick reach) at an opponent's
    # feet. Doc §5.5: fail = (1.15 / 2)^6 = 0.04, so the tackle is nearly sure; chasing would hand helios
    # another cycle to dribble on
    a = agent(4)
    v = view(x=-30.0, y=0.0, body=0.0, ball=(-28.85, 0.0), opponents=(PlayerInfo(9, -28.3, 0.1),))
    name, args = cmd_of(a.decide_view(v))
    assert a.last_action == "tackle" and name == "tackle"
    assert abs(args[0]) <= 90.0  # pushed forwards, away from our goal
    # the same ball loose (no opponent near it) is chased, not tackled
    a = agent(4)
    a.decide_view(view(x=-30.0, y=0.0, body=0.0, ball=(-28.85, 0.0), opponents=(PlayerInfo(9, -20.0, 0.0),)))
    assert a.last_action == "chase"


def _in_catch_rect(px: float, py: float, body: float, d: float, bx: float, by: float, safety: float) -> bool:
    a = math.radians(body + d)
    rx, ry = bx - px, by - py
    along = rx * math.cos(a) + ry * math.sin(a)
    lateral = -rx * math.sin(a) + ry * math.cos(a)
    return safety - 1e-9 <= along <= 1.2 - safety + 1e-9 and abs(lateral) <= 0.5 - safety + 1e-9


@settings(max_examples=300, deadline=None)
@given(r=st.floats(0.0, 1.6), ang=st.floats(-180.0, 180.0), body=st.floats(-180.0, 180.0))
def test_catch_dir_finds_a_catch_exactly_when_one_exists(r: float, ang: float, body: float) -> None:
    """Oracle: a 0.25-degree grid of catch directions in [-90, 90] against the doc's rectangle (shrunk by the
    safety margin)."""
    bx, by = r * math.cos(math.radians(ang)), r * math.sin(math.radians(ang))
    d = gk.catch_dir(0.0, 0.0, body, (bx, by))
    s = gk.CATCH_SAFETY
    exists = any(_in_catch_rect(0.0, 0.0, body, k / 4.0, bx, by, s) for k in range(-360, 361))
    if d is not None:
        assert -90.0 <= d <= 90.0 and _in_catch_rect(0.0, 0.0, body, d, bx, by, s)
    else:
        # only the grid's resolution may find a catch that the exact solution misses, right at the edge
        assert not exists or not any(_in_catch_rect(0.0, 0.0, body, k / 4.0, bx, by, s - 0.01)
                                     for k in range(-360, 361))


def _move(px: float, py: float, pvx: float, pvy: float, body: float, name: str,
          args: list[float]) -> tuple[float, float, float, float, float]:
    """One cycle of a player by the doc's formulas: turn / (1 + 5 |v|); dash a = power * 0.006 * rate(dir)
    (1 ahead, 0.4 side, 0.7 back, linear between); v += a; pos += v; v *= 0.4."""
    if name == "turn":
        body += args[0] / (1.0 + 5.0 * math.hypot(pvx, pvy))
    elif name == "dash":
        power, th = args
        off = abs((th + 180.0) % 360.0 - 180.0)
        rate = 0.4 + 0.6 * (1.0 - off / 90.0) if off <= 90.0 else 0.7 - 0.3 * (1.0 - (off - 90.0) / 90.0)
        acc = power * 0.006 * rate
        pvx += acc * math.cos(math.radians(body + th))
        pvy += acc * math.sin(math.radians(body + th))
    px, py = px + pvx, py + pvy
    return px, py, pvx * 0.4, pvy * 0.4, body


# (body, aim): every direction the goalie may face; left out are the three where the shot runs behind his
# back (body 45/90 with aim -3.5, body -60 with aim 3.5), which no dash or turn-and-dash stops in 3 cycles
SHOTS = [(b, a) for b in (0.0, 45.0, -60.0, 90.0, 135.0) for a in (-3.5, 2.5, 3.5)
         if (b, a) not in ((45.0, -3.5), (90.0, -3.5), (-60.0, 3.5))]


@pytest.mark.parametrize(("body", "aim"), SHOTS)
def test_goalie_dashes_into_a_close_shot_and_catches_it(body: float, aim: float) -> None:
    """Closed loop with the doc's physics (dash: v += a(dir); pos += v; v *= 0.4; turn / (1 + 5 |v|); ball:
    pos += v, v *= 0.94; catch rectangle 1.2 x 1.0): a shot from 10.5 m passing 1-2 m beside the goalie is
    caught or kicked away (the previous goalie let the one at body 135, aim 3.5 in)."""
    a = agent(1, goalie=True)
    px, py, pvx, pvy = -48.0, 0.0, 0.0, 0.0
    bx, by = -42.0, 0.0
    dx, dy = -52.5 - bx, aim - by
    d = math.hypot(dx, dy)
    bvx, bvy = 2.7 * dx / d, 2.7 * dy / d
    for _ in range(6):
        cmds = a.decide_view(view(x=px, y=py, vx=pvx, vy=pvy, body=body, ball=(bx, by), ball_vel=(bvx, bvy),
                                  opponents=(PlayerInfo(9, -41.0, 0.0),)))
        name, args = cmd_of(cmds)
        if name == "catch":
            assert _in_catch_rect(px, py, body, args[0], bx, by, 0.0)
            return
        if name == "kick":  # behind him, but in reach: kicked away
            assert math.hypot(bx - px, by - py) <= 0.3 + 0.085 + 0.7
            return
        assert name in ("dash", "turn"), cmds
        px, py, pvx, pvy, body = _move(px, py, pvx, pvy, body, name, args)
        bx, by = bx + bvx, by + bvy
        bvx, bvy = bvx * 0.94, bvy * 0.94
        assert bx > -52.5, "the shot went in"
    raise AssertionError("no catch")


def test_goalie_follows_a_crossing_ball_in_his_guard_body_direction() -> None:
    """Closed loop, doc physics (dash with the v19 direction rates, turn / (1 + 5 |v|), decay 0.4): the ball
    rolls across in front of our box; the goalie keeps near his guard point and his body 30-120 degrees off
    the ball (he waits 75 degrees off it), so that the ball never leaves the reach of his neck (90) and narrow
    view (30)."""
    a = agent(1, goalie=True)
    bx, by, bvy = -38.0, -14.0, 1.0
    px, py = gk.guard_point((bx, by))
    pvx = pvy = 0.0
    body = math.degrees(math.atan2(by - py, bx - px)) + 75.0  # the ball at y < 0: the far post is at +y
    worst_face = worst_gap = worst_ball = 0.0
    for cycle in range(40):
        cmds = a.decide_view(view(x=px, y=py, vx=pvx, vy=pvy, body=body, ball=(bx, by), ball_vel=(0.0, bvy),
                                  opponents=(PlayerInfo(9, bx + 1.0, by),)))
        name, args = cmd_of(cmds)
        px, py, pvx, pvy, body = _move(px, py, pvx, pvy, body, name, args)
        by += bvy
        if cycle >= 3:
            to_ball = math.degrees(math.atan2(by - py, bx - px))
            rel = abs((to_ball - body + 180.0) % 360.0 - 180.0)
            face = abs(rel - 75.0)
            worst_ball = max(worst_ball, rel)
            gx, gy = gk.guard_point((bx, by))
            worst_face = max(worst_face, face)
            worst_gap = max(worst_gap, math.hypot(gx - px, gy - py))
    assert worst_face < 45.0 and worst_ball < 120.0
    assert worst_gap < 1.5


def _neck_dir(v: View, cmds: list[str]) -> float:
    """Absolute head direction after the commands: body + its turn (doc: moment / (1 + 5 |v|)) + neck."""
    body, neck = v.body, v.neck
    for c in cmds:
        if c.startswith("(turn "):
            body += float(c[6:-1]) / (1.0 + 5.0 * math.hypot(v.vx, v.vy))
        elif c.startswith("(turn_neck "):
            neck += float(c[11:-1])
    return body + neck


def test_a_marker_watches_both_the_ball_and_his_man() -> None:
    opp = PlayerInfo(9, -30.0, -12.0)
    ball = (-10.0, 10.0)
    for unum in range(2, 12):
        hx, hy = HOME[unum - 1] + 0.5 * np.asarray(ball)
        v = view(x=float(hx), y=float(hy), ball=ball, opponents=(opp, PlayerInfo(7, -10.5, 10.0)),
                 teammates=(mate(8, -30.0, 25.0),))
        a = agent(unum)
        a.decide_view(v)
        if a.last_action == "mark":
            break
    else:
        raise AssertionError("nobody marks")
    v = v._replace(body=100.0)  # facing between the ball (62 degrees) and his man (157 degrees)
    to_ball = math.degrees(math.atan2(ball[1] - v.y, ball[0] - v.x))
    to_man = math.degrees(math.atan2(opp.y - v.y, opp.x - v.x))
    # far apart (more than the 60 degree narrow cone): one look at each, in turn
    looks = []
    for _ in range(2):
        cmds = a.decide_view(v)
        assert a.last_action == "mark"
        looks.append(_neck_dir(v, cmds))
    def gap(a: float, b: float) -> float:
        return abs((a - b + 180.0) % 360.0 - 180.0)

    assert gap(to_ball, to_man) > 60.0  # the case meant: farther apart than the narrow cone
    assert min(gap(h, to_ball) for h in looks) < 25.0 and min(gap(h, to_man) for h in looks) < 25.0, looks
    # with the ball near (within 8 m) he only watches the ball
    near_ball = (v.x + 5.0, v.y + 2.0)
    v2 = v._replace(ball=near_ball)
    heads = [_neck_dir(v2, a.decide_view(v2)) for _ in range(2)]
    to_near = math.degrees(math.atan2(near_ball[1] - v.y, near_ball[0] - v.x))
    assert all(gap(h, to_near) < 25.0 for h in heads), (a.last_action, heads, to_near)


def test_our_free_kick_in_our_box_is_the_goalies_and_he_moves_to_the_free_side_first() -> None:
    """The server says goalie_catch_ball and free_kick in one cycle, so only free_kick_l may be heard: the
    goalie (ball at his feet on the goal line) moves once to the side of our box with fewer opponents
    (KICK_SPOT, inside the area), then waits like any taker; a defender next to the ball does not take it."""
    ball = (-51.3, -5.0)
    opps = (PlayerInfo(9, -40.0, 12.0), PlayerInfo(10, -35.0, 16.0), PlayerInfo(11, -30.0, -25.0))
    g = agent(1, goalie=True)
    v = view(play_mode="free_kick_l", x=-51.6, y=-5.3, ball=ball, opponents=opps)
    name, args = cmd_of(g.decide_view(v))
    assert name == "move" and args == [pytest.approx(gk.KICK_SPOT[0]), pytest.approx(-gk.KICK_SPOT[1])]
    assert gk.in_our_area(args[0], args[1], margin=2.0)
    # there (the belief has caught up) he does not move again: he waits for his teammates
    v2 = view(play_mode="free_kick_l", x=args[0], y=args[1], ball=(args[0] + 0.5, args[1]), opponents=opps)
    name2, _ = cmd_of(g.decide_view(v2))
    assert name2 != "move" and g.last_action == "wait"
    d = agent(5)
    d.decide_view(view(play_mode="free_kick_l", x=-50.5, y=-4.0, ball=ball, opponents=opps,
                       teammates=(mate(1, -51.6, -5.3, goalie=True),)))
    assert d.last_action not in ("to_ball", "wait", "kick")


def _line_scene() -> tuple[dict, tuple[PlayerInfo, ...], PlayerInfo]:
    """Formations whose roles make 10 and 11 forwards (FW), their back line of four at x = 20 and our man 7
    with the ball at (0, 0) at his feet: the setting of the forwards' run to the offside line."""
    from formations import Role

    class WithRoles(Linear):
        roles = tuple(Role(u, "r", "FW" if u >= 10 else "MF" if u >= 6 else "DF", "C", 0)
                      for u in range(1, 12))

    forms = {"before_kick_off": WithRoles(0.0), "normal": WithRoles()}
    back = tuple(PlayerInfo(2 + i, 20.0, -15.0 + 10.0 * i) for i in range(4))
    return forms, back, mate(7, -0.5, 0.0)


def test_forwards_wait_on_the_offside_line_when_we_have_the_ball() -> None:
    """Our ball in midfield (a teammate has it at his feet), their back line at x = 20: a forward of the
    formation (FW role) waits 1.5 m behind the offside line rather than at his formation target (-3 + 0);
    a midfielder keeps his formation target; with their ball the forward keeps his too."""
    forms, back, holder = _line_scene()
    ball = (0.0, 0.0)
    fw = Agent(forms, unum=10, positioning_only=False)
    fw.decide_view(view(x=-5.0, y=-25.0, ball=ball, opponents=back, teammates=(holder,)))
    assert fw.last_action == "line" and fw.last_target[0] == pytest.approx(20.0 - 1.5)
    mf = Agent(forms, unum=8, positioning_only=False)
    mf.decide_view(view(x=-18.0, y=20.0, ball=ball, opponents=back, teammates=(holder,)))
    assert mf.last_action != "line" and mf.last_target[0] < 0.0
    theirs = Agent(forms, unum=10, positioning_only=False)
    theirs.decide_view(view(x=-5.0, y=-25.0, ball=ball, opponents=(*back, PlayerInfo(9, 0.4, 0.0))))
    assert theirs.last_action != "line"


def test_a_tie_for_the_ball_keeps_the_last_clear_verdict() -> None:
    """held_ball: ours when we get there first, theirs only when they get there LOSE_LEAD cycles sooner; in
    between (ties, one cycle behind) the last verdict stands, whichever it was, while the bare race flips."""
    seq = [nb.Race(0, 5, 3, 7), nb.Race(4, 3, 3, 7), nb.Race(9, 3, 2, 7), nb.Race(9, 2, 2, 7),
           nb.Race(9, 3, 3 - nb.LOSE_LEAD, 7), nb.Race(9, 3, 3, 7), nb.Race(9, 1, 2, 7)]
    held, got = False, []
    for r in seq:
        held = nb.held_ball(r, held)
        got.append(held)
    assert got == [True, True, True, True, False, False, True]
    assert [r.our_ball for r in seq] == [True, False, False, False, False, False, True]


def test_a_forward_stays_on_the_line_while_an_opponent_only_draws_level_with_our_dribbler() -> None:
    """Our man has the ball (the forward goes up to the line), then an opponent arrives as near it as he is:
    the bare race calls a tie theirs, but the forward keeps waiting on the line (self-play: our forwards
    went up only in 5-cycle bursts and stood 7-10 m behind their back line). Only when the opponent is
    clearly first does he leave it; a fresh forward seeing the tie does not go up."""
    forms, back, holder = _line_scene()
    ball = (0.0, 0.0)
    level = PlayerInfo(9, 0.5, 0.0)
    fw = Agent(forms, unum=10, positioning_only=False)
    fw.decide_view(view(x=-5.0, y=-25.0, ball=ball, opponents=back, teammates=(holder,)))
    assert fw.last_action == "line"
    v_tie = view(x=-5.0, y=-25.0, ball=ball, opponents=(*back, level), teammates=(holder,), time=1)
    fw.decide_view(v_tie)
    assert fw.last_action == "line" and fw.last_target[0] == pytest.approx(20.0 - 1.5)
    fresh = Agent(forms, unum=10, positioning_only=False)
    fresh.decide_view(v_tie)
    assert fresh.last_action != "line"
    far = mate(7, -12.0, 0.0)  # the opponent has it at his feet, our nearest man 12 m away
    fw.decide_view(view(x=-5.0, y=-25.0, ball=ball, opponents=(*back, PlayerInfo(9, 0.3, 0.0)),
                        teammates=(far,), time=2))
    assert fw.last_action != "line"


@pytest.mark.parametrize(("mode", "ours"), [("free_kick_l", True), ("free_kick_r", False),
                                             ("foul_charge_r", True), ("foul_charge_l", False),
                                             ("goalie_catch_ball_l", True), ("goalie_catch_ball_r", False)])
def test_a_restart_says_whose_ball_it_is_when_play_resumes(mode: str, ours: bool) -> None:
    """After our restart (our free kick, their foul, our goalie's catch) a forward meeting a tie for the ball
    in play_on keeps to the line, after theirs he does not: the held verdict starts from the restart."""
    forms, back, holder = _line_scene()
    ball = (0.0, 0.0)
    fw = Agent(forms, unum=10, positioning_only=False)
    fw.decide_view(view(play_mode=mode, x=-5.0, y=-25.0, ball=ball, opponents=back, teammates=(holder,)))
    tie = (*back, PlayerInfo(9, 0.5, 0.0))
    fw.decide_view(view(x=-5.0, y=-25.0, ball=ball, opponents=tie, teammates=(holder,), time=1))
    assert (fw.last_action == "line") == ours, (mode, fw.last_action)


def test_goalie_with_the_ball_at_his_feet_plays_it_away_at_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """A back pass he may not catch, at his feet in our box with an opponent 8 m away: the goalie kicks it
    away (a pass or a clear: the ball leaves at >= 1 m/cycle by the doc §5.3 kick model), while a field
    player in the same spot may hold or dribble. The goalie's holds and dribbles there came before 9 goals
    in 20 halves against helios."""
    team = (mate(2, -38.0, -15.0), mate(3, -36.0, 12.0), mate(6, -30.0, 0.0))
    opps = (PlayerInfo(9, -40.0, 3.0), PlayerInfo(10, -35.0, -5.0))
    for body in (0.0, 90.0, 180.0, -60.0):
        a = agent(1, goalie=True)
        a._kicks.kicked("ours", 0)  # the server would call a catch a back pass now
        a._kicks.kicked("ours", 1)
        v = view(x=-48.0, y=2.0, body=body, ball=(-47.5, 2.3), teammates=team, opponents=opps, time=20)
        name, args = cmd_of(a.decide_view(v))
        assert name == "kick" and a.last_action in ("pass", "clear", "through"), (body, name, a.last_action)
        vx, vy = kick_result(-48.0, 2.0, body, -47.5, 2.3, args[0], args[1])
        assert math.hypot(vx, vy) >= 1.0, (body, args)
    kinds = set()
    from team.tactics import decide as dm
    monkeypatch.setattr(dm, "LOOKAHEAD", 0)  # (with the lookahead a field player passes here too)
    for body in (0.0, 90.0, 180.0, -60.0):
        b = agent(4)
        b.decide_view(view(x=-48.0, y=2.0, body=body, ball=(-47.5, 2.3), teammates=team, opponents=opps))
        kinds.add(b.last_action)
    assert kinds & {"hold", "dribble"}, kinds  # the control: the rule is the goalie's


def test_no_tackle_through_a_dribbler_in_our_area() -> None:
    """rcssserver calls a charge (half the time) when the dribbler stands between the tackler and the ball;
    in our penalty area that is an indirect free kick in front of our goal (9 in 20 helios halves; helios
    scored after 7 of its 10 indirect free kicks there). There the defender does not tackle; at midfield
    the same tackle is taken."""
    for x0, tackles in ((-45.0, False), (-10.0, True)):
        a = agent(4)
        v = view(x=x0, y=0.0, body=0.0, ball=(x0 + 1.1, 0.0), opponents=(PlayerInfo(9, x0 + 0.4, 0.1),))
        name, _ = cmd_of(a.decide_view(v))
        assert (a.last_action == "tackle") is tackles, (x0, a.last_action, name)


def _goal_kick_cycles(mates: tuple[PlayerInfo, ...], opps: tuple[PlayerInfo, ...]) -> int | None:
    """Cycle of the goalie's goal kick (ball at the goal-area corner at his feet), None within 100."""
    g = agent(1, goalie=True)
    for cycle in range(100):
        v = view(play_mode="goal_kick_l", time=cycle, x=-47.5, y=9.0, body=0.0, ball=(-47.0, 9.0),
                 teammates=mates, opponents=opps)
        if cmd_of(g.decide_view(v))[0] == "kick":
            return cycle
    return None


def test_the_goal_kick_waits_for_a_free_receiver_but_not_too_long() -> None:
    """Every receiver with an opponent at his shoulder: the goalie waits past WAIT for someone to get free,
    and kicks by PATIENCE; with nobody of theirs near he kicks as soon as WAIT is over."""
    mates = (mate(2, -31.0, -1.0), mate(3, -31.0, 7.0), mate(5, -28.0, 15.0), mate(6, -24.0, 3.0))
    marked = tuple(PlayerInfo(9 + i, m.x + 0.8, m.y + 0.3) for i, m in enumerate(mates))
    pressers = (PlayerInfo(2, -34.0, 14.0), PlayerInfo(3, -35.0, 2.0))
    kicked = _goal_kick_cycles(mates, marked + pressers)
    assert kicked is not None and sp.WAIT["goal_kick"] + 2 < kicked <= sp.PATIENCE + 1, kicked
    free = _goal_kick_cycles(mates, ())
    assert free is not None and free <= sp.WAIT["goal_kick"] + 1, free


@pytest.mark.parametrize(("unum", "dx", "full"), [
    (4, -5.0, False),  # a defender 5 m behind his spot, ball in our half 10 m away: walks up (calm)
    (4, 5.0, True),    # 5 m in front of it: a recovery run, full power
])
def test_forward_formation_moves_in_our_half_are_calm(unum: int, dx: float, full: bool) -> None:
    """Defenders and midfielders spent a fifth of their above-recovery dash power running forward near the
    ball in our half (helios halves, session 8) and sat below 4000 stamina when they had to run back."""
    forms = {"before_kick_off": Linear(0.0), "normal": Linear(0.0)}
    a = Agent(forms, unum=unum, positioning_only=False)
    hx, hy = HOME[unum - 1]
    ball = (-30.0, 5.0)
    x = hx + dx
    body = 0.0 if dx < 0 else 180.0
    name, args = cmd_of(a.decide_view(view(x=x, y=hy, body=body, ball=ball, stamina=7000.0, capacity=1e5,
                                           half_left=2500,
                                           teammates=(mate(7, ball[0] - 0.3, ball[1]),))))
    assert a.last_action == "formation" and name == "dash", (a.last_action, name)
    assert (args[0] == pytest.approx(100.0)) is full, args


def test_patience_only_for_goal_kicks_and_free_kicks_in_our_half() -> None:
    """A kick-in taker stands outside the pitch while he waits; kick-offs have their own timing."""
    assert sp.patient("goal_kick", -47.0, 20) and sp.patient("free_kick", -20.0, 49)
    assert not sp.patient("free_kick", 10.0, 20)  # their half
    assert not sp.patient("kick_in", -20.0, 20) and not sp.patient("kick_off", -0.1, 20)
    assert not sp.patient("goal_kick", -47.0, sp.PATIENCE)


# ---- their set plays: keep out of the cleared circle, and walk round it -----------------------------------


@settings(max_examples=200, deadline=None)
@given(bx=st.floats(-52.5, 52.5), by=st.floats(-34.0, 34.0), tx=st.floats(-52.0, 52.0),
       ty=st.floats(-33.5, 33.5))
@example(bx=-48.1, by=-34.0, tx=-50.0, ty=-33.0)  # by our corner flag: pushed out over the goal line before
def test_their_set_play_target_is_outside_the_circle_and_on_the_pitch(bx, by, tx, ty) -> None:
    """keep_clear: at least CLEARANCE from the ball (the server clears 9.15 m) and within the lines, also in a
    corner, where the circle leaves the pitch (clamping the circle's point back in put it inside again)."""
    x, y = sp.keep_clear(tx, ty, (bx, by), "kick_in")
    assert math.hypot(x - bx, y - by) >= sp.CLEARANCE - 1e-9
    assert abs(x) <= 52.0 + 1e-9 and abs(y) <= 33.5 + 1e-9


@settings(max_examples=150, deadline=None)
@given(bx=st.floats(-52.5, 52.5), by=st.sampled_from([-34.0, 34.0]), ang=st.floats(-180.0, 180.0),
       r=st.floats(9.6, 25.0), tx=st.floats(-52.0, 52.0), ty=st.floats(-33.5, 33.5))
def test_walking_round_the_circle_reaches_the_target(bx, by, ang, r, tx, ty) -> None:
    """Walking 1 m a cycle towards around_ball's point (a kick-in: ball on a touchline), a player who starts
    outside the circle (within the server's 5 m beyond the lines) reaches keep_clear's target within 150
    cycles without ever coming within 9.15 m of the ball (where the server pushes him back out)."""
    x, y = bx + r * math.cos(math.radians(ang)), by + r * math.sin(math.radians(ang))
    assume(abs(x) <= 57.0 and abs(y) <= 38.5)
    ball = (bx, by)
    t = sp.keep_clear(tx, ty, ball, "kick_in")
    for _ in range(150):
        w = sp.around_ball(x, y, t[0], t[1], ball)
        d = math.hypot(w[0] - x, w[1] - y)
        if d < 1e-9:
            break
        k = min(1.0, d) / d
        x, y = x + k * (w[0] - x), y + k * (w[1] - y)
        assert math.hypot(x - bx, y - by) > 9.15
    assert math.hypot(t[0] - x, t[1] - y) < 1e-6


def _walk_round(keep: bool, seed: int, ball: tuple[float, float], start: tuple[float, float],
                spot: tuple[float, float], noise: float = 0.3) -> tuple[int | None, int, float]:
    """(cycles to the target or None, reversals of the way round, worst excess beyond the lines): 0.6 m a
    cycle towards around_ball's point from beliefs off by up to `noise` m (ball and self)."""
    rnd = random.Random(seed)
    x, y = start
    t = sp.keep_clear(*spot, ball, "free_kick")
    side = last = 0
    reversals = 0
    worst = 0.0
    for k in range(150):
        ob = (ball[0] + rnd.uniform(-noise, noise), ball[1] + rnd.uniform(-noise, noise))
        ox, oy = x + rnd.uniform(-noise, noise), y + rnd.uniform(-noise, noise)
        w = sp.around_ball(ox, oy, t[0], t[1], ob, side if keep else 0)
        if w != t:
            side = sp.around_side(ox, oy, w[0], w[1], ob)
            reversals += last != 0 and side != last
            last = side
        d = math.hypot(w[0] - ox, w[1] - oy)
        if d < 0.7:
            return k, reversals, worst
        x, y = x + min(0.6, d) * (w[0] - ox) / d, y + min(0.6, d) * (w[1] - oy) / d
        worst = max(worst, abs(x) - 52.5, abs(y) - 34.0)
    return None, reversals, worst


def test_the_way_round_their_free_kick_is_kept_against_belief_noise() -> None:
    """Between two ways round about as good (the shorter one's top just OFF_TIE beyond the touchline), a
    fresh choice each cycle follows his belief's noise from one way to the other (session 17: a winger
    dithered 0.5 m out and back for 50 cycles). Keeping the way taken: no reversal, there in the time the
    path needs (about 30 m at 0.6 m a cycle)."""
    top = sp.PITCH_Y + sp.OFF_TIE - sp.DETOUR_RADIUS
    spot = (12.0 * math.cos(math.radians(150.0)), top + 12.0 * math.sin(math.radians(150.0)))
    case = ((0.0, top), (10.0, top), spot)  # ball, start, spot
    fresh = [_walk_round(False, s, *case) for s in range(8)]
    kept = [_walk_round(True, s, *case) for s in range(8)]
    assert max(r for _, r, _ in fresh) > 0  # the case is real: without the memory the side flips
    assert all(r == 0 and k is not None and k <= 65 for k, r, _ in kept), kept


def test_by_the_touchline_the_way_round_stays_on_the_pitch() -> None:
    """Session 17's self-play case (their free kick at (36.9, -28.4), our winger 9.4 m from it by the
    touchline, his spot on the far side) and session 18's helios one (their free kick at (-12.5, 29.1),
    our back 9.5 m from it, his spot behind it): the two ways round are about as long, one leads beyond the
    touchline. Judged by the next point only, the back took that one, 4.7 m beyond the line for 44 cycles.
    Judged by the whole arc, both go the inside way: no reversal and never beyond the line."""
    for ball, start, spot in (((36.9, -28.4), (43.9, -34.7), (34.0, -26.0)),
                              ((-12.5, 29.1), (-4.5, 24.0), (-24.0, 31.0))):
        for keep in (False, True):
            for seed in range(6):
                k, rev, worst = _walk_round(keep, seed, ball, start, spot)
                assert k is not None and rev == 0, (ball, keep, seed, k, rev)
                assert worst <= max(0.0, abs(start[1]) - 34.0) + 1e-9, (ball, keep, seed, worst)


def _arc_excess(ball: tuple[float, float], a0: float, sweep: float) -> float:
    """Brute force, 1 degree apart: how far the detour circle's arc goes beyond the target lines."""
    n = max(1, math.ceil(abs(math.degrees(sweep))))
    pts = [(ball[0] + sp.DETOUR_RADIUS * math.cos(a0 + sweep * k / n),
            ball[1] + sp.DETOUR_RADIUS * math.sin(a0 + sweep * k / n)) for k in range(n + 1)]
    return max(max(0.0, abs(x) - sp.PITCH_X) + max(0.0, abs(y) - sp.PITCH_Y) for x, y in pts)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(bx=st.floats(-40.0, 40.0), by=st.floats(24.0, 32.0), flip=st.booleans(), ang=st.floats(-180.0, 0.0),
       r=st.floats(9.6, 14.0), dt=st.floats(120.0, 240.0), tr=st.floats(10.0, 16.0))
def test_when_one_way_round_stays_on_the_pitch_the_walk_never_leaves_it(bx, by, flip, ang, r, dt,
                                                                          tr) -> None:
    """Oracle: the two arcs sampled every degree. When one way round stays within the target lines and the
    other leaves them by more than OFF_TIE, a player starting on the pitch walks (fresh choice each cycle,
    exact beliefs) to his spot without ever crossing those lines."""
    ball = (bx, by)
    start = (bx + r * math.cos(math.radians(ang)), by + r * math.sin(math.radians(ang)))
    spot = (bx + tr * math.cos(math.radians(ang + dt)), by + tr * math.sin(math.radians(ang + dt)))
    if flip:  # the same by the other touchline
        ball, start, spot = (bx, -by), (start[0], -start[1]), (spot[0], -spot[1])
    assume(abs(start[0]) <= sp.PITCH_X and abs(start[1]) <= sp.PITCH_Y)
    assume(abs(spot[0]) <= sp.PITCH_X and abs(spot[1]) <= sp.PITCH_Y)
    t = sp.keep_clear(*spot, ball, "free_kick")
    assume(sp.around_ball(*start, *t, ball) != t)  # the straight way crosses the circle
    a0 = math.atan2(start[1] - ball[1], start[0] - bx)
    turn = (math.atan2(t[1] - ball[1], t[0] - bx) - a0 + math.pi) % (2.0 * math.pi) - math.pi
    ways = [_arc_excess(ball, a0, turn), _arc_excess(ball, a0, turn - math.copysign(2.0 * math.pi, turn))]
    assume(min(ways) == 0.0 and max(ways) > sp.OFF_TIE + 0.1)
    x, y = start
    for _ in range(200):
        w = sp.around_ball(x, y, t[0], t[1], ball)
        d = math.hypot(w[0] - x, w[1] - y)
        if d < 1e-9:
            break
        x, y = x + min(1.0, d) * (w[0] - x) / d, y + min(1.0, d) * (w[1] - y) / d
        assert abs(x) <= sp.PITCH_X + 1e-6 and abs(y) <= sp.PITCH_Y + 1e-6, (x, y)
    assert math.hypot(t[0] - x, t[1] - y) < 1e-6


def test_the_agent_keeps_its_way_round_from_one_cycle_to_the_next() -> None:
    """Two beliefs 0.3 m apart for which a fresh choice goes round different ways (his spot straight across
    the ball); the agent, having taken one way at the first, keeps it at the second."""
    ball_a, me_a = (20.0, 0.0), (30.0, 0.0)
    sides = set()
    a = agent(9)  # Linear: his spot (-3, 0) + ball / 2 = (7, 0) lies across the ball
    a.decide_view(view(play_mode="free_kick_r", x=me_a[0], y=me_a[1], ball=ball_a, time=1500))
    assert a.last_action == "around"
    first = sp.around_side(*me_a, *a.last_target, ball_a)
    rnd = random.Random(3)
    for _ in range(20):
        b = (ball_a[0] + rnd.uniform(-0.3, 0.3), ball_a[1] + rnd.uniform(-0.3, 0.3))
        m = (me_a[0] + rnd.uniform(-0.3, 0.3), me_a[1] + rnd.uniform(-0.3, 0.3))
        t = (-3.0 + 0.5 * b[0], 0.5 * b[1])
        sides.add(sp.around_side(*m, *sp.around_ball(*m, *t, b), b))
        a.decide_view(view(play_mode="free_kick_r", x=m[0], y=m[1], ball=b, time=1501))
        assert a.last_action == "around" and sp.around_side(*m, *a.last_target, b) == first
    assert sides == {1, -1}  # fresh choices at those beliefs would have gone both ways


def test_pushed_out_behind_our_goal_line_the_back_walks_round_their_kick_in() -> None:
    """Session 9: at helios' kick-in by our corner the server pushed our full back to (-57.5, -35.4), 9.5 m
    from the ball; heading straight for his spot through the circle he was pushed back for 80 cycles.
    Now he heads round it: up behind our goal line first (his next point is farther than 9.15 m from the
    ball and nearer the pitch)."""
    a = agent(4)
    ball = (-48.1, -34.0)
    a.decide_view(view(play_mode="kick_in_r", x=-57.5, y=-35.4, body=45.0, ball=ball, time=1400))
    assert a.last_action == "around"
    wx, wy = a.last_target
    assert math.hypot(wx - ball[0], wy - ball[1]) > 9.15 and wy > -35.4


@pytest.mark.parametrize(("mode", "side"), [
    ("foul_charge_l", "l"), ("offside_l", "l"), ("back_pass_l", "l"), ("foul_charge_r", "r"),
    ("foul_charge_r", "l"), ("offside_r", "l"), ("foul_charge_l", "r"),
])
def test_in_the_pause_after_an_offence_we_take_our_spots(mode: str, side: str) -> None:
    """Doc §6: after an offence the server pauses 30 cycles and then moves the offenders' players that are
    inside the 9.15 m circle to its edge. We stand our ground either way: number 9 heads for his spot
    (Linear: (-3, 0) + ball / 2 = (-1, 0), 5 m from the ball) itself, no clearance, no detour (walking
    out of the circle after our offences conceded 10 goals in 150 cycles after 40 of them; standing, 3
    after 39)."""
    a = agent(9)
    a.decide_view(view(play_mode=mode, side=side, x=-12.0, y=3.0, ball=(4.0, 0.0), time=1500))
    tx, ty = a.last_target
    assert math.hypot(tx + 1.0, ty) < 0.5, (mode, a.last_action, a.last_target)


def test_at_their_free_kick_we_keep_clear_of_the_ball() -> None:
    """Their free kick itself (no pause): number 9's spot 5 m from the ball is moved out of the circle."""
    a = agent(9)
    ball = (4.0, 0.0)
    a.decide_view(view(play_mode="free_kick_r", x=-12.0, y=3.0, ball=ball, time=1500))
    tx, ty = a.last_target
    assert math.hypot(tx - ball[0], ty - ball[1]) > 9.15, (a.last_action, a.last_target)


def test_leave_to_goalie_only_for_a_catch_he_may_make() -> None:
    """The rule's cases by hand: in our area, the goalie (seen) within the catch rectangle's far corner
    (sqrt(1.2^2 + 0.5^2) = 1.3 m, doc §5.4) and no back pass; any one missing, the field player plays on."""
    keeper = mate(1, -48.0, 2.0, goalie=True)
    assert gk.leave_to_goalie((-47.0, 2.5), [mate(4, -46.5, 2.5), keeper], True)
    assert not gk.leave_to_goalie((-47.0, 2.5), [keeper], False)  # a back pass: he may not catch it
    assert not gk.leave_to_goalie((-46.6, 2.0), [keeper], True)  # 1.4 m: beyond his catch reach
    assert not gk.leave_to_goalie((-47.0, 2.5), [mate(4, -47.5, 2.5)], True)  # a field player is no goalie
    unsure = PlayerInfo(1, -48.0, 2.0, 0.3, goalie=True)
    assert not gk.leave_to_goalie((-47.0, 2.5), [unsure], True)  # not seen well enough
    out = mate(1, -35.0, 2.0, goalie=True)
    assert not gk.leave_to_goalie((-34.5, 2.0), [out], True)  # outside our area he cannot catch
    # his body seen: the ball must lie in front of his shoulder line (the rectangle turns by at most 90°)
    facing = PlayerInfo(1, -48.0, 2.0, 1.0, body=0.0, goalie=True)
    behind = PlayerInfo(1, -48.0, 2.0, 1.0, body=180.0, goalie=True)
    assert gk.leave_to_goalie((-47.0, 2.5), [facing], True)
    assert not gk.leave_to_goalie((-47.0, 2.5), [behind], True)
    blind = PlayerInfo(1, -48.0, 2.0, 1.0, body=None, goalie=True)
    assert gk.leave_to_goalie((-48.9, 2.5), [blind], True)  # unseen body: 1.0 m away in any direction


def test_field_player_leaves_a_catchable_ball_to_the_goalie_then_plays_it() -> None:
    """A defender kicked the ball in the cycle our goalie caught it: a back pass (indirect free kick in our
    box, a goal; session 10). With the goalie beside the ball the defender sends no kick for LEAVE_MAX
    cycles; after that (the goalie did not take it) he plays it; after a teammate's announced kick (a
    catch would be a back pass) he plays it at once."""
    from team.agent import LEAVE_MAX

    keeper = mate(1, -47.8, 1.8, goalie=True)
    opps = (PlayerInfo(9, -40.0, 3.0),)
    a = agent(4)
    kinds = []
    for t in range(LEAVE_MAX + 1):
        v = view(x=-46.4, y=2.4, ball=(-47.0, 2.3), teammates=(keeper,), opponents=opps, time=100 + t)
        name, _ = cmd_of(a.decide_view(v))
        kinds.append((name, a.last_action))
    assert all(n != "kick" and k == "leave_to_goalie" for n, k in kinds[:LEAVE_MAX]), kinds
    assert kinds[LEAVE_MAX][1] != "leave_to_goalie", kinds
    b = agent(4)
    v = view(x=-46.4, y=2.4, ball=(-47.0, 2.3), teammates=(keeper,), opponents=opps, time=100,
             mate_kick_time=99)
    b.decide_view(v)
    assert b.last_action != "leave_to_goalie"


def test_a_midfielder_gets_open_when_we_have_the_ball() -> None:
    """Our man 7 has the ball at (0, 0); midfielder 8's formation spot (-18, 20) is behind an opponent in the
    lane: he waits within 6 m of it where the lane (team.tactics.get_open's race) is clearer. With their
    ball he marks that man instead."""
    from team.tactics import get_open as go

    forms, _back, holder = _line_scene()
    spot, cover = (-18.0, 20.0), PlayerInfo(4, -9.0, 10.5)
    mf = Agent(forms, unum=8, positioning_only=False)
    mf.decide_view(view(x=spot[0], y=spot[1], ball=(0.0, 0.0), opponents=(cover,), teammates=(holder,)))
    tx, ty = mf.last_target
    assert 0.5 < math.hypot(tx - spot[0], ty - spot[1]) <= max(go.RADII) + 1e-6
    lane = go.lane_margin(0.0, 0.0, tx, ty, [(cover.x, cover.y)])
    assert lane > go.lane_margin(0.0, 0.0, *spot, [(cover.x, cover.y)]) + 1.0
    theirs = Agent(forms, unum=8, positioning_only=False)
    theirs.decide_view(view(x=spot[0], y=spot[1], ball=(0.0, 0.0), teammates=(mate(6, -4.0, 0.0),),
                            opponents=(cover, PlayerInfo(9, 0.4, 0.0))))
    assert theirs.last_action == "mark"  # (he marks the man instead of getting away from him)
    assert math.hypot(theirs.last_target[0] - tx, theirs.last_target[1] - ty) > 1.0


def test_a_marker_is_not_moved_off_his_man_by_getting_open() -> None:
    """The race says theirs while the memory still says ours (attack): a midfielder marking in our third
    stays goal-side of his man; getting open is only for the formation spot."""
    forms, _back, _holder = _line_scene()
    man = PlayerInfo(4, -36.0, 20.0)
    mf = Agent(forms, unum=8, positioning_only=False)
    v = view(x=-34.0, y=19.0, ball=(-30.0, -5.0), opponents=(man, PlayerInfo(9, -29.6, -5.0)))
    mf._positioning(v, (-30.0, -5.0), "play_on", None, our_ball=False, attack=True)
    assert mf.last_action == "mark"
    assert mf.last_target == pytest.approx(nb.mark_point_of(man.x, man.y))


def test_the_called_receiver_goes_for_the_pass_though_a_teammate_is_nearer() -> None:
    """A ball rolling between two of ours, the other one nearer: without a call 10 keeps his place; when
    the kicker's announcement named him within CALL_CYCLES he chases it; later he leaves it again."""
    from team.agent import CALL_CYCLES

    ball, vel = (10.0, 0.0), (1.5, 0.0)
    near = mate(11, 16.0, 2.0)

    def act(called: int, time: int = 100) -> str:
        a = agent(10)
        a.decide_view(view(x=14.0, y=-10.0, ball=ball, ball_vel=vel, teammates=(near,), time=time,
                           called_time=called))
        return a.last_action

    assert act(-1) != "chase"
    assert act(99) == "chase"
    assert act(100 - CALL_CYCLES - 1) != "chase"


def test_the_agent_weighs_its_kicks_with_its_valuation() -> None:
    from team.tactics.valuation import HAND

    class NoGoals:
        """The hand-made values, but a goal worth less than any possession: shots must lose."""

        goal = -10.0

        def __init__(self) -> None:
            self.calls = 0

        def gain(self, x: float, y: float) -> float:
            self.calls += 1
            return HAND.gain(x, y)

        def loss(self, x: float, y: float) -> float:
            return HAND.loss(x, y)

    forms = {"before_kick_off": Linear(0.0), "normal": Linear()}
    v = view(x=44.0, y=0.0, body=0.0, ball=(44.6, 0.0))
    hand = Agent(forms, unum=11, positioning_only=False)
    hand.decide_view(v)
    assert hand.last_action == "shoot"  # an open goal 8 m away
    val = NoGoals()
    other = Agent(forms, unum=11, positioning_only=False, valuation=val)
    cmds = other.decide_view(v)
    assert val.calls > 0 and other.last_action not in ("shoot", None), (other.last_action, cmds)


# ---- two of ours at the ball ------------------------------------------------------------------------------


def test_leave_to_mate_by_hand() -> None:
    """The nearer of two players who can both kick the ball plays it; within TIE_MARGIN the lower number;
    an unnamed player counts as the teammate whose track is beside him unless a named opponent's is too."""
    from team.behaviors import with_ball as wb

    ball = (0.0, 0.0)
    near = mate(7, 0.5, 0.0)  # 0.5 m from the ball; we stand 0.8 m from it
    assert wb.leave_to_mate(-0.8, 0.0, ball, 9, [near], [], KICKABLE) == 7
    assert wb.leave_to_mate(-0.3, 0.0, ball, 9, [near], [], KICKABLE) == 0  # we are nearer
    assert wb.leave_to_mate(-0.55, 0.0, ball, 9, [near], [], KICKABLE) == 7  # a tie: 7 < 9
    assert wb.leave_to_mate(-0.55, 0.0, ball, 6, [near], [], KICKABLE) == 0  # a tie: 6 < 7
    far = mate(7, 1.3, 0.0)  # beyond the kickable area (1.085 m): he cannot play it
    assert wb.leave_to_mate(-1.0, 0.0, ball, 9, [far], [], KICKABLE) == 0
    stale = PlayerInfo(7, 0.5, 0.0, 0.6)
    assert wb.leave_to_mate(-0.8, 0.0, ball, 9, [stale], [], KICKABLE) == 0  # not seen this or last cycle
    unnamed = PlayerInfo(0, 0.4, 0.3, 1.0)
    assert wb.leave_to_mate(-0.8, 0.0, ball, 9, [stale], [unnamed], KICKABLE) == 7  # his track is 0.3 m off
    rival = PlayerInfo(4, 1.0, 0.6, 1.0)
    assert wb.leave_to_mate(-0.8, 0.0, ball, 9, [stale], [unnamed, rival], KICKABLE) == 0
    assert wb.leave_to_mate(-0.8, 0.0, ball, 9, [], [unnamed], KICKABLE) == 0  # nobody of ours beside him


def test_of_two_at_the_ball_only_the_nearer_kicks() -> None:
    """Two of ours who see each other at the ball (both within the kickable area): the nearer one sends a
    kick, the other sends none for LEAVE_MAX cycles and then plays it (the other may see it otherwise)."""
    from team.agent import LEAVE_MAX

    ball = (10.0, 5.0)
    opps = (PlayerInfo(3, 20.0, 5.0),)
    a, b = agent(7), agent(9)
    va = view(x=9.5, y=5.0, ball=ball, teammates=(mate(9, 9.2, 5.3),), opponents=opps, time=200)
    vb = view(x=9.2, y=5.3, ball=ball, teammates=(mate(7, 9.5, 5.0),), opponents=opps, time=200)
    assert cmd_of(a.decide_view(va))[0] == "kick", a.last_action
    kinds = []
    for t in range(LEAVE_MAX + 1):
        name, _ = cmd_of(b.decide_view(vb._replace(time=200 + t)))
        kinds.append((name, b.last_action))
    assert all(n != "kick" and k == "leave_to_mate" for n, k in kinds[:LEAVE_MAX]), kinds
    assert kinds[LEAVE_MAX][1] != "leave_to_mate", kinds
