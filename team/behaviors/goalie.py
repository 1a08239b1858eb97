"""Goalie: stand on the ball-goal line at a depth that covers the near post, catch what is catchable.

Catch area (doc §5.4): a rectangle along body + D, 0..l long (l = 1.2 for stretch 1), |y| <= 0.5; D is clamped
to [-90, 90]; only in play_on, in our penalty area, outside the 5-cycle ban, never a teammate's pass.
"""

from __future__ import annotations

import math

from team.geometry import RAD, normalize_angle

GOAL_X = -52.5
POST_Y = 7.01
AREA_X = -52.5 + 16.5
AREA_Y = 20.16
CATCH_LEN = 1.2
CATCH_HALF_W = 0.5
CATCH_SAFETY = 0.12  # m kept inside the catch rectangle (position noise)
CATCH_BAN = 5


def in_our_area(x: float, y: float, margin: float = 0.0) -> bool:
    """Inside our penalty area (shrunk by ``margin``)."""
    return x < AREA_X - margin and abs(y) < AREA_Y - margin and x > GOAL_X - 1.0


def catch_dir(x: float, y: float, body: float, ball: tuple[float, float]) -> float | None:
    """The catch direction D (relative to the body) that puts the ball on the catch rectangle's axis, or None
    when the ball is out of catch reach (farther than the length, or behind: |D| > 90)."""
    dx, dy = ball[0] - x, ball[1] - y
    d = math.hypot(dx, dy)
    if d > CATCH_LEN - CATCH_SAFETY:
        return None
    rel = normalize_angle(math.atan2(dy, dx) * RAD - body) if d > 1e-6 else 0.0
    if abs(rel) > 90.0:
        # clamped to +-90: the ball is still caught when its lateral offset fits in the half width
        clamped = math.copysign(90.0, rel)
        lateral = d * math.sin(math.radians(rel - clamped))
        along = d * math.cos(math.radians(rel - clamped))
        if along < CATCH_SAFETY or abs(lateral) > CATCH_HALF_W - CATCH_SAFETY:
            return None
        return clamped
    return rel


def guard_point(ball: tuple[float, float]) -> tuple[float, float]:
    """Where the goalie waits: on the segment goal centre -> ball, 2 .. 5 m out, shifted to the near post
    when the ball is wide; kept inside the goal area's depth and between the posts (+1 m)."""
    bx, by = ball
    dx, dy = bx - GOAL_X, by
    dist = math.hypot(dx, dy)
    depth = min(5.0, max(2.0, 0.1 * dist + 1.0))
    if dist < 1e-6:
        return (GOAL_X + depth, 0.0)
    # aim point between the goal centre and the near post, more to the post the wider the angle
    aim_y = math.copysign(min(POST_Y * 0.5, abs(by) * 0.15), by)
    ax, ay = GOAL_X, aim_y
    ux, uy = bx - ax, by - ay
    n = math.hypot(ux, uy) or 1.0
    px, py = ax + ux / n * depth, ay + uy / n * depth
    px = max(px, GOAL_X + 1.0)
    return (min(px, GOAL_X + 8.0), max(-POST_Y - 1.0, min(POST_Y + 1.0, py)))
