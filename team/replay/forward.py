"""Forward play from a game log: each side's passes from its attacking band, and where its players ahead of
the ball stood when the ball was played.

Why: against helios our passes from x = 0..26 went back (session 26, 10 halves: 1.1 a half 5 m or more
forward, 10.7 3 m or more back) while helios' from the same band against us went forward (15.2 and 4.2,
about as many passes in all). helios' players
ahead of its ball stood between our lines or just ahead of the ball; ours waited on helios' offside line,
beside a defender. Coordinates are in the side's own frame (it attacks +x).

A pass is a touch of the side followed by a touch of another player of the same side with play_on in the
shows between (the touches come from team.replay.outcomes.find_touches). At the passer's touch the side's
players at least AHEAD m ahead of the ball are sorted into zones by their distance behind the other side's
offside line (team.tactics.offside): on the line (< ON_LINE), between the lines (< BETWEEN), or nearer the
ball; and counted free when no opponent is within FREE m.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from team.replay.outcomes import Frame, Touch
from team.replay.rcg import side_sign
from team.tactics.offside import offside_line_for_us

BAND = (0.0, 26.25)  # ball x of the passer's touch (the side's frame): their half up to the x = 26 line
FORWARD, BACK = 5.0, 3.0  # m the receiver's touch lies ahead of / behind the passer's
AHEAD = 3.0  # m ahead of the ball: a forward option
ON_LINE, BETWEEN = 3.0, 10.0  # m behind the other side's offside line: on it, between the lines
FREE = 5.0  # m to the nearest opponent
ZONES = ("line", "between", "near ball")


@dataclass
class ForwardStats:
    """One side's counts (pooled over matches): touches from the band, passes, the forward/back ones, and
    per zone the players ahead of the ball and the free ones among them (summed over those touches)."""

    touches: int = 0
    passes: int = 0
    forward: int = 0
    back: int = 0
    ahead: dict[str, int] = field(default_factory=lambda: dict.fromkeys(ZONES, 0))
    free: dict[str, int] = field(default_factory=lambda: dict.fromkeys(ZONES, 0))

    def add(self, other: ForwardStats) -> None:
        """Pool another match's counts into these."""
        self.touches += other.touches
        self.passes += other.passes
        self.forward += other.forward
        self.back += other.back
        for z in ZONES:
            self.ahead[z] += other.ahead[z]
            self.free[z] += other.free[z]


def zone_of(gap: float) -> str:
    """The zone of a player `gap` m behind the other side's offside line."""
    return "line" if gap < ON_LINE else "between" if gap < BETWEEN else "near ball"


def _in_play(frames: Mapping[int, Frame], t0: int, t1: int) -> bool:
    return all(f.playmode == "play_on" for t in range(t0, t1 + 1) if (f := frames.get(t)) is not None)


def forward_play(touches: Sequence[Touch], frames: Mapping[int, Frame], team: str, side: str) -> ForwardStats:
    """The counts of `team` (on `side` "l" or "r") in one match: its touches from BAND followed by another
    player's touch, the passes among them, and the shape ahead of the ball at each."""
    if side not in ("l", "r"):
        raise ValueError(f"side must be 'l' or 'r', got {side!r}")
    sign = side_sign(side)
    out = ForwardStats()
    for a, b in itertools.pairwise(touches):
        if a.team != team or (a.unum == b.unum and b.team == team):
            continue  # not ours, or the same player's next touch (a dribble)
        f = frames.get(a.time)
        if f is None or f.playmode != "play_on":
            continue
        bx = sign * f.ball[0]
        if not BAND[0] <= bx < BAND[1]:
            continue
        out.touches += 1
        mine = [(sign * x, sign * y) for (s, u), (x, y) in f.players.items() if s == side and u != a.unum]
        theirs = [(sign * x, sign * y) for (s, _), (x, y) in f.players.items() if s != side]
        line = offside_line_for_us([x for x, _ in theirs], bx)
        for x, y in mine:
            if x < bx + AHEAD:
                continue
            z = zone_of(line - x)
            out.ahead[z] += 1
            if all(math.hypot(x - ox, y - oy) > FREE for ox, oy in theirs):
                out.free[z] += 1
        g = frames.get(b.time)
        if b.team != team or g is None or not _in_play(frames, a.time, b.time):
            continue
        pa, pb = f.players.get((side, a.unum)), g.players.get((side, b.unum))
        if pa is None or pb is None:
            continue
        out.passes += 1
        dx = sign * (pb[0] - pa[0])
        out.forward += dx >= FORWARD
        out.back += dx <= -BACK
    return out


def format_forward(title: str, s: ForwardStats, halves: int) -> str:
    """Two lines: a side's passes from the band a match, and its players ahead of the ball per touch."""
    n = max(halves, 1)
    k = max(s.touches, 1)
    zones = ", ".join(f"{z} {s.ahead[z] / k:.2f} ({s.free[z] / k:.2f} free)" for z in ZONES)
    return (f"{title}: from x = {BAND[0]:g}..{BAND[1]:g} {s.touches / n:.1f} touches a match followed by "
            f"another player's, {s.passes / n:.1f} passes: {s.forward / n:.1f} {FORWARD:g} m or more "
            f"forward, {s.back / n:.1f} {BACK:g} m or more back\n"
            f"  players {AHEAD:g} m or more ahead of the ball a touch, by distance behind the other side's "
            f"offside line (line < {ON_LINE:g} m, between < {BETWEEN:g} m; free: nobody within {FREE:g} m): "
            f"{zones}")
