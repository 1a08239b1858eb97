"""``python -m team.replay``: stats, formation replay (positions), belief checks, pictures and heat maps.

Domain errors (missing/bad log, bad formation, bad flag) print one line on stderr and exit with 2;
``positions --golden`` exits 1 when the targets differ from the golden file by more than the tolerance.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from typing import Any, NoReturn


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (and exit 2) instead of usage + message."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


class CliError(Exception):
    """An error to report in one line with exit status 2."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with its subcommands."""
    common = _Parser(add_help=False)
    common.add_argument("--lenient", action="store_true",
                        help="skip malformed log records (counted) instead of failing")
    p = _Parser(prog="python -m team.replay", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True, parser_class=_Parser)

    s = sub.add_parser("stats", parents=[common], help="match statistics of a game log (and its text log)")
    s.add_argument("rcg")
    s.add_argument("--rcl", help="the matching .rcl text log (referee calls, command counts)")
    s.add_argument("--json", action="store_true", help="print JSON instead of a table")

    s = sub.add_parser("positions", parents=[common], help="run the log's ball track through a formation")
    s.add_argument("rcg")
    s.add_argument("--formation", required=True, help="formation file (any format formations.load reads)")
    s.add_argument("--side", choices=("l", "r"), default="l")
    s.add_argument("--golden", help="compare the targets with this golden file (.npz or .json)")
    s.add_argument("--write-golden", help="write the targets to this golden file (.npz or .json)")
    s.add_argument("--tolerance", type=float, default=1e-3, help="golden tolerance in metres (default 0.001)")
    s.add_argument("--json", action="store_true")

    s = sub.add_parser("belief", parents=[common], help="compare player belief logs with the game log")
    s.add_argument("rcg")
    s.add_argument("belief_dir")
    s.add_argument("--json", action="store_true")

    s = sub.add_parser("picture", parents=[common], help="PNG of one cycle")
    s.add_argument("rcg")
    s.add_argument("--cycle", type=int, required=True)
    s.add_argument("--stoppage", type=int, default=0)
    s.add_argument("--formation", help="also draw this formation's targets")
    s.add_argument("--side", choices=("l", "r"), default="l")
    s.add_argument("-o", "--out", required=True)

    s = sub.add_parser("heatmap", parents=[common], help="PNG heat map of one player's positions (play_on)")
    s.add_argument("rcg")
    s.add_argument("--side", choices=("l", "r"), required=True)
    s.add_argument("--unum", type=int, required=True)
    s.add_argument("-o", "--out", required=True)
    return p


def _load_formation(path: str) -> Any:
    import formations

    try:
        return formations.load(path)
    except formations.FormationError as exc:
        raise CliError(str(exc)) from None
    except (ValueError, KeyError) as exc:
        raise CliError(f"{path}: not a readable formation ({exc})") from None
    except OSError as exc:
        raise CliError(f"{path}: {exc.strerror or exc}") from None


def _fmt(v: float) -> str:
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.2f}"


def cmd_stats(args: argparse.Namespace, strict: bool) -> int:
    from team.replay.stats import format_table, match_stats

    s = match_stats(args.rcg, args.rcl, strict=strict)
    print(json.dumps(s.to_dict(), indent=1) if args.json else format_table(s))
    return 0


def cmd_positions(args: argparse.Namespace, strict: bool) -> int:
    from team.replay import positions as P
    from team.replay.rcg import read_rcg

    formation = _load_formation(args.formation)
    track = P.ball_track(read_rcg(args.rcg, strict=strict), args.side)
    try:
        targets = P.formation_targets(formation, track)
    except ValueError as exc:
        raise CliError(f"{args.formation}: {exc}") from None
    errors = P.player_errors(targets, track)
    status = 0
    result = None
    if args.write_golden:
        meta = {"rcg": str(args.rcg), "formation": str(args.formation), "side": args.side}
        P.write_golden(args.write_golden, track, targets, meta)
    if args.golden:
        try:
            golden = P.read_golden(args.golden)
        except ValueError as exc:
            raise CliError(str(exc)) from None
        result = P.compare_golden(golden, track, targets, args.tolerance)
        status = 0 if result.ok else 1
    if args.json:
        doc: dict[str, Any] = {"side": args.side, "shows": len(track.cycles),
                               "players": [e.__dict__ for e in errors]}
        if result is not None:
            doc["golden"] = result.__dict__
        print(json.dumps(doc, default=list))
    else:
        print(f"{args.rcg}: side {args.side}, {len(track.cycles)} play_on shows, formation {args.formation}")
        print(f"{'unum':>4}{'mean m':>9}{'p95 m':>9}{'max m':>9}  worst cycle")
        for e in errors:
            t, st = e.worst_cycle
            print(f"{e.unum:>4}{e.mean:>9.2f}{e.p95:>9.2f}{e.max:>9.2f}  {t}.{st}")
        if args.write_golden:
            print(f"golden written: {args.write_golden}")
        if result is not None:
            verdict = "OK" if result.ok else "FAIL"
            where = f"player {result.worst_unum} at cycle {result.worst_cycle[0]}.{result.worst_cycle[1]}"
            why = f" - {result.reason}" if result.reason else ""
            print(f"golden {args.golden}: {verdict} max deviation {result.max_error:.6g} m "
                  f"(tolerance {args.tolerance:g}) {where}{why}")
    return status


def cmd_belief(args: argparse.Namespace, strict: bool) -> int:
    from team.replay.belief import compare_beliefs, report_dict
    from team.replay.rcg import read_rcg

    try:
        reports = compare_beliefs(read_rcg(args.rcg, strict=strict), args.belief_dir)
    except (ValueError, OSError) as exc:
        if hasattr(exc, "path") and hasattr(exc, "reason"):
            raise
        raise CliError(str(exc)) from None
    if args.json:
        print(json.dumps([report_dict(r) for r in reports]))
        return 0
    bins = list(reports[0].ball) if reports else []
    head = (f"{'player':>8}{'rows':>6}{'match':>6}{'self mean':>10}{'p95':>7}{'face mean':>10}{'p95':>7}"
            f"{'ball%':>6}")
    head += "".join(f"{'ball ' + b:>14}" for b in bins) + f"{'vel <20':>12}"
    print(head)
    for r in reports:
        line = (f"{r.side + str(r.unum):>8}{r.rows:>6}{r.matched:>6}{_fmt(r.self_pos.mean):>10}"
                f"{_fmt(r.self_pos.p95):>7}{_fmt(r.facing.mean):>10}{_fmt(r.facing.p95):>7}"
                f"{_fmt(100 * r.ball_known):>6}")
        line += "".join(f"{_fmt(r.ball[b].mean) + '/' + _fmt(r.ball[b].p95):>14}" for b in bins)
        line += f"{_fmt(r.ball_vel.mean) + '/' + _fmt(r.ball_vel.p95):>12}"
        print(line)
    print("ball columns: mean/p95 error (m) by true distance to the ball; vel: ball velocity (m/cycle), "
          "ball within 20 m")
    return 0


def cmd_picture(args: argparse.Namespace, strict: bool) -> int:
    import numpy as np

    from team.replay import pictures
    from team.replay.rcg import read_rcg, side_sign

    game = read_rcg(args.rcg, strict=strict)
    frame = pictures.find_frame(game, args.cycle, args.stoppage)
    targets = None
    if args.formation:
        formation = _load_formation(args.formation)
        sign = side_sign(args.side)  # the formation works in the side's own frame
        targets = sign * np.asarray(formation.positions(sign * np.array(frame.ball[:2])), dtype=float)
    out = pictures.picture(frame, args.out, targets=targets, target_side=args.side)
    print(out)
    return 0


def cmd_heatmap(args: argparse.Namespace, strict: bool) -> int:
    from team.replay import pictures
    from team.replay.rcg import read_rcg

    if not 1 <= args.unum <= 11:
        raise CliError(f"--unum must be 1..11, not {args.unum}")
    out = pictures.heatmap(read_rcg(args.rcg, strict=strict), args.side, args.unum, args.out)
    print(out)
    return 0


COMMANDS = {"stats": cmd_stats, "positions": cmd_positions, "belief": cmd_belief, "picture": cmd_picture,
            "heatmap": cmd_heatmap}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    from team.replay.rcg import LogError

    args = build_parser().parse_args(argv)
    try:
        return COMMANDS[args.cmd](args, not args.lenient)
    except (LogError, CliError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        name = getattr(exc, "filename", None)
        print(f"error: {name + ': ' if name else ''}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except RuntimeError as exc:  # e.g. matplotlib missing
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
