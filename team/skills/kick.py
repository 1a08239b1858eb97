"""Kick planning (doc §5.3): 1-3 kicks that give the ball a wanted first-step velocity.

Kick model (noise-free): a kick of power P and direction D (relative to the body) accelerates the ball by
P * rate along body + D, where rate = kick_power_rate * (1 - 0.25 dir_diff/180 - 0.25 gap/kickable_margin)
depends on the ball's angle to the body (dir_diff) and its gap to the body; |accel| <= 2.7, |v| <= 3.0; the
ball then moves by its velocity and decays by 0.94. The player coasts meanwhile (no dash between kicks).

"First-step velocity" = the ball's velocity right after the kick, i.e. its displacement in the next step
(the value a sense/see shows one cycle later is this times ball_decay). Positions are relative to the player
(ball - player) in the team's frame; velocities are as reported (already decayed).

One kick reaches a disc around the current ball velocity. When the wanted velocity lies outside it, the
planner first moves the ball to one or two intermediate points of a precomputed grid inside the kickable
area (never closer than player_size + ball_size + a safety margin to the body) from which the last kick can
make it.
Multi-kick search is vectorised over the grid (numpy on arrays, not scalars).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from team.body import param_value
from team.geometry import DEG, RAD

BALL_ACCEL_MAX = 2.7
BALL_SPEED_MAX = 3.0
SAFETY = 0.08  # intermediate balls keep this distance from the collision circle and the kickable-area edge
_EPS = 1e-9
_RINGS, _SECTORS = 6, 36  # grid of the 2-kick search (216 points)
_RINGS3, _SECTORS3 = 3, 18  # coarser grid for the 3-kick pair search (54 x 54 pairs at most)
TOLERANCE = 0.02  # m/cycle: a plan with fewer kicks wins when its velocity is within this of the wanted one


class KickParams(NamedTuple):
    """What the kick model needs from the player type and the server params."""

    player_size: float = 0.3
    ball_size: float = 0.085
    kickable_margin: float = 0.7
    kick_power_rate: float = 0.027
    ball_decay: float = 0.94
    player_decay: float = 0.4
    max_power: float = 100.0
    accel_max: float = BALL_ACCEL_MAX
    speed_max: float = BALL_SPEED_MAX

    @property
    def kickable_area(self) -> float:
        """Centre distance at which the ball is kickable."""
        return self.player_size + self.ball_size + self.kickable_margin

    @property
    def collide_dist(self) -> float:
        """Centre distance below which ball and player collide."""
        return self.player_size + self.ball_size


class KickPlan(NamedTuple):
    """Kicks (power, dir relative to the body) and the ball positions (relative to the player) before each.

    ``velocity`` is the first-step velocity the last kick gives; ``exact`` when it is within the tolerance of
    the wanted one (otherwise it is the closest one found); ``error`` = |velocity - wanted|.
    """

    kicks: tuple[tuple[float, float], ...]
    positions: tuple[tuple[float, float], ...]
    velocity: tuple[float, float]
    exact: bool
    error: float

    @property
    def command(self) -> str:
        """The first kick as a command string."""
        return kick_command(*self.kicks[0])

    @property
    def n_kicks(self) -> int:
        """Number of kicks in the plan."""
        return len(self.kicks)


def kick_params(ptype: Any = None, server: Any = None) -> KickParams:
    """KickParams from a PlayerType / BodyParams / dict and ServerParams (missing values: v19 defaults)."""
    if isinstance(ptype, KickParams):
        return ptype
    return KickParams(
        player_size=param_value(ptype, "player_size", param_value(server, "player_size", 0.3)),
        ball_size=param_value(ptype, "ball_size", param_value(server, "ball_size", 0.085)),
        kickable_margin=param_value(ptype, "kickable_margin", param_value(server, "kickable_margin", 0.7)),
        kick_power_rate=param_value(ptype, "kick_power_rate", param_value(server, "kick_power_rate", 0.027)),
        ball_decay=param_value(server, "ball_decay", param_value(ptype, "ball_decay", 0.94)),
        player_decay=param_value(ptype, "player_decay", param_value(server, "player_decay", 0.4)),
        max_power=param_value(server, "maxpower", 100.0),
        accel_max=param_value(server, "ball_accel_max", BALL_ACCEL_MAX),
        speed_max=param_value(server, "ball_speed_max", BALL_SPEED_MAX),
    )


DEFAULT_KICK = KickParams()


def _fmt(v: float) -> str:
    """Compact number: at most 3 decimals, no trailing zeros."""
    s = f"{v:.3f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def kick_command(power: float, direction: float) -> str:
    """`(kick POWER DIR)` with compact numbers."""
    return f"(kick {_fmt(power)} {_fmt(direction)})"


def kick_rate(rx: float, ry: float, body: float, kp: KickParams = DEFAULT_KICK) -> float:
    """Accel per unit of power for a ball at (rx, ry) relative to the player; 0 when not kickable."""
    dist = math.sqrt(rx * rx + ry * ry)
    if dist > kp.kickable_area:
        return 0.0
    dir_diff = abs((math.atan2(ry, rx) * RAD - body + 180.0) % 360.0 - 180.0) if dist > 0.0 else 0.0
    gap = dist - kp.player_size - kp.ball_size  # the server does not clamp it
    return kp.kick_power_rate * (1.0 - 0.25 * dir_diff / 180.0 - 0.25 * gap / kp.kickable_margin)


def max_accel(rx: float, ry: float, body: float, kp: KickParams = DEFAULT_KICK) -> float:
    """Largest accel one kick can give the ball at (rx, ry) relative to the player (0 when not kickable)."""
    return min(kp.max_power * kick_rate(rx, ry, body, kp), kp.accel_max)


def _max_speed_along(bvx: float, bvy: float, ux: float, uy: float, accel: float, cap: float) -> float:
    """Largest s with |s u - v| <= accel (s >= 0), capped at `cap`; 0 when the disc misses the ray."""
    vu = bvx * ux + bvy * uy
    disc = vu * vu - (bvx * bvx + bvy * bvy) + accel * accel
    if disc < 0.0:
        return 0.0
    return max(0.0, min(vu + math.sqrt(disc), cap))


def max_first_speed(ball_rel: tuple[float, float], ball_vel: tuple[float, float], body: float,
                    direction: float, ptype: Any = None) -> float:
    """Largest first-step speed one kick can give the ball along `direction` (deg, team frame)."""
    kp = ptype if isinstance(ptype, KickParams) else kick_params(ptype)
    a = max_accel(ball_rel[0], ball_rel[1], body, kp)
    if a <= 0.0:
        return 0.0
    t = direction * DEG
    return _max_speed_along(ball_vel[0], ball_vel[1], math.cos(t), math.sin(t), a, kp.speed_max)


def _kick_for(ax: float, ay: float, rate: float, body: float) -> tuple[float, float]:
    """(power, dir) producing accel (ax, ay) at kick rate `rate`."""
    a = math.hypot(ax, ay)
    if a < _EPS or rate <= 0.0:
        return (0.0, 0.0)
    d = (math.atan2(ay, ax) * RAD - body + 180.0) % 360.0 - 180.0
    return (a / rate, d)


def one_kick(ball_rel: tuple[float, float], ball_vel: tuple[float, float], body: float,
             velocity: tuple[float, float], ptype: Any = None) -> tuple[float, float] | None:
    """(power, dir) of the single kick giving first-step velocity `velocity`, or None when out of reach."""
    kp = ptype if isinstance(ptype, KickParams) else kick_params(ptype)
    rate = kick_rate(ball_rel[0], ball_rel[1], body, kp)
    ax, ay = velocity[0] - ball_vel[0], velocity[1] - ball_vel[1]
    if rate <= 0.0 or math.hypot(*velocity) > kp.speed_max + 1e-9:
        return None
    if math.hypot(ax, ay) > min(kp.max_power * rate, kp.accel_max) + 1e-9:
        return None
    p, d = _kick_for(ax, ay, rate, body)
    return (min(p, kp.max_power), d)


def stop_ball(ball_rel: tuple[float, float], ball_vel: tuple[float, float], body: float,
              ptype: Any = None) -> str | None:
    """Kick that cancels the ball's velocity (as much as one kick can); None when the ball is not kickable."""
    kp = ptype if isinstance(ptype, KickParams) else kick_params(ptype)
    rate = kick_rate(ball_rel[0], ball_rel[1], body, kp)
    if rate <= 0.0:
        return None
    ax, ay = -ball_vel[0], -ball_vel[1]
    a = math.hypot(ax, ay)
    amax = min(kp.max_power * rate, kp.accel_max)
    if a > amax:
        ax, ay = ax * amax / a, ay * amax / a
    p, d = _kick_for(ax, ay, rate, body)
    return kick_command(min(p, kp.max_power), d)


# ---- multi-kick grid --------------------------------------------------------------------------------------
class _Grid(NamedTuple):
    rad: np.ndarray  # ring radius of each point
    ang: np.ndarray  # angle relative to the body (deg)
    amax: np.ndarray  # largest accel a kick from this point can give


_grid_cache: dict[tuple[KickParams, float, int, int], _Grid] = {}


def _grid(kp: KickParams, safety: float, n_rings: int = _RINGS, n_sectors: int = _SECTORS) -> _Grid:
    """Candidate intermediate ball positions (body frame) with their maximal kick accel."""
    key = (kp, safety, n_rings, n_sectors)
    g = _grid_cache.get(key)
    if g is not None:
        return g
    lo = kp.collide_dist + safety
    hi = kp.kickable_area - safety
    rings = np.linspace(lo, hi, n_rings) if hi > lo else np.array([0.5 * (lo + hi)])
    angs = np.arange(n_sectors) * (360.0 / n_sectors) - 180.0 + 180.0 / n_sectors
    rad, ang = (a.ravel() for a in np.meshgrid(rings, angs, indexing="ij"))
    gap = rad - kp.collide_dist
    rate = kp.kick_power_rate * (1.0 - 0.25 * np.abs(ang) / 180.0 - 0.25 * gap / kp.kickable_margin)
    amax = np.minimum(kp.max_power * rate, kp.accel_max)
    g = _Grid(rad, ang, amax)
    if len(_grid_cache) > 64:
        _grid_cache.clear()
    _grid_cache[key] = g
    return g


def _team_grid(kp: KickParams, safety: float, n_rings: int, n_sectors: int, c: float,
               s: float) -> tuple[_Grid, np.ndarray, np.ndarray]:
    """The grid and its points in the team frame (relative to the player) for a body with cos c, sin s."""
    g = _grid(kp, safety, n_rings, n_sectors)
    gbx = g.rad * np.cos(g.ang * DEG)
    gby = g.rad * np.sin(g.ang * DEG)
    return g, gbx * c - gby * s, gbx * s + gby * c


def _closest_point(cx: float, cy: float, radius: float, tx: float, ty: float,
                   cap: float) -> tuple[float, float, float]:
    """Scalar version of _closest_in_disc."""
    dx, dy = tx - cx, ty - cy
    d = math.sqrt(dx * dx + dy * dy)
    k = radius / d if d > radius else 1.0
    wx, wy = cx + dx * k, cy + dy * k
    s = math.sqrt(wx * wx + wy * wy)
    if s > cap:
        wx, wy = wx * cap / s, wy * cap / s
    return wx, wy, math.hypot(tx - wx, ty - wy)


def _closest_in_disc(cx: np.ndarray, cy: np.ndarray, radius: np.ndarray, tx: float, ty: float,
                     cap: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Point of each disc (centre c, radius) closest to t, speed-capped like the server, and its error."""
    dx, dy = tx - cx, ty - cy
    d = np.hypot(dx, dy)
    k = np.where(d > radius, radius / np.maximum(d, _EPS), 1.0)
    wx, wy = cx + dx * k, cy + dy * k
    s = np.hypot(wx, wy)
    c = np.where(s > cap, cap / np.maximum(s, _EPS), 1.0)
    wx, wy = wx * c, wy * c
    return wx, wy, np.hypot(tx - wx, ty - wy)


def plan_kick(
    ball_rel: tuple[float, float],
    ball_vel: tuple[float, float],
    body: float,
    direction: float,
    speed: float,
    ptype: Any = None,
    *,
    player_vel: tuple[float, float] = (0.0, 0.0),
    max_kicks: int = 3,
    tolerance: float = TOLERANCE,
    safety: float = SAFETY,
) -> KickPlan | None:
    """Plan of 1..max_kicks kicks giving the ball first-step velocity `speed` along `direction` (deg).

    ``ball_rel`` = ball - player, ``ball_vel`` and ``player_vel`` as reported. A plan with fewer kicks wins
    when its error is within ``tolerance``; otherwise the plan with the smallest error (``exact`` False when
    it exceeds tolerance). None when the ball is not kickable. The ball stays inside the kickable area and
    outside the collision circle (plus ``safety``) between kicks, and clear of the body after the last kick.
    """
    kp = ptype if isinstance(ptype, KickParams) else kick_params(ptype)
    rx, ry = float(ball_rel[0]), float(ball_rel[1])
    bvx, bvy = float(ball_vel[0]), float(ball_vel[1])
    pvx, pvy = float(player_vel[0]), float(player_vel[1])
    if not math.isfinite(rx + ry + bvx + bvy + pvx + pvy + body + direction + speed):
        raise ValueError(f"plan_kick: non-finite input ball_rel=({rx}, {ry}) ball_vel=({bvx}, {bvy}) "
                         f"player_vel=({pvx}, {pvy}) body={body} direction={direction} speed={speed}")
    rate0 = kick_rate(rx, ry, body, kp)
    if rate0 <= 0.0:
        return None
    speed = min(max(speed, 0.0), kp.speed_max)
    t = direction * DEG
    tx, ty = speed * math.cos(t), speed * math.sin(t)
    a0 = min(kp.max_power * rate0, kp.accel_max)
    bd, pd = kp.ball_decay, kp.player_decay
    clear = kp.collide_dist + 1e-3

    # One kick.
    w1x, w1y, e1 = _closest_point(bvx, bvy, a0, tx, ty, kp.speed_max)
    best = _single(rx, ry, bvx, bvy, pvx, pvy, body, rate0, w1x, w1y, e1, clear, tolerance)
    if (best is not None and best.error <= tolerance) or max_kicks < 2:
        return best if best is not None else _fallback_stop(rx, ry, bvx, bvy, body, rate0, a0, tx, ty)

    c, s = math.cos(body * DEG), math.sin(body * DEG)
    g, gx, gy = _team_grid(kp, safety, _RINGS, _SECTORS, c, s)
    # First kick moves the ball to grid point i: w0 = g_i - r0 + pv0.
    w0x, w0y = gx - rx + pvx, gy - ry + pvy
    ok1 = (np.hypot(w0x - bvx, w0y - bvy) <= a0) & (np.hypot(w0x, w0y) <= kp.speed_max)
    idx = np.nonzero(ok1)[0]
    if idx.size == 0:
        return best if best is not None else _fallback_stop(rx, ry, bvx, bvy, body, rate0, a0, tx, ty)
    # Two kicks: last kick from g_i with ball velocity 0.94 w0_i, player velocity pv0 * decay.
    cvx, cvy = w0x[idx] * bd, w0y[idx] * bd
    fx, fy, e2 = _closest_in_disc(cvx, cvy, g.amax[idx], tx, ty, kp.speed_max)
    pv1x, pv1y = pvx * pd, pvy * pd
    after = np.hypot(gx[idx] + fx - pv1x, gy[idx] + fy - pv1y)  # ball - player after the last kick
    e2 = np.where(after > clear, e2, np.inf)
    j = int(np.argmin(e2 - 1e-6 * g.amax[idx]))
    if np.isfinite(e2[j]) and (best is None or e2[j] < best.error - tolerance):
        i = int(idx[j])
        best = _make_plan(kp, body, [(rx, ry, bvx, bvy), (float(gx[i]), float(gy[i]), float(cvx[j]),
                                                          float(cvy[j]))],
                          [(float(w0x[i]), float(w0y[i])), (float(fx[j]), float(fy[j]))], tx, ty, tolerance)
    if best is not None and (best.error <= tolerance or max_kicks < 3):
        return best
    # Three kicks: g_i (reachable now) -> g_k -> last kick, on the coarse grid.
    g, gx, gy = _team_grid(kp, safety, _RINGS3, _SECTORS3, c, s)
    w0x, w0y = gx - rx + pvx, gy - ry + pvy
    ok1 = (np.hypot(w0x - bvx, w0y - bvy) <= a0) & (np.hypot(w0x, w0y) <= kp.speed_max)
    idx = np.nonzero(ok1)[0]
    if idx.size == 0:
        return best if best is not None else _fallback_stop(rx, ry, bvx, bvy, body, rate0, a0, tx, ty)
    cvx, cvy = w0x[idx] * bd, w0y[idx] * bd
    w1x_ = gx[None, :] - gx[idx, None] + pv1x  # (len(idx), m): velocity moving the ball from g_i to g_k
    w1y_ = gy[None, :] - gy[idx, None] + pv1y
    ok2 = (np.hypot(w1x_ - cvx[:, None], w1y_ - cvy[:, None]) <= g.amax[idx, None]) & \
        (np.hypot(w1x_, w1y_) <= kp.speed_max)
    ii, kk = np.nonzero(ok2)
    if ii.size == 0:
        return best if best is not None else _fallback_stop(rx, ry, bvx, bvy, body, rate0, a0, tx, ty)
    c2x, c2y = w1x_[ii, kk] * bd, w1y_[ii, kk] * bd
    fx, fy, e3 = _closest_in_disc(c2x, c2y, g.amax[kk], tx, ty, kp.speed_max)
    pv2x, pv2y = pv1x * pd, pv1y * pd
    after = np.hypot(gx[kk] + fx - pv2x, gy[kk] + fy - pv2y)
    e3 = np.where(after > clear, e3, np.inf)
    q = int(np.argmin(e3 - 1e-6 * g.amax[kk]))
    if np.isfinite(e3[q]) and (best is None or e3[q] < best.error - tolerance):
        i, k = int(idx[ii[q]]), int(kk[q])
        best = _make_plan(
            kp, body,
            [(rx, ry, bvx, bvy), (float(gx[i]), float(gy[i]), float(cvx[ii[q]]), float(cvy[ii[q]])),
             (float(gx[k]), float(gy[k]), float(c2x[q]), float(c2y[q]))],
            [(float(w0x[i]), float(w0y[i])), (float(w1x_[ii[q], k]), float(w1y_[ii[q], k])),
             (float(fx[q]), float(fy[q]))],
            tx, ty, tolerance)
    return best if best is not None else _fallback_stop(rx, ry, bvx, bvy, body, rate0, a0, tx, ty)


def _single(rx: float, ry: float, bvx: float, bvy: float, pvx: float, pvy: float, body: float, rate: float,
            wx: float, wy: float, err: float, clear: float, tolerance: float) -> KickPlan | None:
    """One-kick plan to (wx, wy), or None when the ball would end up in the body."""
    if math.hypot(rx + wx - pvx, ry + wy - pvy) <= clear:
        return None
    p, d = _kick_for(wx - bvx, wy - bvy, rate, body)
    return KickPlan(((p, d),), ((rx, ry),), (wx, wy), err <= tolerance, err)


def _fallback_stop(rx: float, ry: float, bvx: float, bvy: float, body: float, rate: float, amax: float,
                   tx: float, ty: float) -> KickPlan:
    """Last resort when every plan would hit the body: cancel the ball's velocity (keeps it near us)."""
    a = math.hypot(bvx, bvy)
    k = min(1.0, amax / a) if a > _EPS else 0.0
    wx, wy = bvx * (1.0 - k), bvy * (1.0 - k)
    p, d = _kick_for(-bvx * k, -bvy * k, rate, body)
    return KickPlan(((p, d),), ((rx, ry),), (wx, wy), False, math.hypot(tx - wx, ty - wy))


def _make_plan(kp: KickParams, body: float, states: list[tuple[float, float, float, float]],
               vels: list[tuple[float, float]], tx: float, ty: float, tolerance: float) -> KickPlan:
    """KickPlan from the ball states (rel x, rel y, vx, vy) before each kick and the velocities they give."""
    kicks = []
    for (x, y, vx, vy), (wx, wy) in zip(states, vels, strict=True):
        rate = kick_rate(x, y, body, kp)
        p, d = _kick_for(wx - vx, wy - vy, rate, body)
        kicks.append((min(p, kp.max_power), d))
    wx, wy = vels[-1]
    err = math.hypot(tx - wx, ty - wy)
    return KickPlan(tuple(kicks), tuple((s[0], s[1]) for s in states), (wx, wy), err <= tolerance, err)


def first_speed(distance: float, end_speed: float = 0.0, decay: float = 0.94) -> float:
    """First-step speed with which the ball has rolled `distance` when its speed has fallen to `end_speed`."""
    return end_speed + max(distance, 0.0) * (1.0 - decay)


def plan_kick_world(world: Any, direction: float, speed: float, **kw: Any) -> KickPlan | None:
    """plan_kick from a WorldModel (own type, own velocity, ball relative to self)."""
    me = world.me
    b = world.ball
    kp = kick_params(me.params)
    return plan_kick((b.x - me.x, b.y - me.y), (b.vx, b.vy), me.body, direction, speed, kp,
                     player_vel=(me.vx, me.vy), **kw)
