"""Geometry helpers and the landmark table (doc §0, §2.2)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from team.geometry import angle_diff, direction, normalize_angle, polar, quantize, rotate, to_local
from team.landmarks import (
    LANDMARKS_ABS,
    LINES_ABS,
    angle_from_absolute,
    angle_to_absolute,
    from_absolute,
    landmarks_for_side,
    line_normals_for_side,
    to_absolute,
)

finite = st.floats(-1e4, 1e4)


@given(finite)
def test_normalize_angle_range_and_congruence(a):
    n = normalize_angle(a)
    assert -180.0 < n <= 180.0
    k = (a - n) / 360.0
    assert abs(k - round(k)) < 1e-9


def test_normalize_angle_edges():
    assert normalize_angle(180.0) == 180.0
    assert normalize_angle(-180.0) == 180.0
    assert normalize_angle(540.0) == 180.0
    assert normalize_angle(-190.0) == pytest.approx(170.0)


@given(st.floats(0.01, 100), st.floats(-179.9, 180))
def test_polar_direction_round_trip(r, a):
    x, y = polar(r, a)
    assert math.hypot(x, y) == pytest.approx(r)
    assert abs(angle_diff(direction(x, y), a)) < 1e-7


def test_positive_angle_is_clockwise_on_screen():
    """+y is down: 90 degrees points to +y (the bottom touchline)."""
    x, y = polar(1.0, 90.0)
    assert abs(x) < 1e-12 and y == pytest.approx(1.0)


@given(finite, finite, st.floats(-180, 180))
def test_rotate_and_to_local(x, y, a):
    rx, ry = rotate(x, y, a)
    assert math.hypot(rx, ry) == pytest.approx(math.hypot(x, y), abs=1e-6)
    lx, ly = to_local(rx, ry, 0.0, 0.0, a)
    assert lx == pytest.approx(x, abs=1e-6) and ly == pytest.approx(y, abs=1e-6)


def test_quantize_halves_to_even():
    assert quantize(0.25, 0.1) == pytest.approx(0.2)
    assert quantize(62.84, 0.1) == pytest.approx(62.8)


def test_landmark_table_matches_doc():
    assert len(LANDMARKS_ABS) == 55
    doc = {"f c": (0, 0), "f c t": (0, -34), "f r b": (52.5, 34), "g l": (-52.5, 0), "f g r t": (52.5, -7.01),
           "f p l b": (-36, 20.16), "f t 0": (0, -39), "f t l 50": (-50, -39), "f b r 10": (10, 39),
           "f l 0": (-57.5, 0), "f l t 30": (-57.5, -30), "f r b 20": (57.5, 20)}
    for k, v in doc.items():
        assert LANDMARKS_ABS[k] == pytest.approx(v)
    assert set(LINES_ABS) == {"l l", "l r", "l t", "l b"}


def test_right_side_table_is_negated_and_left_is_identity():
    r = landmarks_for_side("r")
    left = landmarks_for_side("l")
    for k, (x, y) in LANDMARKS_ABS.items():
        assert r[k] == pytest.approx((-x, -y))
        assert left[k] == (x, y)
    assert r["g r"] == pytest.approx((-52.5, 0.0))  # doc §0: (g r) = (-52.5, 0) in the right team's frame
    n = line_normals_for_side("r")
    assert n == {"l l": 0.0, "l r": 180.0, "l t": 90.0, "l b": -90.0}
    with pytest.raises(ValueError, match="side"):
        landmarks_for_side("x")


@given(finite, finite, st.sampled_from(["l", "r"]), st.floats(-180, 180))
def test_frame_conversions_round_trip(x, y, side, a):
    assert from_absolute(*to_absolute(x, y, side), side) == (x, y)
    assert abs(angle_diff(angle_from_absolute(angle_to_absolute(a, side), side), a)) < 1e-9
    if side == "r":
        assert to_absolute(x, y, side) == (-x, -y)
        assert abs(angle_diff(angle_to_absolute(a, side), a + 180.0)) < 1e-9


def test_move_example_from_doc():
    """After (move -10 0) a right player stood at absolute (10, 0)."""
    assert to_absolute(-10.0, 0.0, "r") == (10.0, -0.0)
