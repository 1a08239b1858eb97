"""Candidate ball moves for the player with the ball: passes, through passes, dribbles, shots, clears.

Counts are bounded (at most ~45 candidates) so that the evaluation stays well under a millisecond.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from team.body import top_speed
from team.geometry import DEG, RAD
from team.landmarks import GOAL_HALF_WIDTH, PENALTY_HALF_WIDTH, PENALTY_X
from team.tactics.evaluate import HALF_L, HALF_W, MATE_DELAY
from team.tactics.offside import offside_applies
from team.tactics.snapshot import Snapshot

BALL_SPEED_MAX = 3.0
KICK_ACCEL_MAX = 2.7
GOAL_POST_Y = GOAL_HALF_WIDTH
SHOT_RANGE = 30.0  # consider shots from at most this distance to the goal centre
SHOT_POINTS = (-6.2, -4.4, -2.2, 0.0, 2.2, 4.4, 6.2)
SHOT_MULTI_BELOW = 2.4  # one-kick shot speed below which a two-kick full-speed shot is also considered
DRIBBLE_MAX_OFF = 90.0  # deg: dribbles only within this angle of the body direction
DRIBBLE_CLEAR = 0.15  # m beyond the collision distance the dribbled ball must pass the body
DRIBBLE_DIRS = (-90.0, -60.0, -30.0, 0.0, 30.0, 60.0, 90.0)
DRIBBLE_SPEED = 0.8
DRIBBLE_CYCLES = 6  # the dribble target is where the ball is after this many cycles
PASS_MIN, PASS_MAX = 3.0, 45.0
PASS_END_BASE, PASS_END_SLOPE = 0.9, 0.05  # arrival speed of a pass: base + slope * distance, ...
PASS_END_MIN, PASS_END_MAX = 1.2, 2.0  # ... within these bounds (m/cycle)
THROUGH_AHEAD = (7.0, 12.0)
MAX_THROUGH_RECEIVERS = 3
CLEAR_TARGETS_Y = (-28.0, -14.0, 0.0, 14.0, 28.0)
TOUCH_CLEAR_X = -30.0  # ball behind this x: also a clear out over the nearer touchline ...
TOUCH_CLEAR_AHEAD = 25.0  # ... aimed this far up the pitch


class Candidate(NamedTuple):
    """One possible kick: kind, intended end point, first speed and unit direction, receiver unum (0 none),
    index in snap.teammates (-1 none) and the kicks it takes (more than one: the ball is first moved round
    the body to where a full kick is possible)."""

    kind: str
    tx: float
    ty: float
    speed: float
    ux: float
    uy: float
    receiver: int
    mate: int = -1
    kicks: int = 1


def kick_accel(snap: Snapshot) -> float:
    """Largest ball acceleration one kick can give now (doc §5.3), from the ball's gap and body angle."""
    p = snap.me_params
    dx, dy = snap.ball_x - snap.x, snap.ball_y - snap.y
    dist = math.hypot(dx, dy)
    gap = min(max(dist - p.player_size - p.ball_size, 0.0), p.kickable_margin)
    ang = math.atan2(dy, dx) * RAD - snap.body
    dir_diff = abs((ang + 180.0) % 360.0 - 180.0) if dist > 1e-9 else 0.0
    ep = 100.0 * p.kick_power_rate * (1.0 - 0.25 * dir_diff / 180.0 - 0.25 * gap / p.kickable_margin)
    return min(ep, KICK_ACCEL_MAX)


def max_speed_along(ux: float, uy: float, accel: float, bvx: float, bvy: float) -> float:
    """Largest first speed along unit u one kick can give a ball moving at (bvx, bvy): |s u - v| <= accel."""
    vu = bvx * ux + bvy * uy
    disc = accel * accel - (bvx * bvx + bvy * bvy) + vu * vu
    if disc < 0.0:
        return 0.0
    return max(0.0, min(vu + math.sqrt(disc), BALL_SPEED_MAX))


def pass_speed(dist: float, decay: float) -> float:
    """First speed for a pass over dist: arrive with PASS_END_MIN..PASS_END_MAX m/cycle (faster for longer
    passes). helios' completed passes in the reference half went 15-17 m at a first speed of 2.6 (arriving
    at ~1.7); ours went 9.5 m at 1.8 (arriving at 0.6-1.5) and a third of them were cut out."""
    end = min(max(PASS_END_BASE + PASS_END_SLOPE * dist, PASS_END_MIN), PASS_END_MAX)
    return end + dist * (1.0 - decay)


def _kick(kind: str, snap: Snapshot, tx: float, ty: float, want: float, accel: float, receiver: int,
          out: list[Candidate], need_reach: bool = True, mate: int = -1) -> None:
    """Append a candidate kicking towards (tx, ty) at speed `want`, capped by one-kick capacity."""
    bx, by = snap.ball_x, snap.ball_y
    dx, dy = tx - bx, ty - by
    dist = math.hypot(dx, dy)
    if dist < 1e-6:
        return
    ux, uy = dx / dist, dy / dist
    cap = max_speed_along(ux, uy, accel, snap.ball_vx, snap.ball_vy)
    v0 = min(want, cap)
    decay = snap.me_params.ball_decay
    if v0 < 0.3 or (need_reach and v0 / (1.0 - decay) < dist + 0.3):
        return
    out.append(Candidate(kind, tx, ty, v0, ux, uy, receiver, mate))


def _inside(x: float, y: float, margin: float = 1.0) -> bool:
    return -HALF_L + margin < x < HALF_L - margin and -HALF_W + margin < y < HALF_W - margin


def set_piece_rules(play_mode: str) -> tuple[bool, bool]:
    """(may dribble, may shoot) in a play mode: our restarts forbid touching the ball twice (free kick
    fault), an indirect free kick cannot score directly."""
    ours = play_mode.endswith("_our") and not play_mode.startswith("penalty")
    return (not ours, not play_mode.startswith("indirect_free_kick"))


def generate(snap: Snapshot) -> list[Candidate]:
    """All candidate kicks for the ball holder; dribbles only where the play mode allows a second touch, and
    never by the goalie (he has the ball at his feet only when he could not catch it, in our box: his holds
    and dribbles there were our last touch before 9 goals in 20 halves against helios)."""
    out: list[Candidate] = []
    may_dribble, may_shoot = set_piece_rules(snap.play_mode)
    may_dribble = may_dribble and not snap.goalie
    accel = kick_accel(snap)
    decay = snap.me_params.ball_decay
    bx, by = snap.ball_x, snap.ball_y
    line = snap.offside_line if snap.offside_line is not None else HALF_L
    check_offside = offside_applies(snap.play_mode)
    forwards = []
    for i, t in enumerate(snap.teammates):
        if t.conf < 0.2 or (check_offside and t.x > line):
            continue
        px, py = t.x + 2.0 * t.vx, t.y + 2.0 * t.vy
        d = math.hypot(px - bx, py - by)
        if PASS_MIN <= d <= PASS_MAX and _inside(px, py, 0.5):
            _kick("pass", snap, px, py, pass_speed(d, decay), accel, t.unum, out, mate=i)
            gx, gy = HALF_L - px, -py
            g = math.hypot(gx, gy)
            if g > 6.0:
                lx, ly = px + 2.5 * gx / g, py + 2.5 * gy / g
                dl = math.hypot(lx - bx, ly - by)
                if dl <= PASS_MAX:
                    _kick("pass", snap, lx, ly, pass_speed(dl, decay), accel, t.unum, out, mate=i)
        if t.x > bx - 3.0 and t.x < HALF_L - 10.0:
            forwards.append((i, t))
    forwards.sort(key=lambda it: -it[1].x)
    for i, t in forwards[:MAX_THROUGH_RECEIVERS]:
        speed = top_speed(snap.params_of(t.ptype))
        for ahead in THROUGH_AHEAD:
            tx = min(t.x + ahead, HALF_L - 4.0)
            ty = t.y * (0.85 if abs(t.y) > 10.0 else 1.0)
            run = math.hypot(tx - t.x, ty - t.y)
            if run < 4.0:
                continue
            d = math.hypot(tx - bx, ty - by)
            if d < PASS_MIN or d > PASS_MAX:
                continue
            arrive = MATE_DELAY + run / speed
            v0 = d * (1.0 - decay) / (1.0 - decay**arrive)
            v0 = max(v0, d * (1.0 - decay) + 0.4)
            _kick("through", snap, tx, ty, v0, accel, t.unum, out, mate=i)
    p = snap.me_params
    clear = p.player_size + p.ball_size + DRIBBLE_CLEAR
    for ang in DRIBBLE_DIRS if may_dribble else ():
        ux, uy = math.cos(ang * DEG), math.sin(ang * DEG)
        v0 = min(DRIBBLE_SPEED, max_speed_along(ux, uy, accel, snap.ball_vx, snap.ball_vy))
        run = v0 * (1.0 - decay**DRIBBLE_CYCLES) / (1.0 - decay)
        ex, ey = bx + ux * run, by + uy * run
        # one kick only: the ball must not run through the body (else the kick planner goes round it in
        # several kicks and the dribble, valued as one kick, is slower than thought)
        nx, ny = bx + ux * v0 - snap.x - snap.vx, by + uy * v0 - snap.y - snap.vy
        # and not behind the body: the dribbler has not looked there (helios players 7-8 m away in a
        # dribble's path, unseen, won half of such dribbles), and he must turn before he can run after it
        off = abs((ang - snap.body + 180.0) % 360.0 - 180.0)
        if v0 >= 0.3 and _inside(ex, ey, 0.5) and math.hypot(nx, ny) > clear and off <= DRIBBLE_MAX_OFF:
            out.append(Candidate("dribble", ex, ey, v0, ux, uy, snap.unum))
    if may_shoot and math.hypot(HALF_L - bx, by) <= SHOT_RANGE:
        for gy in SHOT_POINTS:
            n = len(out)
            _kick("shoot", snap, HALF_L, gy, BALL_SPEED_MAX, accel, 0, out)
            # (two kicks are a second touch: not in our restarts, where dribbles are out for that reason)
            if may_dribble and (len(out) == n or out[-1].speed < SHOT_MULTI_BELOW):
                dx, dy = HALF_L - bx, gy - by
                d = math.hypot(dx, dy)
                out.append(Candidate("shoot", HALF_L, gy, BALL_SPEED_MAX, dx / d, dy / d, 0, kicks=2))
    if bx < 10.0:
        tx = min(bx + 35.0, 40.0)
        for ty in CLEAR_TARGETS_Y:
            _kick("clear", snap, tx, ty, BALL_SPEED_MAX, accel, 0, out, need_reach=False)
        if bx < TOUCH_CLEAR_X:  # out over the nearer touchline: their throw-in far from our goal
            side = 1.0 if by >= 0.0 else -1.0
            _kick("clear", snap, bx + TOUCH_CLEAR_AHEAD, side * HALF_W, BALL_SPEED_MAX, accel, 0, out,
                  need_reach=False)
    if snap.play_mode.startswith("goal_kick"):  # the ball must leave our penalty area
        out = [c for c in out if not (c.tx < -PENALTY_X and abs(c.ty) < PENALTY_HALF_WIDTH)]
    return out
