"""Hindsight: our kicks re-valued with what the kicker could not know, to tell where an overrated kick
went wrong.

For each of our matched kick decisions (team.replay.outcomes) the same kick is valued again by the
decision's own evaluation (team.tactics.decide.evaluate_candidate, the skills' reach model) from the show
of the kick cycle with every player known exactly (team.replay.reference.snapshot_at):

* ``planned``: the kick the command meant (its noise-free effect on the true ball, doc §5.3);
* ``actual``: the ball as it left the foot (the next show's velocity, kick noise included).

logged - planned is what the kicker's picture of the field cost; planned - actual what the kick's noise
cost; actual against how often the named receiver took the ball (``received``: the estimate is his, while
``kept`` counts any teammate) is the reach model's own error. A kick the kicker himself touched next (the
first kick of a multi-kick plan) is no pass and left out. For lost kicks it also says whether the opponent
who took the ball was in the kicker's view cone (or within visible_distance) in any of the SEEN_CYCLES sees
before the kick.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from team.behaviors.with_ball import kick_effect
from team.geometry import RAD, normalize_angle
from team.replay import outcomes as oc
from team.replay import rcg as R
from team.replay.reference import log_types, note_goalies, snapshot_at
from team.tactics.candidates import Candidate
from team.tactics.decide import evaluate_candidate, reason_receiver
from team.tactics.reach import skill_intercept
from team.tactics.snapshot import Snapshot

KINDS = ("pass", "through", "clear")  # kicks to a point or a receiver; dribbles and shots are valued apart
SEEN_CYCLES = 3
VISIBLE_DISTANCE = 3.0  # server visible_distance: a player this near is seen whatever the view
MIN_SPEED = 0.3  # m/cycle: slower "kicks" (a stop, a tap) are not passes


@dataclass(frozen=True)
class Hindsight:
    """One kick: its kind, the logged success, the true-field success of the planned and of the actual kick
    (NaN when it cannot be rebuilt), kept, received (by the named receiver), and for a lost kick whether the
    taker was seen just before."""

    kind: str
    logged: float
    planned: float
    actual: float
    kept: bool
    received: bool = False
    taker_seen: bool | None = None


def candidate_for(snap: Snapshot, kind: str, receiver: int, vx: float, vy: float,
                  decay: float) -> Candidate | None:
    """The candidate of a kick whose first ball velocity (team frame) was (vx, vy): aimed at where the ball
    would stop; None when it is too slow or the receiver of a pass is not on the pitch."""
    speed = math.hypot(vx, vy)
    if speed < MIN_SPEED:
        return None
    ux, uy = vx / speed, vy / speed
    mate = next((i for i, t in enumerate(snap.teammates) if t.unum == receiver), -1)
    if kind != "clear" and mate < 0:
        return None
    run = speed / (1.0 - decay)
    return Candidate(kind, snap.ball_x + ux * run, snap.ball_y + uy * run, speed, ux, uy,
                     receiver if kind != "clear" else 0, mate)


def success_of(snap: Snapshot, c: Candidate | None) -> float:
    """The decision's success estimate for candidate c on snapshot snap (NaN for no candidate)."""
    if c is None:
        return math.nan
    return evaluate_candidate(snap, c, skill_intercept(snap)).success


def in_view(f: R.ShowFrame, slot: int, x: float, y: float) -> bool:
    """True when (x, y) lies in the view cone of the player in `slot` in show f, or within
    VISIBLE_DISTANCE of him (absolute field coordinates)."""
    px, py = float(f.floats[slot, R.X]), float(f.floats[slot, R.Y])
    dx, dy = x - px, y - py
    if math.hypot(dx, dy) <= VISIBLE_DISTANCE:
        return True
    width = float(f.floats[slot, R.FCOL["view_width"]])
    if not math.isfinite(width):
        return False
    face = float(f.floats[slot, R.BODY]) + float(f.floats[slot, R.NECK])
    return abs(normalize_angle(math.atan2(dy, dx) * RAD - face)) <= width / 2.0


def seen_before(shows: Sequence[R.ShowFrame | None], slot: int, other: int) -> bool:
    """True when the player in slot `other` was in view of the player in `slot` in any of the shows."""
    return any(f is not None and in_view(f, slot, float(f.floats[other, R.X]), float(f.floats[other, R.Y]))
               for f in shows)


class MatchShows:
    """A game log's shows by cycle (the first show of each cycle), player types and goalie flags."""

    def __init__(self, rcg_path: str | Path) -> None:
        game = R.read_rcg(rcg_path)
        self.by_time: dict[int, R.ShowFrame] = {}
        self.goalie = [False] * R.N_SLOTS
        self.collector = oc.FrameCollector()  # the outcome rule's frames, from the same single read
        for f in game.frames():
            self.collector(f)
            self.by_time.setdefault(f.time, f)
            note_goalies(f, self.goalie)
        self.types, self.decay = log_types(game)

    def hindsight(self, side: str, unum: int, time: int, kind: str, receiver: int, command: str,
                  logged: float, kept: bool, taker: tuple[str, int] | None,
                  received: bool = False) -> Hindsight:
        """The Hindsight of our kick `command` at cycle `time` by (side, unum); ``taker`` (side, unum) of
        the opponent who touched a lost kick next."""
        before, after = self.by_time.get(time), self.by_time.get(time + 1)
        planned = actual = math.nan
        seen = None
        slot = R.slot_index(side, unum)
        if before is not None:
            snap = snapshot_at(before, slot, self.types, self.goalie)
            k = R.side_sign(side)
            ball, vel = (snap.ball_x, snap.ball_y), (snap.ball_vx, snap.ball_vy)
            eff = kick_effect(snap.x, snap.y, snap.body, ball, vel, command, snap.me_params)
            if eff is not None:
                vx, vy = eff[1][0] / self.decay, eff[1][1] / self.decay
                planned = success_of(snap, candidate_for(snap, kind, receiver, vx, vy, self.decay))
            if after is not None:
                vx, vy = k * after.ball[2] / self.decay, k * after.ball[3] / self.decay
                actual = success_of(snap, candidate_for(snap, kind, receiver, vx, vy, self.decay))
            if not kept and taker is not None and taker[1] > 0:
                window = [self.by_time.get(t) for t in range(time - SEEN_CYCLES + 1, time + 1)]
                seen = seen_before(window, slot, R.slot_index(*taker))
        return Hindsight(kind, logged, planned, actual, kept, received, seen)


def match_hindsight(directory: str | Path, team: str = "DelaunayFC",
                    kinds: Iterable[str] = KINDS) -> list[Hindsight]:
    """Hindsight of every matched kick decision of `kinds` in one match directory (see outcomes)."""
    d = Path(directory)
    want = set(kinds)
    if not d.is_dir():
        raise ValueError(f"{d}: no such directory")
    shows = MatchShows(oc.game_log_of(d))
    fc = shows.collector
    res = oc.match_directory(d, team, (fc.frames, fc.left, fc.right))
    side = "l" if fc.left == team else "r"
    other = "r" if side == "l" else "l"
    out = []
    for s in res.samples:
        if s.kind not in want or (s.kept and s.next_unum == s.unum):
            continue
        recv = reason_receiver(s.reason)
        taker = None if s.kept else (other, s.next_unum)
        out.append(shows.hindsight(side, s.unum, s.time, s.kind, recv, s.command, s.p, s.kept, taker,
                                   s.kept and recv > 0 and s.next_unum == recv))
    return out
