"""Live: logs written by a real rcssserver (an empty 30-cycle game) in JSON, ULG5 and gzip ULG6."""

from __future__ import annotations

import gzip
import json
import os
import subprocess
from pathlib import Path

import pytest

from team.replay.rcg import read_rcg, slot_index
from team.replay.rcl import read_rcl
from team.replay.stats import match_stats
from team.server import free_udp_port_block

pytestmark = pytest.mark.live


def run_empty_game(server: str, workdir: Path, version: int, compress: bool = False) -> tuple[Path, Path]:
    """Run an empty synch-mode game of 30 cycles; return the (rcg, rcl) paths."""
    port = free_udp_port_block(3)
    name = f"v{version}".replace("-", "m")
    args = [server, f"server::port={port}", f"server::coach_port={port + 1}",
            f"server::olcoach_port={port + 2}", "server::synch_mode=true", "server::auto_mode=true",
            "server::half_time=3", "server::nr_normal_halfs=1", "server::nr_extra_halfs=0",
            "server::penalty_shoot_outs=false", "server::connect_wait=5", "server::game_over_wait=5",
            "server::game_logging=true", "server::text_logging=true", f"server::game_log_dir={workdir}",
            f"server::text_log_dir={workdir}", f"server::game_log_version={version}",
            f"server::game_log_compression={1 if compress else 0}", "server::text_log_compression=0",
            "server::keepaway_logging=false", "server::game_log_fixed=true",
            f"server::game_log_fixed_name={name}", "server::text_log_fixed=true",
            f"server::text_log_fixed_name={name}", "server::record_messages=true"]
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
    raw = json.loads(rcg.read_text())  # the whole small file, with the standard parser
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
