"""A side's restarts from a game log: where, how long its taker waited, and whether the other side had the
ball soon after the kick.

Set plays are where a team that knows its plan should keep the ball; session 20 found ours lost within 30
cycles after 69 % of them against helios (the first kick-off of every half went straight to helios), which
the goal count of a few halves cannot show. Coordinates are in the side's own frame (it attacks +x).
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from team.replay.outcomes import Frame, Touch
from team.replay.rcg import side_sign

KINDS = ("kick_off", "free_kick", "indirect_free_kick", "goal_kick", "kick_in", "corner_kick")
LOST_WINDOW = 30  # cycles after the kick in which a touch of the other side counts as the restart lost
SLOW = 30  # cycles in the restart's play mode beyond which the taker counts as slow


@dataclass(frozen=True)
class Restart:
    """One restart of a side that play_on followed: its kind, first and last cycle in that play mode, the
    ball's x there, whether the first touch after the kick was the other side's and whether the other side
    touched the ball within LOST_WINDOW cycles."""

    kind: str
    began: int
    kicked: int
    x: float
    first_theirs: bool
    lost: bool

    @property
    def waited(self) -> int:
        """Cycles from the restart's first show to its last."""
        return self.kicked - self.began

    @property
    def zone(self) -> str:
        """centre (kick-offs), own half or their half."""
        return "centre" if self.kind == "kick_off" else "own half" if self.x < 0.0 else "their half"


def restarts(frames: Mapping[int, Frame], touches: Sequence[Touch], team: str, side: str,
             window: int = LOST_WINDOW) -> list[Restart]:
    """The restarts of `team` (playing on `side` "l"/"r") whose next show is play_on, in time order.

    The kick is taken as the restart's last show (for a goal kick: the ball leaving the penalty area); the
    touches after it decide first_theirs and lost. Restarts ending otherwise (drop_ball, a new stoppage)
    are left out."""
    sign = side_sign(side)
    modes = {f"{k}_{side}": k for k in KINDS}
    times = sorted(frames)
    touch_times = [x.time for x in touches]  # touches come sorted by time (outcomes.find_touches)
    out: list[Restart] = []
    began, prev = 0, None
    for i, t in enumerate(times[:-1]):
        mode = frames[t].playmode
        if mode != prev:
            began, prev = t, mode
        kind = modes.get(mode)
        if kind is None or frames[times[i + 1]].playmode != "play_on":
            continue
        j = bisect_right(touch_times, t)
        first_theirs = j < len(touches) and touches[j].team != team
        lost = any(x.team != team for x in touches[j:bisect_right(touch_times, t + window)])
        out.append(Restart(kind, began, t, sign * frames[t].ball[0], first_theirs, lost))
    return out


@dataclass(frozen=True)
class RestartRow:
    """Restarts of one kind in one zone: count, mean wait, shares slow / first touch theirs / lost."""

    kind: str
    zone: str
    n: int
    waited: float
    slow: float
    first_theirs: float
    lost: float


def by_kind(rs: Sequence[Restart], slow: int = SLOW) -> list[RestartRow]:
    """One row per (kind, zone) that has restarts, in KINDS order, then a row 'all'."""
    rows = []
    groups = [(k, z) for k in KINDS for z in ("centre", "own half", "their half")]
    for kind, zone in [*groups, ("all", "")]:
        sel = [r for r in rs if kind == "all" or (r.kind == kind and r.zone == zone)]
        if not sel:
            continue
        n = len(sel)
        rows.append(RestartRow(kind, zone, n, sum(r.waited for r in sel) / n,
                               sum(r.waited > slow for r in sel) / n, sum(r.first_theirs for r in sel) / n,
                               sum(r.lost for r in sel) / n))
    return rows
