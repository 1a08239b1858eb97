"""Ball interception: the earliest cycle at which a player can have the ball within reach (doc §5.1, §5.3).

Model (noise-free server physics). The ball follows b_n = b_0 + v_0 (1 - d^n) / (1 - d). A player that turns
for t cycles and then dashes k = n - t cycles straight along a unit vector e ends at

    p_n = p_0 + u_0 (1 - q^n) / (1 - q) + e * rate * a * G(k),   G(k) = sum_{j=1..k} (1 - q^j) / (1 - q)

(q = player decay, a = full-power accel, rate = v19 dir_rate of the dash direction relative to the body). This
superposition is exact while the speed cap does not bite; ``a`` is limited to speed_max * (1 - q) so that it
never does (rcssserver draws its types so that this holds anyway). Turn j rotates at most
max_moment / (1 + inertia * |u_0| q^j). Reduced dash power reaches any point of the segment, so cycle n is
feasible when |b_n - inertia_n| - radius <= rate * a * G(k) for some turn count t and either facing (dash
forward) or turning the back to the ball (dash backwards). A skip-ahead bound on how fast that gap can close
keeps the search to a handful of evaluations per player.

Cycle convention: n = number of server steps from now; 0 = the ball is within reach right now.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from typing import Any, NamedTuple

from team.body import param_value
from team.geometry import DEG, RAD

MAX_CYCLE = 100  # search horizon (the ball has lost 99.8% of its speed by then)
NEVER = 1000  # cycle reported when the player cannot reach the ball within the horizon
SELF_MARGIN = -0.1  # own reach: stay a little inside the kickable area (movement noise)
OPPONENT_MARGIN = 0.2  # opponents: unknown type, assume a slightly longer reach (conservative for us)
_ROUND_SAFETY = 0.985  # reach factor when the dash direction is not 0/180 (1 deg rounding of the dash angle)
_MAX_TURNS = 3


class MoveModel(NamedTuple):
    """Precomputed movement tables of one player type (at a given effort)."""

    accel: float  # full-power forward accel, capped so the speed cap never bites
    decay: float  # player_decay
    inertia: float  # inertia_moment
    max_moment: float
    radius: float  # kickable area (centre distance)
    collide: float  # player_size + ball_size: closer than this, ball and player collide
    side_rate: float
    back_rate: float
    vstep: float  # accel / (1 - decay): bound on the growth of the dash reach per cycle
    reach: tuple[float, ...]  # reach[k] = accel * G(k): straight full-power dash distance from rest
    coast: tuple[float, ...]  # coast[n] = (1 - decay^n) / (1 - decay)
    pdecay: tuple[float, ...]  # decay^n


class BallTable(NamedTuple):
    """Geometric series of one ball decay."""

    decay: float
    path: tuple[float, ...]  # (1 - d^n) / (1 - d)
    power: tuple[float, ...]  # d^n


def build_move_model(ptype: Any = None, effort: float | None = None, server: Any = None,
                     horizon: int = MAX_CYCLE) -> MoveModel:
    """MoveModel from a PlayerType / BodyParams / dict (None -> default type 0) and an optional effort."""
    dpr = param_value(ptype, "dash_power_rate", 0.006)
    eff = param_value(ptype, "effort_max", 1.0) if effort is None else float(effort)
    decay = param_value(ptype, "player_decay", 0.4)
    vmax = param_value(ptype, "player_speed_max", 1.05)
    inertia = param_value(ptype, "inertia_moment", 5.0)
    size = param_value(ptype, "player_size", 0.3)
    margin = param_value(ptype, "kickable_margin", 0.7)
    ball_size = param_value(ptype, "ball_size", param_value(server, "ball_size", 0.085))
    max_power = param_value(ptype, "max_dash_power", param_value(server, "max_dash_power", 100.0))
    accel_max = param_value(server, "player_accel_max", param_value(ptype, "player_accel_max", 1.0))
    max_moment = param_value(server, "maxmoment", param_value(ptype, "max_moment", 180.0))
    side = param_value(server, "side_dash_rate", param_value(ptype, "side_dash_rate", 0.4))
    back = param_value(server, "back_dash_rate", param_value(ptype, "back_dash_rate", 0.7))
    a = min(max_power * dpr * eff, accel_max, vmax * (1.0 - decay))
    reach = [0.0]
    coast = [0.0]
    pdec = [1.0]
    w = 0.0  # speed after k dashes (before decay) from rest
    u = 0.0
    for _ in range(horizon + 1):
        w = u + a
        reach.append(reach[-1] + w)
        u = w * decay
        coast.append(coast[-1] + pdec[-1])
        pdec.append(pdec[-1] * decay)
    return MoveModel(a, decay, inertia, max_moment, size + ball_size + margin, size + ball_size, side, back,
                     a / (1.0 - decay), tuple(reach), tuple(coast), tuple(pdec))


def build_ball_table(decay: float = 0.94, horizon: int = MAX_CYCLE) -> BallTable:
    """Geometric-series tables of the ball path for `decay`."""
    path = [0.0]
    power = [1.0]
    for _ in range(horizon + 1):
        path.append(path[-1] + power[-1])
        power.append(power[-1] * decay)
    return BallTable(decay, tuple(path), tuple(power))


def envelope_model(ptypes: Iterable[Any], horizon: int = MAX_CYCLE) -> MoveModel:
    """Optimistic union of several types (e.g. all 18 the server announced) for a player of unknown type:
    the largest dash reach at every k, the largest kickable radius, the smallest inertia and the largest decay
    (more coasting). Never later than any of the types for a player at rest; with velocity nearly so."""
    models = [build_move_model(p, horizon=horizon) for p in ptypes]
    if not models:
        return DEFAULT_MODEL
    reach = tuple(max(m.reach[k] for m in models) for k in range(len(models[0].reach)))
    slow = max(models, key=lambda m: m.decay)
    first = models[0]
    return MoveModel(max(m.accel for m in models), slow.decay, min(m.inertia for m in models),
                     first.max_moment, max(m.radius for m in models), min(m.collide for m in models),
                     first.side_rate, first.back_rate, max(m.vstep for m in models), reach, slow.coast,
                     slow.pdecay)


DEFAULT_MODEL = build_move_model()
DEFAULT_BALL = build_ball_table()
_model_cache: dict[int, tuple[Any, float | None, MoveModel]] = {}
_ball_cache: dict[float, BallTable] = {0.94: DEFAULT_BALL}


def move_model(ptype: Any = None, effort: float | None = None) -> MoveModel:
    """Cached MoveModel of a player type object (by identity) at `effort` (None = the type's effort_max)."""
    if ptype is None and effort is None:
        return DEFAULT_MODEL
    if isinstance(ptype, MoveModel):
        return ptype
    hit = _model_cache.get(id(ptype))
    if hit is not None and hit[0] is ptype and hit[1] == effort:
        return hit[2]
    mm = build_move_model(ptype, effort)
    if len(_model_cache) > 256:
        _model_cache.clear()
    _model_cache[id(ptype)] = (ptype, effort, mm)
    return mm


def ball_table(decay: float = 0.94) -> BallTable:
    """Cached BallTable for `decay`."""
    bt = _ball_cache.get(decay)
    if bt is None:
        bt = _ball_cache[decay] = build_ball_table(decay)
    return bt


def ball_at(ball_pos: Sequence[float], ball_vel: Sequence[float], n: int,
            decay: float = 0.94) -> tuple[float, float]:
    """Ball position after n steps without kicks (closed form)."""
    if n <= 0:
        return (float(ball_pos[0]), float(ball_pos[1]))
    f = (1.0 - decay**n) / (1.0 - decay)
    return (ball_pos[0] + ball_vel[0] * f, ball_pos[1] + ball_vel[1] * f)


def _dir_rate(a: float, side: float, back: float) -> float:
    """v19 dash efficiency for |dash direction| a in [0, 180]."""
    if a <= 90.0:
        return side + (1.0 - side) * (1.0 - a / 90.0)
    return back - (back - side) * (1.0 - (a - 90.0) / 90.0)


def _turn_capacity(speed: float, mm: MoveModel) -> list[float]:
    """cum[t] = largest rotation (deg) of t full turns starting at `speed`, which decays meanwhile."""
    cum = [0.0]
    for _ in range(_MAX_TURNS):
        cum.append(cum[-1] + mm.max_moment / (1.0 + mm.inertia * speed))
        speed *= mm.decay
    return cum


_OFF_STEPS = (0.0, 0.35, 0.7)  # dash angles tried within the window that can pass the ball, as fractions


def _option(ang: float, n: int, need: float, radius: float, cum: list[float],
            mm: MoveModel) -> tuple[int, float, bool, bool] | None:
    """First (turns, |dash angle| after them, aimed at the ball, back turned to it) that covers `need` metres
    by cycle n; None when none does.

    ``ang`` = |angle| between the body and the ball's direction; ``need`` = distance to the ball - radius.
    After the turns the dash goes at the ball (the rate of its direction, less a rounding margin) or, when
    that falls short, at an integer angle nearer the body axis (forwards or backwards, `_pass_angle`).
    """
    reach = mm.reach
    side = mm.side_rate
    back = mm.back_rate
    dist = need + radius
    window = -1.0  # asin(radius / dist) in degrees, computed when first needed (most calls return before)
    for t in range(min(_MAX_TURNS, n) + 1):
        r = reach[n - t]
        if r < need:
            return None
        turned = cum[t]
        alpha = ang - turned
        if alpha <= 0.0:
            return (t, 0.0, True, False)  # facing the ball: dash straight ahead
        if _dir_rate(alpha, side, back) * _ROUND_SAFETY * r >= need:
            return (t, alpha, True, False)
        beta = 180.0 - ang - turned  # turning the back towards the ball and dashing backwards
        rate = back if beta <= 0.0 else _dir_rate(180.0 - beta, side, back) * _ROUND_SAFETY
        if rate * r >= need:
            return (t, 180.0 - max(beta, 0.0), True, True)
        if window < 0.0:
            window = math.asin(min(1.0, radius / dist)) * RAD
        theta = _pass_angle(alpha, False, window, need, dist, radius, r, side, back)
        if theta is not None:
            return (t, theta, False, False)
        if beta > 0.0:
            theta = _pass_angle(beta, True, window, need, dist, radius, r, side, back)
            if theta is not None:
                return (t, theta, False, True)
    return None


def _pass_angle(res: float, backwards: bool, window: float, need: float, dist: float, radius: float, r: float,
                side: float, back: float) -> float | None:
    """|Dash angle| (from the body) of an integer dash between the body axis (or its back, ``backwards``) and
    a ball ``res`` > 0 degrees off it whose better rate carries the player past the ball within ``radius``;
    None when none of the sampled angles does. Exact: that angle is sent as it is. Only angles within
    ``window`` = asin(radius / dist) of the ball can pass it, and none helps when the best rate there falls
    short of `need`: two cheap tests before any trigonometry."""
    lo = max(0.0, res - window)
    base = 180.0 if backwards else 0.0
    if lo >= 90.0 or _dir_rate(abs(base - lo), side, back) * r < need:
        return None
    for frac in _OFF_STEPS:
        theta = float(round(lo + (res - lo) * frac))
        if _straight_ok(res - theta, dist, radius, _dir_rate(abs(base - theta), side, back) * r):
            return abs(base - theta)
    return None


def _straight_ok(off: float, dist: float, radius: float, r: float) -> bool:
    """Does a straight dash of up to r metres pass within radius of a point `dist` away, `off` degrees off its
    line?"""
    if abs(off) >= 90.0:
        return False
    a = abs(off) * DEG
    along = dist * math.cos(a)
    lat = dist * math.sin(a)
    if r >= along:
        return lat <= radius
    return (along - r) ** 2 + lat * lat <= radius * radius


def _search(bx: float, by: float, bvx: float, bvy: float, px: float, py: float, pvx: float, pvy: float,
            body: float | None, mm: MoveModel, radius: float, bt: BallTable,
            max_cycle: int) -> int:
    """Earliest feasible cycle (see module doc), or NEVER."""
    path = bt.path
    bpow = bt.power
    reach = mm.reach
    coast = mm.coast
    pdec = mm.pdecay
    horizon = min(max_cycle, len(path) - 2, len(reach) - 2)
    bs = math.sqrt(bvx * bvx + bvy * bvy)
    ps = math.sqrt(pvx * pvx + pvy * pvy)
    vstep = mm.vstep
    cum: list[float] | None = None
    n = 0
    while n <= horizon:
        f = path[n]
        c = coast[n]
        dx = bx + bvx * f - px - pvx * c
        dy = by + bvy * f - py - pvy * c
        need = math.sqrt(dx * dx + dy * dy) - radius
        gap = need - reach[n]
        if gap > 0.0:
            n += max(1, math.ceil(gap / (bs * bpow[n] + ps * pdec[n] + vstep)))
            continue
        if need <= 0.0 or body is None:
            return n
        # Turn cost: the dash direction e points from the inertia point to the ball at cycle n.
        ang = abs((math.atan2(dy, dx) * RAD - body + 180.0) % 360.0 - 180.0)
        if cum is None:
            cum = _turn_capacity(ps, mm)
        if _option(ang, n, need, radius, cum, mm) is not None:
            return n
        n += 1
    return NEVER


def _check(bx: float, by: float, bvx: float, bvy: float, pp: Sequence[float], pv: Sequence[float],
           body: float | None) -> None:
    """ValueError naming the input when a coordinate is NaN or infinite (one isfinite on the sum)."""
    if not math.isfinite(bx + by + bvx + bvy + pp[0] + pp[1] + pv[0] + pv[1] + (body or 0.0)):
        raise ValueError(f"intercept: non-finite input ball=({bx}, {by}) v=({bvx}, {bvy}) player={tuple(pp)} "
                         f"v={tuple(pv)} body={body}")


def intercept(
    ball_pos: Sequence[float],
    ball_vel: Sequence[float],
    player_pos: Sequence[float],
    player_vel: Sequence[float] = (0.0, 0.0),
    body: float | None = None,
    ptype: Any = None,
    *,
    margin: float = 0.0,
    effort: float | None = None,
    ball_decay: float = 0.94,
    max_cycle: int = MAX_CYCLE,
) -> tuple[int, tuple[float, float]]:
    """(cycle, ball point) at which the player can first have the ball within kickable_area + margin.

    Velocities are as reported (already decayed: the next step moves by them). ``body`` in degrees (None =
    unknown: no turn cost). ``ptype``: PlayerType, BodyParams, dict, a MoveModel or None (default type).
    Returns (NEVER, ball position at max_cycle) when unreachable within max_cycle (which is capped at the
    tables' horizon, MAX_CYCLE).
    """
    mm = ptype if isinstance(ptype, MoveModel) else move_model(ptype, effort)
    bt = DEFAULT_BALL if ball_decay == 0.94 else ball_table(ball_decay)
    bx, by = ball_pos[0], ball_pos[1]
    bvx, bvy = ball_vel[0], ball_vel[1]
    _check(bx, by, bvx, bvy, player_pos, player_vel, body)
    n = _search(bx, by, bvx, bvy, player_pos[0], player_pos[1], player_vel[0], player_vel[1], body, mm,
                mm.radius + margin, bt, max_cycle)
    f = bt.path[max(0, min(n, max_cycle, len(bt.path) - 1))]
    return (n, (bx + bvx * f, by + bvy * f))


def intercept_cycle(
    ball_pos: Sequence[float],
    ball_vel: Sequence[float],
    player_pos: Sequence[float],
    player_vel: Sequence[float] = (0.0, 0.0),
    body: float | None = None,
    ptype: Any = None,
    *,
    margin: float = 0.0,
    effort: float | None = None,
    ball_decay: float = 0.94,
    max_cycle: int = MAX_CYCLE,
) -> int:
    """Earliest cycle only (see ``intercept``); NEVER when unreachable within max_cycle."""
    mm = ptype if isinstance(ptype, MoveModel) else move_model(ptype, effort)
    bt = DEFAULT_BALL if ball_decay == 0.94 else ball_table(ball_decay)
    _check(ball_pos[0], ball_pos[1], ball_vel[0], ball_vel[1], player_pos, player_vel, body)
    return _search(ball_pos[0], ball_pos[1], ball_vel[0], ball_vel[1], player_pos[0], player_pos[1],
                   player_vel[0], player_vel[1], body, mm, mm.radius + margin, bt, max_cycle)



def _fmt(v: float) -> str:
    """Compact number for a command: at most 2 decimals, no trailing zeros."""
    s = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def chase_command(
    ball_pos: Sequence[float],
    ball_vel: Sequence[float],
    player_pos: Sequence[float],
    player_vel: Sequence[float],
    body: float,
    ptype: Any = None,
    *,
    margin: float = 0.0,
    effort: float | None = None,
    ball_decay: float = 0.94,
    max_cycle: int = MAX_CYCLE,
    land: float | None = None,
    scale_within: int = 2,
) -> str | None:
    """`(turn M)` or `(dash P D)` along the model's fastest way to the ball; None when it is within reach now
    (kick instead) or unreachable.

    The dash aims from the inertia point at the ball's position at the intercept cycle. Within
    ``scale_within`` cycles of it the power is scaled so that the player would stop ``land`` metres short of
    the ball (default: halfway between the collision circle and the reach radius), which avoids running into
    it; before that it is full (spare reach absorbs movement noise). Re-plan every cycle.
    """
    mm = ptype if isinstance(ptype, MoveModel) else move_model(ptype, effort)
    bt = DEFAULT_BALL if ball_decay == 0.94 else ball_table(ball_decay)
    radius = mm.radius + margin
    bx, by, bvx, bvy = ball_pos[0], ball_pos[1], ball_vel[0], ball_vel[1]
    px, py, pvx, pvy = player_pos[0], player_pos[1], player_vel[0], player_vel[1]
    n = _search(bx, by, bvx, bvy, px, py, pvx, pvy, body, mm, radius, bt, max_cycle)
    if n == 0 or n >= NEVER:
        return None
    f, c = bt.path[n], mm.coast[n]
    dx = bx + bvx * f - px - pvx * c
    dy = by + bvy * f - py - pvy * c
    dist = math.sqrt(dx * dx + dy * dy)
    rel = ((math.atan2(dy, dx) * RAD - body + 180.0) % 360.0 - 180.0) if dist > 0.0 else 0.0
    ps = math.sqrt(pvx * pvx + pvy * pvy)
    opt = _option(abs(rel), n, dist - radius, radius, _turn_capacity(ps, mm), mm) if dist > radius else None
    if opt is not None and opt[0] > 0:
        diff = rel + 180.0 if opt[3] else rel
        diff = (diff + 180.0) % 360.0 - 180.0
        moment = max(-mm.max_moment, min(mm.max_moment, diff * (1.0 + mm.inertia * ps)))
        return f"(turn {_fmt(moment)})"
    if land is None:
        land = 0.5 * (radius + mm.collide)
    if opt is not None and not opt[2]:  # off the ball's line: the path passes it; stop level with it
        theta = math.copysign(opt[1], rel)
        off = abs(rel - theta) * DEG
        lat = dist * math.sin(off)
        along = dist * math.cos(off) - math.sqrt(max(0.0, land * land - lat * lat))
    else:
        theta = float(round(rel))
        along = dist - land
    reach = _dir_rate(abs(theta), mm.side_rate, mm.back_rate) * mm.reach[n]
    if along <= 0.0 or reach <= 0.0:
        return f"(dash 0 {_fmt(theta)})"
    power = 100.0 if n > scale_within else 100.0 * min(1.0, along / reach)
    return f"(dash {_fmt(power)} {_fmt(theta)})"


def fastest(
    tracks: Iterable[Any],
    ball_pos: Sequence[float],
    ball_vel: Sequence[float],
    ptype: Any = None,
    *,
    margin: float = 0.0,
    ball_decay: float = 0.94,
    max_cycle: int = MAX_CYCLE,
) -> tuple[Any | None, int, tuple[float, float]]:
    """(track, cycle, point) of the track (anything with x, y, vx, vy, body) that reaches the ball first.

    All tracks share one movement model (``ptype``; default type when None). (None, NEVER, ...) when empty.
    """
    mm = ptype if isinstance(ptype, MoveModel) else move_model(ptype)
    bt = DEFAULT_BALL if ball_decay == 0.94 else ball_table(ball_decay)
    bx, by = ball_pos[0], ball_pos[1]
    bvx, bvy = ball_vel[0], ball_vel[1]
    radius = mm.radius + margin
    best = None
    best_n = NEVER
    for t in tracks:
        n = _search(bx, by, bvx, bvy, t.x, t.y, t.vx, t.vy, t.body, mm, radius, bt,
                    min(max_cycle, best_n))
        if n < best_n:
            best, best_n = t, n
    f = bt.path[max(0, min(best_n, max_cycle, len(bt.path) - 1))]
    return (best, best_n, (bx + bvx * f, by + bvy * f))


InterceptFn = Callable[[Any, float, float, float, float, int], "int | None"]


def make_intercept_fn(margin: float = 0.0, types: dict[int, Any] | None = None,
                      ball_decay: float = 0.94) -> InterceptFn:
    """Adapter for team.tactics' InterceptFn: f(info, bx, by, vx, vy, horizon) -> cycle, or None beyond
    horizon. ``info`` needs x, y and may have vx, vy, body, ptype (an id looked up in ``types``; unknown ->
    default type). (vx, vy) is the ball's first-step velocity (a kick given now)."""
    models = {k: move_model(v) for k, v in (types or {}).items()}

    def f(info: Any, bx: float, by: float, vx: float, vy: float, horizon: int) -> int | None:
        mm = models.get(getattr(info, "ptype", -1), DEFAULT_MODEL)
        n = intercept_cycle((bx, by), (vx, vy), (info.x, info.y),
                            (getattr(info, "vx", 0.0), getattr(info, "vy", 0.0)), getattr(info, "body", None),
                            mm, margin=margin, ball_decay=ball_decay, max_cycle=horizon)
        return None if n > horizon else n

    return f


def self_intercept(world: Any, margin: float = SELF_MARGIN) -> tuple[int, tuple[float, float]]:
    """Own interception (cycle, point) from a WorldModel, with the own type and current effort."""
    me = world.me
    b = world.ball
    mm = move_model(me.params, me.effort)
    return intercept((b.x, b.y), (b.vx, b.vy), (me.x, me.y), (me.vx, me.vy), me.body, mm, margin=margin,
                     ball_decay=b.decay)


def fastest_teammate(world: Any, margin: float = 0.0) -> tuple[Any | None, int, tuple[float, float]]:
    """(track, cycle, point) of the teammate (not self) who reaches the ball first; default type model."""
    b = world.ball
    return fastest(world.teammates, (b.x, b.y), (b.vx, b.vy), margin=margin, ball_decay=b.decay)


def fastest_opponent(world: Any,
                     margin: float = OPPONENT_MARGIN) -> tuple[Any | None, int, tuple[float, float]]:
    """(track, cycle, point) of the opponent who reaches the ball first; default type plus a reach margin."""
    b = world.ball
    return fastest(world.opponents, (b.x, b.y), (b.vx, b.vy), margin=margin, ball_decay=b.decay)
