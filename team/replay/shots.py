"""Shots in a game log against the shot model: for every on-target shot, the cycles by which the ball beat
(or lost to) the first opponent who could stop it on its way to the goal line, and whether it went in.

The margin is the shot model's own (team.tactics.shoot: the first opponent's reach time along the ball's
path, goalie catch radius included, minus the ball's time to the line), computed from the show of the kick
with every player at his true position (team.replay.reference.snapshot_at) and the ball as it left the
foot. A shot is a final play_on kick after which the untouched ball would cross the line between the posts
(team.replay.stats.is_shot); it scored when the kicker's side scores within GOAL_WITHIN cycles. Pooled over
matches, the share of goals by margin is what the shot logistic (reach.SHOT_MARGIN_CENTER / _SCALE) should
say; calibrate() finds the logistic with the least Brier score.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from team.replay.reference import logged_kicks, snapshot_at
from team.tactics.evaluate import HALF_L, NEVER, Evaluator, InterceptFn, success_from_margin
from team.tactics.reach import skill_intercept
from team.tactics.shoot import line_race
from team.tactics.snapshot import Snapshot

GOAL_WITHIN = 60  # cycles after the kick in which a goal of the kicker's side counts as the shot's
FREE_MARGIN = 99.0  # the margin of a shot nobody can reach before the line
CENTERS = tuple(c * 0.5 for c in range(-16, 7))  # the grid calibrate() searches
SCALES = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0)


@dataclass(frozen=True)
class Shot:
    """One on-target shot: team name, cycle, distance to the goal (m), first speed, margin, goal."""

    team: str
    time: int
    distance: float
    speed: float
    margin: float
    goal: bool


ReachModel = Callable[[Snapshot], "InterceptFn | None"]


def shot_margin(snap: Snapshot, vx: float, vy: float, intercept: InterceptFn | None) -> tuple[float, float]:
    """(margin, distance to the line) of a ball kicked from the snapshot's ball at first velocity (vx, vy)
    (team frame, vx > 0): the shot model's race (team.tactics.shoot.line_race), first opponent's reach time
    minus the ball's time to x = 52.5; FREE_MARGIN if nobody reaches it, -FREE_MARGIN if it stops short."""
    bx, by = snap.ball_x, snap.ball_y
    gy = by + vy / vx * (HALF_L - bx)
    t_line, t_opp, _ = line_race(Evaluator(snap, intercept), bx, by, gy, math.hypot(vx, vy))
    dist = math.hypot(HALF_L - bx, gy - by)
    if math.isinf(t_line):
        return -FREE_MARGIN, dist
    return (FREE_MARGIN if t_opp >= NEVER else t_opp - t_line), dist


def match_shots(rcg_path: str | Path, model: ReachModel | None = skill_intercept) -> list[Shot]:
    """The on-target shots of one game log with their margins under ``model`` (None: the built-in model)."""
    frames, kicks, types, goalie, decay = logged_kicks(rcg_path)
    out: list[Shot] = []
    for lk in kicks:
        if lk.theirs != "shoot" or lk.k < 1:
            continue
        before, after = frames[lk.k - 1], frames[lk.k]
        left = lk.slot < 11
        sign = 1.0 if left else -1.0
        vx, vy = sign * after.ball[2] / decay, sign * after.ball[3] / decay
        if vx <= 0.0:
            continue
        snap = snapshot_at(before, lk.slot, types, goalie)
        margin, dist = shot_margin(snap, vx, vy, None if model is None else model(snap))
        score = before.score_l if left else before.score_r
        goal = any((f.score_l if left else f.score_r) > score for f in frames[lk.k: lk.k + GOAL_WITHIN])
        team = (before.team_l if left else before.team_r) or ("left" if left else "right")
        out.append(Shot(team, before.time, dist, math.hypot(vx, vy), margin, goal))
    return out


def brier(shots: Sequence[Shot], center: float, scale: float) -> float:
    """Mean squared error of success_from_margin(margin, center, scale) against the goals."""
    return sum((success_from_margin(s.margin, center, scale) - s.goal) ** 2 for s in shots) / len(shots)


def calibrate(shots: Sequence[Shot]) -> tuple[float, float, float]:
    """(center, scale, Brier) of the grid's logistic with the least Brier score on the shots."""
    if not shots:
        raise ValueError("no on-target shots to calibrate")
    return min(((c, s, brier(shots, c, s)) for c in CENTERS for s in SCALES), key=lambda r: r[2])


BINS = ((-math.inf, -6.0), (-6.0, -4.0), (-4.0, -2.0), (-2.0, 0.0), (0.0, FREE_MARGIN),
        (FREE_MARGIN, math.inf))


def format_shots(shots: Iterable[Shot], current: tuple[float, float], passes: tuple[float, float]) -> str:
    """Per team: shots and goals by margin, and the Brier score of the current shot logistic, of the pass
    logistic and of the best fit."""
    shots = list(shots)
    lines = []
    for team in sorted({s.team for s in shots}):
        rs = [s for s in shots if s.team == team]
        goals = sum(s.goal for s in rs)
        lines.append(f"{team}: {len(rs)} on-target shots, {goals} goals ({goals / len(rs):.2f}), median "
                     f"distance {sorted(s.distance for s in rs)[len(rs) // 2]:.1f} m")
        for lo, hi in BINS:
            sel = [s for s in rs if lo <= s.margin < hi]
            if sel:
                name = "nobody reaches it" if lo >= FREE_MARGIN else f"margin {lo:g}..{hi:g}"
                p = sum(success_from_margin(s.margin, *current) for s in sel) / len(sel)
                goals = sum(s.goal for s in sel)
                lines.append(f"  {name:22s} {len(sel):4d} shots {goals:4d} goals  model p {p:.2f}")
        c, sc, b = calibrate(rs)
        lines.append(f"  Brier: shot logistic ({current[0]:g}, {current[1]:g}) {brier(rs, *current):.3f}, "
                     f"pass logistic ({passes[0]:g}, {passes[1]:g}) {brier(rs, *passes):.3f}, "
                     f"best fit ({c:g}, {sc:g}) {b:.3f}")
    return "\n".join(lines)
