"""Ball belief: position and velocity from see (DISTCHG/DIRCHG inverted, doc §3.1) and from successive
sightings, fused by inverse variance; decay prediction while unseen; closed-form future positions.
"""

from __future__ import annotations

import math

from team.geometry import DEG
from team.world.localization import MOVING_STEP, distance_estimate

_CONF_DECAY = 0.93  # confidence factor per unseen cycle
_VEL_VAR_UNKNOWN = 4.0  # variance (m/cycle)^2 of a velocity we know nothing about


def velocity_from_change(
    reported: float, dist: float, dir_abs: float, distchg: float, dirchg: float, self_vx: float,
    self_vy: float,
) -> tuple[float, float]:
    """Object velocity (own frame) from a see entry at true distance estimate `dist`, absolute direction.

    Inverts DISTCHG = reported * Q(vr.e / d, 0.02) and DIRCHG = Q(deg(e x vr / d), 0.1), vr = v - v_self.
    """
    ex, ey = math.cos(dir_abs * DEG), math.sin(dir_abs * DEG)
    vr_r = distchg * dist / reported if reported > 0.0 else 0.0
    vr_t = dirchg * DEG * dist
    # vr = e * vr_r + e_perp * vr_t, e_perp = (-ey, ex)
    return (ex * vr_r - ey * vr_t + self_vx, ey * vr_r + ex * vr_t + self_vy)


class BallModel:
    """Ball state in our frame. `conf` is 1 right after a sighting and decays while unseen."""

    __slots__ = ("conf", "decay", "last_seen", "pos_var", "prev_obs", "vel_var", "vx", "vy", "x", "y")

    def __init__(self, decay: float = 0.94) -> None:
        self.decay = decay
        self.x = self.y = self.vx = self.vy = 0.0
        self.pos_var = 1e4
        self.vel_var = _VEL_VAR_UNKNOWN
        self.conf = 0.0
        self.last_seen = -1
        self.prev_obs: tuple[int, float, float, float] | None = None  # time, x, y, variance

    @property
    def known(self) -> bool:
        """True once the ball has been seen at least once."""
        return self.last_seen >= 0

    def predict(self) -> None:
        """Advance one cycle without observation."""
        self.x += self.vx
        self.y += self.vy
        self.vx *= self.decay
        self.vy *= self.decay
        self.pos_var += self.vel_var + (0.05 * math.hypot(self.vx, self.vy)) ** 2
        self.vel_var = min(self.vel_var + 0.003, _VEL_VAR_UNKNOWN)
        self.conf *= _CONF_DECAY

    def place(self, x: float, y: float, time: int | None = None) -> None:
        """Set a known still ball (kick-off spot, set plays)."""
        self.x, self.y, self.vx, self.vy = x, y, 0.0, 0.0
        self.vel_var = 1e-4
        if time is not None:
            self.prev_obs = None

    def stop(self) -> None:
        """The ball is dead (set play): zero velocity."""
        self.vx = self.vy = 0.0
        self.vel_var = 1e-4

    def observe(
        self, time: int, sx: float, sy: float, head: float, svx: float, svy: float, self_var: float,
        dist: float, dir_: float, distchg: float | None, dirchg: float | None, step: float = MOVING_STEP,
    ) -> None:
        """Sighting at `dist`, `dir_` (head-relative) by an observer at (sx, sy), head `head`, velocity sv."""
        d, sd = distance_estimate(dist, step)
        a = head + dir_
        ca, sa = math.cos(a * DEG), math.sin(a * DEG)
        mx = sx + d * ca
        my = sy + d * sa
        # Variance of the measured position: distance interval plus 1-degree rounding, plus self error.
        mvar = sd * sd + (d * 0.29 * DEG) ** 2 + self_var + 1e-4
        # Velocity measurements.
        vel_meas: list[tuple[float, float, float]] = []
        if distchg is not None and dirchg is not None:
            cvx, cvy = velocity_from_change(dist, d, a, distchg, dirchg, svx, svy)
            cvar = (0.02 * d) ** 2 / 12.0 + (0.1 * DEG * d) ** 2 / 12.0 + 4e-4
            vel_meas.append((cvx, cvy, cvar))
        prev = self.prev_obs
        if prev is not None and 0 < time - prev[0] <= 3:
            n = time - prev[0]
            dn = self.decay**n
            f = (1.0 - self.decay) * dn / (1.0 - dn)
            dvx, dvy = (mx - prev[1]) * f, (my - prev[2]) * f
            dvar = (mvar + prev[3]) * f * f
            vel_meas.append((dvx, dvy, dvar))
        # Gate: a kick/collision makes the prediction useless.
        gate = 9.0 * (mvar + self.pos_var) + 0.25
        jumped = (mx - self.x) ** 2 + (my - self.y) ** 2 > gate or not self.known
        if jumped:
            self.x, self.y, self.pos_var = mx, my, mvar
            pvx, pvy, pvar = 0.0, 0.0, _VEL_VAR_UNKNOWN
        else:
            w = self.pos_var / (self.pos_var + mvar)
            self.x += w * (mx - self.x)
            self.y += w * (my - self.y)
            self.pos_var = self.pos_var * mvar / (self.pos_var + mvar)
            pvx, pvy, pvar = self.vx, self.vy, self.vel_var
        if jumped and len(vel_meas) == 2:
            vel_meas.pop()  # the previous sighting was before the kick
        if vel_meas:
            # Reject a velocity measurement that contradicts a confident prediction (kick in between).
            if not jumped:
                vel_meas = [m for m in vel_meas if (m[0] - pvx) ** 2 + (m[1] - pvy) ** 2
                            <= 9.0 * (m[2] + pvar) + 0.01] or vel_meas
            sw = 1.0 / pvar
            sx_ = pvx * sw
            sy_ = pvy * sw
            for vx, vy, var in vel_meas:
                sx_ += vx / var
                sy_ += vy / var
                sw += 1.0 / var
            self.vx, self.vy, self.vel_var = sx_ / sw, sy_ / sw, 1.0 / sw
        elif jumped:
            self.vx, self.vy, self.vel_var = pvx, pvy, pvar
        self.prev_obs = (time, mx, my, mvar)
        self.last_seen = time
        self.conf = 1.0

    def observe_near(self, time: int, sx: float, sy: float, head: float, dist: float, dir_: float,
                     self_var: float) -> None:
        """A `(B)` sighting (inside visible_distance, outside the cone): position only."""
        a = (head + dir_) * DEG
        mx, my = sx + dist * math.cos(a), sy + dist * math.sin(a)
        mvar = 0.01 + self_var
        if (mx - self.x) ** 2 + (my - self.y) ** 2 > 9.0 * (mvar + self.pos_var) + 0.25:
            self.vx = self.vy = 0.0
            self.vel_var = _VEL_VAR_UNKNOWN
        self.x, self.y, self.pos_var = mx, my, mvar
        self.last_seen = time
        self.conf = max(self.conf, 0.9)

    def future(self, n: int) -> tuple[float, float]:
        """Predicted position after n cycles (no kicks): p + v*(1-decay^n)/(1-decay)."""
        k = (1.0 - self.decay**n) / (1.0 - self.decay)
        return (self.x + self.vx * k, self.y + self.vy * k)

    def rest_point(self) -> tuple[float, float]:
        """Where the ball comes to rest: p + v/(1-decay)."""
        k = 1.0 / (1.0 - self.decay)
        return (self.x + self.vx * k, self.y + self.vy * k)

    @property
    def pos_err(self) -> float:
        """Standard deviation estimate of the position (m)."""
        return math.sqrt(self.pos_var)
