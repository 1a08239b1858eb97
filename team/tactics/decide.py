"""With-ball decision: evaluate every candidate kick (and holding the ball) and return the best Action.

score = success * gain + (1 - success) * loss, gain = field value where we would own the ball (1 for a goal),
loss = -LOSS_WEIGHT * danger of the point where an opponent would win it. That is what makes a long clear
beat a risky short pass deep in our half, and an open forward pass beat a safe sideways one.
"""

from __future__ import annotations

import math

from team.tactics.candidates import Candidate, generate
from team.tactics.evaluate import (
    HALF_L,
    NEVER,
    Evaluator,
    InterceptFn,
    cycles_to_travel,
    exit_distance,
    self_reacher,
    success_from_margin,
)
from team.tactics.field_value import field_value
from team.tactics.offside import offside_applies
from team.tactics.shoot import shot_success
from team.tactics.snapshot import Action, Snapshot
from team.tactics.tackle import danger_at

LOSS_WEIGHT = 0.6
GOAL_GAIN = 1.0
DRIBBLE_FACTOR = 0.95  # a dribble gains less than the same point reached by a pass (slower, riskier later)
HOLD_FACTOR = 0.9
OPP_LOOKAHEAD = 4  # cycles after the receiver's reach that still matter for the margin
CLEAR_HORIZON = 30


def _loss(x: float, y: float) -> float:
    return -LOSS_WEIGHT * danger_at(x, y)


def _horizon_to_exit(ev: Evaluator, c: Candidate, bx: float, by: float, cap: int) -> int:
    """Last whole cycle before the ball leaves the pitch (or cap)."""
    d = exit_distance(bx, by, c.ux, c.uy)
    q = 1.0 - d * (1.0 - ev.decay) / c.speed
    if q <= 0.0:
        return cap
    return max(1, min(cap, int(math.log(q) / math.log(ev.decay))))


def _eval_kick(ev: Evaluator, snap: Snapshot, c: Candidate, mates_by_unum: dict,
               onside: list) -> tuple[float, float, str]:
    """(success, score, reason) of one candidate."""
    bx, by = snap.ball_x, snap.ball_y
    if c.kind == "shoot":
        p, t_line, who = shot_success(ev, bx, by, c.ty, c.speed)
        why = f"shot y={c.ty:.1f} line in {t_line} blk {who}"
        return p, p * GOAL_GAIN + (1.0 - p) * _loss(c.tx, c.ty), why
    if c.kind == "clear":
        recv = onside
        horizon = _horizon_to_exit(ev, c, bx, by, CLEAR_HORIZON)
    elif c.kind == "dribble":
        recv = [self_reacher(snap, math.atan2(c.uy, c.ux) * 57.29577951308232)]
        horizon = 20
    else:
        r = mates_by_unum.get(c.receiver)
        if r is None:
            return 0.0, -1.0, "no receiver"
        recv = [r]
        dist = math.hypot(c.tx - bx, c.ty - by)
        t_arr = math.log(max(1e-9, 1.0 - dist * (1.0 - ev.decay) / c.speed)) / math.log(ev.decay)
        horizon = _horizon_to_exit(ev, c, bx, by, int(t_arr) + 6)
    t_recv, who_recv = ev.first_of(recv, bx, by, c.ux, c.uy, c.speed, horizon)
    if t_recv >= NEVER:
        t_opp, who_opp = ev.first_of(ev.opps, bx, by, c.ux, c.uy, c.speed, horizon)
        lx, ly = ev.ball_at(bx, by, c.ux, c.uy, c.speed, t_opp if t_opp < NEVER else horizon)
        return 0.0, _loss(lx, ly), f"{c.kind} unreachable for the receiver, opp {who_opp}@{t_opp:.1f}"
    # The receiver takes the ball at the first reach, or lets it run to the target when he gets there in time.
    takes = [t_recv]
    if c.kind != "clear":
        r = recv[0]
        t_tgt = cycles_to_travel(math.hypot(c.tx - bx, c.ty - by), c.speed, ev.decay)
        t_run = r.delay + max(0.0, math.hypot(c.tx - r.x, c.ty - r.y) - r.radius) / r.speed
        if t_run <= t_tgt <= horizon and math.ceil(t_tgt) > t_recv:
            takes.append(math.ceil(t_tgt))
    lim = min(horizon, math.ceil(takes[-1]) + OPP_LOOKAHEAD)
    t_opp, who_opp = ev.first_of(ev.opps, bx, by, c.ux, c.uy, c.speed, lim)
    conf = 1.0
    if c.kind in ("pass", "through") and recv[0].info is not None:
        conf = 0.4 + 0.6 * min(max(recv[0].info.conf, 0.0), 1.0)
    factor = DRIBBLE_FACTOR if c.kind == "dribble" else 1.0
    lx, ly = ev.ball_at(bx, by, c.ux, c.uy, c.speed, t_opp if t_opp < NEVER else lim)
    loss = _loss(lx, ly)
    p = score = -math.inf
    t_take = t_recv
    for tk in takes:
        margin = lim + 3 - tk if t_opp >= NEVER else t_opp - tk
        pk = success_from_margin(margin) * conf
        gx, gy = ev.ball_at(bx, by, c.ux, c.uy, c.speed, tk)
        sk = pk * field_value(gx, gy) * factor + (1.0 - pk) * loss
        if sk > score:
            p, score, t_take = pk, sk, tk
    return p, score, f"{c.kind} recv {who_recv}@{t_recv:.1f} take@{t_take:.1f} opp {who_opp}@{t_opp:.1f}"


def _eval_hold(ev: Evaluator, snap: Snapshot) -> tuple[float, float, str]:
    """Keeping the ball where it is: the nearest opponent's reach time against the two cycles we need."""
    bx, by = snap.ball_x, snap.ball_y
    best = math.inf
    for r in ev.opps:
        t = r.delay + max(0.0, math.hypot(r.x - bx, r.y - by) - r.radius) / r.speed
        best = min(best, t)
    p = 1.0 if math.isinf(best) else success_from_margin(best - 2.0)
    score = p * field_value(bx, by) * HOLD_FACTOR + (1.0 - p) * _loss(bx, by)
    return p, score, f"hold nearest opp in {best:.1f}"


def rank_actions(snap: Snapshot, intercept: InterceptFn | None = None) -> list[Action]:
    """Every evaluated action, best first."""
    return sorted(_evaluate_all(snap, intercept), key=lambda a: -a.score)


def _action(c: Candidate, p: float, s: float, why: str) -> Action:
    return Action(c.kind, (c.tx, c.ty), c.speed, math.atan2(c.uy, c.ux) * 57.29577951308232, c.receiver,
                  p, s, why)


def _evaluate_all(snap: Snapshot, intercept: InterceptFn | None) -> list[Action]:
    ev = Evaluator(snap, intercept)
    mates = {r.unum: r for r in ev.mates}
    line = snap.offside_line if snap.offside_line is not None else HALF_L
    check = offside_applies(snap.play_mode)
    onside = [r for r in ev.mates if not (check and r.info is not None and r.info.x > line)]
    out = []
    for c in generate(snap):
        p, s, why = _eval_kick(ev, snap, c, mates, onside)
        out.append(_action(c, p, s, why))
    p, s, why = _eval_hold(ev, snap)
    out.append(Action("hold", (snap.ball_x, snap.ball_y), 0.0, snap.body, 0, p, s, why))
    return out


def decide_with_ball(snap: Snapshot, intercept: InterceptFn | None = None) -> Action:
    """The best with-ball action for the snapshot (we are assumed to be able to kick the ball)."""
    best = None
    for a in _evaluate_all(snap, intercept):
        if best is None or a.score > best.score:
            best = a
    assert best is not None  # hold is always there
    return best
