"""Our goalie's guard policy replayed on the real ball of the goals we conceded: from his real state LEAD
cycles before each shot, his own `goalie.guard_step` moves (noise-free body model, the ball as the rcg has it)
up to the kick; then, seen one cycle late, could `block_dash` stop the shot? Printed beside the same question
for his real state at the kick, and for a goalie at rest on the guard point.

Session 14 found with it that the policy played noise-free ends in a state that stops about 1 in 6 of helios'
goals while his real state stopped none: the gap lies outside the policy (perception, noise, timing).

Usage: python scripts/goalie_replay.py DIR_OR_RCG [...] [--lead N] [--side l|r]
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import goal_report as gr

from team.agent import predict_ball
from team.behaviors import goalie as gk
from team.body import DEFAULT_BODY, step_dash, turn_actual
from team.geometry import RAD, normalize_angle
from team.replay.rcg import LogError, ShowFrame, read_rcg, slot_index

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
    m = 1.0 if side == "l" else -1.0
    k = frames[t].player(slot_index(side, 1))
    return m * k.x, m * k.y, m * k.vx, m * k.vy, k.body if side == "l" else normalize_angle(k.body + 180.0)


def replay(frames: dict[int, ShowFrame], shot_time: int, side: str, lead: int, step: Step = gk.guard_step,
           kinds: Counter | None = None) -> tuple[bool, bool, bool] | None:
    """(stoppable from the simulated state, from the real state, at rest on the guard point), each seen one
    cycle late; None when frames are missing or the shot does not head for the goal."""
    if any(t not in frames for t in range(shot_time - lead - 1, shot_time + 2)):
        return None
    m = 1.0 if side == "l" else -1.0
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


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("logs", nargs="+", metavar="DIR_OR_RCG")
    ap.add_argument("--lead", type=int, default=12, help="cycles before the shot the replay starts (12)")
    ap.add_argument("--side", choices=("l", "r"), default="l", help="our side in the logs (default l)")
    a = ap.parse_args(argv)
    if a.lead < 0:
        ap.error(f"--lead must be >= 0, not {a.lead}")
    try:
        paths = [p for arg in a.logs for p in gr.rcg_paths(arg)]
    except FileNotFoundError as e:
        print(f"goalie_replay: {e}", file=sys.stderr)
        return 2
    kinds: Counter = Counter()
    n = sim = real = rest = 0
    for i, path in enumerate(paths, 1):
        print(f"reading {i}/{len(paths)}: {path}", file=sys.stderr)
        try:
            frames = {f.time: f for f in read_rcg(path, strict=False) if not f.stime}
            rows = gr.goal_report(path, a.side)
        except (LogError, OSError) as e:
            print(f"goalie_replay: {path}: {e}", file=sys.stderr)
            return 2
        for r in rows:
            res = replay(frames, r.shot_time, a.side, a.lead, kinds=kinds)
            if res is not None:
                n += 1
                sim, real, rest = sim + res[0], real + res[1], rest + res[2]
    total = sum(kinds.values()) or 1
    print(f"{n} conceded shots replayed from {a.lead} cycles before the kick; stoppable seen one cycle late: "
          f"policy noise-free {sim}, real state {real}, at rest on the guard point {rest}; the policy's "
          f"commands: " + ", ".join(f"{k} {100 * v / total:.0f} %" for k, v in kinds.most_common()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
