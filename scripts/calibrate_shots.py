"""Calibrate the shot model: on-target shots of game logs by the margin the ball beat the goalie by.

Usage: python scripts/calibrate_shots.py DIR_OR_RCG [...] [--model skill|builtin]
Per team: on-target shots and goals by margin (first opponent's reach time minus the ball's time to the goal
line, every player at his true position; team.replay.shots), the current shot logistic's mean p in each
bin, and the Brier score of the shot logistic, the pass logistic and the best fit. Session 30 on 8
helios-vs-helios halves (46 on-target shots): the logistic in use before (the pass one, center 0.9, scale
1.0) rated them at 0.46 on average, the shot logistic now at 0.61; 0.63 of them went in.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from team.replay import outcomes as oc  # noqa: E402
from team.replay.report_cli import ReportError, reading, report_parser, run_report  # noqa: E402
from team.replay.shots import Shot, format_shots, match_shots  # noqa: E402
from team.tactics import evaluate as E  # noqa: E402
from team.tactics import reach as RM  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    """Parse the arguments, read every match, print the table; 2 on bad input."""
    ap = report_parser(__doc__, inputs="matches", team=False)
    ap.add_argument("--model", choices=("skill", "builtin"), default="skill",
                    help="reach model: the skills' interception (what the players use) or the built-in one")
    args = ap.parse_args(argv)

    def body() -> None:
        shots: list[Shot] = []
        model = RM.skill_intercept if args.model == "skill" else None
        for m in reading(args.matches):
            shots.extend(match_shots(oc.game_log_of(m), model))
        if not shots:
            raise ReportError(f"no on-target shots in {' '.join(args.matches)}")
        if args.model == "skill":
            current = (RM.SHOT_MARGIN_CENTER, RM.SHOT_MARGIN_SCALE)
            passes = (RM.SKILL_MARGIN_CENTER + RM.RISK_MARGIN, RM.SKILL_MARGIN_SCALE)
        else:
            current = passes = (E.MARGIN_CENTER, E.MARGIN_SCALE)
        print(f"{len(args.matches)} match{'es' if len(args.matches) != 1 else ''}, reach model {args.model}")
        print(format_shots(shots, current, passes))

    return run_report("calibrate_shots", body)


if __name__ == "__main__":
    sys.exit(main())
