"""Movement model against the numbers of the protocol doc §5.1/5.2 (several verified on a live server)."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from team.body import (
    BodyParams,
    bipedal_turn,
    body_params_from,
    dash_accel,
    dir_rate,
    max_dash_power,
    stamina_step,
    step_dash,
    top_speed,
    turn_actual,
    turn_moment_for,
)


def test_dir_rate_doc_points():
    assert dir_rate(0) == pytest.approx(1.0)
    assert dir_rate(90) == pytest.approx(0.4)
    assert dir_rate(-90) == pytest.approx(0.4)
    assert dir_rate(180) == pytest.approx(0.7)
    assert dir_rate(45) == pytest.approx(0.7)
    assert dir_rate(135) == pytest.approx(0.55)


@given(st.floats(-180, 180))
def test_dir_rate_bounds_and_symmetry(a):
    assert 0.4 - 1e-12 <= dir_rate(a) <= 1.0 + 1e-12
    assert dir_rate(a) == pytest.approx(dir_rate(-a))


def test_side_dash_accel_doc():
    assert dash_accel(100, -90, 1.0) == pytest.approx(0.24)  # "(dash 100 -90) gave a = 0.24"
    assert dash_accel(-100, 0, 1.0) == 0.0  # negative power clamped to 0


def test_turn_doc_example():
    assert turn_actual(60, 0.378) == pytest.approx(20.75, abs=0.02)  # 60 / (1 + 5 * 0.378)
    assert turn_actual(400, 0.0) == 180.0
    assert turn_moment_for(20.76, 0.378) == pytest.approx(60, abs=0.01)


def test_bipedal_turn_doc():
    """Doc: (dash (l 100 0)) turned 58.5 deg (57.3 predicted), (r 100 0) 0, (l 100 0)(r -100 0) 62.3."""
    assert bipedal_turn(100, 0, 0, 0, 1.0) == pytest.approx(57.2958, abs=1e-3)
    assert bipedal_turn(0, 0, 100, 0, 1.0) == 0.0
    assert bipedal_turn(100, 0, -100, 0, 1.0) == pytest.approx(57.2958, abs=1e-3)


def test_dash_from_rest_doc():
    """dash 100 from rest: a = 0.6, moves 0.6, keeps v = 0.24 (doc: 0.578 / 0.231 with noise)."""
    x, y, vx, vy = step_dash(0, 0, 0, 0, 0.0, 100, 0, 1.0)
    assert (x, y) == pytest.approx((0.6, 0.0))
    assert (vx, vy) == pytest.approx((0.24, 0.0))
    x2, _, _, _ = step_dash(x, y, vx, vy, 0.0, 100, 0, 1.0)
    assert x2 - x == pytest.approx(0.84)  # v + a; the doc's noisy run moved 0.824


def test_stamina_doc_example():
    s, e, r, c = stamina_step(8000, 1.0, 1.0, 130600, 100)
    assert (s, c) == pytest.approx((7945, 130555))
    assert (e, r) == (1.0, 1.0)
    s, e, r, _ = stamina_step(2400, 1.0, 1.0, 130600, 0)
    assert r == pytest.approx(0.998) and e == pytest.approx(0.995)


def test_top_speed_and_policy():
    assert top_speed() == pytest.approx(1.0)
    assert top_speed(rate=0.4) == pytest.approx(0.4)
    p = BodyParams()
    assert max_dash_power(8000, p) == 100
    assert max_dash_power(2450, p) == pytest.approx(49)
    assert max_dash_power(2000, p) == 0
    assert max_dash_power(20, p, sprint=True) == 70


def test_body_params_from_objects_and_dicts():
    class T:
        player_decay = 0.5
        dash_power_rate = 0.005

    p = body_params_from({"ball_decay": 0.9, "stamina_max": 9000}, T())
    assert (p.player_decay, p.dash_power_rate, p.ball_decay, p.stamina_max) == (0.5, 0.005, 0.9, 9000)
    assert p.kickable_area == pytest.approx(1.085)
