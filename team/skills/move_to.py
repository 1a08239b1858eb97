"""Go to a point: choose `(turn M)` or `(dash P D)` (v19 omni-directional dash) each cycle.

The dash is chosen so that the point where the player would coast to rest after it lies on the target
(no overshoot), its direction corrects the current velocity, and a turn is made only when it saves time
against dashing sideways/backwards. Near the target the player never turns, so it cannot oscillate.
"""

from __future__ import annotations

import math

from team.body import DEFAULT_BODY, BodyParams, dir_rate, max_dash_power, top_speed, turn_moment_for
from team.geometry import DEG, RAD, normalize_angle

_TURN_MARGIN = 1.0  # cycles a turn must save before we prefer it (hysteresis against dithering)
_MIN_TURN_ANGLE = 8.0  # never turn for less than this many degrees
ARRIVE_FRACTION = 0.8  # stop dashing once the rest point is inside this share of the tolerance (margin)


def _fmt(v: float) -> str:
    """Compact number for a command: at most 2 decimals, no trailing zeros."""
    s = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def rest_point(x: float, y: float, vx: float, vy: float, decay: float) -> tuple[float, float]:
    """Where a player at (x, y) with velocity (vx, vy) comes to rest without further dashes."""
    k = 1.0 / (1.0 - decay)
    return (x + vx * k, y + vy * k)


def _turns_needed(angle: float, speed: float, p: BodyParams) -> int:
    """Cycles of full turns to rotate `angle` deg, speed decaying meanwhile."""
    a = abs(angle)
    n = 0
    while a > 1.0 and n < 4:
        a -= p.max_moment / (1.0 + p.inertia_moment * speed)
        speed *= p.player_decay
        n += 1
    return n


def move_to(
    x: float,
    y: float,
    vx: float,
    vy: float,
    body: float,
    tx: float,
    ty: float,
    stamina: float = 8000.0,
    effort: float = 1.0,
    p: BodyParams = DEFAULT_BODY,
    tolerance: float = 1.0,
    sprint: bool = False,
    max_power: float = 100.0,
) -> str | None:
    """Command string ("(turn M)" or "(dash P D)") bringing the player towards (tx, ty), or None when arrived.

    Own-frame pose (x, y), velocity (vx, vy) as in sense_body (already decayed), body angle (deg). "Arrived"
    means the coasting rest point is within ARRIVE_FRACTION * `tolerance` (a margin for noise). Without
    `sprint` the dash power keeps stamina above recover_dec_thr * stamina_max. Also returns None when the
    stamina policy allows no dash at all, or `max_power` is below 1.
    """
    decay = p.player_decay
    rx, ry = rest_point(x, y, vx, vy, decay)
    if math.hypot(tx - rx, ty - ry) <= tolerance * ARRIVE_FRACTION:
        return None
    dx, dy = tx - x, ty - y
    dist = math.hypot(dx, dy)
    speed = math.hypot(vx, vy)
    # Accel that would put the rest point exactly on the target.
    k = 1.0 - decay
    ax = dx * k - vx
    ay = dy * k - vy
    a_req = math.hypot(ax, ay)
    theta = normalize_angle(math.atan2(ay, ax) * RAD - body)
    theta = round(theta / p.dash_angle_step) * p.dash_angle_step
    # Turn or dash? Compare rough arrival times.
    target_dir = normalize_angle(math.atan2(ty - (y + vy), tx - (x + vx)) * RAD - body)
    if abs(target_dir) > _MIN_TURN_ANGLE and abs(theta) > _MIN_TURN_ANGLE:
        rate = dir_rate(theta, p.side_dash_rate, p.back_dash_rate)
        t_omni = dist / max(top_speed(p, effort, rate), 1e-3)
        t_turn = _turns_needed(target_dir, speed, p) + dist / max(top_speed(p, effort, 1.0), 1e-3)
        if t_turn + _TURN_MARGIN < t_omni:
            m = turn_moment_for(target_dir, speed, p.inertia_moment, p.max_moment)
            return f"(turn {_fmt(m)})"
    rate = dir_rate(theta, p.side_dash_rate, p.back_dash_rate)
    unit = effort * p.dash_power_rate * rate  # accel per unit of power
    if unit <= 0.0:
        return None
    # Cap so |v + a| does not exceed speed max (wasted stamina otherwise).
    ux, uy = math.cos((body + theta) * DEG), math.sin((body + theta) * DEG)
    vu = vx * ux + vy * uy
    disc = vu * vu - speed * speed + p.player_speed_max * p.player_speed_max
    a_cap = -vu + math.sqrt(disc) if disc > 0.0 else 0.0
    # Only the component of a_req along the dash direction helps.
    a_use = min(a_req, a_cap, p.player_accel_max)
    power = min(a_use / unit, p.max_dash_power, max_power, max_dash_power(stamina, p, sprint))
    if power < 1.0:
        return None
    return f"(dash {_fmt(power)} {_fmt(theta)})"


def arrived(x: float, y: float, vx: float, vy: float, tx: float, ty: float,
            decay: float = 0.4, tolerance: float = 1.0) -> bool:
    """True when move_to would stop: the rest point is within ARRIVE_FRACTION * `tolerance` of the target."""
    rx, ry = rest_point(x, y, vx, vy, decay)
    return math.hypot(tx - rx, ty - ry) <= tolerance * ARRIVE_FRACTION
