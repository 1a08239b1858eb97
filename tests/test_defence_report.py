"""team/replay/defence.py and scripts/defence_report.py on constructed logs: counts worked out by hand (who
is goal-side, how far the nearest is, how far the carries went), the same log mirrored for side 'r', and the
CLI's one-line errors."""

from __future__ import annotations

from pathlib import Path

import pytest
from script_module import load_script

from team.replay import defence as df
from team.replay import outcomes as oc
from team.replay.rcg import slot_index
from team.replay.synth import SynthLog


def _log(tmp_path: Path, mirror: bool = False) -> Path:
    """r9 carries the ball from x = -10 to -20 along y = 0 (one metre a show, ball 0.5 m ahead of him), then
    r10 takes over for three shows at x = -21..-23, then a free kick stops play. Ours: the goalie at (-50, 0)
    (goal-side, not counted), l2 at (-30, 0) goal-side, l3 at (-5, 6) behind; everybody else at x = 40."""
    s = -1.0 if mirror else 1.0
    g = SynthLog("Other", "DelaunayFC") if mirror else SynthLog("DelaunayFC", "Other")
    us, them = ("r", "l") if mirror else ("l", "r")
    for side in "lr":
        for unum in range(1, 12):
            p = g.players[slot_index(side, unum)]
            p.x, p.y = s * 40.0, s * (-25.0 + 5.0 * unum) * (1 if side == us else 0.5)
    place = {slot_index(us, 1): (-50.0, 0.0), slot_index(us, 2): (-30.0, 0.0), slot_index(us, 3): (-5.0, 6.0)}
    for slot, (x, y) in place.items():
        g.players[slot].x, g.players[slot].y = s * x, s * y
    r9, r10 = slot_index(them, 9), slot_index(them, 10)
    for k in range(11):
        x = -10.0 - k
        g.show(playmode="play_on", ball=(s * (x - 0.5), 0.0, 0.0, 0.0), moves={r9: (s * x, 0.0)})
    for k in range(3):
        x = -21.0 - k
        g.show(ball=(s * (x - 0.5), 0.0, 0.0, 0.0), moves={r10: (s * x, 0.0), r9: (s * 10.0, s * 20.0)})
    g.show(playmode="free_kick_l" if mirror else "free_kick_r", score=(1, 0) if mirror else (0, 1))
    return g.write(tmp_path / "m.rcg")


def _expected_nearest() -> float:
    """l2 at x = -30 against the ball at x - 0.5 for the 14 counted shows (x = -10..-23)."""
    xs = [-10.0 - k for k in range(14)]
    return sum(abs(-30.0 - (x - 0.5)) for x in xs) / len(xs)


@pytest.mark.parametrize("mirror", [False, True])
def test_summary_by_hand(tmp_path: Path, mirror: bool) -> None:
    frames, _, _ = oc.read_frames(_log(tmp_path, mirror))
    s = df.defence_summary((frames[t] for t in sorted(frames)), "r" if mirror else "l")
    assert s.shows == 14
    assert s.goal_side == pytest.approx(1.0)  # l2 only: the goalie is not counted, l3 is behind the ball
    assert s.nearest == pytest.approx(_expected_nearest())
    # l2 comes no nearer the ball than 6.5 m (at x = -23.5): every show is open
    assert s.open_share == pytest.approx(1.0)
    assert s.carries == pytest.approx((10.0, 2.0))  # r9 -10.5 -> -20.5, r10 -21.5 -> -23.5
    assert s.carries_over(5.0) == 1 and s.carries_over(1.0) == 2


def test_their_ball_in_their_half_or_ours_does_not_count(tmp_path: Path) -> None:
    g = SynthLog("DelaunayFC", "Other")
    g.show(playmode="play_on", ball=(10.0, 0.0, 0.0, 0.0), moves={slot_index("r", 9): (10.2, 0.0)})
    g.show(ball=(-10.0, 0.0, 0.0, 0.0), moves={slot_index("l", 6): (-10.2, 0.0)})  # ours on it
    frames, _, _ = oc.read_frames(g.write(tmp_path / "m.rcg"))
    s = df.defence_summary((frames[t] for t in sorted(frames)), "l")
    assert s.shows == 0 and s.carries == ()
    with pytest.raises(ValueError, match="side"):
        df.defence_summary([], "x")


def test_report_prints_the_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dr = load_script("defence_report")
    _log(tmp_path)
    assert dr.main([str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "1 games: against us 1.00 goals, 0.00 shots a game" in out  # the score, not a shot log
    assert f"of ours goal-side 1.00, the nearest of them {_expected_nearest():.1f} m" in out
    assert "none within 5 m in 100%" in out
    assert ">= 5 m 1.0, >= 10 m 1.0" in out


def test_report_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dr = load_script("defence_report")
    assert dr.main([str(tmp_path / "nothing")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("defence_report: ") and "no such file" in err[0]
    _log(tmp_path)
    assert dr.main([str(tmp_path), "--team", "Nobody"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("defence_report: ") and "'Nobody' is not in this game" in err[-1]
    (tmp_path / "bad.rcg").write_text("not a log\n")
    assert dr.main([str(tmp_path / "bad.rcg")]) == 2
    assert capsys.readouterr().err.strip().splitlines()[-1].startswith("defence_report: ")
