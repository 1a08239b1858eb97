"""Online coach: gives every player the heterogeneous type its role wants, before the first kick-off.

``python -m team.coach --host H --port OLCOACH_PORT --team T --config conf/team.yaml`` joins as the team's
online coach (``(init T (version V))`` -> ``(init l ok)``; the team must already have a player, else the
coach retries for ``--wait`` seconds), reads the player types, asks the server for the time
(``(check_ball)``) and, while it is still 0, sends one ``(change_player_type UNUM TYPE)`` per player
(:func:`team.hetero.assign_types` on the roles of the ``normal`` formation, ordered by
:func:`team.hetero.plan_changes`). Then it stays connected quietly (eye off, so synch mode never waits for
it) until ``time_over``, until the server goes away, or until SIGINT/SIGTERM (then it says ``(bye)``).

Under the launcher (``--connect-on-stdin``) it prints ``ready``, connects after a ``connect`` line,
prints ``connected SIDE``, substitutes after a ``go`` line and prints ``assigned UNUM:TYPE ...``.
"""

from __future__ import annotations

import argparse
import logging
import re
import selectors
import socket
import sys
import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from formations.model import Role
from team import messages as m
from team.hetero import (
    assign_types,
    plan_changes,
    role_criterion,
    speed_score,
    stamina_score,
    substitute_types,
)
from team.params import ParamError, ParamSet, PlayerType, ServerParams, from_messages
from team.parse import ProtocolError, parse
from team.process import setup_logging, stop_on_signals

log = logging.getLogger(__name__)

BUFFER = 65536
PARAM_GATHER_SECONDS = 1.0
REPLY_SECONDS = 2.0
"""How long to wait for the server's answers to a burst of commands (one server cycle is enough)."""
KEEPALIVE_SECONDS = 5.0
"""After this much silence the coach sends ``(check_ball)``; two unanswered in a row = server gone."""
_CHECK_BALL = re.compile(r"^\(ok check_ball (-?\d+) ")
_TEAM = re.compile(r"[A-Za-z0-9_+\-]{1,15}")


class CoachError(RuntimeError):
    """The coach could not join or talk to the server; one-line message."""


class ServerGone(CoachError):
    """The server stopped answering (port unreachable or silent)."""


# ------------------------------------------------------------------------------------------------ pure core


@dataclass
class Reply:
    """The server's answer to one command: ``ok`` or the warning/error text."""

    command: str
    ok: bool
    text: str


@dataclass
class CoachState:
    """What the coach knows from the server's messages: player types, game time, replies, the end."""

    types: dict[int, int] = field(default_factory=dict)  # unum -> type (only players the server changed)
    time: int | None = None  # last game time seen (check_ball reply or hear)
    kicked_off: bool = False  # a kick-off (or later play mode) was heard
    over: bool = False  # time_over heard
    mode: str | None = None  # the last referee message heard (a play mode or an event such as goal_l_1)
    awaiting: list[str] = field(default_factory=list)  # commands sent, FIFO, whose reply is due
    replies: list[Reply] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)  # (error ...)/(warning ...) not matched to a command

    def sent(self, command: str) -> None:
        """Remember a command whose reply is due (every coach command gets exactly one, in order)."""
        self.awaiting.append(command)

    def _answer(self, ok: bool, text: str) -> None:
        if self.awaiting:
            self.replies.append(Reply(self.awaiting.pop(0), ok, text))
        elif not ok:
            self.errors.append(text)

    def handle(self, text: str) -> None:
        """Update the state from one server datagram (unknown kinds such as see_global are ignored)."""
        text = text.rstrip("\x00 \t\r\n")
        if text.startswith("(see_global "):
            return
        hit = _CHECK_BALL.match(text)
        if hit:
            self.time = int(hit.group(1))
            if self.time > 0:
                self.kicked_off = True
            if self.awaiting and self.awaiting[0] == "(check_ball)":  # a late keepalive's answer is no reply
                self._answer(True, text)
            return
        try:
            msg = parse(text)
        except ProtocolError as exc:
            log.debug("ignored server message: %s", exc)
            return
        if isinstance(msg, m.ChangePlayerType):
            if msg.type is not None:
                self.types[msg.unum] = msg.type
        elif isinstance(msg, m.Ok):
            if msg.what == "change_player_type" and len(msg.args) == 2:
                self.types[int(msg.args[0])] = int(msg.args[1])
            self._answer(True, text)
        elif isinstance(msg, m.Warning | m.Error):
            kind = "warning" if isinstance(msg, m.Warning) else "error"
            self._answer(False, f"({kind} {msg.text})")
        elif isinstance(msg, m.Hear) and msg.sender == "referee" and msg.message:
            self.time = msg.time
            mode = msg.message
            self.mode = mode
            if mode == "time_over":
                self.over = True
            if mode.startswith("kick_off") or msg.time > 0:
                self.kicked_off = True


_NO_SUB_PREFIXES = ("play_on", "penalty", "time_", "half_time", "before_kick_off")


def sub_window(server: ServerParams, before_end: int) -> tuple[int, int] | None:
    """The game times [start, end) in which tired players are substituted: the last ``before_end`` cycles of
    normal time (extra halves and penalties excluded: the server refuses substitutions there). None when the
    halves are unlimited or ``before_end`` is 0."""
    half = server.half_time_cycles
    end = half * server.nr_normal_halfs
    if before_end <= 0 or half <= 0 or end <= 0:
        return None
    return (max(1, end - before_end), end)


def tired_plan(time_now: int | None, mode: str | None, window: tuple[int, int] | None, unums: Sequence[int],
               done: set[int], subs_left: int) -> list[int]:
    """The players whose tired-player substitution is due now: the next configured ones not yet substituted,
    up to ``subs_left``, when the game is stopped (the server refuses substitutions in play_on) inside the
    window."""
    if window is None or time_now is None or mode is None or subs_left <= 0:
        return []
    if not window[0] <= time_now < window[1] or mode.startswith(_NO_SUB_PREFIXES):
        return []
    return [u for u in unums if u not in done][:subs_left]


def assignment_table(target: Mapping[int, int], params: ParamSet, roles: Sequence[Role]) -> list[str]:
    """Human-readable lines ``unum role -> type (speed, stamina)`` for the log."""
    by_unum = {r.unum: r for r in roles}
    lines = []
    for u, t in sorted(target.items()):
        r = by_unum.get(u)
        pt = params.types.get(t)
        what = "?" if r is None else f"{r.name} {r.type}/{r.side} {role_criterion(r)}"
        if pt is None:
            lines.append(f"{u:2d} {what} -> type {t}")
        else:
            lines.append(
                f"{u:2d} {what} -> type {t} (real_speed_max {pt.real_speed_max:.4f}, "
                f"stamina score {stamina_score(pt):.2f}, speed score {speed_score(pt):.4f})"
            )
    return lines


# ------------------------------------------------------------------------------------------------ I/O shell


class CoachLink:
    """The online coach's UDP socket: ``connect()`` joins; then ``send``/``poll`` talk to its own port.

    After the init reply the socket is connected to the coach's server port, so datagrams from anyone else
    are dropped by the kernel and a vanished server shows up as "port unreachable" (ServerGone).
    """

    def __init__(self, host: str, port: int, team: str, version: int = 19, timeout: float = 2.0) -> None:
        if not _TEAM.fullmatch(team):
            raise CoachError(f"team name {team!r} is not 1-15 characters of [A-Za-z0-9_+-]")
        self.host, self.port, self.team, self.version, self.timeout = host, port, team, version, timeout
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
        self.side: str | None = None
        self.params: ParamSet = from_messages(())
        self.state = CoachState()
        self.connected = False

    # ---------------------------------------------------------------------------------------- handshake

    def connect(self, wait_team: float = 5.0) -> str:
        """Join as online coach; retry while the server says ``no_such_team`` for ``wait_team`` seconds."""
        where = f"{self.host}:{self.port}"
        try:
            ip = socket.gethostbyname(self.host)
        except OSError as exc:
            raise CoachError(f"cannot resolve rcssserver host {self.host!r}: {exc.strerror or exc}") from None
        self.sock.bind(("127.0.0.1" if ip.startswith("127.") else "", 0))
        cmd = f"(init {self.team} (version {self.version}))"
        give_up = time.monotonic() + wait_team
        while True:
            self._sendto(cmd, (ip, self.port))
            reply = self._wait_init_reply(ip, where)
            if reply is None:
                raise CoachError(
                    f"no rcssserver online-coach port answering at {where} (waited {self.timeout:g} s)"
                )
            text, addr = reply
            if text.startswith("(init ") and text.endswith(" ok)"):
                self.side = text.split()[1]
                self.sock.connect(addr)
                self.connected = True
                log.info("joined as online coach of %s on side %s via %s (coach port %d)",
                         self.team, self.side, where, addr[1])  # fmt: skip
                self._gather_params()
                return self.side
            if text == "(error no_such_team)" and time.monotonic() < give_up:
                time.sleep(0.2)
                continue
            if text == "(error no_such_team)":
                raise CoachError(
                    f"team {self.team} has no player on the server at {where} (waited {wait_team:g} s)"
                )
            hint = " (another online coach of this team is connected)" if "already_have_coach" in text else ""
            raise CoachError(f"rcssserver at {where} refused {cmd}: {text}{hint}")

    def _wait_init_reply(self, ip: str, where: str) -> tuple[str, tuple[str, int]] | None:
        deadline = time.monotonic() + self.timeout
        while (left := deadline - time.monotonic()) > 0:
            self.sock.settimeout(left)
            try:
                data, addr = self.sock.recvfrom(BUFFER)
            except (TimeoutError, BlockingIOError):
                return None
            except ConnectionRefusedError:
                raise CoachError(f"no rcssserver online-coach port answering at {where}") from None
            if addr[0] == ip:
                return _decode(data), addr
        return None

    def _gather_params(self) -> None:
        """Read server_param, player_param, the player types and the teammates' current types."""
        msgs: list[m.Message] = []
        want: int | None = None
        seen: set[int] = set()
        deadline = time.monotonic() + PARAM_GATHER_SECONDS
        while time.monotonic() < deadline:
            done = want is not None and len(seen) >= want
            text = self.recv(0.02 if done else deadline - time.monotonic())
            if text is None:
                if done:
                    break
                continue
            if text.startswith(("(server_param ", "(player_param ", "(player_type ")):
                try:
                    msg = parse(text)
                except ProtocolError as exc:
                    raise CoachError(f"rcssserver sent an unreadable parameter message: {exc}") from None
                msgs.append(msg)
                if isinstance(msg, m.PlayerParamMsg):
                    n = msg.params.get("player_types")
                    want = n if isinstance(n, int) else 1
                elif isinstance(msg, m.PlayerTypeMsg):
                    seen.add(msg.id)
            else:
                self.state.handle(text)
        if want is None or len(seen) < want:
            raise CoachError(
                f"rcssserver at {self.host}:{self.port} sent incomplete parameters "
                f"({len(seen)} of {want if want is not None else '?'} player types)"
            )
        try:
            self.params = from_messages(msgs)
        except ParamError as exc:
            raise CoachError(f"rcssserver sent unusable parameters: {exc}") from None

    # ---------------------------------------------------------------------------------------- traffic

    def send(self, command: str) -> None:
        """Send one command (the online coach reads one command per datagram) and expect its reply."""
        self.state.sent(command)
        self._sendto(command, None)

    def _sendto(self, text: str, addr: tuple[str, int] | None) -> None:
        data = text.encode("utf-8") + b"\x00"
        try:
            if addr is None:
                self.sock.send(data)
            else:
                self.sock.sendto(data, addr)
        except ConnectionRefusedError:
            raise ServerGone("rcssserver went away (port unreachable)") from None

    def recv(self, timeout: float) -> str | None:
        """Next datagram (without its NUL), or None after ``timeout``; ServerGone on port unreachable."""
        self.sock.settimeout(max(timeout, 0.0) or 0.0)
        try:
            data = self.sock.recv(BUFFER)
        except (TimeoutError, BlockingIOError):
            return None
        except ConnectionRefusedError:
            raise ServerGone("rcssserver went away (port unreachable)") from None
        return _decode(data)

    def pump(self, timeout: float) -> bool:
        """Handle every datagram arriving within ``timeout`` s (0 = what is queued); True if any came."""
        deadline = time.monotonic() + timeout
        got = False
        while (text := self.recv(max(0.0, deadline - time.monotonic()))) is not None:
            got = True
            self.state.handle(text)
        return got

    def pump_batch(self, timeout: float) -> bool:
        """Wait up to ``timeout`` s for a datagram, handle it and all that is queued; True if one came."""
        text = self.recv(timeout)
        if text is None:
            return False
        self.state.handle(text)
        self.pump(0.0)
        return True

    def wait_replies(self, timeout: float = REPLY_SECONDS) -> None:
        """Handle datagrams until every command sent has its reply (CoachError after ``timeout``)."""
        deadline = time.monotonic() + timeout
        while self.state.awaiting:
            left = deadline - time.monotonic()
            if left <= 0:
                raise CoachError(f"no reply from rcssserver to {self.state.awaiting[0]} within {timeout:g} s")
            text = self.recv(left)
            if text is not None:
                self.state.handle(text)

    def game_time(self) -> int:
        """The server's current time, asked with ``(check_ball)``."""
        self.state.time = None
        self.send("(check_ball)")
        self.wait_replies()
        return self.state.time if self.state.time is not None else 0

    def bye(self) -> None:
        """Leave (``(bye)``, no reply); harmless when the server is gone."""
        if self.connected:
            try:
                self.sock.send(b"(bye)\x00")
            except OSError as exc:
                log.debug("bye not sent: %s", exc)
            self.connected = False

    def close(self) -> None:
        """Close the socket (does not say bye)."""
        self.sock.close()


def _decode(data: bytes) -> str:
    return data.rstrip(b"\x00").decode("utf-8", "replace")


# ------------------------------------------------------------------------------------------------ coach logic


def substitute(link: CoachLink, target: Mapping[int, int], wait_players: float = 0.0) -> dict[int, int]:
    """Send the plan's change_player_type commands (all at once), collect the replies, retry the refused ones.

    Players not connected yet (``no_such_player``) are retried every 0.3 s for ``wait_players`` seconds,
    but never once a kick-off was heard. Returns the types the server confirmed, unum -> type.
    """
    player = link.params.player
    n_types = max(link.params.types) + 1
    deadline = time.monotonic() + wait_players
    rounds = 0
    while True:
        current: dict[int, int | None] = {u: link.state.types.get(u) for u in target}
        plan = plan_changes(
            current,
            target,
            n_types,
            pt_max=player.pt_max,
            allow_mult_default_type=player.allow_mult_default_type,
        )
        if not plan:
            break
        if link.state.kicked_off:
            log.warning(
                "kick-off heard: %d substitutions not made (they would count against subs_max)", len(plan)
            )
            break
        rounds += 1
        first = len(link.state.replies)
        for u, t in plan:
            link.send(f"(change_player_type {u} {t})")
        link.wait_replies()
        refused = [r for r in link.state.replies[first:] if not r.ok]
        for r in refused:
            log.debug("refused: %s -> %s", r.command, r.text)
        missing = [r for r in refused if "no_such_player" in r.text]
        if not refused:
            continue  # the next round finds nothing left to do
        if missing and time.monotonic() < deadline:
            time.sleep(0.3)
            link.pump(0.0)
            continue
        if rounds >= 3 or missing:
            log.warning(
                "%d substitutions refused, e.g. %s %s", len(refused), refused[0].command, refused[0].text
            )
            break
    return {u: link.state.types[u] for u in target if link.state.types.get(u) == target[u]}


def run_coach(args: argparse.Namespace, on_stdin: Callable[[], str] | None = None) -> int:
    """Connect, assign and substitute, then idle until the game ends; returns the exit status."""
    import formations
    from team.__main__ import DEFAULT_CONFIG
    from team.config import load_config

    cfg = load_config(args.config or DEFAULT_CONFIG, formation_dir=args.formation_dir)
    team = args.team or cfg.team
    host = args.host or cfg.host
    port = args.port or (cfg.port + 2)
    version = args.version or cfg.version
    roles = list(formations.load(str(cfg.formation_path("normal"))).roles)
    if on_stdin is not None:
        print("ready", flush=True)
        if not on_stdin():
            return 0
    link = CoachLink(host, port, team, version=version)
    try:
        side = link.connect(wait_team=args.wait)
        print(f"connected {side}", flush=True)
        now = link.game_time()
        player = link.params.player
        target = assign_types(
            link.params.types,
            roles,
            pt_max=player.pt_max,
            allow_mult_default_type=player.allow_mult_default_type,
        )
        for line in assignment_table(target, link.params, roles):
            log.info("plan: %s", line)
        if on_stdin is not None and not on_stdin():
            return 0
        link.pump(0.0)
        if now > 0 or link.state.kicked_off:
            log.warning("the game is already running (time %d): no substitutions", now)
            print("assigned none (game already running)", flush=True)
        else:
            t0 = time.monotonic()
            done = substitute(link, target, wait_players=0.0 if on_stdin is not None else args.wait)
            log.info("substitutions answered after %.1f ms", (time.monotonic() - t0) * 1000.0)
            missing = sorted(set(target) - set(done))
            summary = " ".join(f"{u}:{t}" for u, t in sorted(done.items()))
            extra = f" (not assigned: {' '.join(str(u) for u in missing)})" if missing else ""
            print(f"assigned {summary}{extra}", flush=True)
            log.info("assigned %s%s", summary, extra)
        window = sub_window(link.params.server, cfg.sub_before_end)
        subs = None
        if window is not None and cfg.sub_unums:
            subs = TiredSubs(cfg.sub_unums, window, player.subs_max, link.params.types,
                             {r.unum: r for r in roles}, pt_max=player.pt_max,
                             allow_mult_default_type=player.allow_mult_default_type)
        if subs is not None:
            log.info("tired players %s are substituted at the first stoppage in cycles %d..%d",
                     list(cfg.sub_unums), window[0], window[1] - 1)  # fmt: skip
        idle(link, subs=subs)
        log.info("time_over: leaving")
        return 0
    except ServerGone as exc:
        log.info("%s", exc)
        return 0
    finally:
        link.bye()
        link.close()


def idle(link: CoachLink, keepalive: float = KEEPALIVE_SECONDS, subs: TiredSubs | None = None) -> None:
    """Stay connected until time_over (substituting tired players when ``subs`` says so, as soon as the
    stoppage is heard: a set play can be over within a few synch-mode cycles); ServerGone once the server
    stops answering."""
    unanswered = 0
    while not link.state.over:
        if link.pump_batch(keepalive):
            unanswered = 0
            link.state.awaiting.clear()
            if subs is not None:
                subs.make(link)
            continue
        if unanswered >= 2:
            raise ServerGone(f"rcssserver silent for {keepalive * 2:g} s")
        unanswered += 1
        link.send("(check_ball)")


@dataclass
class TiredSubs:
    """The in-game substitutions of tired players (team.yaml ``substitutions``): who, when, what is done.

    A substitute gets a type not used yet (rcssserver: each type at most pt_max times a match, the kick-off's
    types included), chosen for his role by team.hetero.substitute_types."""

    unums: tuple[int, ...]
    window: tuple[int, int] | None
    subs_max: int
    player_types: Mapping[int, PlayerType]
    roles: Mapping[int, Role]
    pt_max: int = 1
    allow_mult_default_type: bool = False
    done: set[int] = field(default_factory=set)
    used: Counter[int] = field(default_factory=Counter)  # type -> uses: the field's types at the first look,
    seeded: bool = False  # ... (once seeded) plus the substitutes'
    refused: int = 0  # refusals other than "in play_on" (no_subs_left, a type rule): give up after a few
    tried: tuple[int | None, str | None] | None = None  # (time, referee message) of the last attempt

    def plan(self, state: CoachState) -> list[tuple[int, int]]:
        """The changes (unum, type) due in the coach's current state: one attempt per referee message (the
        players' says heard in between must not resend them)."""
        if self.refused >= 3 or self.tried == (state.time, state.mode):
            return []
        left = self.subs_max - len(self.done)
        due = tired_plan(state.time, state.mode, self.window, self.unums, self.done, left)
        if not due:
            return []
        if not self.seeded:
            self.used.update(state.types.values())
            self.seeded = True
        roles = [self.roles[u] for u in due if u in self.roles]
        types = substitute_types(self.player_types, roles, self.used, pt_max=self.pt_max,
                                 allow_mult_default_type=self.allow_mult_default_type)
        return [(u, types[u]) for u in due if u in types]

    def make(self, link: CoachLink) -> None:
        """Send the changes due now (none: nothing) and read the replies: a refusal in play_on leaves the
        player for the next stoppage."""
        plan = self.plan(link.state)
        if not plan:
            return
        first = len(link.state.replies)
        self.tried = (link.state.time, link.state.mode)
        for u, t in plan:
            link.send(f"(change_player_type {u} {t})")
        try:
            link.wait_replies()
        except CoachError as exc:  # the server is busy or going: try again at the next stoppage
            log.warning("time %s: %s", link.state.time, exc)
            link.state.awaiting.clear()
            return
        for (u, t), r in zip(plan, link.state.replies[first:], strict=False):
            if r.ok:
                self.done.add(u)
                self.used[t] += 1
                log.info("time %s: tired player %d substituted (type %d)", link.state.time, u, t)
            elif "playon" not in r.text:
                self.refused += 1
                log.warning("time %s: substitution of %d refused: %s", link.state.time, u, r.text)


# ------------------------------------------------------------------------------------------------ CLI


def build_parser() -> argparse.ArgumentParser:
    """Command-line interface of ``python -m team.coach``."""
    p = argparse.ArgumentParser(prog="python -m team.coach", description="Delaunay FC online coach")
    p.add_argument("--config", default=None, help="team config (default conf/team.yaml)")
    p.add_argument("--host", default=None, help="server host (default from the config)")
    p.add_argument(
        "--port",
        type=int,
        default=None,
        help="server online-coach port, server::olcoach_port (default: config port + 2)",
    )
    p.add_argument("--team", default=None, help="team name (default from the config)")
    p.add_argument("--version", type=int, default=None, help="coach protocol version (default: config)")
    p.add_argument("--formation-dir", default=None, help="directory of the formation files (roles)")
    p.add_argument("--wait", type=float, default=5.0,
                   help="seconds to wait for the team (and, standalone, its players) to connect")  # fmt: skip
    p.add_argument("--log-dir", default=None, help="log into DIR/TEAM-coach.log instead of stderr")
    p.add_argument("--log-level", default="INFO", help="DEBUG, INFO (default), WARNING, ERROR")
    p.add_argument(
        "--connect-on-stdin",
        action="store_true",
        help="print 'ready', connect after a line on stdin, substitute after the next",
    )
    return p


def _stdin_line() -> str:
    """Next line from the launcher; '' once it has gone away."""
    sel = selectors.DefaultSelector()
    sel.register(sys.stdin, selectors.EVENT_READ)
    try:
        sel.select()
        return sys.stdin.readline()
    finally:
        sel.close()


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``python -m team.coach``: exit 0 after a game, 2 with one line on stderr on failure."""
    args = build_parser().parse_args(argv)
    from team.config import ConfigError, load_config

    try:
        cfg = load_config(args.config or _default_config(), formation_dir=args.formation_dir)
        team = args.team or cfg.team
        setup_logging(args.log_level, args.log_dir, f"{team}-coach")
        stop_on_signals()
        return run_coach(args, _stdin_line if args.connect_on_stdin else None)
    except (CoachError, ConfigError, ValueError, OSError) as exc:
        text = str(exc) if not isinstance(exc, OSError) else (exc.strerror or str(exc))
        if args.log_dir:
            log.error("%s", text)
        print(f"coach: {text}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        log.info("interrupted: leaving")
        return 0


def _default_config() -> Path:
    from team.__main__ import DEFAULT_CONFIG

    return DEFAULT_CONFIG


if __name__ == "__main__":
    sys.exit(main())
