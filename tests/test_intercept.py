"""intercept against a brute-force search over a noise-free re-implementation of the server step (doc §5.1).

The simulator below (`Phys`, `player_step`, `ball_step`, `kick_accel`) is written from the protocol doc, not
from team.body / team.skills; test_kick and test_dribble import it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from team.params import PlayerType
from team.skills.intercept import (
    MAX_CYCLE,
    NEVER,
    ball_at,
    chase_command,
    fastest,
    intercept,
    intercept_cycle,
    move_model,
)


# ---- oracle: noise-free server physics ---------------------------------------------------------------------
@dataclass(frozen=True)
class Phys:
    """One player type plus the server constants the step needs (v19 defaults)."""

    dpr: float = 0.006
    effort: float = 1.0
    decay: float = 0.4
    speed_max: float = 1.05
    inertia: float = 5.0
    size: float = 0.3
    kick_margin: float = 0.7
    kpr: float = 0.027
    ball_size: float = 0.085
    ball_decay: float = 0.94
    accel_max: float = 1.0
    ball_accel_max: float = 2.7
    ball_speed_max: float = 3.0
    side_rate: float = 0.4
    back_rate: float = 0.7

    @property
    def kickable(self) -> float:
        return self.size + self.ball_size + self.kick_margin

    def ptype(self) -> PlayerType:
        """The same type as the team's PlayerType object."""
        return PlayerType(player_decay=self.decay, dash_power_rate=self.dpr, inertia_moment=self.inertia,
                          kickable_margin=self.kick_margin, effort_max=self.effort, player_size=self.size,
                          player_speed_max=self.speed_max, kick_power_rate=self.kpr, ball_size=self.ball_size)


def _norm(a: float) -> float:
    return (a + 180.0) % 360.0 - 180.0


def sim_dir_rate(d: float, ph: Phys) -> float:
    a = abs(d)
    if a <= 90.0:
        return ph.side_rate + (1.0 - ph.side_rate) * (1.0 - a / 90.0)
    return ph.back_rate - (ph.back_rate - ph.side_rate) * (1.0 - (a - 90.0) / 90.0)


def player_step(s: tuple, cmd: tuple | None, ph: Phys) -> tuple:
    """State (x, y, vx, vy, body) after one step with cmd ("turn", M) | ("dash", P, D) | None."""
    x, y, vx, vy, body = s
    ax = ay = 0.0
    if cmd is not None and cmd[0] == "turn":
        body = _norm(body + max(-180.0, min(180.0, cmd[1])) / (1.0 + ph.inertia * math.hypot(vx, vy)))
    elif cmd is not None and cmd[0] == "dash":
        p = max(0.0, min(100.0, cmd[1]))
        d = round(max(-180.0, min(180.0, cmd[2])))
        acc = min(ph.accel_max, ph.effort * p * ph.dpr * sim_dir_rate(d, ph))
        ax, ay = acc * math.cos(math.radians(body + d)), acc * math.sin(math.radians(body + d))
    vx, vy = vx + ax, vy + ay
    sp = math.hypot(vx, vy)
    if sp > ph.speed_max:
        vx, vy = vx * ph.speed_max / sp, vy * ph.speed_max / sp
    return (x + vx, y + vy, vx * ph.decay, vy * ph.decay, body)


def ball_step(b: tuple, ph: Phys, accel: tuple[float, float] = (0.0, 0.0)) -> tuple:
    """Ball (x, y, vx, vy) after one step with an optional kick accel."""
    x, y, vx, vy = b
    ax, ay = accel
    a = math.hypot(ax, ay)
    if a > ph.ball_accel_max:
        ax, ay = ax * ph.ball_accel_max / a, ay * ph.ball_accel_max / a
    vx, vy = vx + ax, vy + ay
    sp = math.hypot(vx, vy)
    if sp > ph.ball_speed_max:
        vx, vy = vx * ph.ball_speed_max / sp, vy * ph.ball_speed_max / sp
    return (x + vx, y + vy, vx * ph.ball_decay, vy * ph.ball_decay)


def kick_accel(player: tuple, ball: tuple, power: float, direction: float, ph: Phys) -> tuple[float, float]:
    """Kick accel of `(kick power direction)` (doc §5.3); (0, 0) when the ball is not kickable."""
    x, y, _, _, body = player
    dx, dy = ball[0] - x, ball[1] - y
    dist = math.hypot(dx, dy)
    if dist > ph.kickable:
        return (0.0, 0.0)
    dir_diff = abs(_norm(math.degrees(math.atan2(dy, dx)) - body))
    gap = dist - ph.size - ph.ball_size
    p = max(-100.0, min(100.0, power))
    ep = p * ph.kpr * (1.0 - 0.25 * dir_diff / 180.0 - 0.25 * gap / ph.kick_margin)
    t = math.radians(body + max(-180.0, min(180.0, direction)))
    return (ep * math.cos(t), ep * math.sin(t))


def reached(s: tuple, b: tuple, radius: float) -> bool:
    return math.hypot(b[0] - s[0], b[1] - s[1]) <= radius


def _dash_run(states: list, k: int, power: float, d: int, ph: Phys) -> list:
    traj = list(states)
    for _ in range(k):
        traj.append(player_step(traj[-1], ("dash", power, d), ph))
    return traj


def brute_intercept(ball: tuple, player: tuple, ph: Phys, radius: float, horizon: int) -> int:
    """Earliest cycle <= horizon over the strategies "t turns, then dashes of one power and angle".

    Without a turn: every integer dash angle. After 1-3 turns towards the ball's position at some cycle N (or
    the back to it): every angle when the turns fell short of facing it, else the angles at it and along the
    body. Each angle's power is the constant one that ends nearest the ball at cycle m (the dash displacement
    is linear in the power below the speed cap), confirmed by stepping it.
    """
    balls = [ball]
    coast = [player]
    for _ in range(horizon):
        balls.append(ball_step(balls[-1], ph))
        coast.append(player_step(coast[-1], None, ph))
    best = next((m for m in range(horizon + 1) if reached(coast[m], balls[m], radius)), NEVER)

    def run(states: list, d: int) -> None:
        nonlocal best
        turns = len(states) - 1
        full = _dash_run(states, horizon - turns, 100.0, d, ph)
        for m in range(turns + 1, min(best, horizon + 1)):
            ex, ey = full[m][0] - coast[m][0], full[m][1] - coast[m][1]
            wx, wy = balls[m][0] - coast[m][0], balls[m][1] - coast[m][1]
            p = max(0.0, min(1.0, (ex * wx + ey * wy) / max(ex * ex + ey * ey, 1e-12)))
            if math.hypot(wx - p * ex, wy - p * ey) <= radius + 1e-9 and reached(
                    _dash_run(states, m - turns, 100.0 * p, d, ph)[m], balls[m], radius):
                best = m
                return

    every = range(-180, 181)
    for d in every:
        run([player], d)
    seen = set()
    for target in range(1, horizon + 1):
        tx, ty = balls[target][0], balls[target][1]
        ix, iy = coast[target][0], coast[target][1]
        phi = math.degrees(math.atan2(ty - iy, tx - ix))
        for back in (False, True):
            face = phi + 180.0 if back else phi
            s = player
            states = [s]
            for _ in range(min(3, target)):
                sp = math.hypot(s[2], s[3])
                s = player_step(s, ("turn", _norm(face - s[4]) * (1.0 + ph.inertia * sp)), ph)
                states.append(s)
                key = tuple(round(st[4], 6) for st in states)
                short = abs(_norm(face - s[4])) > 1e-6  # the turn could not face it: any angle may be best
                if (key, short) in seen:
                    continue
                seen.add((key, short))
                rel = _norm(phi - s[4])
                for d in every if short else {math.floor(rel), math.ceil(rel), 0, 180}:
                    run(list(states), d)
    return best


# ---- strategies --------------------------------------------------------------------------------------------
@st.composite
def hetero(draw) -> Phys:
    """A player type from the v19 ranges (doc §5.6) whose real top speed <= speed max, like the server's."""
    dd = draw(st.floats(-0.1, 0.1))
    dpr = draw(st.floats(0.0048, 0.0068))
    kick_d = draw(st.floats(-0.1, 0.1))
    extra = draw(st.floats(0.0, 50.0))
    eff = 1.0 - 0.004 * extra
    decay = 0.4 + dd
    assume(100.0 * dpr * eff / (1.0 - decay) <= 1.05)
    return Phys(dpr=dpr, effort=eff, decay=decay, inertia=5.0 + 25.0 * dd, kick_margin=0.7 + kick_d)


coord = st.floats(-15.0, 15.0)
angle = st.floats(-180.0, 180.0)


@st.composite
def situation(draw):
    ph = draw(st.one_of(st.just(Phys()), hetero()))
    bx, by = draw(coord), draw(coord)
    bs, bd = draw(st.floats(0.0, 2.8)), draw(angle)
    px, py = draw(coord), draw(coord)
    ps, pd = draw(st.floats(0.0, ph.speed_max * ph.decay)), draw(angle)
    body = draw(angle)
    ball = (bx, by, bs * math.cos(math.radians(bd)), bs * math.sin(math.radians(bd)))
    player = (px, py, ps * math.cos(math.radians(pd)), ps * math.sin(math.radians(pd)), body)
    return ph, ball, player


def model_cycle(ph: Phys, ball: tuple, player: tuple, margin: float = 0.0) -> int:
    return intercept_cycle(ball[:2], ball[2:], player[:2], player[2:4], player[4], ph.ptype(), margin=margin)


# ---- tests -------------------------------------------------------------------------------------------------
@settings(max_examples=120, deadline=None)
@given(situation())
def test_cycle_is_achievable_and_near_the_brute_force_optimum(case):
    ph, ball, player = case
    n = model_cycle(ph, ball, player)
    if n >= NEVER:  # a fast ball running away from a slow type: no strategy may reach it either
        assert brute_intercept(ball, player, ph, ph.kickable, horizon=MAX_CYCLE) >= NEVER
        return
    assume(n <= 40)  # keeps the brute force affordable
    opt = brute_intercept(ball, player, ph, ph.kickable, horizon=n + 3)
    assert opt <= n, f"model claims {n}, no strategy reaches the ball before {opt}"
    assert n <= opt + 2, f"model {n} vs optimum {opt}"


@settings(max_examples=40, deadline=None)
@given(situation(), st.floats(-0.3, 0.3))
def test_margin_is_a_radius_change(case, margin):
    ph, ball, player = case
    n = model_cycle(ph, ball, player, margin)
    assume(n <= 40)
    opt = brute_intercept(ball, player, ph, ph.kickable + margin, horizon=n + 3)
    assert opt <= n <= opt + 2


def parse_command(cmd: str) -> tuple:
    """("turn", M) / ("dash", P, D) / ("kick", P, D) from a command string."""
    name, *args = cmd.strip("()").split()
    return (name, *map(float, args))


@settings(max_examples=80, deadline=None)
@given(situation())
def test_chasing_with_chase_command_arrives_when_predicted(case):
    """Closed loop like the player: re-plan every cycle, send the command, step the oracle."""
    ph, ball, player = case
    n = model_cycle(ph, ball, player)
    assume(n <= 40)
    s, b = player, ball
    got = None
    for m in range(n + 2):
        if reached(s, b, ph.kickable):
            got = m
            break
        cmd = chase_command(b[:2], b[2:], s[:2], s[2:4], s[4], ph.ptype())
        assert cmd is not None
        s, b = player_step(s, parse_command(cmd), ph), ball_step(b, ph)
    assert got is not None, f"predicted {n}, not there after {n + 1}"


def test_known_cases():
    # Facing a ball 10 m ahead at rest: full dashes move 0.6, 0.84, 0.936, ... -> 9 dashes cover 8.33 m
    # (short of 10 - 1.085), 10 cover 9.33 m.
    assert intercept((10.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 0.0) == (10, (10.0, 0.0))
    # Facing away: one turn (180 deg at rest) and the same dashes.
    assert intercept_cycle((10.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 180.0) == 11
    assert intercept_cycle((1.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 90.0) == 0
    # A ball rolling at a standing player: within 1.085 after 5 steps without a dash, so n <= 5.
    n, pt = intercept((5.0, 0.0), (-1.0, 0.0), (0.0, 0.0), (0.0, 0.0), None)
    assert abs(pt[0] - (5.0 - (1 - 0.94**n) / 0.06)) < 1e-9
    assert 5.0 - (1 - 0.94**5) / 0.06 <= 1.085
    assert n <= 5
    # A ball crossing ahead, 3.4 deg off the body axis at cycle 5: five full dashes along the body (-31 deg)
    # cover 4.34 m to (5.72, 2.77), 1.01 m from the ball at (6.39, 2.0). Aimed at the ball (rate 0.977) they
    # end 1.07 m from it, inside 1.085 only without the model's 1.5% rounding margin, and at cycle 6 the ball
    # has left the gap: the model once missed this path and said 16.
    assert intercept_cycle((-1.375, 2.0), (1.75, 0.0), (2.0, 5.0), (0.0, 0.0), -31.0) == 5


def test_unreachable_reports_never():
    n, pt = intercept((0.0, 0.0), (2.8, 0.0), (-40.0, 0.0), (0.0, 0.0), 0.0, max_cycle=10)
    assert n == NEVER
    assert pt == pytest.approx(ball_at((0.0, 0.0), (2.8, 0.0), 10), abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(situation(), st.floats(0.0001, 0.0015))
def test_faster_player_never_later(case, extra_dpr):
    ph, ball, player = case
    fast = Phys(dpr=ph.dpr + extra_dpr, effort=ph.effort, decay=ph.decay, inertia=ph.inertia,
                kick_margin=ph.kick_margin, speed_max=10.0)
    assert model_cycle(fast, ball, player) <= model_cycle(ph, ball, player)


@settings(max_examples=60, deadline=None)
@given(situation(), st.floats(0.0, 2.8), st.floats(0.0, 2.8))
def test_ball_moving_away_faster_is_never_earlier(case, s1, s2):
    ph, ball, player = case
    px, py = player[0], player[1]
    ux, uy = ball[0] - px, ball[1] - py
    d = math.hypot(ux, uy)
    assume(d > 1e-3)
    ux, uy = ux / d, uy / d
    lo, hi = sorted((s1, s2))
    still = (px, py, 0.0, 0.0, player[4])
    n_lo = model_cycle(ph, (ball[0], ball[1], lo * ux, lo * uy), still)
    n_hi = model_cycle(ph, (ball[0], ball[1], hi * ux, hi * uy), still)
    assert n_lo <= n_hi


def test_point_is_the_ball_at_that_cycle():
    ph = Phys()
    ball = (3.0, -4.0, 1.2, 0.7)
    n, pt = intercept(ball[:2], ball[2:], (-6.0, 5.0), (0.1, 0.0), 45.0)
    b = ball
    for _ in range(n):
        b = ball_step(b, ph)
    assert math.hypot(pt[0] - b[0], pt[1] - b[1]) < 1e-9


class _Track:
    def __init__(self, x, y, vx=0.0, vy=0.0, body=None):
        self.x, self.y, self.vx, self.vy, self.body = x, y, vx, vy, body


def test_fastest_picks_the_minimum():
    ball, vel = (0.0, 0.0), (1.0, 0.5)
    tracks = [_Track(-20.0, 3.0, body=0.0), _Track(8.0, 6.0, body=180.0), _Track(15.0, -4.0, 0.2, 0.0, 90.0)]
    who, n, pt = fastest(tracks, ball, vel)
    each = [intercept_cycle(ball, vel, (t.x, t.y), (t.vx, t.vy), t.body) for t in tracks]
    assert n == min(each) and who is tracks[each.index(n)]
    assert pt == pytest.approx(ball_at(ball, vel, n), abs=1e-9)
    assert fastest([], ball, vel)[0] is None


def test_move_model_cache_follows_effort():
    pt = PlayerType()
    assert move_model(pt, 0.8).accel < move_model(pt, 1.0).accel
    assert move_model(pt, 1.0) is move_model(pt, 1.0)


def test_world_helpers_use_the_world_state():
    from team.skills.intercept import (
        OPPONENT_MARGIN,
        SELF_MARGIN,
        fastest_opponent,
        fastest_teammate,
        self_intercept,
    )
    from team.world.players import PlayerTrack
    from team.world.world_model import WorldModel

    wm = WorldModel("Us", "l", 7)
    me, b = wm.me, wm.ball
    me.x, me.y, me.vx, me.vy, me.body, me.effort = -5.0, 2.0, 0.1, 0.0, 30.0, 0.9
    b.x, b.y, b.vx, b.vy, b.last_seen = 4.0, -3.0, -0.8, 0.6, 0
    mate = PlayerTrack("our", 5, False, 10.0, 0.0, 0, 0.1)
    mate.body = 180.0
    opp_near = PlayerTrack("their", 3, False, 3.0, 0.0, 0, 0.1)
    opp_far = PlayerTrack("their", 4, False, 30.0, 20.0, 0, 0.1)
    wm.players.named = {("our", 5): mate, ("their", 3): opp_near, ("their", 4): opp_far}
    n, pt = self_intercept(wm)
    assert pt == pytest.approx(ball_at((4.0, -3.0), (-0.8, 0.6), n), abs=1e-9)
    # Own model: the own type at the own effort, a little inside the kickable area.
    ph = Phys(effort=0.9)
    assert n == intercept_cycle((4.0, -3.0), (-0.8, 0.6), (-5.0, 2.0), (0.1, 0.0), 30.0, ph.ptype(),
                                margin=SELF_MARGIN)
    opt = brute_intercept((4.0, -3.0, -0.8, 0.6), (-5.0, 2.0, 0.1, 0.0, 30.0), ph, ph.kickable + SELF_MARGIN,
                          n + 3)
    assert opt <= n <= opt + 2
    who, n_mate, _ = fastest_teammate(wm)
    assert who is mate and n_mate == intercept_cycle((4.0, -3.0), (-0.8, 0.6), (10.0, 0.0), (0, 0), 180.0)
    who, n_opp, _ = fastest_opponent(wm)
    assert who is opp_near
    assert n_opp == intercept_cycle((4.0, -3.0), (-0.8, 0.6), (3.0, 0.0), (0, 0), None,
                                    margin=OPPONENT_MARGIN)


# ---- live: the real server with its noise switched off ---------------------------------------------------
class LiveField:
    """A synch-mode rcssserver with one left player (fullstate on, noise off) and a trainer that places the
    ball and the player. ``step(cmd)`` sends cmd + (done) and returns the fullstate of the next cycle."""

    NOISE_OFF = ("server::player_rand=0", "server::ball_rand=0", "server::kick_rand=0",
                 "server::wind_none=true", "server::wind_force=0", "server::wind_rand=0")

    def __init__(self, conn, trainer, trainer_addr) -> None:
        self.conn, self.trainer, self.trainer_addr = conn, trainer, trainer_addr
        self.fs = None

    @classmethod
    def session(cls, rcssserver: str, tmp_path):
        """Context manager yielding a LiveField in play_on with the player at (0, 0)."""
        import contextlib
        import socket

        from team.connection import Connection
        from team.server import LocalServer, free_udp_port_block

        @contextlib.contextmanager
        def run():
            port = free_udp_port_block(3)
            args = [f"server::port={port}", f"server::coach_port={port + 1}",
                    f"server::olcoach_port={port + 2}", "server::game_logging=false",
                    "server::text_logging=false", "server::keepaway_logging=false",
                    "server::fullstate_l=true", "server::synch_mode=true", "server::coach=true",
                    "server::connect_wait=1000", *cls.NOISE_OFF]
            with (
                LocalServer(rcssserver, args, port, str(tmp_path)),
                Connection("127.0.0.1", port, "SkillTest") as conn,
                socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as trainer,
            ):
                conn.connect()
                trainer.bind(("127.0.0.1", 0))
                trainer.settimeout(2.0)
                trainer.sendto(b"(init (version 19))\0", ("127.0.0.1", port + 1))
                _, addr = trainer.recvfrom(9000)
                field = cls(conn, trainer, addr)
                field.wait()  # never send (done) before the first (think): it would shift every cycle
                field.step("(move -10 0)")
                field.train("(change_mode play_on)")
                field.step()
                field.step()
                yield field
                conn.bye()

        return run()

    def train(self, text: str) -> None:
        """Send a trainer command and wait for its (ok ...) so it takes effect before this cycle's step."""
        self.trainer.sendto(text.encode() + b"\0", self.trainer_addr)
        while True:
            reply = self.trainer.recv(9000).decode(errors="replace")
            if reply.startswith("(ok"):
                return
            assert not reply.startswith("(error"), f"trainer {text}: {reply}"

    def step(self, cmd: str = "") -> object:
        """Answer the current (think) with cmd + (done); the fullstate of the next cycle."""
        if cmd:
            self.conn.send(cmd)
        self.conn.send("(done)")
        return self.wait()

    def wait(self) -> object:
        """Read until the next (think); the latest fullstate."""
        from team import messages as m
        from team.parse import parse

        while True:
            text = self.conn.recv(5.0)
            assert text is not None, "server stopped talking"
            msg = parse(text)
            if isinstance(msg, m.FullState):
                self.fs = msg
            elif isinstance(msg, m.Think):
                return self.fs

    def place(self, player: tuple, ball: tuple, settle: int = 2) -> tuple[tuple, tuple]:
        """Trainer-move the player (x, y, body, vx, vy) and the ball (x, y, vx, vy); after `settle` steps
        return the exact (player state (x, y, vx, vy, body), ball state) from fullstate."""
        x, y, body, vx, vy = player
        # Park the ball first: a trainer move onto the ball is resolved as a collision at once.
        self.train(f"(move (ball) {x} {y + 20.0} 0 0 0)")
        self.train(f"(move (player SkillTest 1) {x} {y} {body} {vx} {vy})")
        self.train(f"(move (ball) {ball[0]} {ball[1]} 0 {ball[2]} {ball[3]})")
        for _ in range(settle):
            self.step()
        return self.state()

    def state(self) -> tuple[tuple, tuple]:
        fs = self.fs
        (me,) = [p for p in fs.players if p.side == "l" and p.unum == 1]
        return (me.x, me.y, me.vx, me.vy, me.body), tuple(fs.ball)

    @property
    def player_type(self) -> int:
        (me,) = [p for p in self.fs.players if p.side == "l" and p.unum == 1]
        return me.type


@pytest.mark.live
def test_live_chase_arrives_when_predicted(rcssserver, tmp_path):
    """The real server (noise off): the chase reaches the ball no later than intercept_cycle predicted."""
    import random

    rng = random.Random(7)
    diffs = []
    with LiveField.session(rcssserver, tmp_path) as field:
        assert field.player_type == 0
        for _ in range(12):
            bs, bd = rng.uniform(0.0, 2.0), rng.uniform(-math.pi, math.pi)
            ps, pd = rng.uniform(0.0, 0.8), rng.uniform(-math.pi, math.pi)
            ball0 = (rng.uniform(-10, 10), rng.uniform(-10, 10), bs * math.cos(bd), bs * math.sin(bd))
            player0 = (rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-180, 180), ps * math.cos(pd),
                       ps * math.sin(pd))
            s, b = field.place(player0, ball0)
            n = intercept_cycle(b[:2], b[2:], s[:2], s[2:4], s[4])
            if n > 25:
                continue
            got = None
            for m in range(n + 3):
                if math.hypot(b[0] - s[0], b[1] - s[1]) <= PHYS_DEFAULT.kickable:
                    got = m
                    break
                cmd = chase_command(b[:2], b[2:], s[:2], s[2:4], s[4]) or ""
                field.step(cmd)
                s, b = field.state()
            assert got is not None and got <= n + 1, f"predicted {n}, got {got}"
            diffs.append(got - n)
        # The crossing ball of test_known_cases (placed 2 settling steps earlier): met by dashing along the
        # body, not at the ball.
        v = 1.75 / 0.94**2
        s, b = field.place((2.0, 5.0, -31.0, 0.0, 0.0), (-1.375 - v * 1.94, 2.0, v, 0.0))
        assert abs(b[0] + 1.375) < 0.01 and abs(b[2] - 1.75) < 0.01, b
        first = chase_command(b[:2], b[2:], s[:2], s[2:4], s[4])
        arrived = None
        for m in range(7):
            if math.hypot(b[0] - s[0], b[1] - s[1]) <= PHYS_DEFAULT.kickable:
                arrived = m
                break
            field.step(chase_command(b[:2], b[2:], s[:2], s[2:4], s[4]) or "")
            s, b = field.state()
        assert first == "(dash 100 0)" and arrived is not None and arrived <= 5, (first, arrived)
    print("live chase: arrival - prediction", diffs)
    assert len(diffs) >= 4 and sum(diffs) <= 1, diffs


PHYS_DEFAULT = Phys()


def test_non_finite_input_is_a_value_error():
    with pytest.raises(ValueError, match="non-finite"):
        intercept_cycle((math.nan, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 0.0)
    with pytest.raises(ValueError, match="non-finite"):
        intercept((0.0, 0.0), (0.0, 0.0), (0.0, math.inf), (0.0, 0.0), 0.0)


def test_tactics_adapter():
    from team.skills.intercept import make_intercept_fn
    from team.tactics.snapshot import PlayerInfo

    fast = Phys(dpr=0.0068, decay=0.45, inertia=6.25)
    f = make_intercept_fn(types={3: fast.ptype()})
    slow_info = PlayerInfo(5, 6.0, 4.0, body=0.0)
    fast_info = PlayerInfo(6, 6.0, 4.0, body=0.0, ptype=3)
    n = f(slow_info, 0.0, 0.0, 1.0, 0.0, 50)
    assert n == intercept_cycle((0.0, 0.0), (1.0, 0.0), (6.0, 4.0), (0.0, 0.0), 0.0)
    assert f(fast_info, 0.0, 0.0, 1.0, 0.0, 50) <= n
    assert f(slow_info, 0.0, 0.0, 1.0, 0.0, n - 1) is None


@settings(max_examples=40, deadline=None)
@given(situation(), st.lists(hetero(), min_size=2, max_size=5))
def test_envelope_of_types_is_never_later_than_any_of_them(case, types):
    from team.skills.intercept import envelope_model

    _, ball, player = case
    still = (*player[:2], 0.0, 0.0, player[4])
    env = envelope_model([t.ptype() for t in types])
    n_env = intercept_cycle(ball[:2], ball[2:], still[:2], still[2:4], still[4], env)
    for t in types:
        assert n_env <= model_cycle(t, ball, still)
    # Optimistic, but not by much: at most 3 cycles before the best single type's brute-force optimum.
    best = min(types, key=lambda t: model_cycle(t, ball, still))
    assume(n_env <= 40)
    assert brute_intercept(ball, still, best, best.kickable, n_env + 4) <= n_env + 3
