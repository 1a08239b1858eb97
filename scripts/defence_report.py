"""Defence report: with their ball in our half, how many of ours are goal-side of it, how near the nearest of
them is, and how far their players carry the ball (team/replay/defence.py), with shots and goals against.

Usage: python scripts/defence_report.py DIR_OR_RCG [...] [--team DelaunayFC]
(a directory: its .rcg files and one level down, as bench_play.py --log-dir writes them). These figures move
with every cycle the opponent has the ball, so they compare two defences within a few halves where goals
need dozens (session 16: heading off the dribbler raised the goal-side count from 4.8 to 5.2).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import goal_report as gr

from team.replay import defence as df
from team.replay import outcomes as oc
from team.replay.rcg import LogError, read_rcg
from team.replay.stats import game_stats

CARRY_LENGTHS = (5.0, 10.0)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("logs", nargs="+", metavar="DIR_OR_RCG")
    ap.add_argument("--team", default="DelaunayFC", help="our team name in the logs (default DelaunayFC)")
    a = ap.parse_args(argv)
    paths = gr.all_rcg_paths(a.logs, "defence_report")
    if paths is None:
        return 2
    shows = 0
    goal_side = nearest = open_shows = 0.0
    carries: list[float] = []
    shots = goals = 0
    for i, path in enumerate(paths, 1):
        print(f"reading {i}/{len(paths)}: {path}", file=sys.stderr)
        try:
            fc = oc.FrameCollector()
            stats = game_stats(read_rcg(path), on_show=fc)
            frames, left, right = fc.frames, fc.left, fc.right
        except (LogError, OSError, ValueError) as e:
            print(f"defence_report: {path}: {e}", file=sys.stderr)
            return 2
        if a.team not in (left, right):
            print(f"defence_report: {path}: team {a.team!r} is not in this game (left {left!r}, right "
                  f"{right!r}); give --team", file=sys.stderr)
            return 2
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
    print(f"their ball in our half: {shows / n:.0f} shows a game; of ours goal-side {goal_side / c:.2f}, the "
          f"nearest of them {nearest / c:.1f} m from the ball, none within {df.NEAR_DIST:g} m in "
          f"{open_shows / c:.0%}")
    print(f"their carries a game: {long}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
