"""Connection against an in-process fake rcssserver (threads, loopback UDP) and, if installed, a real one."""

from __future__ import annotations

import re
import socket
import threading
import time
from pathlib import Path

import pytest

from team import messages as m
from team.connection import PROBE, PROBE_INTERVAL, REFUSED_GRACE, Connection, ServerError, probe
from team.parse import parse
from team.server import LocalServer, free_udp_port_block

PARAMS = [
    "(server_param (ball_size 0.09)(half_time 300)(max_dash_power 100)(port 6000)(zzz_new_param 7))",
    "(player_param (player_types 2)(pt_max 1)(subs_max 3))",
    "(player_type (id 0)(player_speed_max 1.05)(player_decay 0.4)(dash_power_rate 0.006)(effort_max 1))",
    "(player_type (id 1)(player_speed_max 1.05)(player_decay 0.5)(dash_power_rate 0.005)(effort_max 0.9))",
    "(ok synch_see)",
]
SENSE = (
    "(sense_body 0 (view_mode high normal) (stamina 8000 1) (speed 0 0) (head_angle 0) (kick 0)"
    " (dash 0) (turn 0) (say 0) (turn_neck 0))"
)


class FakeServer:
    """Answers one init/reconnect on its init port from a fresh per-client port, then records traffic."""

    def __init__(
        self, reply: str | None = "(init l 1 before_kick_off)", burst: list[str] | None = None
    ) -> None:
        self.reply = reply
        self.burst = PARAMS if burst is None else burst
        self.init_sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.init_sock.bind(("127.0.0.1", 0))
        self.port = self.init_sock.getsockname()[1]
        self.client_sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.client_sock.bind(("127.0.0.1", 0))
        self.client_port = self.client_sock.getsockname()[1]
        self.init_datagrams: list[bytes] = []
        self.received: list[bytes] = []
        self.client_addr: tuple[str, int] | None = None
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        self.init_sock.settimeout(5)
        try:
            data, addr = self.init_sock.recvfrom(65536)
        except TimeoutError:
            return
        self.init_datagrams.append(data)
        self.client_addr = addr
        if self.reply is None:
            return  # a server that never answers
        out = self.client_sock if self.reply.startswith(("(init", "(reconnect")) else self.init_sock
        out.sendto(self.reply.encode() + b"\x00", addr)
        if out is self.client_sock:
            for text in self.burst:
                self.client_sock.sendto(text.encode() + b"\x00", addr)
        self.client_sock.settimeout(0.05)
        while not self.stop.is_set():
            try:
                self.received.append(self.client_sock.recvfrom(65536)[0])
            except TimeoutError:
                continue

    def to_client(self, text: str, sock: socket.socket | None = None) -> None:
        assert self.client_addr is not None
        (sock or self.client_sock).sendto(text.encode() + b"\x00", self.client_addr)

    def wait_received(self, n: int, timeout: float = 2.0) -> list[bytes]:
        deadline = time.monotonic() + timeout
        while len(self.received) < n and time.monotonic() < deadline:
            time.sleep(0.005)
        return self.received

    def close(self) -> None:
        self.stop.set()
        self.thread.join(2)
        self.init_sock.close()
        self.client_sock.close()


@pytest.fixture
def fake():
    servers: list[FakeServer] = []

    def make(*args, **kwargs) -> FakeServer:
        servers.append(FakeServer(*args, **kwargs))
        return servers[-1]

    yield make
    for s in servers:
        s.close()


def test_handshake_switches_to_the_client_port_and_gathers_params(fake):
    srv = fake()
    conn = Connection("127.0.0.1", srv.port, "PyTeam", timeout=2)
    try:
        reply = conn.connect()
        assert reply == m.InitReply("l", 1, "before_kick_off")
        assert (conn.side, conn.unum, conn.playmode) == ("l", 1, "before_kick_off")
        assert srv.init_datagrams == [b"(init PyTeam (version 19))\x00"]
        assert conn.server_addr == ("127.0.0.1", srv.client_port) and srv.client_port != srv.port
        assert conn.pending == PARAMS  # everything after the reply, in order, NUL stripped
        assert conn.params.server.ball_size == 0.09 and conn.params.server.extra == {"zzz_new_param": 7}
        assert conn.params.player.player_types == 2
        assert sorted(conn.params.types) == [0, 1]
        t1 = conn.params.types[1]
        assert t1.player_decay == 0.5 and t1.kickable_area == pytest.approx(0.3 + 0.09 + 0.7)
        assert t1.real_speed_max == pytest.approx(min(1.05, 100 * 0.005 * 0.9 / 0.5))
        conn.send("(turn 40)", "(turn_neck -20)")
        assert srv.wait_received(1)[0] == b"(turn 40)(turn_neck -20)\x00"
        conn.bye()
        assert srv.wait_received(2)[1] == b"(bye)\x00"
    finally:
        conn.close()


def test_goalie_and_version_in_init(fake):
    srv = fake(reply="(init r 2 before_kick_off)")
    with Connection("127.0.0.1", srv.port, "Opp_2", version=18, goalie=True, timeout=2) as conn:
        assert conn.connect() == m.InitReply("r", 2, "before_kick_off")
    assert srv.init_datagrams == [b"(init Opp_2 (version 18) (goalie))\x00"]


def test_foreign_datagrams_are_counted_and_ignored(fake):
    srv = fake()
    intruder = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    intruder.bind(("127.0.0.1", 0))
    try:
        with Connection("127.0.0.1", srv.port, "PyTeam", timeout=2) as conn:
            conn.connect()
            srv.to_client("(see 1 ((b) 1 2))", sock=intruder)  # another process
            srv.to_client("(see 2 ((b) 1 2))", sock=srv.init_sock)  # the server's init port: not ours either
            srv.to_client(SENSE)
            text = conn.recv(2)
            assert text == SENSE
            assert isinstance(parse(text), m.SenseBody)
            assert conn.foreign_datagrams == 2
            assert conn.recv(0.05) is None  # nothing else queued from the server
    finally:
        intruder.close()


ERRORS = [
    "no_more_team",
    "no_more_player_or_goalie_or_illegal_client_version",
    "illegal_teamname_or_too_long_teamname",
    "unknown_command",
]


@pytest.mark.parametrize("error", ERRORS)
def test_error_replies_raise_server_error(fake, error):
    srv = fake(reply=f"(error {error})")  # sent from the init port, as rcssserver does
    with Connection("127.0.0.1", srv.port, "PyTeam", timeout=2) as conn, pytest.raises(ServerError) as info:
        conn.connect()
    msg = str(info.value)
    assert error in msg and f"127.0.0.1:{srv.port}" in msg and "\n" not in msg
    assert isinstance(info.value, ConnectionError)


def test_silent_server_times_out(fake):
    srv = fake(reply=None)
    conn = Connection("127.0.0.1", srv.port, "PyTeam", timeout=0.3)
    t0 = time.monotonic()
    with pytest.raises(ServerError, match=rf"no rcssserver answering at 127\.0\.0\.1:{srv.port}"):
        conn.connect()
    assert 0.25 < time.monotonic() - t0 < 2.0
    conn.close()


def test_nothing_listening_is_reported():
    port = free_udp_port_block(1)
    want = rf"no rcssserver answering at 127\.0\.0\.1:{port}"
    with Connection("127.0.0.1", port, "PyTeam", timeout=0.5) as conn, pytest.raises(ServerError, match=want):
        conn.connect()


def test_probe_returns_on_any_answer_and_names_the_address_when_none_comes(fake):
    """The launcher's check (team.connection.probe): the server's error reply to a non-command is an answer;
    a silent port is one ServerError naming host:port after the timeout, a port nobody listens on sooner."""
    srv = fake(reply="(error unknown_command)")
    probe("127.0.0.1", srv.port, timeout=2.0)
    assert srv.init_datagrams == [PROBE.encode() + b"\x00"]
    silent = fake(reply=None)
    t0 = time.monotonic()
    with pytest.raises(ServerError, match=rf"no rcssserver answering at 127\.0\.0\.1:{silent.port} "):
        probe("127.0.0.1", silent.port, timeout=0.4)
    assert 0.35 < time.monotonic() - t0 < 2.0
    # a port nobody listens on refuses (ICMP port unreachable): an error after REFUSED_GRACE, not the timeout
    port = free_udp_port_block(1)
    t0 = time.monotonic()
    refused = rf"no rcssserver answering at 127\.0\.0\.1:{port} \(port unreachable"
    with pytest.raises(ServerError, match=refused):
        probe("127.0.0.1", port, timeout=30.0)
    assert time.monotonic() - t0 < REFUSED_GRACE + PROBE_INTERVAL + 1.0
    with pytest.raises(ServerError, match=rf"no rcssserver answering at 127\.0\.0\.1:{port} "):
        probe("127.0.0.1", port, timeout=0.4)  # (a timeout shorter than the grace still ends it)
    with pytest.raises(ServerError, match="cannot resolve rcssserver host 'no-such-host\\.invalid'"):
        probe("no-such-host.invalid", port, timeout=0.4)


def test_reconnect_and_unusable_replies(fake):
    srv = fake(reply="(reconnect l play_on)", burst=[])
    with Connection("127.0.0.1", srv.port, "PyTeam", timeout=2) as conn:
        assert conn.reconnect("PyTeam", 4) == m.ReconnectReply("l", "play_on")
        assert (conn.side, conn.unum) == ("l", 4)
    assert srv.init_datagrams == [b"(reconnect PyTeam 4)\x00"]
    srv2 = fake(reply="(init garbage")
    with Connection("127.0.0.1", srv2.port, "PyTeam", timeout=1) as conn, pytest.raises(ServerError):
        conn.connect()


def test_bad_parameter_values_are_a_server_error(fake):
    srv = fake(burst=['(server_param (ball_size "big"))'])
    with Connection("127.0.0.1", srv.port, "PyTeam", timeout=0.5) as conn, pytest.raises(ServerError) as info:
        conn.connect()
    assert "unusable parameters" in str(info.value) and "ball_size" in str(info.value)


def test_unresolvable_host():
    want = r"cannot resolve rcssserver host 'no-such-host\.invalid'"
    with (
        Connection("no-such-host.invalid", 6000, "PyTeam", timeout=0.5) as conn,
        pytest.raises(ServerError, match=want),
    ):
        conn.connect()


def test_bad_team_name_and_unconnected_send():
    with pytest.raises(ValueError, match="team name"):
        Connection("127.0.0.1", 1, "bad name")
    conn = Connection("127.0.0.1", 1, "Ok")
    with pytest.raises(ServerError, match="not connected"):
        conn.send("(turn 1)")
    conn.close()


# ---------------------------------------------------------------- against a real rcssserver


@pytest.fixture
def live_server(rcssserver: str, tmp_path: Path):
    """A private rcssserver on free ports in a scratch HOME/cwd, no game/text logs; stopped afterwards."""
    port = free_udp_port_block(3)
    args = [
        f"server::port={port}", f"server::coach_port={port + 1}", f"server::olcoach_port={port + 2}",
        "server::game_logging=false", "server::text_logging=false", "server::keepaway_logging=false",
    ]  # fmt: skip
    server = LocalServer(rcssserver, args, port, str(tmp_path))
    server.start()
    try:
        yield port, server, tmp_path
    finally:
        server.stop()


@pytest.mark.live
def test_live_connect_params_and_bye(live_server):
    port, server, workdir = live_server
    with Connection("127.0.0.1", port, "PyTeam", timeout=5) as conn:
        reply = conn.connect()
        assert reply.side == "l" and reply.unum == 1 and reply.playmode == "before_kick_off"
        assert conn.server_addr[1] != port
        heads = [t[1:].split(" ", 1)[0].rstrip(")") for t in conn.pending]
        assert heads[:2] == ["server_param", "player_param"]
        assert heads.count("player_type") == 18
        assert conn.params.server.port == port  # the server reports the port we gave it
        assert conn.params.server.game_logging is False
        assert sorted(conn.params.types) == list(range(18))
        assert conn.params.types[0].kickable_area == pytest.approx(1.085)
        assert all(0.74 < t.real_speed_max <= 1.05 for t in conn.params.types.values())
        raw = re.findall(r"\((\w+) ([^()]*)\)", conn.pending[0])
        assert len(conn.params.server.extra) == 0 and len(raw) >= 200
        # several commands in one datagram both take effect; every message in ~1 s parses
        conn.send("(turn_neck 30)", "(change_view wide)")
        last = None
        t_end = time.monotonic() + 1.2
        while time.monotonic() < t_end:
            text = conn.recv(0.3)
            if text is None:
                continue
            msg = parse(text)
            if isinstance(msg, m.SenseBody):
                last = msg
        assert last is not None and last.turn_neck_count == 1 and last.change_view_count == 1
        assert last.view_width == "wide" and last.head_angle in (29.0, 30.0)
        assert conn.foreign_datagrams == 0
    assert server.running()
    assert not list(workdir.glob("*.rcg")) and not list(workdir.glob("logs/*.rc[gl]"))
    # rcssserver 19 writes its config files to "~/.rcssserver" taken literally, i.e. under its cwd (or HOME):
    # either way inside the scratch directory
    assert list(workdir.glob("~/.rcssserver/*.conf")) or list(workdir.glob(".rcssserver/*.conf"))


@pytest.mark.live
def test_live_probe_answers_and_leaves_no_client(live_server):
    """rcssserver answers the probe (from a port of its own) and takes no client for it: the next init is
    still player 1 of team l."""
    port, _, _ = live_server
    probe("127.0.0.1", port, timeout=5.0)
    with Connection("127.0.0.1", port, "Probed", timeout=5) as conn:
        reply = conn.connect()
        assert (reply.side, reply.unum) == ("l", 1)
        conn.bye()


@pytest.mark.live
def test_live_errors(live_server):
    port, _, _ = live_server
    too_long = Connection("127.0.0.1", port, "ABCDEFGHIJKLMNOPQ", timeout=3)
    with too_long as conn, pytest.raises(ServerError, match="illegal_teamname_or_too_long_teamname"):
        conn.connect()
    conns = [Connection("127.0.0.1", port, name, timeout=3) for name in ("TeamA", "TeamB", "TeamC")]
    try:
        conns[0].connect()
        conns[1].connect()
        with pytest.raises(ServerError, match="no_more_team"):
            conns[2].connect()
    finally:
        for c in conns:
            c.bye()
            c.close()


def test_an_unquoted_say_is_refused_before_it_swallows_the_commands_after_it(fake):
    """rcssserver reads an unquoted say message to the end of the datagram (player.cpp): the neck and
    (done) after it are lost. The quoted form goes out as it is."""
    srv = fake()
    conn = Connection("127.0.0.1", srv.port, "PyTeam", timeout=2)
    try:
        conn.connect()
        with pytest.raises(ValueError, match="quoted"):
            conn.send("(kick 50 0)", "(say k)", "(done)")
        with pytest.raises(ValueError, match="quoted"):
            conn.send('(say "a,b")')  # a comma is not in the server's character set
        conn.send("(kick 50 0)", "(turn_neck 10)", '(say "k")', "(done)")
        assert srv.wait_received(1)[0] == b'(kick 50 0)(turn_neck 10)(say "k")(done)\x00'
    finally:
        conn.close()
