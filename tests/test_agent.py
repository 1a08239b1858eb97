"""The per-cycle decision on constructed world states (no socket): commands checked against the rules
of the protocol doc (one body command, legal kick-off spots, turn arithmetic) and a small physics model."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from team.agent import Agent, View, kick_off_spot, mode_kind, predict_ball, view_of

BODY_CMDS = ("dash", "turn", "kick", "tackle", "catch", "move")
HOME = np.array(
    [[-50, 0], [-35, -12], [-35, 12], [-36, -4], [-36, 4], [-20, 0], [-18, -20], [-18, 20],
     [-3, 0], [-5, -25], [-5, 25]],
    dtype=float,
)  # fmt: skip


class LinearFormation:
    """Test formation: home position + 0.5 * ball (an oracle we can evaluate by hand)."""

    def __init__(self, home: np.ndarray, gain: float = 0.5) -> None:
        self.home = home
        self.gain = gain
        self.calls = 0

    def positions(self, ball: tuple[float, float]) -> np.ndarray:
        self.calls += 1
        return self.home + self.gain * np.asarray(ball, dtype=float)


def make_agent(unum: int, goalie: bool = False, gain: float = 0.5, positioning_only: bool = True) -> Agent:
    """The positioning tests run the formation test mode (nobody kicks or chases)."""
    forms = {"before_kick_off": LinearFormation(HOME, 0.0), "normal": LinearFormation(HOME, gain)}
    return Agent(forms, unum=unum, goalie=goalie, positioning_only=positioning_only)


def view(**kw: object) -> View:
    base = dict(play_mode="play_on", side="l", x=0.0, y=0.0, vx=0.0, vy=0.0, body=0.0, neck=0.0,
                ball=(0.0, 0.0), ball_vel=(0.0, 0.0))  # fmt: skip
    base.update(kw)
    return View(**base)  # type: ignore[arg-type]


def names(cmds: list[str]) -> list[str]:
    return [re.match(r"\((\w+)", c).group(1) for c in cmds]  # type: ignore[union-attr]


def body_count(cmds: list[str]) -> int:
    return sum(n in BODY_CMDS for n in names(cmds))


def args(cmd: str) -> list[float]:
    return [float(a) for a in cmd.strip("()").split()[1:]]


# ---------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("mode", "side", "expected"),
    [
        ("before_kick_off", "l", ("move", True)),
        ("before_kick_off", "r", ("move", False)),
        ("goal_l_1", "l", ("move", False)),  # we scored: they kick off
        ("goal_l_1", "r", ("move", True)),
        ("goal_their", "l", ("move", True)),
        ("kick_off_r", "r", ("kick_off", True)),
        ("kick_off_l", "r", ("kick_off", False)),
        ("kick_off_our", "r", ("kick_off", True)),
        ("goal_kick_l", "l", ("setplay", True)),
        ("free_kick_their", "l", ("setplay", False)),
        ("corner_kick_r", "l", ("setplay", False)),
        ("play_on", "l", ("play", None)),
        ("drop_ball", "r", ("play", None)),
        ("time_over", "l", ("over", None)),
    ],
)
def test_mode_kind(mode: str, side: str, expected: tuple[str, bool | None]) -> None:
    assert mode_kind(mode, side) == expected


def test_before_kick_off_moves_to_the_kick_off_spot_then_faces_the_ball() -> None:
    agent = make_agent(7)
    cmds = agent.decide_view(view(play_mode="before_kick_off", x=-30.0, y=-37.0))
    assert names(cmds)[0] == "move"
    assert args(cmds[0]) == pytest.approx(list(HOME[6]))
    # once there (facing +x, ball at the centre spot), it turns towards the ball: dir = atan2(20, 18)
    agent._moves_pending = 0
    cmds = agent.decide_view(view(play_mode="before_kick_off", x=-18.0, y=-20.0, body=0.0))
    assert names(cmds)[0] == "turn"
    assert args(cmds[0])[0] == pytest.approx(math.degrees(math.atan2(20.0, 18.0)), abs=0.01)
    # facing the ball: (turn 0) keeps a body command in the cycle
    facing = math.degrees(math.atan2(20.0, 18.0))
    cmds = agent.decide_view(view(play_mode="before_kick_off", x=-18.0, y=-20.0, body=facing))
    assert cmds[0] == "(turn 0)"


def test_right_side_player_faces_the_ball_from_its_own_frame() -> None:
    # right players start with absolute body 0 = 180 in their own frame (doc §0): a half turn is needed
    agent = make_agent(9)
    cmds = agent.decide_view(view(play_mode="before_kick_off", side="r", x=-10.0, y=0.0, body=180.0))
    assert names(cmds)[0] == "turn"
    assert abs(args(cmds[0])[0]) == pytest.approx(180.0)


@given(x=st.floats(-52, 52), y=st.floats(-34, 34), kicking=st.booleans())
def test_kick_off_spots_are_legal(x: float, y: float, kicking: bool) -> None:
    sx, sy = kick_off_spot(x, y, kicking)
    assert sx < 0.0  # own half (doc §6: x >= -0.3 draws a warning and gets replaced)
    if not kicking:
        assert math.hypot(sx, sy) > 9.15  # outside the centre circle
    if x <= -10.0:  # already legal: left as it is
        assert (sx, sy) == (x, y)


def test_non_kicking_forward_is_kept_out_of_the_centre_circle() -> None:
    agent = make_agent(9)  # home (-3, 0): inside the circle
    cmds = agent.decide_view(view(play_mode="before_kick_off", side="r", x=-30.0, y=0.0))
    mx, my = args(cmds[0])
    assert math.hypot(mx, my) > 9.15 and mx < 0
    cmds = make_agent(10).decide_view(view(play_mode="before_kick_off", side="l", x=-30.0, y=0.0))
    assert args(cmds[0]) == pytest.approx([-5.0, -25.0])  # kicking: a legal home is kept as it is
    # the second half is the right side's kick-off (doc §6): the left side keeps out of the circle then
    cmds = make_agent(9).decide_view(view(play_mode="before_kick_off", side="l", x=-30.0, y=0.0, half=2))
    mx, my = args(cmds[0])
    assert math.hypot(mx, my) > 9.15 and mx < 0


@pytest.mark.parametrize(("side", "half"), [("l", 1), ("r", 2), ("l", 3)])
def test_our_kick_off_taker_waits_beside_the_ball_looking_round(side: str, half: int) -> None:
    """Our kick-off taker (9: his home is nearest the centre) moves beside the ball, not to his home 3 m back,
    then faces our half with the neck sweeping and a normal (not narrow) view: running up from his home
    facing their half he knew none of ours behind him and kicked off to helios (session 20)."""
    agent = Agent({"before_kick_off": LinearFormation(HOME, 0.0), "normal": LinearFormation(HOME, 0.5)},
                  unum=9, positioning_only=False)
    assert agent.kick_off_taker == 9
    cmds = agent.decide_view(view(play_mode="before_kick_off", side=side, x=-30.0, y=0.0, half=half))
    mx, my = args(cmds[0])
    assert names(cmds)[0] == "move" and mx < -0.3 and math.hypot(mx, my) < 1.0  # kickable, own half
    neck, necks = 0.0, []
    for _ in range(8):  # the belief of the move lags two cycles; then he turns to our half and looks round
        v = view(play_mode="before_kick_off", side=side, x=mx, y=my, body=180.0, neck=neck, half=half,
                 view_width="narrow")
        cmds = agent.decide_view(v)
        assert body_count(cmds) == 1
        if agent.last_action == "look_round":
            assert cmds[0] == "(turn 0)" and "(change_view normal)" in cmds, cmds
            neck += sum(args(c)[0] for c in cmds if c.startswith("(turn_neck"))
            necks.append(neck)
    assert len(necks) >= 5 and max(necks) >= 80.0 and min(necks) <= -80.0, necks


def test_play_on_goes_towards_the_formation_target_of_the_predicted_ball() -> None:
    agent = make_agent(6)
    ball, vel = (10.0, 4.0), (1.0, 0.5)
    bx, by = predict_ball(ball, vel, 3)
    # prediction oracle: three decaying steps
    px, py, vx, vy = ball[0], ball[1], vel[0], vel[1]
    for _ in range(3):
        px, py, vx, vy = px + vx, py + vy, vx * 0.94, vy * 0.94
    assert (bx, by) == pytest.approx((px, py))
    tx, ty = HOME[5] + 0.5 * np.array([bx, by])
    cmds = agent.decide_view(view(x=-40.0, y=0.0, body=0.0, ball=ball, ball_vel=vel))
    assert body_count(cmds) == 1
    assert names(cmds)[0] == "dash"
    power, rel = args(cmds[0])
    want = math.degrees(math.atan2(ty - 0.0, tx + 40.0))
    assert power > 50 and abs(rel - want) < 15.0


def test_goalie_stays_near_its_goal() -> None:
    agent = make_agent(1, goalie=True, gain=2.0)  # formation would pull it to x = -50 + 2 * 40
    cmds = agent.decide_view(view(x=-50.0, y=0.0, ball=(40.0, 30.0)))
    # the target is clamped into the goal band: from (-50, 0) it must head to x <= -42, |y| <= 9
    assert agent.target(agent.normal, (40.0, 30.0)) == pytest.approx((30.0, 60.0))
    assert body_count(cmds) == 1
    sim = simulate(agent, view(x=-50.0, y=0.0, ball=(40.0, 30.0)), 60)
    assert -52.5 <= sim.x <= -41.0 and abs(sim.y) <= 10.0


def test_neck_points_the_head_at_the_ball() -> None:
    agent = make_agent(6)
    v = view(x=-20.0, y=0.0, body=0.0, neck=0.0, ball=(-20.0, 10.0))  # ball straight to the right
    cmds = agent.decide_view(v)
    neck = [c for c in cmds if c.startswith("(turn_neck")]
    body_after = 0.0
    if cmds[0].startswith("(turn "):
        body_after = args(cmds[0])[0]  # speed 0: the full moment
    head = body_after + (args(neck[0])[0] if neck else 0.0)
    assert head == pytest.approx(90.0, abs=1.0)


def test_target_is_cached_while_the_ball_stays_put() -> None:
    agent = make_agent(4)
    before = agent.normal.calls  # the constructor warms the positioner up once
    for _ in range(5):
        agent.decide_view(view(x=-30.0, ball=(5.0, 5.0)))
    assert agent.normal.calls - before == 1


def test_view_of_reads_the_world_model() -> None:
    from team.world.world_model import WorldModel

    w = WorldModel("DelaunayFC", side="r", unum=5)
    w.me.x, w.me.y, w.me.body, w.me.neck = -10.0, 5.0, 45.0, -20.0
    v = view_of(w)
    assert (v.side, v.x, v.y, v.body, v.neck, v.play_mode) == (
        "r",
        -10.0,
        5.0,
        45.0,
        -20.0,
        "before_kick_off",
    )
    assert v.ball is None  # never seen
    w.ball.place(3.0, -2.0, time=0)
    w.ball.conf = 1.0
    w.ball.last_seen = 0
    assert view_of(w).ball == (3.0, -2.0)
    assert make_agent(5).decide(w)  # the whole path from a real world model
    assert view_of(w).frozen == 0


@pytest.mark.parametrize(("tackle", "foul", "frozen"), [(9, 0, 9), (0, 4, 4), (2, 5, 5), (0, 0, 0)])
def test_view_of_reads_the_frozen_cycles_of_a_sense_body(tackle: int, foul: int, frozen: int) -> None:
    """The cycles a tackle (tackle expires) or a charged foul (foul charged) freeze the body reach the View"""
    from team.parse import parse
    from team.world.world_model import WorldModel

    w = WorldModel("DelaunayFC", side="l", unum=5)
    w.update_sense_body(parse(
        "(sense_body 12 (view_mode high normal) (stamina 7000 1 120000) (speed 0 0) (head_angle 0) (kick 0)"
        " (dash 0) (turn 0) (say 0) (turn_neck 0) (catch 0) (move 0) (change_view 0) (change_focus 0)"
        " (arm (movable 0) (expires 0) (target 0 0) (count 0)) (focus (target none) (count 0))"
        f" (tackle (expires {tackle}) (count 1)) (collision none) (foul (charged {foul}) (card none))"
        " (focus_point 0 0))"))
    assert view_of(w).frozen == frozen


# ---------------------------------------------------------------------------------------------------
# closed loop with the doc's movement model (§5.1: accel = power * dash_power_rate * effort * dir rate,
# velocity capped at player_speed_max, decay 0.4; turn = moment / (1 + inertia * speed))


def dir_rate(rel: float) -> float:
    a = abs(rel)
    if a > 90.0:
        return 0.7 + (0.4 - 0.7) * (180.0 - a) / 90.0 if a < 180.0 else 0.7
    return 1.0 - (1.0 - 0.4) * a / 90.0


def step(v: View, cmds: list[str]) -> View:
    x, y, vx, vy, body, neck = v.x, v.y, v.vx, v.vy, v.body, v.neck
    speed = math.hypot(vx, vy)
    for c in cmds:
        n = c.strip("()").split()
        if n[0] == "dash":
            p, d = float(n[1]), float(n[2]) if len(n) > 2 else 0.0
            acc = min(1.0, p * 0.006 * dir_rate(d))
            ang = math.radians(body + d)
            vx, vy = vx + acc * math.cos(ang), vy + acc * math.sin(ang)
            s = math.hypot(vx, vy)
            if s > 1.05:
                vx, vy = vx * 1.05 / s, vy * 1.05 / s
        elif n[0] == "turn":
            body = (body + float(n[1]) / (1.0 + 5.0 * speed) + 180.0) % 360.0 - 180.0
        elif n[0] == "turn_neck":
            neck = max(-90.0, min(90.0, neck + float(n[1])))
    x, y = x + vx, y + vy
    return v._replace(x=x, y=y, vx=vx * 0.4, vy=vy * 0.4, body=body, neck=neck)


def simulate(agent: Agent, v: View, cycles: int) -> View:
    for _ in range(cycles):
        cmds = agent.decide_view(v)
        assert body_count(cmds) == 1, cmds
        v = step(v, cmds)
    return v


@settings(max_examples=25, deadline=None)
@given(
    unum=st.integers(2, 11),
    x=st.floats(-50, 50),
    y=st.floats(-32, 32),
    body=st.floats(-180, 180),
    bx=st.floats(-40, 40),
    by=st.floats(-25, 25),
)
def test_closed_loop_reaches_the_target_within_100_cycles(
    unum: int, x: float, y: float, body: float, bx: float, by: float
) -> None:
    agent = make_agent(unum)
    tx, ty = HOME[unum - 1] + 0.5 * np.array([bx, by])
    end = simulate(agent, view(x=x, y=y, body=body, ball=(bx, by)), 100)
    assert math.hypot(end.x - tx, end.y - ty) < 1.5


@settings(max_examples=60, deadline=None)
@given(
    mode=st.sampled_from(
        [
            "before_kick_off",
            "play_on",
            "kick_off_l",
            "kick_off_r",
            "goal_l_1",
            "free_kick_r",
            "goal_kick_l",
            "time_over",
            "drop_ball",
        ]
    ),
    side=st.sampled_from("lr"),
    x=st.floats(-55, 55),
    y=st.floats(-38, 38),
    body=st.floats(-180, 180),
    neck=st.floats(-90, 90),
    ball=st.none() | st.tuples(st.floats(-55, 55), st.floats(-38, 38)),
    unum=st.integers(1, 11),
)
def test_exactly_one_body_command_and_legal_arguments(
    mode: str, side: str, x: float, y: float, body: float, neck: float, ball: tuple | None, unum: int
) -> None:
    agent = make_agent(unum, goalie=unum == 1)
    cmds = agent.decide_view(view(play_mode=mode, side=side, x=x, y=y, body=body, neck=neck, ball=ball))
    assert body_count(cmds) == 1
    assert len(cmds) == len(set(names(cmds)))
    for c in cmds:
        n, a = names([c])[0], args(c)
        if n == "turn":
            assert -180.0 <= a[0] <= 180.0
        elif n == "turn_neck":
            assert -90.0 <= neck + a[0] <= 90.0
        elif n == "dash":
            assert 0.0 <= a[0] <= 100.0 and -180.0 <= a[1] <= 180.0
        elif n == "move":
            assert mode in ("before_kick_off", "goal_l_1") and a[0] < 0.0


def _search_heads(agent: Agent, x: float, y: float, cycles: int = 12, frozen: int = 0) -> list[float]:
    """Head directions at the sees (every 2 cycles, a normal view) of a player standing at (x, y) without
    the ball; turns and neck turns applied as the server does at speed 0 (turn moment = angle); a frozen
    body (after a tackle) ignores turns."""
    body, neck, heads = 0.0, 0.0, []
    for c in range(cycles):
        if c % 2 == 0:
            heads.append(body + neck)
        cmds = agent.decide_view(view(x=x, y=y, body=body, neck=neck, ball=None, view_width="normal",
                                      ball_seen_ago=5 + c, frozen=frozen))
        for cmd in cmds:
            if cmd.startswith("(turn ") and not frozen:
                body = (body + args(cmd)[0] + 180.0) % 360.0 - 180.0
            elif cmd.startswith("(turn_neck"):
                neck = max(-90.0, min(90.0, neck + args(cmd)[0]))
    return heads


def _blind(heads: list[float], directions: range, half: float = 60.0) -> list[int]:
    return [d for d in directions
            if not any(abs((d - h + 180.0) % 360.0 - 180.0) <= half for h in heads)]


# unum 2's place, the ball unknown, is HOME[1] = (-35, -12): on it he turns on the spot, far from it he runs
@pytest.mark.parametrize(("x", "y"), [(-35.0, -12.0), (0.0, 0.0)])
def test_ball_search_looks_all_round(x: float, y: float) -> None:
    """A lost ball is looked for all round within six sees, on his place (the body turns) or far from it
    (he runs there, the neck sweeping body +-150 deg, then turns round): the old neck sweep stuck at +-30
    and a runner never looked behind him."""
    heads = _search_heads(make_agent(2, positioning_only=False), x, y)
    blind = _blind(heads, range(-180, 180, 10))
    assert not blind, f"never looked towards {blind} (heads {heads})"


def test_ball_search_of_a_frozen_player_uses_the_neck() -> None:
    """Frozen after a tackle, his turns are void: the neck alone sweeps body +-150 deg in four sees (it
    stood at 0 while the body 'turned')."""
    heads = _search_heads(make_agent(2, positioning_only=False), -35.0, -12.0, cycles=8, frozen=10)
    blind = _blind(heads, range(-145, 146, 5))  # the neck's limit 89.9 + the view's half 60
    assert not blind, f"never looked towards {blind} (heads {heads})"
