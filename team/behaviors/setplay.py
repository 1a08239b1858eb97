"""Set plays: who takes our restart, when he kicks, and where the others may stand in theirs.

The taker is the field player nearest the ball (teammates from the world model, ties to the lower uniform
number); our goal kicks and the free kick after a goalie catch are the goalie's. The kick-off taker is fixed
by role: the player whose kick-off spot is nearest the centre. The taker waits WAIT cycles (teammates take
their places) but always kicks by LATEST, well before the server's drop_ball_time (100 cycles).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from team.landmarks import PENALTY_HALF_WIDTH, PENALTY_X

WAIT = {"kick_off": 5, "goal_kick": 15, "free_kick": 15, "kick_in": 15, "corner_kick": 15,
        "indirect_free_kick": 15}
LATEST = 60  # cycles after the restart began: kick whatever the situation
BACKUP_AGE = 40  # cycles after which the nearest field player takes a restart the designated taker left
CLEARANCE = 9.15 + 0.85  # m from the ball at their set plays (the server pushes to 9.15)
SERVER_CLEARANCE = 9.15 + 0.3  # m: a way passing nearer the ball than this goes round it
DETOUR = 30.0  # deg round the circle per waypoint ...
DETOUR_RADIUS = CLEARANCE + 0.5  # ... on this circle (the chords between waypoints stay outside 9.15 m)
PITCH_X, PITCH_Y = 52.0, 33.5  # targets stay this far inside the lines
OUTSIDE = 5.0  # m beyond those a detour point may lie (the server keeps players within ~5.5 m of the lines)
# The way round is chosen by its whole arc: the one that leaves the pitch least, the shorter of two within
# OFF_TIE m of each other. Judged by its next point only, a back by the touchline took the long way round
# outside it, 4.7 m beyond the line for 44 cycles, where the way inside was free (helios, session 18).
OFF_TIE = 0.5
ARC_STEP = 10.0  # deg between the points of an arc that are checked
# A way round already taken is kept unless the other leaves the pitch this much less: choosing afresh each
# cycle, a player between two equal ways flipped sides with his belief's noise and dithered 0.5 m out and
# back beyond the touchline for 50 cycles (self-play, session 17)
KEEP_SIDE_EXCESS = 1.5
TAKER_TIE = 0.5  # m: teammates this much nearer than us take it


# Our goal kicks and free kicks in our half wait (after WAIT) until the best option keeps the ball with
# PATIENT_P, up to PATIENCE cycles: the goalie's goal kicks, taken at once, went to helios with p 0.00-0.05
# and 24 of 42 were lost, 14 of those followed by a helios goal within 150 cycles (40 helios halves,
# session 7).
# Not kick-ins: their taker stands outside the pitch meanwhile.
PATIENT_P = 0.6
PATIENCE = 50  # cycles after the restart began (LATEST and the server's 100-cycle drop ball come later)
PATIENT_X = 0.0  # ball behind this x
PATIENT_BASES = ("goal_kick", "free_kick", "indirect_free_kick")


def patient(base: str, ball_x: float, age: int) -> bool:
    """Does our taker still wait for a good option (goal kick or free kick in our half, age < PATIENCE)?"""
    return base in PATIENT_BASES and ball_x < PATIENT_X and age < min(PATIENCE, LATEST)


def wait_cycles(base: str) -> int:
    """Cycles the taker waits at the ball before kicking."""
    return WAIT.get(base, 10)


def is_taker(base: str, unum: int, goalie: bool, my_dist: float, mates: Sequence[Any],
             ball: tuple[float, float], kick_off_taker: int, goalie_ball: bool) -> bool:
    """Do we take this restart of ours?"""
    if base == "kick_off":
        return unum == kick_off_taker
    if base == "goal_kick" or goalie_ball:
        return goalie
    if goalie:
        return False
    for t in mates:
        if t.goalie or t.conf < 0.3:
            continue
        d = math.hypot(t.x - ball[0], t.y - ball[1])
        if d < my_dist - TAKER_TIE or (abs(d - my_dist) <= TAKER_TIE and 0 < t.unum < unum):
            return False
    return True


def is_backup_taker(unum: int, my_dist: float, mates: Sequence[Any], ball: tuple[float, float],
                    designated: int = 0) -> bool:
    """Do we back up a designated taker who has not kicked? The nearest field player once the designated one
    (``designated`` unum, or else the teammate nearest the ball) is left out."""
    field = [t for t in mates if not t.goalie and t.conf >= 0.3]
    if designated:
        field = [t for t in field if t.unum != designated]
    elif field:
        nearest = min(field, key=lambda t: math.hypot(t.x - ball[0], t.y - ball[1]))
        if math.hypot(nearest.x - ball[0], nearest.y - ball[1]) < my_dist:
            field = [t for t in field if t is not nearest]
    return is_taker("free_kick", unum, False, my_dist, field, ball, 0, False)


def keep_clear(tx: float, ty: float, ball: tuple[float, float], base: str) -> tuple[float, float]:
    """Target moved out of the 9.15 m circle around the ball (out of their area at their goal kick)."""
    bx, by = ball
    if base == "goal_kick":  # their goal kick: stay out of their penalty area
        if tx > PENALTY_X - 1.0 and abs(ty) < PENALTY_HALF_WIDTH + 1.0:
            tx = PENALTY_X - 1.5
        return (tx, ty)
    dx, dy = tx - bx, ty - by
    d = math.hypot(dx, dy)
    if d >= CLEARANCE:
        return (tx, ty)
    if d < 1e-6:
        dx, dy, d = -1.0, 0.0, 1.0
    # push towards our own goal side of the ball so that we block the way to goal; near a corner the circle
    # leaves the pitch: the nearest bearing whose point on it lies inside (clamping it back into the pitch put
    # the target inside the circle again, and the server kept pushing our player out behind our goal line)
    want = math.atan2(dy, dx)
    for k in range(19):
        for a in ((want + math.radians(10.0 * k)), (want - math.radians(10.0 * k))):
            nx, ny = bx + math.cos(a) * CLEARANCE, by + math.sin(a) * CLEARANCE
            if abs(nx) <= PITCH_X and abs(ny) <= PITCH_Y:
                return (nx, ny)
    nx, ny = bx + dx / d * CLEARANCE, by + dy / d * CLEARANCE
    return (max(-PITCH_X, min(PITCH_X, nx)), max(-PITCH_Y, min(PITCH_Y, ny)))


def around_side(x: float, y: float, wx: float, wy: float, ball: tuple[float, float]) -> int:
    """Which way round the ball going from (x, y) to the waypoint (wx, wy) is: +1 anticlockwise, -1 not."""
    cross = (x - ball[0]) * (wy - ball[1]) - (y - ball[1]) * (wx - ball[0])
    return 1 if cross > 0.0 else -1


def _arc_off_pitch(bx: float, by: float, a0: float, sweep: float) -> float:
    """How far (m, x and y excess summed) the DETOUR_RADIUS circle's arc from angle a0 (rad) over `sweep`
    (rad, signed) goes beyond the target lines PITCH_X / PITCH_Y at worst."""
    n = max(1, math.ceil(abs(math.degrees(sweep)) / ARC_STEP))
    worst = 0.0
    for k in range(n + 1):
        a = a0 + sweep * k / n
        wx, wy = bx + math.cos(a) * DETOUR_RADIUS, by + math.sin(a) * DETOUR_RADIUS
        worst = max(worst, max(0.0, abs(wx) - PITCH_X) + max(0.0, abs(wy) - PITCH_Y))
    return worst


def around_ball(x: float, y: float, tx: float, ty: float, ball: tuple[float, float],
                side: int = 0) -> tuple[float, float]:
    """Where to head for (tx, ty) at their set play: the target itself, or, when the straight way crosses the
    circle the server clears around the ball, a point on its edge DETOUR degrees further round towards the
    target (a player who ran through it was pushed back out each cycle: 80 cycles behind our goal line).
    The way round leaves the pitch least over its whole arc, the shorter of two alike (OFF_TIE); ``side``
    (+1 anticlockwise, -1 clockwise; see around_side), the way taken before, is kept unless the other
    leaves the pitch KEEP_SIDE_EXCESS less."""
    bx, by = ball
    ex, ey = tx - x, ty - y
    e2 = ex * ex + ey * ey
    u = 0.0 if e2 < 1e-9 else max(0.0, min(1.0, ((bx - x) * ex + (by - y) * ey) / e2))
    if math.hypot(x + u * ex - bx, y + u * ey - by) >= SERVER_CLEARANCE:
        return (tx, ty)
    a_me = math.atan2(y - by, x - bx)
    turn = (math.atan2(ty - by, tx - bx) - a_me + math.pi) % (2.0 * math.pi) - math.pi
    # the two ways round, anticlockwise (+1) and clockwise (-1), each swept as far as the target's angle
    full = 2.0 * math.pi
    sweep = {1: turn if turn > 0.0 else turn + full, -1: turn if turn < 0.0 else turn - full}
    off = {s: _arc_off_pitch(bx, by, a_me, sweep[s]) for s in (1, -1)}
    if side in off and off[side] <= off[-side] + KEEP_SIDE_EXCESS:
        s = side
    elif abs(off[1] - off[-1]) > OFF_TIE:
        s = 1 if off[1] < off[-1] else -1
    else:
        s = 1 if abs(sweep[1]) <= abs(sweep[-1]) else -1
    a = a_me + s * math.radians(min(DETOUR, abs(math.degrees(sweep[s]))))
    wx, wy = bx + math.cos(a) * DETOUR_RADIUS, by + math.sin(a) * DETOUR_RADIUS
    lim_x, lim_y = PITCH_X + OUTSIDE, PITCH_Y + OUTSIDE
    return (max(-lim_x, min(lim_x, wx)), max(-lim_y, min(lim_y, wy)))
