"""Our goalie's guard policy replayed on the real ball of the shots against us: from his real state LEAD
cycles before each shot, his own `goalie.guard_step` moves (noise-free body model, the ball as the rcg has it)
up to the kick; then, seen one cycle late, could `block_dash` stop the shot? Printed beside the same question
for his real state at the kick, and for a goalie at rest on the guard point.

By default the shots are the goals conceded (goal_report). Goals are the shots his real state did NOT stop,
so on them "real state: 0" is selection, not evidence: `--all-shots` replays every shot on target
(team.replay.stats, any outcome) and splits the verdicts by outcome. `--beliefs` reads the goalie's belief
log (belief-<team>-1.csv beside the rcg, bench_play --beliefs) and prints what he believed in the cycles
before each shot against the rcg's truth: his position, the ball, its velocity, the guard point, and the
cycle his belief first shows the shot on target.

Usage: python scripts/goalie_replay.py DIR_OR_RCG [...] [--lead N] [--side l|r] [--all-shots] [--beliefs]
"""

from __future__ import annotations

import math
import sys
from collections import Counter, defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import goal_report as gr

from team.agent import predict_ball
from team.behaviors import goalie as gk
from team.body import DEFAULT_BODY, step_dash, turn_actual
from team.geometry import RAD, normalize_angle
from team.replay.belief import belief_path, read_belief
from team.replay.rcg import ShowFrame, read_rcg, side_sign, slot_index
from team.replay.report_cli import rcg_paths, reading, report_parser, run_report
from team.replay.stats import match_stats

State = tuple[float, float, float, float, float]  # x, y, vx, vy, body (our frame)
Step = Callable[..., "str | None"]


def apply(cmd: str, s: State) -> State:
    """The goalie's state one step after `cmd` (dash or turn; anything else coasts), noise-free."""
    x, y, vx, vy, body = s
    name, *args = cmd[1:-1].split()
    if name == "dash":
        theta = float(args[1]) if len(args) > 1 else 0.0
        nx, ny, nvx, nvy = step_dash(x, y, vx, vy, body, float(args[0]), theta, 1.0, DEFAULT_BODY)
        return nx, ny, nvx, nvy, body
    if name == "turn":
        body = normalize_angle(body + turn_actual(float(args[0]), math.hypot(vx, vy),
                                                  DEFAULT_BODY.inertia_moment))
    d = DEFAULT_BODY.player_decay
    return x + vx, y + vy, vx * d, vy * d, body


def run_to(s: State, target: tuple[float, float]) -> str:
    """The far-point move (as the agent's go-or-face): turn to the target when more than 30 degrees off, else
    dash at full power."""
    x, y, vx, vy, body = s
    if math.hypot(target[0] - x, target[1] - y) < 0.3:
        return "(turn 0)"
    d = normalize_angle(math.atan2(target[1] - y, target[0] - x) * RAD - body)
    if abs(d) > 30.0:
        return f"(turn {d * (1.0 + DEFAULT_BODY.inertia_moment * math.hypot(vx, vy)):.4g})"
    return "(dash 100 0)"


def _ball(frames: dict[int, ShowFrame], t: int, m: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Ball position at t and its velocity as a sighting would show it (displacement since t-1, decayed)."""
    f, p = frames[t], frames[t - 1]
    vel = (m * (f.ball[0] - p.ball[0]) * gk.BALL_DECAY, m * (f.ball[1] - p.ball[1]) * gk.BALL_DECAY)
    return (m * f.ball[0], m * f.ball[1]), vel


def _keeper(frames: dict[int, ShowFrame], t: int, side: str) -> State:
    m = side_sign(side)
    k = frames[t].player(slot_index(side, 1))
    return m * k.x, m * k.y, m * k.vx, m * k.vy, k.body if side == "l" else normalize_angle(k.body + 180.0)


def replay(frames: dict[int, ShowFrame], shot_time: int, side: str, lead: int, step: Step = gk.guard_step,
           kinds: Counter | None = None) -> tuple[bool, bool, bool] | None:
    """(stoppable from the simulated state, from the real state, at rest on the guard point), each seen one
    cycle late; None when frames are missing or the shot does not head for the goal."""
    if any(t not in frames for t in range(shot_time - lead - 1, shot_time + 2)):
        return None
    m = side_sign(side)
    (bx, by), _ = _ball(frames, shot_time, m)
    nx = frames[shot_time + 1]
    path = gk.shot_path((bx, by), (m * nx.ball[0] - bx, m * nx.ball[1] - by))
    if not path:
        return None
    s = _keeper(frames, shot_time - lead, side)
    for t in range(shot_time - lead, shot_time + 1):  # his command in the kick's cycle is still a guard move
        ball, vel = _ball(frames, t, m)
        target = gk.guard_point(predict_ball(ball, vel))
        cmd = step(s[0], s[1], s[2], s[3], s[4], target, ball, 100.0) or run_to(s, target)
        if kinds is not None:
            kinds[cmd[1:].split()[0].rstrip(")")] += 1
        s = apply(cmd, s)
    sim = gk.block_dash(*s, path[1:]) is not None
    r = _keeper(frames, shot_time, side)
    real = gk.block_dash(*apply("(turn 0)", r), path[1:]) is not None
    g = gk.guard_point((bx, by))
    rest_body = gk.guard_body(g[0], g[1], r[4], (bx, by))
    rest = gk.block_dash(g[0], g[1], 0.0, 0.0, rest_body, path[1:]) is not None
    return sim, real, rest


def shots_against(rcg: Path, side: str, all_shots: bool) -> list[tuple[int, str]]:
    """(kick time, outcome) of the shots against ``side``: the goals conceded (goal_report's kick times), or
    with ``all_shots`` every shot on target of the other side (team.replay.stats, any outcome)."""
    if not all_shots:
        return [(r.shot_time, "goal") for r in gr.goal_report(rcg, side)]
    other = "r" if side == "l" else "l"
    return [(s.time, s.outcome) for s in match_stats(rcg, None, strict=False).shot_list if s.side == other]


#: Belief-against-truth figures per cycle before (negative) or after the kick (`perception`).
PERCEPTION = ("self", "ball", "ball_vel", "guard_point")


def perception(frames: dict[int, ShowFrame], belief: dict[int, np.ndarray], shot_time: int, side: str,
               lead: int) -> tuple[dict[int, dict[str, float]], int | None] | None:
    """The goalie's belief errors (m, m, m/cycle, m) for each cycle shot_time - lead .. shot_time, and the
    first cycle (relative to the kick, 0..3) whose believed ball and velocity make a shot on target (None:
    not within 3 cycles). Belief rows are absolute (the rcg's frame); None when rows or frames are missing."""
    span = range(shot_time - lead, shot_time + 4)
    if any(t not in frames or t not in belief for t in span):
        return None
    m = side_sign(side)
    slot = slot_index(side, 1)
    out: dict[int, dict[str, float]] = {}
    for t in range(shot_time - lead, shot_time + 1):
        f, r = frames[t], belief[t]
        k = f.player(slot)
        tb = f.ball
        true_gp = gk.guard_point(predict_ball((m * tb[0], m * tb[1]), (m * tb[2], m * tb[3])))
        bel_gp = gk.guard_point(predict_ball((m * r[5], m * r[6]), (m * r[8], m * r[9])))
        out[t - shot_time] = {
            "self": math.hypot(r[2] - k.x, r[3] - k.y),
            "ball": math.hypot(r[5] - tb[0], r[6] - tb[1]),
            "ball_vel": math.hypot(r[8] - tb[2], r[9] - tb[3]),
            "guard_point": math.hypot(true_gp[0] - bel_gp[0], true_gp[1] - bel_gp[1]),
        }
    seen = None
    for t in range(shot_time, shot_time + 4):
        r = belief[t]
        if gk.shot_path((m * r[5], m * r[6]), (m * r[8], m * r[9])):
            seen = t - shot_time
            break
    return out, seen


def _belief_rows(rcg: Path, team: str | None = None) -> dict[int, np.ndarray] | None:
    """The goalie's belief rows by cycle (first sense of a cycle) from the belief log beside ``rcg``: the
    file of ``team`` (our side's name), else the only goalie file there; None when absent or ambiguous (a
    self-play log dir holds both teams' goalies)."""
    own = belief_path(rcg.parent, team, 1) if team else None
    files = [own] if own is not None and own.exists() else sorted(rcg.parent.glob("belief-*-1.csv"))
    if len(files) != 1:
        return None
    return {int(r[0]): r for r in read_belief(files[0]) if r[1] == 0}


def main(argv: list[str] | None = None) -> int:
    """Replay every shot (or goal) against us and print the verdicts; 2 on bad input."""
    ap = report_parser(__doc__, inputs="logs", team=False)
    ap.add_argument("--lead", type=int, default=12, help="cycles before the shot the replay starts (12)")
    ap.add_argument("--side", choices=("l", "r"), default="l", help="our side in the logs (default l)")
    ap.add_argument("--all-shots", action="store_true",
                    help="every shot on target against us (any outcome), not only the goals")
    ap.add_argument("--beliefs", action="store_true",
                    help="compare the goalie's belief log (belief-<team>-1.csv by the rcg) with the truth")
    a = ap.parse_args(argv)
    if a.lead < 0:
        ap.error(f"--lead must be >= 0, not {a.lead}")
    return run_report("goalie_replay", lambda: _report(a))


def _report(a: Any) -> None:
    paths = rcg_paths(a.logs)
    kinds: Counter = Counter()
    verdicts: dict[str, Counter] = defaultdict(Counter)
    errors: dict[int, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    seen_at: Counter = Counter()
    no_belief = 0
    for path in reading(paths):
        frames = {f.time: f for f in read_rcg(path, strict=False) if not f.stime}
        shots = shots_against(path, a.side, a.all_shots)
        first = next(iter(frames.values()), None)
        team = None if first is None else (first.team_l if a.side == "l" else first.team_r)
        belief = _belief_rows(path, team) if a.beliefs else None
        no_belief += a.beliefs and belief is None
        for shot_time, outcome in shots:
            res = replay(frames, shot_time, a.side, a.lead, kinds=kinds)
            if res is None:
                continue
            v = verdicts[outcome]
            v["n"] += 1
            v["policy"], v["real"], v["rest"] = v["policy"] + res[0], v["real"] + res[1], v["rest"] + res[2]
            seen = perception(frames, belief, shot_time, a.side, a.lead) if belief else None
            if seen is not None:
                for lag, errs in seen[0].items():
                    for name, value in errs.items():
                        errors[lag][name].append(value)
                seen_at["never" if seen[1] is None else str(seen[1])] += 1
    total = sum(kinds.values()) or 1
    what = "shots on target" if a.all_shots else "conceded shots"
    n = sum(v["n"] for v in verdicts.values())
    print(f"{n} {what} replayed from {a.lead} cycles before the kick; stoppable seen one cycle late (policy "
          f"noise-free / real state / at rest on the guard point), by outcome:")
    for outcome, v in sorted(verdicts.items(), key=lambda kv: -kv[1]["n"]):
        print(f"  {outcome:>9}: {v['n']:4d} shots  {v['policy']:4d} / {v['real']:4d} / {v['rest']:4d}")
    cmds = ", ".join(f"{k} {100 * c / total:.0f} %" for k, c in kinds.most_common())
    print(f"the policy's commands: {cmds}")
    if a.beliefs:
        if no_belief:
            print(f"{no_belief} log(s) without a goalie belief file (run bench_play --beliefs)")
        if errors:
            print("goalie's belief against the truth, median over the shots (self / ball m, ball velocity "
                  "m/cycle, guard point m):")
            for lag in sorted(errors):
                print(f"  cycle {lag:+3d}: " + "  ".join(f"{name} {np.median(errors[lag][name]):.2f}"
                                                        for name in PERCEPTION))
            print("first cycle his belief shows the shot on target (0 = the first cycle the ball flies): "
                  + ", ".join(f"{k}: {c}" for k, c in sorted(seen_at.items())))


if __name__ == "__main__":
    sys.exit(main())
