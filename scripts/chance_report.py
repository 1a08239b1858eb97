"""Chance report: at each side's final play_on kicks from their half (up to x = 26), was a forward pass on?

Usage: python scripts/chance_report.py DIR_OR_RCG [...] [--ahead M] [--band LO HI]
For every final kick in the band (the kicker's frame) our own with-ball decision is rebuilt from the show
before it, every player known exactly, and the best success of a pass or through pass taken at least
--ahead m up the pitch is read (team.replay.reference.forward_chances). Printed per side: the kicks and
the share of them with such a pass at p >= 0.5, 0.7 and 0.9. Session 26 against helios: 8 % of ours at
p >= 0.5, 26 % of helios' against us: the forward passes we do not play were mostly not there to play.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from team.replay import outcomes as oc  # noqa: E402
from team.replay.reference import CHANCE_BAND, FORWARD_AHEAD, forward_chances  # noqa: E402
from team.replay.report_cli import ReportError, reading, report_parser, run_report  # noqa: E402

LEVELS = (0.5, 0.7, 0.9)


def format_chances(pooled: dict[str, list[float]], matches: int, ahead: float) -> str:
    """One line per side: its kicks a match and the shares with a forward pass at each level."""
    lines = []
    for name in sorted(pooled):
        ps = pooled[name]
        n = max(len(ps), 1)
        shares = ", ".join(f">= {lv:g} {sum(p >= lv for p in ps) / n:.2f}" for lv in LEVELS)
        lines.append(f"{name}: {len(ps) / max(matches, 1):.1f} final kicks a match; a pass taken {ahead:g} m "
                     f"or more ahead on at p {shares}")
    return "\n".join(lines) if lines else "no final play_on kicks in the band"


def main(argv: list[str] | None = None) -> int:
    """Parse the arguments, read every match, print the shares; 2 on bad input."""
    ap = report_parser(__doc__, inputs="matches", team=False)
    ap.add_argument("--ahead", type=float, default=FORWARD_AHEAD,
                    help=f"m up the pitch a pass must be taken (default {FORWARD_AHEAD:g})")
    ap.add_argument("--band", type=float, nargs=2, default=CHANCE_BAND, metavar=("LO", "HI"),
                    help="ball x of the kicks, the kicker's frame "
                         f"(default {CHANCE_BAND[0]:g} {CHANCE_BAND[1]:g})")
    args = ap.parse_args(argv)

    def body() -> None:
        if args.band[0] >= args.band[1] or args.ahead < 0.0:
            raise ReportError(f"--band {args.band[0]:g} {args.band[1]:g} must rise and --ahead "
                              f"{args.ahead:g} be >= 0")
        pooled: dict[str, list[float]] = {}
        for m in reading(args.matches):
            for name, ps in forward_chances(oc.game_log_of(m), tuple(args.band), args.ahead).items():
                pooled.setdefault(name, []).extend(ps)
        print(format_chances(pooled, len(args.matches), args.ahead))

    return run_report("chance_report", body)


if __name__ == "__main__":
    sys.exit(main())
