"""Goalie: stand on the ball-goal line at a depth that covers the near post, catch what is catchable.

Catch area (doc §5.4): a rectangle along body + D, 0..l long (l = 1.2 for stretch 1), |y| <= 0.5; D is clamped
to [-90, 90]; only in play_on, in our penalty area, outside the 5-cycle ban, never a teammate's pass.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from team.body import DEFAULT_BODY, BodyParams, step_dash, turn_actual, turn_moment_for
from team.geometry import RAD, normalize_angle
from team.landmarks import GOAL_HALF_WIDTH, PENALTY_HALF_WIDTH, PENALTY_X

GOAL_X = -52.5
POST_Y = GOAL_HALF_WIDTH
AREA_X = -PENALTY_X
AREA_Y = PENALTY_HALF_WIDTH
CATCH_LEN = 1.2
CATCH_HALF_W = 0.5
CATCH_SAFETY = 0.04  # m kept inside the catch rectangle, near edge too (noise; a miss costs only the ban)
CATCH_BAN = 5
GUARD_REACH = 2.4  # m the goalie covers before a shot from close range arrives (catch 1.2 + 2 cycles' run)
MIN_DEPTH = 1.0  # m in front of the goal line at least ...
MAX_OUT = 5.0  # ... and at most, so that a dribbler cannot walk round him (ball far away) ...
NEAR_OUT = 1.5  # ... and at most this when a shot can come (ball within NEAR_BALL_DIST of the goal)
NEAR_BALL_DIST = 20.0  # m from the goal centre; the limit grows linearly to MAX_OUT over the next 10 m
BALL_DECAY = 0.94
SHOT_MARGIN = 0.5  # m outside a post that still counts as on target (noise)
BLOCK_REACH = 0.95  # m: a ball this near (inside the kickable area) can be kicked away if not caught
GUARD_TOLERANCE = 0.5  # m: at his guard point the goalie only turns to face the ball
SIDESTEP_MAX = 4.0  # m: nearer guard points are reached stepping sideways/back, facing the ball
GUARD_TURN = 75.0  # deg off the ball (towards the far post) that the waiting goalie's body points
GUARD_KEEP_Y = 4.0  # m: a ball this near the centre line keeps the goalie's current side
FACE_SLACK = 40.0  # deg: more off his guard body direction than this, the goalie turns to it ...
TURN_BALL_DIST = 15.0  # ... when the ball is farther than this (no shot can come in the cycle he turns)
KICK_SPOT = (-40.0, 13.0)  # inside our penalty area (x < -36, |y| < 20.16), |y| mirrored to the free side
BLOCK_SPEED = 0.8  # m a cycle the goalie covers on the way to a shot's path (accelerating from rest)
LEAVE_REACH = 1.3  # m (the catch rectangle's far corner): a ball this near our goalie is his to catch ...
LEAVE_CONF = 0.5  # ... when he is seen well enough


def in_our_area(x: float, y: float, margin: float = 0.0) -> bool:
    """Inside our penalty area (shrunk by ``margin``)."""
    return x < AREA_X - margin and abs(y) < AREA_Y - margin and x > GOAL_X - 1.0


def catch_dir(x: float, y: float, body: float, ball: tuple[float, float]) -> float | None:
    """The catch direction D (relative to the body) that puts the ball inside the catch rectangle, or None
    when it is out of catch reach. Up to the rectangle's length the ball goes on its axis; beyond it (up to
    the far corner, sqrt(l^2 + w^2/4) = 1.3 m) the rectangle is aimed past the ball so that the ball lies at
    its end beside the axis: shots at 1.22 m went in past our goalie."""
    dx, dy = ball[0] - x, ball[1] - y
    d = math.hypot(dx, dy)
    along_max, half_w = CATCH_LEN - CATCH_SAFETY, CATCH_HALF_W - CATCH_SAFETY
    if d > math.hypot(along_max, half_w):
        return None
    rel = normalize_angle(math.atan2(dy, dx) * RAD - body) if d > 0.0 else 0.0
    offset = 0.0 if d <= along_max else math.degrees(math.acos(along_max / d))
    best = None
    for cand in (rel - offset, rel + offset):
        cand = normalize_angle(cand)
        if abs(cand) > 90.0:
            cand = math.copysign(90.0, cand)
        # the ball in the rectangle's frame for this direction
        a = math.radians(rel - cand)
        along, lateral = d * math.cos(a), d * math.sin(a)
        inside = CATCH_SAFETY - 1e-9 <= along <= along_max + 1e-9 and abs(lateral) <= half_w + 1e-9
        if inside and (best is None or abs(cand) < abs(best)):
            best = cand
    return best


def leave_to_goalie(ball: tuple[float, float], mates: Iterable[Any], catch_allowed: bool) -> bool:
    """A field player with the ball at his feet leaves it to our goalie: the ball is in our penalty area
    within the goalie's catch rectangle (catch_dir from his seen body; LEAVE_REACH when his body is unseen)
    and catching it would not be a back pass. A defender kicked the ball in the very cycle our goalie
    caught it (the server ran the kick first: a back pass, an indirect free kick in our box and a goal;
    helios halves, session 10)."""
    if not catch_allowed or not in_our_area(ball[0], ball[1]):
        return False
    for t in mates:
        if not getattr(t, "goalie", False) or t.conf < LEAVE_CONF:
            continue
        body = getattr(t, "body", None)
        if body is None:  # his body direction unseen: the catch rectangle's reach in any direction
            if math.hypot(t.x - ball[0], t.y - ball[1]) <= LEAVE_REACH:
                return True
        elif catch_dir(t.x, t.y, body, ball) is not None:
            return True
    return False


def _dash_run(x: float, y: float, vx: float, vy: float, body: float, theta: float, k: int, effort: float,
              p: BodyParams) -> tuple[float, float]:
    """Position after k full dashes in direction theta (relative to body), by the body model's step."""
    for _ in range(k):
        x, y, vx, vy = step_dash(x, y, vx, vy, body, p.max_dash_power, theta, effort, p)
    return x, y


def _stops_it(x: float, y: float, body: float, ball: tuple[float, float], reach: float) -> bool:
    return catch_dir(x, y, body, ball) is not None or math.hypot(ball[0] - x, ball[1] - y) <= reach


def block_dash(x: float, y: float, vx: float, vy: float, body: float, path: list[tuple[float, float]],
               effort: float = 1.0, p: BodyParams = DEFAULT_BODY,
               reach: float = BLOCK_REACH) -> tuple[str, tuple[float, float]] | None:
    """(command, aim point) that brings the goalie where he can stop one of the shot's sampled positions
    (path[k-1] is where the ball is k cycles on): dashing straight at it without turning (v19 dashes in any
    direction; our goalie turned while shots went by 1.6-2 m from him), or, when that cannot make it, one
    turn to face it and then dashes. Stopped: catchable there (in front of him) or within kicking ``reach``.
    The earliest position wins; None when none can be reached."""
    for k, ball in enumerate(path, start=1):
        bx, by = ball
        theta = normalize_angle(math.atan2(by - (y + vy), bx - (x + vx)) * RAD - body)
        px, py = _dash_run(x, y, vx, vy, body, theta, k, effort, p)
        if _stops_it(px, py, body, ball, reach):
            return f"(dash {p.max_dash_power:g} {round(theta):d})", ball
        if k >= 2:  # turn now (inertia shrinks it while moving), dash k - 1 times facing the ball
            turned = normalize_angle(body + turn_actual(theta, math.hypot(vx, vy), p.inertia_moment))
            tx, ty, tvx, tvy = x + vx, y + vy, vx * p.player_decay, vy * p.player_decay
            th2 = normalize_angle(math.atan2(by - (ty + tvy), bx - (tx + tvx)) * RAD - turned)
            px, py = _dash_run(tx, ty, tvx, tvy, turned, th2, k - 1, effort, p)
            if _stops_it(px, py, turned, ball, reach):
                return f"(turn {turn_moment_for(theta, math.hypot(vx, vy), p.inertia_moment):.4g})", ball
    return None


def kick_spot(ball: tuple[float, float], opponents: list[tuple[float, float]]) -> tuple[float, float]:
    """Where the goalie moves with a caught ball before his free kick: the side of our penalty area
    (KICK_SPOT) with fewer opponents within 20 m, the ball's side on a tie. Kicking from where he caught it,
    on the goal line, a field player's short pass from there was cut out in front of our goal."""
    sx, sy = KICK_SPOT
    crowd = {side: sum(1 for ox, oy in opponents if math.hypot(ox - sx, oy - side * sy) < 20.0)
             for side in (-1.0, 1.0)}
    if crowd[-1.0] == crowd[1.0]:
        side = 1.0 if ball[1] >= 0.0 else -1.0
    else:
        side = -1.0 if crowd[-1.0] < crowd[1.0] else 1.0
    return (sx, side * sy)


def guard_body(x: float, y: float, body: float, ball: tuple[float, float]) -> float:
    """The body direction the goalie waits in: GUARD_TURN off the ball towards the far post, so that dashes
    along the goal mouth run at full (forward) or back-dash rate instead of the side rate. Of a grid of shots
    from our box (block_dash, doc physics, seen one cycle late) he stops 0.82 of them, 0.78 facing the
    ball. A ball within GUARD_KEEP_Y of the centre line keeps the side nearer his current body (no turn
    each time it crosses)."""
    ang = math.atan2(ball[1] - y, ball[0] - x) * RAD
    if abs(ball[1]) > GUARD_KEEP_Y:
        return normalize_angle(ang - math.copysign(GUARD_TURN, ball[1]))
    a, b = normalize_angle(ang - GUARD_TURN), normalize_angle(ang + GUARD_TURN)
    return a if abs(normalize_angle(a - body)) <= abs(normalize_angle(b - body)) else b


def guard_step(x: float, y: float, vx: float, vy: float, body: float, target: tuple[float, float],
               ball: tuple[float, float], power: float, tolerance: float = GUARD_TOLERANCE) -> str | None:
    """The goalie's move to a near guard point keeping his guard body direction (guard_body): a step by an
    omni-directional dash, a turn to that direction when he is at his point (or the ball is far enough away
    to spare the cycle). None when the point is far: run there (turn, dash) instead.
    At helios' goals our goalie's body pointed 70-110 degrees off the ball when the shot came (he had
    walked along his line body first, towards the shot) and he turned while it went by."""
    tx, ty = target
    gap = math.hypot(tx - (x + vx), ty - (y + vy))
    if gap > SIDESTEP_MAX:
        return None
    err = normalize_angle(guard_body(x, y, body, ball) - body)
    far_ball = math.hypot(ball[0] - x, ball[1] - y) > TURN_BALL_DIST
    if gap <= tolerance or (abs(err) > FACE_SLACK and far_ball):
        if abs(err) < 3.0:
            return "(turn 0)"
        return f"(turn {turn_moment_for(err, math.hypot(vx, vy)):.4g})"
    theta = normalize_angle(math.atan2(ty - (y + vy), tx - (x + vx)) * RAD - body)
    return f"(dash {max(power, 0.0):.4g} {round(theta):d})"


def max_out(ball: tuple[float, float]) -> float:
    """How far (along x) in front of the goal line the goalie may stand: NEAR_OUT when a shot can come.
    Replaying helios' 65 goals of ten halves (block_dash from the goalie's state at the kick) and a grid of
    shots detected one cycle late: 1.5 m out the goalie stops 75 % of the shots at our box (2 cycles late:
    61 %) against 68 % (46 %) at the old 5 m; out there the ball is on him before he has moved."""
    dist = math.hypot(ball[0] - GOAL_X, ball[1])
    w = min(max((dist - NEAR_BALL_DIST) / 10.0, 0.0), 1.0)
    return NEAR_OUT + (MAX_OUT - NEAR_OUT) * w


def guard_point(ball: tuple[float, float], reach: float = GUARD_REACH) -> tuple[float, float]:
    """Where the goalie waits: on the bisector of the angle the goal mouth makes at the ball, as near the ball
    as it takes to have both shot lines (ball -> post) within ``reach``, but between MIN_DEPTH and
    ``max_out(ball)`` in front of the goal line. Shots from 6-8 m beside the goal went in past a goalie
    who stood 2 m out near the near post (6 m from the far-post line). Depths are along x."""
    bx, by = ball
    if bx < GOAL_X + MIN_DEPTH + 0.5:  # on (or behind) our goal line: guard the near post
        return (GOAL_X + MIN_DEPTH, max(-POST_Y + 0.5, min(POST_Y - 0.5, by)))
    a_top = math.atan2(POST_Y - by, GOAL_X - bx)
    a_bot = math.atan2(-POST_Y - by, GOAL_X - bx)
    spread = normalize_angle((a_top - a_bot) * RAD) / RAD
    mid = a_bot + spread / 2.0
    cx, cy = math.cos(mid), math.sin(mid)  # unit vector ball -> goal along the bisector (cx < 0)
    nearest = (bx - GOAL_X - MIN_DEPTH) / -cx  # distance along the bisector to x = GOAL_X + MIN_DEPTH
    farthest = (bx - GOAL_X - max_out(ball)) / -cx  # ... and to the largest depth
    half = abs(spread) / 2.0
    d = reach / math.sin(half) if half > 1e-6 else nearest
    d = max(farthest, min(d, nearest))
    return (bx + cx * d, max(-POST_Y, min(POST_Y, by + cy * d)))  # a ball beside the goal: the near post


def shot_path(ball: tuple[float, float], vel: tuple[float, float], decay: float = BALL_DECAY,
              horizon: int = 30) -> list[tuple[float, float]] | None:
    """The ball's free-rolling positions (1, 2, ... cycles ahead) up to our goal line when it is heading
    between our posts (a shot on target), else None."""
    x, y = ball
    vx, vy = vel
    if vx >= -0.3:
        return None
    path = []
    for _ in range(horizon):
        nx, ny = x + vx, y + vy
        if nx <= GOAL_X:
            t = (x - GOAL_X) / (x - nx)
            cross_y = y + (ny - y) * t
            return path if abs(cross_y) <= POST_Y + SHOT_MARGIN and path else None
        path.append((nx, ny))
        x, y, vx, vy = nx, ny, vx * decay, vy * decay
    return None


def block_point(x: float, y: float, path: list[tuple[float, float]], speed: float = BLOCK_SPEED,
                reach: float = CATCH_LEN) -> tuple[float, float]:
    """The first point of a shot's path that the goalie at (x, y) can get within ``reach`` of in time
    (running ``speed`` m a cycle), else the last one before the goal line."""
    for k, (px, py) in enumerate(path, start=1):
        if math.hypot(px - x, py - y) - reach <= speed * k:
            return (px, py)
    return path[-1]
