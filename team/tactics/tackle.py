"""Tackle success probability (doc §5.5) and whether a tackle is worth its 10 frozen cycles."""

from __future__ import annotations

import math
from collections.abc import Iterable

from team.geometry import to_local
from team.landmarks import PENALTY_HALF_WIDTH, PENALTY_X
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


# rcssserver's charge rule (Referee::checkFoul): a tackle is a foul, detected with foul_detect_probability
# (0.5), when an opponent who has the ball kickable and dashed stands between the tackler and the ball (nearer
# than the ball, in the tackler->ball direction, within the two player sizes of its line) and faces within 90
# degrees of that direction. 9 of our 47 fouls in 20 helios halves were in our penalty area, each an
# indirect free kick in our box; helios scored within 150 cycles after 7 of the 10 such free kicks (the
# tenth came from a back pass).
FOUL_SIZES = 0.6  # player_size of the opponent + the tackler's (0.3 each, the same for every type)
FOUL_MARGIN = 0.3  # m added to it (positions are seen with noise)
AREA_X = -PENALTY_X
AREA_Y = PENALTY_HALF_WIDTH
AREA_MARGIN = 1.0  # m: a tackler this near our penalty area counts as in it (the free kick is placed there)


def foul_risk(x: float, y: float, bx: float, by: float,
              opponents: Iterable[tuple[float, float, float | None]], kickable: float) -> bool:
    """True when a tackle from (x, y) at the ball (bx, by) could be called a charge (the server's geometry).

    ``opponents`` are (x, y, body or None); an unknown body counts as facing away from the tackler, and every
    opponent is assumed to have dashed (we cannot see it). ``kickable`` is an opponent's kickable distance."""
    dx, dy = bx - x, by - y
    ball_d = math.hypot(dx, dy)
    if ball_d <= 1e-9:
        return False
    ux, uy = dx / ball_d, dy / ball_d
    ball_angle = math.degrees(math.atan2(dy, dx))
    for ox, oy, body in opponents:
        if math.hypot(bx - ox, by - oy) > kickable:
            continue
        rx, ry = ox - x, oy - y
        if math.hypot(rx, ry) > ball_d:
            continue
        along, side = rx * ux + ry * uy, -rx * uy + ry * ux
        if along < 0.0 or abs(side) > FOUL_SIZES + FOUL_MARGIN:
            continue
        if body is None or abs((body - ball_angle + 180.0) % 360.0 - 180.0) <= 90.0:
            return True
    return False


def in_our_area(x: float, y: float, margin: float = AREA_MARGIN) -> bool:
    """Inside our penalty area grown by ``margin`` (where a foul of ours gives an indirect free kick)."""
    return x < AREA_X + margin and abs(y) < AREA_Y + margin


def danger_at(x: float, y: float) -> float:
    """0..1: how dangerous an opponent with the ball at (x, y) is (1 near our goal, 0 from 50 m away)."""
    d = math.hypot(x + 52.5, y)
    return max(0.0, min(1.0, 1.0 - (d - 10.0) / 40.0))


def tackle_decision(x: float, y: float, body: float, bx: float, by: float,
                    opponents: Iterable[tuple[float, float, float | None]], kickable: float,
                    we_first: bool) -> tuple[bool, float]:
    """(tackle now?, success probability): an opponent controls the ball (within ``kickable`` + 0.2 m of it),
    tackle_worth_it agrees at the ball's danger, and it is no possible charge from inside our penalty area.

    ``opponents`` are (x, y, body or None). The one rule both tackle paths (the agent's and the Snapshot
    API's) apply, on plain numbers."""
    p = tackle_probability(x, y, body, bx, by)
    if p <= 0.0:
        return False, 0.0
    opps = list(opponents)
    theirs = min((math.hypot(bx - ox, by - oy) for ox, oy, _ in opps), default=math.inf)
    if not tackle_worth_it(p, theirs <= kickable + 0.2, we_first, danger_at(bx, by)):
        return False, p
    if in_our_area(x, y) and foul_risk(x, y, bx, by, opps, kickable + 0.2):
        return False, p  # a charge in our area is an indirect free kick in front of our goal
    return True, p


def should_tackle(snap: Snapshot, kickable: float | None = None) -> tuple[bool, float]:
    """(tackle now?, success probability) for the snapshot (tackle_decision): we reach the ball first when it
    is within our kickable area or we are more than a metre nearer to it than any opponent."""
    area = snap.me_params.kickable_area if kickable is None else kickable
    bx, by = snap.ball_x, snap.ball_y
    mine = math.hypot(bx - snap.x, by - snap.y)
    opps = [(o.x, o.y, o.body) for o in snap.opponents]
    theirs = min((math.hypot(bx - ox, by - oy) for ox, oy, _ in opps), default=math.inf)
    return tackle_decision(snap.x, snap.y, snap.body, bx, by, opps, area, mine <= area or mine < theirs - 1.0)
