"""Live: a short synch-mode match ours vs ours through ``python -m team.match``."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from live_support import formation_dir, processes_mentioning

from team.match import body_command_stats, final_score
from team.replay import outcomes
from team.server import helios_base_dir

pytestmark = pytest.mark.live


def test_300_cycle_synch_match_has_a_body_command_in_99_percent_of_player_cycles(
    rcssserver: str, tmp_path: Path
) -> None:
    fdir = formation_dir(tmp_path)
    logs = tmp_path / "logs"
    start = (
        "{python} -m team start --host {host} --port {port} --team {team} --{mode} --log-dir {log_dir} "
        f"--formation-dir {fdir} --log-level INFO"
    )
    proc = subprocess.run(
        [sys.executable, "-m", "team.match", "--cycles", "300", "--synch", "--log-dir", str(logs),
         "--left", start, "--right", start],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    first = proc.stdout.splitlines()[0]
    m = re.match(r"DelaunayFC (\d+) - (\d+) DelaunayFC2 \(300 cycles", first)
    assert m, proc.stdout
    rcg = [p for p in logs.glob("*.rcg") if not p.name.startswith("incomplete")]
    rcl = [p for p in logs.glob("*.rcl") if not p.name.startswith("incomplete")]
    assert len(rcg) == 1 and len(rcl) == 1  # the server finished and renamed its logs
    # the printed score is the rcg's, and the rcg's name carries the same result
    assert final_score(rcg[0]) == ("DelaunayFC", "DelaunayFC2", int(m.group(1)), int(m.group(2)))
    assert f"DelaunayFC_{m.group(1)}-vs-DelaunayFC2_{m.group(2)}" in rcg[0].name
    text = rcl[0].read_text()
    assert "(referee time_over)" in text and re.search(r"^300,0\t", text, re.M)
    stats = body_command_stats(rcl[0], ("DelaunayFC", "DelaunayFC2"), last_cycle=300)
    assert len(stats.per_player) == 22
    assert all(cycles >= 300 for cycles, _ in stats.per_player.values())  # 300 cycles + kick-off pauses
    assert stats.missing_share <= 0.01, stats.per_player
    # every process of the match is gone
    assert processes_mentioning(str(logs)) == []
    # each player logged its decision timing at exit
    timings = [
        ln for p in logs.glob("DelaunayFC*-*.log") for ln in p.read_text().splitlines() if "cpu_mean_ms" in ln
    ]
    assert len(timings) == 22
    # the INFO decision lines of this real match match the server's own kick log (calibrate_actions' input)
    r = outcomes.match_directory(logs)
    c = r.counts
    assert c.decisions == (c.samples + c.unmatched + c.no_ball + c.no_touch + c.mode_change + c.multi_kick
                           + c.bad_p)
    assert c.samples > 0 and c.unmatched <= c.decisions // 10, c.line()
    # and our players kick only balls that are really there (before the world model's visible_distance rule
    # 12-22 % of kick decisions had the real ball out of reach; after it 0-1 %)
    assert c.no_ball <= max(2, c.decisions // 20), c.line()
    assert {s.kind for s in r.samples} <= {"pass", "through", "dribble", "shoot", "clear", "hold"}


HELIOS = helios_base_dir() / "src"


@pytest.mark.skipif(not (HELIOS / "player" / "sample_player").exists(), reason="helios-base is not built")
def test_a_foreign_start_command_plays_the_right_side(rcssserver: str, tmp_path: Path) -> None:
    from team.match import run_match

    fdir = formation_dir(tmp_path)
    name = f"HB{tmp_path.name[-6:]}".replace("-", "_")[:15]  # unique, so leftovers are recognisable
    ours = (
        "{python} -m team start --host {host} --port {port} --team {team} --{mode} --log-dir {log_dir} "
        f"--formation-dir {fdir}"
    )
    helios = f"{HELIOS}/start.sh -h {{host}} -p {{port}} -P {{olcoach_port}} -t {{team}}"
    result = run_match(100, tmp_path / "logs", synch=True, left=ours, right=helios, right_name=name)
    assert (result.left, result.right) == ("DelaunayFC", name)
    assert result.rcl is not None
    stats = body_command_stats(result.rcl, ("DelaunayFC",), last_cycle=100)
    assert len(stats.per_player) == 11 and stats.missing_share <= 0.01
    # helios-base's coach connects after its players and needs about 11 cycles before its kick-off
    # substitutions; with the kick-off 10 cycles after the last player (sessions 1-35) the right side played
    # every half on default player types. Both coaches must have changed their types before the kick-off.
    lines = result.rcl.read_text(encoding="utf-8", errors="replace").splitlines()
    kick_off = next(i for i, line in enumerate(lines) if "(referee kick_off_" in line)
    for team in ("DelaunayFC", name):
        changes = [line for line in lines[:kick_off] if f"Recv {team}_Coach: (change_player_type" in line]
        assert len(changes) >= 10, f"{team}'s coach changed {len(changes)} player types before the kick-off"
    assert processes_mentioning(name) == []
    assert processes_mentioning(str(tmp_path / "logs")) == []


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_interrupting_the_runner_stops_every_process(rcssserver: str, tmp_path: Path, sig: int) -> None:
    fdir = formation_dir(tmp_path)
    logs = tmp_path / "logs"
    start = (
        "{python} -m team start --host {host} --port {port} --team {team} --{mode} --log-dir {log_dir} "
        f"--formation-dir {fdir}"
    )
    proc = subprocess.Popen(
        [sys.executable, "-m", "team.match", "--cycles", "3000", "--realtime", "--log-dir", str(logs),
         "--left", start, "--right", start],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 60
        out = logs / "rcssserver.out"
        while time.monotonic() < deadline:  # interrupt once the left team is partly in
            if out.exists() and "player (DelaunayFC 3) connected" in out.read_text():
                break
            time.sleep(0.1)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130 and "interrupted" in err
    assert processes_mentioning(str(logs)) == []
    assert list(logs.glob("*.rcl"))  # the server closed its logs
