"""Play with the ball: the tactics choose the action (team.tactics.decide_with_ball), the kick planner turns
it into this cycle's kick (1-3 kicks in play, exactly one in our restarts, where a second touch is a fault).
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Mapping, Sequence
from typing import Any

from team.geometry import RAD, normalize_angle
from team.skills.kick import TOLERANCE, kick_command, kick_params, plan_kick, stop_ball
from team.tactics import Action, Snapshot, decide_with_ball
from team.tactics.reach import skill_intercept
from team.tactics.valuation import HAND, Valuation

log = logging.getLogger(__name__)

THEIR_GOAL = (52.5, 0.0)
# m/cycle: a shot plan with fewer kicks wins when its speed falls short by at most this much (other kicks:
# the planner's TOLERANCE, 0.02). Under the server's kick noise (up to 0.1-0.2 m/cycle per full kick) the
# exact plan went round the body in three kicks even where one kick gave 2.89 of the 3.0 wanted; replanned
# each cycle, 53 % of two-kick shots took three kicks, 40 % with 0.3, and the ball covered 20 m 4.5 % sooner
# with the same sideways miss (scripts/bench_kick_noise.py, 2000 cases).
SHOT_TOLERANCE = 0.3
# Two of ours at the ball: the nearer plays it (within TIE_MARGIN m the lower number), the other leaves it.
# Both kicked in the same cycle 4.7 times a half (the server adds the kicks; 10 helios halves, session 29),
# 0.6 with this rule (session 30).
TIE_MARGIN = 0.1
MATE_CONF = 0.9  # a named teammate counts only when seen this well (this or the last cycle)
# A player the server shows without a name (behind us, within 3 m) is taken for the teammate whose track
# lies within MATCH_DIST of him, unless a named opponent does too.
MATCH_DIST = 1.5
MATCH_CONF = 0.5


def snapshot(x: float, y: float, vx: float, vy: float, body: float, ball: tuple[float, float],
             ball_vel: tuple[float, float], mates: Sequence[Any], opps: Sequence[Any], play_mode: str,
             unum: int, params: Any, goalie: bool, types: Mapping[int, Any] | None = None,
             ptype: int | None = None, mate_types: Mapping[int, int] | None = None) -> Snapshot:
    """The tactics' Snapshot of our view.

    Without ``types`` (the old default) our own type is id 0 and everybody is evaluated with it. With
    ``types`` ({type id: BodyParams}, should hold type 0 = what unknown players get) our own ``params`` go in
    under our ``ptype`` (default 0), and teammates with an unknown ptype (-1) get theirs from ``mate_types``
    (unum -> id), so that passes are judged with the receivers' real speeds.
    """
    if types is None:
        own, tmap = 0, {0: params}
    else:
        own = 0 if ptype is None else int(ptype)
        tmap = types if types.get(own) is params else {**types, own: params}
        if mate_types:
            mates = [t if getattr(t, "ptype", 0) >= 0 or t.unum not in mate_types
                     else dataclasses.replace(t, ptype=mate_types[t.unum]) for t in mates]
    return Snapshot(x=x, y=y, vx=vx, vy=vy, body=body, ball_x=ball[0], ball_y=ball[1], ball_vx=ball_vel[0],
                    ball_vy=ball_vel[1], teammates=tuple(mates), opponents=tuple(opps), play_mode=play_mode,
                    unum=unum, ptype=own, types=tmap, goalie=goalie)


def leave_to_mate(x: float, y: float, ball: tuple[float, float], unum: int, mates: Sequence[Any],
                  opps: Sequence[Any], kickable: float) -> int:
    """The number of the teammate who should play the ball at our feet instead of us (0: we play it): one
    who can kick it too and is nearer it (a tie: the lower number). Unnamed players in ``opps`` (unum 0)
    count as the teammate whose track lies within MATCH_DIST of them, unless a named opponent's does."""
    mine = math.hypot(ball[0] - x, ball[1] - y)
    others = [(t.unum, t.x, t.y) for t in mates if t.unum > 0 and t.conf >= MATE_CONF]
    for o in opps:
        if o.unum != 0 or math.hypot(ball[0] - o.x, ball[1] - o.y) > kickable:
            continue
        near = [t for t in mates if t.unum > 0 and t.conf >= MATCH_CONF
                and math.hypot(t.x - o.x, t.y - o.y) <= MATCH_DIST]
        rival = any(q.unum > 0 and q.conf >= MATCH_CONF and math.hypot(q.x - o.x, q.y - o.y) <= MATCH_DIST
                    for q in opps)
        if near and not rival:
            others.append((min(near, key=lambda t: math.hypot(t.x - o.x, t.y - o.y)).unum, o.x, o.y))
    best, best_d = 0, math.inf
    for n, tx, ty in others:
        d = math.hypot(ball[0] - tx, ball[1] - ty)
        if d > kickable or n == unum:
            continue
        if (d < mine - TIE_MARGIN or (d <= mine + TIE_MARGIN and n < unum)) and d < best_d:
            best, best_d = n, d
    return best


def pass_targets(mates: Sequence[Any]) -> tuple[Any, ...]:
    """Teammates the tactics may pass to: never our goalie, nor anybody standing in front of our goal
    (a pass there that goes astray is an own goal, and the goalie may not catch it: back-pass rule)."""
    return tuple(t for t in mates if not t.goalie and not (t.x < -42.0 and abs(t.y) < 12.0))


def choose(snap: Snapshot, allow_hold: bool = True, val: Valuation = HAND) -> Action:
    """The best action for the snapshot (the skills' interception model as reach model, `val` weighing)."""
    return decide_with_ball(snap, skill_intercept(snap), allow_hold, val)


def kick_step(action: Action, x: float, y: float, vx: float, vy: float, body: float,
              ball: tuple[float, float], ball_vel: tuple[float, float], params: Any,
              single: bool) -> tuple[str, int]:
    """This cycle's command carrying out ``action`` (a kick; for a hold: stop the ball or face their goal) and
    the kicks the plan needs from now on, this one included (0 for a turn).

    A plan of more than one kick is an intention: the caller keeps the action for the next kicks instead of
    deciding anew (a new decision half way round the body undoes the first kick)."""
    kp = kick_params(params)
    rel = (ball[0] - x, ball[1] - y)
    if action.kind == "hold" or action.speed <= 0.0:
        if math.hypot(*ball_vel) > 0.05:
            k = stop_ball(rel, ball_vel, body, kp)
            if k is not None:
                return k, 1
        want = math.atan2(THEIR_GOAL[1] - y, THEIR_GOAL[0] - x) * RAD
        d = normalize_angle(want - body)
        return ("(turn 0)" if abs(d) < 5.0 else f"(turn {round(d, 1):g})"), 0
    tol = SHOT_TOLERANCE if action.kind == "shoot" else TOLERANCE
    plan = plan_kick(rel, ball_vel, body, action.direction, min(action.speed, kp.speed_max), kp,
                     player_vel=(vx, vy), max_kicks=1 if single else 3, tolerance=tol)
    if plan is None:  # not kickable after all: a plain full kick along the direction
        d = normalize_angle(action.direction - body)
        return kick_command(100.0, d), 1
    return plan.command, plan.n_kicks


def clear_kick(x: float, y: float, body: float, ball: tuple[float, float], ball_vel: tuple[float, float],
               params: Any, vx: float = 0.0, vy: float = 0.0) -> str:
    """A hard single kick towards their half, away from our goal (the fallback when nothing else works)."""
    kp = kick_params(params)
    ang = math.atan2(-ball[1] * 0.3, 52.5 - ball[0]) * RAD
    plan = plan_kick((ball[0] - x, ball[1] - y), ball_vel, body, ang, kp.speed_max, kp, player_vel=(vx, vy),
                     max_kicks=1)
    if plan is None:
        return kick_command(100.0, normalize_angle(ang - body))
    return plan.command


def kick_effect(x: float, y: float, body: float, ball: tuple[float, float], ball_vel: tuple[float, float],
                cmd: str, params: Any) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """Expected ball (position, velocity) one step after ``cmd`` = ``(kick P D)`` (doc §5.3, no noise):
    the world model does not know our own kicks until it sees the ball again. None for other commands."""
    if not cmd.startswith("(kick "):
        return None
    kp = kick_params(params)
    try:
        power, direction = (float(a) for a in cmd[6:-1].split())
    except ValueError:
        return None
    dx, dy = ball[0] - x, ball[1] - y
    gap = max(0.0, math.hypot(dx, dy) - kp.player_size - kp.ball_size)
    rel = abs(normalize_angle(math.atan2(dy, dx) * RAD - body)) if (dx or dy) else 0.0
    ep = power * kp.kick_power_rate * (1.0 - 0.25 * rel / 180.0 - 0.25 * gap / kp.kickable_margin)
    ep = max(-kp.accel_max, min(kp.accel_max, ep))
    a = math.radians(body + direction)
    vx, vy = ball_vel[0] + ep * math.cos(a), ball_vel[1] + ep * math.sin(a)
    s = math.hypot(vx, vy)
    if s > kp.speed_max:
        vx, vy = vx * kp.speed_max / s, vy * kp.speed_max / s
    pos = (ball[0] + vx, ball[1] + vy)
    return pos, (vx * kp.ball_decay, vy * kp.ball_decay)
