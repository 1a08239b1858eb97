"""Dribble: kick the ball a little ahead along a direction so that we can re-reach it within k cycles.

The kick speed is the largest one (up to the one-kick limit) for which the own interception after the kick
(team.skills.intercept, with the own type and effort) ends within ``cycles`` cycles counted from now (the
kick cycle included). The chase itself is team.skills.intercept.chase_command, re-planned every cycle.
When the ball lies badly for one kick (behind the body, or moving against the direction), the first kick of
a multi-kick plan (team.skills.kick.plan_kick) repositions it. ``dribble_safety`` compares the opponents'
interception cycles on the kicked ball with ours.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any, NamedTuple

from team.geometry import DEG
from team.skills.intercept import NEVER, OPPONENT_MARGIN, SELF_MARGIN, intercept, intercept_cycle, move_model
from team.skills.kick import kick_command, kick_params, kick_rate, max_first_speed, one_kick, plan_kick

MIN_SPEED = 0.3  # below this first speed a one-kick dribble is not worth it: reposition with a kick plan
_ITER = 10  # bisection steps on the kick speed (3.0 / 2^10 = 0.003 m/cycle)
_PLAN_SLACK = 0.05  # plan with a radius this much smaller than the chase's: the bisection ends on a boundary


class DribblePlan(NamedTuple):
    """The dribble kick (power, dir relative to the body) and what follows from it.

    ``velocity`` = first-step ball velocity of the kick; ``reach_cycle`` = cycles from now until we can kick
    the ball again; ``point`` = where (team frame); ``n_kicks`` > 1 when this kick only repositions the ball.
    """

    kick: tuple[float, float]
    velocity: tuple[float, float]
    reach_cycle: int
    point: tuple[float, float]
    n_kicks: int = 1

    @property
    def command(self) -> str:
        """The kick as a command string."""
        return kick_command(*self.kick)


def _regain(bx: float, by: float, vx: float, vy: float, px: float, py: float, pvx: float, pvy: float,
            body: float, mm: Any, bd: float, pd: float, margin: float, collide: float,
            max_cycle: int) -> tuple[int, tuple[float, float]]:
    """(cycles from now, point) to regain a ball kicked now to first-step velocity (vx, vy); NEVER when the
    ball would end the kick step inside the body."""
    nbx, nby = bx + vx, by + vy
    npx, npy = px + pvx, py + pvy
    if math.hypot(nbx - npx, nby - npy) <= collide:
        return (NEVER, (nbx, nby))
    n, pt = intercept((nbx, nby), (vx * bd, vy * bd), (npx, npy), (pvx * pd, pvy * pd), body, mm,
                      margin=margin, ball_decay=bd, max_cycle=max_cycle)
    return (n + 1 if n < NEVER else NEVER, pt)


def dribble_kick(
    ball_pos: Sequence[float],
    ball_vel: Sequence[float],
    player_pos: Sequence[float],
    player_vel: Sequence[float],
    body: float,
    direction: float,
    ptype: Any = None,
    *,
    cycles: int = 3,
    effort: float | None = None,
    margin: float = SELF_MARGIN,
    min_speed: float = MIN_SPEED,
) -> DribblePlan | None:
    """Dribble kick along `direction` (deg, team frame) that we re-reach within `cycles` (>= 1) cycles.

    Positions/velocities in the team frame, velocities as reported. None when the ball is not kickable or
    no kick along `direction` can be re-reached in time.
    """
    kp = kick_params(ptype)
    mm = move_model(ptype, effort)
    bx, by, bvx, bvy = float(ball_pos[0]), float(ball_pos[1]), float(ball_vel[0]), float(ball_vel[1])
    px, py, pvx, pvy = float(player_pos[0]), float(player_pos[1]), float(player_vel[0]), float(player_vel[1])
    rel = (bx - px, by - py)
    if kick_rate(rel[0], rel[1], body, kp) <= 0.0:
        return None
    ux, uy = math.cos(direction * DEG), math.sin(direction * DEG)
    bd, pd = kp.ball_decay, kp.player_decay
    collide = kp.collide_dist + 0.02
    smax = max_first_speed(rel, (bvx, bvy), body, direction, kp)

    def regain(s: float) -> tuple[int, tuple[float, float]]:
        return _regain(bx, by, s * ux, s * uy, px, py, pvx, pvy, body, mm, bd, pd, margin - _PLAN_SLACK,
                       collide, cycles + 2)

    s_best: float | None = None
    best: tuple[int, tuple[float, float]] | None = None
    if smax > 0.0:
        top = regain(smax)
        if top[0] <= cycles:
            s_best, best = smax, top
        else:
            lo, hi = 0.0, smax
            for _ in range(_ITER):
                mid = 0.5 * (lo + hi)
                r = regain(mid)
                if r[0] <= cycles:
                    lo, s_best, best = mid, mid, r
                else:
                    hi = mid
    weak = None
    if s_best is not None and best is not None:
        k = one_kick(rel, (bvx, bvy), body, (s_best * ux, s_best * uy), kp)
        if k is not None:
            weak = DribblePlan(k, (s_best * ux, s_best * uy), best[0], best[1], 1)
            if s_best >= min_speed:
                return weak
    # The ball lies badly for one kick: reposition it first (multi-kick plan towards a nominal speed).
    nominal = _nominal_speed(direction, body, mm, kp, cycles, margin)
    plan = plan_kick(rel, (bvx, bvy), body, direction, nominal, kp, player_vel=(pvx, pvy))
    if plan is not None and plan.exact and plan.n_kicks > 1:
        return DribblePlan(plan.kicks[0], plan.velocity, plan.n_kicks - 1 + cycles, (bx, by), plan.n_kicks)
    return weak  # a weak touch, or None


def _nominal_speed(direction: float, body: float, mm: Any, kp: Any, cycles: int, margin: float) -> float:
    """Dribble speed for a ball at rest half-way out of the body along `direction` and a player at rest."""
    r = 0.5 * (kp.collide_dist + kp.kickable_area)
    ux, uy = math.cos(direction * DEG), math.sin(direction * DEG)
    lo, hi = 0.0, kp.speed_max
    for _ in range(8):
        mid = 0.5 * (lo + hi)
        n, _ = _regain(r * ux, r * uy, mid * ux, mid * uy, 0.0, 0.0, 0.0, 0.0, body, mm, kp.ball_decay,
                       kp.player_decay, margin, kp.collide_dist + 0.02, cycles + 2)
        if n <= cycles:
            lo = mid
        else:
            hi = mid
    return max(lo, MIN_SPEED)


def dribble_is_safe(our_cycle: int, opponent_cycles: Iterable[int], margin: int = 1) -> bool:
    """True when every opponent needs more than our_cycle + margin cycles to reach the ball."""
    limit = our_cycle + margin
    return all(c > limit for c in opponent_cycles)


def dribble_safety(
    plan: DribblePlan,
    ball_pos: Sequence[float],
    opponents: Iterable[Any],
    opp_ptype: Any = None,
    *,
    opp_margin: float = OPPONENT_MARGIN,
    cycle_margin: int = 1,
    ball_decay: float = 0.94,
) -> tuple[bool, int]:
    """(safe, earliest opponent cycle) for the ball kicked now by `plan`; opponents = tracks with x, y, vx,
    vy, body (default type plus `opp_margin` reach unless opp_ptype is given)."""
    mm = move_model(opp_ptype)
    vel = plan.velocity
    horizon = plan.reach_cycle + cycle_margin + 1
    first = NEVER
    for t in opponents:
        n = intercept_cycle(ball_pos, vel, (t.x, t.y), (t.vx, t.vy), t.body, mm, margin=opp_margin,
                            ball_decay=ball_decay, max_cycle=horizon)
        first = min(first, n)
    return (dribble_is_safe(plan.reach_cycle, (first,), cycle_margin), first)


def dribble_world(world: Any, direction: float, cycles: int = 3, **kw: Any) -> DribblePlan | None:
    """dribble_kick from a WorldModel (own type and effort)."""
    me = world.me
    b = world.ball
    return dribble_kick((b.x, b.y), (b.vx, b.vy), (me.x, me.y), (me.vx, me.vy), me.body, direction, me.params,
                        cycles=cycles, effort=me.effort, **kw)
