"""scripts/vision_report.py: the view-cone share on a constructed log (the ball ahead, behind, and beside
but looked at over the shoulder), the search runs of a constructed DEBUG log, and its CLI errors."""

from __future__ import annotations

from pathlib import Path

import pytest
from script_module import load_script

from team.replay.rcg import read_rcg, slot_index
from team.replay.synth import SynthLog


def _log(tmp_path: Path) -> Path:
    """Ball at (30, 0); l7 5 m behind it facing it, l8 15 m beyond it facing away, l6 8 m beside it with
    body 0 and neck -90 (the head towards the ball); everybody else far away (the 40+ m bin). Synth logs
    give every player a 90 deg view."""
    g = SynthLog("DelaunayFC", "Other")
    for unum in range(1, 12):
        g.players[slot_index("l", unum)].x, g.players[slot_index("l", unum)].y = -50.0, -30.0 + 5.0 * unum
    for slot, (x, y, neck) in {slot_index("l", 7): (25.0, 0.0, 0.0), slot_index("l", 8): (45.0, 0.0, 0.0),
                               slot_index("l", 6): (30.0, 8.0, -90.0)}.items():
        g.players[slot].x, g.players[slot].y, g.players[slot].neck = x, y, neck
    g.show(playmode="play_on", ball=(30.0, 0.0, 0.0, 0.0))
    for _ in range(9):
        g.show()
    return g.write(tmp_path / "m.rcg")


def test_ball_in_view_by_role_and_distance(tmp_path: Path) -> None:
    vr = load_script("vision_report")
    frames = read_rcg(_log(tmp_path))
    total, inside = vr.ball_in_view(frames, "l")
    assert total["midfielder", "3-10"] == 20 and inside["midfielder", "3-10"] == 20  # l7 and l6 (neck)
    assert total["midfielder", "10-20"] == 10 and inside["midfielder", "10-20"] == 0  # l8 faces away
    assert total["goalie", "40+"] == 10 and inside["goalie", "40+"] == 10  # at (-50, -25) facing +x


def test_search_runs_from_a_debug_log() -> None:
    vr = load_script("vision_report")
    lines = [f"2026-12-21 17:23:39,384 DelaunayFC-2 DEBUG team.agent: {mode} 2 cycle {c} pos (1.0, -2.0) "
             f"ball {ball}: {act} (turn 60)"
             for mode, c, ball, act in [("play_on", 1, "None", "search"), ("play_on", 2, "None", "search"),
                                        ("play_on", 3, "None", "search"), ("play_on", 5, "None", "search"),
                                        ("play_on", 6, "(3.0, 4.0)", "formation"),
                                        ("play_on", 7, "None", "search"), ("play_on", 8, "None", "search"),
                                        ("kick_in_l", 9, "None", "search")]]
    lines.insert(2, "2026-12-21 17:23:39,400 DelaunayFC-2 INFO team.agent: play_on 2 at (1.0, 2.0): pass")
    cycles = vr.search_cycles(lines)
    assert cycles == [1, 2, 3, 5, 7, 8]
    assert vr.search_runs(cycles) == [(1, 3), (5, 1), (7, 2)]


def test_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    vr = load_script("vision_report")
    rcg = _log(tmp_path)
    # l7 searches cycles 1..4 with the ball 5 m away: one near run of 4
    (tmp_path / "DelaunayFC-7.log").write_text("".join(
        f"x DEBUG team.agent: play_on 7 cycle {c} pos (0.0, 0.0) ball None: search (turn 60)\n"
        for c in range(1, 5)))
    assert vr.main([str(rcg)]) == 0
    out = capsys.readouterr().out
    assert "midfielder: 3-10 m 100 %  10-20 m 0 %" in out
    assert "1 DEBUG player logs: 4 search cycles" in out and "within 15 m: 1, median 4 cycles" in out
    assert vr.main([str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "none" in err[-1]


def test_the_debug_pattern_reads_the_agents_own_line(caplog: pytest.LogCaptureFixture) -> None:
    """vision_report parses team.agent's DEBUG line: a searching agent's real log line is found (the
    pattern and the agent's format string live in two files)."""
    import logging

    from team.agent import Agent, View

    class Still:
        def positions(self, ball: tuple[float, float]) -> list[tuple[float, float]]:
            return [(-35.0, -12.0)] * 11

    vr = load_script("vision_report")
    agent = Agent({"before_kick_off": Still(), "normal": Still()}, unum=2, positioning_only=False)
    with caplog.at_level(logging.DEBUG, logger="team.agent"):
        agent.decide_view(View("play_on", "l", -35.0, -12.0, 0.0, 0.0, 0.0, 0.0, None, (0.0, 0.0), time=77))
    lines = [f"x DEBUG team.agent: {r.getMessage()}" for r in caplog.records if r.name == "team.agent"]
    assert vr.search_cycles(lines) == [77]
