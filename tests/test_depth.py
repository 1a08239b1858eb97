"""Attacking depth by ball band (team/replay/depth.py), on frames built by hand."""

from __future__ import annotations

import pytest

from team.replay.depth import depth_by_band
from team.replay.outcomes import Frame


def frame(ball, ours, theirs, side="l", mode="play_on", t=1) -> Frame:
    """A show with our players on `side` and theirs on the other (positions as given, absolute)."""
    other = "r" if side == "l" else "l"
    players = {(side, i + 1): p for i, p in enumerate(ours)}
    players.update({(other, i + 1): p for i, p in enumerate(theirs)})
    return Frame(t, mode, ball, players)


def mirrored(ball, ours, theirs):
    """The same situation seen from the right side: x negated, our team on 'r'."""
    flip = lambda ps: [(-x, y) for x, y in ps]  # noqa: E731
    return frame((-ball[0], ball[1]), flip(ours), flip(theirs), side="r")


OURS = [(-50.0, 0.0), (-45.0, 0.0), (-30.0, 3.0), (-10.0, 5.0)]
THEIRS = [(50.0, 0.0), (3.0, 0.0), (1.0, 2.0), (-38.0, 1.0)]


def test_one_show_by_hand() -> None:
    # ball at -40: their second-last is at x = 3 (the goalie at 50 is last): line 3; our top -10; ours at
    # least 5 m ahead of the ball (x >= -35): -30 and -10
    (row,) = depth_by_band([frame((-40.0, 0.0), OURS, THEIRS)], "l")
    assert (row.lo, row.hi, row.n) == (-52.5, -37.5, 1)
    assert (row.their_line, row.our_top, row.ahead) == (3.0, -10.0, 2.0)


def test_the_right_side_is_measured_in_its_own_frame() -> None:
    (a,) = depth_by_band([frame((-40.0, 0.0), OURS, THEIRS)], "l")
    (b,) = depth_by_band([mirrored((-40.0, 0.0), OURS, THEIRS)], "r")
    assert a == b


def test_bands_average_and_skip_stoppages() -> None:
    f1 = frame((-40.0, 0.0), OURS, THEIRS)
    f2 = frame((-39.0, 0.0), [(x + 2.0, y) for x, y in OURS], THEIRS, t=2)
    stop = frame((-40.0, 0.0), [(40.0, 0.0)], THEIRS, mode="free_kick_r", t=3)
    (row,) = depth_by_band([f1, f2, stop], "l")
    assert row.n == 2 and row.our_top == pytest.approx(-9.0) and row.their_line == 3.0
    assert depth_by_band([stop], "l") == []
    with pytest.raises(ValueError, match="side"):
        depth_by_band([f1], "x")


def test_the_line_is_never_behind_the_ball_or_halfway_and_the_ends_fall_in_the_end_bands() -> None:
    ahead = frame((20.0, 0.0), OURS, [(50.0, 0.0), (10.0, 0.0)])  # ball beyond their second-last
    own = frame((-30.0, 0.0), OURS, [(50.0, 0.0), (-10.0, 0.0)])  # nobody is offside in his own half
    out = frame((53.0, 0.0), OURS, THEIRS)  # the ball just over their goal line, still in play_on
    rows = {r.lo: r for r in depth_by_band([ahead, own, out], "l")}
    assert rows[7.5].their_line == 20.0 and rows[-37.5].their_line == 0.0
    assert rows[37.5].n == 1 and rows[37.5].their_line == 53.0


def test_support_in_attack_by_hand() -> None:
    from team.replay.depth import support_in_attack

    # left holds the ball at (30, 0): its 9 at the ball, 10 at (40, 5) (near, ahead), 11 at (25, -20)
    # (neither near nor ahead, beyond x = 20), 7 at (10, 0) (near? 20 m: no), goalie at -50 ignored
    ours = [(-50.0, 0.0), (10.0, 0.0), (30.3, 0.0), (40.0, 5.0), (25.0, -20.0)]
    unums = (1, 7, 9, 10, 11)
    theirs = [(50.0, 0.0)]

    def show(t: int, ball: tuple[float, float], side: str = "l", mode: str = "play_on") -> Frame:
        flip = 1.0 if side == "l" else -1.0
        players = {(side, u): (flip * x, flip * y) for u, (x, y) in zip(unums, ours, strict=True)}
        players.update({("r" if side == "l" else "l", 1): (flip * theirs[0][0], 0.0)})
        return Frame(t, mode, (flip * ball[0], flip * ball[1]), players)

    row = support_in_attack([show(1, (30.0, 0.0)), show(2, (30.0, 0.0), mode="free_kick_l")], "l")
    assert (row.n, row.near, row.ahead, row.beyond) == (1, 2.0, 1.0, 3.0)
    # the same seen from the right side, and a show with the ball short of x = 20 that does not count
    assert support_in_attack([show(1, (30.0, 0.0), side="r")], "r") == row
    assert support_in_attack([show(1, (15.0, 0.0))], "l").n == 0
    # the other side holding the ball: nothing of ours counts
    assert support_in_attack([show(1, (30.0, 0.0))], "r").n == 0
