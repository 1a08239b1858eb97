"""Kick planner against the server's kick formula (doc §5.3), re-implemented in tests/test_intercept.py."""

from __future__ import annotations

import math
import random

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from team.skills.kick import KickPlan, kick_params, max_first_speed, one_kick, plan_kick, stop_ball
from tests.test_intercept import Phys, ball_step, kick_accel, player_step

PH = Phys()
COLLIDE = PH.size + PH.ball_size
TOL = 0.05


def _parse(cmd: str) -> tuple[float, float]:
    name, p, d = cmd.strip("()").split()
    assert name == "kick"
    return float(p), float(d)


def _polar(r: float, deg: float) -> tuple[float, float]:
    return (r * math.cos(math.radians(deg)), r * math.sin(math.radians(deg)))


def _one_kick_reach(player, ball, ph: Phys) -> float:
    """Largest accel of one kick right now (oracle: power 100 in any direction has the same magnitude)."""
    return math.hypot(*kick_accel(player, ball, 100.0, 0.0, ph))


def run_plan(plan: KickPlan, player: tuple, ball: tuple, ph: Phys = PH) -> tuple[tuple, tuple, list[float]]:
    """Execute the plan's kicks open loop; returns the ball velocity right after the last kick (undecayed),
    the states after it and the ball-player distances at each kick and one step after the last."""
    dists = []
    for p, d in plan.kicks:
        dists.append(math.hypot(ball[0] - player[0], ball[1] - player[1]))
        assert 0.0 <= p <= 100.0 + 1e-9 and -180.0 <= d <= 180.0
        acc = kick_accel(player, ball, p, d, ph)
        ball = ball_step(ball, ph, acc)
        player = player_step(player, None, ph)
    dists.append(math.hypot(ball[0] - player[0], ball[1] - player[1]))
    vel = (ball[2] / ph.ball_decay, ball[3] / ph.ball_decay)
    return vel, (player, ball), dists


def check_path(dists: list[float], ph: Phys = PH) -> None:
    """Kickable at every kick, never colliding (server: overlap < player_size + ball_size at a step end)."""
    for i, d in enumerate(dists[:-1]):
        assert d <= ph.kickable + 1e-9, f"kick {i}: ball {d:.3f} away, not kickable"
    for i, d in enumerate(dists[1:]):
        assert d >= COLLIDE, f"after kick {i}: ball {d:.3f} from the centre collides with the body"


@st.composite
def kick_case(draw, max_ball_speed: float = 2.0):
    r = draw(st.floats(COLLIDE + 0.02, PH.kickable - 0.01))
    ra = draw(st.floats(-180.0, 180.0))
    bvs, bva = draw(st.floats(0.0, max_ball_speed)), draw(st.floats(-180.0, 180.0))
    pvs, pva = draw(st.floats(0.0, 0.4)), draw(st.floats(-180.0, 180.0))
    body = draw(st.floats(-180.0, 180.0))
    tdir, tspeed = draw(st.floats(-180.0, 180.0)), draw(st.floats(0.2, 3.0))
    bx, by = _polar(r, ra)
    bvx, bvy = _polar(bvs, bva)
    pvx, pvy = _polar(pvs, pva)
    return (0.0, 0.0, pvx, pvy, body), (bx, by, bvx, bvy), tdir, tspeed


def _plan(player, ball, tdir, tspeed, **kw) -> KickPlan | None:
    return plan_kick((ball[0] - player[0], ball[1] - player[1]), (ball[2], ball[3]), player[4], tdir, tspeed,
                     player_vel=(player[2], player[3]), **kw)


@settings(max_examples=200, deadline=None)
@given(kick_case())
def test_plan_executes_as_claimed(case):
    player, ball, tdir, tspeed = case
    plan = _plan(player, ball, tdir, tspeed)
    assert plan is not None and 1 <= plan.n_kicks <= 3
    assert _parse(plan.command) == pytest.approx(plan.kicks[0], abs=1e-3)
    vel, _, dists = run_plan(plan, player, ball)
    check_path(dists)
    assert vel == pytest.approx(plan.velocity, abs=1e-6)
    want = _polar(tspeed, tdir)
    err = math.hypot(vel[0] - want[0], vel[1] - want[1])
    assert err == pytest.approx(plan.error, abs=1e-6)
    if plan.exact:
        assert err <= TOL


@settings(max_examples=200, deadline=None)
@given(kick_case())
def test_one_kick_when_one_kick_suffices(case):
    player, ball, tdir, tspeed = case
    want = _polar(tspeed, tdir)
    a = _one_kick_reach(player, ball, PH)
    need = math.hypot(want[0] - ball[2], want[1] - ball[3])
    after = math.hypot(ball[0] + want[0] - player[2], ball[1] + want[1] - player[3])
    assume(need <= a - 1e-6 and after > COLLIDE + 1e-3)
    plan = _plan(player, ball, tdir, tspeed)
    assert plan.n_kicks == 1 and plan.exact
    vel, _, _ = run_plan(plan, player, ball)
    assert math.hypot(vel[0] - want[0], vel[1] - want[1]) <= 1e-6


def _brute_two_kicks(player, ball, want, ph: Phys, rng: random.Random, samples: int = 3000) -> bool:
    """Random search for a 2-kick solution with the intermediate ball strictly inside the kickable annulus."""
    a0 = _one_kick_reach(player, ball, ph)
    p1 = player_step(player, None, ph)
    for _ in range(samples):
        r = rng.uniform(COLLIDE + 0.12, ph.kickable - 0.12)
        g = _polar(r, rng.uniform(-180.0, 180.0))
        w0 = (p1[0] + g[0] - ball[0], p1[1] + g[1] - ball[1])  # ball displacement to land on g
        if math.hypot(w0[0] - ball[2], w0[1] - ball[3]) > a0 or math.hypot(*w0) > ph.ball_speed_max:
            continue
        b1 = (ball[0] + w0[0], ball[1] + w0[1], w0[0] * ph.ball_decay, w0[1] * ph.ball_decay)
        a1 = _one_kick_reach(p1, b1, ph)
        after = math.hypot(b1[0] + want[0] - p1[0] - p1[2], b1[1] + want[1] - p1[1] - p1[3])
        if math.hypot(want[0] - b1[2], want[1] - b1[3]) <= a1 - 0.02 and after > COLLIDE + 0.05:
            return True
    return False


@settings(max_examples=60, deadline=None)
@given(kick_case(max_ball_speed=1.0), st.randoms(use_true_random=False))
def test_exact_whenever_two_kicks_can_do_it(case, rng):
    player, ball, tdir, tspeed = case
    want = _polar(tspeed, tdir)
    assume(_brute_two_kicks(player, ball, want, PH, rng))
    plan = _plan(player, ball, tdir, tspeed)
    assert plan.exact, f"a 2-kick solution exists but the plan misses by {plan.error:.3f}"
    vel, _, dists = run_plan(plan, player, ball)
    check_path(dists)
    assert math.hypot(vel[0] - want[0], vel[1] - want[1]) <= TOL


@settings(max_examples=100, deadline=None)
@given(kick_case(max_ball_speed=0.3))
def test_replanning_each_cycle_reaches_the_target(case):
    """Like the player: re-plan every cycle and send only the first kick."""
    player, ball, tdir, tspeed = case
    assume(tspeed <= 2.6)
    want = _polar(tspeed, tdir)
    for _ in range(3):
        plan = _plan(player, ball, tdir, tspeed)
        p, d = _parse(plan.command)
        d0 = math.hypot(ball[0] - player[0], ball[1] - player[1])
        assert COLLIDE - 1e-9 <= d0 <= PH.kickable + 1e-9
        ball = ball_step(ball, PH, kick_accel(player, ball, p, d, PH))
        player = player_step(player, None, PH)
        assert math.hypot(ball[0] - player[0], ball[1] - player[1]) >= COLLIDE
        if plan.n_kicks == 1:
            break
    vel = (ball[2] / PH.ball_decay, ball[3] / PH.ball_decay)
    assert math.hypot(vel[0] - want[0], vel[1] - want[1]) <= TOL


def test_slow_ball_any_direction_up_to_2_5_is_exact():
    """From a ball at rest anywhere in the kickable area, 3 kicks give 2.5 in every direction."""
    for ra in range(-180, 180, 30):
        for tdir in range(-180, 180, 45):
            bx, by = _polar(0.7, ra)
            plan = plan_kick((bx, by), (0.0, 0.0), 0.0, tdir, 2.5)
            assert plan.exact, (ra, tdir, plan)


@settings(max_examples=100, deadline=None)
@given(kick_case())
def test_max_first_speed_is_the_one_kick_limit(case):
    player, ball, tdir, _ = case
    rel, vel = (ball[0], ball[1]), (ball[2], ball[3])
    s = max_first_speed(rel, vel, player[4], tdir)
    a = _one_kick_reach(player, ball, PH)
    u = _polar(1.0, tdir)
    if s > 0.0:
        assert math.hypot(s * u[0] - vel[0], s * u[1] - vel[1]) <= a + 1e-6
        if s < PH.ball_speed_max - 1e-6:  # on the boundary of the one-kick disc
            assert math.hypot(s * u[0] - vel[0], s * u[1] - vel[1]) == pytest.approx(a, abs=1e-6)
            assert one_kick(rel, vel, player[4], ((s + 0.01) * u[0], (s + 0.01) * u[1])) is None
        k = one_kick(rel, vel, player[4], (s * u[0], s * u[1]))
        assert k is not None
        b = ball_step(ball, PH, kick_accel(player, ball, *k, PH))
        assert math.hypot(b[2] / PH.ball_decay - s * u[0], b[3] / PH.ball_decay - s * u[1]) <= 1e-6


@settings(max_examples=100, deadline=None)
@given(kick_case(max_ball_speed=3.0))
def test_stop_ball_cancels_what_one_kick_can(case):
    player, ball, _, _ = case
    cmd = stop_ball((ball[0], ball[1]), (ball[2], ball[3]), player[4])
    p, d = _parse(cmd)
    b = ball_step(ball, PH, kick_accel(player, ball, p, d, PH))
    left = math.hypot(b[2], b[3]) / PH.ball_decay
    expect = max(0.0, math.hypot(ball[2], ball[3]) - _one_kick_reach(player, ball, PH))
    assert left == pytest.approx(expect, abs=2e-3)  # command text keeps 3 decimals


def test_not_kickable_gives_none():
    assert plan_kick((1.2, 0.0), (0.0, 0.0), 0.0, 0.0, 1.0) is None
    assert stop_ball((0.0, 1.2), (0.5, 0.0), 0.0) is None
    assert max_first_speed((1.2, 0.0), (0.0, 0.0), 0.0, 0.0) == 0.0


def test_hetero_type_uses_its_kickable_margin():
    ph = Phys(kick_margin=0.8)
    kp = kick_params(ph.ptype())
    rel = (1.1, 0.0)  # outside 1.085 of the default type, inside 1.185
    assert plan_kick(rel, (0.0, 0.0), 0.0, 0.0, 1.0) is None
    plan = plan_kick(rel, (0.0, 0.0), 0.0, 0.0, 1.0, kp)
    vel, _, dists = run_plan(plan, (0.0, 0.0, 0.0, 0.0, 0.0), (*rel, 0.0, 0.0), ph)
    check_path(dists, ph)
    assert vel == pytest.approx((1.0, 0.0), abs=1e-6)


@pytest.mark.live
def test_live_kick_plans_on_the_real_server(rcssserver, tmp_path):
    """rcssserver 19 with noise off: re-planning every cycle gives the wanted first-step velocity."""
    from tests.test_intercept import LiveField

    rng = random.Random(11)
    errors, kicks = [], []
    with LiveField.session(rcssserver, tmp_path) as field:
        assert field.player_type == 0
        for _ in range(10):
            body = rng.uniform(-180.0, 180.0)
            r, ra = rng.uniform(COLLIDE + 0.1, PH.kickable - 0.1), rng.uniform(-180.0, 180.0)
            bx, by = _polar(r, ra)
            s, b = field.place((0.0, 0.0, body, 0.0, 0.0), (bx, by, 0.0, 0.0))
            tdir, tspeed = rng.uniform(-180.0, 180.0), rng.uniform(0.8, 2.7)
            want = _polar(tspeed, tdir)
            for n in range(1, 4):
                d = math.hypot(b[0] - s[0], b[1] - s[1])
                assert COLLIDE <= d <= PH.kickable, f"kick {n}: ball {d:.3f} from the player"
                plan = _plan(s, b, tdir, tspeed)
                field.step(plan.command)
                s, b = field.state()
                if plan.n_kicks == 1:
                    break
            assert plan.exact
            vel = (b[2] / PH.ball_decay, b[3] / PH.ball_decay)
            errors.append(math.hypot(vel[0] - want[0], vel[1] - want[1]))
            kicks.append(n)
    print("live kicks: kicks used", kicks, "max error", max(errors))
    assert max(errors) <= TOL, errors


def test_non_finite_input_is_a_value_error():
    with pytest.raises(ValueError, match="non-finite"):
        plan_kick((0.5, 0.0), (math.nan, 0.0), 0.0, 0.0, 1.0)


# ---- hold ------------------------------------------------------------------------------------------------
class _Opp:
    def __init__(self, x, y, vx=0.0, vy=0.0):
        self.x, self.y, self.vx, self.vy = x, y, vx, vy


def _hold_score(g, w, player, opps, ph: Phys = PH, safety: float = 0.08) -> float:
    """Criterion of hold_kick, from the oracle: nearest opponent (predicted) minus drift beyond the edge."""
    nx, ny = player[0] + player[2], player[1] + player[3]
    near = min([50.0] + [math.hypot(nx + g[0] - o.x - o.vx, ny + g[1] - o.y - o.vy) for o in opps])
    p1 = (player[2] * ph.decay, player[3] * ph.decay)
    drift = math.hypot(g[0] + w[0] * ph.ball_decay - p1[0], g[1] + w[1] * ph.ball_decay - p1[1])
    return near - max(0.0, drift - (ph.kickable - safety))


@settings(max_examples=60, deadline=None)
@given(kick_case(max_ball_speed=0.8), st.floats(1.5, 4.0), st.floats(-180.0, 180.0), st.integers(0, 999))
def test_hold_kick_parks_the_ball_away_from_the_opponent(case, od, oa, seed):
    from team.skills.hold import hold_kick

    rng = random.Random(seed)
    player, ball, _, _ = case
    ox, oy = _polar(od, oa)
    opps = [_Opp(player[0] + ox, player[1] + oy)]
    cmd = hold_kick(ball[:2], ball[2:], player[:2], player[2:4], player[4], opps)
    a0 = _one_kick_reach(player, ball, PH)
    p1 = player_step(player, None, PH)
    best = -math.inf  # brute force over random one-kick targets
    for _ in range(2000):
        g = _polar(rng.uniform(COLLIDE + 0.08, PH.kickable - 0.08), rng.uniform(-180.0, 180.0))
        w = (p1[0] + g[0] - ball[0], p1[1] + g[1] - ball[1])
        if math.hypot(w[0] - ball[2], w[1] - ball[3]) <= a0 and math.hypot(*w) <= PH.ball_speed_max:
            best = max(best, _hold_score(g, w, player, opps))
    if cmd is None:
        b = ball_step(ball, PH)
        g = (b[0] - p1[0], b[1] - p1[1])
        kept = _hold_score(g, (ball[2], ball[3]), player, opps)
        assert best <= kept + 0.1 + 0.15 or math.hypot(*g) > PH.kickable - 0.08 or best == -math.inf
        return
    p, d = _parse(cmd)
    b = ball_step(ball, PH, kick_accel(player, ball, p, d, PH))
    g = (b[0] - p1[0], b[1] - p1[1])
    assert COLLIDE < math.hypot(*g) <= PH.kickable
    got = _hold_score(g, (b[2] / PH.ball_decay, b[3] / PH.ball_decay), player, opps)
    assert got >= best - 0.15, f"parked {got:.2f} from the opponent, brute force finds {best:.2f}"
