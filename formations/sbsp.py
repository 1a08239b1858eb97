"""SBSP positioner (Situation Based Strategic Positioning; paper Fig. 1) and a least-squares fit.

Each player's target is ``home + ball * attraction`` (componentwise), clamped into its movable
rectangle; a ``behind_ball`` player additionally keeps x <= ball x (applied after the clamp, so it
wins over the rectangle). ``fit_sbsp`` estimates home and attraction from a sample set so SBSP can be
compared with the Delaunay method on the same data.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from formations.model import Formation, FormationError, SBSPPlayer
from formations.query import parse_ball


class SBSPPositioner:
    """Vectorised SBSP: ``positions((x, y))`` -> (P, 2); ``positions((N, 2) array)`` -> (N, P, 2)."""

    def __init__(self, players: Sequence[SBSPPlayer]) -> None:
        if not players:
            raise FormationError("SBSP needs parameters for at least one player")
        self.params = tuple(players)
        for k, pl in enumerate(self.params):
            vals = (*pl.home, *pl.attraction, *pl.x_range, *pl.y_range)
            if not np.isfinite(np.array(vals, dtype=float)).all():
                raise FormationError(f"SBSP parameters are not finite: {pl}", player=k + 1)
            if pl.x_range[0] > pl.x_range[1] or pl.y_range[0] > pl.y_range[1]:
                raise FormationError(
                    f"SBSP region x {pl.x_range} / y {pl.y_range} has min > max", player=k + 1
                )
        self.home = np.array([p.home for p in self.params], dtype=float)  # (P, 2)
        self.attraction = np.array([p.attraction for p in self.params], dtype=float)
        self.lo = np.array([(p.x_range[0], p.y_range[0]) for p in self.params], dtype=float)
        self.hi = np.array([(p.x_range[1], p.y_range[1]) for p in self.params], dtype=float)
        self.behind = np.array([p.behind_ball for p in self.params], dtype=bool)
        self.n_players = len(self.params)

    def positions(self, ball: Any) -> np.ndarray:
        """Targets for one ball (x, y) -> (P, 2), or for an (N, 2) array -> (N, P, 2). Fresh arrays."""
        q = parse_ball(ball)
        single = isinstance(q, tuple)
        b = np.array([q]) if single else q
        out = self.home[None] + b[:, None, :] * self.attraction[None]
        np.clip(out, self.lo[None], self.hi[None], out=out)
        if self.behind.any():
            xs = out[:, self.behind, 0]
            out[:, self.behind, 0] = np.minimum(xs, b[:, :1])
        return out[0] if single else out

    def player_at(self, unum: int, x: float, y: float) -> tuple[float, float]:
        """Target of one player (uniform number ``unum``) for a ball at (x, y), in float arithmetic."""
        p = self.params[unum - 1]
        tx = min(max(p.home[0] + x * p.attraction[0], p.x_range[0]), p.x_range[1])
        ty = min(max(p.home[1] + y * p.attraction[1], p.y_range[0]), p.y_range[1])
        if p.behind_ball and tx > x:
            tx = x
        return tx, ty


def fit_sbsp(formation: Formation) -> tuple[SBSPPlayer, ...]:
    """Least-squares SBSP parameters per player from the samples: x = hx + ax*bx, y = hy + ay*by.

    The movable region is the extent of that player's sample positions; ``behind_ball`` is False.
    A coordinate along which the ball never varies gets attraction 0 and home = the mean position.
    """
    balls = np.asarray(formation.balls, dtype=float)
    players = np.asarray(formation.players, dtype=float)
    if balls.shape[0] == 0:
        raise FormationError("cannot fit SBSP parameters: the formation has no samples")
    out = []
    for j in range(players.shape[1]):
        home, attr = [], []
        for c in range(2):
            b, p = balls[:, c], players[:, j, c]
            db = b - b.mean()
            var = float(db @ db)
            a = float(db @ (p - p.mean())) / var if var > 1e-12 else 0.0
            attr.append(a)
            home.append(float(p.mean() - a * b.mean()))
        out.append(
            SBSPPlayer(
                home=(home[0], home[1]),
                attraction=(attr[0], attr[1]),
                x_range=(float(players[:, j, 0].min()), float(players[:, j, 0].max())),
                y_range=(float(players[:, j, 1].min()), float(players[:, j, 1].max())),
                behind_ball=False,
            )
        )
    return tuple(out)
