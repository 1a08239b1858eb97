"""Player belief logs (what a player thought, cycle by cycle) and their comparison with the rcg truth.

Format: one CSV file per player, ``belief-<team>-<unum>.csv``, header line
``cycle,stoppage,self_x,self_y,self_body,ball_x,ball_y,ball_conf,ball_vx,ball_vy``. All positions, the
ball's velocity and the body angle are in ABSOLUTE field coordinates (the rcg's frame: +x towards the right
goal, +y down, degrees clockwise); a right-side player converts its own frame with ``mirror=True``.
``stoppage`` counts repeated cycle numbers (0 for the first sense of a cycle), matching the rcg ``stime``.
An unknown ball is NaN with ``ball_conf`` 0. Rows are written after the cycle's decision: what it acted on.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from team.replay.rcg import GameLog, slot_index

COLUMNS = ("cycle", "stoppage", "self_x", "self_y", "self_body", "ball_x", "ball_y", "ball_conf", "ball_vx",
           "ball_vy")
HEADER = ",".join(COLUMNS)
FILE_RE = re.compile(r"belief-(.+)-(\d+)\.csv$")
#: Ball-distance bins (metres, from the player's true position to the true ball).
BALL_BINS = ((0.0, 10.0), (10.0, 20.0), (20.0, 40.0), (40.0, math.inf))
#: The ball's velocity error is taken where it decides saves and interceptions: ball this near (m).
VEL_NEAR = 20.0


def belief_path(directory: str | Path, team: str, unum: int) -> Path:
    """The file a player (team name, uniform number) writes its beliefs to."""
    return Path(directory) / f"belief-{team}-{unum}.csv"


class BeliefWriter:
    """Buffered per-cycle belief logger; ``write`` costs one string format, I/O every ``flush_every`` rows."""

    def __init__(self, directory: str | Path, team: str, unum: int, mirror: bool = False,
                 flush_every: int = 500) -> None:
        self.path = belief_path(directory, team, unum)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.mirror = mirror
        self.flush_every = flush_every
        self._rows: list[str] = []
        self._fh = self.path.open("w", encoding="utf-8")
        self._fh.write(HEADER + "\n")
        self._fh.flush()

    def write(self, cycle: int, self_x: float, self_y: float, self_body: float,
              ball_x: float = math.nan, ball_y: float = math.nan, ball_conf: float = 0.0,
              stoppage: int = 0, ball_vx: float = math.nan, ball_vy: float = math.nan) -> None:
        """Record one cycle's beliefs (own frame when ``mirror``; converted to absolute here)."""
        if self.mirror:
            self_x, self_y, ball_x, ball_y = -self_x, -self_y, -ball_x, -ball_y
            ball_vx, ball_vy = -ball_vx, -ball_vy
            self_body = self_body + 180.0 if self_body <= 0.0 else self_body - 180.0
        self._rows.append(f"{cycle},{stoppage},{self_x:.3f},{self_y:.3f},{self_body:.2f},"
                          f"{ball_x:.3f},{ball_y:.3f},{ball_conf:.3f},{ball_vx:.4f},{ball_vy:.4f}\n")
        if len(self._rows) >= self.flush_every:
            self.flush()

    def flush(self) -> None:
        """Write buffered rows to the file."""
        if self._rows and self._fh is not None:
            self._fh.write("".join(self._rows))
            self._rows.clear()
            self._fh.flush()

    def close(self) -> None:
        """Flush and close (idempotent)."""
        if self._fh is not None:
            self.flush()
            self._fh.close()
            self._fh = None

    def __enter__(self) -> BeliefWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def read_belief(path: str | Path) -> np.ndarray:
    """Rows (N, 10) of a belief file; raises ValueError naming file and line when malformed."""
    p = Path(path)
    rows = []
    with p.open(encoding="utf-8") as fh:
        header = fh.readline().strip()
        if header != HEADER:
            raise ValueError(f"{p}:1: expected header {HEADER!r}")
        for n, line in enumerate(fh, start=2):
            if not line.strip():
                continue
            parts = line.split(",")
            if len(parts) != len(COLUMNS):
                raise ValueError(f"{p}:{n}: expected {len(COLUMNS)} columns, got {len(parts)}")
            try:
                rows.append([float(v) for v in parts])
            except ValueError:
                raise ValueError(f"{p}:{n}: non-numeric value") from None
    return np.array(rows, dtype=float).reshape(-1, len(COLUMNS))


@dataclass
class ErrorStat:
    """Count, mean and 95th percentile of an error sample."""

    n: int = 0
    mean: float = math.nan
    p95: float = math.nan

    @classmethod
    def of(cls, values: np.ndarray) -> ErrorStat:
        """Statistics of ``values`` (empty -> n 0, NaN)."""
        if len(values) == 0:
            return cls()
        return cls(len(values), float(np.mean(values)), float(np.percentile(values, 95)))


@dataclass
class BeliefReport:
    """Errors of one player's belief log against the truth."""

    team: str
    side: str
    unum: int
    rows: int
    matched: int
    self_pos: ErrorStat
    facing: ErrorStat
    ball_known: float
    ball: dict[str, ErrorStat] = field(default_factory=dict)
    ball_vel: ErrorStat = field(default_factory=ErrorStat)  # m/cycle, known ball within VEL_NEAR


class Truth:
    """The rcg as arrays, indexed by (time, stime): player positions, bodies and the ball."""

    def __init__(self, game: GameLog) -> None:
        index: dict[tuple[int, int], int] = {}
        pos, body, ball = [], [], []
        self.team_l: str | None = None
        self.team_r: str | None = None
        for f in game:
            index[(f.time, f.stime)] = len(pos)
            pos.append(f.floats[:, 0:2])
            body.append(f.floats[:, 4])
            ball.append(f.ball)
            self.team_l, self.team_r = f.team_l, f.team_r
        self.index = index
        self.pos = np.array(pos).reshape(-1, 22, 2)
        self.body = np.array(body).reshape(-1, 22)
        self.ball = np.array(ball).reshape(-1, 4)  # x, y, vx, vy

    def side_of(self, team: str) -> str | None:
        """'l'/'r' for a team name (or the literal side), None when it played in neither."""
        if team in ("l", "r"):
            return team
        return "l" if team == self.team_l else "r" if team == self.team_r else None


def compare_belief(truth: Truth, path: str | Path) -> BeliefReport:
    """Errors of one belief file (``belief-<team>-<unum>.csv``) against the truth."""
    p = Path(path)
    m = FILE_RE.search(p.name)
    if not m:
        raise ValueError(f"{p}: name is not belief-<team>-<unum>.csv")
    team, unum = m.group(1), int(m.group(2))
    side = truth.side_of(team)
    if side is None or not 1 <= unum <= 11:
        raise ValueError(f"{p}: team {team!r} unum {unum} did not play in this log "
                         f"({truth.team_l} vs {truth.team_r})")
    rows = read_belief(p)
    slot = slot_index(side, unum)
    idx = [truth.index.get((int(r[0]), int(r[1])), -1) for r in rows]
    ok = np.array([i >= 0 for i in idx], dtype=bool)
    sel = np.array([i for i in idx if i >= 0], dtype=np.int64)
    b = rows[ok]
    true_pos = truth.pos[sel, slot]
    self_err = np.hypot(b[:, 2] - true_pos[:, 0], b[:, 3] - true_pos[:, 1])
    facing = np.abs((b[:, 4] - truth.body[sel, slot] + 180.0) % 360.0 - 180.0)
    true_ball = truth.ball[sel, :2]
    known = (b[:, 7] > 0) & np.isfinite(b[:, 5]) & np.isfinite(b[:, 6])
    ball_err = np.hypot(b[:, 5] - true_ball[:, 0], b[:, 6] - true_ball[:, 1])
    dist = np.hypot(true_ball[:, 0] - true_pos[:, 0], true_ball[:, 1] - true_pos[:, 1])
    bins = {}
    for lo, hi in BALL_BINS:
        name = f"{lo:g}-{hi:g}" if math.isfinite(hi) else f"{lo:g}+"
        in_bin = known & (dist >= lo) & (dist < hi)
        bins[name] = ErrorStat.of(ball_err[in_bin])
    vel_err = np.hypot(b[:, 8] - truth.ball[sel, 2], b[:, 9] - truth.ball[sel, 3])
    near = known & (dist < VEL_NEAR) & np.isfinite(vel_err)
    return BeliefReport(team, side, unum, len(rows), int(ok.sum()), ErrorStat.of(self_err),
                        ErrorStat.of(facing), float(known.mean()) if len(known) else math.nan, bins,
                        ErrorStat.of(vel_err[near]))


def compare_beliefs(game: GameLog, directory: str | Path) -> list[BeliefReport]:
    """Reports for every ``belief-*.csv`` in ``directory``, sorted by side and unum."""
    files = sorted(Path(directory).glob("belief-*.csv"))
    if not files:
        raise ValueError(f"{directory}: no belief-<team>-<unum>.csv files")
    truth = Truth(game)
    reports = [compare_belief(truth, f) for f in files]
    return sorted(reports, key=lambda r: (r.side, r.unum))


def report_dict(r: BeliefReport) -> dict[str, Any]:
    """Plain data of a report for JSON (NaN -> None)."""
    def stat(s: ErrorStat) -> dict[str, Any]:
        return {"n": s.n, "mean": None if math.isnan(s.mean) else round(s.mean, 4),
                "p95": None if math.isnan(s.p95) else round(s.p95, 4)}
    return {"team": r.team, "side": r.side, "unum": r.unum, "rows": r.rows, "matched": r.matched,
            "self_pos": stat(r.self_pos), "facing": stat(r.facing),
            "ball_known": None if math.isnan(r.ball_known) else round(r.ball_known, 4),
            "ball": {k: stat(v) for k, v in r.ball.items()}, "ball_vel": stat(r.ball_vel)}
