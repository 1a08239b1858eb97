"""Match statistics from a game log (and optionally its text log): goals, passes, intercepts, shots,
possession, play-mode time, distance run and stamina. The definitions are in docs/logs.md.

Everything comes from the rcg's state flags and positions in one streaming pass; the rcl only adds
referee-call and command counts.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from team.replay import rcg as R
from team.replay.rcl import PLAYER, REFEREE, read_rcl

#: Play modes in which a touch by side X counts (with "_X" appended): restarts awarded to X.
RESTART_KINDS = ("free_kick", "kick_in", "corner_kick", "goal_kick", "indirect_free_kick", "kick_off",
                 "goalie_catch_ball", "penalty_kick", "penalty_setup", "penalty_ready", "penalty_taken")
#: A displacement above this between two play_on shows is a teleport (move/referee), not running.
TELEPORT_DIST = 3.0
TOUCH_KICK, TOUCH_TACKLE, TOUCH_CATCH = "kick", "tackle", "catch"


@dataclass
class Touch:
    """A valid ball touch: show index, cycle, side, slot (0..21), kind, and kick trajectory facts."""

    k: int
    time: int
    side: str
    slot: int
    kind: str
    shot: bool = False
    x: float = 0.0
    y: float = 0.0


@dataclass
class Shot:
    """A shot (see docs): when, who, from where, and how it ended."""

    time: int
    side: str
    unum: int
    x: float
    y: float
    outcome: str = "missed"  # goal | saved (opponent goalie touched next) | blocked | teammate | missed


@dataclass
class PlayerStats:
    """Per-player figures; distance in metres over play_on show pairs, stamina over the shows played."""

    side: str
    unum: int
    type: int = -1
    goalie: bool = False
    shows: int = 0
    distance: float = 0.0
    kicks: int = 0
    tackles: int = 0
    catches: int = 0
    passes: int = 0
    passes_received: int = 0
    passes_intercepted: int = 0
    intercepts: int = 0
    shots: int = 0
    stamina_min: float = math.nan
    stamina_mean: float = math.nan
    stamina_final: float = math.nan
    effort_min: float = math.nan
    recovery_final: float = math.nan
    capacity_final: float = math.nan
    tired_shows: int = 0
    commands: dict[str, int] = field(default_factory=dict)


@dataclass
class TeamStats:
    """Per-team totals."""

    side: str
    name: str | None
    goals: int = 0
    goals_against: int = 0
    goal_cycles: list[int] = field(default_factory=list)
    kicks: int = 0
    passes: int = 0
    passes_intercepted: int = 0
    intercepts: int = 0
    shots: int = 0
    tackles: int = 0
    catches: int = 0
    possession_cycles: int = 0
    possession_share: float = math.nan
    distance: float = 0.0
    referee: dict[str, int] = field(default_factory=dict)
    kick_commands: int = -1

    @property
    def pass_accuracy(self) -> float:
        """passes / (passes + passes_intercepted); NaN without attempts."""
        n = self.passes + self.passes_intercepted
        return self.passes / n if n else math.nan


@dataclass
class MatchStats:
    """All statistics of one log (pair); ``to_dict()`` gives plain JSON-able data."""

    rcg: str
    rcl: str | None
    version: int
    shows: int
    first_time: int
    last_time: int
    left: TeamStats
    right: TeamStats
    players: list[PlayerStats]
    playmode_shows: dict[str, int]
    play_on_cycles: int
    touches: int
    contested_touches: int
    shot_list: list[Shot]
    warnings: int = 0

    @property
    def score(self) -> tuple[int, int]:
        """(left goals, right goals)."""
        return self.left.goals, self.right.goals

    def team(self, side: str) -> TeamStats:
        """The TeamStats of side 'l' or 'r'."""
        return self.left if side == "l" else self.right

    def player(self, side: str, unum: int) -> PlayerStats:
        """The PlayerStats of (side, unum)."""
        return self.players[R.slot_index(side, unum)]

    def to_dict(self) -> dict[str, Any]:
        """Plain data (NaN becomes None) for JSON output."""
        d = asdict(self)
        d["score"] = list(self.score)
        for side in ("left", "right"):
            d[side]["pass_accuracy"] = getattr(self, side).pass_accuracy
        return _clean(d)


def _clean(obj: Any) -> Any:
    if isinstance(obj, float):
        return None if math.isnan(obj) else round(obj, 4)
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return _clean(float(obj))
    return obj


def touch_valid(playmode: str, side: str) -> bool:
    """Does a touch by ``side`` in a show with ``playmode`` count (play_on, goal, or X's own restart)?"""
    if playmode in ("play_on", "goal_l", "goal_r"):
        return True
    kind, _, who = playmode.rpartition("_")
    return who == side and kind in RESTART_KINDS


def is_shot(x: float, y: float, vx: float, vy: float, side: str, decay: float, goal_half_width: float,
            goal_x: float) -> bool:
    """Would a ball at (x, y) with velocity (vx, vy), decaying by ``decay`` a cycle and touched by no one,
    cross the goal line that ``side`` attacks between the posts?"""
    sign = R.side_sign(side)
    gx = sign * goal_x
    dx = (gx - x) * sign  # distance to the line, positive in front of it
    if dx <= 0.0:
        return abs(y) <= goal_half_width
    v = vx * sign
    if v <= 0.0 or v / (1.0 - decay) < dx:
        return False
    y_cross = y + vy * (dx / v)
    return abs(y_cross) <= goal_half_width


def match_stats(rcg_path: str | Path, rcl_path: str | Path | None = None, strict: bool = True) -> MatchStats:
    """Compute :class:`MatchStats` from an rcg (and optional rcl); raises :class:`LogError` on bad files."""
    stats = game_stats(R.read_rcg(rcg_path, strict=strict))
    if rcl_path is not None:
        _add_rcl(stats, rcl_path, strict)
    return stats


def game_stats(game: R.GameLog, on_show: Callable[[R.ShowFrame], None] | None = None) -> MatchStats:
    """:class:`MatchStats` of an opened game log in one pass, handing every show to ``on_show`` too (e.g.
    team.replay.outcomes.FrameCollector: one read of the file for both)."""
    acc = _Accumulator(game)
    for frame in game:
        acc.add(frame)
        if on_show is not None:
            on_show(frame)
    return acc.finish()


class _Accumulator:
    """The one-pass state machine: touch chain, possession, distances, stamina sums."""

    def __init__(self, game: R.GameLog) -> None:
        self.game = game
        self.decay = game.param("ball_decay", 0.94)
        self.goal_half = game.param("goal_width", 14.02) / 2.0
        self.goal_x = 52.5
        self.stamina_max = game.param("stamina_max", 8000.0)
        self.tired = game.param("effort_dec_thr", 0.3) * self.stamina_max
        self.k = -1
        self.prev: R.ShowFrame | None = None
        self.modes: Counter[str] = Counter()
        self.play_on = 0
        self.first_time = -1
        self.last_time = -1
        self.last: Touch | None = None
        self.broken = False
        self.touches = 0
        self.contested = 0
        self.shots: list[Shot] = []
        self.pending_shot: Shot | None = None
        self.pending_slot = -1
        self.possession = {"l": 0, "r": 0}
        self.goals: list[tuple[int, str]] = []
        self.score = (0, 0)
        self.distance = np.zeros(R.N_SLOTS)
        self.shows = np.zeros(R.N_SLOTS, dtype=np.int64)
        self.st_min = np.full(R.N_SLOTS, np.inf)
        self.st_sum = np.zeros(R.N_SLOTS)
        self.st_final = np.full(R.N_SLOTS, np.nan)
        self.eff_min = np.full(R.N_SLOTS, np.inf)
        self.rec_final = np.full(R.N_SLOTS, np.nan)
        self.cap_final = np.full(R.N_SLOTS, np.nan)
        self.tired_shows = np.zeros(R.N_SLOTS, dtype=np.int64)
        self.types = np.full(R.N_SLOTS, -1, dtype=np.int64)
        self.goalie = np.zeros(R.N_SLOTS, dtype=bool)
        self.kicks = np.zeros(R.N_SLOTS, dtype=np.int64)
        self.tackles = np.zeros(R.N_SLOTS, dtype=np.int64)
        self.catches = np.zeros(R.N_SLOTS, dtype=np.int64)
        self.passes = np.zeros(R.N_SLOTS, dtype=np.int64)
        self.received = np.zeros(R.N_SLOTS, dtype=np.int64)
        self.lost = np.zeros(R.N_SLOTS, dtype=np.int64)
        self.intercepts = np.zeros(R.N_SLOTS, dtype=np.int64)
        self.shot_counts = np.zeros(R.N_SLOTS, dtype=np.int64)
        self.names: tuple[str | None, str | None] = (None, None)

    def add(self, f: R.ShowFrame) -> None:
        self.k += 1
        k = self.k
        prev = self.prev
        mode = f.playmode
        self.modes[mode] += 1
        if self.first_time < 0:
            self.first_time = f.time
        self.last_time = f.time
        self.names = (f.team_l, f.team_r)
        st = f.ints[:, R.T_STATE]
        enabled = st != 0
        fl = f.floats
        self.goalie |= enabled & (st & R.STATE_GOALIE != 0)

        # ---- touches in this show
        kick = (st & R.STATE_KICK != 0) & (st & R.STATE_KICK_FAULT == 0)
        catch = (st & R.STATE_CATCH != 0) & (st & R.STATE_CATCH_FAULT == 0)
        tackle = (st & R.STATE_TACKLE != 0) & (st & R.STATE_TACKLE_FAULT == 0)
        if prev is not None:
            tackle &= f.ints[:, R.C_TACKLE] > prev.ints[:, R.C_TACKLE]
        touched_now = False
        any_touch = kick | catch | tackle
        if any_touch.any():
            slots = [int(i) for i in np.flatnonzero(any_touch)
                     if touch_valid(mode, "l" if i < 11 else "r")]
            if slots:
                touched_now = True
                self.kicks[[i for i in slots if kick[i]]] += 1
                self.tackles[[i for i in slots if tackle[i] and not kick[i]]] += 1
                self.catches[[i for i in slots if catch[i] and not kick[i]]] += 1
                sides = {("l" if i < 11 else "r") for i in slots}
                self.touches += 1
                if len(sides) == 2:
                    self.contested += 1
                    self._resolve(None)
                    self.last = None
                else:
                    if len(slots) > 1:
                        ref = prev if prev is not None else f
                        bx, by = ref.ball[0], ref.ball[1]
                        slots.sort(key=lambda i: math.hypot(ref.floats[i, 0] - bx, ref.floats[i, 1] - by))
                    i = slots[0]
                    side = "l" if i < 11 else "r"
                    kind = TOUCH_KICK if kick[i] else TOUCH_TACKLE if tackle[i] else TOUCH_CATCH
                    t = Touch(k, f.time, side, i, kind, x=f.ball[0], y=f.ball[1])
                    if kind == TOUCH_KICK:
                        t.shot = is_shot(f.ball[0], f.ball[1], f.ball[2], f.ball[3], side, self.decay,
                                         self.goal_half, self.goal_x)
                    self._resolve(t)
                    self.last = t
                    if t.shot:
                        self._new_shot(t)
                self.broken = False
        # ---- goals (score increases; after the touches: a kick may score in its own step)
        if (f.score_l, f.score_r) != self.score:
            for side, new, old in (("l", f.score_l, self.score[0]), ("r", f.score_r, self.score[1])):
                for _ in range(max(0, new - old)):
                    self.goals.append((f.time, side))
                    self._goal(side)
            self.score = (f.score_l, f.score_r)

        if not touched_now and mode != "play_on":
            self.broken = True
            self._close_pending("missed" if mode not in ("goal_l", "goal_r") else None)

        # ---- possession
        if mode == "play_on":
            self.play_on += 1
            if self.last is not None and not self.broken:
                self.possession[self.last.side] += 1

        # ---- distance (play_on -> play_on, no move, no teleport)
        if prev is not None and mode == "play_on" and prev.playmode == "play_on":
            d = np.hypot(fl[:, 0] - prev.floats[:, 0], fl[:, 1] - prev.floats[:, 1])
            ok = enabled & (prev.ints[:, R.T_STATE] != 0) & (d < TELEPORT_DIST)
            ok &= f.ints[:, R.C_MOVE] == prev.ints[:, R.C_MOVE]
            self.distance += np.where(ok, d, 0.0)

        # ---- stamina
        if enabled.any():
            s = fl[:, R.STAMINA]
            self.shows += enabled
            self.st_min = np.where(enabled, np.minimum(self.st_min, s), self.st_min)
            self.st_sum += np.where(enabled, s, 0.0)
            self.st_final = np.where(enabled, s, self.st_final)
            self.eff_min = np.where(enabled, np.minimum(self.eff_min, fl[:, R.EFFORT]), self.eff_min)
            self.rec_final = np.where(enabled, fl[:, R.RECOVERY], self.rec_final)
            self.cap_final = np.where(enabled, fl[:, R.CAPACITY], self.cap_final)
            self.tired_shows += enabled & (s < self.tired)
            self.types = np.where(enabled, f.ints[:, R.T_TYPE], self.types)
        self.prev = f

    def _resolve(self, new: Touch | None) -> None:
        """Close the chain from the last touch: pass, intercept, or nothing (dribble, broken, contested)."""
        last = self.last
        if new is not None:
            self._close_pending(self._shot_outcome(new))
        else:
            self._close_pending("blocked")
        if last is None or self.broken or last.kind != TOUCH_KICK or last.shot or new is None:
            return
        if new.side == last.side:
            if new.slot != last.slot:
                self.passes[last.slot] += 1
                self.received[new.slot] += 1
        else:
            self.lost[last.slot] += 1
            self.intercepts[new.slot] += 1

    def _shot_outcome(self, new: Touch) -> str:
        shot = self.pending_shot
        if shot is None:
            return ""
        if new.slot == self.pending_slot:
            return "dribble"
        if new.side == shot.side:
            return "teammate"
        return "saved" if self.goalie[new.slot] else "blocked"

    def _new_shot(self, t: Touch) -> None:
        side, unum = R.slot_player(t.slot)
        shot = Shot(t.time, side, unum, round(t.x, 3), round(t.y, 3))
        self.shots.append(shot)
        self.shot_counts[t.slot] += 1
        self.pending_shot = shot
        self.pending_slot = t.slot

    def _close_pending(self, outcome: str | None) -> None:
        """Give the open shot its outcome; a "dribble" (the shooter touched next) is no shot after all."""
        if self.pending_shot is not None and outcome:
            if outcome == "dribble":
                self.shots.remove(self.pending_shot)
                self.shot_counts[self.pending_slot] -= 1
            else:
                self.pending_shot.outcome = outcome
            self.pending_shot = None

    def _goal(self, side: str) -> None:
        """A goal for ``side``: the last kick (unbroken chain, same side) becomes a shot that scored."""
        last = self.last
        if last is not None and not self.broken and last.kind == TOUCH_KICK and last.side == side:
            if not last.shot:
                last.shot = True
                self._new_shot(last)
            if self.pending_shot is not None:
                self.pending_shot.outcome = "goal"
                self.pending_shot = None
        self.broken = True

    def finish(self) -> MatchStats:
        players: list[PlayerStats] = []
        for i in range(R.N_SLOTS):
            side, unum = R.slot_player(i)
            n = int(self.shows[i])
            p = PlayerStats(side, unum, type=int(self.types[i]), goalie=bool(self.goalie[i]), shows=n,
                            distance=round(float(self.distance[i]), 3), kicks=int(self.kicks[i]),
                            tackles=int(self.tackles[i]), catches=int(self.catches[i]),
                            passes=int(self.passes[i]), passes_received=int(self.received[i]),
                            passes_intercepted=int(self.lost[i]), intercepts=int(self.intercepts[i]),
                            shots=int(self.shot_counts[i]))
            if n:
                p.stamina_min = float(self.st_min[i])
                p.stamina_mean = float(self.st_sum[i] / n)
                p.stamina_final = float(self.st_final[i])
                p.effort_min = float(self.eff_min[i])
                p.recovery_final = float(self.rec_final[i])
                p.capacity_final = float(self.cap_final[i])
                p.tired_shows = int(self.tired_shows[i])
            players.append(p)
        teams = []
        for side, sl in (("l", slice(0, 11)), ("r", slice(11, 22))):
            t = TeamStats(side, self.names[0 if side == "l" else 1])
            t.goals = sum(1 for _, s in self.goals if s == side)
            t.goals_against = len(self.goals) - t.goals
            t.goal_cycles = [time for time, s in self.goals if s == side]
            t.kicks = int(self.kicks[sl].sum())
            t.passes = int(self.passes[sl].sum())
            t.passes_intercepted = int(self.lost[sl].sum())
            t.intercepts = int(self.intercepts[sl].sum())
            t.shots = int(self.shot_counts[sl].sum())
            t.tackles = int(self.tackles[sl].sum())
            t.catches = int(self.catches[sl].sum())
            t.possession_cycles = self.possession[side]
            t.distance = round(float(self.distance[sl].sum()), 3)
            teams.append(t)
        owned = self.possession["l"] + self.possession["r"]
        if owned:
            teams[0].possession_share = self.possession["l"] / owned
            teams[1].possession_share = self.possession["r"] / owned
        return MatchStats(
            rcg=str(self.game.path), rcl=None, version=self.game.version, shows=self.k + 1,
            first_time=self.first_time, last_time=self.last_time, left=teams[0], right=teams[1],
            players=players, playmode_shows=dict(self.modes), play_on_cycles=self.play_on,
            touches=self.touches, contested_touches=self.contested, shot_list=self.shots,
            warnings=self.game.warnings,
        )


def referee_key(call: str) -> tuple[str, str] | None:
    """``foul_charge_r`` -> ("r", "foul_charge"); ``yellow_card_r_11`` -> ("r", "yellow_card"); else None."""
    parts = call.split("_")
    if len(parts) >= 3 and parts[-2] in ("l", "r") and parts[-1].isdigit():  # goal_l_1, yellow_card_r_11
        return parts[-2], "_".join(parts[:-2])
    if len(parts) >= 2 and parts[-1] in ("l", "r"):
        return parts[-1], "_".join(parts[:-1])
    return None


def _add_rcl(stats: MatchStats, rcl_path: str | Path, strict: bool) -> None:
    """Referee calls per side (``foul_charge`` under the offending side) and command counts per player."""
    stats.rcl = str(rcl_path)
    names = {stats.left.name: "l", stats.right.name: "r"}
    referee = {"l": Counter(), "r": Counter()}
    commands: dict[tuple[str, int], Counter[str]] = {}
    for e in read_rcl(rcl_path, strict=strict):
        if e.kind == REFEREE and e.referee:
            key = referee_key(e.referee)
            if key is not None:
                referee[key[0]][key[1]] += 1
        elif e.kind == PLAYER and e.team in names:
            c = commands.setdefault((names[e.team], e.unum), Counter())
            for name in e.command_names():
                c[name] += 1
    for team in (stats.left, stats.right):
        team.referee = dict(sorted(referee[team.side].items()))
        team.kick_commands = 0
    for (side, unum), c in commands.items():
        if 1 <= unum <= 11:
            stats.player(side, unum).commands = dict(sorted(c.items()))
            stats.team(side).kick_commands += c.get("kick", 0)


def format_table(s: MatchStats) -> str:
    """A human-readable summary of :class:`MatchStats`."""
    L, Rt = s.left, s.right
    lines = [
        f"{s.rcg}  (ULG{s.version})" if s.version > 0 else f"{s.rcg}  (JSON)",
        f"{L.name or 'null'} {L.goals} - {Rt.goals} {Rt.name or 'null'}   "
        f"cycles {s.first_time}..{s.last_time}, {s.shows} shows, play_on {s.play_on_cycles}",
        "",
        f"{'':24}{'left':>12}{'right':>12}",
    ]

    def row(label: str, a: Any, b: Any) -> None:
        lines.append(f"{label:24}{a!s:>12}{b!s:>12}")

    def pct(v: float) -> str:
        return "-" if math.isnan(v) else f"{100 * v:.1f}%"

    row("goals", L.goals, Rt.goals)
    row("goal cycles", ",".join(map(str, L.goal_cycles)) or "-", ",".join(map(str, Rt.goal_cycles)) or "-")
    row("shots", L.shots, Rt.shots)
    row("kicks", L.kicks, Rt.kicks)
    if L.kick_commands >= 0:
        row("kick commands (rcl)", L.kick_commands, Rt.kick_commands)
    row("passes", L.passes, Rt.passes)
    row("passes intercepted", L.passes_intercepted, Rt.passes_intercepted)
    row("pass accuracy", pct(L.pass_accuracy), pct(Rt.pass_accuracy))
    row("intercepts", L.intercepts, Rt.intercepts)
    row("tackles", L.tackles, Rt.tackles)
    row("goalie catches", L.catches, Rt.catches)
    row("possession", pct(L.possession_share), pct(Rt.possession_share))
    row("distance run (m)", f"{L.distance:.0f}", f"{Rt.distance:.0f}")
    for key in sorted(set(L.referee) | set(Rt.referee)):
        row(f"ref: {key}", L.referee.get(key, 0), Rt.referee.get(key, 0))
    lines += ["", "play modes (shows): " + ", ".join(f"{k} {v}" for k, v in sorted(s.playmode_shows.items()))]
    lines += ["", f"{'player':8}{'type':>5}{'dist':>8}{'kick':>6}{'pass':>6}{'recv':>6}{'lost':>6}"
                  f"{'int':>5}{'shot':>5}{'stam min':>10}{'mean':>8}{'final':>8}{'tired':>7}"]
    for p in s.players:
        if not p.shows:
            continue
        tag = f"{p.side}{p.unum}{'g' if p.goalie else ''}"
        lines.append(f"{tag:8}{p.type:>5}{p.distance:>8.0f}{p.kicks:>6}{p.passes:>6}{p.passes_received:>6}"
                     f"{p.passes_intercepted:>6}{p.intercepts:>5}{p.shots:>5}{p.stamina_min:>10.0f}"
                     f"{p.stamina_mean:>8.0f}{p.stamina_final:>8.0f}{p.tired_shows:>7}")
    if s.warnings:
        lines.append(f"\n{s.warnings} malformed records skipped")
    return "\n".join(lines)
