"""Blocking a dribbler: where the opponent on the ball will be in k cycles, and which of ours is there first.

Chasing the ball's free path does not work against a dribbler: he kicks it on every few cycles, so the chaser
arrives beside or behind him (session 15: a defender alongside the dribbler for 15 m before a goal). A blocker
instead runs to a point on the dribbler's predicted path towards our goal that he reaches no later than the
dribbler does (the idea of helios-base/Cyrus2D's basic block). The path follows the gradient of a field value
-x + max(0, DANGER_RADIUS - distance to our goal): straight at our goal line far out, bending into the goal
within DANGER_RADIUS. Pure functions on plain numbers; our goal is at x = -52.5.
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Iterator, Sequence
from typing import NamedTuple

from team.landmarks import PITCH_HALF_LENGTH, PITCH_HALF_WIDTH

PITCH_X, PITCH_Y = PITCH_HALF_LENGTH, PITCH_HALF_WIDTH
GOAL_X = -PITCH_HALF_LENGTH  # our goal line
DRIBBLE_SPEED = 0.7  # m/cycle: a dribbler's pace (kick, dash, dash), as in helios-base's block
DANGER_RADIUS = 40.0  # m from our goal centre inside which the dribbler is assumed to head for the goal
HORIZON = 30  # cycles of the dribbler's path searched
TURN_ANGLE = 30.0  # deg: a blocker facing further away than this from the point loses a cycle turning
STOP_X = GOAL_X + 2.0  # the predicted path stops here (a dribbler shoots before the goal line)


class Blocker(NamedTuple):
    """A field player who may block: unum, position, velocity, body (None = unknown) and his dash reach table
    (reach[k] = distance covered in k full-power dashes from rest, MoveModel.reach) and kickable radius."""

    unum: int
    x: float
    y: float
    vx: float
    vy: float
    body: float | None
    reach: Sequence[float]
    radius: float


def dribble_direction(x: float, y: float) -> tuple[float, float]:
    """Unit vector a dribbler at (x, y) is assumed to take: the gradient of -x + max(0, R - |p - goal|)."""
    gx, gy = -1.0, 0.0
    dx, dy = GOAL_X - x, -y
    d = math.hypot(dx, dy)
    if 1e-6 < d < DANGER_RADIUS:
        gx += dx / d
        gy += dy / d
    n = math.hypot(gx, gy)
    return (gx / n, gy / n) if n > 1e-9 else (-1.0, 0.0)


def dribble_path(x: float, y: float, cycles: int, speed: float = DRIBBLE_SPEED) -> list[tuple[float, float]]:
    """The dribbler's predicted positions after 1..cycles cycles from (x, y) (kept on the pitch, stopping
    STOP_X short of our goal line)."""
    return list(_path(x, y, cycles, speed))


def _path(x: float, y: float, cycles: int, speed: float) -> Iterator[tuple[float, float]]:
    """dribble_path one point at a time (best_blocker usually stops after a few)."""
    for _ in range(cycles):
        if x > STOP_X:
            ux, uy = dribble_direction(x, y)
            x = max(STOP_X, x + ux * speed)
            y = max(-PITCH_Y, min(PITCH_Y, y + uy * speed))
        yield (x, y)


def cycles_to(b: Blocker, px: float, py: float) -> int:
    """Cycles blocker ``b`` needs to have (px, py) within his kickable radius: from where his velocity carries
    him, a turn cycle when facing away by more than TURN_ANGLE, then straight full-power dashes (b.reach)."""
    sx, sy = b.x + b.vx, b.y + b.vy
    need = math.hypot(px - sx, py - sy) - b.radius
    if need <= 0.0:
        return 0
    turn = 0
    if b.body is not None:
        diff = (math.degrees(math.atan2(py - sy, px - sx)) - b.body + 180.0) % 360.0 - 180.0
        turn = 1 if abs(diff) > TURN_ANGLE else 0
    k = bisect.bisect_left(b.reach, need)
    return turn + k


def best_blocker(start: tuple[float, float], opp_cycle: int, blockers: Sequence[Blocker],
                 horizon: int = HORIZON) -> tuple[int, tuple[float, float]] | None:
    """(unum, point) of the first of ``blockers`` who can be on the dribbler's path no later than he is: the
    path starts at ``start`` (where the opponent gets the ball) ``opp_cycle`` cycles from now. Earliest
    path point wins; among blockers in time for the same point, the one with the most cycles to spare.
    None when nobody is in time within ``horizon`` cycles of the path."""
    sx = max(-PITCH_X, min(PITCH_X, start[0]))  # a ball rolling out: he gets it on the line at the latest
    sy = max(-PITCH_Y, min(PITCH_Y, start[1]))
    for i, (px, py) in enumerate(itertools.chain(((sx, sy),), _path(sx, sy, horizon, DRIBBLE_SPEED))):
        when = opp_cycle + i
        best = None
        spare = -1
        for b in blockers:
            s = when - cycles_to(b, px, py)
            if s >= 0 and s > spare:
                best, spare = b.unum, s
        if best is not None:
            return best, (px, py)
    return None


__all__ = ["Blocker", "best_blocker", "cycles_to", "dribble_direction", "dribble_path"]
