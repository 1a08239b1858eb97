#!/usr/bin/env python3
"""Play benchmark: N synch halves of Delaunay FC against itself, its SBSP variant or helios-base; figures.

    python scripts/bench_play.py [--halves N] [--cycles C] [--opponent self|sbsp|helios] [--log-dir DIR]
                                 [--left ours|sbsp|helios] [--swap]

``--left`` picks the left team, whose figures are printed: ``helios`` (with ``--opponent helios``: helios-base
against itself) is the yardstick for what a team scores against helios-base's defence; ``sbsp`` against
``--opponent helios`` compares the two positionings through a common, strong opponent. ``--swap`` plays the
``--left`` team on the right side instead (its figures are still the ones printed): a side must change
nothing, and once it did (helios-base's coach on the right substituted too late, session 36).

``sbsp``: our own team with every situation formation of conf/team.yaml replaced by its SBSP fit
(formations.sbsp.fit_sbsp: least-squares home and attraction per player, region from the samples), the rest
of the team unchanged: the issue's "our own SBSP-positioned variant".

Per half and in total: score, shots/passes (team.replay.stats), the metres our field players ran (least, mean)
and the goalie, cycles any of our players stood outside the pitch (max per player), our set plays and how many
of them ran into the server's time limit (a drop_ball right after them), Python exceptions in the player logs
of every side that runs our code, and in total the goals conceded per sixth of the half (half of helios' goals
came in the last third while our defenders were tired).
"""

from __future__ import annotations

import argparse
import itertools
import math
import re
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

HELIOS_ARGS = " -h {host} -p {port} -t {team}"
ROOT = Path(__file__).resolve().parents[1]
TEAM_CONF = ROOT / "conf" / "team.yaml"
SETPLAYS = ("kick_off", "free_kick", "kick_in", "corner_kick", "goal_kick", "indirect_free_kick")
PERIODS = 6  # the conceded goals are counted per sixth of the half (500 cycles of 3000)
JUMP = 3.0  # m per cycle: a larger displacement is a move / the referee's push, not running
TAKER_RADIUS = 2.0  # m: a player this near the ball at our kick-in or corner is its taker (outside by rule)
_REF = re.compile(r"^(\d+),(\d+)\t\(referee (\S+)\)")


@dataclass
class Half:
    """Figures of one half, for the --left team (ours by default), on whichever side it played."""

    ours: int = 0
    theirs: int = 0
    run_min: float = 0.0  # metres, least running field player of ours
    run_mean: float = 0.0
    run_goalie: float = 0.0
    outside_max: int = 0  # cycles outside the pitch, worst player of ours
    pushed: int = 0  # times the server moved one of ours out of the ball's circle after our offence
    setplays: int = 0  # our set plays (kick-offs, free kicks, kick-ins, corners, goal kicks)
    stalled: int = 0  # ... of which ended in drop_ball (not taken within the limit)
    slowest: int = 0  # cycles of our slowest set play until the next mode
    exceptions: int = 0
    shots: int = 0
    their_shots: int = 0
    passes: int = 0
    conceded_at: list[int] = field(default_factory=list)  # game times of the goals against us
    notes: list[str] = field(default_factory=list)


def helios_start() -> Path:
    """helios-base's start script under team.server.helios_base_dir ($HELIOS_BASE or /opt/src/helios-base)."""
    from team.server import helios_base_dir

    return helios_base_dir() / "src" / "start.sh"


def run_figures(rcg: Path, side: str = "l") -> tuple[list[float], list[int], int]:
    """Metres run and cycles outside the pitch for each of the side's 11 players, and how often the server
    pushed one of them out of the ball's circle later in the pause after the side's offence (from the rcg)."""
    from team.behaviors.situation import PAUSE_BASES
    from team.replay.rcg import read_rcg, slot_index

    slots = [slot_index(side, u) for u in range(1, 12)]
    # the pauses after an offence of the mode's side (a catch is none): the server clears that side's players
    offences = {f"{b}_{side}" for b in PAUSE_BASES if b != "goalie_catch_ball"}
    on_line = {f"kick_in_{side}", f"corner_kick_{side}"}
    run = [0.0] * 11
    out = [0] * 11
    pushed = 0
    prev = None
    prev_mode = ""
    last_time = -1
    for f in read_rcg(rcg):
        pos = f.pos
        if prev is not None:
            for i, s in enumerate(slots):
                d = math.hypot(pos[s][0] - prev[s][0], pos[s][1] - prev[s][1])
                if d < JUMP:
                    run[i] += d
                elif f.playmode in offences and f.playmode == prev_mode:
                    pushed += 1  # (as offside is called the server moves offside players too: unavoidable)
        if f.time != last_time or f.stime == 0:
            restart = f.playmode in on_line
            for i, s in enumerate(slots):
                if abs(pos[s][0]) > 52.5 or abs(pos[s][1]) > 34.0:
                    # the taker of our kick-in or corner must stand beside the ball on the line: not lost
                    if restart and math.hypot(pos[s][0] - f.ball[0], pos[s][1] - f.ball[1]) < TAKER_RADIUS:
                        continue
                    out[i] += 1
        prev, last_time, prev_mode = pos.copy(), f.time, f.playmode
    return run, out, pushed


def referee_events(rcl: Path) -> list[tuple[int, str]]:
    """(time, message) of every referee line of the server's text log, in order."""
    events = []
    with open(rcl, encoding="utf-8", errors="replace") as fh:
        for line in fh:
            m = _REF.match(line)
            if m:
                events.append((int(m.group(1)), m.group(3)))
    return events


def conceded_times(events: list[tuple[int, str]], side: str = "l") -> list[int]:
    """Game times of the goals scored against ``side`` (referee ``goal_r_N`` against the left side)."""
    other = "r" if side == "l" else "l"
    return [t for t, msg in events if re.fullmatch(rf"goal_{other}_\d+", msg)]


def by_period(times: list[int], cycles: int, periods: int = PERIODS) -> list[int]:
    """How many of ``times`` fall in each of ``periods`` equal parts of a half of ``cycles`` (a goal at the
    final whistle, time == cycles, counts in the last part)."""
    size = max(cycles // periods, 1)
    counts = [0] * periods
    for t in times:
        counts[min(max(t, 0) // size, periods - 1)] += 1
    return counts


def setplay_figures(events: list[tuple[int, str]], side: str = "l") -> tuple[int, int, int]:
    """(our set plays, those followed by drop_ball, longest duration in cycles) from the referee events."""
    n = stalled = longest = 0
    for (t, mode), nxt in itertools.pairwise(events):
        if not any(mode == f"{b}_{side}" for b in SETPLAYS):
            continue
        n += 1
        longest = max(longest, nxt[0] - t)
        if nxt[1] == "drop_ball":
            stalled += 1
    return n, stalled, longest


def exceptions_in(log_dir: Path, team: str) -> int:
    """Tracebacks in our players' stderr/log files."""
    count = 0
    for p in list(log_dir.glob(f"{team}-*.err")) + list(log_dir.glob(f"{team}-*.log")):
        count += p.read_text(errors="replace").count("Traceback")
    return count


def sbsp_team(out_dir: Path, conf: Path = TEAM_CONF) -> Path:
    """Write our team configuration with every formation file replaced by its SBSP fit; return its path."""
    import formations
    from formations import io as fio
    from team.config import SITUATIONS, load_config
    from team.experiment.positioning import method_formation

    cfg = load_config(conf)
    out_dir.mkdir(parents=True, exist_ok=True)
    lines = [f"# our team ({conf}) with SBSP fits of its formations (bench_play --opponent sbsp)",
             "team: DelaunaySBSP", "formation_dir: .", "formations:"]
    done: dict[Path, str] = {}
    for situation in SITUATIONS:
        path = cfg.formations.get(situation)
        if path is None:
            continue
        if path not in done:
            name = path.name
            f = formations.load(str(path))
            # kick-off spots are a static move target, not a positioning method: keep them as they are
            fitted = f if situation == "before_kick_off" else method_formation(f, "sbsp")
            (out_dir / name).write_text(fio.dumps(fitted, "yaml"), encoding="utf-8")
            done[path] = name
        lines.append(f"  {situation}: {done[path]}")
    team_yaml = out_dir / "team.yaml"
    team_yaml.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return team_yaml


def play_half(cycles: int, log_dir: Path, opponent: str, player_log_level: str = "WARNING",
              timeout: float | None = None, beliefs: bool = False, left: str = "ours",
              swap: bool = False) -> Half:  # fmt: skip
    """One half and its figures; `player_log_level` INFO makes our players log every with-ball decision
    (what scripts/calibrate_actions.py reads); `timeout` (s) ends a match that hangs; `beliefs` makes our
    players write belief logs (team.replay.belief) beside the rcg; `left` "helios" puts helios-base on the
    left (the figures are then helios-base's); `swap` plays that team on the right and the opponent on the
    left (the figures stay that team's)."""
    from team.match import LEFT_NAME, OUR_START, RIGHT_NAME, run_match
    from team.replay.stats import match_stats

    ours = f"{OUR_START} --log-level {player_log_level}"
    left_cmd = f"{ours} --belief-dir {{log_dir}}" if beliefs else ours
    kw: dict[str, str] = {"left": left_cmd}
    if left == "helios":
        kw["left"], kw["left_name"] = f"{helios_start()}{HELIOS_ARGS}", "HELIOS_A"
    elif left == "sbsp":
        conf = sbsp_team(log_dir / "sbsp-left")
        kw["left"], kw["left_name"] = f"{left_cmd} --config {conf}", "DelaunaySBSP"
    if opponent == "helios":
        kw["right"], kw["right_name"] = f"{helios_start()}{HELIOS_ARGS}", "HELIOS_base"
    elif opponent == "sbsp":
        kw["right"], kw["right_name"] = f"{ours} --config {sbsp_team(log_dir / 'sbsp')}", "DelaunaySBSP"
    side = "l"
    if swap:  # each team keeps its name
        side = "r"
        kw["left"], kw["right"] = kw.get("right", OUR_START), kw["left"]
        kw["left_name"], kw["right_name"] = kw.get("right_name", RIGHT_NAME), kw.get("left_name", LEFT_NAME)
    # generous: 22 players start up slowly on a loaded machine (a half beside two matches missed 120 s)
    result = run_match(cycles, log_dir, synch=True, connect_timeout=300.0, timeout=timeout, **kw)
    scores = (result.score_left, result.score_right)
    h = Half(*(scores[::-1] if swap else scores), notes=list(result.notes))
    if result.rcg is not None:
        run, out, h.pushed = run_figures(result.rcg, side)
        h.run_goalie, h.run_min, h.run_mean = run[0], min(run[1:]), sum(run[1:]) / 10.0
        h.outside_max = max(out)
        try:
            st = match_stats(result.rcg, result.rcl, strict=False)
            mine, theirs = (st.right, st.left) if swap else (st.left, st.right)
            h.shots, h.their_shots, h.passes = mine.shots, theirs.shots, mine.passes
        except (ValueError, OSError) as exc:  # the stats are extras; the bench figures stand without them
            h.notes.append(f"stats: {exc}")
    if result.rcl is not None:
        events = referee_events(result.rcl)
        h.setplays, h.stalled, h.slowest = setplay_figures(events, side)
        h.conceded_at = conceded_times(events, side)
    # every side that runs our code (helios-base's tracebacks, if any, are not ours to count)
    commands = ((result.left, kw["left"]), (result.right, kw.get("right", OUR_START)))
    helios = str(helios_start())
    h.exceptions = sum(exceptions_in(log_dir, n) for n, cmd in commands if not cmd.startswith(helios))
    return h


def main(argv: list[str] | None = None) -> int:
    """Run the halves and print the figures."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--halves", type=int, default=1, help="number of halves (default 1)")
    p.add_argument("--cycles", type=int, default=3000, help="cycles per half (default 3000)")
    p.add_argument("--opponent", choices=("self", "sbsp", "helios"), default="self",
                   help="right team: ourselves, our SBSP-positioned variant, or helios-base")
    p.add_argument("--left", choices=("ours", "sbsp", "helios"), default="ours",
                   help="left team, whose figures are printed: ours (default), our SBSP variant, or "
                        "helios-base (the yardstick)")
    p.add_argument("--swap", action="store_true",
                   help="the --left team plays on the right side and the opponent on the left (the figures "
                        "stay the --left team's): to check that a side changes nothing")
    p.add_argument("--log-dir", default=None, help="keep the logs here (default: a temporary directory)")
    p.add_argument("--player-log-level", default="WARNING", choices=("DEBUG", "INFO", "WARNING", "ERROR"),
                   help="our players' logging level (INFO: every with-ball decision, for calibrate_actions)")
    p.add_argument("--half-timeout", type=float, default=None, metavar="S",
                   help="seconds before a half counts as hung (default 0.4 s a cycle + 60: synch halves on a "
                        "loaded machine ran past 0.15 s a cycle)")
    p.add_argument("--beliefs", action="store_true",
                   help="our players write belief logs (belief-<team>-<unum>.csv) into each half's log dir")
    args = p.parse_args(argv)
    if args.halves < 1 or args.cycles < 100:
        print("bench_play: --halves must be >= 1 and --cycles >= 100", file=sys.stderr)
        return 2
    if args.half_timeout is not None and args.half_timeout <= 0:
        print(f"bench_play: --half-timeout must be > 0, got {args.half_timeout}", file=sys.stderr)
        return 2
    if args.left == args.opponent == "sbsp":
        print("bench_play: --left sbsp with --opponent sbsp would be one team twice; use --opponent self",
              file=sys.stderr)
        return 2
    timeout = args.half_timeout if args.half_timeout is not None else 0.4 * args.cycles + 60.0
    if "helios" in (args.opponent, args.left) and not helios_start().is_file():
        print(f"bench_play: helios-base not found: no {helios_start()} (build it and set $HELIOS_BASE "
              "to its directory)", file=sys.stderr)
        return 2
    from team.match import MatchError, Terminated

    halves: list[Half] = []
    failed = 0
    with tempfile.TemporaryDirectory(prefix="dfc-play-") as tmp:
        root = Path(args.log_dir or tmp)
        for i in range(args.halves):
            try:
                h = play_half(args.cycles, root / f"half{i + 1}", args.opponent, args.player_log_level,
                              timeout, args.beliefs, left=args.left, swap=args.swap)
            except MatchError as exc:
                # one half that would not start (a player not ready in time on a loaded machine, session 11)
                # must not throw away the halves already played: report it and go on
                print(f"bench_play: half {i + 1}: {exc} (half skipped)", file=sys.stderr, flush=True)
                failed += 1
                continue
            except (KeyboardInterrupt, Terminated):
                print(f"bench_play: interrupted in half {i + 1}; all processes stopped", file=sys.stderr)
                return 130
            halves.append(h)
            print(f"half {i + 1}: {h.ours}-{h.theirs}  shots {h.shots}-{h.their_shots} passes {h.passes}  "
                  f"field run min/mean "
                  f"{h.run_min:.0f}/{h.run_mean:.0f} m, goalie {h.run_goalie:.0f} m  "
                  f"outside max {h.outside_max} cycles  pushed {h.pushed}  set plays "
                  f"{h.setplays} (drop_ball {h.stalled}, slowest {h.slowest} cycles)  "
                  f"exceptions {h.exceptions}" + (f"  notes: {'; '.join(h.notes)}" if h.notes else ""),
                  flush=True)
    n = len(halves)
    if n == 0:
        print(f"bench_play: all {failed} halves failed", file=sys.stderr)
        return 2
    scale = 3000.0 / args.cycles
    print(f"left: {args.left}, opponent: {args.opponent}{' (sides swapped)' if args.swap else ''}, {n} "
          f"half/halves of {args.cycles} cycles (synch)"
          + (f"; {failed} more failed and are not counted" if failed else ""))
    print(f"goals per half (scaled to 3000 cycles): scored {sum(h.ours for h in halves) / n * scale:.2f}, "
          f"conceded {sum(h.theirs for h in halves) / n * scale:.2f}")
    shots, their_shots = sum(h.shots for h in halves), sum(h.their_shots for h in halves)
    print(f"shots per half: ours {shots / n * scale:.1f}, theirs {their_shots / n * scale:.1f} "
          f"(goals per shot: ours {sum(h.ours for h in halves) / max(shots, 1):.2f}, "
          f"theirs {sum(h.theirs for h in halves) / max(their_shots, 1):.2f})")
    when = by_period([t for h in halves for t in h.conceded_at], args.cycles)
    print(f"conceded by {args.cycles // PERIODS}-cycle period of the half: {' '.join(map(str, when))} "
          "(tiring defenders show late)")
    diffs = [(h.ours - h.theirs) * scale for h in halves]
    mean_diff = sum(diffs) / n
    sd = math.sqrt(sum((d - mean_diff) ** 2 for d in diffs) / (n - 1)) if n > 1 else 0.0
    wins, draws = sum(d > 0 for d in diffs), sum(d == 0 for d in diffs)
    print(f"goal difference per half: {mean_diff:+.2f} (std {sd:.2f}; {wins} won, {draws} drawn, "
          f"{n - wins - draws} lost)")
    field_min = min(h.run_min for h in halves) * scale
    goalie_min = min(h.run_goalie for h in halves) * scale
    print(f"least running field player: {field_min:.0f} m per half (target >= 500; goalie {goalie_min:.0f} m;"
          " helios-base's reference half: field >= 920, goalies 101 and 134)")
    print(f"worst time outside the pitch: {max(h.outside_max for h in halves)} cycles (target <= 50)")
    print(f"pushed by the server out of the ball's circle after our offences: "
          f"{sum(h.pushed for h in halves) / n * scale:.1f} per half (we stand our ground in those pauses)")
    print(f"our set plays: {sum(h.setplays for h in halves)}, ended in drop_ball: "
          f"{sum(h.stalled for h in halves)}, slowest {max(h.slowest for h in halves)} cycles")
    print(f"python exceptions in player logs: {sum(h.exceptions for h in halves)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
