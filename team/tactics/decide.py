"""With-ball decision: evaluate every candidate kick (and holding the ball) and return the best Action.

score = success * gain + (1 - success) * loss, gain = the valuation's worth of our ball where we would own
it (its ``goal`` for a goal), loss = its worth of their ball where an opponent would win it
(team.tactics.valuation: the hand-made field value and danger, or a table fitted on game logs). That is
what makes a long clear beat a risky short pass deep in our half, and an open forward pass beat a safe
sideways one.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from team.body import top_speed
from team.geometry import RAD
from team.tactics.candidates import Candidate, generate, set_piece_rules
from team.tactics.evaluate import (
    ASSUMED_GOALIE,
    HALF_L,
    NEVER,
    Evaluator,
    InterceptFn,
    Reacher,
    cycles_to_travel,
    exit_distance,
    self_reacher,
)
from team.tactics.offside import offside_applies
from team.tactics.shoot import shot_success
from team.tactics.snapshot import Action, PlayerInfo, Snapshot
from team.tactics.tackle import in_our_area
from team.tactics.valuation import HAND, Valuation

DRIBBLE_FACTOR = 0.95  # a dribble gains less than the same point reached by a pass (slower, riskier later)
HOLD_FACTOR = 0.9
# A pass or through pass that takes the ball back (more than BACK_MIN m) outside our third gains less: the
# opponents close in and mark meanwhile (helios halves, session 8: our kept passes in midfield went back
# 1.9-3.8 m on average and only 7 % of our possessions that started at x = 0..17.5 ever reached x = 17.5).
# With it and the lookahead below they still went back (session 10: -1.3 m in our half, -2.8 m in theirs).
BACK_FACTOR = 0.85
BACK_MIN = 2.0
BACK_FROM_X = -17.5
HOLD_CYCLES = 2.0  # cycles we need with the ball at our feet before it is safe (turn + kick)
OPP_LOOKAHEAD = 4  # cycles after the receiver's take that still matter for the margin
CLEAR_HORIZON = 30
DRIBBLE_HORIZON = 20
PASS_EXTRA = 6  # cycles beyond the ball's arrival at the target still checked
# Cycles taken off the margin by kind (negative: added), the shifts that fit our chosen kicks' outcomes best
# (least Brier score, scripts/calibrate_actions.py); picking the best of many noisy estimates favours the
# overrated ones. First fit (self-play and helios halves, 2026-12-13: dribbles 0.88 predicted / 0.48 kept,
# clears 0.90 / 0.50, through passes 0.83 / 0.30, passes 0.76 / 0.63): 1.0, 2.5, 2.25, 2.0. Refitted in
# session 27 on session 26's main run against helios (10 halves, 2541 decisions): passes kept 0.85 at a mean
# p of 0.78 (-1.25), dribbles 0.87 at 0.88 but those below p 0.4 kept 0.78 (-2, the grid's edge), clears
# 0.54 at 0.74 (+3.25), through passes 0.58 at 0.63 (+0.5). With the refit helios scored 1.87 a half over
# 30 halves (the play before: 2.17 over 30; within the runs' scatter), we cleared a third as often from our
# half and passed 5 m+ forward from x = 0..26 1.5-2.3 times a half (1.1); its own outcomes refit within 0.5
# cycle but through passes (+1.25).
KIND_RISK = {"pass": -0.25, "through": 3.0, "dribble": 0.25, "clear": 5.25}
# ... and taken off again for any kick from inside our penalty area: of our kicks of 1.5 m/cycle or more
# from there (nine helios halves of session 4), 31 of the 72 that stayed in play went to helios, whose
# first touch was (median) at x = -33, in front of our box; a third of helios' goals came within 25 cycles.
BOX_RISK = 2.0
# One step of lookahead: the best few passes, through passes and dribbles are re-valued by what the player who
# takes the ball can do next (his own best kick, found with the same evaluation from the take point, the
# opponents having closed in meanwhile); a pass to a player with an open way forward beats one to a player
# who can only hold. Without it our kept passes in midfield went back 1.9-3.8 m on average (session 8); with
# it they still do (session 10: see BACK_FACTOR): it rarely changes the choice.
LOOKAHEAD = 4
LOOK_DISCOUNT = 0.9  # the next action's score counts this much (it is one more kick away)
LOOK_CLOSE = 0.6  # share of their way to the take point the opponents are assumed to have run by then
LOOK_MIN_P = 0.3  # first actions less likely than this to keep the ball are not looked beyond
LOOK_KINDS = ("pass", "through", "dribble")


class Outcome(NamedTuple):
    """Evaluation of one candidate: success, score, where/when we expect to own the ball, who decides it."""

    success: float
    score: float
    at: tuple[float, float]
    cycle: float
    who_recv: int
    who_opp: int
    t_opp: float
    gain: float = 0.0  # the success branch's value (the valuation's gain at the take point, factors applied)


def _horizon_to_exit(ev: Evaluator, c: Candidate, bx: float, by: float, cap: int) -> int:
    """Last whole cycle before the ball leaves the pitch (or cap)."""
    d = exit_distance(bx, by, c.ux, c.uy)
    q = 1.0 - d * (1.0 - ev.decay) / c.speed
    if q <= 0.0:
        return cap
    return max(1, min(cap, int(math.log(q) / math.log(ev.decay))))


def _eval_shot(ev: Evaluator, snap: Snapshot, c: Candidate, val: Valuation) -> Outcome:
    delay = float(c.kicks - 1)
    p, t_line, who = shot_success(ev, snap.ball_x, snap.ball_y, c.ty, c.speed, delay)
    if delay > 0.0:  # the ball stays at our feet meanwhile: an opponent there first wins it
        p *= _hold_success(ev, snap.ball_x, snap.ball_y, delay)[0]
    return Outcome(p, p * val.goal + (1.0 - p) * val.loss(c.tx, c.ty), (c.tx, c.ty), t_line, 0, who, NEVER)


def _eval_kick(ev: Evaluator, snap: Snapshot, c: Candidate, onside: list[Reacher], val: Valuation) -> Outcome:
    """Pass, through pass, dribble or clear: who reaches the rolling ball first, and what that is worth."""
    bx, by = snap.ball_x, snap.ball_y
    if c.kind == "clear":
        recv = onside
        horizon = _horizon_to_exit(ev, c, bx, by, CLEAR_HORIZON)
    elif c.kind == "dribble":
        recv = [self_reacher(snap, math.atan2(c.uy, c.ux) * RAD)]
        horizon = DRIBBLE_HORIZON
    else:
        recv = [ev.mates[c.mate]]
        t_arr = cycles_to_travel(math.hypot(c.tx - bx, c.ty - by), c.speed, ev.decay)
        horizon = _horizon_to_exit(ev, c, bx, by, int(min(t_arr, 60.0)) + PASS_EXTRA)
    t_recv, who_recv = ev.first_of(recv, bx, by, c.ux, c.uy, c.speed, horizon)
    if t_recv >= NEVER:
        t_opp, who_opp = ev.first_of(ev.opps, bx, by, c.ux, c.uy, c.speed, horizon)
        lost = ev.ball_at(bx, by, c.ux, c.uy, c.speed, t_opp if t_opp < NEVER else horizon)
        return Outcome(0.0, val.loss(*lost), lost, NEVER, 0, who_opp, t_opp)
    # The receiver takes the ball at his first reach, or lets it run to the target when he gets there in time.
    # A dribbler always collects it at the target: his "first reach" is the ball still at his feet in the next
    # cycle, and valuing that (a kick that gains nothing) made him tap the ball around himself.
    takes = [t_recv]
    if c.kind != "clear":
        r = recv[0]
        t_tgt = cycles_to_travel(math.hypot(c.tx - bx, c.ty - by), c.speed, ev.decay)
        t_run = r.delay + max(0.0, math.hypot(c.tx - r.x, c.ty - r.y) - r.radius) / r.speed
        if c.kind == "dribble":
            takes = [float(min(max(math.ceil(t_tgt - 1e-6), math.ceil(t_run - 1e-6), t_recv), horizon))]
        elif t_run <= t_tgt <= horizon and math.ceil(t_tgt) > t_recv:
            takes.append(math.ceil(t_tgt))
    lim = min(horizon, math.ceil(takes[-1]) + OPP_LOOKAHEAD)
    t_opp, who_opp = ev.first_of(ev.opps, bx, by, c.ux, c.uy, c.speed, lim)
    conf = 1.0
    if c.kind in ("pass", "through") and recv[0].info is not None:
        conf = 0.4 + 0.6 * min(max(recv[0].info.conf, 0.0), 1.0)
    factor = DRIBBLE_FACTOR if c.kind == "dribble" else 1.0
    loss = val.loss(*ev.ball_at(bx, by, c.ux, c.uy, c.speed, t_opp if t_opp < NEVER else lim))
    best = None
    risk = KIND_RISK.get(c.kind, 0.0)
    if in_our_area(bx, by, 0.0):
        risk += BOX_RISK
    back = c.kind != "dribble" and bx > BACK_FROM_X
    for tk in takes:
        margin = (lim + 3 - tk if t_opp >= NEVER else t_opp - tk) - risk
        pk = ev.success(margin) * conf
        at = ev.ball_at(bx, by, c.ux, c.uy, c.speed, tk)
        f = factor * BACK_FACTOR if back and at[0] < bx - BACK_MIN else factor
        gk = val.gain(at[0], at[1]) * f
        sk = pk * gk + (1.0 - pk) * loss
        if best is None or sk > best.score:
            best = Outcome(pk, sk, at, tk, who_recv, who_opp, t_opp, gk)
    assert best is not None
    return best


def _hold_success(ev: Evaluator, bx: float, by: float, cycles: float) -> tuple[float, float, int]:
    """(P(we keep a ball at our feet for `cycles`), nearest opponent's reach time, his unum)."""
    best, who = math.inf, 0
    for r in ev.opps:
        t = r.delay + max(0.0, math.hypot(r.x - bx, r.y - by) - r.radius) / r.speed
        if t < best:
            best, who = t, r.unum
    return (1.0 if math.isinf(best) else ev.success(best - cycles)), best, who


def _eval_hold(ev: Evaluator, snap: Snapshot, val: Valuation) -> Outcome:
    """Keeping the ball where it is: the nearest opponent's reach time against the cycles we need."""
    bx, by = snap.ball_x, snap.ball_y
    p, best, who = _hold_success(ev, bx, by, HOLD_CYCLES)
    score = p * val.gain(bx, by) * HOLD_FACTOR + (1.0 - p) * val.loss(bx, by)
    return Outcome(p, score, (bx, by), 0.0, snap.unum, who, best if best < NEVER else NEVER)


def _reason(kind: str, o: Outcome) -> str:
    """Short human-readable account of an outcome (built only for returned actions)."""
    opp = f"opp {o.who_opp}@{o.t_opp:.1f}" if o.t_opp < NEVER else "no opp"
    if kind == "shoot":
        if o.who_opp == ASSUMED_GOALIE:
            blk = "first blocker: the assumed goalie"
        elif o.who_opp:
            blk = f"first blocker {o.who_opp}"
        elif o.success < 1e-3:  # unblocked, no chance: too flat to the goal line (shoot.MIN_APPROACH) or wide
            blk = "nobody can block, but it cannot go in from here"
        else:
            blk = "nobody can block"
        return f"shot crosses the line in {o.cycle:.0f}, {blk}"
    if kind == "hold":
        return f"hold: nearest opp {o.who_opp} in {o.t_opp:.1f}"
    if o.cycle >= NEVER:
        return f"{kind}: nobody of ours reaches it, {opp}"
    return f"{kind}: {o.who_recv} takes it @{o.cycle:.1f}, {opp}"


def reason_receiver(reason: str) -> int:
    """The receiver a reason of _reason's names ("pass: 9 takes it @4.0, ...") or 0: the player logs carry
    an action's reason, not its receiver (team.replay.hindsight reads them back)."""
    head = reason.split(":", 1)[1].split() if ":" in reason else []
    return int(head[0]) if len(head) > 2 and head[0].isdigit() and head[1] == "takes" else 0


def _action(snap: Snapshot, c: Candidate | None, o: Outcome) -> Action:
    if c is None:
        return Action("hold", (snap.ball_x, snap.ball_y), 0.0, snap.body, 0, o.success, o.score,
                      _reason("hold", o), o.at, o.cycle)
    return Action(c.kind, (c.tx, c.ty), c.speed, math.atan2(c.uy, c.ux) * RAD, c.receiver, o.success, o.score,
                  _reason(c.kind, o), o.at, o.cycle)


def _next_snapshot(snap: Snapshot, c: Candidate, o: Outcome) -> Snapshot:
    """The situation when the ball has been taken at o.at: the taker there facing their goal with the ball
    half a metre ahead, the kicker where he is, each opponent LOOK_CLOSE of his way nearer the take point."""
    ax, ay = o.at
    if c.kind == "dribble":
        unum, ptype, mates = snap.unum, snap.ptype, snap.teammates
    else:
        r = snap.teammates[c.mate]
        me = PlayerInfo(snap.unum, snap.x, snap.y, 1.0, ptype=snap.ptype)
        mates = (*snap.teammates[:c.mate], *snap.teammates[c.mate + 1:], me)
        unum, ptype = r.unum, (r.ptype if r.ptype >= 0 else 0)
    t = 0.0 if o.cycle >= NEVER else o.cycle
    opps = []
    for q in snap.opponents:
        dx, dy = ax - q.x, ay - q.y
        d = math.hypot(dx, dy)
        step = min(max(0.0, d - 1.5), top_speed(snap.params_of(q.ptype)) * t * LOOK_CLOSE)
        k = step / d if d > 1e-9 else 0.0
        opps.append(PlayerInfo(q.unum, q.x + k * dx, q.y + k * dy, q.conf, body=q.body, goalie=q.goalie,
                               ptype=q.ptype))
    gx, gy = HALF_L - ax, -ay
    g = math.hypot(gx, gy) or 1.0
    return Snapshot(x=ax, y=ay, ball_x=ax + 0.5 * gx / g, ball_y=ay + 0.5 * gy / g,
                    body=math.atan2(gy, gx) * RAD, teammates=mates, opponents=tuple(opps),
                    play_mode=snap.play_mode, unum=unum, ptype=ptype, types=snap.types)


def _look_ahead(snap: Snapshot, out: list[tuple[Candidate | None, Outcome]], val: Valuation) -> None:
    """Re-value the LOOKAHEAD best passes/through passes/dribbles in `out` (in place) by the taker's next
    action: success * max(gain, LOOK_DISCOUNT * next score) + the unchanged loss branch."""
    if snap.play_mode != "play_on":
        return
    firsts = [(i, c, o) for i, (c, o) in enumerate(out)
              if c is not None and c.kind in LOOK_KINDS and o.success >= LOOK_MIN_P and o.cycle < NEVER]
    firsts.sort(key=lambda ico: -ico[2].score)
    for i, c, o in firsts[:LOOKAHEAD]:
        nxt = _evaluate_all(_next_snapshot(snap, c, o), None, allow_hold=False, look=False, val=val)
        best = max((o2.score for _, o2 in nxt), default=0.0)
        better = LOOK_DISCOUNT * best - o.gain
        if better > 0.0:
            out[i] = (c, o._replace(score=o.score + o.success * better))


def _onside(ev: Evaluator, snap: Snapshot) -> list[Reacher]:
    """The teammates who may take a clear: all but those beyond the offside line where offside applies."""
    line = snap.offside_line if snap.offside_line is not None else HALF_L
    check = offside_applies(snap.play_mode)
    return [r for r in ev.mates if not (check and r.info is not None and r.info.x > line)]


def evaluate_candidate(snap: Snapshot, c: Candidate, intercept: InterceptFn | None = None,
                       val: Valuation = HAND) -> Outcome:
    """One candidate kick valued as the decision values it (no lookahead): for re-valuing a kick that was
    made, e.g. with the true positions of a game log (team.replay.hindsight)."""
    ev = Evaluator(snap, intercept)
    if c.kind == "shoot":
        return _eval_shot(ev, snap, c, val)
    return _eval_kick(ev, snap, c, _onside(ev, snap), val)


def _evaluate_all(snap: Snapshot, intercept: InterceptFn | None, allow_hold: bool = True, look: bool = True,
                  val: Valuation = HAND) -> list[tuple[Candidate | None, Outcome]]:
    ev = Evaluator(snap, intercept)
    onside = _onside(ev, snap)
    out: list[tuple[Candidate | None, Outcome]] = []
    goal_kick = snap.play_mode.startswith("goal_kick")
    for c in generate(snap):
        o = _eval_shot(ev, snap, c, val) if c.kind == "shoot" else _eval_kick(ev, snap, c, onside, val)
        if goal_kick and o.cycle < NEVER and in_our_area(*o.at, 0.0):
            continue  # the ball must leave our penalty area before anyone touches it
        out.append((c, o))
    if look and LOOKAHEAD > 0:
        _look_ahead(snap, out, val)
    if allow_hold and set_piece_rules(snap.play_mode)[0]:
        out.append((None, _eval_hold(ev, snap, val)))
    return out


def rank_actions(snap: Snapshot, intercept: InterceptFn | None = None, val: Valuation = HAND) -> list[Action]:
    """Every evaluated action, best first (for inspection and tests)."""
    pairs = sorted(_evaluate_all(snap, intercept, val=val), key=lambda co: -co[1].score)
    return [_action(snap, c, o) for c, o in pairs]


def decide_with_ball(snap: Snapshot, intercept: InterceptFn | None = None, allow_hold: bool = True,
                     val: Valuation = HAND) -> Action:
    """The best with-ball action for the snapshot (we are assumed to be able to kick the ball).

    `intercept` replaces the built-in reach model (e.g. team.tactics.reach.skill_intercept(snap)). In our
    restarts (free kick, kick-in, corner, goal kick, kick-off) there is no dribble and no hold; when no
    kick is possible at all there, a hold action is returned with score -1. `allow_hold` False leaves the
    hold out (a player who has held for a while must play the ball on). `val` weighs the outcomes.
    """
    best = None
    for c, o in _evaluate_all(snap, intercept, allow_hold, val=val):
        if best is None or o.score > best[1].score:
            best = (c, o)
    if best is None:
        return Action("hold", (snap.ball_x, snap.ball_y), 0.0, snap.body, 0, 0.0, -1.0,
                      "no legal kick found", (snap.ball_x, snap.ball_y), 0.0)
    return _action(snap, best[0], best[1])
