"""Hindsight report: our passes, through passes, clears and shots re-valued with every player's true position.

Usage: python scripts/hindsight_report.py DIR [DIR ...] [--team DelaunayFC]
Each DIR is a match directory made with --log-dir (players at --log-level INFO). Per kind: the kicks, the
share kept, and the mean success and Brier score of the logged estimate, of the planned kick on the true
field and of the kick as it left the foot (team.replay.hindsight), Brier against kept; recv is how often the
named receiver took it (the estimates are his); for lost kicks, how often the opponent who took the ball had
been in the kicker's view in the last sees before the kick. Session 29, main against
helios (10 halves): through passes logged 0.80, on the true field 0.28, kept 0.48. A second table does the
same for our shots' final kicks against their outcome (goal, caught, out, on), Brier against the goals:
session 31 found shots logged at p 0.9-1.0 worth 0.16-0.48 on the true field (the goalie and defenders
unseen) and caught.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from team.replay.hindsight import (  # noqa: E402
    KINDS,
    SEEN_CYCLES,
    SHOT_OUTCOMES,
    Hindsight,
    MatchShows,
    ShotHindsight,
    match_hindsight,
    match_shot_hindsight,
)
from team.replay.outcomes import game_log_of  # noqa: E402
from team.replay.report_cli import ReportError, reading, report_parser, run_report  # noqa: E402


def _mean_brier(ps: Sequence[float], kept: Sequence[bool]) -> str:
    if not ps:
        return "   -     -  "
    m = sum(ps) / len(ps)
    b = sum((p - k) ** 2 for p, k in zip(ps, kept, strict=True)) / len(ps)
    return f"{m:5.2f} {b:6.3f}"


def format_report(rows: Sequence[Hindsight]) -> str:
    """The table: per kind, kicks rebuilt on the true field (both estimates finite) and their figures."""
    head = (f"{'kind':8} {'n':>5} {'kept':>5} {'recv':>5} | {'logged p':>12} | {'true, planned':>13} | "
            f"{'true, actual':>12} | lost: taker seen in the last {SEEN_CYCLES} sees")
    sub = f"{'mean  Brier':>12}"
    lines = [head, f"{'':8} {'':>5} {'':>5} {'':>5} | {sub} | {sub:>13} | {sub} |"]
    for kind in KINDS:
        rs = [r for r in rows if r.kind == kind and math.isfinite(r.planned) and math.isfinite(r.actual)]
        if not rs:
            continue
        kept = [r.kept for r in rs]
        lost = [r for r in rs if not r.kept and r.taker_seen is not None]
        seen = f"{sum(r.taker_seen for r in lost)} of {len(lost)}" if lost else "-"
        logged, planned, actual = (_mean_brier([getattr(r, a) for r in rs], kept)
                                   for a in ("logged", "planned", "actual"))
        recv = f"{sum(r.received for r in rs) / len(rs):5.2f}" if kind != "clear" else "    -"
        lines.append(f"{kind:8} {len(rs):5d} {sum(kept) / len(rs):5.2f} {recv} | {logged:>12} | "
                     f"{planned:>13} | {actual:>12} | {seen}")
    skipped = sum(1 for r in rows if not (math.isfinite(r.planned) and math.isfinite(r.actual)))
    lines.append(f"({skipped} kicks not rebuilt: no show, too slow, or the receiver not on the pitch)")
    return "\n".join(lines)


def format_shots(rows: Sequence[ShotHindsight]) -> str:
    """The shots' table: final kicks by outcome, and the logged and true-field P(goal) against the goals."""
    final = [r for r in rows if r.final]
    lines = [f"shots: {len(final)} final kicks ({len(rows) - len(final)} first kicks of multi-kick shots "
             "left out): " + ", ".join(f"{o} {sum(r.outcome == o for r in final)}" for o in SHOT_OUTCOMES)]
    rs = [r for r in final if math.isfinite(r.planned) and math.isfinite(r.actual)]
    if rs:
        goal = [r.outcome == "goal" for r in rs]
        logged, planned, actual = (_mean_brier([getattr(r, a) for r in rs], goal)
                                   for a in ("logged", "planned", "actual"))
        lines.append(f"  {len(rs)} rebuilt, P(goal) mean / Brier against the goals: logged {logged}, true "
                     f"planned {planned}, true actual {actual}")
        hi = [r for r in rs if r.logged >= 0.8]
        if hi:
            true = sum(r.planned for r in hi) / len(hi)
            lines.append(f"  logged >= 0.8: {len(hi)}, true planned {true:.2f}, "
                         f"goals {sum(r.outcome == 'goal' for r in hi)}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Parse the arguments, read every match directory, print the table; 2 on bad input."""
    args = report_parser(__doc__).parse_args(argv)

    def body() -> None:
        rows: list[Hindsight] = []
        shots: list[ShotHindsight] = []
        for d in reading(args.dirs):
            if not Path(d).is_dir():
                raise ReportError(f"{d}: no such directory")
            shows = MatchShows(game_log_of(d))  # one read of the game log for both tables
            rows.extend(match_hindsight(d, args.team, shows=shows))
            shots.extend(match_shot_hindsight(d, args.team, shows=shows))
        if not rows:
            raise ReportError(f"no matched passes, through passes or clears of {args.team} in "
                              f"{' '.join(args.dirs)}")
        print(format_report(rows))
        print(format_shots(shots))

    return run_report("hindsight_report", body)


if __name__ == "__main__":
    sys.exit(main())
