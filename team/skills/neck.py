"""Neck control: keep the ball inside the view cone, scan when it is lost.

The neck command is applied in the same step as the body command, so the target is computed from the body
angle and position predicted after this cycle's body command.
"""

from __future__ import annotations

import math

from team.body import turn_actual
from team.geometry import RAD, normalize_angle
from team.world.world_model import WorldModel, split_commands

MAX_NECK = 90.0
LOST_CONF = 0.25  # below this ball confidence we scan


def body_relative(px: float, py: float, sx: float, sy: float, body: float) -> float:
    """Direction (deg, -180..180) of (px, py) seen from (sx, sy), relative to the body angle `body`: the neck
    angle that looks at it, before the neck's limits."""
    return normalize_angle(math.atan2(py - sy, px - sx) * RAD - body)


def neck_turn_to(px: float, py: float, sx: float, sy: float, body: float, neck: float,
                 max_neck: float = MAX_NECK) -> float:
    """turn_neck moment pointing the head at (px, py) from (sx, sy) with body `body`, within range."""
    target = min(max(body_relative(px, py, sx, sy, body), -max_neck), max_neck)
    return target - neck


def predicted_body(wm: WorldModel, body_cmd: str | None) -> float:
    """Body angle after this cycle's body command (noise-free turn model)."""
    body = wm.body
    if body_cmd:
        for name, args in split_commands(body_cmd):
            if name == "turn" and args:
                p = wm.body_params
                body = normalize_angle(body + turn_actual(float(args[0]), math.hypot(wm.vx, wm.vy),
                                                          p.inertia_moment, p.max_moment))
    return body


def scan_neck(wm: WorldModel, body: float) -> float:
    """turn_neck moment of a sweep between the neck limits, one view-cone step per see period."""
    period = {"narrow": 1, "normal": 2, "wide": 3}.get(wm.view_width, 2)
    phase = (wm.cycle // period) % 2
    target = MAX_NECK if phase == 0 else -MAX_NECK
    return target - wm.neck


def look_at_ball(wm: WorldModel, body_cmd: str | None = None, min_turn: float = 0.5) -> str | None:
    """`(turn_neck A)` keeping the ball in view next cycle, a scan step when the ball is lost, or None."""
    body = predicted_body(wm, body_cmd)
    if wm.ball_conf < LOST_CONF:
        a = scan_neck(wm, body)
    else:
        bx, by = wm.ball_future(1)
        a = neck_turn_to(bx, by, wm.x + wm.vx, wm.y + wm.vy, body, wm.neck)
    if abs(a) < min_turn:
        return None
    return f"(turn_neck {round(a, 1):g})"


def look_at(wm: WorldModel, px: float, py: float, body_cmd: str | None = None,
            min_turn: float = 0.5) -> str | None:
    """`(turn_neck A)` pointing the head at the own-frame point (px, py) next cycle, or None if it does."""
    body = predicted_body(wm, body_cmd)
    a = neck_turn_to(px, py, wm.x + wm.vx, wm.y + wm.vy, body, wm.neck)
    if abs(a) < min_turn:
        return None
    return f"(turn_neck {round(a, 1):g})"
