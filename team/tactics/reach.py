"""Adapter from the ball-skills interception model (team.skills.intercept) to the tactics' InterceptFn.

intercept_cycle counts server steps from now (0 = within reach now) for a player with a physical turn/dash
model and no reaction delay. Per snapshot the adapter adds the lags the tactics assume: a teammate reacts one
cycle after the kick, we ourselves spend the first cycle kicking; opponents get the reach margin of
intercept.OPPONENT_MARGIN (plus the goalie's catch radius in his area) and no lag (pessimistic for us).
"""

from __future__ import annotations

from team.skills import intercept as ic
from team.tactics.evaluate import (
    GOALIE_CATCH_RADIUS,
    MATE_DELAY,
    UNCERTAIN_RADIUS,
    InterceptFn,
    in_their_area,
)
from team.tactics.snapshot import PlayerInfo, Snapshot

SELF_LAG = 1  # the kick itself takes the first cycle


def skill_intercept(snap: Snapshot) -> InterceptFn:
    """InterceptFn for `snap` backed by team.skills.intercept.intercept_cycle (types from snap.types)."""
    opp_ids = {id(o) for o in snap.opponents}
    mate_ids = {id(t) for t in snap.teammates}
    models: dict[int, ic.MoveModel] = {}
    decay = snap.me_params.ball_decay
    kickable = snap.params_of(-1).kickable_area

    def model(ptype: int) -> ic.MoveModel:
        mm = models.get(ptype)
        if mm is None:
            mm = models[ptype] = ic.build_move_model(snap.params_of(ptype))
        return mm

    def fn(p: PlayerInfo, bx: float, by: float, bvx: float, bvy: float, horizon: int) -> int | None:
        if id(p) in opp_ids:
            margin = ic.OPPONENT_MARGIN + (1.0 - min(max(p.conf, 0.0), 1.0)) * UNCERTAIN_RADIUS
            if p.goalie and in_their_area(p.x, p.y):
                margin = max(margin, GOALIE_CATCH_RADIUS + ic.OPPONENT_MARGIN - kickable)
            lag = 0
        elif id(p) in mate_ids:
            margin, lag = 0.0, int(MATE_DELAY)
        else:  # ourselves (dribble)
            margin, lag = ic.SELF_MARGIN, SELF_LAG
        n = ic.intercept_cycle((bx, by), (bvx, bvy), (p.x, p.y), (p.vx, p.vy), p.body, model(p.ptype),
                               margin=margin, ball_decay=decay, max_cycle=max(0, int(horizon) - lag))
        if n >= ic.NEVER:
            return None
        return n + lag

    return fn
