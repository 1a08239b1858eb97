"""Shared parsing of a positioner query: one ball (x, y) or an (N, 2) array of balls."""

from __future__ import annotations

from typing import Any

import numpy as np

from formations.model import FormationError


def parse_ball(ball: Any) -> tuple[float, float] | np.ndarray:
    """(x, y) tuple/list/(2,) array -> finite floats; anything 2-D -> validated (N, 2) float array."""
    if not (isinstance(ball, np.ndarray) and ball.ndim == 2):
        try:
            x, y = ball
            x, y = float(x), float(y)
        except (TypeError, ValueError):
            pass
        else:
            if not (x - x == 0.0 and y - y == 0.0):
                raise FormationError(f"ball position ({x}, {y}) is not finite")
            return x, y
    return parse_batch(ball)


def parse_batch(balls: Any) -> np.ndarray:
    """Validate an (N, 2) array of finite ball positions (one-line FormationError otherwise)."""
    try:
        q = np.asarray(balls, dtype=float)
    except (TypeError, ValueError):
        raise FormationError(f"a ball position is (x, y) or an (N, 2) array, got {balls!r:.60}") from None
    if q.ndim != 2 or q.shape[1] != 2:
        raise FormationError(f"ball positions must be (x, y) or an (N, 2) array, got shape {q.shape}")
    bad = np.nonzero(~np.isfinite(q).all(axis=1))[0]
    if bad.size:
        raise FormationError(f"ball position {q[bad[0]].tolist()} (row {int(bad[0])}) is not finite")
    return q
