"""Run one local match: a private rcssserver, two team start commands, game logs and the final score.

``python -m team.match --cycles 300 --synch --log-dir logs/m1`` plays ours vs ours for one automatic half
of 300 cycles. Either side can be any start command with ``{host} {port} {team}`` placeholders (e.g.
helios-base's start.sh). Every process it starts runs in its own process group and is reaped on exit,
on failure and on Ctrl-C/SIGTERM.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from team.server import (
    LocalServer,
    ServerError,
    find_rcssserver,
    free_udp_port_block,
    server_args,
    stop_process_group,
)

log = logging.getLogger(__name__)

PLAYERS_PER_TEAM = 11
OUR_START = "{python} -m team start --host {host} --port {port} --team {team} --{mode} --log-dir {log_dir}"
LEFT_NAME, RIGHT_NAME = "DelaunayFC", "DelaunayFC2"  # the two teams' default server names
_CONNECTED_RE = re.compile(r"A new \(v\d+\) player \((\S+) (\d+)\) connected\.")
_TEAM_LINE_RE = re.compile(r"^\(team (\d+) (\S+) (\S+) (-?\d+) (-?\d+)")
BODY_COMMANDS = ("dash", "turn", "kick", "tackle", "catch", "move")
_RCL_RE = re.compile(r"^(\d+),(\d+)\t(.*)$")


class MatchError(RuntimeError):
    """A match that could not be run (no server, a team failed to connect, ...); one-line message."""


@dataclass
class MatchResult:
    """Outcome of one match: team names, final score, the log files and the wall-clock timing."""

    left: str
    right: str
    score_left: int
    score_right: int
    cycles: int
    rcg: Path | None
    rcl: Path | None
    log_dir: Path
    wall_seconds: float  # from both teams connected to the server's exit
    connect_seconds: float  # from the server's start until both teams were connected
    notes: list[str] = field(default_factory=list)

    def summary(self) -> str:
        """One line: 'LEFT a - b RIGHT (N cycles, T s)'."""
        return (
            f"{self.left} {self.score_left} - {self.score_right} {self.right} "
            f"({self.cycles} cycles in {self.wall_seconds:.1f} s; logs: {self.log_dir})"
        )


# ------------------------------------------------------------------------------------------------
# log readers (minimal; team.replay has the full ones)
# ------------------------------------------------------------------------------------------------


def final_score(rcg: Path) -> tuple[str, str, int, int]:
    """(left, right, score_left, score_right) from the last ``(team ...)`` line of a text rcg."""
    last = None
    with open(rcg, encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("(team "):
                last = line
    if last is None:
        raise MatchError(f"{rcg}: no (team ...) line: not a text game log or the game never started")
    m = _TEAM_LINE_RE.match(last)
    if m is None:
        raise MatchError(f"{rcg}: unreadable team line: {last.strip()[:80]}")
    return m.group(2), m.group(3), int(m.group(4)), int(m.group(5))


def _has_body_command(text: str) -> bool:
    """True when a logged datagram such as ``(dash 40)(turn_neck 3)(done)`` holds a top-level body command."""
    depth = 0
    quoted = False
    i = 0
    n = len(text)
    while i < n:
        c = text[i]
        if quoted:
            if c == '"':
                quoted = False
        elif c == '"':
            quoted = True
        elif c == "(":
            if depth == 0:
                k = i + 1
                while k < n and text[k] not in " ()":
                    k += 1
                if text[i + 1 : k] in BODY_COMMANDS:
                    return True
            depth += 1
        elif c == ")":
            depth = max(0, depth - 1)
        i += 1
    return False


@dataclass
class BodyCommandStats:
    """Per-player body-command coverage in an .rcl: player-cycles counted and those without a body command."""

    player_cycles: int
    missing: int
    per_player: dict[str, tuple[int, int]]  # "TEAM_UNUM" -> (cycles, missing)

    @property
    def missing_share(self) -> float:
        """Share of player-cycles without any body command (0..1)."""
        return self.missing / self.player_cycles if self.player_cycles else 0.0


def body_command_stats(
    rcl: Path, teams: tuple[str, ...] | None = None, last_cycle: int | None = None
) -> BodyCommandStats:
    """Count, from kick-off to ``last_cycle`` (exclusive), the cycles in which each player sent no body cmd.

    A cycle is a (TIME, STOPPAGE) key of the text log in which some player sent a command, from the
    first ``(referee kick_off_*)`` on (every connected player talks every cycle in synch mode, so these
    keys cover every stepped cycle; keys with only a referee call are not cycles).
    """
    started = False
    keys: list[tuple[int, int]] = []
    seen_keys: set[tuple[int, int]] = set()
    body: dict[str, set[tuple[int, int]]] = {}
    with open(rcl, encoding="utf-8", errors="replace") as f:
        for line in f:
            m = _RCL_RE.match(line.rstrip("\n"))
            if m is None:
                continue
            key = (int(m.group(1)), int(m.group(2)))
            rest = m.group(3)
            if not started:
                if rest.startswith("(referee kick_off_"):
                    started = True
                else:
                    continue
            if last_cycle is not None and key[0] >= last_cycle:
                continue
            if rest.startswith("(referee time_over"):
                break
            if not rest.startswith("Recv "):
                continue
            colon = rest.find(": ", 5)
            if colon < 0:
                continue
            who = rest[5:colon]
            if who.endswith("Coach"):
                continue
            # a key counts once some player talks in it: a key holding only a referee call (e.g. the
            # kick_off_l after a goal pause, logged at a stoppage no step followed) is not a cycle
            if key not in seen_keys:
                seen_keys.add(key)
                keys.append(key)
            team = who.rsplit("_", 1)[0]
            if teams is not None and team not in teams:
                continue
            cycles = body.setdefault(who, set())
            if _has_body_command(rest[colon + 2 :]):
                cycles.add(key)
    per_player = {}
    total = missing = 0
    n = len(keys)
    for who, cycles in sorted(body.items()):
        miss = n - len(cycles & seen_keys)
        per_player[who] = (n, miss)
        total += n
        missing += miss
    return BodyCommandStats(total, missing, per_player)


# ------------------------------------------------------------------------------------------------
# the runner
# ------------------------------------------------------------------------------------------------


def _format_command(template: str, **values: object) -> list[str]:
    try:
        text = template.format(**values)
    except (KeyError, IndexError, ValueError) as exc:
        raise MatchError(f"bad team command {template!r}: unknown placeholder {exc}") from None
    argv = shlex.split(text)
    if not argv:
        raise MatchError(f"empty team command {template!r}")
    return argv


def connected_players(server: LocalServer) -> dict[str, int]:
    """Team name -> number of players connected so far, from the server's own console output."""
    try:
        with open(server.output_path, encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError:
        return {}
    counts: dict[str, int] = {}
    for m in _CONNECTED_RE.finditer(text):
        counts[m.group(1)] = counts.get(m.group(1), 0) + 1
    return counts


class Terminated(Exception):
    """SIGTERM arrived: unwind and clean up like on Ctrl-C."""


@contextlib.contextmanager
def _sigterm_as_exception() -> Iterator[None]:
    """SIGTERM -> Terminated and SIGINT -> KeyboardInterrupt (even if SIGINT was ignored at start-up)."""

    def on_term(signum: int, frame: object) -> None:
        raise Terminated()

    def on_int(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    try:
        old = {signal.SIGTERM: signal.signal(signal.SIGTERM, on_term),
               signal.SIGINT: signal.signal(signal.SIGINT, on_int)}  # fmt: skip
    except ValueError:  # not in the main thread
        yield
        return
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)


@dataclass
class _Team:
    name: str
    argv: list[str]
    proc: subprocess.Popen | None = None


def _start_team(team: _Team, log_dir: Path, side: str, env: dict[str, str]) -> None:
    out = open(log_dir / f"{side}-team.out", "wb")  # noqa: SIM115 - handed to the child
    try:
        team.proc = subprocess.Popen(
            team.argv,
            stdin=subprocess.DEVNULL,
            stdout=out,
            stderr=subprocess.STDOUT,
            start_new_session=True,
            env=env,
        )
    except OSError as exc:
        raise MatchError(
            f"cannot start {side} team command {team.argv[0]!r}: {exc.strerror or exc}"
        ) from None
    finally:
        out.close()


def _team_tail(log_dir: Path, side: str, lines: int = 2) -> str:
    try:
        text = (log_dir / f"{side}-team.out").read_text(encoding="utf-8", errors="replace")
    except OSError:
        return ""
    kept = [ln.strip() for ln in text.splitlines() if ln.strip()]
    return " | ".join(kept[-lines:])


def _wait_connected(server: LocalServer, team: _Team, side: str, log_dir: Path, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        n = connected_players(server).get(team.name, 0)
        if n >= PLAYERS_PER_TEAM:
            return
        if not server.running():
            raise MatchError(f"rcssserver exited while the {side} team connected: {server.tail_output()}")
        if team.proc is not None and team.proc.poll() is not None and team.proc.returncode != 0:
            raise MatchError(
                f"{side} team {team.name} exited with status {team.proc.returncode} after {n} players "
                f"connected: {_team_tail(log_dir, side)}"
            )
        time.sleep(0.05)
    n = connected_players(server).get(team.name, 0)
    raise MatchError(
        f"{side} team {team.name}: only {n} of {PLAYERS_PER_TEAM} players connected within {timeout:.0f} s"
        + (f": {_team_tail(log_dir, side)}" if _team_tail(log_dir, side) else "")
    )


def _find_log(log_dir: Path, ext: str) -> Path | None:
    files = [p for p in log_dir.glob(f"*{ext}") if not p.name.startswith("incomplete")]
    if not files:
        files = list(log_dir.glob(f"incomplete{ext}"))
    return max(files, key=lambda p: p.stat().st_mtime) if files else None


def run_match(
    cycles: int,
    log_dir: str | Path,
    *,
    synch: bool = True,
    left: str = OUR_START,
    right: str = OUR_START,
    left_name: str = LEFT_NAME,
    right_name: str = RIGHT_NAME,
    binary: str | None = None,
    connect_timeout: float = 120.0,
    timeout: float | None = None,
    server_extra: tuple[str, ...] = (),
    team_exit_grace: float = 8.0,
) -> MatchResult:
    """Play one half of ``cycles`` cycles and return the result; raises MatchError with a one-line reason."""
    from team.config import TEAM_NAME_RE

    for name in (left_name, right_name):
        if not TEAM_NAME_RE.match(name):
            raise MatchError(f"team name {name!r} is not 1-15 characters of [A-Za-z0-9_+-]")
    binary = binary or find_rcssserver()
    if binary is None:
        raise MatchError("no rcssserver found: put it on PATH or set $RCSSSERVER")
    if left_name == right_name:
        raise MatchError(f"both teams are called {left_name!r}; give them different names")
    log_dir = Path(log_dir).resolve()
    log_dir.mkdir(parents=True, exist_ok=True)
    workdir = tempfile.mkdtemp(prefix="dfc-match-")
    port = free_udp_port_block(3)
    server = LocalServer(
        binary, server_args(
            port,
            str(log_dir),
            cycles=cycles,
            synch=synch,
            # the referee must not kick off before both teams had their connect timeout (50 ms cycles)
            connect_wait=int(2 * connect_timeout / 0.05) + 100,
            extra=server_extra,
        ), port, workdir
    )
    server.output_path = str(log_dir / "rcssserver.out")
    mode = "synch" if synch else "realtime"
    values = {
        "python": shlex.quote(sys.executable),
        "host": "127.0.0.1",
        "port": port,
        "coach_port": port + 1,
        "olcoach_port": port + 2,
        "mode": mode,
        "log_dir": shlex.quote(str(log_dir)),
    }
    teams = [
        _Team(left_name, _format_command(left, team=left_name, **values)),
        _Team(right_name, _format_command(right, team=right_name, **values)),
    ]
    env = dict(os.environ, HOME=workdir)
    if timeout is None:
        timeout = cycles * 0.15 + 60.0
    t0 = time.monotonic()
    try:
        with _sigterm_as_exception():
            try:
                server.start()
            except ServerError as exc:
                raise MatchError(str(exc)) from None
            for side, team in zip(("left", "right"), teams, strict=True):
                _start_team(team, log_dir, side, env)
                _wait_connected(server, team, side, log_dir, connect_timeout)
            t1 = time.monotonic()
            status = server.wait(timeout)
            t2 = time.monotonic()
            if status is None:
                raise MatchError(f"the match did not end within {timeout:.0f} s (server still running)")
            # the players notice the silent server by themselves; give them a moment before stopping them
            deadline = time.monotonic() + team_exit_grace
            for team in teams:
                if team.proc is not None:
                    with contextlib.suppress(subprocess.TimeoutExpired):
                        team.proc.wait(timeout=max(0.1, deadline - time.monotonic()))
    finally:
        for team in teams:
            if team.proc is not None:
                stop_process_group(team.proc)
        server.stop()
        shutil.rmtree(workdir, ignore_errors=True)
    rcg = _find_log(log_dir, ".rcg")
    rcl = _find_log(log_dir, ".rcl")
    if rcg is None:
        raise MatchError(f"the server wrote no .rcg into {log_dir}")
    lname, rname, sl, sr = final_score(rcg)
    notes = []
    for side, team in zip(("left", "right"), teams, strict=True):
        if team.proc is not None and team.proc.returncode not in (0, None):
            notes.append(f"{side} team exited with status {team.proc.returncode}")
    return MatchResult(lname, rname, sl, sr, cycles, rcg, rcl, log_dir, t2 - t1, t1 - t0, notes)


def build_parser() -> argparse.ArgumentParser:
    """Command-line interface of ``python -m team.match``."""
    p = argparse.ArgumentParser(prog="python -m team.match", description=__doc__.splitlines()[0])
    p.add_argument(
        "--cycles", type=int, default=3000, help="length of the (single) half in cycles (default 3000)"
    )
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--synch", dest="synch", action="store_true", default=True, help="synch mode (default)")
    mode.add_argument("--realtime", dest="synch", action="store_false", help="real-time mode (100 ms cycles)")
    p.add_argument(
        "--left",
        default=OUR_START,
        help="left team start command; placeholders {host} {port} {team} "
        "{olcoach_port} {coach_port} {mode} {log_dir} {python} (default: ours)",
    )
    p.add_argument("--right", default=OUR_START, help="right team start command (default: ours)")
    p.add_argument("--left-name", default=LEFT_NAME, help=f"left team name (default {LEFT_NAME})")
    p.add_argument("--right-name", default=RIGHT_NAME, help=f"right team name (default {RIGHT_NAME})")
    p.add_argument("--log-dir", required=True, help="directory for the .rcg/.rcl, server and team output")
    p.add_argument(
        "--connect-timeout", type=float, default=120.0, help="seconds for each team to connect 11 players"
    )
    p.add_argument(
        "--timeout", type=float, default=None, help="seconds for the whole match (default 0.15*cycles+60)"
    )
    p.add_argument(
        "--server-arg",
        action="append",
        default=[],
        metavar="server::NAME=VALUE",
        help="extra rcssserver option (repeatable)",
    )
    p.add_argument("--log-level", default="WARNING", help="logging level of the runner")
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the match, print the one-line result; exit status 2 with one line on failure."""
    args = build_parser().parse_args(argv)
    logging.basicConfig(
        level=getattr(logging, str(args.log_level).upper(), logging.WARNING),
        format="%(levelname)s %(name)s: %(message)s",
    )
    if args.cycles <= 0:
        print(f"team.match: --cycles must be positive, got {args.cycles}", file=sys.stderr)
        return 2
    try:
        result = run_match(
            args.cycles,
            args.log_dir,
            synch=args.synch,
            left=args.left,
            right=args.right,
            left_name=args.left_name,
            right_name=args.right_name,
            connect_timeout=args.connect_timeout,
            timeout=args.timeout,
            server_extra=tuple(args.server_arg),
        )
    except MatchError as exc:
        print(f"team.match: {exc}", file=sys.stderr)
        return 2
    except (KeyboardInterrupt, Terminated):
        print("team.match: interrupted; all processes stopped", file=sys.stderr)
        return 130
    print(result.summary())
    for note in result.notes:
        print(f"note: {note}")
    if result.rcl is not None:
        stats = body_command_stats(result.rcl, (result.left, result.right), last_cycle=result.cycles)
        print(
            f"player-cycles without a body command: {stats.missing}/{stats.player_cycles} "
            f"({100 * stats.missing_share:.2f}%)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
