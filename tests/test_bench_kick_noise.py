"""scripts/bench_kick_noise.py: its kick model against the tests' own noise-free kick, and its noise bound."""

from __future__ import annotations

import math
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from script_module import load_script
from test_behaviors import kick_result


def _bench():
    return load_script("bench_kick_noise")


@settings(max_examples=200, deadline=None)
@given(st.floats(0.4, 1.05), st.floats(-180.0, 180.0), st.floats(-0.6, 0.6), st.floats(-0.6, 0.6),
       st.floats(0.0, 100.0), st.floats(-180.0, 180.0), st.integers(0, 10_000))
def test_noisy_kick_is_the_server_kick_plus_bounded_noise(r, a, bvx, bvy, power, kdir, seed):
    """Within kick_rand * power/100 * (pos_rate + speed_rate) (doc §5.3) of the noise-free kick (an
    independent implementation in test_behaviors), and speed-capped."""
    b = _bench()
    rx, ry = r * math.cos(math.radians(a)), r * math.sin(math.radians(a))
    clean = kick_result(0.0, 0.0, 0.0, rx, ry, power, kdir, ball_vel=(bvx, bvy))
    noisy = b.noisy_kick(rx, ry, bvx, bvy, 0.0, power, kdir, random.Random(seed))
    gap = r - b.KP.collide_dist
    pos_rate = 0.5 + 0.25 * (abs(a) / 180.0 + gap / b.KP.kickable_margin)
    rate = pos_rate + 0.5 + 0.5 * math.hypot(bvx, bvy) / (3.0 * 0.94)
    bound = b.KICK_RAND * power / 100.0 * rate
    assert math.hypot(noisy[0] - clean[0], noisy[1] - clean[1]) <= bound + 1e-9
    assert math.hypot(*noisy) <= 3.0 + 1e-9


def test_without_noise_the_kick_is_the_noise_free_one(monkeypatch: pytest.MonkeyPatch) -> None:
    b = _bench()
    monkeypatch.setattr(b, "KICK_RAND", 0.0)
    for rx, ry, power, kdir in ((0.6, 0.0, 100.0, 0.0), (0.0, -0.8, 60.0, 45.0), (-0.5, 0.5, 30.0, -120.0)):
        got = b.noisy_kick(rx, ry, 0.2, -0.1, 0.0, power, kdir, random.Random(0))
        assert got == pytest.approx(kick_result(0.0, 0.0, 0.0, rx, ry, power, kdir, ball_vel=(0.2, -0.1)))


def test_a_shot_covers_the_distance_and_its_kicks_are_capped(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every case ends with the ball past the distance within the allowed kicks; with the noise off, a shot
    one kick can nearly make (ball 0.5 m ahead rolling on at 0.3: 2.89 of 3.0) is one kick, and the ball needs
    the cycles the decay formula gives for the rest of the way."""
    b = _bench()
    rng = random.Random(3)
    for case in b.make_cases(40, 2.4, rng):
        kicks, cycles, miss = b.shoot(case, 0.3, 20.0, rng)
        assert 1 <= kicks <= b.MAX_KICKS and cycles < 300 and miss < 5.0
    monkeypatch.setattr(b, "KICK_RAND", 0.0)
    kicks, cycles, miss = b.shoot((0.5, 0.0, 0.3, 0.0, 0.0), 0.3, 20.0, random.Random(0))
    v0 = 0.3 + 100 * 0.027 * (1.0 - 0.25 * (0.5 - 0.385) / 0.7)
    need = math.ceil(math.log(1.0 - 19.5 * (1.0 - 0.94) / v0) / math.log(0.94))
    assert kicks == 1 and miss < 1e-6 and cycles == need
