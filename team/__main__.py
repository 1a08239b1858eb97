"""Team launcher: ``python -m team start`` runs the goalie and 10 field players as child processes.

The children import and load their formations in parallel, then connect one after another when the
launcher tells them to (a line on their stdin), so the goalie gets uniform number 1 and player i gets i.
Each child answers with one stdout line: ``ready``, then ``connected SIDE UNUM``. The launcher reports
the first failure in one line (server not running, team full, ...), and stops all children on Ctrl-C,
SIGTERM, or once they have all left because the server went away.

With ``--coach`` (the default) it also starts the online coach (``team.coach``) together with the players:
the coach joins once the goalie is in (the server wants a player first) and substitutes the heterogeneous
types right after the 11th player connected, before the kick-off. A coach failure is reported in one line
and the team plays on without it.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import selectors
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from team.config import ConfigError, load_config

DEFAULT_CONFIG = Path(__file__).resolve().parent.parent / "conf" / "team.yaml"
N_PLAYERS = 11


class LaunchError(RuntimeError):
    """The team could not be started; one-line message."""


@dataclass
class _Child:
    unum_hint: int
    proc: subprocess.Popen
    buf: bytes = b""
    lines: list[str] = field(default_factory=list)
    err_buf: bytes = b""
    err_lines: list[str] = field(default_factory=list)  # stderr lines not yet shown
    stderr_path: Path | None = None

    def stderr_tail(self) -> str:
        """The child's last stderr line (from its .err file or the captured pipe)."""
        lines = self.err_lines
        if self.stderr_path is not None:
            try:
                lines = self.stderr_path.read_text(encoding="utf-8", errors="replace").splitlines()
            except OSError:
                lines = []
        kept = [ln.strip() for ln in lines if ln.strip()]
        return kept[-1] if kept else ""


class _Stop(Exception):
    """SIGTERM/SIGINT arrived while launching or running."""


def player_command(args: argparse.Namespace, unum: int) -> list[str]:
    """argv of one player process (the goalie is unum 1)."""
    cmd = [
        sys.executable, "-m", "team.player",
        "--host", args.host, "--port", str(args.port), "--team", args.team,
        "--unum-hint", str(unum), "--config", str(args.config), "--version", str(args.version),
        "--synch" if args.synch else "--realtime", "--connect-on-stdin", "--log-level", args.log_level,
    ]  # fmt: skip
    if unum == 1:
        cmd.append("--goalie")
    if args.formation_dir:
        cmd += ["--formation-dir", str(args.formation_dir)]
    if args.log_dir:
        cmd += ["--log-dir", str(args.log_dir)]
    if args.belief_dir:
        cmd += ["--belief-dir", str(args.belief_dir)]
    return cmd


def coach_command(args: argparse.Namespace) -> list[str]:
    """argv of the online coach process (``--coach-port`` defaults to the player port + 2)."""
    level = (
        args.log_level if str(args.log_level).upper() == "DEBUG" else ("INFO" if args.log_dir else "WARNING")
    )
    cmd = [
        sys.executable, "-m", "team.coach",
        "--host", args.host, "--port", str(args.coach_port), "--team", args.team,
        "--config", str(args.config), "--version", str(args.version), "--connect-on-stdin",
        "--log-level", level,
    ]  # fmt: skip
    if args.formation_dir:
        cmd += ["--formation-dir", str(args.formation_dir)]
    if args.log_dir:
        cmd += ["--log-dir", str(args.log_dir)]
    return cmd


def _read_lines(sel: selectors.DefaultSelector, timeout: float, forward: bool = False) -> None:
    """Collect complete stdout/stderr lines of children (waits up to ``timeout``).

    stderr lines are kept for error messages; with ``forward`` they are also copied to our stderr.
    """
    for key, _ in sel.select(timeout):
        child, stream = key.data
        try:
            chunk = os.read(key.fd, 4096)
        except OSError:
            chunk = b""
        if not chunk:
            sel.unregister(key.fileobj)
            continue
        if stream == "out":
            child.buf += chunk
            while b"\n" in child.buf:
                line, child.buf = child.buf.split(b"\n", 1)
                child.lines.append(line.decode("utf-8", "replace").strip())
        else:
            child.err_buf += chunk
            while b"\n" in child.err_buf:
                line, child.err_buf = child.err_buf.split(b"\n", 1)
                text = line.decode("utf-8", "replace").rstrip()
                child.err_lines = [*child.err_lines[-20:], text]
                if forward:
                    print(text, file=sys.stderr, flush=True)


def _next_line(child: _Child, prefix: str, sel: selectors.DefaultSelector, timeout: float) -> str:
    """The child's next stdout line starting with ``prefix``; ValueError (its one-line reason) if it exits
    or stays silent for ``timeout`` seconds first."""
    deadline = time.monotonic() + timeout
    while True:
        for i, line in enumerate(child.lines):
            if line.startswith(prefix):
                del child.lines[: i + 1]
                return line
        if child.proc.poll() is not None:
            _read_lines(sel, 0.05)  # flush what it printed before dying
            if any(ln.startswith(prefix) for ln in child.lines):
                continue
            reason = re.sub(r"^(player|coach)( \S+)?: ", "", child.stderr_tail())
            raise ValueError(reason or f"exit status {child.proc.returncode}")
        left = deadline - time.monotonic()
        if left <= 0:
            raise ValueError(f"no '{prefix}' within {timeout:.0f} s")
        _read_lines(sel, min(left, 0.1))


def _wait_line(child: _Child, prefix: str, sel: selectors.DefaultSelector, timeout: float) -> str:
    """A player's next line starting with ``prefix``; LaunchError naming the player otherwise."""
    try:
        return _next_line(child, prefix, sel, timeout)
    except ValueError as exc:
        raise LaunchError(f"player {child.unum_hint}: {exc}") from None


class _CoachFailed(Exception):
    """The coach died or did not answer; the message is its one-line reason."""


def _coach_wait(coach: _Child, prefix: str, sel: selectors.DefaultSelector, timeout: float) -> str:
    """The coach's next stdout line starting with ``prefix``; _CoachFailed if it exits or stalls first."""
    try:
        return _next_line(coach, prefix, sel, timeout)
    except ValueError as exc:
        raise _CoachFailed(str(exc)) from None


def _coach_say(coach: _Child, line: str) -> None:
    """Send one line to the coach's stdin; _CoachFailed if it has gone."""
    try:
        assert coach.proc.stdin is not None
        coach.proc.stdin.write(line.encode() + b"\n")
        coach.proc.stdin.flush()
    except (BrokenPipeError, OSError):
        raise _CoachFailed(f"exited ({coach.stderr_tail() or coach.proc.poll()})") from None


def stop_children(children: list[_Child], grace: float = 3.0) -> None:
    """Ask every child to leave (SIGINT: it sends (bye)), then TERM/KILL what is left."""
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        alive = [c for c in children if c.proc.poll() is None]
        if not alive:
            return
        for c in alive:
            with contextlib.suppress(ProcessLookupError):
                c.proc.send_signal(sig)
        deadline = time.monotonic() + grace
        for c in alive:
            with contextlib.suppress(subprocess.TimeoutExpired):
                c.proc.wait(timeout=max(0.01, deadline - time.monotonic()))


def _spawn(
    cmd: list[str], unum_hint: int, stderr_path: Path | None, sel: selectors.DefaultSelector
) -> _Child:
    """Start one child with piped stdin/stdout (stderr to ``stderr_path`` or a pipe) and watch its output."""
    err = open(stderr_path, "wb") if stderr_path else subprocess.PIPE  # noqa: SIM115
    try:
        proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err)
    finally:
        if stderr_path:
            err.close()  # type: ignore[union-attr]
    child = _Child(unum_hint, proc, stderr_path=stderr_path)
    sel.register(proc.stdout, selectors.EVENT_READ, (child, "out"))  # type: ignore[arg-type]
    if proc.stderr is not None:
        sel.register(proc.stderr, selectors.EVENT_READ, (child, "err"))
    return child


def run_team(args: argparse.Namespace) -> int:
    """Start, connect and supervise the 11 players (and the coach); returns the exit status."""
    log_dir = Path(args.log_dir) if args.log_dir else None
    if log_dir is not None:
        log_dir.mkdir(parents=True, exist_ok=True)
    err_dir = log_dir if log_dir is not None else None
    children: list[_Child] = []
    coach: _Child | None = None
    sel = selectors.DefaultSelector()

    def on_signal(signum: int, frame: object) -> None:
        raise _Stop()

    def coach_failed(exc: _CoachFailed) -> None:
        nonlocal coach
        print(f"{args.team}: coach: {exc} (playing without the coach)", file=sys.stderr, flush=True)
        if coach is not None:
            stop_children([coach])
        coach = None

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGTERM, signal.SIGINT)}
    status = 0
    try:
        for unum in range(1, N_PLAYERS + 1):
            stderr_path = (err_dir / f"{args.team}-{unum}.err") if err_dir else None
            children.append(_spawn(player_command(args, unum), unum, stderr_path, sel))
        if args.coach:
            stderr_path = (err_dir / f"{args.team}-coach.err") if err_dir else None
            coach = _spawn(coach_command(args), 0, stderr_path, sel)
        for child in children:
            _wait_line(child, "ready", sel, args.start_timeout)
        if coach is not None:
            try:
                _coach_wait(coach, "ready", sel, args.start_timeout)
            except _CoachFailed as exc:
                coach_failed(exc)
        side = "?"
        for child in children:
            assert child.proc.stdin is not None
            child.proc.stdin.write(b"go\n")
            child.proc.stdin.flush()
            line = _wait_line(child, "connected", sel, args.connect_timeout)
            parts = line.split()
            side = parts[1] if len(parts) > 1 else side
            if child is children[0] and coach is not None:  # the server takes a coach once a player is in
                try:
                    _coach_say(coach, "connect")
                except _CoachFailed as exc:
                    coach_failed(exc)
        print(
            f"{args.team}: {N_PLAYERS} players connected on side {side} of {args.host}:{args.port}",
            flush=True,
        )
        if coach is not None:
            try:
                _coach_wait(coach, "connected", sel, args.connect_timeout)
                _coach_say(coach, "go")
                line = _coach_wait(coach, "assigned", sel, args.connect_timeout)
                print(f"{args.team}: coach {line}", flush=True)
            except _CoachFailed as exc:
                coach_failed(exc)
        # supervise: the players leave by themselves when the server goes away
        for c in [*children, *([coach] if coach else [])]:  # what they said while connecting (warnings)
            for line in c.err_lines:
                print(line, file=sys.stderr)
        while any(c.proc.poll() is None for c in children):
            _read_lines(sel, 0.5, forward=True)
        _read_lines(sel, 0.05, forward=True)
        failed = [c for c in children if c.proc.returncode not in (0, None)]
        if failed:
            print(f"{args.team}: {len(failed)} players failed, e.g. player {failed[0].unum_hint}: "
                  f"{failed[0].stderr_tail() or failed[0].proc.returncode}", file=sys.stderr)  # fmt: skip
            status = 1
        else:
            print(f"{args.team}: all players left (server gone)", flush=True)
    except LaunchError as exc:
        print(f"team start: {exc}", file=sys.stderr)
        status = 2
    except _Stop:
        print(f"{args.team}: stopping players", file=sys.stderr)
        status = 130
    except BrokenPipeError:
        print("team start: a player died while connecting", file=sys.stderr)
        status = 2
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        stop_children([*children, *([coach] if coach else [])])
        sel.close()
    return status


def build_parser() -> argparse.ArgumentParser:
    """Command-line interface of ``python -m team``."""
    p = argparse.ArgumentParser(prog="python -m team", description="Delaunay FC team tools")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("start", help="start the goalie and 10 players against a running rcssserver")
    s.add_argument("--config", default=str(DEFAULT_CONFIG), help="team config (default conf/team.yaml)")
    s.add_argument("--host", default=None, help="server host (default from the config)")
    s.add_argument("--port", type=int, default=None, help="server player port (default from the config)")
    s.add_argument("--team", default=None, help="team name (default from the config)")
    s.add_argument("--version", type=int, choices=(18, 19), default=None, help="protocol version")
    mode = s.add_mutually_exclusive_group()
    mode.add_argument("--synch", dest="synch", action="store_true", default=None, help="server in synch mode")
    mode.add_argument("--realtime", dest="synch", action="store_false", help="server in real-time mode")
    s.add_argument(
        "--formation-dir", default=None, help="directory of the formation files (overrides the config)"
    )
    s.add_argument("--log-dir", default=None, help="directory for the players' logs (default: stderr)")
    s.add_argument("--belief-dir", default=None, help="directory for the players' belief logs")
    s.add_argument("--log-level", default="WARNING", help="players' logging level (default WARNING)")
    s.add_argument(
        "--start-timeout",
        type=float,
        default=180.0,
        help="seconds for the players to start up (default 180; a loaded machine needs > 60)",
    )
    s.add_argument("--connect-timeout", type=float, default=10.0,
                   help="seconds for the server to answer the launcher's probe and each player to connect")
    s.add_argument("--coach", action=argparse.BooleanOptionalAction, default=True,
                   help="start the online coach that sets the player types (default: on)")  # fmt: skip
    s.add_argument("--coach-port", type=int, default=None,
                   help="server online-coach port, server::olcoach_port (default: --port + 2)")  # fmt: skip
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``python -m team`` / ``delaunay-fc``."""
    args = build_parser().parse_args(argv)
    try:
        cfg = load_config(args.config, formation_dir=args.formation_dir)
    except ConfigError as exc:
        print(f"team start: {exc}", file=sys.stderr)
        return 2
    args.host = args.host or cfg.host
    args.port = args.port or cfg.port
    args.team = args.team or cfg.team
    args.version = args.version or cfg.version
    args.synch = cfg.synch if args.synch is None else args.synch
    args.coach_port = args.coach_port or args.port + 2
    from team.config import TEAM_NAME_RE

    if not TEAM_NAME_RE.match(args.team):
        print(f"team start: --team {args.team!r} is not 1-15 characters of [A-Za-z0-9_+-]", file=sys.stderr)
        return 2
    from team.connection import ServerError, probe

    try:
        probe(args.host, args.port, args.connect_timeout)
    except ServerError as exc:
        print(f"team start: {exc}", file=sys.stderr)
        return 2
    return run_team(args)


if __name__ == "__main__":
    sys.exit(main())
