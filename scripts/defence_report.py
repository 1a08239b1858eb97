"""Defence report: with their ball in our half, how many of ours are goal-side of it, how near the nearest of
them is, and how far their players carry the ball (team/replay/defence.py), with shots and goals against.

Usage: python scripts/defence_report.py DIR_OR_RCG [...] [--team DelaunayFC]
(a directory: its .rcg files and one level down, as bench_play.py --log-dir writes them). These figures move
with every cycle the opponent has the ball, so they compare two defences within a few halves where goals
need dozens (session 16: heading off the dribbler raised the goal-side count from 4.8 to 5.2).
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from team.replay import defence as df
from team.replay import outcomes as oc
from team.replay.rcg import read_rcg
from team.replay.report_cli import ReportError, rcg_paths, reading, report_parser, run_report
from team.replay.stats import game_stats

CARRY_LENGTHS = (5.0, 10.0)


def main(argv: list[str] | None = None) -> int:
    """Print the defence figures over every game; 2 on bad input."""
    a = report_parser(__doc__, inputs="logs").parse_args(argv)

    def body() -> None:
        paths = rcg_paths(a.logs)
        shows = 0
        goal_side = nearest = open_shows = 0.0
        carries: list[float] = []
        shots = goals = 0
        for path in reading(paths):
            fc = oc.FrameCollector()
            stats = game_stats(read_rcg(path), on_show=fc)
            frames, left, right = fc.frames, fc.left, fc.right
            if a.team not in (left, right):
                raise ReportError(f"{path}: team {a.team!r} is not in this game (left {left!r}, right "
                                  f"{right!r}); give --team")
            side = "l" if a.team == left else "r"
            s = df.defence_summary((frames[t] for t in sorted(frames)), side)
            shows += s.shows
            goal_side += s.goal_side * s.shows
            nearest += s.nearest * s.shows
            open_shows += s.open_share * s.shows
            carries += s.carries
            against = [x for x in stats.shot_list if x.side != side]
            shots += len(against)
            goals += stats.score[1 if side == "l" else 0]
        n = len(paths)
        c = max(shows, 1)
        long = ", ".join(f">= {m:g} m {sum(1 for x in carries if x >= m) / n:.1f}" for m in CARRY_LENGTHS)
        print(f"{n} games: against us {goals / n:.2f} goals, {shots / n:.2f} shots a game")
        print(f"their ball in our half: {shows / n:.0f} shows a game; of ours goal-side {goal_side / c:.2f}, "
              f"the nearest of them {nearest / c:.1f} m from the ball, none within {df.NEAR_DIST:g} m in "
              f"{open_shows / c:.0%}")
        print(f"their carries a game: {long}")

    return run_report("defence_report", body)


if __name__ == "__main__":
    sys.exit(main())
