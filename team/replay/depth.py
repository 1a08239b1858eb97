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
from team.replay.possession import ball_holders
from team.replay.rcg import side_sign
from team.tactics.offside import offside_line_for_us

BAND = 15.0
HALF_L = 52.5
N_BANDS = 7  # 105 m / BAND
AHEAD = 5.0  # m ahead of the ball that counts as a forward option
SUPPORT_FROM_X = 20.0  # the side's ball beyond this x: how many of its field players are round it
SUPPORT_RADIUS = 15.0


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
    sign = side_sign(side)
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


@dataclass(frozen=True)
class SupportRow:
    """With the side's own ball beyond SUPPORT_FROM_X (its frame): shows counted and the mean number of its
    field players (the holder included) within SUPPORT_RADIUS of the ball, more than a metre ahead of it,
    beyond the line."""

    n: int
    near: float
    ahead: float
    beyond: float


def support_in_attack(frames: Iterable[Frame], side: str, from_x: float = SUPPORT_FROM_X,
                      radius: float = SUPPORT_RADIUS) -> SupportRow:
    """How well the side's attacks are supported (play_on shows while it holds the ball, team.replay.
    possession.ball_holders). Session 24 against helios: ours 1.5-2.0 near, 0.1-0.6 ahead, 1.5-2.4 past
    x = 20 (runs of main); helios 2.1, 0.7 and 4.3."""
    if side not in ("l", "r"):
        raise ValueError(f"side must be 'l' or 'r', got {side!r}")
    return support_by_side(frames, from_x, radius)[side]


def support_by_side(frames: Iterable[Frame], from_x: float = SUPPORT_FROM_X,
                    radius: float = SUPPORT_RADIUS) -> dict[str, SupportRow]:
    """support_in_attack for both sides ('l', 'r') in one pass over the frames."""
    acc = {"l": [0, 0, 0, 0], "r": [0, 0, 0, 0]}  # shows, near, ahead, beyond
    for f, holder in ball_holders(frames):
        if f.playmode != "play_on" or holder is None:
            continue
        sign = side_sign(holder)
        bx, by = sign * f.ball[0], sign * f.ball[1]
        if bx <= from_x:
            continue
        a = acc[holder]
        a[0] += 1
        for (s, unum), (px, py) in f.players.items():
            if s != holder or unum == 1:
                continue
            x, y = sign * px, sign * py
            a[1] += (x - bx) ** 2 + (y - by) ** 2 < radius * radius
            a[2] += x > bx + 1.0
            a[3] += x > from_x
    return {k: SupportRow(n, near / max(n, 1), ahead / max(n, 1), beyond / max(n, 1))
            for k, (n, near, ahead, beyond) in acc.items()}
