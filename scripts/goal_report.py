"""Goal report: each goal a side conceded in game logs, where its shot came from, what the goalie could do.

Usage: python scripts/goal_report.py RCG_OR_DIR [...] [--side l|r]
Each goal is traced back to its shot (the last kick before the score changed: the ball's speed jumped). The
conceding goalie's state in the kick's show is replayed through our goalie's own stopping model
(team.behaviors.goalie.block_dash, doc physics) on the ball's real path: could he have stopped it from
where he was, and from his guard point at rest facing the ball? Session 4 found with it that from the real
state 1 of 65 helios goals was stoppable (the goalie stood too far out, off his point). It also counts the
field players goal-side of the ball at the kick (nearer the goal centre than the ball): session 5 found 0.4
on average before helios' goals (our markers had stepped out to helios' midfielders).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from team.behaviors import goalie as gk  # noqa: E402
from team.replay.rcg import ShowFrame, read_rcg, side_sign, slot_index  # noqa: E402
from team.replay.report_cli import rcg_paths, report_parser, run_report  # noqa: E402

KICK_JUMP = 0.3  # m/cycle of speed beyond the decayed one: the ball was kicked
LOOKBACK = 40  # cycles searched back from the goal for the shot


@dataclass(frozen=True)
class GoalRow:
    """One conceded goal, in the conceding side's frame (its goal at x = -52.5)."""

    time: int
    shot_time: int
    shot: tuple[float, float]
    speed: float
    keeper: tuple[float, float]
    guard: tuple[float, float]
    closest: float  # m: nearest the ball came to the goalie on its way in
    defender: float  # m: the conceding side's nearest field player to the ball at the kick
    goal_side: int  # the conceding side's field players nearer their goal centre than the ball at the kick
    stoppable_real: bool  # block_dash from the goalie's real position, velocity and body
    stoppable_guard: bool  # ... from his guard point, at rest, facing the ball

    @property
    def distance(self) -> float:
        """Shot distance to the goal centre."""
        return math.hypot(self.shot[0] + 52.5, self.shot[1])


def _shot_row(frames: dict[int, ShowFrame], goal_time: int, side: str) -> GoalRow | None:
    """The row for a goal against ``side`` scored at ``goal_time`` (None when no shot is found)."""
    m = side_sign(side)
    kick = None
    for t in range(goal_time - 1, goal_time - LOOKBACK, -1):
        a, b = frames.get(t - 1), frames.get(t)
        if a is None or b is None:
            continue
        if math.hypot(b.ball[2], b.ball[3]) > math.hypot(a.ball[2], a.ball[3]) * gk.BALL_DECAY + KICK_JUMP:
            kick = t
            break
    if kick is None or kick + 1 not in frames:
        return None
    f, nxt = frames[kick], frames[kick + 1]
    bx, by = m * f.ball[0], m * f.ball[1]
    vx, vy = m * (nxt.ball[0] - f.ball[0]), m * (nxt.ball[1] - f.ball[1])
    keeper = f.player(slot_index(side, 1))
    kx, ky, kvx, kvy = m * keeper.x, m * keeper.y, m * keeper.vx, m * keeper.vy
    kbody = keeper.body if side == "l" else keeper.body + 180.0
    path = gk.shot_path((bx, by), (vx, vy))
    real = bool(path) and gk.block_dash(kx, ky, kvx, kvy, kbody, path) is not None
    guard = gk.guard_point((bx, by))
    face = math.degrees(math.atan2(by - guard[1], bx - guard[0]))
    at_guard = bool(path) and gk.block_dash(guard[0], guard[1], 0.0, 0.0, face, path) is not None
    closest = math.inf
    for t in range(kick, goal_time):
        g = frames.get(t)
        if g is not None:
            p = g.player(slot_index(side, 1))
            closest = min(closest, math.hypot(p.x - g.ball[0], p.y - g.ball[1]))
    rows = [slot_index(side, u) for u in range(2, 12)]
    pos = f.pos[rows]
    defender = float(np.min(np.hypot(pos[:, 0] - f.ball[0], pos[:, 1] - f.ball[1])))
    gx = -52.5 * m  # the conceding goal's centre in the rcg's frame
    ball_d = math.hypot(f.ball[0] - gx, f.ball[1])
    goal_side = int(np.sum(np.hypot(pos[:, 0] - gx, pos[:, 1]) < ball_d))
    return GoalRow(goal_time, kick, (bx, by), math.hypot(vx, vy), (kx, ky), guard, closest, defender,
                   goal_side, real, at_guard)


def goal_report(rcg: str | Path, side: str = "l") -> list[GoalRow]:
    """Every goal conceded by ``side`` ("l" or "r") in the game log, in order."""
    if side not in ("l", "r"):
        raise ValueError(f"side must be 'l' or 'r', not {side!r}")
    frames = {f.time: f for f in read_rcg(rcg, strict=False) if not f.stime}
    out = []
    prev = None
    for t in sorted(frames):
        f = frames[t]
        against = f.score_r if side == "l" else f.score_l
        if prev is not None and against > prev:
            row = _shot_row(frames, t, side)
            if row is not None:
                out.append(row)
        prev = against
    return out


def _yes(flag: bool) -> str:
    return "yes" if flag else "no"


def _line(name: str, r: GoalRow) -> str:
    """One goal as a printed line."""
    return (f"{name} goal {r.time}: shot at {r.shot_time} from ({r.shot[0]:.1f}, {r.shot[1]:.1f}), "
            f"{r.distance:.1f} m, {r.speed:.2f} m/cycle | goalie ({r.keeper[0]:.1f}, {r.keeper[1]:.1f}), "
            f"{math.dist(r.keeper, r.guard):.2f} m off his guard point, the ball passed {r.closest:.2f} m "
            f"from him | nearest defender {r.defender:.1f} m, {r.goal_side} goal-side | stoppable: from his "
            f"state {_yes(r.stoppable_real)}, from the guard point {_yes(r.stoppable_guard)}")


def main(argv: list[str] | None = None) -> int:
    """Print one line per conceded goal and a summary; 2 on bad input."""
    ap = report_parser(__doc__, inputs="logs", team=False)
    ap.add_argument("--side", default="l", choices=("l", "r"), help="the conceding side (default l)")
    args = ap.parse_args(argv)

    def body() -> None:
        rows: list[GoalRow] = []
        paths = rcg_paths(args.logs)
        for path in paths:
            for r in goal_report(path, args.side):
                rows.append(r)
                print(_line(path.name, r))
        if not rows:
            print(f"no goals against side {args.side} in {len(paths)} log(s)")
            return
        n = len(rows)
        med = sorted(r.distance for r in rows)[n // 2]
        print(f"{n} goals in {len(paths)} log(s): median shot distance {med:.1f} m; stoppable (block_dash) "
              f"from the goalie's state {sum(r.stoppable_real for r in rows)}, from his guard point "
              f"{sum(r.stoppable_guard for r in rows)}; median nearest defender "
              f"{sorted(r.defender for r in rows)[n // 2]:.1f} m; field players goal-side of the ball at the "
              f"shot: {sum(r.goal_side for r in rows) / n:.1f} on average")

    return run_report("goal_report", body)


if __name__ == "__main__":
    sys.exit(main())
