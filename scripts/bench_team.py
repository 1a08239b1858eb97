#!/usr/bin/env python3
"""Team benchmark: one local match ours vs ours, then the per-player-cycle figures.

    python scripts/bench_team.py [CYCLES] [--realtime] [--log-dir DIR]

Prints the decision CPU time per player-cycle (mean, p99; from the players' raw timing dumps), the whole
cycle's CPU (parse + world update + decision) as the in-run baseline the decision is compared with,
cycles per second of the match, and the share of player-cycles without a body command (from the .rcl).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

from team.match import MatchError, body_command_stats, run_match


def collect_timings(log_dir: Path) -> np.ndarray:
    """All players' (decision cpu, decision wall, cycle cpu) rows, seconds, shape (N, 3)."""
    parts = [np.fromfile(str(p), dtype=np.float64).reshape(-1, 3) for p in sorted(log_dir.glob("*.timing"))]
    return np.concatenate(parts) if parts else np.zeros((0, 3))


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its figures."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("cycles", type=int, nargs="?", default=3000, help="match length in cycles (default 3000)")
    p.add_argument("--realtime", action="store_true", help="real-time mode instead of synch mode")
    p.add_argument("--log-dir", default=None, help="keep the logs here (default: a temporary directory)")
    args = p.parse_args(argv)
    synch = not args.realtime
    with tempfile.TemporaryDirectory(prefix="dfc-bench-") as tmp:
        log_dir = Path(args.log_dir or tmp)
        try:
            result = run_match(args.cycles, log_dir, synch=synch)
        except MatchError as exc:
            print(f"bench_team: {exc}", file=sys.stderr)
            return 2
        t = collect_timings(log_dir)
        stats = body_command_stats(result.rcl, (result.left, result.right), last_cycle=args.cycles) \
            if result.rcl else None  # fmt: skip
    mode = "synch" if synch else "real-time"
    print(f"match: {result.summary()} [{mode}]")
    print(f"cycles per second: {args.cycles / result.wall_seconds:.1f} "
          f"(connect {result.connect_seconds:.1f} s, play {result.wall_seconds:.1f} s)")  # fmt: skip
    if len(t):
        dec = t[:, 0] * 1000.0
        cyc = t[:, 2][~np.isnan(t[:, 2])] * 1000.0
        print(f"player-cycles timed: {len(dec)}")
        p99, top = np.percentile(dec, 99), dec.max()
        print(f"decision CPU per player-cycle: mean {dec.mean():.3f} ms, p99 {p99:.3f} ms, max {top:.2f}")
        if len(cyc):
            share = dec.mean() / cyc.mean()
            print(f"whole-cycle CPU (parse+world+decision): mean {cyc.mean():.3f} ms, "
                  f"p99 {np.percentile(cyc, 99):.3f} ms; decision share {share:.2f}")  # fmt: skip
    else:
        print("no timing dumps found (players did not log)")
    if stats is not None:
        print(f"player-cycles without a body command: {stats.missing}/{stats.player_cycles} "
              f"({100.0 * stats.missing_share:.3f}%)")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
