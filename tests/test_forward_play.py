"""Forward play (team.replay.forward) on hand-built frames: passes and the shape ahead of the ball counted by
the module's stated rules, the same game seen from the other side counted alike."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from team.replay import forward as fw
from team.replay.outcomes import Frame, Touch

US, THEM = "Us", "Them"


def _game(players: dict, ball: tuple[float, float], touches: list[tuple[int, str, int]], n: int = 12,
          modes: dict[int, str] | None = None, ball_at: dict[int, tuple[float, float]] | None = None,
          at: dict[int, dict] | None = None) -> tuple[list[Touch], dict[int, Frame]]:
    """Frames 100..100+n-1 with `players` ((side, unum) -> (x, y)), overridden per cycle by `at`."""
    modes, ball_at, at = modes or {}, ball_at or {}, at or {}
    frames = {t: Frame(t, modes.get(t, "play_on"), ball_at.get(t, ball), {**players, **at.get(t, {})})
              for t in range(100, 100 + n)}
    return [Touch(t, team, u) for t, team, u in touches], frames


def _mirror(touches: list[Touch], frames: dict[int, Frame]) -> tuple[list[Touch], dict[int, Frame]]:
    """The same game with the sides swapped: l <-> r, every coordinate negated."""
    flip = {"l": "r", "r": "l"}
    return touches, {t: Frame(t, f.playmode, (-f.ball[0], -f.ball[1]),
                              {(flip[s], u): (-x, -y) for (s, u), (x, y) in f.players.items()})
                     for t, f in frames.items()}


BASE = {("r", 1): (50.0, 0.0), ("r", 2): (30.0, 10.0)}  # their goalie, and a defender: the line at x = 30


def test_a_pass_forward_is_counted_forward() -> None:
    players = {**BASE, ("l", 7): (10.0, 0.0), ("l", 9): (20.0, 0.0)}
    touches, frames = _game(players, (10.0, 0.0), [(100, US, 7), (105, US, 9), (108, THEM, 2)],
                            ball_at={105: (20.0, 0.0)})
    s = fw.forward_play(touches, frames, US, "l")
    # two touches from the band followed by another player's (7 -> 9, 9 -> their 2); one of them a pass
    assert (s.touches, s.passes, s.forward, s.back) == (2, 1, 1, 0)


def test_a_pass_back_and_a_sideways_one() -> None:
    players = {**BASE, ("l", 7): (10.0, 0.0), ("l", 4): (6.0, 5.0), ("l", 5): (8.0, -12.0)}
    touches, frames = _game(players, (10.0, 0.0), [(100, US, 7), (103, US, 4), (106, US, 5)],
                            ball_at={103: (6.0, 5.0)})
    s = fw.forward_play(touches, frames, US, "l")
    # 7 -> 4 went 4 m back; 4 -> 5 went 2 m forward: neither threshold; 5's touch has no next one
    assert (s.passes, s.forward, s.back) == (2, 0, 1)


def test_the_same_players_next_touch_is_a_dribble_not_a_pass() -> None:
    players = {**BASE, ("l", 7): (10.0, 0.0)}
    touches, frames = _game(players, (10.0, 0.0), [(100, US, 7), (103, US, 7), (106, THEM, 2)],
                            at={103: {("l", 7): (16.0, 0.0)}}, ball_at={103: (16.0, 0.0)})
    s = fw.forward_play(touches, frames, US, "l")
    assert (s.touches, s.passes) == (1, 0)  # only the last touch before the other side's counts


def test_a_stoppage_between_the_touches_is_no_pass() -> None:
    players = {**BASE, ("l", 7): (10.0, 0.0), ("l", 9): (20.0, 0.0)}
    touches, frames = _game(players, (10.0, 0.0), [(100, US, 7), (105, US, 9)], modes={102: "kick_in_l"})
    s = fw.forward_play(touches, frames, US, "l")
    assert (s.touches, s.passes) == (1, 0)


@pytest.mark.parametrize("bx", [-0.5, 26.25, 40.0])
def test_touches_outside_the_band_are_not_counted(bx: float) -> None:
    players = {**BASE, ("l", 7): (bx, 0.0), ("l", 9): (bx + 8.0, 0.0)}
    touches, frames = _game(players, (bx, 0.0), [(100, US, 7), (105, US, 9)])
    assert fw.forward_play(touches, frames, US, "l").touches == 0


def test_the_players_ahead_by_zone_and_free() -> None:
    # ball at 10, their line at 30: 28 on the line (2 m), 24 between (6 m), 16 near the ball (14 m), 12 not
    # ahead (< 3 m); their defender at (30, 10) is within 5 m of the one at (27.5, 8) only
    players = {**BASE, ("l", 7): (10.0, 0.0), ("l", 9): (27.5, 8.0), ("l", 10): (24.0, -10.0),
               ("l", 11): (16.0, 0.0), ("l", 8): (12.0, 5.0)}
    touches, frames = _game(players, (10.0, 0.0), [(100, US, 7), (104, THEM, 2)])
    s = fw.forward_play(touches, frames, US, "l")
    assert s.touches == 1 and s.passes == 0
    assert s.ahead == {"line": 1, "between": 1, "near ball": 1}
    assert s.free == {"line": 0, "between": 1, "near ball": 1}


@pytest.mark.parametrize(("gap", "zone"), [(0.0, "line"), (2.99, "line"), (3.0, "between"), (9.99, "between"),
                                           (10.0, "near ball"), (-1.0, "line")])
def test_zone_edges(gap: float, zone: str) -> None:
    assert fw.zone_of(gap) == zone


@settings(max_examples=60, deadline=None)
@given(xs=st.lists(st.tuples(st.floats(-50, 50), st.floats(-33, 33)), min_size=6, max_size=6),
       order=st.lists(st.sampled_from([(US, 7), (US, 9), (US, 10), (THEM, 2), (THEM, 3)]), min_size=2,
                      max_size=8))
def test_the_other_sides_view_counts_alike(xs: list[tuple[float, float]],
                                           order: list[tuple[str, int]]) -> None:
    """Oracle: the same game with the sides swapped and the pitch turned round gives the same counts."""
    names = [("l", 7), ("l", 9), ("l", 10), ("r", 1), ("r", 2), ("r", 3)]
    players = dict(zip(names, xs, strict=True))
    side_of = {US: "l", THEM: "r"}
    seq = [(100 + 2 * i, team, u) for i, (team, u) in enumerate(order)]
    ball_at = {t: players[(side_of[team], u)] for t, team, u in seq}
    touches, frames = _game(players, (0.0, 0.0), seq, n=2 * len(seq) + 2, ball_at=ball_at)
    a = fw.forward_play(touches, frames, US, "l")
    mt, mf = _mirror(touches, frames)
    b = fw.forward_play(mt, mf, US, "r")
    assert (a.touches, a.passes, a.forward, a.back, a.ahead, a.free) == (
        b.touches, b.passes, b.forward, b.back, b.ahead, b.free)


def test_bad_side() -> None:
    with pytest.raises(ValueError, match="side"):
        fw.forward_play([], {}, US, "x")


def test_pooling_adds_every_count() -> None:
    a, b = fw.ForwardStats(3, 2, 1, 0), fw.ForwardStats(1, 1, 0, 1)
    a.ahead["line"], b.ahead["line"], b.free["between"] = 2, 3, 1
    a.add(b)
    assert (a.touches, a.passes, a.forward, a.back, a.ahead["line"], a.free["between"]) == (4, 3, 1, 1, 5, 1)
