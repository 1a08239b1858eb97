"""scripts/goalie_replay.py on the reference helios-vs-helios half: the replay's bookkeeping checked against
its own direct evaluation (a goalie who only coasts from the kick is the real one), and its CLI errors."""

from __future__ import annotations

from pathlib import Path

import pytest
from script_module import load_script

from team.replay.rcg import read_rcg


def _rcg(shared_dir: Path) -> Path:
    return shared_dir / "reference" / "matches" / "helios-vs-helios-synch-half.rcg.gz"


def test_a_coasting_goalie_replayed_from_the_kick_is_the_real_one(shared_dir: Path) -> None:
    """lead 0 and a policy that only coasts ("(turn 0)"): the simulated state is the real state one coasting
    step on, so both verdicts agree for every conceded shot; the guard policy itself is asked once a cycle."""
    gr, rp = load_script("goal_report"), load_script("goalie_replay")
    rcg = _rcg(shared_dir)
    frames = {f.time: f for f in read_rcg(rcg, strict=False) if not f.stime}
    rows = gr.goal_report(rcg, "l")
    assert rows
    for r in rows:
        res = rp.replay(frames, r.shot_time, "l", 0, step=lambda *a: "(turn 0)")
        assert res is not None and res[0] == res[1]
        kinds = rp.Counter()
        assert rp.replay(frames, r.shot_time, "l", 12, kinds=kinds) is not None
        assert sum(kinds.values()) == 13 and set(kinds) <= {"dash", "turn"}


def test_apply_moves_like_the_body_model() -> None:
    rp = load_script("goalie_replay")
    x, y, vx, vy, body = rp.apply("(dash 100 0)", (0.0, 0.0, 0.0, 0.0, 90.0))
    assert body == 90.0
    assert (x, y) == pytest.approx((0.0, 0.6 * 1.0)) and (vx, vy) == pytest.approx((0.0, 0.6 * 0.4))
    assert rp.apply("(turn 60)", (0.0, 0.0, 0.0, 0.0, 0.0))[4] == pytest.approx(60.0)
    assert rp.apply("(kick 50 0)", (1.0, 2.0, 0.5, 0.0, 10.0)) == pytest.approx((1.5, 2.0, 0.2, 0.0, 10.0))


def test_cli_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rp = load_script("goalie_replay")
    assert rp.main([str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "none" in err[0]
    with pytest.raises(SystemExit):
        rp.main(["--lead", "-3", str(tmp_path)])
    assert "--lead must be >= 0" in capsys.readouterr().err
