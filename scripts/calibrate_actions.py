"""Calibrate our with-ball success estimates against real matches and fit a margin shift per action kind.

Usage: python scripts/calibrate_actions.py DIR [DIR ...] [--team DelaunayFC]
Each DIR is a match directory (one .rcg, one .rcl, TEAM-UNUM.log written at --log-level INFO); the table
pools all of them. See docs/calibration.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from team.replay import outcomes as oc  # noqa: E402
from team.replay.report_cli import ReportError, report_parser, run_report  # noqa: E402
from team.tactics.reach import SKILL_MARGIN_SCALE  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    """Parse the arguments, pool the directories, print counts and the calibration table; 2 on bad input."""
    args = report_parser(__doc__).parse_args(argv)

    def body() -> None:
        res = oc.match_directories(args.dirs, args.team)
        if not res.samples:
            raise ReportError(f"no usable decisions in {' '.join(args.dirs)} ({res.counts.line()})")
        print(f"{len(args.dirs)} match director{'y' if len(args.dirs) == 1 else 'ies'}, team {args.team}: "
              f"{res.counts.line()}")
        print(oc.format_table(oc.calibrate(res.samples, SKILL_MARGIN_SCALE), SKILL_MARGIN_SCALE))

    return run_report("calibrate_actions", body)


if __name__ == "__main__":
    sys.exit(main())
