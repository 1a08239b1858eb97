"""How good it is for us to have the ball at a point: closer to their goal and more central is better, our own
penalty area is penalised, outside the pitch is worthless. Values in [0, 1]."""

from __future__ import annotations

import math

from team.landmarks import GOAL_HALF_WIDTH, PENALTY_HALF_WIDTH, PENALTY_X

HALF_L = 52.5
HALF_W = 34.0
GOAL_POST_Y = GOAL_HALF_WIDTH
# In their half the value rises faster (quadratically): with a linear rise a pass 15 m forward had to keep
# the ball 1.34 times as often as a sideways one (now 1.47, x = 20 to 35) and the team passed sideways in
# midfield (self-play: ten goalless halves). Our half is unchanged: there losing the ball decides.
ATTACK_BONUS = 0.25  # (more saturates the value at 1 in front of their goal)
REF_ANGLE = 2.0 * math.atan2(GOAL_POST_Y, 11.0)  # the mouth seen from the penalty spot (64.9 degrees)


def goal_angle(x: float, y: float) -> float:
    """Angle (rad) their goal mouth (posts at (52.5, +-7.01)) makes at (x, y); 0 on or behind the line."""
    dx = HALF_L - x
    if dx <= 0.0:
        return 0.0
    return math.atan2(GOAL_POST_Y - y, dx) - math.atan2(-GOAL_POST_Y - y, dx)


def field_value(x: float, y: float) -> float:
    """Value of owning the ball at (x, y) (our frame): 0 off the pitch, rising towards (52.5, 0)."""
    if x < -HALF_L or x > HALF_L or y < -HALF_W or y > HALF_W:
        return 0.0
    dg = math.hypot(HALF_L - x, y)
    # near their goal what counts is the goal mouth one can shoot at: by their goal line out wide it is a
    # sliver, and a dribbler valued it like the penalty spot, ran into the corner and lost the ball there
    # (full effect within 20 m of the goal, none beyond 40 m, where the term hardly counts anyway)
    mouth = goal_angle(x, y)
    q = mouth / REF_ANGLE if mouth < REF_ANGLE else 1.0
    shot = 0.4 + 0.6 * q
    # ... and depth beyond their penalty area's line counts only as far as that mouth is open: our wingers
    # dribbled along the touchline to their byline (x 51, |y| 16-20: 0.84, above (40, 10) at 0.76) and held
    # the ball there, with no shot and no cross (helios halves, session 8)
    if x > PENALTY_X:
        x = PENALTY_X + (x - PENALTY_X) * q
    fx = (x + HALF_L) / (2.0 * HALF_L)
    w = (40.0 - dg) / 20.0
    shot = 1.0 - (1.0 - shot) * (0.0 if w < 0.0 else 1.0 if w > 1.0 else w)
    ahead = x / HALF_L if x > 0.0 else 0.0
    v = 0.55 * fx + ATTACK_BONUS * ahead * ahead + 0.45 * math.exp(-dg / 18.0) * shot
    v -= 0.12 * (y / HALF_W) ** 2
    if x < -PENALTY_X and -PENALTY_HALF_WIDTH < y < PENALTY_HALF_WIDTH:
        v -= 0.15
    return 0.0 if v < 0.0 else 1.0 if v > 1.0 else v
