"""Who reaches a kicked ball first: reach-time model, ball-path helpers and success probabilities.

A ball kicked from b with first speed v0 along unit u has travelled s(t) = v0 (1 - d^t) / (1 - d) after t
cycles (doc §5.1/5.3, d = ball decay). A player reaches it at cycle t when his distance to b + s(t) u is at
most radius + speed * (t - delay) (straight-line run at top speed after `delay` cycles). A pluggable
InterceptFn (the ball-skills intercept_cycle) can replace that model; a geometric lower bound prunes players
that cannot reach the path at all, so only a few players per candidate are simulated.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import NamedTuple

from team.body import BodyParams, top_speed
from team.landmarks import PENALTY_HALF_WIDTH, PENALTY_X
from team.tactics.snapshot import PlayerInfo, Snapshot

HALF_L = 52.5
HALF_W = 34.0
OPP_TACKLE_BONUS = 0.2  # opponents also win the ball by tackling a little beyond their kickable area
GOALIE_CATCH_RADIUS = 1.2  # catchable_area_l (stretch 1) of a goalie inside his penalty area
MATE_DELAY = 1.0  # a receiver reacts one cycle after the kick
OPP_DELAY = 1.0  # nobody can react to a kick in the cycle it is made: opponents start one cycle late too
GOALIE_DELAY = 1.5  # a goalie in his area must also turn/accelerate sideways before he can move across
UNCERTAIN_RADIUS = 2.0  # extra reach radius of an opponent with conf 0
NEVER = 10_000
GOALIE_ZONE = 6.0  # m: an opponent this near their goal mouth may be their (unnamed) goalie
VIRTUAL_GOALIE_DEPTH = 2.0  # m in front of their goal line: where an unseen goalie is assumed for shots
VIRTUAL_GOALIE_CONF = 0.8
ASSUMED_GOALIE = -1  # unum of that assumed goalie (reasons name him)

# (player, ball_x, ball_y, ball_vx, ball_vy, horizon) -> first cycle (1..horizon) the player can reach the
# ball, or None / a value > horizon when he cannot within the horizon.
InterceptFn = Callable[[PlayerInfo, float, float, float, float, int], "int | None"]


class Reacher(NamedTuple):
    """A player prepared for fast reach checks: start point, top speed, reach radius and start delay."""

    unum: int
    x: float
    y: float
    speed: float
    radius: float
    delay: float
    info: PlayerInfo | None


def travel(v0: float, t: float, decay: float = 0.94) -> float:
    """Distance a ball with first speed v0 covers in t cycles."""
    return v0 * (1.0 - decay**t) / (1.0 - decay)


def cycles_to_travel(dist: float, v0: float, decay: float = 0.94) -> float:
    """Cycles (fractional) the ball needs to cover dist; inf when it stops short."""
    if dist <= 0.0:
        return 0.0
    q = 1.0 - dist * (1.0 - decay) / v0 if v0 > 0.0 else -1.0
    if q <= 0.0:
        return math.inf
    return math.log(q) / math.log(decay)


def speed_for_arrival(dist: float, cycles: float, decay: float = 0.94) -> float:
    """First speed that makes the ball cover dist in exactly `cycles` cycles."""
    return dist * (1.0 - decay) / (1.0 - decay ** max(cycles, 1.0))


def exit_distance(bx: float, by: float, ux: float, uy: float) -> float:
    """Distance along unit direction u from (bx, by) to the pitch boundary (0 when already outside)."""
    best = math.inf
    if ux > 1e-9:
        best = (HALF_L - bx) / ux
    elif ux < -1e-9:
        best = (-HALF_L - bx) / ux
    if uy > 1e-9:
        best = min(best, (HALF_W - by) / uy)
    elif uy < -1e-9:
        best = min(best, (-HALF_W - by) / uy)
    return max(best, 0.0)


# Logistic P(ours) from the margin (opponent's reach time - ours), fitted (least Brier score) to the 335
# non-shot final kicks of the reference helios-vs-helios half (scripts/bench_tactics.py --calibrate).
MARGIN_CENTER, MARGIN_SCALE = -2.0, 1.5  # built-in reach model with OPP_DELAY = 1


def success_from_margin(margin: float, center: float = MARGIN_CENTER, scale: float = MARGIN_SCALE) -> float:
    """P(we keep the ball) from the cycles our receiver beats the first opponent by (logistic, 0.5 at
    `center`)."""
    z = (margin - center) / scale
    if z > 30.0:
        return 1.0
    if z < -30.0:
        return 0.0
    return 1.0 / (1.0 + math.exp(-z))


def in_their_area(x: float, y: float) -> bool:
    """True inside the opponents' penalty area (where their goalie may catch)."""
    return x > PENALTY_X and -PENALTY_HALF_WIDTH < y < PENALTY_HALF_WIDTH


def make_reacher(p: PlayerInfo, params: BodyParams, opponent: bool, opp_delay: float = OPP_DELAY) -> Reacher:
    """Reacher of another player. Opponents are modelled pessimistically (short delay, tackle bonus,
    uncertainty widens the radius; a goalie in his area catches wider but starts later); teammates react one
    cycle late."""
    speed = top_speed(params)
    if opponent:
        r = params.kickable_area + OPP_TACKLE_BONUS
        delay = opp_delay
        if p.goalie and in_their_area(p.x, p.y):
            r = max(r, GOALIE_CATCH_RADIUS + OPP_TACKLE_BONUS)
            delay = opp_delay + (GOALIE_DELAY - OPP_DELAY)
        r += (1.0 - min(max(p.conf, 0.0), 1.0)) * UNCERTAIN_RADIUS
    else:
        r = params.kickable_area
        delay = MATE_DELAY
    return Reacher(p.unum, p.x + p.vx, p.y + p.vy, speed, r, delay, p)


def self_reacher(snap: Snapshot, direction: float) -> Reacher:
    """Ourselves chasing a ball we kick now towards `direction`: the kick takes this cycle, and a turn costs
    one more when the body points more than 30 degrees off."""
    p = snap.me_params
    off = abs((direction - snap.body + 180.0) % 360.0 - 180.0)
    delay = 1.0 + (1.0 if off > 30.0 else 0.0)
    me = PlayerInfo(snap.unum, snap.x, snap.y, 1.0, snap.vx, snap.vy, snap.body, snap.goalie, snap.ptype)
    return Reacher(snap.unum, snap.x + snap.vx, snap.y + snap.vy, top_speed(p), p.kickable_area, delay, me)


class Evaluator:
    """Reach checks for one snapshot: opponent and teammate reachers prepared once; optional InterceptFn."""

    __slots__ = ("center", "decay", "intercept", "mates", "opps", "scale", "shot_center", "shot_opps",
                 "shot_scale")

    def __init__(self, snap: Snapshot, intercept: InterceptFn | None = None,
                 opp_delay: float = OPP_DELAY) -> None:
        self.decay = snap.me_params.ball_decay
        self.intercept = intercept
        # a reach model may carry its own margin calibration (margin_center / margin_scale attributes)
        self.center = float(getattr(intercept, "margin_center", MARGIN_CENTER))
        self.scale = float(getattr(intercept, "margin_scale", MARGIN_SCALE))
        # ... and one for shots (the goalie against the ball's time to the line); default: the same
        self.shot_center = float(getattr(intercept, "shot_margin_center", self.center))
        self.shot_scale = float(getattr(intercept, "shot_margin_scale", self.scale))
        self.opps = [make_reacher(o, snap.params_of(o.ptype), True, opp_delay) for o in snap.opponents]
        # shots always face a goalie: when none is known (not seen, or seen too far away to be named), one
        # is assumed in front of the goal mouth (a shooter took 'nobody can block' for p = 1 from 28 m)
        self.shot_opps = self.opps
        near_goal = HALF_L - GOALIE_ZONE
        if not any(o.goalie or (o.x > near_goal and abs(o.y) < GOALIE_ZONE) for o in snap.opponents):
            keeper = PlayerInfo(ASSUMED_GOALIE, HALF_L - VIRTUAL_GOALIE_DEPTH, 0.0, VIRTUAL_GOALIE_CONF,
                                goalie=True)
            self.shot_opps = [*self.opps, make_reacher(keeper, snap.params_of(-1), True, opp_delay)]
        self.mates = [make_reacher(t, snap.params_of(t.ptype), False) for t in snap.teammates]

    def first_reach(self, r: Reacher, bx: float, by: float, ux: float, uy: float, v0: float,
                    horizon: int) -> float:
        """Fractional first reach time of reacher r (ceil = first cycle in 1..horizon; NEVER when none)."""
        return self.first_of((r,), bx, by, ux, uy, v0, horizon)[0]

    def first_of(self, rs: Sequence[Reacher], bx: float, by: float, ux: float, uy: float, v0: float,
                 horizon: int) -> tuple[float, int]:
        """(time, unum) of the first of `rs` to reach the ball path in cycles 1..horizon; (NEVER, 0) if none.

        The time is fractional: cycle t minus the share of a cycle he has to spare when the ball passes him
        (so ties within a cycle go to the player who is there earlier). A player is simulated only when his
        distance to the path is within his reach at the horizon. With an external InterceptFn, it is called
        only for players whom an optimistic straight-line run (no delay) brings to the ball in time.
        """
        d = self.decay
        k = 1.0 / (1.0 - d)
        length = v0 * (1.0 - d**horizon) * k
        best, who = NEVER, 0
        hz = horizon
        intercept = self.intercept
        for unum, rx, ry, sp, rad, delay, info in rs:
            external = intercept is not None and info is not None
            if external:
                delay = 0.0  # optimistic straight-line bound first: no external call when even it fails
            dx = rx - bx
            dy = ry - by
            a = dx * ux + dy * uy
            h = dy * ux - dx * uy
            if h < 0.0:
                h = -h
            reach = sp * (hz - delay) + rad
            if h > reach or a < -reach or a > length + reach:
                continue
            t0 = delay + (h - rad) / sp
            t = int(t0) + 1 if t0 > 1.0 else 1
            if t > hz:
                continue
            vt = v0 * d ** (t - 1)
            s = (v0 - vt) * k
            h2 = h * h
            found = NEVER
            while t <= hz:
                s += vt
                vt *= d
                rr = sp * (t - delay) + rad
                e = s - a
                q = e * e + h2
                if rr >= 0.0 and q <= rr * rr:
                    # fractional arrival: how much earlier than this cycle he would be at the ball
                    slack = (rr - math.sqrt(q)) / sp
                    found = t - (slack if slack < 1.0 else 1.0)
                    break
                t += 1
            if external and found < NEVER:
                t = intercept(info, bx, by, v0 * ux, v0 * uy, hz)  # type: ignore[misc]
                t = NEVER if t is None or t > hz else max(float(t), 1.0)
            else:
                t = found
            if t < best:
                best, who = t, unum
                hz = math.ceil(t)  # another player may still beat him within the same cycle
        return best, who

    def success(self, margin: float) -> float:
        """success_from_margin with this reach model's calibration."""
        return success_from_margin(margin, self.center, self.scale)

    def shot_success(self, margin: float) -> float:
        """P(no opponent stops a shot) from the cycles the ball beats the first of them to the line by."""
        return success_from_margin(margin, self.shot_center, self.shot_scale)

    def ball_at(self, bx: float, by: float, ux: float, uy: float, v0: float, t: float) -> tuple[float, float]:
        """Ball position t cycles after the kick."""
        s = travel(v0, t, self.decay)
        return (bx + ux * s, by + uy * s)
