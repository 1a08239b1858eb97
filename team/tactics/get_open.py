"""Getting open: a waiting attacker's formation spot moved a few metres to where a pass from the ball reaches
him past the opponents, and where he has room when it does.

Against helios our holders in midfield held the ball (half their decisions there) because every teammate
ahead stood in a covered lane: the formation spot ignores where the opponents are. The lane test is the
reach race in its simplest form: an opponent cuts a pass out if he can step across its path before the ball
gets there, the ball covering about 2.5 times his distance in that time (LANE_RATIO).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

RADII = (3.0, 6.0)  # m: how far from the formation spot we look
DIRECTIONS = 8
OFFSETS: tuple[tuple[float, float], ...] = (
    (0.0, 0.0),
    *((r * math.cos(2.0 * math.pi * k / DIRECTIONS), r * math.sin(2.0 * math.pi * k / DIRECTIONS))
      for r in RADII for k in range(DIRECTIONS)),
)
REACH = 1.0  # m: an opponent this close to the ball's path touches it
LANE_RATIO = 0.4  # m an opponent runs per metre a full-speed pass rolls (0.33 over 11 m, 0.39 over 20 m)
_K = math.sqrt(1.0 - LANE_RATIO * LANE_RATIO)
LANE_CAP = 5.0  # a lane this clear is as good as any
SPACE_WEIGHT, SPACE_CAP = 0.3, 8.0  # room round the spot (nearest opponent), up to this distance
DRIFT_WEIGHT = 0.25  # per metre away from the formation spot (the shape matters when the ball is lost)
STICKY = 0.5  # the spot chosen last cycle wins ties within this score (no dithering)
MIN_PASS, MAX_PASS = 5.0, 40.0  # m from the ball: nearer is no pass, farther no lane worth computing
FIELD_X, FIELD_Y = 51.0, 32.0


def _lane_and_room(bx: float, by: float, px: float, py: float,
                   opps: Sequence[tuple[float, float]]) -> tuple[float, float]:
    """(lane margin, room) of a pass from (bx, by) to (px, py) in one walk over the opponents (the search's
    hot loop: 17 spots x 11 opponents a cycle for each player who gets open)."""
    dx, dy = px - bx, py - by
    length = math.hypot(dx, dy)
    if length < 1e-9:  # no pass: every lane is open, only the room counts
        return LANE_CAP, min([SPACE_CAP, *(math.hypot(ox - px, oy - py) for ox, oy in opps)])
    ux, uy = dx / length, dy / length
    worst, room = LANE_CAP, SPACE_CAP
    for ox, oy in opps:
        d_spot = math.hypot(ox - px, oy - py)
        if d_spot < room:
            room = d_spot
        rx, ry = ox - bx, oy - by
        along = rx * ux + ry * uy
        if along <= 0.0:
            continue
        perp = abs(rx * uy - ry * ux)
        # d/ds (hypot(perp, s - along) - r s) = 0 at s = along + r perp / k (k = sqrt(1 - r^2)): the least is
        # perp k - r along there, or at the path's end when that point lies beyond it
        if along + LANE_RATIO * perp / _K < length:
            m = perp * _K - LANE_RATIO * along - REACH
        else:
            m = d_spot - LANE_RATIO * length - REACH
        if m < worst:
            worst = m
    return worst, room


def lane_margin(bx: float, by: float, px: float, py: float, opps: Sequence[tuple[float, float]]) -> float:
    """Metres to spare for the worst opponent in a pass from (bx, by) to (px, py): the least, over the points
    q of the ball's path, of his distance to q minus REACH and LANE_RATIO times the ball's way to q (negative:
    he gets there first). Opponents behind the kicker are left out (the ball is gone before they turn)."""
    return _lane_and_room(bx, by, px, py, opps)[0]


def spot_score(bx: float, by: float, px: float, py: float, tx: float, ty: float,
               opps: Sequence[tuple[float, float]]) -> float:
    """How good (px, py) is to receive a pass from the ball for a player whose formation spot is (tx, ty)."""
    lane, space = _lane_and_room(bx, by, px, py, opps)
    return min(lane, LANE_CAP) + SPACE_WEIGHT * space - DRIFT_WEIGHT * math.hypot(px - tx, py - ty)


def open_spot(tx: float, ty: float, ball: tuple[float, float], opps: Sequence[tuple[float, float]],
              max_x: float, prev: int = 0, lateral: bool = False) -> tuple[float, float, int]:
    """(x, y, offset index) of the best spot among OFFSETS round the formation spot (tx, ty), at most max_x
    (the offside line) and on the pitch; the offset chosen last cycle (`prev`) wins within STICKY.
    `lateral` keeps x (a forward on the offside line keeps his depth)."""
    bx, by = ball
    best, best_i, best_s = (tx, ty), 0, -math.inf
    for i, (ox, oy) in enumerate(OFFSETS):
        if lateral and abs(ox) > 1e-6:
            continue
        px, py = tx + ox, ty + oy
        if px > max_x or abs(px) > FIELD_X or abs(py) > FIELD_Y:
            continue
        d = math.hypot(px - bx, py - by)
        if d < MIN_PASS or d > MAX_PASS:
            continue
        s = spot_score(bx, by, px, py, tx, ty, opps) + (STICKY if i == prev else 0.0)
        if s > best_s:
            best, best_i, best_s = (px, py), i, s
    return best[0], best[1], best_i
