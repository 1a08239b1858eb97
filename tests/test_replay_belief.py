"""Belief logs: writer format and buffering, mirroring, and error statistics with errors planted by hand."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from team.replay.__main__ import main
from team.replay.belief import (
    HEADER,
    BeliefWriter,
    Truth,
    belief_path,
    compare_belief,
    compare_beliefs,
    read_belief,
)
from team.replay.rcg import read_rcg, slot_index
from team.replay.synth import SynthLog


def truth_log() -> SynthLog:
    """l7 stands at (0, 0) facing 30 deg; the ball is 5, 15, 30 and 45 m away in turn; a goal pause
    repeats T 4."""
    g = SynthLog("Reds", "Blues")
    g.players[slot_index("l", 7)].body = 30.0
    moves = {slot_index("l", 7): (0.0, 0.0)}
    g.show(playmode="play_on", ball=(5.0, 0.0, 0, 0), moves=moves)
    g.show(ball=(0.0, 15.0, 1.0, 0.0))
    g.show(ball=(-30.0, 0.0, 0, 0))
    g.show(playmode="goal_l", ball=(45.0, 0.0, 0, 0), score=(1, 0))
    g.show(ball=(45.0, 1.0, 0, 0))  # same T, stime 1
    return g


def test_writer_format_and_buffering(tmp_path) -> None:
    w = BeliefWriter(tmp_path / "b", "Reds", 7, flush_every=3)
    w.write(1, 1.0, 2.0, 30.0, 5.0, 0.5, 0.9)
    w.write(2, 1.0, 2.0, 30.0)
    assert w.path.read_text() == HEADER + "\n"  # still buffered
    w.write(3, 1.0, 2.0, 30.0, stoppage=2)
    assert len(w.path.read_text().splitlines()) == 4  # flushed at 3 rows
    w.write(4, 0, 0, 0)
    w.close()
    w.close()
    rows = read_belief(belief_path(tmp_path / "b", "Reds", 7))
    assert rows.shape == (4, 10)
    assert list(rows[0, :8]) == [1, 0, 1.0, 2.0, 30.0, 5.0, 0.5, 0.9]
    assert np.isnan(rows[0, 8:]).all()  # velocity not given
    assert math.isnan(rows[1, 5]) and rows[1, 7] == 0
    assert rows[2, 1] == 2


def test_writer_mirror(tmp_path) -> None:
    with BeliefWriter(tmp_path, "Blues", 3, mirror=True) as w:
        w.write(1, 10.0, -5.0, 30.0, 1.0, 2.0, 1.0, ball_vx=0.5, ball_vy=-0.25)
        w.write(2, 10.0, -5.0, -150.0)
    rows = read_belief(tmp_path / "belief-Blues-3.csv")
    assert list(rows[0, 2:10]) == [-10.0, 5.0, -150.0, -1.0, -2.0, 1.0, -0.5, 0.25]
    assert rows[1, 4] == 30.0


def test_planted_errors(tmp_path) -> None:
    game = read_rcg(truth_log().write(tmp_path / "t.rcg"))
    d = tmp_path / "beliefs"
    with BeliefWriter(d, "Reds", 7) as w:
        # self off by (0.6, 0.8) = 1.0 m everywhere; facing off by 10, -20, 350 (=-10), 0, 5 deg
        # ball errors: 0.5 at 5 m, 2 at 15 m, unknown at 30 m, 3 at 45 m, 4 at 45 m (stime 1)
        # ball velocity errors (ball within 20 m only): 0.2 at 5 m, 0.5 at 15 m; 9 at 45 m is not counted
        w.write(1, 0.6, 0.8, 40.0, 5.5, 0.0, 1.0, ball_vx=0.0, ball_vy=0.2)
        w.write(2, 0.6, 0.8, 10.0, 0.0, 17.0, 0.8, ball_vx=1.3, ball_vy=0.4)
        w.write(3, 0.6, 0.8, 20.0 + 360.0, math.nan, math.nan, 0.0)
        w.write(4, 0.6, 0.8, 30.0, 48.0, 0.0, 0.5, ball_vx=9.0, ball_vy=0.0)
        w.write(4, 0.6, 0.8, 35.0, 45.0, 5.0, 0.5, stoppage=1)
        w.write(99, 0, 0, 0)  # no such show: unmatched
    [r] = compare_beliefs(game, d)
    assert (r.team, r.side, r.unum, r.rows, r.matched) == ("Reds", "l", 7, 6, 5)
    assert r.self_pos.n == 5 and r.self_pos.mean == pytest.approx(1.0)
    assert r.self_pos.p95 == pytest.approx(1.0)
    facing = [10, 20, 10, 0, 5]
    assert r.facing.mean == pytest.approx(np.mean(facing))
    assert r.facing.p95 == pytest.approx(np.percentile(facing, 95))
    assert r.ball_known == pytest.approx(4 / 5)
    assert r.ball["0-10"].n == 1 and r.ball["0-10"].mean == pytest.approx(0.5)
    assert r.ball["10-20"].mean == pytest.approx(2.0)
    assert r.ball["20-40"].n == 0 and math.isnan(r.ball["20-40"].mean)
    assert r.ball["40+"].n == 2 and r.ball["40+"].mean == pytest.approx(3.5)
    assert r.ball_vel.n == 2 and r.ball_vel.mean == pytest.approx(0.35)


def test_side_literal_and_bad_files(tmp_path) -> None:
    game = read_rcg(truth_log().write(tmp_path / "t.rcg"))
    truth = Truth(game)
    with BeliefWriter(tmp_path, "l", 7) as w:
        w.write(1, 0.0, 0.0, 30.0)
    assert compare_belief(truth, tmp_path / "belief-l-7.csv").self_pos.mean == 0.0
    with BeliefWriter(tmp_path, "Greens", 7) as w:
        w.write(1, 0.0, 0.0, 30.0)
    with pytest.raises(ValueError, match="did not play"):
        compare_belief(truth, tmp_path / "belief-Greens-7.csv")
    bad = tmp_path / "belief-Reds-2.csv"
    bad.write_text(HEADER + "\n1,0,1,2\n")
    with pytest.raises(ValueError, match=r"belief-Reds-2\.csv:2: expected 10 columns"):
        read_belief(bad)
    with pytest.raises(ValueError, match="no belief"):
        compare_beliefs(game, tmp_path / "empty")


def test_cli_belief(tmp_path, capsys) -> None:
    log = truth_log().write(tmp_path / "t.rcg")
    with BeliefWriter(tmp_path / "b", "Reds", 7) as w:
        w.write(1, 0.6, 0.8, 30.0, 5.0, 0.0, 1.0)
    assert main(["belief", str(log), str(tmp_path / "b"), "--json"]) == 0
    [doc] = json.loads(capsys.readouterr().out)
    assert doc["self_pos"]["mean"] == 1.0 and doc["ball"]["0-10"]["mean"] == 0.0
    assert main(["belief", str(log), str(tmp_path / "b")]) == 0
    assert "l7" in capsys.readouterr().out
    assert main(["belief", str(log), str(tmp_path / "nothing")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
