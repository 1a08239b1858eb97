"""Local server management: binary lookup, free ports, server options, process-group cleanup."""

from __future__ import annotations

import os
import socket
import stat
import subprocess
import time
from pathlib import Path

import pytest

from team.server import (
    LocalServer,
    ServerError,
    find_rcssserver,
    free_udp_port_block,
    server_args,
    stop_process_group,
    udp_port_in_use,
)


def test_server_args_for_one_short_half() -> None:
    args = server_args(7100, "/tmp/logs", cycles=295, synch=False)
    opts = dict(a.split("=", 1) for a in args)
    assert len(opts) == len(args)  # no option given twice
    assert all(k.startswith("server::") for k in opts)
    assert (opts["server::port"], opts["server::coach_port"], opts["server::olcoach_port"]) == (
        "7100",
        "7101",
        "7102",
    )
    assert opts["server::half_time"] == "30"  # seconds of 10 cycles, rounded up
    assert opts["server::nr_normal_halfs"] == "1" and opts["server::nr_extra_halfs"] == "0"
    assert opts["server::penalty_shoot_outs"] == "0" and opts["server::auto_mode"] == "1"
    assert opts["server::synch_mode"] == "0"
    assert opts["server::game_log_dir"] == opts["server::text_log_dir"] == "/tmp/logs"
    assert dict(a.split("=", 1) for a in server_args(7100, "/x", cycles=300))["server::synch_mode"] == "1"
    with pytest.raises(ValueError):
        server_args(7100, "/x", cycles=0)


def test_free_port_block_is_bindable() -> None:
    base = free_udp_port_block(3)
    socks = []
    try:
        for port in range(base, base + 3):
            s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            socks.append(s)
            s.bind(("127.0.0.1", port))
        assert udp_port_in_use(base)
    finally:
        for s in socks:
            s.close()
    assert not udp_port_in_use(base)


def test_find_rcssserver_honours_the_environment(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    fake = tmp_path / "my-server"
    fake.write_text("#!/bin/sh\nexit 0\n")
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    monkeypatch.setenv("RCSSSERVER", str(fake))
    assert find_rcssserver() == str(fake)
    monkeypatch.setenv("RCSSSERVER", str(tmp_path / "missing"))
    assert find_rcssserver() is None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie still answers kill(0); check its state
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split()[2] != "Z"
    except OSError:
        return False


def test_stop_process_group_reaps_grandchildren(tmp_path: Path) -> None:
    pidfile = tmp_path / "pid"
    proc = subprocess.Popen(
        ["sh", "-c", f"sleep 60 & echo $! > {pidfile}; trap '' INT; wait"],
        start_new_session=True,
    )
    deadline = time.monotonic() + 5
    while not pidfile.exists() or not pidfile.read_text().strip():
        assert time.monotonic() < deadline
        time.sleep(0.02)
    grandchild = int(pidfile.read_text())
    stop_process_group(proc, grace=0.5)
    assert proc.poll() is not None
    time.sleep(0.1)
    assert not _alive(grandchild)


def test_a_server_that_dies_at_start_is_reported_in_one_line(tmp_path: Path) -> None:
    fake = tmp_path / "bad-server"
    fake.write_text("#!/bin/sh\necho 'cannot open config'\nexit 3\n")
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    port = free_udp_port_block(3)
    server = LocalServer(str(fake), [], port, str(tmp_path))
    with pytest.raises(ServerError, match=r"exited with status 3 at start: cannot open config") as info:
        server.start(ready_timeout=5)
    assert "\n" not in str(info.value)
    with pytest.raises(ServerError, match="cannot start"):
        LocalServer(str(tmp_path / "nothing"), [], port, str(tmp_path)).start()


def test_busy_port_is_refused(tmp_path: Path) -> None:
    port = free_udp_port_block(3)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", port))
    try:
        with pytest.raises(ServerError, match="already in use"):
            LocalServer("/bin/true", [], port, str(tmp_path)).start()
    finally:
        s.close()


@pytest.mark.live
def test_real_server_starts_logs_and_stops(rcssserver: str, tmp_path: Path) -> None:
    port = free_udp_port_block(3)
    logs = tmp_path / "logs"
    logs.mkdir()
    work = tmp_path / "home"
    work.mkdir()
    with LocalServer(rcssserver, server_args(port, str(logs), cycles=100), port, str(work)) as server:
        assert server.running() and udp_port_in_use(port)
        # the server answers an init on its player port
        c = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        c.settimeout(3)
        c.sendto(b"(init Probe (version 19))\0", ("127.0.0.1", port))
        reply, _ = c.recvfrom(8192)
        assert reply.startswith(b"(init l 1 before_kick_off)")
        c.sendto(b"(bye)\0", ("127.0.0.1", _[1]))
        c.close()
    assert not server.running()
    assert not udp_port_in_use(port)
    assert list(logs.glob("*.rcg")) and list(logs.glob("*.rcl"))  # closed and renamed on SIGINT
    assert (work / "rcssserver.out").exists()
