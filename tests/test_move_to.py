"""move_to against an independent re-implementation of the server's movement model (doc §5.1/5.2)."""

from __future__ import annotations

import math
import random
import re

from hypothesis import given, settings
from hypothesis import strategies as st

from team.body import BodyParams
from team.skills.move_to import move_to

# ---- oracle: the server step, written from the protocol doc, not from team.body ----
DECAY, DPR, INERTIA, SPEED_MAX, RAND = 0.4, 0.006, 5.0, 1.05, 0.1
STAMINA_MAX, INC_MAX, THR = 8000.0, 45.0, 0.3 * 8000.0


class Sim:
    def __init__(self, x, y, body, stamina=8000.0, noise=False, seed=0):
        self.x, self.y, self.vx, self.vy, self.body = x, y, 0.0, 0.0, body
        self.stamina, self.effort, self.recovery, self.capacity = stamina, 1.0, 1.0, 130600.0
        self.rng = random.Random(seed)
        self.noise = noise

    def step(self, cmd: str | None) -> None:
        ax = ay = 0.0
        cost = 0.0
        if cmd is not None and (m := re.fullmatch(r"\(turn (-?[\d.]+)\)", cmd)):
            moment = max(-180.0, min(180.0, float(m.group(1))))
            r = self.rng.uniform(-0.1, 0.1) if self.noise else 0.0
            self.body += moment * (1 + r) / (1 + INERTIA * math.hypot(self.vx, self.vy))
            self.body = (self.body + 180.0) % 360.0 - 180.0
        elif cmd is not None and (m := re.fullmatch(r"\(dash (-?[\d.]+) (-?[\d.]+)\)", cmd)):
            power = max(0.0, min(100.0, float(m.group(1))))
            d = round(float(m.group(2)))
            a = abs(d)
            rate = 0.4 + 0.6 * (1 - a / 90) if a <= 90 else 0.7 - 0.3 * (1 - (a - 90) / 90)
            cost = power
            if cost > self.stamina + 50.0:
                power = cost = max(0.0, self.stamina + 50.0)
            acc = min(1.0, self.effort * power * rate * DPR)
            ax = acc * math.cos(math.radians(self.body + d))
            ay = acc * math.sin(math.radians(self.body + d))
        elif cmd is not None:
            raise AssertionError(f"unexpected command {cmd!r}")
        self.stamina = max(0.0, self.stamina - cost)
        vx, vy = self.vx + ax, self.vy + ay
        s = math.hypot(vx, vy)
        if s > SPEED_MAX:
            vx, vy = vx * SPEED_MAX / s, vy * SPEED_MAX / s
        if self.noise and s > 0:
            r = self.rng.uniform(0, RAND * math.hypot(vx, vy))
            t = self.rng.uniform(-math.pi, math.pi)
            vx, vy = vx + r * math.cos(t), vy + r * math.sin(t)
        self.x, self.y = self.x + vx, self.y + vy
        self.vx, self.vy = vx * DECAY, vy * DECAY
        if self.stamina <= THR:
            self.recovery = max(0.5, self.recovery - 0.002)
            self.effort = max(0.6, self.effort - 0.005)
        if self.stamina >= 0.6 * STAMINA_MAX:
            self.effort = min(1.0, self.effort + 0.01)
        inc = min(self.recovery * INC_MAX, STAMINA_MAX - self.stamina, self.capacity)
        self.stamina += inc
        self.capacity -= inc


def _run(sim: Sim, tx: float, ty: float, cycles: int, sprint: bool = False):
    """Drive the sim with move_to; return (first arrival cycle or None, turns after arrival, min stamina)."""
    arrived_at = None
    turns_after = 0
    min_stamina = sim.stamina
    for c in range(cycles):
        cmd = move_to(sim.x, sim.y, sim.vx, sim.vy, sim.body, tx, ty, sim.stamina, sim.effort,
                      BodyParams(), tolerance=1.0, sprint=sprint)
        if arrived_at is not None and cmd is not None and cmd.startswith("(turn"):
            turns_after += 1
        sim.step(cmd)
        min_stamina = min(min_stamina, sim.stamina)
        if arrived_at is None and math.hypot(sim.x - tx, sim.y - ty) <= 1.0:
            arrived_at = c + 1
    return arrived_at, turns_after, min_stamina


def _bound(dist: float, turn_angle: float) -> int:
    """Cycle bound from top speed 1.0 m/cycle (type 0): accel phase + turns + distance / (0.9 v_top)."""
    turns = 2 if abs(turn_angle) > 60 else 1
    return math.ceil(max(dist - 1.0, 0.0) / 0.9) + turns + 4


coord = st.floats(-50, 50)
ycoord = st.floats(-32, 32)
angle = st.floats(-180, 180)


@settings(max_examples=60, deadline=None)
@given(coord, ycoord, angle, coord, ycoord)
def test_reaches_target_noise_free(x, y, body, tx, ty):
    sim = Sim(x, y, body)
    dist = math.hypot(tx - x, ty - y)
    rel = math.degrees(math.atan2(ty - y, tx - x)) - body
    rel = (rel + 180) % 360 - 180
    bound = _bound(dist, rel)
    arrived_at, turns_after, _ = _run(sim, tx, ty, bound + 20)
    assert arrived_at is not None and arrived_at <= bound, (arrived_at, bound, dist)
    assert turns_after == 0
    assert math.hypot(sim.x - tx, sim.y - ty) <= 1.0  # and it stays there


@settings(max_examples=40, deadline=None)
@given(coord, ycoord, angle, coord, ycoord, st.integers(0, 10_000))
def test_reaches_target_with_noise(x, y, body, tx, ty, seed):
    sim = Sim(x, y, body, noise=True, seed=seed)
    dist = math.hypot(tx - x, ty - y)
    bound = _bound(dist, 180.0) + 3 + int(dist * 0.05)
    arrived_at, turns_after, _ = _run(sim, tx, ty, bound + 20)
    assert arrived_at is not None and arrived_at <= bound, (arrived_at, bound, dist)
    assert turns_after <= 2
    assert math.hypot(sim.x - tx, sim.y - ty) <= 1.5


@settings(max_examples=40, deadline=None)
@given(coord, ycoord, angle, st.floats(-3, 3), st.floats(-3, 3), st.floats(0, 0.6), angle)
def test_reaches_near_target_from_a_moving_start(x, y, body, dx, dy, speed, vdir):
    """Starting with velocity (e.g. overshooting) towards a close target: no turn dithering, quick stop."""
    sim = Sim(x, y, body, noise=True, seed=1)
    sim.vx, sim.vy = speed * math.cos(math.radians(vdir)), speed * math.sin(math.radians(vdir))
    arrived_at, turns_after, _ = _run(sim, x + dx, y + dy, 40)
    assert arrived_at is not None and arrived_at <= _bound(math.hypot(dx, dy), 180.0) + 4
    assert turns_after == 0
    assert math.hypot(sim.x - x - dx, sim.y - y - dy) <= 1.5


@settings(max_examples=30, deadline=None)
@given(coord, ycoord, angle, coord, ycoord, st.floats(2401, 4000))
def test_stamina_never_below_threshold(x, y, body, tx, ty, stamina):
    sim = Sim(x, y, body, stamina=stamina, noise=True)
    _, _, min_stamina = _run(sim, tx, ty, 150)
    assert min_stamina > THR
    assert sim.recovery == 1.0


def test_sprint_uses_stamina_below_threshold():
    sim = Sim(-50, 0, 0, stamina=2500)
    _, _, min_stamina = _run(sim, 50, 0, 60, sprint=True)
    assert min_stamina < THR


def test_stops_without_overshoot_on_straight_line():
    sim = Sim(0, 0, 0)
    xs = []
    for _ in range(40):
        sim.step(move_to(sim.x, sim.y, sim.vx, sim.vy, sim.body, 10.0, 0.0, p=BodyParams(), tolerance=0.3))
        xs.append(sim.x)
    assert max(xs) <= 10.3
    assert abs(xs[-1] - 10.0) <= 0.3


def test_turns_first_when_target_far_behind():
    cmd = move_to(0, 0, 0, 0, 0.0, -30.0, 0.0)
    assert cmd is not None and cmd.startswith("(turn")
    assert abs(float(cmd[6:-1])) == 180.0
