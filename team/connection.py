"""UDP connection of one player to rcssserver: init handshake, per-client port switch, parameter gathering.

The server answers ``(init ...)`` from a fresh port that belongs to this client; everything after that goes
to and is accepted only from that address. Datagrams from anyone else are counted and dropped.
"""

from __future__ import annotations

import logging
import re
import socket
import time

from team import messages as m
from team.params import ParamError, ParamSet, from_messages
from team.parse import ProtocolError, parse

log = logging.getLogger(__name__)

BUFFER = 65536
TEAM_NAME = re.compile(r"[A-Za-z0-9_+\-]+")
SAY_CHARS = "-0-9a-zA-Z ().+*/?<>_"  # what rcssserver's player parser takes in a say message
SAY = re.compile(r'\(say "[' + SAY_CHARS + r']*"\)')
PARAM_GATHER_SECONDS = 1.0
"""How long connect() waits at most for server_param/player_param/player_type after the init reply."""

HINTS = {
    "no_more_team": "the server already has two other teams",
    "no_more_player_or_goalie_or_illegal_client_version": "team full, second goalie, or protocol refused",
    "illegal_teamname_or_too_long_teamname": "team names are at most 15 characters",
    "conflict_with_fixed_teamname": "the server fixes the team names (server::fixed_teamname_l/r)",
    "cannot_reconnect_while_playon": "reconnect only outside play_on",
    "no_such_team_or_player": "no such team/uniform number to reconnect to",
    "red_carded_player": "a red-carded player cannot reconnect",
    "unknown_command": "the server did not understand the init message",
}


class ServerError(ConnectionError):
    """The server refused us, never answered, or sent something unusable; one-line message."""


PROBE_INTERVAL = 0.5  # s between the probe's datagrams
REFUSED_GRACE = 2.0  # s a refusing port is given (a server just started may not be bound yet)
PROBE = "(probe)"  # no command: rcssserver answers (error unknown_command) and makes no client of it


def probe(host: str, port: int, timeout: float = 5.0) -> None:
    """Return once anything answers a datagram at host:port, else ServerError: the launcher checks this before
    it starts eleven players that would each wait for a server that is not there. A port that keeps refusing
    (ICMP port unreachable) for REFUSED_GRACE is an error at once; a silent one only after `timeout`."""
    where = f"{host}:{port}"
    try:
        ip = socket.gethostbyname(host)
    except OSError as exc:
        raise ServerError(f"cannot resolve rcssserver host {host!r}: {exc.strerror or exc}") from None
    deadline = time.monotonic() + timeout
    refused_since: float | None = None
    datagram = PROBE.encode() + b"\x00"
    # the server answers from a port of its own, which a connected socket would drop: the answer comes to an
    # unconnected one, and a connected twin hears the ICMP "port unreachable" that Linux reports only to
    # connected UDP sockets
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock, \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as scout:
        sock.bind(("127.0.0.1", 0))
        scout.connect((ip, port))
        while (left := deadline - time.monotonic()) > 0:
            try:
                sock.sendto(datagram, (ip, port))
                scout.send(datagram)
            except ConnectionRefusedError:  # the scout's last datagram was refused: nothing listens (yet)
                now = time.monotonic()
                refused_since = now if refused_since is None else refused_since
                if now - refused_since >= min(REFUSED_GRACE, timeout):
                    raise ServerError(f"no rcssserver answering at {where} (port unreachable: nothing "
                                      "listens there)") from None
            except OSError as exc:
                raise ServerError(f"cannot send to rcssserver at {where}: {exc.strerror or exc}") from None
            try:
                sock.settimeout(min(left, PROBE_INTERVAL))
                _, addr = sock.recvfrom(BUFFER)
            except (TimeoutError, ConnectionRefusedError):
                continue
            except OSError as exc:
                raise ServerError(f"no answer from rcssserver at {where}: {exc.strerror or exc}") from None
            if addr[0] == ip:
                return
    raise ServerError(f"no rcssserver answering at {where} (waited {timeout:g} s)")


class Connection:
    """One player's socket. ``connect()`` joins, then ``send``/``recv`` talk to the per-client port.

    After ``connect()``: ``init_reply`` (InitReply/ReconnectReply), ``side``, ``unum``, ``playmode``,
    ``params`` (ParamSet from the parameter messages) and ``pending`` (every datagram received after the
    reply during the handshake, in order, for the caller's normal message handling).
    """

    def __init__(
        self,
        host: str,
        port: int,
        team: str,
        version: int = 19,
        goalie: bool = False,
        timeout: float = 5.0,
    ) -> None:
        if not TEAM_NAME.fullmatch(team):
            raise ValueError(f"team name {team!r}: use only letters, digits, '_', '+', '-'")
        self.host = host
        self.port = port
        self.team = team
        self.version = version
        self.goalie = goalie
        self.timeout = timeout
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
        self.sock.bind(("127.0.0.1", 0))
        self.server_ip: str | None = None  # resolved by connect()/reconnect()
        self.server_addr: tuple[str, int] | None = None  # per-client port, known after the init reply
        self.foreign_datagrams = 0
        self.refused = 0  # ICMP "port unreachable" seen (server gone or never there)
        self.init_reply: m.InitReply | m.ReconnectReply | None = None
        self.side: str | None = None
        self.unum: int | None = None
        self.playmode: str | None = None
        self.params: ParamSet = from_messages(())
        self.pending: list[str] = []
        self._timeout_set: float | None = None

    # -------------------------------------------------------------------------------------------- handshake

    def connect(self) -> m.InitReply:
        """Send ``(init TEAM (version V)[ (goalie)])``; returns the InitReply or raises ServerError."""
        cmd = f"(init {self.team} (version {self.version}){' (goalie)' if self.goalie else ''})"
        reply = self._handshake(cmd)
        if not isinstance(reply, m.InitReply):
            raise ServerError(f"rcssserver at {self.host}:{self.port} answered {cmd} with {reply!r}")
        self.side, self.unum, self.playmode = reply.side, reply.unum, reply.playmode
        return reply

    def reconnect(self, team: str, unum: int) -> m.ReconnectReply:
        """Send ``(reconnect TEAM UNUM)`` to the init port (e.g. after a crash); ServerError if refused."""
        if not TEAM_NAME.fullmatch(team):
            raise ValueError(f"team name {team!r}: use only letters, digits, '_', '+', '-'")
        self.team = team
        reply = self._handshake(f"(reconnect {team} {unum})")
        if not isinstance(reply, m.ReconnectReply):
            raise ServerError(f"rcssserver at {self.host}:{self.port} answered reconnect with {reply!r}")
        self.side, self.unum, self.playmode = reply.side, unum, reply.playmode
        return reply

    def _handshake(self, cmd: str) -> m.InitReply | m.ReconnectReply:
        where = f"{self.host}:{self.port}"
        self.server_addr = None
        self.pending = []
        try:
            self.server_ip = socket.gethostbyname(self.host)
        except OSError as exc:
            raise ServerError(
                f"cannot resolve rcssserver host {self.host!r}: {exc.strerror or exc}"
            ) from None
        refused_before = self.refused
        try:
            self._send_to((self.server_ip, self.port), cmd)
        except OSError as exc:
            raise ServerError(f"cannot send to rcssserver at {where}: {exc.strerror or exc}") from None
        deadline = time.monotonic() + self.timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise ServerError(f"no rcssserver answering at {where} (waited {self.timeout:g} s)")
            got = self._recv_from(left)
            if got is None:
                if self.refused > refused_before:
                    raise ServerError(f"no rcssserver answering at {where} (port unreachable)")
                continue
            data, addr = got
            if addr[0] != self.server_ip:
                self.foreign_datagrams += 1
                continue
            text = _decode(data)
            try:
                msg = parse(text)
            except ProtocolError as exc:
                raise ServerError(f"rcssserver at {where} sent an unreadable reply to {cmd}: {exc}") from None
            if isinstance(msg, m.Error):
                hint = HINTS.get(msg.text)
                extra = f" ({hint})" if hint else ""
                raise ServerError(f"rcssserver at {where} refused {cmd}: {msg.text}{extra}")
            if isinstance(msg, m.Warning):
                log.warning("rcssserver warning during handshake: %s", msg.text)
                continue
            if isinstance(msg, m.InitReply | m.ReconnectReply):
                self.server_addr = addr
                self.init_reply = msg
                log.info("joined via %s: %s (client port %d)", where, text, addr[1])
                self._gather_params()
                return msg
            raise ServerError(f"rcssserver at {where} answered {cmd} with unexpected {text[:60]!r}")

    def _gather_params(self) -> None:
        """Read the parameter burst that follows the reply (kept in ``pending``) and build ``params``."""
        msgs: list[m.Message] = []
        want_types: int | None = None
        have = {"server": False, "player": False}
        types: set[int] = set()
        deadline = time.monotonic() + min(PARAM_GATHER_SECONDS, self.timeout)
        while True:
            done = have["server"] and have["player"] and want_types is not None and len(types) >= want_types
            left = 0.01 if done else deadline - time.monotonic()  # once complete, only drain what is queued
            if left <= 0:
                break
            text = self.recv(left)
            if text is None:
                if done:
                    break
                continue
            self.pending.append(text)
            try:
                msg = parse(text)
            except ProtocolError as exc:
                log.warning("unparsable datagram during the handshake: %s", exc)
                continue
            if isinstance(msg, m.ServerParamMsg):
                have["server"] = True
            elif isinstance(msg, m.PlayerParamMsg):
                have["player"] = True
                n = msg.params.get("player_types")
                want_types = n if isinstance(n, int) else 1
            elif isinstance(msg, m.PlayerTypeMsg):
                types.add(msg.id)
            elif isinstance(msg, m.SenseBody | m.See):
                break  # the game has moved on: parameters (if any) are complete
            else:
                continue
            msgs.append(msg)
        if not (have["server"] and have["player"]) or (want_types is not None and len(types) < want_types):
            log.warning(
                "parameters incomplete after the handshake (server_param %s, player_param %s, %d types)",
                have["server"], have["player"], len(types),
            )  # fmt: skip
        try:
            self.params = from_messages(msgs)
        except ParamError as exc:
            raise ServerError(
                f"rcssserver at {self.host}:{self.port} sent unusable parameters: {exc}"
            ) from None

    # -------------------------------------------------------------------------------------------- traffic

    def send(self, *commands: str) -> None:
        """Send commands in one datagram, concatenated and NUL-terminated (``(turn 40)(turn_neck -20)``).

        rcssserver reads a datagram as a C string, so a NUL between commands would hide the later ones.
        """
        if self.server_addr is None:
            raise ServerError("not connected: call connect() first")
        for c in commands:
            if c.startswith("(say ") and not SAY.fullmatch(c):
                raise ValueError(f"{c!r}: say takes a quoted message of [{SAY_CHARS}] (unquoted, the server "
                                 "reads it to the end of the datagram and drops every command after it)")
        self._send_to(self.server_addr, "".join(commands))

    def recv(self, timeout: float | None = None) -> str | None:
        """Next datagram from the server (text without the trailing NUL), or None after ``timeout`` seconds.

        ``timeout`` None = the connection's timeout; 0 = only what is already queued.
        """
        deadline = time.monotonic() + (self.timeout if timeout is None else timeout)
        while True:
            got = self._recv_from(max(0.0, deadline - time.monotonic()))
            if got is None:
                return None
            data, addr = got
            if addr == self.server_addr:
                return _decode(data)
            self.foreign_datagrams += 1
            log.debug("ignored a datagram from %s:%d", addr[0], addr[1])
            if time.monotonic() >= deadline:
                return None

    def bye(self) -> None:
        """Leave the game (``(bye)``, no reply). Harmless when not connected or the server is gone."""
        if self.server_addr is not None:
            try:
                self._send_to(self.server_addr, "(bye)")
            except OSError as exc:
                log.debug("bye not sent: %s", exc)
            self.server_addr = None

    def close(self) -> None:
        """Close the socket (does not say bye)."""
        self.sock.close()

    def __enter__(self) -> Connection:
        return self

    def __exit__(self, *exc: object) -> None:
        self.bye()
        self.close()

    # -------------------------------------------------------------------------------------------- socket

    def _send_to(self, addr: tuple[str, int], text: str) -> None:
        data = text.encode("utf-8") + b"\x00"
        if len(data) > 8192:
            raise ValueError(f"command datagram of {len(data)} bytes exceeds rcssserver's 8192")
        try:
            self.sock.sendto(data, addr)
        except ConnectionRefusedError:  # an earlier datagram bounced (ICMP); retry once
            self.refused += 1
            self.sock.sendto(data, addr)

    def _recv_from(self, timeout: float) -> tuple[bytes, tuple[str, int]] | None:
        if timeout != self._timeout_set:
            self.sock.settimeout(timeout if timeout > 0 else 0.0)
            self._timeout_set = timeout
        try:
            data, addr = self.sock.recvfrom(BUFFER)
        except (TimeoutError, BlockingIOError):
            return None
        except ConnectionRefusedError:  # ICMP port unreachable for something we sent
            self.refused += 1
            return None
        return data, addr


def _decode(data: bytes) -> str:
    return data.rstrip(b"\x00").decode("utf-8", "replace")
