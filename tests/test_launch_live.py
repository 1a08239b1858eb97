"""Live: the launcher against a real rcssserver (connection order, errors, clean stop, positioning)."""

from __future__ import annotations

import math
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from live_support import formation_dir, processes_mentioning

import formations
from team.match import run_match
from team.server import LocalServer, free_udp_port_block, server_args

pytestmark = pytest.mark.live
# the launcher's own limit for eleven players to start (--start-timeout, 180 s) plus their connection: beside
# three benches the second launch's start-up passed 90 s
STARTUP = 200.0


def launch(port: int, team: str, tmp: Path, fdir: Path, log_dir: bool = True) -> subprocess.Popen:
    logs = ["--log-dir", str(tmp / f"logs-{team}")] if log_dir else []
    return subprocess.Popen(
        [sys.executable, "-m", "team", "start", "--host", "127.0.0.1", "--port", str(port), "--team", team,
         "--synch", "--formation-dir", str(fdir), *logs],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip


def wait_line(proc: subprocess.Popen, pattern: str, timeout: float) -> str:
    deadline = time.monotonic() + timeout
    assert proc.stdout is not None
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if re.search(pattern, line):
            return line
        if not line and proc.poll() is not None:
            break
    raise AssertionError(f"no line matching {pattern!r}; status {proc.poll()}, stderr: {proc.stderr.read()}")


def test_eleven_connect_in_order_errors_are_one_line_and_stop_is_clean(
    rcssserver: str, tmp_path: Path
) -> None:
    fdir = formation_dir(tmp_path)
    port = free_udp_port_block(3)
    logs = tmp_path / "server"
    logs.mkdir()
    args = server_args(port, str(logs), cycles=3000, synch=True, connect_wait=100000)
    with LocalServer(rcssserver, args, port, str(tmp_path)) as server:
        team = launch(port, "DelaunayFC", tmp_path, fdir)
        try:
            line = wait_line(team, r"11 players connected", STARTUP)
            assert "side l" in line
            out = Path(server.output_path).read_text()
            unums = [int(u) for u in re.findall(r"player \(DelaunayFC (\d+)\) connected", out)]
            assert unums == list(range(1, 12))
            # a second team of the same name: its goalie is refused -> one line, status 2
            dup = launch(port, "DelaunayFC", tmp_path, fdir)
            _, err = dup.communicate(timeout=STARTUP)
            assert dup.returncode == 2
            assert err.strip().count("\n") == 0 and "no_more_player_or_goalie" in err, err
            # nobody of the first team got an error from the server
            for log in (tmp_path / "logs-DelaunayFC").glob("DelaunayFC-*.log"):
                assert "server error" not in log.read_text(), log
            team.send_signal(signal.SIGTERM)
            team.communicate(timeout=30)
            assert team.returncode == 130
        finally:
            if team.poll() is None:
                team.kill()
        time.sleep(0.5)
        assert processes_mentioning(str(tmp_path / "logs-DelaunayFC")) == []
    # every player said goodbye: the server prints each disconnect at once, while its rcl has the commands of
    # a cycle only once it logs that cycle (a bye after the stopped synch server's last cycle was missing)
    left = re.findall(r"A player disconnected : \(DelaunayFC (\d+)\)", Path(server.output_path).read_text())
    assert sorted(int(u) for u in left) == list(range(1, 12)), left
    rcl = next(logs.glob("*.rcl")).read_text()
    assert re.search(r"Recv DelaunayFC_1: \(init DelaunayFC \(version 19\) \(goalie\)\)", rcl)


@pytest.mark.parametrize("log_dir", [True, False])
def test_no_server_is_reported_in_one_line(tmp_path: Path, log_dir: bool) -> None:
    fdir = formation_dir(tmp_path)
    port = free_udp_port_block(3)
    # without --log-dir the players' stderr reaches the launcher through pipes instead of .err files
    team = launch(port, "Nobody", tmp_path, fdir, log_dir=log_dir)
    _, err = team.communicate(timeout=120)
    assert team.returncode == 2
    assert err.strip().count("\n") == 0 and f"no rcssserver answering at 127.0.0.1:{port}" in err, err
    assert processes_mentioning(f"--port {port} ") == []
    # the launcher probed the port first and started no player (no player's .err file was written)
    assert not list(tmp_path.glob("logs-Nobody/*.err"))


def legal_kick_off_target(x: float, y: float, kicking: bool) -> tuple[float, float]:
    """Doc §6: during kick_off everyone stays in its own half; the other side outside the 9.15 m circle."""
    x = min(x, 0.0)
    if not kicking:
        d = math.hypot(x, y)
        if d < 9.15:
            x, y = (x * 9.15 / d, y * 9.15 / d) if d > 0 else (-9.15, 0.0)
    return x, y


def test_players_reach_their_formation_targets_for_a_static_ball(
    rcssserver: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Formation test mode (nobody kicks, so the ball stays on the centre spot): every field player is within
    2 m of its legal kick-off formation target 100 cycles after the kick-off began."""
    from team.agent import POSITIONING_ENV
    from team.replay.rcg import read_rcg, slot_index

    monkeypatch.setenv(POSITIONING_ENV, "1")  # inherited by the launcher and its players

    fdir = formation_dir(tmp_path)
    start = (
        "{python} -m team start --host {host} --port {port} --team {team} --synch --log-dir {log_dir} "
        f"--formation-dir {fdir} --belief-dir {tmp_path / 'belief'}"
    )
    result = run_match(120, tmp_path / "match", synch=True, left=start, right=start)
    beliefs = sorted((tmp_path / "belief").glob("belief-*.csv"))
    assert len(beliefs) == 22 and all(len(p.read_text().splitlines()) > 120 for p in beliefs)
    normal = formations.load(str(fdir / "normal.yaml"))
    frame = None
    for f in read_rcg(result.rcg):
        if f.time == 99:
            frame = f
    assert frame is not None and frame.playmode == "kick_off_l"
    assert abs(frame.ball[0]) < 1e-6 and abs(frame.ball[1]) < 1e-6  # nobody kicks: a static ball
    targets = normal.positions((0.0, 0.0))
    worst = 0.0
    for side, sign in (("l", 1.0), ("r", -1.0)):
        for unum in range(1, 12):
            if unum == 1:
                continue  # the goalie's own rule: near its goal
            tx, ty = legal_kick_off_target(
                float(targets[unum - 1][0]), float(targets[unum - 1][1]), side == "l"
            )
            px, py = frame.pos[slot_index(side, unum)] * sign  # own frame
            d = math.hypot(px - tx, py - ty)
            worst = max(worst, d)
            assert d <= 2.0, (side, unum, (px, py), (tx, ty))
        gx, gy = frame.pos[slot_index(side, 1)] * sign
        assert gx < -40.0 and abs(gy) < 10.0
    print(f"worst distance to the formation target after 99 cycles: {worst:.2f} m")
