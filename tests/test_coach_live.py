"""Live: the launcher's online coach on a real rcssserver sets every player's type before the kick-off.

Oracles: the server's own game log (the player types it records in every show frame after the kick-off and
the player_type headers), its text log (the coach's commands with their game time) and its console (no
automatic re-assignment at the kick-off); the expected assignment is recomputed from the rcg's headers.
"""

from __future__ import annotations

import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from live_support import formation_dir, processes_mentioning

import formations
from team.hetero import assign_types
from team.messages import PlayerTypeMsg
from team.params import PlayerType
from team.server import LocalServer, free_udp_port_block, server_args

pytestmark = pytest.mark.live


def trainer_start(port: int) -> None:
    """Kick off through the trainer port (server::coach_w_referee=1): ``(init (version 19))``, ``(start)``."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.settimeout(5.0)
    try:
        s.sendto(b"(init (version 19))\x00", ("127.0.0.1", port))
        reply, addr = s.recvfrom(65536)
        assert reply.startswith(b"(init ok)"), reply
        s.sendto(b"(start)\x00", addr)
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline:
            data, _ = s.recvfrom(65536)
            if data.startswith(b"(ok start)"):
                return
        raise AssertionError("the trainer's (start) was not acknowledged")
    finally:
        s.close()


def read_until(proc: subprocess.Popen, pattern: str, timeout: float) -> str:
    deadline = time.monotonic() + timeout
    assert proc.stdout is not None
    seen = []
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        seen.append(line)
        if re.search(pattern, line):
            return line
        if not line and proc.poll() is not None:
            break
    raise AssertionError(f"no line matching {pattern!r}; saw {seen}, status {proc.poll()}")


def trainer_setup(tmp_path: Path, cycles: int) -> tuple[Path, int, Path, Path, list[str]]:
    """Formation dir, free port block, server and team log dirs, and the args of a synch server with a
    trainer port (server::coach_w_referee=1) for a half of ``cycles``."""
    fdir = formation_dir(tmp_path)
    port = free_udp_port_block(3)
    logs = tmp_path / "server"
    logs.mkdir()
    args = server_args(port, str(logs), cycles=cycles, synch=True, connect_wait=100000,
                       extra=("server::coach_w_referee=1",))  # fmt: skip
    return fdir, port, logs, tmp_path / "logs", args


def launch_team(port: int, fdir: Path, team_logs: Path) -> subprocess.Popen:
    """Our launcher (11 players and the coach) in synch mode."""
    return subprocess.Popen(
        [sys.executable, "-m", "team", "start", "--host", "127.0.0.1", "--port", str(port),
         "--team", "DelaunayFC", "--synch", "--formation-dir", str(fdir), "--log-dir", str(team_logs)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip


def test_coach_sets_the_assigned_types_before_the_kick_off(rcssserver: str, tmp_path: Path) -> None:
    from team.replay.rcg import read_rcg, slot_index

    fdir, port, logs, team_logs, args = trainer_setup(tmp_path, 20)
    with LocalServer(rcssserver, args, port, str(tmp_path)) as server:
        team = launch_team(port, fdir, team_logs)
        try:
            read_until(team, r"11 players connected", 120)
            line = read_until(team, r"coach assigned", 30)
            trainer_start(port + 1)
            assert server.wait(60) is not None, "the half did not end"
            out, err = team.communicate(timeout=30)
            assert "all players left" in out, out
        finally:
            if team.poll() is None:
                team.kill()
        assert "coach:" not in err, err  # no coach failure was reported
    claimed = dict(tuple(map(int, pair.split(":"))) for pair in line.split("assigned", 1)[1].split())
    # the expected assignment, recomputed from the server's own record of the types
    rcg_path = next(p for p in logs.glob("*.rcg"))
    game = read_rcg(rcg_path)
    types = {
        t: PlayerType.from_message(PlayerTypeMsg(t, {k: v for k, v in p.items() if k != "id"}))
        for t, p in game.player_types.items()
    }
    pt_max = int(game.player_param["pt_max"])
    assert not game.player_param["allow_mult_default_type"]
    roles = list(formations.load(str(fdir / "normal.yaml")).roles)
    expected = assign_types(types, roles, pt_max=pt_max)
    assert len(expected) == 11 and expected[1] == 0
    assert claimed == expected
    frames = [f for f in game if f.time >= 1]
    assert frames, "no show frame after the kick-off"
    for f in frames:
        got = {u: f.player_state("l", u).type for u in range(1, 12)}
        assert got == expected, (f.time, got, expected)
        assert int(f.state[slot_index("l", 1)]) & 0x8  # the goalie is still the goalie
    # the server did not re-assign anyone at the kick-off, and the coach acted only at time 0
    console = (tmp_path / "rcssserver.out").read_text()
    assert "rcssserver changes (player DelaunayFC" not in console
    rcl = next(logs.glob("*.rcl")).read_text()
    changes = re.findall(r"^(\d+),\d+\tRecv DelaunayFC_Coach: \(change_player_type (\d+) (\d+)\)", rcl, re.M)
    assert {int(u): int(t) for _, u, t in changes} == expected
    assert all(t == "0" for t, _, _ in changes)
    # the coach's log: its plan and no refusal or error from the server
    coach_log = (team_logs / "DelaunayFC-coach.log").read_text()
    assert "plan:" in coach_log and "assigned" in coach_log
    assert not re.search(r"refused|\(error|WARNING|ERROR", coach_log), coach_log
    time.sleep(0.5)
    assert processes_mentioning(str(team_logs)) == []


def test_coach_without_a_team_and_without_a_server_is_one_line(rcssserver: str, tmp_path: Path) -> None:
    port = free_udp_port_block(3)
    cmd = [sys.executable, "-m", "team.coach", "--host", "127.0.0.1", "--port", str(port + 2),
           "--team", "Nobody", "--wait", "1"]  # fmt: skip
    with LocalServer(rcssserver, server_args(port, str(tmp_path), cycles=20), port, str(tmp_path)):
        t0 = time.monotonic()
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        waited = time.monotonic() - t0
    assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
    assert "team Nobody has no player on the server" in r.stderr and "waited 1 s" in r.stderr
    assert waited >= 1.0  # it retried for the whole --wait
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)  # server gone now
    assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
    assert f"no rcssserver online-coach port answering at 127.0.0.1:{port + 2}" in r.stderr


def test_a_failing_coach_is_one_line_and_the_team_plays_on(rcssserver: str, tmp_path: Path) -> None:
    """Team A's coach gets a wrong port (one warning line, players stay); team B runs --no-coach."""
    fdir = formation_dir(tmp_path)
    port = free_udp_port_block(3)
    wrong = free_udp_port_block(1)
    logs = tmp_path / "server"
    logs.mkdir()
    # no coach joins here, so the kick-off need not wait for one: 10 cycles, within the 2 s slept below
    args = server_args(port, str(logs), cycles=3000, synch=True, connect_wait=100000, kick_off_wait=10)

    def launch(team: str, *extra: str) -> subprocess.Popen:
        return subprocess.Popen(
            [sys.executable, "-m", "team", "start", "--host", "127.0.0.1", "--port", str(port),
             "--team", team, "--synch", "--formation-dir", str(fdir),
             "--log-dir", str(tmp_path / f"logs-{team}"), *extra],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        )  # fmt: skip

    with LocalServer(rcssserver, args, port, str(tmp_path)):
        a = launch("TeamA", "--coach-port", str(wrong))
        try:
            read_until(a, r"11 players connected", 120)
            b = launch("TeamB", "--no-coach")
            try:
                read_until(b, r"11 players connected", 120)
                time.sleep(2.0)  # kick-off and a few cycles
                assert a.poll() is None and b.poll() is None  # both teams still play
                for p in (a, b):
                    p.send_signal(signal.SIGTERM)
                _, err_a = a.communicate(timeout=30)
                out_b, err_b = b.communicate(timeout=30)
            finally:
                if b.poll() is None:
                    b.kill()
        finally:
            if a.poll() is None:
                a.kill()
    coach_lines = [ln for ln in err_a.splitlines() if "coach" in ln]
    assert len(coach_lines) == 1, err_a
    assert f"no rcssserver online-coach port answering at 127.0.0.1:{wrong}" in coach_lines[0]
    assert "playing without the coach" in coach_lines[0]
    assert "coach" not in out_b + err_b
    assert not (tmp_path / "logs-TeamB" / "TeamB-coach.log").exists()
    console = (tmp_path / "rcssserver.out").read_text()
    assert "online coach" not in console  # nobody joined as coach
    assert "rcssserver changes (player TeamB 2)" in console  # without a coach the server picks the types
    time.sleep(0.5)
    assert processes_mentioning(str(tmp_path / "logs-TeamA")) == []
    assert processes_mentioning(str(tmp_path / "logs-TeamB")) == []


def test_coach_substitutes_tired_players_at_a_stoppage(rcssserver: str, tmp_path: Path) -> None:
    """A 200-cycle half (all of it inside the default 1000-cycle window); at cycle 60 the trainer stops play
    (free_kick_l) unless the game stopped itself before. The coach's in-game substitutions, checked in the
    server's own logs: its text log has change_player_type for 2, 3 and 6 (the default unums) at a stoppage
    it announced, with types unused at the kick-off, and the game log shows each of them with his new type
    and his stamina capacity back at server::stamina_capacity, while the others' keep falling."""
    from team.replay.rcg import read_rcg

    fdir, port, logs, team_logs, args = trainer_setup(tmp_path, 200)
    with LocalServer(rcssserver, args, port, str(tmp_path)) as server:
        team = launch_team(port, fdir, team_logs)
        trainer = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        trainer.settimeout(0.5)
        try:
            read_until(team, r"11 players connected", 120)
            read_until(team, r"coach assigned", 30)
            addr: tuple[str, int] = ("127.0.0.1", port + 1)
            trainer.sendto(b"(init (version 19))\x00", addr)
            _, addr = trainer.recvfrom(65536)
            trainer.sendto(b"(eye on)\x00", addr)
            trainer.sendto(b"(start)\x00", addr)
            stopped = False
            deadline = time.monotonic() + 90
            while server.running() and time.monotonic() < deadline:
                try:
                    msg, _ = trainer.recvfrom(65536)
                except TimeoutError:
                    continue
                if msg.startswith(b"(think)"):  # synch mode: the trainer asks the time, then says done
                    trainer.sendto(b"(look)\x00", addr)
                    trainer.sendto(b"(done)\x00", addr)
                    continue
                hit = re.match(rb"\((?:ok look|see_global) (\d+)", msg)
                if hit and int(hit.group(1)) >= 60 and not stopped:
                    trainer.sendto(b"(change_mode free_kick_l)\x00", addr)
                    stopped = True
            assert stopped and server.wait(60) is not None, "the half did not end"
            team.communicate(timeout=30)
        finally:
            trainer.close()
            if team.poll() is None:
                team.kill()
    # the server's own record (rcg): the types of 2, 3 and 6, and only theirs, change once after the kick-off,
    # to types unused at the kick-off (each type at most pt_max = 1 times a match)
    game = read_rcg(next(logs.glob("*.rcg")))
    full = float(game.server_param["stamina_capacity"])
    frames = [f for f in game if f.time >= 1]
    kick_off = {u: frames[0].player_state("l", u).type for u in range(1, 12)}
    i = next(k for k, f in enumerate(frames)
             if any(f.player_state("l", u).type != kick_off[u] for u in range(1, 12)))
    before, after = frames[i - 1], frames[i]
    types = {u: after.player_state("l", u).type for u in range(1, 12)}
    new = {u: t for u, t in types.items() if t != kick_off[u]}
    assert sorted(new) == [2, 3, 6], new
    assert len(set(new.values())) == 3 and not set(new.values()) & set(kick_off.values())
    # (no check of the frames' play mode: a free kick taken within the cycle leaves no stopped frame; the
    # server itself refuses changes in play_on)
    assert all({u: f.player_state("l", u).type for u in new} == new for f in frames[i:])  # once only
    for u in new:
        # restored, less at most one cycle's recovery of the new type (its stamina_inc_max)
        inc = float(game.player_types[new[u]]["stamina_inc_max"])
        assert full - inc - 1.0 <= after.player_state("l", u).capacity <= full
    spent = [u for u in range(2, 12) if before.player_state("l", u).capacity < full - 1.0]
    assert spent, "nobody had used any capacity before the stoppage: the check would prove nothing"
    for u in set(range(2, 12)) - set(new):
        assert after.player_state("l", u).capacity <= before.player_state("l", u).capacity
    # the coach's commands in the server's text log: the last three are these (a batch refused because play
    # had resumed may come before them, at an earlier stoppage), none at the kick-off for 2, 3, 6 twice
    rcl = next(logs.glob("*.rcl")).read_text()
    late = [(int(u), int(t)) for c, u, t in re.findall(
        r"^(\d+),\d+\tRecv DelaunayFC_Coach: \(change_player_type (\d+) (\d+)\)", rcl, re.M) if c != "0"]
    assert late[-3:] == sorted(new.items()), late
    coach_log = (team_logs / "DelaunayFC-coach.log").read_text()
    assert coach_log.count("substituted (type") == 3
    assert not re.search(r"refused|\(error|WARNING|ERROR", coach_log), coach_log
