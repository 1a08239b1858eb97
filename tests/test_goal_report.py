"""scripts/goal_report.py on the reference helios-vs-helios half: goals traced to their shots."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from script_module import load_script

from team.replay.rcg import read_rcg
from team.replay.stats import match_stats


def _report():
    return load_script("goal_report")


def test_each_conceded_goal_is_traced_to_a_shot_on_target(shared_dir: Path) -> None:
    """Independent counts: the goals against each side equal the stats module's (score changes in the rcg and
    the referee's calls in the rcl); each shot comes before its goal, from in front of the conceding goal,
    and the ball's straight path from the shot's show crosses that goal line between the posts."""
    gr = _report()
    rcg = shared_dir / "reference" / "matches" / "helios-vs-helios-synch-half.rcg.gz"
    st = match_stats(rcg, rcg.with_name("helios-vs-helios-synch-half.rcl.gz"), strict=False)
    against_l, against_r = gr.goal_report(rcg, "l"), gr.goal_report(rcg, "r")
    assert len(against_l) == st.right.goals == 2 and len(against_r) == st.left.goals == 0
    frames = {f.time: f for f in read_rcg(rcg, strict=False) if not f.stime}
    for r in against_l:
        assert r.time - gr.LOOKBACK < r.shot_time < r.time
        assert 0.0 < r.distance < 30.0 and r.speed > 1.5
        a, b = frames[r.shot_time], frames[r.shot_time + 1]
        assert (a.ball[0], a.ball[1]) == pytest.approx(r.shot)  # the left side's frame is the rcg's
        dx, dy = b.ball[0] - a.ball[0], b.ball[1] - a.ball[1]
        assert dx < 0.0 and abs(a.ball[1] + dy / dx * (-52.5 - a.ball[0])) < 7.01 + 0.5
        assert r.closest >= 0.0 and math.isfinite(r.defender)
        # goal-side count by brute force over the left side's field players (slots 1..10 of the show)
        d_ball = math.hypot(a.ball[0] + 52.5, a.ball[1])
        brute = sum(math.hypot(a.pos[i][0] + 52.5, a.pos[i][1]) < d_ball for i in range(1, 11))
        assert r.goal_side == brute and 0 <= r.goal_side <= 10


def test_bad_input_is_one_line_and_exit_code_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    gr = _report()
    assert gr.main([str(tmp_path / "nope.rcg")]) == 2
    assert gr.main([str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("goal_report: ") for line in err)
    with pytest.raises(ValueError, match="side"):
        gr.goal_report(tmp_path / "x.rcg", "x")
