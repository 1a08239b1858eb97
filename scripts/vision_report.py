"""Vision report: how often our players have the ball in their view cone (from the rcg alone: head direction
and view width against the true ball), and, from DEBUG player logs, how long they search for a lost ball.

Issue 5 asks that the ball be seen every cycle or two when it matters. The cone share says whether the neck
points the right way; the search runs say what happens when it did not: session 15 found searches of 10 or
more cycles with the ball within 15 m making up half of all search cycles (a neck sweep stuck at +-30 deg).

Usage: python scripts/vision_report.py DIR_OR_RCG [...] [--side l|r] [--team NAME]
(a directory: its .rcg files and one level down; DEBUG logs <team>-<unum>.log beside each rcg are read when
present: bench_play --player-log-level DEBUG)
"""

from __future__ import annotations

import math
import re
import sys
from collections import Counter
from collections.abc import Iterable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from team.replay.rcg import ShowFrame, read_rcg, slot_index
from team.replay.report_cli import rcg_paths, reading, report_parser, run_report

#: True player-ball distance bins (m); below FEEL_DIST the server reports the ball in any direction.
DIST_BINS = ((3.0, 10.0), (10.0, 20.0), (20.0, 40.0), (40.0, math.inf))
FEEL_DIST = 3.0
ROLES = {1: "goalie", 2: "defender", 3: "defender", 4: "defender", 5: "defender", 6: "midfielder",
         7: "midfielder", 8: "midfielder", 9: "forward", 10: "forward", 11: "forward"}
SEARCH_NEAR = 15.0  # m: a search run starting with the true ball this near is counted
LONG_RUN = 10  # cycles: a search this long is "long"
#: The agent's per-cycle DEBUG line (team/agent.py): mode, unum, cycle, position, ball, action, command.
DEBUG_LINE = re.compile(r"team\.agent: (\S+) (\d+) cycle (\d+) pos \(\S+, \S+\) ball .*?: (\S*) \(")


def _bin(d: float) -> str | None:
    for lo, hi in DIST_BINS:
        if lo <= d < hi:
            return f"{lo:g}-{hi:g}" if math.isfinite(hi) else f"{lo:g}+"
    return None


def ball_in_view(frames: Iterable[ShowFrame], side: str) -> tuple[Counter, Counter]:
    """(cycles, cycles with the ball inside the head's view cone) by (role, distance bin), over play_on
    shows; the cone is body + neck +- view_width / 2 as the rcg has them."""
    total: Counter = Counter()
    inside: Counter = Counter()
    for f in frames:
        if f.stime or f.playmode != "play_on":
            continue
        for unum in range(1, 12):
            p = f.player(slot_index(side, unum))
            if not math.isfinite(p.view_width):
                continue
            d = math.hypot(f.ball[0] - p.x, f.ball[1] - p.y)
            b = _bin(d)
            if b is None:  # within FEEL_DIST: felt in any direction
                continue
            rel = math.degrees(math.atan2(f.ball[1] - p.y, f.ball[0] - p.x)) - p.body - p.neck
            rel = (rel + 180.0) % 360.0 - 180.0
            key = (ROLES[unum], b)
            total[key] += 1
            inside[key] += abs(rel) <= p.view_width / 2.0
    return total, inside


def search_cycles(lines: Iterable[str]) -> list[int]:
    """play_on cycles whose action was ``search`` (the ball lost) in one player's DEBUG log."""
    out = []
    for line in lines:
        m = DEBUG_LINE.search(line)
        if m and m.group(1) == "play_on" and m.group(4) == "search":
            out.append(int(m.group(3)))
    return out


def search_runs(cycles: list[int]) -> list[tuple[int, int]]:
    """(first cycle, length) of each run of consecutive search cycles."""
    runs: list[tuple[int, int]] = []
    for c in sorted(set(cycles)):
        if runs and c == runs[-1][0] + runs[-1][1]:
            runs[-1] = (runs[-1][0], runs[-1][1] + 1)
        else:
            runs.append((c, 1))
    return runs


def near_runs(runs: list[tuple[int, int]], frames: dict[int, ShowFrame], side: str,
              unum: int) -> list[int]:
    """Lengths of the runs that start with the true ball within SEARCH_NEAR of the player."""
    out = []
    for start, length in runs:
        f = frames.get(start)
        if f is None:
            continue
        p = f.player(slot_index(side, unum))
        if math.hypot(f.ball[0] - p.x, f.ball[1] - p.y) < SEARCH_NEAR:
            out.append(length)
    return out


def main(argv: list[str] | None = None) -> int:
    """Print the view-cone table and the search runs; 2 on bad input."""
    ap = report_parser(__doc__, inputs="logs", team=False)
    ap.add_argument("--side", choices=("l", "r"), default="l", help="our side in the logs (default l)")
    ap.add_argument("--team", default="DelaunayFC", help="our team name: DEBUG logs are <team>-<unum>.log")
    a = ap.parse_args(argv)
    return run_report("vision_report", lambda: _report(a.logs, a.side, a.team))


def _report(logs: list[str], side: str, team: str) -> None:
    paths = rcg_paths(logs)
    total: Counter = Counter()
    inside: Counter = Counter()
    lengths: list[int] = []
    play_cycles = search_total = 0
    logs_read = 0
    for path in reading(paths):
        frames = {f.time: f for f in read_rcg(path, strict=False) if not f.stime}
        t, n = ball_in_view(frames.values(), side)
        total.update(t)
        inside.update(n)
        for unum in range(1, 12):
            log = path.parent / f"{team}-{unum}.log"
            if not log.is_file():
                continue
            logs_read += 1
            with log.open(encoding="utf-8", errors="replace") as fh:
                cycles = search_cycles(fh)
            search_total += len(cycles)
            lengths += near_runs(search_runs(cycles), frames, side, unum)
            play_cycles += sum(1 for f in frames.values() if f.playmode == "play_on")
    bins = [_bin(lo) for lo, _ in DIST_BINS]
    print(f"ball inside the view cone, play_on, {len(paths)} log(s) (ball within {FEEL_DIST:g} m is felt: "
          "not counted):")
    for role in ("goalie", "defender", "midfielder", "forward"):
        cells = [f"{b} m " + (f"{100 * inside[role, b] / total[role, b]:.0f} %" if total[role, b] else "-")
                 for b in bins]
        print(f"  {role:>10}: " + "  ".join(cells))
    if logs_read:
        long_runs = [n for n in lengths if n >= LONG_RUN]
        median = sorted(lengths)[len(lengths) // 2] if lengths else 0
        print(f"search (ball lost), {logs_read} DEBUG player logs: {search_total} search cycles "
              f"({100 * search_total / max(play_cycles, 1):.1f} % of player play_on cycles)")
        share = 100 * sum(long_runs) / max(sum(lengths), 1)
        print(f"  runs starting with the ball within {SEARCH_NEAR:g} m: {len(lengths)}, median {median} "
              f"cycles; {LONG_RUN}+ cycles: {len(long_runs)} runs, {share:.0f} % of those runs' cycles")
    else:
        print("no DEBUG player logs beside the rcg(s): search runs not counted")


if __name__ == "__main__":
    sys.exit(main())
