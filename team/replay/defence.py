"""Defending against their ball in our half, from a game log: how many of ours are goal-side of it, how near
the nearest of them is, and how far their players carry it.

Why: goals against helios are too few to compare defences within a session (10 halves resolve about 1.5
goals a half), while these move with every cycle the opponent has the ball. Session 15 found the typical
goal: a dribbler carrying the ball 15 m at our goal with one of ours beside him, nobody goal-side near him.

A show counts when it is play_on, the ball is in our half and the player nearest the ball is theirs and
within CONTROL_DIST of it. A carry is a run of such shows with the same opponent nearest; its length is how
far the ball got towards our goal line beyond where it began. Goal-side means nearer the centre of our goal
than the ball by GOAL_SIDE_MARGIN; field players are unums 2-11 (our goalie is 1). Coordinates in the side's
own frame (our goal at x = -52.5).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from team.landmarks import PITCH_HALF_LENGTH
from team.replay.outcomes import Frame
from team.replay.rcg import side_sign

CONTROL_DIST = 3.0  # m: their nearest player this near the ball has it (a dribbler kicks it 1-3 m ahead)
GOAL_SIDE_MARGIN = 1.0
NEAR_DIST = 5.0  # m: a goal-side player this near the ball is on the dribbler
NEAREST_CAP = 40.0  # m: the nearest goal-side distance when nobody is goal-side
GOAL_X = -PITCH_HALF_LENGTH  # our goal line


@dataclass(frozen=True)
class DefenceSummary:
    """Counted shows, the mean number of our field players goal-side, the mean distance from the ball of
    the nearest of them (NEAREST_CAP when none), the share of shows with none within NEAR_DIST, and the
    length (m) of every carry."""

    shows: int
    goal_side: float
    nearest: float
    open_share: float
    carries: tuple[float, ...]

    def carries_over(self, metres: float) -> int:
        """How many carries went at least ``metres`` towards our goal line."""
        return sum(1 for c in self.carries if c >= metres)


def defence_summary(frames: Iterable[Frame], side: str) -> DefenceSummary:
    """The summary for the team on ``side`` ('l' or 'r') over ``frames`` in time order."""
    if side not in ("l", "r"):
        raise ValueError(f"side must be 'l' or 'r', got {side!r}")
    sign = side_sign(side)
    shows = 0
    goal_side = 0
    nearest = 0.0
    open_shows = 0
    carries: list[float] = []
    run: tuple[int, float, float] | None = None  # (opponent unum, start x, furthest gain)
    for f in frames:
        bx, by = sign * f.ball[0], sign * f.ball[1]
        holder = None
        if f.playmode == "play_on" and bx < 0.0:
            holder = _holder(f, side, bx, by, sign)
        if holder is None:
            if run is not None:
                carries.append(run[2])
            run = None
            continue
        if run is None or run[0] != holder:
            if run is not None:
                carries.append(run[2])
            run = (holder, bx, 0.0)
        run = (run[0], run[1], max(run[2], run[1] - bx))
        ball_goal = math.hypot(bx - GOAL_X, by)
        near = NEAREST_CAP
        count = 0
        for (s, unum), (x, y) in f.players.items():
            if s != side or unum == 1:
                continue
            px, py = sign * x, sign * y
            if math.hypot(px - GOAL_X, py) < ball_goal - GOAL_SIDE_MARGIN:
                count += 1
                near = min(near, math.hypot(px - bx, py - by))
        shows += 1
        goal_side += count
        nearest += near
        open_shows += near > NEAR_DIST
    if run is not None:
        carries.append(run[2])
    n = max(shows, 1)
    return DefenceSummary(shows, goal_side / n, nearest / n, open_shows / n, tuple(carries))


def _holder(f: Frame, side: str, bx: float, by: float, sign: float) -> int | None:
    """The unum of their player nearest the ball when he is the nearest of all and within CONTROL_DIST."""
    best = math.inf
    who: tuple[str, int] | None = None
    for key, (x, y) in f.players.items():
        d = math.hypot(sign * x - bx, sign * y - by)
        if d < best:
            best, who = d, key
    if who is None or who[0] == side or best > CONTROL_DIST:
        return None
    return who[1]


__all__ = ["DefenceSummary", "defence_summary"]
