"""Static positioner: one fixed set of positions whatever the ball (before kick-off, after a goal)."""

from __future__ import annotations

from typing import Any

import numpy as np

from formations.model import FormationError
from formations.query import parse_ball


class StaticPositioner:
    """Returns the same positions for every ball; ``positions`` gives fresh arrays like the others."""

    def __init__(self, players: Any) -> None:
        p = np.array(players, dtype=float)
        if p.ndim == 3:
            if p.shape[0] != 1:
                raise FormationError(f"a static formation has exactly one sample, found {p.shape[0]}")
            p = p[0]
        if p.ndim != 2 or p.shape[1] != 2:
            raise FormationError(f"static positions must have shape (n_players, 2), got {p.shape}")
        bad = np.nonzero(~np.isfinite(p).all(axis=1))[0]
        if bad.size:
            raise FormationError("static position is not finite", player=int(bad[0]) + 1)
        self.players = p
        self.n_players = p.shape[0]

    def positions(self, ball: Any) -> np.ndarray:
        """(x, y) -> (P, 2) copy of the fixed positions; (N, 2) array -> (N, P, 2)."""
        q = parse_ball(ball)
        if isinstance(q, tuple):
            return self.players.copy()
        return np.repeat(self.players[None], q.shape[0], axis=0)

    def player_at(self, unum: int, x: float, y: float) -> tuple[float, float]:
        """Target of one player (uniform number ``unum``) as floats."""
        px, py = self.players[unum - 1]
        return float(px), float(py)
