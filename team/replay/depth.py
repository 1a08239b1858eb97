"""Attacking depth from a game log: with the ball in each 15 m band of the pitch, where the other side's
offside line stood and where our most advanced player stood.

Why: against helios our attack died for want of anyone to pass to ahead of the ball (session 10); session 11
found helios' back line at x = 3 with the ball in our third and at 14 with it at midfield, 13 m and 8 m beyond
our most advanced player. Coordinates are in the side's own frame (it attacks +x); play_on shows only.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from team.replay.outcomes import Frame
from team.tactics.offside import offside_line_for_us

BAND = 15.0
HALF_L = 52.5
N_BANDS = 7  # 105 m / BAND
AHEAD = 5.0  # m ahead of the ball that counts as a forward option


@dataclass(frozen=True)
class DepthRow:
    """One ball band: shows counted, mean offside line of the opponents, mean x of our most advanced
    player, mean number of ours AHEAD m or more ahead of the ball."""

    lo: float
    hi: float
    n: int
    their_line: float
    our_top: float
    ahead: float


def depth_by_band(frames: Iterable[Frame], side: str) -> list[DepthRow]:
    """One row per ball band (15 m, from our goal line) holding play_on shows, for the team on `side`."""
    if side not in ("l", "r"):
        raise ValueError(f"side must be 'l' or 'r', got {side!r}")
    sign = 1.0 if side == "l" else -1.0
    sums: dict[int, list[float]] = {}
    for f in frames:
        if f.playmode != "play_on":
            continue
        bx = sign * f.ball[0]
        ours = [sign * p[0] for (s, _), p in f.players.items() if s == side]
        theirs = [sign * p[0] for (s, _), p in f.players.items() if s != side]
        if not ours or not theirs:
            continue
        k = min(max(int((bx + HALF_L) // BAND), 0), N_BANDS - 1)
        acc = sums.setdefault(k, [0.0, 0.0, 0.0, 0.0])
        acc[0] += 1
        acc[1] += offside_line_for_us(theirs, bx)
        acc[2] += max(ours)
        acc[3] += sum(x >= bx + AHEAD for x in ours)
    return [DepthRow(k * BAND - HALF_L, (k + 1) * BAND - HALF_L, int(a[0]), a[1] / a[0], a[2] / a[0],
                     a[3] / a[0]) for k, a in sorted(sums.items())]
