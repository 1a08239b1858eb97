"""With-ball decisions in constructed situations whose right answer follows from the geometry."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_tactics_evaluate import brute_first

from team.tactics import Action, PlayerInfo, Snapshot, decide_with_ball, rank_actions
from team.tactics.decide import reason_receiver
from team.tactics.evaluate import NEVER, Reacher
from team.tactics.offside import offside_applies
from team.tactics.reach import skill_intercept
from team.tactics.shoot import best_shot, on_target_probability
from team.tactics.valuation import GOAL_GAIN

GOALIE = True
MODELS = ["builtin", "skill"]


def decide(s: Snapshot, model: str) -> Action:
    """decide_with_ball with the built-in reach model or the ball-skills interception model."""
    return decide_with_ball(s, skill_intercept(s) if model == "skill" else None)


def ranked(s: Snapshot, model: str) -> list[Action]:
    return rank_actions(s, skill_intercept(s) if model == "skill" else None)


def snap(me, mates=(), opps=(), **kw) -> Snapshot:
    """Ball 0.5 m in front of us, body facing +x."""
    x, y = me
    return Snapshot(x=x, y=y, ball_x=x + 0.5, ball_y=y, body=0.0, unum=10, teammates=mates, opponents=opps,
                    **kw)


DEEP_DEFENCE = [PlayerInfo(1, 50.0, 0.0, goalie=GOALIE), (2, 38.0, -12.0), (3, 38.0, 12.0), (4, 36.0, 0.0)]


@pytest.mark.parametrize("model", MODELS)
def test_open_teammate_far_ahead_gets_the_pass(model):
    # Team-mate 9 is 24 m ahead with nobody within 15 m of the lane; other opponents far to the sides.
    s = snap((-10.0, 0.0), mates=[(9, 15.0, 0.0), (6, -18.0, 15.0)],
             opps=[*DEEP_DEFENCE, (7, -20.0, 28.0), (8, -20.0, -28.0)])
    a = decide(s, model)
    assert a.kind in ("pass", "through") and a.receiver == 9
    assert abs(a.direction) < 10.0 and a.success > 0.8


@pytest.mark.parametrize("model", MODELS)
def test_opponent_in_the_lane_blocks_that_pass(model):
    # Same, with an opponent standing on the line ball -> team-mate, 12 m out: the ball runs into him.
    s = snap((-10.0, 0.0), mates=[(9, 15.0, 0.0), (6, -18.0, 15.0)],
             opps=[*DEEP_DEFENCE, (5, 2.0, 0.0), (7, -20.0, 28.0), (8, -20.0, -28.0)])
    a = decide(s, model)
    assert not (a.kind in ("pass", "through") and a.receiver == 9 and abs(a.direction) < 5.0)
    lane = [b for b in ranked(s, model) if b.receiver == 9 and abs(b.direction) < 5.0]
    assert lane and all(b.success < 0.2 for b in lane)


@pytest.mark.parametrize("model", MODELS)
def test_a_goalie_is_assumed_when_none_is_seen(model):
    # no goalie in the picture (not seen, or too far away to be named): shots are judged as if one stood
    # 2 m in front of the goal centre, so that a 28 m roller no longer looks like a sure goal
    unseen = snap((24.7, -7.5), opps=[(3, 30.0, -15.0)])
    assumed = snap((24.7, -7.5), opps=[(3, 30.0, -15.0), PlayerInfo(0, 50.5, 0.0, 0.8, goalie=GOALIE)])
    shots = {a.target: a.success for a in ranked(unseen, model) if a.kind == "shoot"}
    with_keeper = {a.target: a.success for a in ranked(assumed, model) if a.kind == "shoot"}
    assert shots and shots == pytest.approx(with_keeper, abs=1e-3)  # (the explicit one also guards the ball)
    assert max(shots.values()) < 0.5
    # close in and straight in front the shot is still taken, aimed inside the posts away from the centre
    a = decide(snap((38.0, 0.0), mates=[(9, 25.0, 10.0)], opps=[(5, 0.0, 0.0), (6, 10.0, 20.0)]), model)
    if a.kind == "shoot":
        assert a.target[0] == 52.5 and 2.0 < abs(a.target[1]) < 7.01
    # a goalie seen far off his goal (lured out): the open goal is a near-certain goal again
    lured = snap((38.0, 0.0), opps=[(5, 0.0, 0.0), PlayerInfo(1, 30.0, 25.0, goalie=GOALIE)])
    a = decide(lured, model)
    assert a.kind == "shoot" and a.success > 0.9


@pytest.mark.parametrize("model", MODELS)
def test_goalie_covering_the_left_post_means_shooting_right(model):
    # Left = -y in our frame (we look towards +x, +y is to our right).
    goalie = PlayerInfo(1, 51.5, -5.5, goalie=GOALIE)
    s = snap((38.0, 0.0), mates=[(9, 30.0, 15.0)], opps=[goalie, (2, 20.0, -20.0)])
    a = decide(s, model)
    assert a.kind == "shoot" and a.target[1] > 2.0
    gy, p, _ = best_shot(s)
    assert gy > 2.0 and p > 0.5
    # and mirrored
    s2 = snap((38.0, 0.0), mates=[(9, 30.0, -15.0)], opps=[PlayerInfo(1, 51.5, 5.5, goalie=GOALIE)])
    gy2, _, _ = best_shot(s2)
    assert gy2 < -2.0


@pytest.mark.parametrize("model", MODELS)
def test_under_pressure_deep_in_our_half_without_a_safe_pass_clears(model):
    # Pressed from behind and both sides in front of our goal; every team-mate has an opponent 1.2 m from
    # him towards the ball, so every pass runs into a marker first.
    # The field ahead is empty, so a long kick forward is lost far from our goal at worst.
    me = (-44.0, 8.0)
    mates = [(2, -49.0, -6.0), (3, -42.0, 24.0), (4, -38.0, -16.0), (5, -47.0, 18.0)]
    bx, by = me[0] + 0.5, me[1]
    opps = [(9, -45.5, 8.0), (10, -44.0, 10.0), (11, -44.0, 6.0)]
    for i, (_, tx, ty) in enumerate(mates):
        d = math.hypot(bx - tx, by - ty)
        opps.append((i + 1, tx + 1.2 * (bx - tx) / d, ty + 1.2 * (by - ty) / d))
    s = snap(me, mates=mates, opps=opps)
    a = decide(s, model)
    assert a.kind == "clear", a
    assert a.speed > 2.0 and a.direction == pytest.approx(math.degrees(math.atan2(a.target[1] - by,
                                                                                 a.target[0] - bx)))


@pytest.mark.parametrize("model", MODELS)
def test_offside_receiver_gets_no_pass_in_play_on_but_does_from_a_kick_in(model):
    # second-last opponent at x=20: team-mate 9 at x=30 is beyond it
    opps = [PlayerInfo(1, 50.0, 0.0, goalie=GOALIE), (2, 20.0, -15.0), (3, 15.0, 15.0)]
    s = snap((0.0, 0.0), mates=[(9, 30.0, 0.0), (7, 10.0, -20.0)], opps=opps)
    assert s.offside_line == 20.0
    acts = ranked(s, model)
    assert not any(a.receiver == 9 for a in acts)
    s_ki = snap((0.0, 0.0), mates=[(9, 30.0, 0.0), (7, 10.0, -20.0)], opps=opps, play_mode="kick_in_our")
    assert any(a.receiver == 9 for a in ranked(s_ki, model))


def test_candidate_counts_are_bounded_and_hold_is_always_available():
    mates = [(u, -40.0 + 8 * u, (-1) ** u * 3.0 * u) for u in range(2, 12)]
    opps = [(u, -35.0 + 8 * u, (-1) ** (u + 1) * 3.0 * u) for u in range(1, 12)]
    acts = rank_actions(snap((0.0, 0.0), mates=mates, opps=opps))
    assert len(acts) <= 50
    assert sum(a.kind == "hold" for a in acts) == 1
    assert all(isinstance(a, Action) for a in acts)
    assert all(-1.0 <= a.score <= GOAL_GAIN and 0.0 <= a.success <= 1.0 for a in acts)


def test_pluggable_intercept_function_gives_the_same_decision_as_the_built_in_model():
    """An InterceptFn that steps the ball (the brute-force oracle) must agree with the closed form."""
    from team.tactics.evaluate import GOALIE_DELAY, MATE_DELAY, OPP_DELAY

    s = snap((-10.0, 0.0), mates=[(9, 15.0, 0.0), (6, -18.0, 15.0)],
             opps=[*DEEP_DEFENCE, (5, 2.0, 0.0), (7, -20.0, 28.0)])
    calls = []
    ours = {p.unum for p in s.teammates} | {s.unum}

    def stepper(p: PlayerInfo, bx, by, bvx, bvy, horizon):
        calls.append(p.unum)
        v0 = math.hypot(bvx, bvy)
        if p.unum in ours and p.unum != s.unum:
            delay, radius = MATE_DELAY, 1.085
        elif p.unum == s.unum:
            return None  # exercised via dribbles below
        else:
            delay = GOALIE_DELAY if p.goalie else OPP_DELAY
            radius = 1.2 + 0.2 if p.goalie else 1.085 + 0.2
        t = brute_first(Reacher(p.unum, p.x + p.vx, p.y + p.vy, 1.0, radius, delay, p), bx, by,
                        bvx / v0, bvy / v0, v0, horizon)
        return None if t > horizon else t

    ref = {(a.kind, a.target, a.receiver): a.success for a in rank_actions(s)
           if a.kind in ("pass", "through")}
    got = {(a.kind, a.target, a.receiver): a.success for a in rank_actions(s, stepper)
           if a.kind in ("pass", "through")}
    assert calls and ref.keys() == got.keys()
    for k, v in ref.items():
        assert got[k] == pytest.approx(v, abs=1e-9), k


def test_on_target_probability():
    from statistics import NormalDist

    assert on_target_probability(0.0, 0.0) == pytest.approx(1.0)
    assert on_target_probability(3.0, 20.0) == pytest.approx(on_target_probability(-3.0, 20.0))
    sd = 0.1 + 0.03 * 20.0
    n = NormalDist(3.0, sd)
    assert on_target_probability(3.0, 20.0) == pytest.approx(n.cdf(7.01 - 0.15) - n.cdf(-7.01 + 0.15))
    assert on_target_probability(6.9, 20.0) < 0.5 < on_target_probability(5.0, 20.0)
    # an oblique shot spreads along the goal line by 1/cos
    n2 = NormalDist(3.0, sd / 0.5)
    assert on_target_probability(3.0, 20.0, 0.5) == pytest.approx(n2.cdf(6.86) - n2.cdf(-6.86))


def test_bad_snapshot_input_is_a_clear_error():
    with pytest.raises(ValueError, match="ball_x"):
        Snapshot(x=0.0, y=0.0, ball_x=float("nan"), ball_y=0.0)
    with pytest.raises(ValueError, match="player entry"):
        Snapshot(x=0.0, y=0.0, ball_x=0.0, ball_y=0.0, teammates=[(1, 2.0)])


def test_our_restarts_forbid_dribble_and_hold_and_indirect_kicks_do_not_shoot():
    mates = [(9, 30.0, 10.0), (7, 20.0, -10.0)]
    opps = [PlayerInfo(1, 51.0, 0.0, goalie=GOALIE), (2, 45.0, 5.0), (3, 40.0, -5.0)]
    for mode in ("free_kick_our", "kick_in_our", "corner_kick_our", "indirect_free_kick_our"):
        kinds = {a.kind for a in rank_actions(snap((38.0, 0.0), mates=mates, opps=opps, play_mode=mode))}
        assert "dribble" not in kinds and "hold" not in kinds, mode
        assert ("shoot" in kinds) == (mode != "indirect_free_kick_our"), mode
    kinds = {a.kind for a in rank_actions(snap((38.0, 0.0), mates=mates, opps=opps))}
    assert {"dribble", "hold", "shoot"} <= kinds


def test_goal_kick_never_aims_inside_our_penalty_area():
    mates = [(2, -45.0, 12.0), (6, -30.0, 5.0)]
    s = Snapshot(x=-47.5, y=9.16, ball_x=-47.0, ball_y=9.16, body=0.0, unum=1, teammates=mates,
                 opponents=[(9, -20.0, 0.0)], play_mode="goal_kick_our")
    acts = rank_actions(s)
    assert acts and all(not (a.target[0] < -36.0 and abs(a.target[1]) < 20.16) for a in acts)
    def inside(p):
        return p[0] < -36.0 and abs(p[1]) < 20.16

    assert all(not inside(a.receive_at) for a in acts if a.receive_cycle < 10_000)
    assert any(a.receiver == 6 for a in acts)


def test_anonymous_teammates_are_evaluated_separately():
    # Two team-mates without uniform numbers: the one up the pitch is open, the other is marked tightly.
    mates = [(0, 10.0, -5.0), (0, -5.0, 20.0)]
    opps = [*DEEP_DEFENCE, (5, -5.0, 18.5), (6, -6.0, 19.0)]
    a = decide_with_ball(snap((-10.0, 0.0), mates=mates, opps=opps))
    assert a.kind in ("pass", "through") and a.target[0] > 5.0
    rx, ry = a.receive_at
    assert a.receive_cycle < 30 and math.hypot(rx - 10.0, ry + 5.0) < math.hypot(rx + 5.0, ry - 20.0)


player = st.tuples(st.integers(0, 11), st.floats(-52, 52), st.floats(-33.5, 33.5), st.floats(0, 1))


@settings(max_examples=150, deadline=None)
@given(me=st.tuples(st.floats(-50, 50), st.floats(-32, 32)), bang=st.floats(-180, 180),
       body=st.floats(-180, 180), mates=st.lists(player, max_size=10), opps=st.lists(player, max_size=11),
       mode=st.sampled_from(["play_on", "free_kick_our", "kick_in_our", "goal_kick_our", "corner_kick_our"]))
def test_any_situation_gives_a_consistent_legal_action(me, bang, body, mates, opps, mode):
    bx = me[0] + 0.7 * math.cos(math.radians(bang))
    by = me[1] + 0.7 * math.sin(math.radians(bang))
    s = Snapshot(x=me[0], y=me[1], ball_x=bx, ball_y=by, body=body, teammates=mates, opponents=opps,
                 play_mode=mode)
    a = decide_with_ball(s)
    assert a.kind in ("pass", "through", "dribble", "shoot", "clear", "hold")
    assert 0.0 <= a.success <= 1.0 and -1.0 <= a.score <= GOAL_GAIN
    if a.kind == "hold":
        return
    assert 0.0 < a.speed <= 3.0
    # the kick direction points at the target
    aim = math.degrees(math.atan2(a.target[1] - by, a.target[0] - bx))
    assert a.direction == pytest.approx(aim, abs=1e-6)
    if a.kind == "shoot":
        assert a.target[0] == 52.5 and abs(a.target[1]) < 7.01
    else:
        assert abs(a.target[0]) <= 52.5 and abs(a.target[1]) <= 34.0
    same = [t for t in mates if t[0] == a.receiver]
    if a.kind in ("pass", "through") and offside_applies(mode) and a.receiver and len(same) == 1:
        assert same[0][1] <= s.offside_line  # never a pass to a receiver in an offside position
    if mode != "play_on":
        assert a.kind != "dribble"


def test_kicks_from_our_box_carry_extra_risk_and_may_go_out_over_the_touchline() -> None:
    """The same pass (teammate 12 m straight ahead, an opponent 3.5 m off the lane) is rated less safe from
    inside our penalty area than from midfield (BOX_RISK), and deep in our half a clear out over the
    nearer touchline is among the candidates."""
    from team.tactics.candidates import HALF_W, generate

    def pass_success(bx: float) -> float:
        snap = Snapshot(x=bx - 0.5, y=5.0, ball_x=bx, ball_y=5.0, body=0.0, unum=4,
                        teammates=[(6, bx + 12.0, 5.0)], opponents=[(9, bx + 6.0, 8.5)])
        return max(a.success for a in rank_actions(snap) if a.kind == "pass" and a.receiver == 6)

    assert 1.0 - pass_success(-45.0) > 2.0 * (1.0 - pass_success(-20.0))  # the risk of losing it: > twice
    snap = Snapshot(x=-45.5, y=10.0, ball_x=-45.0, ball_y=10.0, body=0.0)
    assert any(c.kind == "clear" and c.ty >= HALF_W for c in generate(snap))
    snap = Snapshot(x=-45.5, y=-10.0, ball_x=-45.0, ball_y=-10.0, body=0.0)
    assert any(c.kind == "clear" and c.ty <= -HALF_W for c in generate(snap))


def test_lookahead_prefers_the_receiver_with_a_way_forward(monkeypatch: pytest.MonkeyPatch) -> None:
    """Teammate 6, free 12 m to one side, has an open pass to a free forward (11) 22 m ahead of him, which an
    opponent in the lane denies to the ball holder; teammate 8 on the other side faces three opponents.
    The lookahead raises the pass to 6 (by his next pass), leaves the pass to 8 as it was, and never scores
    an action below its first-step value."""
    from team.tactics import decide as dm

    mates = [(6, 0.0, 12.0), (8, 0.0, -12.0), (11, 22.0, 14.0)]
    opps = [PlayerInfo(1, 50.0, 0.0, goalie=True), (2, 5.0, -12.0), (3, 4.0, -16.0), (4, 4.0, -8.0),
            (5, 12.0, 6.0), (9, 30.0, 0.0), (10, 36.0, 12.0)]
    s = Snapshot(x=-0.5, y=0.0, ball_x=0.0, ball_y=0.0, body=0.0, unum=7, teammates=mates, opponents=opps)

    def best_pass(acts: list[Action], unum: int) -> float:
        return max(a.score for a in acts if a.kind == "pass" and a.receiver == unum)

    looked = rank_actions(s)
    monkeypatch.setattr(dm, "LOOKAHEAD", 0)
    plain = rank_actions(s)
    assert not any(a.kind == "pass" and a.receiver == 11 and a.success > 0.5 for a in plain)  # lane closed
    assert best_pass(looked, 6) > best_pass(plain, 6) + 0.03
    assert best_pass(looked, 8) == pytest.approx(best_pass(plain, 8))
    assert looked[0].kind == "pass" and looked[0].receiver == 6
    by_key = {(a.kind, a.receiver, a.target): a.score for a in plain}
    assert all(a.score >= by_key[(a.kind, a.receiver, a.target)] - 1e-12 for a in looked)


@pytest.mark.parametrize("bx", [20.0, -30.0])
def test_passes_back_outside_our_third_gain_less(bx: float, monkeypatch: pytest.MonkeyPatch) -> None:
    """A pass that goes back more than BACK_MIN m scores BACK_FACTOR times what it scores without the rule
    when made outside our third (in their half its loss branch is 0: danger_at is 0 there), and the same
    with or without it from our third; forward passes are never changed."""
    from team.tactics import decide as dm

    monkeypatch.setattr(dm, "LOOKAHEAD", 0)  # the first step's value alone
    s = Snapshot(x=bx - 0.5, y=0.0, ball_x=bx, ball_y=0.0, body=0.0, unum=7,
                 teammates=[(6, bx - 10.0, 6.0), (9, bx + 10.0, -6.0)], opponents=[(9, bx + 30.0, 25.0)])

    def passes() -> dict[tuple[int, tuple[float, float]], Action]:
        return {(a.receiver, a.target): a for a in rank_actions(s) if a.kind == "pass"}

    with_rule = passes()
    monkeypatch.setattr(dm, "BACK_FACTOR", 1.0)
    plain = passes()
    assert with_rule.keys() == plain.keys() and any(r == 6 for r, _ in plain)
    for key, a in plain.items():
        back = a.receive_at[0] < bx - dm.BACK_MIN and bx > dm.BACK_FROM_X
        want = a.score * (0.85 if back else 1.0)  # BACK_FACTOR as a literal: the rule's number
        assert with_rule[key].score == pytest.approx(want, rel=1e-9), (key, back)
    assert any(a.receive_at[0] < bx - dm.BACK_MIN for a in plain.values())  # a back pass was judged


@pytest.mark.parametrize("model", MODELS)
def test_the_reason_names_the_receiver_the_action_has(model):
    """The logs carry reasons, not receivers (team.replay.hindsight reads them back): for every ranked pass
    or dribble the taker parsed from its reason is the action's receiver (0 when nobody of ours takes it);
    holds and shots name none (a clear names whoever of ours takes it first: the Action does not carry it)."""
    s = snap((-10.0, 0.0), mates=[(9, 15.0, 0.0), (6, -18.0, 15.0), (7, -5.0, -12.0)],
             opps=[*DEEP_DEFENCE, (7, -20.0, 28.0), (8, -4.0, -6.0)])
    acts = ranked(s, model)
    kicks = [a for a in acts if a.kind in ("pass", "through")]
    assert any(a.receive_cycle < NEVER for a in kicks)
    for a in acts:
        if a.kind == "clear":
            continue
        want = a.receiver if a.kind in ("pass", "through", "dribble") and a.receive_cycle < NEVER else 0
        assert reason_receiver(a.reason) == want, a.reason


def test_in_front_of_our_goal_a_pass_kept_four_times_in_five_loses_to_a_safe_hold() -> None:
    """Our centre back on our six-yard line, nobody able to reach him; the short pass to a teammate 9 m ahead
    has an opponent beside its lane (kept with p ~0.8). A ball lost there is a shot on our goal (against
    helios-base 30 of 38 goals began with its ball in our third), so keeping it beats the pass; the old loss
    weight (0.6) chose the pass."""
    s = Snapshot(x=-46.4, y=-1.3, ball_x=-45.9, ball_y=-1.3, body=0.0, unum=2,
                 teammates=[(6, -33.1, 9.6), (7, -37.1, 3.2)], opponents=[(9, -38.1, 8.7), (10, -34.7, -2.1),
                                                                         (11, -40.0, 7.5)])
    acts = rank_actions(s)
    the_pass = next(a for a in acts if a.kind == "pass" and a.receiver == 7)
    assert 0.7 < the_pass.success < 0.9  # the situation is the one the name says
    assert acts[0].kind == "hold" and acts[0].success > 0.95, acts[0]
