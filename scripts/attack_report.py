"""Attack report: each side's possession chains by where they began, how many reached the opponents' third.

Usage: python scripts/attack_report.py DIR_OR_RCG [...] [--team DelaunayFC]
Each argument is a match directory (one .rcg and one .rcl, as bench_play.py --log-dir writes them) or an .rcg
with its .rcl beside it. The tables pool all matches, one for our team and one for its opponents; the last
line gives the chains a match (a half in bench_play.py) that got past x = 17.5 and x = 30: a cheaper proxy
for attacking play than goals (team/replay/possession.py). A third table gives, by where the ball was, the
opponents' offside line and our most advanced player (team/replay/depth.py): the room our forwards leave;
a line per side then counts the support round the ball when that side holds it past x = 20.
The next two give each side's restarts by kind: how long the taker waited and how often the other side
touched the ball first after the kick, or within 30 cycles of it (team/replay/restarts.py). When the match
directories hold our player logs at INFO, a last table counts our with-ball decisions a match by kind and
x band: where our play with the ball happens and where it stops (a directory holding several game logs has
its player logs left out, with a warning: they name no match). The last lines give each side's passes
from x = 0..26 (how many went forward, how many back) and where its players ahead of the ball stood
(team/replay/forward.py).
"""

from __future__ import annotations

import logging
import sys
from dataclasses import dataclass, field, fields
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from team.replay import depth as dp  # noqa: E402
from team.replay import forward as fw  # noqa: E402
from team.replay import outcomes as oc  # noqa: E402
from team.replay import possession as ps  # noqa: E402
from team.replay import restarts as rs  # noqa: E402
from team.replay.report_cli import reading, report_parser, run_report  # noqa: E402

log = logging.getLogger("attack_report")


def match_files(arg: str) -> tuple[Path, Path]:
    """(rcg, rcl) of one argument: a directory holding one of each, or an .rcg with its .rcl beside it."""
    rcg = oc.game_log_of(arg)
    if Path(arg).is_dir():
        return rcg, oc.one_file(Path(arg), oc.COMMAND_LOGS, ".rcl")
    stem = rcg.name[:-7] if rcg.name.endswith(".rcg.gz") else rcg.stem
    for rcl in (rcg.with_name(stem + ".rcl"), rcg.with_name(stem + ".rcl.gz")):
        if rcl.is_file():
            return rcg, rcl
    raise ValueError(f"{rcg}: no {stem}.rcl beside it (the touches come from the rcl)")


def match_logs(rcg: Path, team: str) -> list[Path]:
    """Our player logs of the match `rcg`: those in its directory, unless that holds other game logs too
    (the logs name no match: pooling them into each would count every match's decisions several times)."""
    games = oc.match_files_in(rcg.parent)
    logs = list(oc.player_logs(rcg.parent, team).values())
    if logs and len(games) > 1:
        log.warning("%s: %d game logs in that directory: its player logs are left out of the decision "
                    "table", rcg, len(games))
        return []
    return logs


@dataclass
class Report:
    """What the tables pool: both sides' possession chains and restarts, our depth rows."""

    ours: list[ps.Chain] = field(default_factory=list)
    theirs: list[ps.Chain] = field(default_factory=list)
    depth: list[dp.DepthRow] = field(default_factory=list)
    our_restarts: list[rs.Restart] = field(default_factory=list)
    their_restarts: list[rs.Restart] = field(default_factory=list)
    our_support: list[dp.SupportRow] = field(default_factory=list)
    their_support: list[dp.SupportRow] = field(default_factory=list)
    decisions: list[oc.Decision] = field(default_factory=list)  # our players' logged with-ball decisions
    our_forward: list[fw.ForwardStats] = field(default_factory=list)
    their_forward: list[fw.ForwardStats] = field(default_factory=list)

    def add(self, other: Report) -> None:
        """Pool another match into this one."""
        for f in fields(self):
            getattr(self, f.name).extend(getattr(other, f.name))


def match_chains(rcg: Path, rcl: Path, team: str) -> tuple[list[ps.Chain], list[ps.Chain]]:
    """(our chains, the opponents' chains) of one match."""
    r = read_match(rcg, rcl, team)
    return r.ours, r.theirs


def read_match(rcg: Path, rcl: Path, team: str) -> Report:
    """Chains, restarts and our depth rows of one match, reading its frames once."""
    frames, left, right = oc.read_frames(rcg)
    if team not in (left, right):
        raise ValueError(f"{rcg}: team {team!r} is not in this game (left {left!r}, right {right!r})")
    other = right if team == left else left
    sides = {n: s for n, s in ((left, "l"), (right, "r")) if n is not None}
    touches = oc.find_touches(oc.read_contacts(rcl), frames, sides)
    me, them = sides[team], sides.get(other) if other is not None else None
    support = dp.support_by_side(frames.values())
    decisions = [d for log in match_logs(rcg, team) for d in oc.read_decisions(log)]
    return Report(ps.chains(touches, frames, team, me),
                  ps.chains(touches, frames, other, them) if them else [],
                  dp.depth_by_band(frames.values(), me), rs.restarts(frames, touches, team, me),
                  rs.restarts(frames, touches, other, them) if them else [],
                  [support[me]], [support[them]] if them else [], decisions,
                  [fw.forward_play(touches, frames, team, me)],
                  [fw.forward_play(touches, frames, other, them)] if them else [])


def decision_table(title: str, decisions: list[oc.Decision], halves: int) -> str:
    """Our with-ball decisions a match by kind and x band (from the player logs)."""
    counts = oc.decisions_by_band(decisions)
    if not counts:
        return f"{title}: no with-ball decisions in the player logs (run the players at --log-level INFO)"
    e = oc.BAND_EDGES
    bands = [f"{e[i]:g}..{e[i + 1]:g}" for i in range(len(e) - 1)]
    lines = [f"{title}: with-ball decisions a match (play_on) by x",
             f"  {'kind':8s} " + " ".join(f"{b:>13s}" for b in bands)]
    n = max(halves, 1)
    for kind in sorted(counts):
        lines.append(f"  {kind:8s} " + " ".join(f"{c / n:13.1f}" for c in counts[kind]))
    total = [sum(col) / n for col in zip(*counts.values(), strict=True)]
    lines.append(f"  {'all':8s} " + " ".join(f"{c:13.1f}" for c in total))
    return "\n".join(lines)


def restart_table(title: str, restarts: list[rs.Restart]) -> str:
    """One side's restarts by kind and zone (pooled over matches)."""
    lines = [f"{title}: restarts ({len(restarts)})",
             f"  {'kind':20s} {'zone':10s} {'n':>5s} {'waited':>7s} {f'> {rs.SLOW}':>6s} {'1st theirs':>10s} "
             f"{f'lost <= {rs.LOST_WINDOW}':>10s}"]
    for r in rs.by_kind(restarts):
        lines.append(f"  {r.kind:20s} {r.zone:10s} {r.n:5d} {r.waited:7.1f} {r.slow:6.2f} "
                     f"{r.first_theirs:10.2f} {r.lost:10.2f}")
    return "\n".join(lines)


def depth_table(title: str, rows: list[dp.DepthRow]) -> str:
    """Our attacking depth by ball band, pooled over matches (weighted by shows)."""
    lines = [f"{title}: where the opponents' offside line and our most advanced player stood (play_on)",
             f"  {'ball x':>13s} {'shows':>6s} {'their line':>10s} {'our top':>8s} {'gap':>5s} "
             f"{f'ours >= {dp.AHEAD:g} m ahead':>18s}"]
    for lo in sorted({r.lo for r in rows}):
        sel = [r for r in rows if r.lo == lo]
        n = sum(r.n for r in sel)
        line, top, ahead = (sum(getattr(r, a) * r.n for r in sel) / n
                            for a in ("their_line", "our_top", "ahead"))
        lines.append(f"  {lo:6.1f}..{sel[0].hi:5.1f} {n:6d} {line:10.1f} {top:8.1f} {line - top:5.1f} "
                     f"{ahead:18.1f}")
    return "\n".join(lines)


def support_line(title: str, rows: list[dp.SupportRow]) -> str:
    """One side's support round its own ball past x = 20, pooled over matches (weighted by shows)."""
    n = sum(r.n for r in rows)
    if n == 0:
        return f"{title}: never held the ball past x = {dp.SUPPORT_FROM_X:g}"
    near, ahead, beyond = (sum(getattr(r, a) * r.n for r in rows) / n for a in ("near", "ahead", "beyond"))
    return (f"{title}: with its ball past x = {dp.SUPPORT_FROM_X:g} ({n} shows) {near:.2f} field players "
            f"within {dp.SUPPORT_RADIUS:g} m of it, {ahead:.2f} ahead of it, {beyond:.2f} past x = "
            f"{dp.SUPPORT_FROM_X:g}")


def table(title: str, cs: list[ps.Chain], halves: int) -> str:
    """The per-zone lines of one side."""
    head = f"{title}: {len(cs)} chains"
    lines = [head, f"  {'started in':12s} {'n':>5s} {'touches':>8s} {'gain m':>7s} "
             f"{'> x 17.5':>9s} {'> x 30':>7s} {'lost at x':>10s}"]
    for r in ps.by_zone(cs):
        lost = "-" if r.lost_x is None else f"{r.lost_x:.1f}"
        lines.append(f"  {r.zone:12s} {r.n:5d} {r.touches:8.1f} {r.gain:7.1f} {r.reach[0]:9.2f} "
                     f"{r.reach[1]:7.2f} {lost:>10s}")
    deep = [sum(c.max_x > x for c in cs) / max(halves, 1) for x in ps.REACH_X]
    lines.append(f"  per match: {deep[0]:.1f} chains past x = 17.5, {deep[1]:.1f} past x = 30")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Parse the arguments, read every match, print both sides' tables; 2 on bad input."""
    args = report_parser(__doc__, inputs="matches").parse_args(argv)

    def body() -> None:
        pooled = Report()
        for m in reading(args.matches):
            pooled.add(read_match(*match_files(m), args.team))
        n = len(args.matches)
        print(f"{n} match{'es' if n != 1 else ''}")
        print(table(args.team, pooled.ours, n))
        print(table("opponents", pooled.theirs, n))
        print(depth_table(args.team, pooled.depth))
        print(support_line(args.team, pooled.our_support))
        print(support_line("opponents", pooled.their_support))
        print(restart_table(args.team, pooled.our_restarts))
        print(restart_table("opponents", pooled.their_restarts))
        print(decision_table(args.team, pooled.decisions, n))
        for title, stats in ((args.team, pooled.our_forward), ("opponents", pooled.their_forward)):
            total = fw.ForwardStats()
            for st in stats:
                total.add(st)
            print(fw.format_forward(title, total, n))

    return run_report("attack_report", body)


if __name__ == "__main__":
    sys.exit(main())
