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
from team.replay.shots import GOAL_WITHIN
from team.tactics.candidates import Candidate
from team.tactics.decide import evaluate_candidate, reason_receiver
from team.tactics.evaluate import HALF_L
from team.tactics.reach import skill_intercept
from team.tactics.snapshot import Snapshot

KINDS = ("pass", "through", "clear")  # kicks to a point or a receiver; dribbles and shots are valued apart
SHOT_OUTCOMES = ("goal", "caught", "out", "on")  # what followed a shot (shot_outcome)
STOP_WITHIN = 30  # cycles after a shot in which a catch or a stoppage counts as its end
SEEN_CYCLES = 3
VISIBLE_DISTANCE = 3.0  # server visible_distance: a player this near is seen whatever the view
MIN_SPEED = 0.3  # m/cycle: slower "kicks" (a stop, a tap) are not passes


@dataclass(frozen=True)
class ShotHindsight:
    """One shot decision of ours: the logged P(goal), the true-field P(goal) of the planned and of the actual
    kick (NaN when not rebuilt), the ball's first speed, what followed (SHOT_OUTCOMES) and whether it was
    the shot's final kick (not the first of a multi-kick shot: the shooter did not kick again at once)."""

    logged: float
    planned: float
    actual: float
    speed: float
    outcome: str
    final: bool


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
    would stop (a shot: where it crosses their goal line); None when it is too slow, a shot does not go
    towards their goal line, or the receiver of a pass is not on the pitch."""
    speed = math.hypot(vx, vy)
    if speed < MIN_SPEED:
        return None
    ux, uy = vx / speed, vy / speed
    if kind == "shoot":
        if ux <= 0.0:
            return None
        gy = snap.ball_y + uy / ux * (HALF_L - snap.ball_x)
        return Candidate("shoot", HALF_L, gy, speed, ux, uy, 0)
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

    def shot(self, side: str, unum: int, time: int, command: str, logged: float,
             final: bool) -> ShotHindsight:
        """The ShotHindsight of our shot `command` at cycle `time` by (side, unum)."""
        h = self.hindsight(side, unum, time, "shoot", 0, command, logged, False, None)
        after = self.by_time.get(time + 1)
        speed = math.nan if after is None else math.hypot(after.ball[2], after.ball[3]) / self.decay
        outcome = shot_outcome(self.by_time, time, side)
        return ShotHindsight(logged, h.planned, h.actual, speed, outcome, final)


def shot_outcome(by_time: dict[int, R.ShowFrame], time: int, side: str) -> str:
    """What followed a shot by `side` at cycle `time`: "goal" (that side scored within GOAL_WITHIN cycles),
    "caught" (the other side's goalie caught the ball within STOP_WITHIN), "out" (any other stoppage
    within STOP_WITHIN) or "on" (play went on: blocked, or missed and played on)."""
    f0 = by_time.get(time)
    if f0 is None:
        return "on"
    ours = (lambda f: f.score_l) if side == "l" else (lambda f: f.score_r)
    score = ours(f0)
    later = (by_time.get(t) for t in range(time + 1, time + GOAL_WITHIN))
    if any(f is not None and ours(f) > score for f in later):
        return "goal"
    keeper = R.slot_index("r" if side == "l" else "l", 1)
    catches = int(f0.ints[keeper, R.C_CATCH])
    for t in range(time + 1, time + STOP_WITHIN):
        f = by_time.get(t)
        if f is None:
            continue
        if int(f.ints[keeper, R.C_CATCH]) > catches and int(f.ints[keeper, R.T_STATE]) & R.STATE_CATCH:
            return "caught"
        if f.playmode != "play_on":
            return "out"
    return "on"


def match_hindsight(directory: str | Path, team: str = "DelaunayFC", kinds: Iterable[str] = KINDS,
                    shows: MatchShows | None = None) -> list[Hindsight]:
    """Hindsight of every matched kick decision of `kinds` in one match directory (see outcomes); `shows`:
    its game log read already (MatchShows), for a caller that also wants its shots."""
    d = Path(directory)
    want = set(kinds)
    if not d.is_dir():
        raise ValueError(f"{d}: no such directory")
    shows = shows or MatchShows(oc.game_log_of(d))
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


def match_shot_hindsight(directory: str | Path, team: str = "DelaunayFC",
                         shows: MatchShows | None = None) -> list[ShotHindsight]:
    """ShotHindsight of every shot decision of `team` in one match directory whose kick the rcl has (the
    decisions matched to kicks as team.replay.outcomes matches them; unlike its samples, shots that ended
    play count here: a goal and a catch are what a shot is for and against); `shows` as match_hindsight's."""
    d = Path(directory)
    if not d.is_dir():
        raise ValueError(f"{d}: no such directory")
    shows = shows or MatchShows(oc.game_log_of(d))
    fc = shows.collector
    if team not in (fc.left, fc.right):
        raise ValueError(f"{d}: team {team!r} is not in this game (left {fc.left!r}, right {fc.right!r})")
    side = "l" if fc.left == team else "r"
    kicks = oc.kicks_by_unum(oc.read_contacts(oc.one_file(d, oc.COMMAND_LOGS, ".rcl")), team)
    out = []
    for unum, path in sorted(oc.player_logs(d, team).items()):
        own = [t for t, _ in kicks.get(unum, [])]
        decisions = [x for x in oc.read_decisions(path) if oc.is_kick_decision(x)]
        for dec, t in oc.match_decisions(decisions, kicks.get(unum, [])):
            if dec.kind != "shoot" or t is None:
                continue
            final = not any(t < u <= t + oc.MULTI_KICK_GAP for u in own)
            out.append(shows.shot(side, unum, t, dec.command, dec.p, final))
    return out
