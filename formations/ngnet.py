"""NGnet positioner (normalised Gaussian network; paper section 4.1), the Delaunay method's baseline.

One Gaussian unit per sample ball position c_i with a shared width sigma = sigma_scale * (mean
distance from each centre to its nearest other centre, eq. 4). The output is sum_i w_i b_i(x) with
normalised activations b_i = g_i / sum_j g_j. The weights are trained by full-batch gradient descent
with momentum on the squared error over the samples (eta, alpha as in the paper), from a fixed
start (w_i = sample i's positions), lazily on first use.
"""

from __future__ import annotations

import logging
import math
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from formations.delaunay import check_duplicates
from formations.model import FormationError
from formations.query import parse_ball

log = logging.getLogger(__name__)

DEFAULTS: dict[str, float] = {
    "sigma_scale": 1.0,  # librcsc's NGNet used 2.8
    "eta": 0.1,  # learning rate (paper)
    "alpha": 0.5,  # momentum (paper)
    "tol": 1e-7,  # stop when the largest weight update of an epoch is below this (metres)
    "max_epochs": 20000,
}
BATCH_CHUNK = 4096


def activations(points: np.ndarray, centres: np.ndarray, sigma: float) -> np.ndarray:
    """Normalised Gaussian activations (N, K) of N points for K centres (rows sum to 1)."""
    d2 = ((points[:, None, :] - centres[None, :, :]) ** 2).sum(axis=2)
    e = d2 * (-0.5 / (sigma * sigma))
    e -= e.max(axis=1, keepdims=True)  # far from every centre: still well defined (nearest wins)
    g = np.exp(e)
    return g / g.sum(axis=1, keepdims=True)


def nearest_neighbour_sigma(centres: np.ndarray) -> float:
    """Paper eq. (4): the mean over centres of the distance to the nearest other centre."""
    d, _ = cKDTree(centres).query(centres, k=2)
    return float(d[:, 1].mean())


class NGnetPositioner:
    """Normalised Gaussian network over the sample ball positions; see the module docstring.

    ``training_error`` (RMS position error over samples and players, metres), ``epochs`` and
    ``sigma`` are available after training (``train()``; also triggered by the first query).
    """

    def __init__(self, balls: Any, players: Any, **options: Any) -> None:
        unknown = sorted(set(options) - set(DEFAULTS))
        if unknown:
            raise FormationError(f"unknown NGnet option {unknown[0]!r} (known: {', '.join(DEFAULTS)})")
        opts = {**DEFAULTS, **options}
        for key in ("sigma_scale", "eta", "tol", "max_epochs"):
            v = opts[key]
            if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v) or v <= 0:
                raise FormationError(f"NGnet option {key} must be a positive number, got {v!r}")
        a = opts["alpha"]
        if not isinstance(a, int | float) or isinstance(a, bool) or not 0 <= a < 1:
            raise FormationError(f"NGnet option alpha must be in [0, 1), got {a!r}")
        self.options = opts
        b = np.array(balls, dtype=float)
        p = np.array(players, dtype=float)
        if b.ndim != 2 or b.shape[1] != 2 or b.shape[0] == 0:
            raise FormationError(f"sample balls must have shape (N>=1, 2), got {b.shape}")
        if p.ndim != 3 or p.shape[0] != b.shape[0] or p.shape[2] != 2:
            raise FormationError(
                f"sample players must have shape ({b.shape[0]}, n_players, 2), got {p.shape}"
            )
        if not (np.isfinite(b).all() and np.isfinite(p).all()):
            raise FormationError("sample positions are not finite")
        check_duplicates(b)
        self.centres = b
        self.targets = p.reshape(b.shape[0], -1)
        self.n_players = p.shape[1]
        self.sigma = (
            float(opts["sigma_scale"]) * nearest_neighbour_sigma(b) if b.shape[0] > 1 else 1.0
        )
        self.weights: np.ndarray | None = None
        self.training_error = math.nan
        self.epochs = 0

    def train(self) -> None:
        """Gradient descent with momentum on E = 1/2 sum_s |y(c_s) - t_s|^2 (idempotent)."""
        if self.weights is not None:
            return
        eta, alpha = float(self.options["eta"]), float(self.options["alpha"])
        tol, cap = float(self.options["tol"]), int(self.options["max_epochs"])
        bmat = activations(self.centres, self.centres, self.sigma)
        # grad E = B^T (B W - T) = G W - h with G = B^T B, h = B^T T: one small matmul per epoch.
        gram = bmat.T @ bmat
        h = bmat.T @ self.targets
        w = self.targets.copy()
        step = np.zeros_like(w)
        epoch = 0
        for epoch in range(1, cap + 1):
            step *= alpha
            step -= eta * (gram @ w - h)
            w += step
            biggest = float(np.abs(step).max())
            if not biggest < 1e6:  # also catches NaN
                raise FormationError(
                    f"NGnet training diverged at epoch {epoch} (eta {eta}, alpha {alpha}, "
                    f"sigma {self.sigma:.3g}); use a smaller eta"
                )
            if biggest < tol:
                break
        err = (bmat @ w - self.targets).reshape(len(w), self.n_players, 2)
        self.training_error = float(math.sqrt(np.mean(np.sum(err * err, axis=2))))
        self.epochs = epoch
        self.weights = w
        log.debug(
            "NGnet trained: %d epochs, RMS error %.4f m, sigma %.3f", epoch, self.training_error, self.sigma
        )

    def positions(self, ball: Any) -> np.ndarray:
        """Targets for a ball (x, y) -> (P, 2), or for an (N, 2) array -> (N, P, 2). Fresh arrays."""
        self.train()
        assert self.weights is not None
        q = parse_ball(ball)
        if isinstance(q, tuple):
            return (activations(np.array([q]), self.centres, self.sigma) @ self.weights).reshape(
                self.n_players, 2
            )
        out = np.empty((q.shape[0], self.weights.shape[1]))
        for k0 in range(0, q.shape[0], BATCH_CHUNK):
            part = q[k0 : k0 + BATCH_CHUNK]
            out[k0 : k0 + BATCH_CHUNK] = activations(part, self.centres, self.sigma) @ self.weights
        return out.reshape(q.shape[0], self.n_players, 2)

    def player_at(self, unum: int, x: float, y: float) -> tuple[float, float]:
        """Target of one player (uniform number ``unum``) for a ball at (x, y), as floats."""
        px, py = self.positions((x, y))[unum - 1]
        return float(px), float(py)
