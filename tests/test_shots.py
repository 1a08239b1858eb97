"""The shot calibration (team.replay.shots, reach.SHOT_MARGIN_*): margins against a brute-force ball-step
oracle, the fit against shots drawn from a known logistic, the game log's own score, and the shot model's
verdict on a shot past a goalie at the near post against what helios' such shots did."""

from __future__ import annotations

import math
import random
from pathlib import Path

import pytest
from test_tactics_decide import ranked, snap
from test_tactics_evaluate import brute_first

from team.replay import shots as S
from team.replay.rcg import read_rcg
from team.tactics import reach as RM
from team.tactics.evaluate import Evaluator, cycles_to_travel, success_from_margin
from team.tactics.snapshot import PlayerInfo, Snapshot

REGRESSION = Path(__file__).parent / "data" / "regression" / "delaunayfc-vs-helios.rcg.gz"


def test_shot_margin_is_the_first_reach_minus_the_time_to_the_line() -> None:
    """Built-in model: the goalie's first reach by stepping the ball (brute force) minus the ball's time to
    x = 52.5 along the same path; a shot nobody reaches has FREE_MARGIN."""
    keeper = PlayerInfo(1, 50.0, 1.0, 1.0, goalie=True)
    s = Snapshot(x=39.5, y=-4.0, ball_x=40.0, ball_y=-4.0, opponents=(keeper,))
    vx, vy = 2.6, 0.5
    margin, dist = S.shot_margin(s, vx, vy, None)
    v0 = math.hypot(vx, vy)
    gy = -4.0 + vy / vx * 12.5
    assert dist == pytest.approx(math.hypot(12.5, gy + 4.0))
    t_line = cycles_to_travel(dist, v0)
    r = Evaluator(s).shot_opps[0]
    first = brute_first(r, 40.0, -4.0, vx / v0, vy / v0, v0, math.ceil(t_line))
    assert margin == pytest.approx(first - t_line)
    far = PlayerInfo(1, 51.5, 30.0, 1.0, goalie=True)  # seen 30 m off: no goalie is assumed in the mouth
    free = Snapshot(x=39.5, y=-4.0, ball_x=40.0, ball_y=-4.0, opponents=(far,))
    assert S.shot_margin(free, vx, vy, None)[0] == S.FREE_MARGIN


def test_calibrate_recovers_the_logistic_the_goals_were_drawn_from() -> None:
    rng = random.Random(7)
    shots = []
    for i in range(4000):
        m = rng.uniform(-9.0, 5.0)
        goal = rng.random() < success_from_margin(m, -2.0, 1.5)
        shots.append(S.Shot("T", i, 12.0, 2.5, m, goal))
    c, sc, b = S.calibrate(shots)
    assert abs(c + 2.0) <= 0.5 and abs(sc - 1.5) <= 0.5
    assert b <= S.brier(shots, 0.9, 1.0)
    with pytest.raises(ValueError):
        S.calibrate([])


def test_the_regression_log_has_its_goal_as_an_on_target_shot() -> None:
    """The log's score (the server's own count) against the shots found: helios' one goal came from one."""
    last = list(read_rcg(REGRESSION).frames())[-1]
    shots = S.match_shots(REGRESSION)
    for team, score in ((last.team_l, last.score_l), (last.team_r, last.score_r)):
        assert sum(s.goal for s in shots if s.team == team) <= score
    assert last.score_r == 1 and sum(s.goal for s in shots if s.team == last.team_r) == 1
    text = S.format_shots(shots, (RM.SHOT_MARGIN_CENTER, RM.SHOT_MARGIN_SCALE), (0.9, 1.0))
    assert text.startswith(f"{last.team_r}: 1 on-target shots, 1 goals")


def test_a_shot_past_a_goalie_at_the_near_post_is_rated_as_such_shots_went_in() -> None:
    """A shot from (38.5, -6) with the goalie 2 m off the centre towards it: the goalie gets to the ball's
    path before the line (margin -4..0), where 4 of 9 on-target helios shots went in (8 helios-vs-helios
    halves, session 30). The shot logistic rates it 0.3-0.6; the pass logistic it replaced gave 0.09."""
    keeper = PlayerInfo(1, 50.5, -2.0, goalie=True)
    s = snap((38.0, -6.0), mates=[(9, 20.0, 10.0)], opps=[keeper, (5, 20.0, -20.0)])
    best = max(a.success for a in ranked(s, "skill") if a.kind == "shoot")
    assert 0.3 < best < 0.6
