"""Live: logs written by a real rcssserver (an empty 30-cycle game) in JSON, ULG5 and gzip ULG6."""

from __future__ import annotations

import gzip
import json
import os
import re
import socket
import subprocess
import time
from pathlib import Path

import pytest

from team.replay.rcg import read_rcg, slot_index
from team.replay.rcl import read_rcl
from team.replay.stats import match_stats
from team.server import free_udp_port_block

pytestmark = pytest.mark.live


def server_args(server: str, port: int, workdir: Path, version: int, name: str, compress: bool) -> list[str]:
    """rcssserver arguments for a 30-cycle synch-mode half logged into ``workdir`` as ``name``."""
    return [server, f"server::port={port}", f"server::coach_port={port + 1}",
            f"server::olcoach_port={port + 2}", "server::synch_mode=true", "server::auto_mode=true",
            "server::half_time=3", "server::nr_normal_halfs=1", "server::nr_extra_halfs=0",
            "server::penalty_shoot_outs=false", "server::connect_wait=5", "server::game_over_wait=5",
            "server::game_logging=true", "server::text_logging=true", f"server::game_log_dir={workdir}",
            f"server::text_log_dir={workdir}", f"server::game_log_version={version}",
            f"server::game_log_compression={1 if compress else 0}", "server::text_log_compression=0",
            "server::keepaway_logging=false", "server::game_log_fixed=true",
            f"server::game_log_fixed_name={name}", "server::text_log_fixed=true",
            f"server::text_log_fixed_name={name}", "server::record_messages=true"]


def run_empty_game(server: str, workdir: Path, version: int, compress: bool = False) -> tuple[Path, Path]:
    """Run an empty synch-mode game of 30 cycles; return the (rcg, rcl) paths."""
    port = free_udp_port_block(3)
    name = f"v{version}".replace("-", "m")
    args = server_args(server, port, workdir, version, name, compress)
    env = {**os.environ, "HOME": str(workdir)}
    proc = subprocess.Popen(args, cwd=workdir, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    rcg = workdir / (f"{name}.rcg.gz" if compress else f"{name}.rcg")
    assert rcg.exists(), sorted(p.name for p in workdir.iterdir())
    return rcg, workdir / f"{name}.rcl"


def test_live_json_against_raw_json(rcssserver: str, tmp_path: Path) -> None:
    rcg, rcl = run_empty_game(rcssserver, tmp_path, -1)
    # the whole small file with the standard parser (raw control bytes can appear in msg strings)
    raw = json.loads(rcg.read_text(errors="replace"), strict=False)
    shows = [r["show"] for r in raw if "show" in r]
    game = read_rcg(rcg)
    assert game.version == -1 and game.server_param["game_log_version"] == -1
    assert len(game.player_types) == 18
    frames = list(game)
    assert len(frames) == len(shows) > 0
    last_t, count = None, 0
    for f, s in zip(frames, shows, strict=True):
        count = count + 1 if s["time"] == last_t else 0  # our rule for text logs: repeated T
        last_t = s["time"]
        assert (f.time, f.stime) == (s["time"], s.get("stime", 0)) and f.stime == count
        assert f.ball == (s["ball"]["x"], s["ball"]["y"], s["ball"]["vx"], s["ball"]["vy"])
        for p in s["players"]:
            i = slot_index(p["side"], p["unum"])
            assert (f.pos[i, 0], f.pos[i, 1], f.state[i]) == (p["x"], p["y"], p["state"])
    assert frames[-1].playmode == "time_over" and (frames[-1].team_l, frames[-1].team_r) == (None, None)
    refs = [e.referee for e in read_rcl(rcl) if e.kind == "referee"]
    assert refs[0] == "kick_off_l" and refs[-1] == "time_over"


@pytest.mark.parametrize(("version", "compress"), [(5, False), (6, True), (4, False)])
def test_live_text_versions(rcssserver: str, tmp_path: Path, version: int, compress: bool) -> None:
    rcg, _ = run_empty_game(rcssserver, tmp_path, version, compress)
    opener = gzip.open if compress else open
    with opener(rcg, "rt") as fh:
        text = fh.read()
    assert text.startswith(f"ULG{version}\n")
    game = read_rcg(rcg)
    frames = list(game)
    assert len(frames) == text.count("\n(show ")
    assert frames[0].time == 1 and frames[-1].playmode == "time_over"
    # unconnected slots: STATE 0 at (-3 unum side, -37), protocol doc section 7.1
    for side, sign in (("l", -1), ("r", 1)):
        for unum in (1, 6, 11):
            i = slot_index(side, unum)
            assert frames[5].state[i] == 0 and tuple(frames[5].pos[i]) == (sign * 3 * unum, -37.0)
    s = match_stats(rcg)
    assert s.score == (0, 0) and s.touches == 0 and s.shows == len(frames)


def run_trainer_goal_game(server: str, workdir: Path, version: int) -> tuple[Path, Path]:
    """An empty game driven by a trainer (offline coach): kick off, play_on at T 3, the ball moved into
    the right goal at T 6, so the referee calls goal_l at T 7 and the clock stops for the goal pause."""
    port = free_udp_port_block(3)
    name = f"t{version}".replace("-", "m")
    args = server_args(server, port, workdir, version, name, False)
    args = [a for a in args if not a.startswith("server::connect_wait")]
    args += ["server::connect_wait=100000", "server::coach=true", "server::coach_w_referee=true"]
    env = {**os.environ, "HOME": str(workdir)}
    proc = subprocess.Popen(args, cwd=workdir, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.settimeout(0.5)
    try:
        addr = ("127.0.0.1", port + 1)
        for _ in range(40):
            sock.sendto(b"(init (version 19))\0", addr)
            try:
                _, addr = sock.recvfrom(8192)
                break
            except TimeoutError:
                continue
        else:
            pytest.fail("trainer could not connect")
        sock.sendto(b"(eye on)\0", addr)
        sock.sendto(b"(start)\0", addr)
        moved = False
        deadline = time.monotonic() + 60
        while proc.poll() is None and time.monotonic() < deadline:
            try:
                msg, _ = sock.recvfrom(65536)
            except TimeoutError:
                continue
            m = re.match(rb"\(see_global (\d+)", msg)
            if not m:
                continue
            t = int(m.group(1))
            if t == 3 and not moved:
                sock.sendto(b"(change_mode play_on)\0", addr)
            elif t == 6 and not moved:
                sock.sendto(b"(move (ball) 53 0)\0", addr)
                moved = True
            sock.sendto(b"(done)\0", addr)
        proc.wait(timeout=30)
    finally:
        sock.close()
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return workdir / f"{name}.rcg", workdir / f"{name}.rcl"


def test_live_goal_pause_stime(rcssserver: str, tmp_path: Path) -> None:
    """The server's own JSON stime equals our repeated-T count, and the text log agrees."""
    (tmp_path / "json").mkdir()
    rcg, _ = run_trainer_goal_game(rcssserver, tmp_path / "json", -1)
    # errors="replace": with record_messages the server logs stray bytes after "(start)"
    raw = [r["show"] for r in json.loads(rcg.read_text(errors="replace"), strict=False) if "show" in r]
    assert max(r.get("stime", 0) for r in raw) > 10  # the goal pause happened
    frames = list(read_rcg(rcg))
    last, count = None, 0
    for f, r in zip(frames, raw, strict=True):
        count = count + 1 if r["time"] == last else 0
        last = r["time"]
        assert f.stime == r.get("stime", 0) == count
    s = match_stats(rcg)
    assert s.score == (0, 0)  # a team without a name gets no point: the referee says goal_l_0
    assert s.playmode_shows["goal_l"] == sum(1 for f in frames if f.playmode == "goal_l") > 10

    (tmp_path / "text").mkdir()
    rcg6, rcl6 = run_trainer_goal_game(rcssserver, tmp_path / "text", 6)
    frames6 = list(read_rcg(rcg6))
    assert [(f.time, f.stime, f.playmode) for f in frames6] == [(f.time, f.stime, f.playmode) for f in frames]
    calls = [(e.time, e.stoppage, e.referee) for e in read_rcl(rcl6) if e.kind == "referee"]
    assert (7, 0, "goal_l_0") in calls
    shows_at_7 = sum(1 for f in frames6 if f.time == 7)
    assert any(c == (7, shows_at_7, "kick_off_r") for c in calls), calls
