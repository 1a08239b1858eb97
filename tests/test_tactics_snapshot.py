"""snapshot_from_world: the tactics' snapshot of a WorldModel fed with an exact fullstate (both sides)."""

from __future__ import annotations

import pytest

from team import messages as m
from team.tactics import Snapshot, decide_with_ball, snapshot_from_world
from team.world import WorldModel


def fsp(side, unum, x, y, goalie=False, ptype=0, body=0.0):
    return m.FullStatePlayer(side, unum, goalie, ptype, x, y, 0.1, -0.2, body, 0.0, None, None, None, None,
                             8000.0, 1.0, 1.0, 130600.0, "", "")


@pytest.mark.parametrize("side", ["l", "r"])
def test_snapshot_from_fullstate_world(side):
    k = 1.0 if side == "l" else -1.0  # absolute -> our frame is a 180 degree rotation for the right side
    other = "r" if side == "l" else "l"
    wm = WorldModel("Us", side=side, unum=10)
    players = [fsp(side, 10, k * 10.0, k * -5.0, body=0.0 if side == "l" else 180.0),
               fsp(side, 9, k * 20.0, k * 3.0),
               fsp(other, 1, k * 50.0, 0.0, goalie=True),
               fsp(other, 4, k * 30.0, k * -8.0)]
    ball = (k * 10.5, k * -5.0, 0.0, 0.0)
    fs = m.FullState(7, "play_on", "high", "normal", {}, None, (0, 0), ball, players)
    wm.update_fullstate(fs)
    s = snapshot_from_world(wm)
    assert isinstance(s, Snapshot)
    assert (s.x, s.y, s.ball_x, s.ball_y) == pytest.approx((10.0, -5.0, 10.5, -5.0))
    assert s.body == pytest.approx(0.0) and s.unum == 10 and s.play_mode == "play_on"
    (t,) = s.teammates
    assert (t.unum, t.x, t.y) == (9, pytest.approx(20.0), pytest.approx(3.0))
    assert (t.vx, t.vy) == pytest.approx((k * 0.1, k * -0.2)) and t.conf == pytest.approx(1.0, abs=0.01)
    opp = {o.unum: o for o in s.opponents}
    assert opp[1].goalie and not opp[4].goalie and opp[4].x == pytest.approx(30.0)
    assert s.offside_line == pytest.approx(30.0)  # second-last opponent
    a = decide_with_ball(s)
    assert a.kind in ("pass", "through", "dribble", "shoot", "clear", "hold")
