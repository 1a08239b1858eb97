"""Hold the ball: one kick that parks it inside the own kickable area as far as possible from the opponents.

Candidates are the kick planner's grid points (relative to the player at the next cycle, between the collision
circle and the kickable edge, with a safety margin). A point is usable when one kick can put the ball there
(|w - v| <= the kick's capacity, |w| <= 3.0, w = point - ball_rel + player_vel). Its score is the distance to
the nearest opponent's predicted position at the next cycle; the ball's drift afterwards (0.94 w) counts
against points it would leave the kickable area from. None = keep it as it is (no kick needed).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from team.geometry import DEG
from team.skills.kick import SAFETY, _grid, kick_command, kick_params, kick_rate

_KEEP_BONUS = 0.1  # metres of opponent distance a kick must gain over not kicking
_DRIFT_PENALTY = 1.0  # score penalty per metre the ball would drift out of the kickable area the cycle after


def hold_kick(
    ball_pos: Sequence[float],
    ball_vel: Sequence[float],
    player_pos: Sequence[float],
    player_vel: Sequence[float],
    body: float,
    opponents: Iterable[Any],
    ptype: Any = None,
    *,
    safety: float = SAFETY,
) -> str | None:
    """`(kick P D)` moving the ball to the safest spot of the kickable area, or None when not kicking is as
    good (or the ball is not kickable). Opponents: tracks with x, y (and vx, vy)."""
    kp = kick_params(ptype)
    bx, by, bvx, bvy = (float(v) for v in (*ball_pos, *ball_vel))
    px, py, pvx, pvy = (float(v) for v in (*player_pos, *player_vel))
    if not math.isfinite(bx + by + bvx + bvy + px + py + pvx + pvy + body):
        raise ValueError(f"hold_kick: non-finite input ball=({bx}, {by}, {bvx}, {bvy}) "
                         f"player=({px}, {py}, {pvx}, {pvy}) body={body}")
    rx, ry = bx - px, by - py
    rate = kick_rate(rx, ry, body, kp)
    if rate <= 0.0:
        return None
    amax = min(kp.max_power * rate, kp.accel_max)
    opp = [(t.x + getattr(t, "vx", 0.0), t.y + getattr(t, "vy", 0.0)) for t in opponents]
    npx, npy = px + pvx, py + pvy  # player at the next cycle
    pv1x, pv1y = pvx * kp.player_decay, pvy * kp.player_decay
    edge = kp.kickable_area - safety

    def score(gx: np.ndarray, gy: np.ndarray, wx: np.ndarray, wy: np.ndarray) -> np.ndarray:
        ax, ay = npx + gx, npy + gy  # absolute ball position at the next cycle
        near = np.full(gx.shape, 50.0)
        for ox, oy in opp:
            near = np.minimum(near, np.hypot(ax - ox, ay - oy))
        drift = np.hypot(gx + wx * kp.ball_decay - pv1x, gy + wy * kp.ball_decay - pv1y) - edge
        return near - _DRIFT_PENALTY * np.maximum(drift, 0.0)

    # Not kicking: where the ball will be anyway.
    kx, ky = rx + bvx - pvx, ry + bvy - pvy
    keep_ok = kp.collide_dist + 0.02 < math.hypot(kx, ky) <= edge
    keep = float(score(np.array([kx]), np.array([ky]), np.array([bvx]), np.array([bvy]))[0]) if keep_ok \
        else -math.inf

    g = _grid(kp, safety)
    c, s = math.cos(body * DEG), math.sin(body * DEG)
    gbx, gby = g.rad * np.cos(g.ang * DEG), g.rad * np.sin(g.ang * DEG)
    gx, gy = gbx * c - gby * s, gbx * s + gby * c
    wx, wy = gx - rx + pvx, gy - ry + pvy
    ok = (np.hypot(wx - bvx, wy - bvy) <= amax) & (np.hypot(wx, wy) <= kp.speed_max)
    if not ok.any():
        return None
    sc = np.where(ok, score(gx, gy, wx, wy) - 1e-3 * np.hypot(wx, wy), -np.inf)
    i = int(np.argmax(sc))
    if sc[i] < keep + _KEEP_BONUS:
        return None
    ax, ay = float(wx[i]) - bvx, float(wy[i]) - bvy
    power = math.hypot(ax, ay) / rate
    direction = (math.atan2(ay, ax) / DEG - body + 180.0) % 360.0 - 180.0
    return kick_command(min(power, kp.max_power), direction)


def hold_world(world: Any, **kw: Any) -> str | None:
    """hold_kick from a WorldModel against its opponent tracks."""
    me, b = world.me, world.ball
    return hold_kick((b.x, b.y), (b.vx, b.vy), (me.x, me.y), (me.vx, me.vy), me.body, world.opponents,
                     me.params, **kw)
