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
    """Where the goalie waits: on the segment from the goal centre (shifted a little to the near post) to the
    ball, further out the further away the ball is (30 % of its distance, 1.5 .. 6 m): close to a shooter he
    narrows the angle, against a far ball he covers the space behind the defence. Kept within 1 m of the
    posts' y range and in front of the goal line."""
    bx, by = ball
    aim_y = math.copysign(min(POST_Y * 0.3, abs(by) * 0.1), by)
    ux, uy = bx - GOAL_X, by - aim_y
    dist = math.hypot(ux, uy)
    depth = min(6.0, max(1.5, 0.3 * dist))
    if dist < 1e-6:
        return (GOAL_X + depth, 0.0)
    px, py = GOAL_X + ux / dist * depth, aim_y + uy / dist * depth
    px = max(px, GOAL_X + 1.0)
    return (px, max(-POST_Y - 1.0, min(POST_Y + 1.0, py)))
