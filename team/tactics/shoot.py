"""Shots: the chance a kick towards a point of the goal mouth goes in, and the best such point.

The ball must cross the goal line (x = 52.5) between the posts (y = +-7.01) before any opponent (the goalie
with his catch radius included) can reach it; kick and motion noise spread the crossing point with a standard
deviation growing with distance.
"""

from __future__ import annotations

import math

from team.tactics.candidates import BALL_SPEED_MAX, GOAL_POST_Y, SHOT_POINTS, kick_accel, max_speed_along
from team.tactics.evaluate import HALF_L, NEVER, Evaluator, InterceptFn, cycles_to_travel
from team.tactics.snapshot import Snapshot

POST_MARGIN = 0.15  # the ball (r = 0.085) must pass inside the post
SPREAD_BASE, SPREAD_PER_M = 0.1, 0.03  # sd (m) across the flight path: base + per metre of flight
MIN_APPROACH = 0.3  # |cos| of the angle between the shot and the goal-line normal: no shots along the line


def on_target_probability(gy: float, dist: float, approach: float = 1.0) -> float:
    """P(the ball crosses between the posts) when aimed at y = gy from dist metres: normal spread across the
    path, stretched along the goal line by 1/approach (approach = |cos| of the angle to the line's normal)."""
    sd = (SPREAD_BASE + SPREAD_PER_M * dist) / max(approach, 1e-3)
    hi = (GOAL_POST_Y - POST_MARGIN - gy) / (sd * math.sqrt(2.0))
    lo = (-GOAL_POST_Y + POST_MARGIN - gy) / (sd * math.sqrt(2.0))
    return max(0.0, 0.5 * (math.erf(hi) - math.erf(lo)))


def line_race(ev: Evaluator, bx: float, by: float, gy: float, v0: float) -> tuple[float, float, int]:
    """(the ball's time to the line, the first opponent's reach time, his unum) for a kick at first speed v0
    from (bx, by) at (52.5, gy) (bx < 52.5, v0 > 0): the shot model's race, which the shot logistic turns
    into P(no opponent stops it); (inf, NEVER, 0) when the ball stops short, (t, NEVER, 0) when nobody
    reaches it in time."""
    dx, dy = HALF_L - bx, gy - by
    dist = math.hypot(dx, dy)
    t_line = cycles_to_travel(dist, v0, ev.decay)
    if math.isinf(t_line):
        return t_line, NEVER, 0
    t_opp, who = ev.first_of(ev.shot_opps, bx, by, dx / dist, dy / dist, v0, max(1, math.ceil(t_line)))
    return t_line, t_opp, (0 if t_opp >= NEVER else who)


def shot_success(ev: Evaluator, bx: float, by: float, gy: float, v0: float,
                 delay: float = 0.0) -> tuple[float, int, int]:
    """(P(goal), cycles to the line, first blocking opponent unum or 0) for a kick at first speed v0 from
    (bx, by) aimed at (52.5, gy); the ball leaves `delay` cycles late (a multi-kick shot), which the
    opponents gain."""
    dx, dy = HALF_L - bx, gy - by
    if dx <= 0.0 or v0 <= 0.0:
        return 0.0, NEVER, 0
    dist = math.hypot(dx, dy)
    ux = dx / dist
    if ux < MIN_APPROACH:  # (no race run: a shot along the line cannot go in)
        t_line = cycles_to_travel(dist, v0, ev.decay)
        return 0.0, (NEVER if math.isinf(t_line) else max(1, math.ceil(t_line))), 0
    t_line, t_opp, who = line_race(ev, bx, by, gy, v0)
    if math.isinf(t_line):
        return 0.0, NEVER, 0
    p_free = 1.0 if t_opp >= NEVER else ev.shot_success(t_opp - delay - t_line)
    return p_free * on_target_probability(gy, dist, ux), max(1, math.ceil(t_line)), who


def best_shot(snap: Snapshot, intercept: InterceptFn | None = None,
              points: tuple[float, ...] = SHOT_POINTS) -> tuple[float, float, float] | None:
    """(goal y, P(goal), first speed) of the best point across the goal mouth, None when no point is
    reachable with one kick."""
    ev = Evaluator(snap, intercept)
    accel = kick_accel(snap)
    best = None
    for gy in points:
        dx, dy = HALF_L - snap.ball_x, gy - snap.ball_y
        d = math.hypot(dx, dy)
        if d < 1e-6:
            continue
        v0 = min(BALL_SPEED_MAX, max_speed_along(dx / d, dy / d, accel, snap.ball_vx, snap.ball_vy))
        p, _, _ = shot_success(ev, snap.ball_x, snap.ball_y, gy, v0)
        if best is None or p > best[1]:
            best = (gy, p, v0)
    return best
