"""Tackle success probability (doc §5.5) and whether a tackle is worth its 10 frozen cycles."""

from __future__ import annotations

import math

from team.geometry import to_local
from team.tactics.snapshot import Snapshot


def tackle_probability(px: float, py: float, body: float, bx: float, by: float, foul: bool = False,
                       dist: float = 2.0, back_dist: float = 0.0, width: float = 1.25,
                       exponent: float = 6.0, foul_exponent: float = 10.0) -> float:
    """Success probability of a tackle by a player at (px, py) facing `body` (deg) with the ball at (bx, by).

    Failure = (|x|/L)^e + (|y|/width)^e in the body frame, L = dist ahead (x > 0) or back_dist behind; a zero
    L fails outright. e = foul_exponent for an intentional foul.
    """
    lx, ly = to_local(bx, by, px, py, body)
    length = dist if lx > 0.0 else back_dist
    if abs(length) <= 1e-5 or width <= 0.0:
        return 0.0
    e = foul_exponent if foul else exponent
    fail = (abs(lx) / length) ** e + (abs(ly) / width) ** e
    return max(0.0, 1.0 - fail)


def tackle_worth_it(prob: float, opponent_controls: bool, we_reach_first: bool, danger: float = 0.0) -> bool:
    """True when tackling beats the alternatives: only when an opponent controls (or gets first to) the ball
    and we do not. The needed success falls from 0.8 in harmless areas to 0.3 where `danger` (0..1, e.g. near
    our goal) is high, because a failed tackle freezes us for 10 cycles."""
    if we_reach_first or not opponent_controls:
        return False
    need = 0.8 - 0.5 * min(max(danger, 0.0), 1.0)
    return prob >= need


def danger_at(x: float, y: float) -> float:
    """0..1: how dangerous an opponent with the ball at (x, y) is (1 near our goal, 0 from 50 m away)."""
    d = math.hypot(x + 52.5, y)
    return max(0.0, min(1.0, 1.0 - (d - 10.0) / 40.0))


def should_tackle(snap: Snapshot, kickable: float | None = None) -> tuple[bool, float]:
    """(tackle now?, success probability) for the snapshot: an opponent has the ball within his kickable area
    (or is nearer to it than we are) and tackle_worth_it agrees, with the danger of the ball's position."""
    p = tackle_probability(snap.x, snap.y, snap.body, snap.ball_x, snap.ball_y)
    if p <= 0.0:
        return False, 0.0
    area = snap.me_params.kickable_area if kickable is None else kickable
    bx, by = snap.ball_x, snap.ball_y
    mine = math.hypot(bx - snap.x, by - snap.y)
    theirs = min((math.hypot(bx - o.x, by - o.y) for o in snap.opponents), default=math.inf)
    controls = theirs <= area + 0.2
    we_first = mine <= area or (mine < theirs - 1.0)
    return tackle_worth_it(p, controls, we_first, danger_at(bx, by)), p
