"""Outcomes of our logged with-ball decisions in real matches, and calibration of their success estimates.

Each INFO line ``MODE UNUM at (X, Y): KIND -> CMD (REASON; p P)`` of team.agent is matched to the rcl
command that carried it (cycle t); the outcome is who touches the ball next (kick/tackle/catch within
:data:`TOUCH_RADIUS` of the ball), for a hold whether an opponent touches it within the cycles the hold is
valued for (after a stop the next touch is nearly always the holder's own kick). :func:`calibrate` compares
the predicted p with the kept rate per kind and :func:`fit_shift` finds the margin shift (cycles) that best
corrects p.
"""

from __future__ import annotations

import logging
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from team.replay.rcg import ShowFrame, read_rcg, slot_player
from team.replay.rcl import PLAYER, read_rcl
from team.tactics.decide import HOLD_CYCLES

log = logging.getLogger(__name__)

TOUCH_RADIUS = 1.3  # a kick/tackle/catch counts as a touch when the sender is this close to the ball
MULTI_KICK_GAP = 2  # a shooter touching again within this many cycles is still taking the same shot
BUCKETS = ((0.0, 0.4), (0.4, 0.7), (0.7, 0.9), (0.9, 1.0))
SHIFT_GRID = tuple(-2.0 + 0.25 * i for i in range(41))  # -2 .. 8 cycles
P_CLIP = 1e-4
MIN_FIT = 10  # fewer samples of a kind than this: no shift is fitted
TOUCH_NAMES = ("kick", "tackle", "catch")

_NUM = r"[-+]?(?:\d+(?:\.\d*)?|nan|inf)"
_DECISION_RE = re.compile(
    r"team\.agent: (\S+) (\d+) at \((" + _NUM + r"), (" + _NUM + r")\): (\w+) -> (\(.*?\)) \((.*); p ("
    + _NUM + r")\)\s*$"
)


@dataclass(frozen=True)
class Decision:
    """One logged with-ball decision of a player."""

    mode: str
    unum: int
    x: float
    y: float
    kind: str
    command: str
    reason: str
    p: float


@dataclass(frozen=True)
class Command:
    """A ball-contact command (kick/tackle/catch) as the rcl recorded it: cycle, sender and text."""

    time: int
    team: str
    unum: int
    text: str


@dataclass(frozen=True)
class Frame:
    """What the outcome rule needs of one rcg show: play mode, ball, player positions by (side, unum)."""

    time: int
    playmode: str
    ball: tuple[float, float]
    players: Mapping[tuple[str, int], tuple[float, float]]


@dataclass(frozen=True)
class Touch:
    """A ball touch: a contact command sent by a player within :data:`TOUCH_RADIUS` of the ball."""

    time: int
    team: str
    unum: int


@dataclass(frozen=True)
class Sample:
    """A matched decision with its outcome: kept is True when our team touched the ball next."""

    kind: str
    p: float
    kept: bool
    time: int
    unum: int
    next_team: str
    next_unum: int
    x: float = math.nan  # where the decision was made (the logged player position, our frame)
    y: float = math.nan
    command: str = ""  # the logged command and reason (team.replay.hindsight rebuilds the kick from them)
    reason: str = ""


@dataclass
class Counts:
    """How many decisions fell where: used as samples, or skipped for which reason."""

    decisions: int = 0  # play_on kick decisions in the player logs
    unmatched: int = 0  # no identical kick command found in the rcl
    no_ball: int = 0  # the kicker was not within TOUCH_RADIUS of the real ball (a world-model error)
    no_touch: int = 0  # nobody touched the ball afterwards
    mode_change: int = 0  # the play mode left play_on before the next touch
    multi_kick: int = 0  # intermediate kick of a multi-kick shot
    bad_p: int = 0  # p not a finite number
    samples: int = 0

    def add(self, other: Counts) -> None:
        """Add another directory's counts to these."""
        for name in self.__dataclass_fields__:
            setattr(self, name, getattr(self, name) + getattr(other, name))

    def line(self) -> str:
        """One summary line."""
        return (f"{self.decisions} kick decisions: {self.samples} used, {self.unmatched} unmatched in the "
                f"rcl, {self.no_ball} without the ball in reach, {self.mode_change} mode change, "
                f"{self.multi_kick} multi-kick shot, {self.no_touch} no later touch, {self.bad_p} bad p")


@dataclass(frozen=True)
class Bucket:
    """Samples whose p lies in [lo, hi) (the last bucket includes 1)."""

    lo: float
    hi: float
    n: int
    mean_p: float
    kept_rate: float


@dataclass(frozen=True)
class KindCalibration:
    """Calibration of one action kind: predicted vs realized, by p bucket, and the fitted margin shift."""

    kind: str
    n: int
    mean_p: float
    kept_rate: float
    brier: float
    buckets: tuple[Bucket, ...]
    shift: float | None = None  # None when n < MIN_FIT
    brier_shifted: float | None = None


@dataclass
class MatchResult:
    """Samples of one or more match directories and the counts of what was skipped."""

    samples: list[Sample] = field(default_factory=list)
    counts: Counts = field(default_factory=Counts)


# ------------------------------------------------------------------------------------------- pure core


def parse_decision(line: str) -> Decision | None:
    """The decision in a team.agent with-ball log line; None for any other line."""
    m = _DECISION_RE.search(line)
    if m is None:
        return None
    return Decision(m[1], int(m[2]), float(m[3]), float(m[4]), m[5], m[6], m[7], float(m[8]))


BAND_EDGES = (-52.5, -26.25, 0.0, 26.25, 52.5)  # x bands of the decision table (our frame: we attack +x)


def decisions_by_band(decisions: Iterable[Decision],
                      edges: Sequence[float] = BAND_EDGES) -> dict[str, list[int]]:
    """kind -> play_on decision counts per x band ([edges[i], edges[i+1]), the last band closed; outside the
    edges clamped to the end bands): where on the pitch the with-ball play happens and where it stops."""
    out: dict[str, list[int]] = {}
    inner = edges[1:-1]
    for d in decisions:
        if d.mode != "play_on" or not math.isfinite(d.x):
            continue
        band = sum(d.x >= e for e in inner)
        out.setdefault(d.kind, [0] * (len(edges) - 1))[band] += 1
    return out


def is_kick_decision(d: Decision) -> bool:
    """True for the decisions the calibration uses: play_on and a kick command."""
    return d.mode == "play_on" and d.command.startswith("(kick")


def match_decisions(decisions: Iterable[Decision],
                    kicks: Sequence[tuple[int, str]]) -> list[tuple[Decision, int | None]]:
    """Cycle of each of one player's decisions: the first unused (time, text) kick at or after the last match
    with the identical text (None when there is none; the kicks stay available for later decisions)."""
    out: list[tuple[Decision, int | None]] = []
    qi = 0
    for d in decisions:
        j = qi
        while j < len(kicks) and kicks[j][1] != d.command:
            j += 1
        if j < len(kicks):
            out.append((d, kicks[j][0]))
            qi = j + 1
        else:
            out.append((d, None))
    return out


def find_touches(commands: Iterable[Command], frames: Mapping[int, Frame], sides: Mapping[str, str],
                 radius: float = TOUCH_RADIUS) -> list[Touch]:
    """The contact commands whose sender was within `radius` of the ball in that cycle's frame, by time.

    `sides` maps a team name to 'l'/'r'; commands of other teams or at cycles without a frame are dropped.
    """
    out: list[Touch] = []
    for c in commands:
        f = frames.get(c.time)
        side = sides.get(c.team)
        if f is None or side is None:
            continue
        xy = f.players.get((side, c.unum))
        if xy is None:
            continue
        if math.hypot(xy[0] - f.ball[0], xy[1] - f.ball[1]) < radius:
            out.append(Touch(c.time, c.team, c.unum))
    out.sort(key=lambda t: t.time)
    return out


def outcomes(matched: Iterable[tuple[Decision, int | None]], touches: Sequence[Touch],
             frames: Mapping[int, Frame], team: str, side: str | None = None) -> MatchResult:
    """Outcome of each matched decision of `team`: the next touch after its cycle (see the module doc).

    When both teams touch in that cycle the opponent's touch counts (contested: not kept). Skipped:
    unmatched decisions, decisions whose kicker was not within TOUCH_RADIUS of the ball (needs the team's
    `side`; the player believed he had a ball he had not), no later touch, a frame after the kick cycle up
    to the touch cycle not in play_on, and a shooter touching again within MULTI_KICK_GAP cycles.
    """
    times = [t.time for t in touches]
    res = MatchResult()
    c = res.counts
    for d, t in matched:
        c.decisions += 1
        if t is None:
            c.unmatched += 1
            continue
        f0 = frames.get(t)
        xy = f0.players.get((side, d.unum)) if f0 is not None and side is not None else None
        if xy is not None and math.hypot(xy[0] - f0.ball[0], xy[1] - f0.ball[1]) >= TOUCH_RADIUS:
            c.no_ball += 1
            continue
        if d.kind == "hold":  # not the next touch: that is nearly always the holder's own next kick
            held = _hold_outcome(touches, times, frames, t, team)
            if held is None:
                c.mode_change += 1
                continue
            c.samples += 1
            by = held[1] if held[1] is not None else Touch(t, team, d.unum)  # kept: still the holder's
            res.samples.append(Sample(d.kind, d.p, held[0], t, d.unum, by.team, by.unum, d.x, d.y, d.command,
                                      d.reason))
            continue
        i = _first_after(times, t)
        if i is None:
            c.no_touch += 1
            continue
        nxt = touches[i]
        j = i
        while j < len(touches) and touches[j].time == nxt.time:  # a contested ball goes to the opponent
            if touches[j].team != team:
                nxt = touches[j]
                break
            j += 1
        span = range(t + 1, nxt.time + 1)
        if any((f := frames.get(tt)) is not None and f.playmode != "play_on" for tt in span):
            c.mode_change += 1
            continue
        if d.kind == "shoot" and nxt.team == team and nxt.unum == d.unum and nxt.time - t <= MULTI_KICK_GAP:
            c.multi_kick += 1
            continue
        if not math.isfinite(d.p):
            c.bad_p += 1
            continue
        c.samples += 1
        res.samples.append(Sample(d.kind, d.p, nxt.team == team, t, d.unum, nxt.team, nxt.unum, d.x, d.y,
                                  d.command, d.reason))
    return res


def _hold_outcome(touches: Sequence[Touch], times: Sequence[int], frames: Mapping[int, Frame], t: int,
                  team: str) -> tuple[bool, Touch | None] | None:
    """(kept, the opponent's touch that lost it) of a hold at cycle t: lost when an opponent touched the ball
    in the HOLD_CYCLES after (what its p is about); None when play stopped within them."""
    span = range(t + 1, t + 1 + int(HOLD_CYCLES))
    if any((f := frames.get(tt)) is None or f.playmode != "play_on" for tt in span):
        return None
    i = _first_after(times, t)
    while i is not None and i < len(touches) and touches[i].time in span:
        if touches[i].team != team:
            return False, touches[i]
        i += 1
    return True, None


def _first_after(times: Sequence[int], t: int) -> int | None:
    lo, hi = 0, len(times)
    while lo < hi:
        mid = (lo + hi) // 2
        if times[mid] <= t:
            lo = mid + 1
        else:
            hi = mid
    return lo if lo < len(times) else None


def shifted(p: np.ndarray, delta: float, scale: float) -> np.ndarray:
    """p' = sigmoid(logit(p) - delta / scale), p clipped to [P_CLIP, 1 - P_CLIP] first."""
    q = np.clip(np.asarray(p, dtype=float), P_CLIP, 1.0 - P_CLIP)
    z = np.log(q / (1.0 - q)) - delta / scale
    return 1.0 / (1.0 + np.exp(-z))


def brier(p: Sequence[float] | np.ndarray, kept: Sequence[bool] | np.ndarray) -> float:
    """Mean squared difference between predicted p and the 0/1 outcome."""
    pa = np.asarray(p, dtype=float)
    ka = np.asarray(kept, dtype=float)
    return float(np.mean((pa - ka) ** 2))


def fit_shift(p_list: Sequence[float], kept_list: Sequence[bool], scale: float,
              grid: Sequence[float] = SHIFT_GRID) -> float:
    """The margin shift (cycles, from `grid`) minimising the Brier score of :func:`shifted` p.

    Ties go to the smallest shift. Raises ValueError on empty or unequal lists or scale <= 0."""
    if len(p_list) != len(kept_list) or not p_list:
        raise ValueError(f"fit_shift needs equal non-empty lists ({len(p_list)} p, {len(kept_list)} kept)")
    if scale <= 0:
        raise ValueError(f"fit_shift: scale must be > 0 (got {scale})")
    p = np.asarray(p_list, dtype=float)
    k = np.asarray(kept_list, dtype=float)
    g = np.asarray(grid, dtype=float)
    q = np.clip(p, P_CLIP, 1.0 - P_CLIP)
    z = np.log(q / (1.0 - q))[None, :] - g[:, None] / scale
    scores = np.mean((1.0 / (1.0 + np.exp(-z)) - k[None, :]) ** 2, axis=1)
    return float(g[int(np.argmin(scores))])


def _bucket_of(p: float) -> int:
    for i, (_, hi) in enumerate(BUCKETS[:-1]):
        if p < hi:
            return i
    return len(BUCKETS) - 1


def calibrate(samples: Iterable[Sample], scale: float, min_fit: int = MIN_FIT) -> list[KindCalibration]:
    """Per-kind calibration (sorted by kind); the shift is fitted for kinds with >= `min_fit` samples."""
    by_kind: dict[str, list[Sample]] = {}
    for s in samples:
        by_kind.setdefault(s.kind, []).append(s)
    out: list[KindCalibration] = []
    for kind in sorted(by_kind):
        rows = by_kind[kind]
        p = [s.p for s in rows]
        k = [s.kept for s in rows]
        buckets = []
        for bi, (lo, hi) in enumerate(BUCKETS):
            sel = [s for s in rows if _bucket_of(s.p) == bi]
            n = len(sel)
            buckets.append(Bucket(lo, hi, n, sum(s.p for s in sel) / n if n else math.nan,
                                  sum(s.kept for s in sel) / n if n else math.nan))
        shift = brier_shifted = None
        if len(rows) >= min_fit:
            shift = fit_shift(p, k, scale)
            brier_shifted = brier(shifted(np.asarray(p), shift, scale), k)
        out.append(KindCalibration(kind, len(rows), sum(p) / len(p), sum(k) / len(k), brier(p, k),
                                   tuple(buckets), shift, brier_shifted))
    return out


def format_table(cals: Sequence[KindCalibration], scale: float) -> str:
    """Text table: per kind n, mean p, kept rate, Brier, the p buckets (n, kept rate) and the fitted shift."""
    heads = ["p<.4", ".4-.7", ".7-.9", ">=.9"]
    lines = [f"{'kind':8s} {'n':>5s} {'mean p':>6s} {'kept':>5s} {'Brier':>6s} | "
             + " ".join(f"{h:>11s}" for h in heads) + " | shift Brier'"]
    for c in cals:
        cells = " ".join(f"{b.n:4d} {b.kept_rate:4.2f}  " if b.n else f"{'-':>4s}{'':7s}" for b in c.buckets)
        if c.shift is not None and c.brier_shifted is not None:
            edge = "*" if c.shift in (SHIFT_GRID[0], SHIFT_GRID[-1]) else " "
            shift = f"{c.shift:5.2f}{edge}{c.brier_shifted:6.3f}"
        else:
            shift = f"{'-':>5s} {'-':>6s}"
        head = f"{c.kind:8s} {c.n:5d} {c.mean_p:6.2f} {c.kept_rate:5.2f} {c.brier:6.3f}"
        lines.append(f"{head} | {cells} | {shift}")
    lines.append(f"buckets: n and kept rate; shift: cycles s minimising the Brier score of "
                 f"p' = sigmoid(logit p - s/{scale:g}) (n >= {MIN_FIT}; * at the end of the grid "
                 f"{SHIFT_GRID[0]:g}..{SHIFT_GRID[-1]:g}: the best may lie beyond)")
    return "\n".join(lines)


# ------------------------------------------------------------------------------------------- I/O shell


GAME_LOGS = ("*.rcg", "*.rcg.gz")  # the server's game logs, plain or gzipped
COMMAND_LOGS = ("*.rcl", "*.rcl.gz")  # and its command logs


def game_log_of(arg: str | Path) -> Path:
    """The .rcg an argument names: a match directory holding one (see one_file), or the file itself;
    ValueError naming the path otherwise."""
    p = Path(arg)
    if p.is_dir():
        return one_file(p, GAME_LOGS, ".rcg")
    if not p.is_file():
        raise ValueError(f"{p}: no such file or directory")
    return p


def match_files_in(directory: Path, patterns: tuple[str, ...] = GAME_LOGS) -> list[Path]:
    """The files of `directory` matching `patterns` (game logs by default), sorted; the server's
    incomplete.* (a running match's, or an aborted one's dangling link) left out."""
    return sorted(p for p in {p for pat in patterns for p in directory.glob(pat)}
                  if not p.name.startswith("incomplete."))


def one_file(directory: Path, patterns: tuple[str, ...], what: str) -> Path:
    """The one file of `directory` matching `patterns` (see match_files_in), else ValueError naming the
    directory."""
    found = match_files_in(directory, patterns)
    if not found:
        raise ValueError(f"{directory}: no {what} file")
    if len(found) > 1:
        raise ValueError(f"{directory}: several {what} files ({', '.join(p.name for p in found)})")
    return found[0]


def player_logs(directory: Path, team: str) -> dict[int, Path]:
    """unum -> the player log TEAM-UNUM.log in `directory`."""
    rx = re.compile(re.escape(team) + r"-(\d+)\.log")
    out = {}
    for p in directory.glob(f"{team}-*.log"):
        m = rx.fullmatch(p.name)
        if m:
            out[int(m[1])] = p
    return out


FramesRead = tuple[dict[int, Frame], str | None, str | None]  # read_frames: frames by cycle, left, right


def read_frames(rcg_path: Path) -> FramesRead:
    """The first show of each cycle as a :class:`Frame`, and the left and right team names."""
    fc = FrameCollector()
    for f in read_rcg(rcg_path).frames():
        fc(f)
    return fc.frames, fc.left, fc.right


class FrameCollector:
    """read_frames one show at a time: call it with each show; a report that also feeds the shows to other
    consumers (team.replay.stats.game_stats) reads the file once."""

    def __init__(self) -> None:
        self.frames: dict[int, Frame] = {}
        self.left: str | None = None
        self.right: str | None = None

    def __call__(self, f: ShowFrame) -> None:
        if f.stime:
            return
        self.left = f.team_l or self.left
        self.right = f.team_r or self.right
        pos = f.pos.tolist()
        self.frames[f.time] = Frame(f.time, f.playmode, (float(f.ball[0]), float(f.ball[1])),
                                    {slot_player(i): (xy[0], xy[1]) for i, xy in enumerate(pos)})


def read_contacts(rcl_path: Path) -> list[Command]:
    """Every kick/tackle/catch command of every player in the rcl outside stoppages, in file order."""
    out = []
    for e in read_rcl(rcl_path, strict=False):
        if e.kind != PLAYER or e.team is None or e.stoppage:
            continue
        for cmd, name in zip(e.commands, e.command_names(), strict=True):
            if name in TOUCH_NAMES:
                out.append(Command(e.time, e.team, e.unum, cmd))
    return out


def kicks_by_unum(contacts: Iterable[Command], team: str) -> dict[int, list[tuple[int, str]]]:
    """`team`'s kick commands as (cycle, text) per player, in file order: what match_decisions matches."""
    kicks: dict[int, list[tuple[int, str]]] = {}
    for c in contacts:
        if c.team == team and c.text.startswith("(kick"):
            kicks.setdefault(c.unum, []).append((c.time, c.text))
    return kicks


def read_decisions(path: Path) -> list[Decision]:
    """The decision lines of one player log."""
    with path.open(encoding="utf-8", errors="replace") as fh:
        return [d for d in map(parse_decision, fh) if d is not None]


def match_directory(directory: str | Path, team: str = "DelaunayFC",
                    frames_read: FramesRead | None = None) -> MatchResult:
    """Samples of one match directory (one .rcg, one .rcl, TEAM-UNUM.log players logged at INFO);
    ``frames_read``: read_frames of its rcg when the caller has read it already (it is read once)."""
    d = Path(directory)
    if not d.is_dir():
        raise ValueError(f"{d}: no such directory")
    rcg = one_file(d, GAME_LOGS, ".rcg")
    rcl = one_file(d, COMMAND_LOGS, ".rcl")
    logs = player_logs(d, team)
    if not logs:
        raise ValueError(f"{d}: no player logs {team}-UNUM.log")
    decisions = {u: read_decisions(p) for u, p in sorted(logs.items())}
    if not any(decisions.values()):
        raise ValueError(f"{d}: no with-ball decision lines in {team}-*.log "
                         "(run the players with --log-level INFO)")
    frames, left, right = frames_read if frames_read is not None else read_frames(rcg)
    if team not in (left, right):
        raise ValueError(f"{rcg}: team {team!r} is not in this game (left {left!r}, right {right!r})")
    sides = {n: s for n, s in ((left, "l"), (right, "r")) if n is not None}
    contacts = read_contacts(rcl)
    touches = find_touches(contacts, frames, sides)
    kicks = kicks_by_unum(contacts, team)
    result = MatchResult()
    for unum, ds in decisions.items():
        matched = match_decisions([x for x in ds if is_kick_decision(x)], kicks.get(unum, []))
        r = outcomes(matched, touches, frames, team, sides[team])
        result.samples.extend(r.samples)
        result.counts.add(r.counts)
    log.info("%s: %s", d, result.counts.line())
    return result


def match_directories(directories: Iterable[str | Path], team: str = "DelaunayFC") -> MatchResult:
    """Samples of several match directories pooled."""
    out = MatchResult()
    for d in directories:
        r = match_directory(d, team)
        out.samples.extend(r.samples)
        out.counts.add(r.counts)
    return out
