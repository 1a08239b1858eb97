"""Possession chains from a game log: a side's uninterrupted run of ball touches, how far up the pitch the
ball went while it was theirs, and where the other side took it.

The attack's cheap proxy: goals are too rare to compare variants (0-0.2 a half against helios), but how many
of a side's possessions reach the opponents' third shows within a few halves (session 8's code against
helios: 7 % of ours that began at x = 0..17.5 got past x = 17.5). Coordinates are in the side's own frame
(it attacks +x).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass

from team.replay.outcomes import Frame, Touch
from team.replay.rcg import side_sign

ZONES = ((-52.5, -17.5, "own third"), (-17.5, 0.0, "own half"), (0.0, 17.5, "their half"),
         (17.5, 52.5, "their third"))
REACH_X = (17.5, 30.0)  # the lines a chain is checked to pass: their third, 22 m from their goal line
HOLD_RADIUS = 1.5  # m: a player this near the ball gives his side the ball (frames-only possession)


@dataclass(frozen=True)
class Chain:
    """One possession of `team`: first and last own touch, the touch that ended it (None: the log ended)."""

    team: str
    start: int
    last: int
    end: int | None
    touches: int
    start_x: float
    max_x: float
    lost_x: float | None

    @property
    def gain(self) -> float:
        """How far up the pitch (m) the ball got beyond where the chain began."""
        return self.max_x - self.start_x


def chains(touches: Sequence[Touch], frames: Mapping[int, Frame], team: str, side: str) -> list[Chain]:
    """The possession chains of `team` (playing on `side` "l" or "r") in time order.

    A chain starts at a touch of `team` after one of the other side (or the log's start) and ends at the
    other side's next touch; max_x is the ball's furthest x in the side's frame over the shows from its
    first touch to that end. Touches in a cycle without a show are skipped."""
    sign = side_sign(side)
    runs: list[tuple[list[Touch], Touch | None]] = []
    run: list[Touch] = []
    for t in touches:
        if t.time not in frames:
            continue
        if t.team == team:
            run.append(t)
        elif run:
            runs.append((run, t))
            run = []
    if run:
        runs.append((run, None))
    out = []
    for own, end in runs:
        t0 = own[0].time
        stop = end.time if end is not None else max(frames)
        xs = [sign * frames[t].ball[0] for t in range(t0, stop + 1) if t in frames]
        out.append(Chain(team, t0, own[-1].time, None if end is None else end.time, len(own),
                         sign * frames[t0].ball[0], max(xs),
                         None if end is None else sign * frames[end.time].ball[0]))
    return out


def ball_holders(frames: Iterable[Frame], radius: float = HOLD_RADIUS) -> Iterator[tuple[Frame, str | None]]:
    """Each frame in time order with the side ('l'/'r') that had the ball last: the side of the nearest
    player within `radius` of it, kept while nobody is that near (None until someone has been). From the
    rcg alone, for when no rcl is at hand."""
    side = None
    for f in sorted(frames, key=lambda f: f.time):
        bx, by = f.ball
        best = radius
        for (s, _), (px, py) in f.players.items():
            d = math.hypot(px - bx, py - by)
            if d < best:
                best, side = d, s
        yield f, side


@dataclass(frozen=True)
class ZoneRow:
    """Chains that started in one zone: count, mean touches, median gain, share passing each REACH_X line,
    median x where they were lost."""

    zone: str
    n: int
    touches: float
    gain: float
    reach: tuple[float, ...]
    lost_x: float | None


def _median(v: Sequence[float]) -> float:
    s = sorted(v)
    k = len(s)
    return s[k // 2] if k % 2 else 0.5 * (s[k // 2 - 1] + s[k // 2])


def by_zone(cs: Sequence[Chain]) -> list[ZoneRow]:
    """One row per start zone (ZONES) that has chains."""
    rows = []
    for lo, hi, name in ZONES:
        sel = [c for c in cs if lo <= c.start_x < hi or (hi == 52.5 and c.start_x >= hi)]
        if not sel:
            continue
        lost = [c.lost_x for c in sel if c.lost_x is not None]
        touches = sum(c.touches for c in sel) / len(sel)
        rows.append(ZoneRow(name, len(sel), touches, _median([c.gain for c in sel]),
                            tuple(sum(c.max_x > x for c in sel) / len(sel) for x in REACH_X),
                            _median(lost) if lost else None))
    return rows
