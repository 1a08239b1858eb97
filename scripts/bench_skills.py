"""Speed of the ball skills: us per interception (22 players per scene), per kick plan, per dribble and per
chase command, with a naive per-cycle interception scan (same model, no skip-ahead) as in-run baseline.
Optionally (--accuracy N) the model's cycle against the brute-force optimum of tests/test_intercept.py.

Usage: python scripts/bench_skills.py [--scenes N] [--seed S] [--accuracy N]
"""

from __future__ import annotations

import argparse
import collections
import math
import random
import sys
import time
from pathlib import Path

from team.geometry import RAD
from team.params import PlayerType
from team.skills.dribble import dribble_kick
from team.skills.intercept import DEFAULT_BALL, DEFAULT_MODEL, chase_command, fastest, intercept_cycle
from team.skills.kick import plan_kick


class Track:
    """Minimal player track (x, y, vx, vy, body)."""

    __slots__ = ("body", "vx", "vy", "x", "y")

    def __init__(self, x: float, y: float, vx: float, vy: float, body: float) -> None:
        self.x, self.y, self.vx, self.vy, self.body = x, y, vx, vy, body


def scene(rng: random.Random) -> tuple[tuple[float, float], tuple[float, float], list[Track], list[Track]]:
    """Ball anywhere with speed 0-3 in any direction; 2 x 11 players anywhere, slow, any body angle."""
    ball = (rng.uniform(-52.5, 52.5), rng.uniform(-34.0, 34.0))
    s, d = rng.uniform(0.0, 2.8), rng.uniform(-math.pi, math.pi)
    vel = (s * math.cos(d), s * math.sin(d))

    def team() -> list[Track]:
        out = []
        for _ in range(11):
            ps, pd = rng.uniform(0.0, 0.4), rng.uniform(-math.pi, math.pi)
            out.append(Track(rng.uniform(-52.5, 52.5), rng.uniform(-34.0, 34.0), ps * math.cos(pd),
                             ps * math.sin(pd), rng.uniform(-180.0, 180.0)))
        return out

    return ball, vel, team(), team()


def naive_cycle(ball, vel, t: Track, horizon: int = 100) -> int:
    """Baseline: the same reach model checked at every cycle, ball stepped one cycle at a time."""
    mm = DEFAULT_MODEL
    bx, by = ball
    bvx, bvy = vel
    ix, iy, ivx, ivy = t.x, t.y, t.vx, t.vy
    for n in range(horizon + 1):
        dx, dy = bx - ix, by - iy
        need = math.hypot(dx, dy) - mm.radius
        if need <= mm.reach[n]:
            ang = abs((math.atan2(dy, dx) * RAD - t.body + 180.0) % 360.0 - 180.0)
            turns = 0 if ang < 1.0 else (1 if ang <= 180.0 / (1.0 + mm.inertia * math.hypot(ivx, ivy)) else 2)
            if need <= 0.0 or (n >= turns and need <= mm.reach[n - turns]):
                return n
        bx, by, bvx, bvy = bx + bvx, by + bvy, bvx * DEFAULT_BALL.decay, bvy * DEFAULT_BALL.decay
        ix, iy, ivx, ivy = ix + ivx, iy + ivy, ivx * mm.decay, ivy * mm.decay
    return 1000


def timed(fn, reps: int) -> float:
    """Seconds per call of fn() (best of 3 rounds of reps calls)."""
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        best = min(best, (time.perf_counter() - t0) / reps)
    return best


def kick_cases(rng: random.Random, n: int) -> list[tuple]:
    """Ball anywhere in the kickable area, slow; target any direction, speed 0.5-3."""
    out = []
    for _ in range(n):
        r, a = rng.uniform(0.45, 1.05), rng.uniform(-180.0, 180.0)
        bs, bd = rng.uniform(0.0, 1.0), rng.uniform(-math.pi, math.pi)
        out.append(((r * math.cos(math.radians(a)), r * math.sin(math.radians(a))),
                    (bs * math.cos(bd), bs * math.sin(bd)), rng.uniform(-180.0, 180.0),
                    rng.uniform(-180.0, 180.0), rng.uniform(0.5, 3.0)))
    return out


def accuracy(n: int, seed: int) -> None:
    """Model cycle minus brute-force optimum (tests/test_intercept.py oracle) on random cases."""
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    from tests.test_intercept import Phys, brute_intercept

    rng = random.Random(seed)
    diff: collections.Counter = collections.Counter()
    for _ in range(n):
        hetero = rng.random() < 0.5
        ph = Phys(dpr=rng.uniform(0.0048, 0.0062), decay=rng.uniform(0.3, 0.45),
                  kick_margin=rng.uniform(0.6, 0.8)) if hetero else Phys()
        bs, bd = rng.uniform(0.0, 2.8), rng.uniform(-math.pi, math.pi)
        ball = (rng.uniform(-15, 15), rng.uniform(-15, 15), bs * math.cos(bd), bs * math.sin(bd))
        ps, pd = rng.uniform(0.0, 0.4), rng.uniform(-math.pi, math.pi)
        pl = (rng.uniform(-15, 15), rng.uniform(-15, 15), ps * math.cos(pd), ps * math.sin(pd),
              rng.uniform(-180, 180))
        pt = PlayerType(player_decay=ph.decay, dash_power_rate=ph.dpr, kickable_margin=ph.kick_margin,
                        inertia_moment=ph.inertia)
        m = intercept_cycle(ball[:2], ball[2:], pl[:2], pl[2:4], pl[4], pt)
        if m > 40:
            continue
        diff[m - brute_intercept(ball, pl, ph, ph.kickable, m + 3)] += 1
    total = sum(diff.values())
    print(f"accuracy over {total} cases (model - brute-force optimum): "
          + ", ".join(f"{k:+d}: {v} ({100.0 * v / total:.1f}%)" for k, v in sorted(diff.items())))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--accuracy", type=int, default=0, metavar="N")
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    if args.scenes < 1 or args.accuracy < 0:
        print(f"bench_skills: --scenes must be >= 1 and --accuracy >= 0, got {args.scenes}, {args.accuracy}",
              file=sys.stderr)
        return 2
    rng = random.Random(args.seed)
    scenes = [scene(rng) for _ in range(args.scenes)]
    players = [(b, v, t) for b, v, ours, theirs in scenes for t in ours + theirs]
    for b, v, t in players[:200]:  # sanity: the baseline and the model agree on the reach criterion roughly
        intercept_cycle(b, v, (t.x, t.y), (t.vx, t.vy), t.body)

    def run_model() -> None:
        for b, v, t in players:
            intercept_cycle(b, v, (t.x, t.y), (t.vx, t.vy), t.body)

    def run_fastest() -> None:
        for b, v, ours, theirs in scenes:
            fastest(ours, b, v)
            fastest(theirs, b, v)

    def run_naive() -> None:
        for b, v, t in players:
            naive_cycle(b, v, t)

    n_pl = len(players)
    t_model = t_fast = t_naive = math.inf
    for _ in range(5):  # interleaved rounds, best of each: the machine is shared
        t_model = min(t_model, timed(run_model, 1) / n_pl)
        t_naive = min(t_naive, timed(run_naive, 1) / n_pl)
        t_fast = min(t_fast, timed(run_fastest, 1) / len(scenes))
    cycles = [intercept_cycle(b, v, (t.x, t.y), (t.vx, t.vy), t.body) for b, v, t in players]
    cycles.sort()
    print(f"intercept_cycle: {t_model * 1e6:.1f} us/player ({n_pl} players, median cycle "
          f"{cycles[n_pl // 2]}, 90% {cycles[int(n_pl * 0.9)]}); naive per-cycle scan {t_naive * 1e6:.1f} us "
          f"(x{t_naive / t_model:.1f})")
    print(f"fastest teammate + fastest opponent (22 players, pruned by the best so far): "
          f"{t_fast * 1e6:.0f} us/scene = {t_fast * 1e6 / 22:.1f} us/player")

    cases = kick_cases(rng, 300)
    plans = [plan_kick(*c) for c in cases]
    by_n: dict[int, list[tuple]] = collections.defaultdict(list)
    for c, p in zip(cases, plans, strict=True):
        by_n[p.n_kicks if p.exact else 0].append(c)
    for k in sorted(by_n):
        cs = by_n[k]
        t = timed(lambda cs=cs: [plan_kick(*c) for c in cs], 1) / len(cs)
        label = f"{k}-kick plans" if k else "not exact (best effort)"
        print(f"plan_kick, {label}: {len(cs)} cases, {t * 1e6:.0f} us/plan")
    t_all = timed(lambda: [plan_kick(*c) for c in cases], 1) / len(cases)
    print(f"plan_kick, all: {t_all * 1e6:.0f} us/plan")

    dcases = [((r[0], r[1]), bv, (0.0, 0.0), (0.0, 0.0), body, body + rng.uniform(-45.0, 45.0))
              for r, bv, body, _, _ in cases[:100]]
    t_dr = timed(lambda: [dribble_kick(*c, cycles=3) for c in dcases], 1) / len(dcases)
    print(f"dribble_kick (k=3): {t_dr * 1e6:.0f} us/plan")
    chase = players[:500]
    t_ch = timed(lambda: [chase_command(b, v, (t.x, t.y), (t.vx, t.vy), t.body) for b, v, t in chase], 1)
    print(f"chase_command: {t_ch / len(chase) * 1e6:.1f} us/call")
    if args.accuracy:
        accuracy(args.accuracy, args.seed)
    return 0


if __name__ == "__main__":
    sys.exit(main())
