"""The player's I/O loop driven by recorded server messages through a fake connection (no socket)."""

from __future__ import annotations

import subprocess
import sys
from collections import deque
from pathlib import Path

import pytest

from team.parse import parse
from team.player import CycleTimer, PlayerExit, PlayerLoop

SENSE = (
    "(sense_body {t} (view_mode high normal) (stamina 8000 1 130600) (speed 0 0) (head_angle 0) (kick 0) "
    "(dash 0) (turn 0) (say 0) (turn_neck 0) (catch 0) (move 0) (change_view 0) (change_focus 0) "
    "(arm (movable 0) (expires 0) (target 0 0) (count 0)) (focus (target none) (count 0)) "
    "(tackle (expires 0) (count 0)) (collision none) (foul (charged 0) (card none)) (focus_point 0 0))"
)
SEE = "(see {t} ((f c) 10 0 0 0) ((g r) 62.8 0) ((f r t) 70.8 -29) ((f r b) 70.8 29) ((b) 10 0 0 0))"


class FakeConn:
    """Hands out queued datagrams; ``None`` entries stand for a receive timeout."""

    def __init__(self, script: list[str | None]) -> None:
        self.queue: deque[str | None] = deque(script)
        self.sent: list[str] = []

    def recv(self, timeout: float | None = None) -> str | None:
        if not self.queue:
            return None
        return self.queue.popleft()

    def send(self, *cmds: str) -> None:
        self.sent.append("".join(cmds))


class CountingAgent:
    def __init__(self) -> None:
        self.calls = 0

    def decide(self, world: object) -> list[str]:
        self.calls += 1
        return [f"(turn {self.calls})"]


def make_loop(script: list[str | None], synch: bool) -> tuple[PlayerLoop, FakeConn, CountingAgent]:
    from team.world.world_model import WorldModel

    conn = FakeConn(script)
    agent = CountingAgent()
    loop = PlayerLoop(conn, WorldModel("T", side="l", unum=2), agent, parse, synch=synch, server_timeout=0.3)
    return loop, conn, agent


def run_until_silent(loop: PlayerLoop) -> None:
    with pytest.raises(PlayerExit) as info:
        loop.run()
    assert info.value.status == 0 and "silent" in str(info.value)


def test_synch_mode_answers_each_think_with_one_datagram_ending_in_done() -> None:
    script = []
    for t in range(1, 4):
        script += [SENSE.format(t=t), SEE.format(t=t), "(think)", None]  # None: the gap to the next cycle
    loop, conn, _ = make_loop(script, synch=True)
    run_until_silent(loop)
    assert conn.sent == ["(turn 1)(done)", "(turn 2)(done)", "(turn 3)(done)"]
    assert loop.world.time == 3


def test_a_backlog_of_thinks_is_answered_once() -> None:
    script = [SENSE.format(t=1), "(think)", SENSE.format(t=2), "(think)", SENSE.format(t=3), "(think)"]
    loop, conn, _ = make_loop(script, synch=True)
    # the first think is handled with everything else already queued: one decision on the newest state
    run_until_silent(loop)
    assert conn.sent == ["(turn 1)(done)"]
    assert loop.world.time == 3


def test_realtime_mode_decides_once_per_sense_body_after_the_see() -> None:
    script = [
        SENSE.format(t=1),
        SEE.format(t=1),
        None,
        SENSE.format(t=2),
        None,
        SENSE.format(t=3),
        SEE.format(t=3),
    ]
    loop, conn, _ = make_loop(script, synch=False)
    run_until_silent(loop)
    # cycle 1: sense_body + see drained together -> one decision; cycle 2 (no see): one; cycle 3: one
    assert conn.sent == ["(turn 1)", "(turn 2)", "(turn 3)"]


def test_think_switches_a_realtime_player_to_synch() -> None:
    loop, conn, _ = make_loop([SENSE.format(t=1), "(think)"], synch=False)
    run_until_silent(loop)
    assert loop.synch
    assert conn.sent[-1].endswith("(done)")


def test_unparsable_and_error_messages_do_not_stop_the_loop() -> None:
    loop, conn, _ = make_loop(["(garbage", "(error illegal_command_form)", SENSE.format(t=1), "(think)"],
                                  synch=True)  # fmt: skip
    run_until_silent(loop)
    assert loop.errors == 1 and conn.sent == ["(turn 1)(done)"]


def test_cycle_timer_summary_and_dump(tmp_path: Path) -> None:
    import numpy as np

    t = CycleTimer()
    for i in range(100):
        t.add(i / 1000.0, i / 1000.0, (i + 1) / 1000.0 if i else None)
    text = t.summary()
    assert "cycles=100" in text and "cpu_mean_ms=49.5000" in text and "cpu_p99_ms=98.0000" in text
    t.dump(tmp_path / "x.timing")
    rows = np.fromfile(tmp_path / "x.timing").reshape(-1, 3)
    assert rows.shape == (100, 3) and np.isnan(rows[0, 2]) and rows[1, 2] == pytest.approx(0.002)


def test_cli_errors_are_one_line(tmp_path: Path) -> None:
    bad = tmp_path / "team.yaml"
    bad.write_text("team: x\nfoo: 1\n")
    for cmd in (["team.player", "--config", str(bad)], ["team", "start", "--config", str(bad)]):
        proc = subprocess.run([sys.executable, "-m", *cmd], capture_output=True, text=True, timeout=60)
        assert proc.returncode == 2
        assert proc.stderr.count("\n") == 1 and "unknown field 'foo'" in proc.stderr, proc.stderr
