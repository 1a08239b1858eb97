"""A side's restarts from a game log (team/replay/restarts.py) and their table in scripts/attack_report.py."""

from __future__ import annotations

from pathlib import Path

import pytest
from script_module import load_script

from team.replay import outcomes as oc
from team.replay import restarts as rs
from team.replay.outcomes import Frame, Touch


def _frames(spans: list[tuple[str, int, float]]) -> dict[int, Frame]:
    """Consecutive shows from t = 1: (play mode, how many shows, ball x) per span."""
    out, t = {}, 1
    for mode, n, x in spans:
        for _ in range(n):
            out[t] = Frame(t, mode, (x, 0.0), {})
            t += 1
    return out


def test_restarts_by_hand() -> None:
    """kick_off_l 1-3, play_on 4-10, free_kick_r 11-12, play_on 13-19, goal_kick_l 20-55, play_on 56-59,
    kick_in_l 60-62 ending in drop_ball, free_kick_l 70-71 at x = 20 (the rcg's; side r sees -20)."""
    fr = _frames([("kick_off_l", 3, 0.0), ("play_on", 7, 0.0), ("free_kick_r", 2, 10.0),
                  ("play_on", 7, 0.0), ("goal_kick_l", 36, -47.0), ("play_on", 4, 0.0),
                  ("kick_in_l", 3, -30.0), ("drop_ball", 1, -30.0), ("play_on", 6, 0.0),
                  ("free_kick_l", 2, 20.0), ("play_on", 40, 0.0)])
    touches = [Touch(3, "A", 9), Touch(5, "A", 7), Touch(8, "B", 4), Touch(12, "B", 2), Touch(14, "A", 3),
               Touch(40, "A", 1), Touch(57, "B", 9), Touch(71, "A", 5), Touch(90, "B", 3), Touch(110, "B", 3)]
    a = rs.restarts(fr, touches, "A", "l")
    assert [(r.kind, r.began, r.kicked, r.first_theirs, r.lost) for r in a] == [
        ("kick_off", 1, 3, False, True), ("goal_kick", 20, 55, True, True),
        ("free_kick", 70, 71, True, True)]  # the touch at 71 is the kick itself
    assert a[0].zone == "centre" and a[1].zone == "own half" and a[2].zone == "their half"
    assert a[1].waited == 35 and a[1].x == -47.0
    assert rs.restarts(fr, touches, "A", "l", window=10)[2].lost is False  # B's touch at 90 is 19 later
    b = rs.restarts(fr, touches, "B", "r")
    assert [(r.kind, r.kicked, r.x, r.zone, r.first_theirs, r.lost) for r in b] == [
        ("free_kick", 12, -10.0, "own half", True, True)]
    rows = {(r.kind, r.zone): r for r in rs.by_kind(a)}
    assert rows[("all", "")].n == 3 and rows[("all", "")].lost == 1.0
    assert rows[("goal_kick", "own half")].slow == 1.0 and rows[("kick_off", "centre")].slow == 0.0
    assert rows[("all", "")].first_theirs == pytest.approx(2 / 3)


def test_the_kick_is_the_restarts_last_show_on_the_reference_half(shared_dir: Path) -> None:
    """Against the server's own logs (helios vs helios): the taker's side touches the ball (rcl kick within
    1.3 m, oc.find_touches) at the last show of every restart but a goal kick, and within its span for a
    goal kick (the ball is kicked before it leaves the area); each restart is followed by play_on."""
    rcg = shared_dir / "reference" / "matches" / "helios-vs-helios-synch-half.rcg.gz"
    frames, left, right = oc.read_frames(rcg)
    sides = {left: "l", right: "r"}
    rcl = rcg.with_name("helios-vs-helios-synch-half.rcl.gz")
    touches = oc.find_touches(oc.read_contacts(rcl), frames, sides)
    total = 0
    for team, side in sides.items():
        got = rs.restarts(frames, touches, team, side)
        total += len(got)
        for r in got:
            mine = {t.time for t in touches if t.team == team}
            assert frames[r.kicked + 1].playmode == "play_on"
            if r.kind == "goal_kick":
                assert any(r.began <= t <= r.kicked for t in mine), r
            else:
                assert r.kicked in mine, r
    assert total >= 10


def test_the_report_prints_both_sides_restarts(shared_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """attack_report's restart tables: one per side, whose 'all' row counts that side's restarts."""
    ar = load_script("attack_report")
    rcg = shared_dir / "reference" / "matches" / "helios-vs-helios-synch-half.rcg.gz"
    assert ar.main([str(rcg), "--team", "HELIOS_A"]) == 0
    out = capsys.readouterr().out
    rep = ar.read_match(*ar.match_files(str(rcg)), "HELIOS_A")
    assert f"HELIOS_A: restarts ({len(rep.our_restarts)})" in out
    assert f"opponents: restarts ({len(rep.their_restarts)})" in out
