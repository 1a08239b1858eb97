"""Movement model of a player (doc §5.1/5.2): dash direction rate, turn inertia, one-step prediction, stamina.

Pure float functions used both by the world model (dead reckoning) and by the go-to-point skill.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from team.geometry import DEG


class BodyParams(NamedTuple):
    """What the movement model needs from server_param and the own player_type (v19 defaults, type 0)."""

    player_decay: float = 0.4
    player_speed_max: float = 1.05
    player_accel_max: float = 1.0
    dash_power_rate: float = 0.006
    inertia_moment: float = 5.0
    effort_max: float = 1.0
    effort_min: float = 0.6
    stamina_inc_max: float = 45.0
    extra_stamina: float = 50.0
    player_size: float = 0.3
    kickable_margin: float = 0.7
    kick_power_rate: float = 0.027
    ball_size: float = 0.085
    ball_decay: float = 0.94
    stamina_max: float = 8000.0
    recover_dec_thr: float = 0.3
    side_dash_rate: float = 0.4
    back_dash_rate: float = 0.7
    max_dash_power: float = 100.0
    min_dash_power: float = 0.0
    max_moment: float = 180.0
    dash_angle_step: float = 1.0

    @property
    def kickable_area(self) -> float:
        """Centre distance at which the ball is kickable."""
        return self.player_size + self.ball_size + self.kickable_margin

    @property
    def stamina_threshold(self) -> float:
        """Stamina at or below which recovery and effort start to drop (recover_dec_thr * stamina_max)."""
        return self.recover_dec_thr * self.stamina_max


_TYPE_FIELDS = (
    "player_decay",
    "player_speed_max",
    "dash_power_rate",
    "inertia_moment",
    "effort_max",
    "effort_min",
    "stamina_inc_max",
    "extra_stamina",
    "player_size",
    "kickable_margin",
    "kick_power_rate",
)


def param_value(obj: Any, name: str, default: float) -> float:
    """Attribute or mapping entry `name` of a params object (PlayerType, ServerParams, dict) as float, else
    default: the skills read their constants from whichever form the caller has."""
    if obj is None:
        return default
    v = obj.get(name, default) if isinstance(obj, dict) else getattr(obj, name, default)
    return float(v)


def body_params_from(server: Any = None, ptype: Any = None) -> BodyParams:
    """BodyParams from a server-params object/dict and a player-type object/dict (missing -> v19 default)."""
    d = BodyParams()._asdict()
    for k in d:
        if k not in _TYPE_FIELDS:
            d[k] = param_value(server, k, d[k])
    for k in _TYPE_FIELDS:
        d[k] = param_value(ptype, k, param_value(server, k, d[k]))
    # server-param names that differ from the BodyParams fields
    d["player_accel_max"] = param_value(server, "player_accel_max", d["player_accel_max"])
    d["max_moment"] = param_value(server, "maxmoment", d["max_moment"])
    return BodyParams(**d)


DEFAULT_BODY = BodyParams()


def dir_rate(theta: float, side_rate: float = 0.4, back_rate: float = 0.7) -> float:
    """Dash efficiency for a dash direction theta (deg, relative to the body): 1 ahead, 0.4 side, 0.7 back."""
    a = abs(theta)
    if a > 180.0:
        a = abs((theta + 180.0) % 360.0 - 180.0)
    if a <= 90.0:
        return side_rate + (1.0 - side_rate) * (1.0 - a / 90.0)
    return back_rate - (back_rate - side_rate) * (1.0 - (a - 90.0) / 90.0)


def dash_accel(power: float, theta: float, effort: float, p: BodyParams = DEFAULT_BODY) -> float:
    """Acceleration magnitude (m/cycle^2) of `(dash power theta)`; power clamped to [min, max]_dash_power."""
    power = min(max(power, p.min_dash_power), p.max_dash_power)
    return effort * power * p.dash_power_rate * dir_rate(theta, p.side_dash_rate, p.back_dash_rate)


def turn_actual(moment: float, speed: float, inertia: float = 5.0, max_moment: float = 180.0) -> float:
    """Body rotation (deg) produced by `(turn moment)` at current speed |v| (noise-free)."""
    m = min(max(moment, -max_moment), max_moment)
    return m / (1.0 + inertia * speed)


def bipedal_turn(pl: float, tl: float, pr: float, tr: float, effort: float,
                 p: BodyParams = DEFAULT_BODY) -> float:
    """Body rotation (deg, noise-free) of `(dash (l pl tl) (r pr tr))`: (a_l.e - a_r.e) / (2 player_size).

    The server applies it only when the left leg dashed (doc §5.1 quirk); powers are clamped to [0, 100].
    """
    pl = min(max(pl, 0.0), p.max_dash_power)
    pr = min(max(pr, 0.0), p.max_dash_power)
    if pl <= 0.0:
        return 0.0
    k = effort * p.dash_power_rate
    al = k * pl * dir_rate(tl, p.side_dash_rate, p.back_dash_rate) * math.cos(round(tl) * DEG)
    ar = k * pr * dir_rate(tr, p.side_dash_rate, p.back_dash_rate) * math.cos(round(tr) * DEG)
    return math.degrees((al - ar) / (2.0 * p.player_size))


def turn_moment_for(angle: float, speed: float, inertia: float = 5.0, max_moment: float = 180.0) -> float:
    """Turn moment that rotates the body by `angle` deg at speed |v|, clamped to the allowed moment."""
    m = angle * (1.0 + inertia * speed)
    return min(max(m, -max_moment), max_moment)


def top_speed(p: BodyParams = DEFAULT_BODY, effort: float = 1.0, rate: float = 1.0) -> float:
    """Terminal speed of full dashes at efficiency `rate`: min(speed_max, 100*dpr*effort*rate/(1-decay))."""
    a = min(p.max_dash_power * p.dash_power_rate * effort * rate, p.player_accel_max)
    return min(p.player_speed_max, a / (1.0 - p.player_decay))


def step_dash(
    x: float, y: float, vx: float, vy: float, body: float, power: float, theta: float, effort: float,
    p: BodyParams = DEFAULT_BODY,
) -> tuple[float, float, float, float]:
    """Noise-free server step after `(dash power theta)`: new (x, y, vx, vy) with v already decayed."""
    a = min(dash_accel(power, theta, effort, p), p.player_accel_max)
    t = (body + round(theta)) * DEG
    nvx = vx + a * math.cos(t)
    nvy = vy + a * math.sin(t)
    s = math.hypot(nvx, nvy)
    if s > p.player_speed_max:
        k = p.player_speed_max / s
        nvx *= k
        nvy *= k
    return (x + nvx, y + nvy, nvx * p.player_decay, nvy * p.player_decay)


def stamina_step(
    stamina: float, effort: float, recovery: float, capacity: float, dash_cost: float,
    p: BodyParams = DEFAULT_BODY,
) -> tuple[float, float, float, float]:
    """Stamina model of one cycle (doc §5.2): returns new (stamina, effort, recovery, capacity)."""
    stamina = max(0.0, stamina - dash_cost)
    thr = p.stamina_threshold
    if stamina <= thr:
        recovery = max(0.5, recovery - 0.002)
        effort = max(p.effort_min, effort - 0.005)
    if stamina >= 0.6 * p.stamina_max:
        effort = min(p.effort_max, effort + 0.01)
    inc = min(recovery * p.stamina_inc_max, p.stamina_max - stamina, capacity)
    inc = max(inc, 0.0)
    return (stamina + inc, effort, recovery, capacity - inc)


def max_dash_power(stamina: float, p: BodyParams = DEFAULT_BODY, sprint: bool = False) -> float:
    """Largest dash power the stamina policy allows: stamina stays above recover_dec_thr unless sprinting."""
    if sprint:
        return min(p.max_dash_power, max(0.0, stamina + p.extra_stamina))
    return min(p.max_dash_power, max(0.0, stamina - p.stamina_threshold - 1.0))
