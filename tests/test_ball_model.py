"""Ball model against the doc's see formulas (§3.1) for distance, direction and DISTCHG/DIRCHG, and decay."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from team.world.ball import BallModel


def q_dist(d: float, step: float = 0.1) -> float:
    return round(math.exp(round(math.log(d + 1e-10) / step) * step) / 0.1) * 0.1


def norm(a: float) -> float:
    return (a + 180.0) % 360.0 - 180.0


def synth_ball(sx, sy, head, svx, svy, bx, by, bvx, bvy, with_chg=True):
    """(dist, dir, distchg, dirchg) as the server prints them (doc §3.1, focus at the observer)."""
    dx, dy = bx - sx, by - sy
    d = math.hypot(dx, dy)
    rep = q_dist(d)
    direc = float(round(norm(math.degrees(math.atan2(dy, dx)) - head)))
    if not with_chg:
        return rep, direc, None, None
    ex, ey = dx / d, dy / d
    rvx, rvy = bvx - svx, bvy - svy
    distchg = rep * round((rvx * ex + rvy * ey) / d / 0.02) * 0.02
    dirchg = round(math.degrees((rvy * ex - rvx * ey) / d) / 0.1) * 0.1
    return rep, direc, distchg, dirchg


pos = st.floats(-40, 40)
vel = st.floats(-2.5, 2.5)


@settings(max_examples=300, deadline=None)
@given(pos, pos, st.floats(-180, 180), st.floats(-0.6, 0.6), st.floats(-0.6, 0.6),
       st.floats(1.0, 20.0), st.floats(-50, 50), vel, vel)
def test_single_sighting_velocity_inverts_change_terms(sx, sy, head, svx, svy, r, rel, bvx, bvy):
    bx, by = sx + r * math.cos(math.radians(head + rel)), sy + r * math.sin(math.radians(head + rel))
    dist, direc, dc, dch = synth_ball(sx, sy, head, svx, svy, bx, by, bvx, bvy)
    b = BallModel()
    b.observe(1, sx, sy, head, svx, svy, 0.0, dist, direc, dc, dch)
    assert math.hypot(b.x - bx, b.y - by) <= 0.055 * r + 0.01 * r + 0.05
    vr = math.hypot(bvx - svx, bvy - svy)
    err = math.hypot(b.vx - bvx, b.vy - bvy)
    assert err <= 0.011 * r + 0.06 * vr + 0.01, (err, r, vr)


def test_rolling_ball_tracked_from_successive_sightings():
    """A ball rolling past a still observer, seen every cycle at 8..20 m: velocity error ends small."""
    sx, sy, head = 0.0, 0.0, 0.0
    bx, by, bvx, bvy = 12.0, -8.0, 0.3, 1.8
    b = BallModel()
    for t in range(1, 10):
        b.predict()
        dist, direc, dc, dch = synth_ball(sx, sy, head, 0, 0, bx, by, bvx, bvy)
        b.observe(t, sx, sy, head, 0.0, 0.0, 0.0, dist, direc, dc, dch)
        bx, by = bx + bvx, by + bvy
        bvx, bvy = bvx * 0.94, bvy * 0.94
    # the model holds the state at the last sighting; undo the last oracle step for comparison
    tx, ty, tvx, tvy = bx - bvx / 0.94, by - bvy / 0.94, bvx / 0.94, bvy / 0.94
    assert math.hypot(b.vx - tvx, b.vy - tvy) < 0.1
    assert math.hypot(b.x - tx, b.y - ty) < 0.6


def test_far_ball_velocity_from_position_difference():
    """Beyond 40 m there are no change terms: velocity comes from successive sightings only."""
    b = BallModel()
    bx, by, bvx, bvy = 45.0, 0.0, 0.0, 2.0
    for t in range(1, 4):
        b.predict()
        dist, direc, _, _ = synth_ball(0, 0, 0, 0, 0, bx, by, bvx, bvy, with_chg=False)
        b.observe(t, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, dist, direc, None, None)
        bx, by, bvx, bvy = bx + bvx, by + bvy, bvx * 0.94, bvy * 0.94
    assert b.vy > 0.5  # direction of motion recovered (quantisation at 45 m is about +-2 m)


@given(st.floats(-50, 50), st.floats(-30, 30), vel, vel, st.integers(0, 60))
def test_future_closed_form_matches_iteration(x, y, vx, vy, n):
    b = BallModel()
    b.x, b.y, b.vx, b.vy = x, y, vx, vy
    px, py = b.future(n)
    ix, iy, ivx, ivy = x, y, vx, vy
    for _ in range(n):
        ix, iy = ix + ivx, iy + ivy
        ivx, ivy = ivx * 0.94, ivy * 0.94
    assert (px, py) == pytest.approx((ix, iy), abs=1e-6)
    for _ in range(n):
        b.predict()
    assert (b.x, b.y) == pytest.approx((ix, iy), abs=1e-6)


def test_confidence_decays_while_unseen():
    b = BallModel()
    assert b.conf == 0.0 and not b.known
    b.observe(1, 0, 0, 0, 0, 0, 0.0, 5.0, 0.0, 0.0, 0.0)
    assert b.conf == 1.0
    confs = []
    for _ in range(10):
        b.predict()
        confs.append(b.conf)
    assert all(a > c for a, c in itertools.pairwise(confs))
    assert confs[-1] < 0.6


def test_kick_resets_velocity():
    """A sighting far from the prediction (a kick in between) replaces, not averages, the state."""
    b = BallModel()
    b.observe(1, 0, 0, 0, 0, 0, 0.0, 5.0, 0.0, 0.0, 0.0)
    b.predict()
    dist, direc, dc, dch = synth_ball(0, 0, 0, 0, 0, 5.0, 3.0, 0.0, 2.0)
    b.observe(2, 0, 0, 0, 0, 0, 0.0, dist, direc, dc, dch)
    assert b.y == pytest.approx(3.0, abs=0.2)
    assert b.vy == pytest.approx(2.0, abs=0.15)
