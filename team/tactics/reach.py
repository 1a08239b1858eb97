"""Adapter from the ball-skills interception model (team.skills.intercept) to the tactics' InterceptFn.

intercept_cycle counts server steps from now (0 = within reach now) for a player with a physical turn/dash
model and no reaction delay. Nobody can respond to a kick in the cycle it is made (we are kicking, the others
do not know yet), so the adapter starts every player one step later: he drifts with his velocity for one
cycle while the ball makes its first step, and the search runs from there (+1). Opponents get the reach
margin of intercept.OPPONENT_MARGIN (the goalie's catch radius in his area), we a little less than our
kickable area (intercept.SELF_MARGIN).
"""

from __future__ import annotations

from team.skills import intercept as ic
from team.tactics.evaluate import (
    GOALIE_CATCH_RADIUS,
    UNCERTAIN_RADIUS,
    InterceptFn,
    in_their_area,
)
from team.tactics.snapshot import PlayerInfo, Snapshot

LAG = 1  # cycles before anyone can respond to the kick
# Margin logistic fitted to the reference half for this model (see evaluate.MARGIN_CENTER).
SKILL_MARGIN_CENTER, SKILL_MARGIN_SCALE = -0.6, 1.0
# The fit comes from helios-vs-helios passes, which helios itself chose (biased towards passes that work);
# against helios-base our passes chosen with it were intercepted more often than completed (34 of 63, 36 of
# 70 in two halves). Our decisions demand this many cycles more for the same success probability.
RISK_MARGIN = 1.5
# Shots have their own logistic (the first opponent's reach time minus the ball's time to the goal line),
# fitted on the on-target shots of 8 helios-vs-helios halves (scripts/calibrate_shots.py; left on the cautious
# side of the best fit). With the pass logistic above, risk margin included, shots were worth 0.06 on
# average where 7 of 17 helios shots went in (margins -6..0), and ours were hardly ever taken (0.1 a half).
SHOT_MARGIN_CENTER, SHOT_MARGIN_SCALE = -1.0, 3.0


def skill_intercept(snap: Snapshot) -> InterceptFn:
    """InterceptFn for `snap` backed by team.skills.intercept.intercept_cycle (types from snap.types)."""
    opp_ids = {id(o) for o in snap.opponents}
    mate_ids = {id(t) for t in snap.teammates}
    models: dict[int, ic.MoveModel] = {}
    decay = snap.me_params.ball_decay
    kickable = snap.params_of(-1).kickable_area
    own = snap.unum

    def model(ptype: int) -> ic.MoveModel:
        mm = models.get(ptype)
        if mm is None:
            mm = models[ptype] = ic.build_move_model(snap.params_of(ptype))
        return mm

    def fn(p: PlayerInfo, bx: float, by: float, bvx: float, bvy: float, horizon: int) -> int | None:
        if id(p) in mate_ids:
            margin = 0.0
        elif id(p) not in opp_ids and p.unum == own:  # ourselves (dribble)
            margin = ic.SELF_MARGIN
        else:  # an opponent: one of the snapshot's, or one the evaluation adds (the goalie assumed for shots)
            margin = ic.OPPONENT_MARGIN + (1.0 - min(max(p.conf, 0.0), 1.0)) * UNCERTAIN_RADIUS
            if p.goalie and in_their_area(p.x, p.y):
                margin = max(margin, GOALIE_CATCH_RADIUS + ic.OPPONENT_MARGIN - kickable)
        mm = model(p.ptype)
        q = mm.decay
        n = ic.intercept_cycle((bx + bvx, by + bvy), (bvx * decay, bvy * decay), (p.x + p.vx, p.y + p.vy),
                               (p.vx * q, p.vy * q), p.body, mm, margin=margin, ball_decay=decay,
                               max_cycle=max(0, int(horizon) - LAG))
        if n >= ic.NEVER:
            return None
        return n + LAG

    fn.margin_center = SKILL_MARGIN_CENTER + RISK_MARGIN  # type: ignore[attr-defined]
    fn.margin_scale = SKILL_MARGIN_SCALE  # type: ignore[attr-defined]
    fn.shot_margin_center = SHOT_MARGIN_CENTER  # type: ignore[attr-defined]
    fn.shot_margin_scale = SHOT_MARGIN_SCALE  # type: ignore[attr-defined]
    return fn
