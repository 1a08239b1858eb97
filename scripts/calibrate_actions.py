"""Calibrate our with-ball success estimates against real matches and fit a margin shift per action kind.

Usage: python scripts/calibrate_actions.py DIR [DIR ...] [--team DelaunayFC]
Each DIR is a match directory (one .rcg, one .rcl, TEAM-UNUM.log written at --log-level INFO); the table
pools all of them. See docs/calibration.md.
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from team.replay import outcomes as oc  # noqa: E402
from team.tactics.reach import SKILL_MARGIN_SCALE  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    """Parse the arguments, pool the directories, print counts and the calibration table; 2 on bad input."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", metavar="DIR", help="match directory made with --log-dir")
    ap.add_argument("--team", default="DelaunayFC", help="our team name (default DelaunayFC)")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        res = oc.match_directories(args.dirs, args.team)
    except (ValueError, OSError) as exc:
        print(f"calibrate_actions: error: {exc}", file=sys.stderr)
        return 2
    if not res.samples:
        print(f"calibrate_actions: error: no usable decisions in {' '.join(args.dirs)} ({res.counts.line()})",
              file=sys.stderr)
        return 2
    try:
        print(f"{len(args.dirs)} match director{'y' if len(args.dirs) == 1 else 'ies'}, team {args.team}: "
              f"{res.counts.line()}")
        print(oc.format_table(oc.calibrate(res.samples, SKILL_MARGIN_SCALE), SKILL_MARGIN_SCALE))
    except BrokenPipeError:  # e.g. `... | head`
        sys.stderr.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
