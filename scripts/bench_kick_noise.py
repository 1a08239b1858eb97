"""Multi-kick shots under the server's kick noise: kicks taken and cycles until the ball has covered D metres,
for several kick-planner tolerances (the plan with fewer kicks wins when its speed error is within it).

Each case: the ball somewhere in the kickable area, slow (0-0.5 m/cycle), a full-speed (3.0) kick wanted
within 90 degrees of the body, from a state where one kick cannot give more than --one-kick-below (the
two-kick shots of team.tactics.candidates). Kicks are replanned every cycle after the noisy kick, as the
agent does; the third kick is a forced single one (team.agent.INTENT_MAX_KICKS). Noise as rcssserver's
Player::kick (doc §5.3): a vector of length U(0, r) in a random direction, r = kick_rand * power/100 *
(pos_rate + speed_rate). The first tolerance is the baseline the ratios refer to.

Usage: python scripts/bench_kick_noise.py [--cases N] [--distance D] [--tolerances 0.02,0.1,0.3] [--seed S]
"""

from __future__ import annotations

import argparse
import math
import random
import sys

from team.geometry import DEG, RAD
from team.skills.kick import KickParams, kick_rate, max_first_speed, plan_kick

KP = KickParams()
KICK_RAND = 0.1
MAX_KICKS = 3  # team.agent.INTENT_MAX_KICKS


def noisy_kick(rx: float, ry: float, bvx: float, bvy: float, body: float, power: float, direction: float,
               rng: random.Random) -> tuple[float, float]:
    """Ball velocity after `(kick power direction)`, ball at (rx, ry) relative to the player (server rule)."""
    power = min(max(power, 0.0), KP.max_power)
    dist = math.hypot(rx, ry)
    gap = dist - KP.collide_dist
    dir_diff = abs((math.atan2(ry, rx) * RAD - body + 180.0) % 360.0 - 180.0)
    ep = power * kick_rate(rx, ry, body, KP)  # the planner's own rate (0 when not kickable)
    ax, ay = ep * math.cos((body + direction) * DEG), ep * math.sin((body + direction) * DEG)
    pos_rate = 0.5 + 0.25 * (dir_diff / 180.0 + gap / KP.kickable_margin)
    speed_rate = 0.5 + 0.5 * math.hypot(bvx, bvy) / (KP.speed_max * KP.ball_decay)
    r = rng.uniform(0.0, KICK_RAND * power / KP.max_power * (pos_rate + speed_rate))
    a = rng.uniform(-math.pi, math.pi)
    ax, ay = ax + r * math.cos(a), ay + r * math.sin(a)
    am = math.hypot(ax, ay)
    if am > KP.accel_max:
        ax, ay = ax * KP.accel_max / am, ay * KP.accel_max / am
    vx, vy = bvx + ax, bvy + ay
    v = math.hypot(vx, vy)
    if v > KP.speed_max:
        vx, vy = vx * KP.speed_max / v, vy * KP.speed_max / v
    return vx, vy


def make_cases(n: int, below: float, rng: random.Random) -> list[tuple[float, ...]]:
    """n start states (ball rel x, y, vel x, y, wanted direction) whose one-kick capacity is below `below`."""
    out: list[tuple[float, ...]] = []
    while len(out) < n:
        r = rng.uniform(KP.collide_dist + 0.05, KP.kickable_area - 0.05)
        a = rng.uniform(-math.pi, math.pi)
        s, d = rng.uniform(0.0, 0.5), rng.uniform(-math.pi, math.pi)
        case = (r * math.cos(a), r * math.sin(a), s * math.cos(d), s * math.sin(d), rng.uniform(-90.0, 90.0))
        if max_first_speed(case[:2], case[2:4], 0.0, case[4], KP) < below:
            out.append(case)
    return out


def shoot(case: tuple[float, ...], tol: float, distance: float, rng: random.Random) -> tuple[int, int, float]:
    """(kicks, cycles until the ball has covered `distance` along the wanted direction, sideways miss m)."""
    bx, by, bvx, bvy, direction = case
    px = py = pvx = pvy = 0.0
    ux, uy = math.cos(direction * DEG), math.sin(direction * DEG)
    kicks = t = 0
    while True:
        plan = plan_kick((bx - px, by - py), (bvx, bvy), 0.0, direction, KP.speed_max, KP,
                         player_vel=(pvx, pvy), max_kicks=1 if kicks >= MAX_KICKS - 1 else 3, tolerance=tol)
        if plan is None:
            break
        power, kdir = plan.kicks[0]
        bvx, bvy = noisy_kick(bx - px, by - py, bvx, bvy, 0.0, power, kdir, rng)
        kicks += 1
        t += 1
        bx, by, px, py = bx + bvx, by + bvy, px + pvx, py + pvy
        bvx, bvy = bvx * KP.ball_decay, bvy * KP.ball_decay
        pvx, pvy = pvx * KP.player_decay, pvy * KP.player_decay
        if plan.n_kicks == 1 or math.hypot(bx - px, by - py) > KP.kickable_area:
            break
    while bx * ux + by * uy < distance and t < 300:
        bx, by = bx + bvx, by + bvy
        bvx, bvy = bvx * KP.ball_decay, bvy * KP.ball_decay
        t += 1
    return kicks, t, abs(by * ux - bx * uy)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=3000)
    ap.add_argument("--distance", type=float, default=20.0)
    ap.add_argument("--tolerances", default="0.02,0.1,0.2,0.3,0.5")
    ap.add_argument("--one-kick-below", type=float, default=2.4)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    try:
        tols = [float(v) for v in a.tolerances.split(",")]
    except ValueError:
        ap.error(f"--tolerances: not a comma-separated list of numbers: {a.tolerances!r}")
    if a.cases < 1 or not tols or any(t < 0.0 for t in tols):
        ap.error("--cases must be >= 1 and every tolerance >= 0")
    cases = make_cases(a.cases, a.one_kick_below, random.Random(a.seed))
    print(f"{a.cases} full-speed shots, one kick < {a.one_kick_below} m/cycle, cycles to {a.distance:g} m")
    base = None
    for tol in tols:
        rng = random.Random(a.seed + 1)  # the same noise sequence for every tolerance
        res = [shoot(c, tol, a.distance, rng) for c in cases]
        kicks = sum(r[0] for r in res) / len(res)
        cyc = sum(r[1] for r in res) / len(res)
        miss = sum(r[2] for r in res) / len(res)
        three = sum(r[0] >= 3 for r in res) / len(res)
        base = base or cyc
        print(f"tolerance {tol:4.2f}: kicks {kicks:.2f} (3 kicks {100 * three:4.1f} %)  cycles {cyc:6.2f} "
              f"({cyc / base:.3f} of the first)  sideways miss {miss:.2f} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
