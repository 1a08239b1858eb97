"""Time decide_with_ball on random full-team situations (10 teammates, 11 opponents) in pure Python.

Prints the mean/median/max time per call, the candidate count, and the ratio to a baseline that only builds
the snapshot's Evaluator (the fixed per-call cost), all measured in the same run. Times are process CPU time
(time.process_time), best of --repeat runs per situation, so other processes on a shared machine do not
inflate them.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from pathlib import Path

from team.tactics import Snapshot, decide_with_ball
from team.tactics.candidates import generate
from team.tactics.evaluate import Evaluator
from team.tactics.reach import skill_intercept


def random_snapshot(rng: random.Random) -> Snapshot:
    """Ball holder somewhere on the pitch, ball at his feet, players scattered around the ball."""
    x, y = rng.uniform(-45, 45), rng.uniform(-30, 30)
    mates = [(u, max(-50.0, min(50.0, x + rng.gauss(0, 20))), max(-32.0, min(32.0, y + rng.gauss(0, 15))),
              rng.uniform(0.5, 1.0)) for u in range(2, 12)]
    opps = [(u, max(-50.0, min(50.0, x + rng.gauss(5, 15))), max(-32.0, min(32.0, y + rng.gauss(0, 12))),
             rng.uniform(0.5, 1.0)) for u in range(1, 12)]
    return Snapshot(x=x, y=y, ball_x=x + 0.5, ball_y=y, body=rng.uniform(-180, 180), unum=1,
                    teammates=mates, opponents=opps)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=300, help="number of random situations (default 300)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=3, help="timed runs per situation, best kept (default 3)")
    ap.add_argument("--reference", metavar="RCG",
                    help="also compare our decisions with the kicks of a game log (e.g. the reference half)")
    ap.add_argument("--calibrate", action="store_true",
                    help="with --reference: calibration of the reach models against the log's outcomes")
    ap.add_argument("--skill", action="store_true",
                    help="also time the team.skills.intercept reach model (tactics.reach.skill_intercept)")
    args = ap.parse_args(argv)
    if args.n < 1 or args.repeat < 1:
        print("bench_tactics: --n and --repeat must be >= 1", file=sys.stderr)
        return 2
    if args.reference is not None and not Path(args.reference).is_file():
        print(f"bench_tactics: no game log at {args.reference}", file=sys.stderr)
        return 2
    if args.calibrate and args.reference is None:
        print("bench_tactics: --calibrate needs --reference RCG", file=sys.stderr)
        return 2
    rng = random.Random(args.seed)
    snaps = [random_snapshot(rng) for _ in range(args.n)]
    for s in snaps[:20]:  # warm up
        decide_with_ball(s)
    times, base, counts = [], [], []
    clock = time.process_time
    skill_times, agree = [], 0
    for s in snaps:
        tb = td = ts = float("inf")
        for _ in range(args.repeat):
            t0 = clock()
            Evaluator(s)
            t1 = clock()
            a = decide_with_ball(s)
            t2 = clock()
            tb, td = min(tb, t1 - t0), min(td, t2 - t1)
            if args.skill:
                t3 = clock()
                b = decide_with_ball(s, skill_intercept(s))
                ts = min(ts, clock() - t3)
        if args.skill:
            skill_times.append(ts)
            agree += (a.kind, a.receiver) == (b.kind, b.receiver)
        base.append(tb)
        times.append(td)
        counts.append(len(generate(s)) + 1)
    mean = statistics.fmean(times)
    print(f"decide_with_ball: mean {mean * 1e3:.3f} ms, median {statistics.median(times) * 1e3:.3f} ms, "
          f"max {max(times) * 1e3:.3f} ms over {args.n} situations (10 mates, 11 opponents)")
    print(f"candidates per call: mean {statistics.fmean(counts):.1f}, max {max(counts)}")
    print(f"baseline (Evaluator setup only): mean {statistics.fmean(base) * 1e3:.3f} ms; "
          f"decide/baseline = {mean / statistics.fmean(base):.1f}x")
    if args.skill:
        ms = statistics.fmean(skill_times)
        med = statistics.median(skill_times)
        print(f"with skill_intercept: mean {ms * 1e3:.3f} ms, median {med * 1e3:.3f} ms,"
              f" max {max(skill_times) * 1e3:.3f} ms ({ms / mean:.2f}x the built-in model); same kind and"
              f" receiver in {agree}/{args.n} situations")
    if args.reference is not None:
        from team.replay.rcg import LogError
        from team.replay.reference import calibrate, compare_with_log, format_calibration, format_report

        try:
            print(f"\ndecisions at the final play_on kicks of {args.reference}:")
            print(format_report(compare_with_log(args.reference)))
            if args.calibrate:
                print("\nP(our side touches the kicked ball next), actual kicks re-evaluated:")
                print(format_calibration(calibrate(args.reference)))
        except (LogError, OSError) as e:
            print(f"bench_tactics: {args.reference}: {e}", file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
