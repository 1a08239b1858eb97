"""Fit the possession-value table of the with-ball decision from game logs.

Usage: python scripts/fit_possession_value.py DIR_OR_RCG [...] --out conf/possession-value.yaml
       [--team DelaunayFC] [--horizon 300] [--plot values.png]
Each argument is a match directory holding one .rcg (as bench_play.py --log-dir writes them) or an .rcg.
Every play_on show with a side in possession becomes a sample: where the ball is (in that side's frame)
and that side's goals minus the other's over the next --horizon cycles (team/replay/value_fit.py). The
table holds the smoothed mean for our possession and for the opponents'; `possession_value:` in
conf/team.yaml makes the players weigh their kicks with it (team/tactics/valuation.py). Prints the value
by x band; --plot draws both tables (needs the plot extra).
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from team.replay import outcomes as oc  # noqa: E402
from team.replay import value_fit as vf  # noqa: E402
from team.replay.report_cli import ReportError, reading, report_parser, run_report  # noqa: E402

BANDS = (-52.5, -35.0, -17.5, 0.0, 17.5, 35.0, 52.5)


def match_samples(rcg: Path, team: str, horizon: int) -> tuple[vf.ValueSamples, int, str]:
    """(samples, goals, opponent name) of one game; `team` must play in it."""
    frames, left, right = oc.read_frames(rcg)
    if team not in (left, right):
        raise ValueError(f"{rcg}: team {team!r} is not in this game (left {left!r}, right {right!r})")
    side = "l" if team == left else "r"
    other = right if side == "l" else left
    return vf.possession_samples(frames, side, horizon), len(vf.goal_times(frames)), str(other)


def band_table(samples: vf.ValueSamples, table: dict) -> str:
    """Raw mean and fitted value by x band, both possessions (goals for the possessor over the horizon)."""
    xs = np.array(table["x"])
    lines = [f"  {'x band':>13s} | {'ours: shows':>11s} {'raw':>7s} {'fitted':>7s} | "
             f"{'theirs: shows':>13s} {'raw':>7s} {'fitted':>7s}"]
    for lo, hi in itertools.pairwise(BANDS):
        cells = []
        for key, m in (("ours", samples.ours), ("theirs", ~samples.ours)):
            s = m & (samples.x >= lo) & (samples.x < hi)
            raw = f"{samples.diff[s].mean():+7.3f}" if s.any() else "      -"
            g = np.array(table[key])[(xs >= lo) & (xs < hi)]
            cells.append((int(s.sum()), raw, float(g.mean())))
        (n1, r1, f1), (n2, r2, f2) = cells
        lines.append(f"  {lo:6.1f}..{hi:5.1f} | {n1:11d} {r1} {f1:+7.3f} | {n2:13d} {r2} {f2:+7.3f}")
    return "\n".join(lines)


def plot(table: dict, out: str) -> None:
    """Both tables as heat maps (our frame for ours; theirs in their frame, attacking +x too)."""
    from team.replay.pictures import pyplot

    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    xs, ys = np.array(table["x"]), np.array(table["y"])
    for ax, key in zip(axes, ("ours", "theirs"), strict=True):
        g = np.array(table[key]).T
        im = ax.imshow(g, origin="lower", extent=(xs[0], xs[-1], ys[0], ys[-1]), cmap="RdYlGn",
                       aspect="equal")
        ax.set_title(f"{key} possession: goal difference in {table['horizon']} cycles")
        ax.set_xlabel("x (the possessor attacks +x)")
        fig.colorbar(im, ax=ax, shrink=0.8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    """Read every game, fit, write the table and print its summary; 2 on bad input."""
    ap = report_parser(__doc__, inputs="matches", team=False)
    ap.add_argument("--out", required=True, help="the table to write (YAML)")
    ap.add_argument("--team", default="DelaunayFC", help="whose possession is 'ours' (default DelaunayFC)")
    ap.add_argument("--horizon", type=int, default=vf.HORIZON, help=f"cycles (default {vf.HORIZON})")
    ap.add_argument("--plot", metavar="PNG", help="also draw both tables")
    args = ap.parse_args(argv)
    if args.horizon < 1:
        ap.error(f"--horizon {args.horizon}: must be at least 1 cycle")

    def body() -> None:
        parts, goals, opponents = [], 0, set()
        for m in reading(args.matches):
            s, g, other = match_samples(oc.game_log_of(m), args.team, args.horizon)
            parts.append(s)
            goals += g
            opponents.add(other)
        samples = vf.ValueSamples.concat(parts)
        if not samples.ours.any() or samples.ours.all():
            raise ReportError("no play_on shows of both possessions in these games")
        table = vf.fit_table(samples, args.horizon)
        table["source"] = {"games": len(parts), "goals": goals, "opponents": sorted(opponents)}
        note = (f"fitted by scripts/fit_possession_value.py from {len(parts)} games ({goals} goals) of "
                f"{args.team} against {', '.join(sorted(opponents))}")
        vf.save_table(table, args.out, note)
        if args.plot:
            plot(table, args.plot)
        print(f"{len(parts)} games, {goals} goals, {len(samples)} shows -> {args.out}")
        print(band_table(samples, table))

    return run_report("fit_possession_value", body)


if __name__ == "__main__":
    sys.exit(main())
