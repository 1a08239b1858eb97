"""Getting open (team.tactics.get_open): the lane race against a brute force along the ball's path, and the
spot's properties."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from team.tactics import get_open as go

coord = st.floats(-40.0, 40.0)


def brute_margin(b: tuple[float, float], p: tuple[float, float], o: tuple[float, float]) -> float:
    """min over the ball's path q(s), s in [0, |p - b|], of |o - q| - REACH - LANE_RATIO s (sampled)."""
    length = math.hypot(p[0] - b[0], p[1] - b[1])
    s = np.linspace(0.0, length, 20001)
    qx = b[0] + (p[0] - b[0]) * s / length
    qy = b[1] + (p[1] - b[1]) * s / length
    return float(np.min(np.hypot(o[0] - qx, o[1] - qy) - go.REACH - go.LANE_RATIO * s))


@settings(max_examples=300, deadline=None)
@given(coord, coord, coord, coord, coord, coord)
def test_lane_margin_is_the_least_margin_along_the_path(bx, by, px, py, ox, oy) -> None:
    """The closed form equals the brute force for an opponent ahead of the kicker (capped at LANE_CAP)."""
    length = math.hypot(px - bx, py - by)
    assume(length > 1.0)
    assume((ox - bx) * (px - bx) + (oy - by) * (py - by) > 0.0)
    got = go.lane_margin(bx, by, px, py, [(ox, oy)])
    assert got == pytest.approx(min(go.LANE_CAP, brute_margin((bx, by), (px, py), (ox, oy))), abs=0.01)


near = st.floats(-12.0, 12.0)


@settings(max_examples=300, deadline=None)
@given(coord, coord, coord, coord, coord, coord, st.lists(st.tuples(near, near), max_size=11))
def test_spot_score_is_lane_plus_room_minus_drift(bx, by, px, py, tx, ty, rel) -> None:
    """The one-walk score against its parts computed apart: the worst single-opponent lane, the nearest
    opponent's distance (brute force), the drift. Opponents are placed round the spot, where room counts."""
    opps = [(px + dx, py + dy) for dx, dy in rel]
    lane = min([go.LANE_CAP, *(go.lane_margin(bx, by, px, py, [o]) for o in opps)])
    room = min([go.SPACE_CAP, *(math.dist(o, (px, py)) for o in opps)])
    want = lane + go.SPACE_WEIGHT * room - go.DRIFT_WEIGHT * math.dist((px, py), (tx, ty))
    assert go.spot_score(bx, by, px, py, tx, ty, opps) == pytest.approx(want, abs=1e-9)


def test_an_opponent_behind_the_kicker_does_not_close_the_lane() -> None:
    assert go.lane_margin(0.0, 0.0, 15.0, 0.0, [(-2.0, 0.5)]) == go.LANE_CAP
    assert go.lane_margin(0.0, 0.0, 15.0, 0.0, [(7.0, 0.5)]) < 0.0


def test_with_nobody_about_the_formation_spot_is_kept() -> None:
    assert go.open_spot(15.0, 5.0, (0.0, 0.0), [], 30.0) == (15.0, 5.0, 0)


def test_a_covered_spot_is_left_for_an_open_lane_nearby() -> None:
    """An opponent in the lane halfway to the spot, a little to its left: the chosen spot (within 6 m) lies
    to the right, with a clear lane."""
    ball, spot, opps = (0.0, 0.0), (20.0, 0.0), [(10.0, 3.0)]
    assert go.lane_margin(*ball, *spot, opps) < 0.0
    x, y, i = go.open_spot(*spot, ball, opps, 40.0)
    assert i != 0 and math.hypot(x - spot[0], y - spot[1]) <= max(go.RADII) + 1e-9
    assert y < 0.0 and go.lane_margin(*ball, x, y, opps) > 0.0


@settings(max_examples=200, deadline=None)
@given(st.floats(-50.0, 50.0), st.floats(-33.0, 33.0), coord, coord,
       st.lists(st.tuples(coord, coord), max_size=11), st.floats(-10.0, 52.5), st.booleans())
def test_the_spot_stays_onside_on_the_pitch_and_near_its_formation_spot(tx, ty, bx, by, opps, max_x, lateral):
    x, y, i = go.open_spot(tx, ty, (bx, by), opps, max_x, lateral=lateral)
    if i == 0:
        assert (x, y) == (tx, ty)  # the formation spot as it is (the caller caps it)
        return
    assert x <= max_x and abs(x) <= go.FIELD_X and abs(y) <= go.FIELD_Y
    assert math.hypot(x - tx, y - ty) <= max(go.RADII) + 1e-9
    assert go.MIN_PASS <= math.hypot(x - bx, y - by) <= go.MAX_PASS
    if lateral:
        assert x == pytest.approx(tx)


def test_last_cycles_spot_wins_a_near_tie() -> None:
    """Mirror-symmetric scene: the two spots either side score alike; whichever was chosen last stays."""
    ball, spot, opps = (0.0, 0.0), (20.0, 0.0), [(10.0, 0.0)]
    _, y0, i0 = go.open_spot(*spot, ball, opps, 40.0)
    mirror = next(j for j, (ox, oy) in enumerate(go.OFFSETS)
                  if ox == pytest.approx(go.OFFSETS[i0][0]) and oy == pytest.approx(-go.OFFSETS[i0][1]))
    assert mirror != i0
    _, y1, i1 = go.open_spot(*spot, ball, opps, 40.0, prev=mirror)
    assert i1 == mirror and y1 == pytest.approx(-y0)
