"""How good it is for us to have the ball at a point: closer to their goal and more central is better, our own
penalty area is penalised, outside the pitch is worthless. Values in [0, 1]."""

from __future__ import annotations

import math

HALF_L = 52.5
HALF_W = 34.0
PENALTY_X = 52.5 - 16.5
PENALTY_HALF_W = 20.16


def field_value(x: float, y: float) -> float:
    """Value of owning the ball at (x, y) (our frame): 0 off the pitch, rising towards (52.5, 0)."""
    if x < -HALF_L or x > HALF_L or y < -HALF_W or y > HALF_W:
        return 0.0
    fx = (x + HALF_L) / (2.0 * HALF_L)
    dg = math.hypot(HALF_L - x, y)
    v = 0.55 * fx + 0.45 * math.exp(-dg / 18.0) - 0.12 * (y / HALF_W) ** 2
    if x < -PENALTY_X and -PENALTY_HALF_W < y < PENALTY_HALF_W:
        v -= 0.15
    return 0.0 if v < 0.0 else 1.0 if v > 1.0 else v
