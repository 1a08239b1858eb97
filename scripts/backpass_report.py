"""Back-pass report: per match directory, the goalie catches the referee judged, back passes, whether the
back-pass model (team.world.last_kick fed with the rcg's true kicks) agrees with every call, and how many
catches our goalie refused that the server would have allowed.

    python scripts/backpass_report.py /work/runs/NAME [/work/runs/NAME2 ...]

A directory is one made by ``scripts/bench_play.py --log-dir`` (half*/ with one .rcg and .rcl each, players
logged at INFO for the refusals) or one half's directory.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from team.replay.backpass import catch_calls, needless_refusals, refusals, team_sides
from team.replay.outcomes import COMMAND_LOGS, game_log_of, match_files_in, one_file, player_logs
from team.replay.report_cli import TEAM, ReportError, report_parser, run_report


def halves(paths: list[str]) -> list[Path]:
    """Every directory holding an .rcg among the given ones and their half*/ subdirectories."""
    out: list[Path] = []
    for p in map(Path, paths):
        if not p.is_dir():
            raise ReportError(f"{p}: not a directory")
        found = sorted(d for d in [p, *p.glob("half*")] if d.is_dir() and match_files_in(d))
        if not found:
            raise ReportError(f"{p}: no .rcg in it or in its half*/ directories")
        out.extend(found)
    return out


def report(d: Path, team: str = TEAM) -> tuple[int, int, int, int, int]:
    """(our catches judged, our back passes, model disagreements, refusals, needless refusals)."""
    rcg = game_log_of(d)
    rcl = one_file(d, COMMAND_LOGS, ".rcl")
    side = team_sides(rcg).get(team)
    if side is None:
        raise ValueError(f"{rcg}: {team} did not play in this game")
    calls = [c for c in catch_calls(rcg, rcl) if c.side == side]
    wrong = sum(c.legal != c.predicted_legal for c in calls)
    refused = [t for p in player_logs(d, team).values() for t in refusals(p)]
    needless = needless_refusals(rcg, refused, side) if refused else []
    return len(calls), sum(not c.legal for c in calls), wrong, len(refused), len(needless)


def main(argv: list[str] | None = None) -> int:
    """Print one line per half and the totals; 2 on bad input."""
    args = report_parser(__doc__).parse_args(argv)

    def body() -> None:
        dirs = halves(args.dirs)
        total = [0] * 5
        for d in dirs:
            r = report(d, args.team)
            total = [a + b for a, b in zip(total, r, strict=True)]
            print(f"{d}: catches {r[0]} (back passes {r[1]}), model disagrees {r[2]}, refused {r[3]} "
                  f"(needless {r[4]})")  # fmt: skip
        print(f"{len(dirs)} halves: our goalie's judged catches {total[0]}, back passes {total[1]} "
              f"({total[1] / len(dirs):.2f} a half), model disagrees with the referee {total[2]} times; "
              f"catches refused {total[3]}, needless {total[4]}")  # fmt: skip

    return run_report("backpass_report", body)


if __name__ == "__main__":
    sys.exit(main())
