"""librcsc-style mirror symmetry across y = 0: complete a half-field formation, find violations.

Mirroring a sample flips the ball's y; a centre player (pair 0) flips its own y; a paired player
takes its partner's position with y flipped (``Role.pair`` = the partner's uniform number).
"""

from __future__ import annotations

import dataclasses
import logging

import numpy as np
from scipy.spatial import cKDTree

from formations.model import Formation, FormationError, Role

log = logging.getLogger(__name__)

#: A ball with |y| below this (metres) is on the axis: it is its own mirror and is not duplicated
#: (a mirrored copy would be a near-duplicate sample, see ``delaunay.DUPLICATE_TOLERANCE``).
AXIS_TOLERANCE = 0.005
#: Two ball positions closer than this are the same sample when looking for a sample's mirror.
MATCH_TOLERANCE = 0.01
#: Position differences below this are rounding, not symmetry violations.
VIOLATION_EPS = 1e-6


def partner_index(roles: tuple[Role, ...] | list[Role], n_players: int) -> np.ndarray:
    """0-based index of each player's mirror partner (itself for a centre player); checks consistency."""
    if len(roles) != n_players:
        raise FormationError(f"{len(roles)} roles for {n_players} players")
    idx = np.arange(n_players)
    for j, r in enumerate(roles):
        k = r.pair
        if k == 0:
            continue
        if not 1 <= k <= n_players or k == j + 1:
            raise FormationError(f"pair {k} is not 0 or another uniform number 1..{n_players}", player=j + 1)
        back = roles[k - 1].pair
        if back != j + 1:
            raise FormationError(f"pair {k} does not point back (player {k} has pair {back})", player=j + 1)
        idx[j] = k - 1
    return idx


def mirror_players(players: np.ndarray, partner: np.ndarray) -> np.ndarray:
    """Mirror (..., P, 2) player positions: take the partner's position and flip y."""
    out = players[..., partner, :].copy()
    out[..., 1] *= -1.0
    return out


def mirror_samples(formation: Formation, keep: str = "positive") -> Formation:
    """Keep the samples with ball y >= 0 ("positive") or <= 0 ("negative") and add their mirrors.

    Samples on the axis (|y| < AXIS_TOLERANCE) are kept once; samples of the other half are
    replaced by the mirrors (logged). Returns a new Formation; the input is not modified.
    """
    if keep not in ("positive", "negative"):
        raise FormationError(f"mirror keep must be 'positive' or 'negative', got {keep!r}")
    balls = np.asarray(formation.balls, dtype=float)
    players = np.asarray(formation.players, dtype=float)
    partner = partner_index(formation.roles, players.shape[1])
    y = balls[:, 1]
    on_axis = np.abs(y) < AXIS_TOLERANCE
    side = (y > 0) if keep == "positive" else (y < 0)
    kept = np.nonzero(side | on_axis)[0]
    dropped = balls.shape[0] - kept.size
    if dropped:
        log.info("mirror_samples(keep=%s): %d samples of the other half replaced by mirrors", keep, dropped)
    src = np.nonzero(side)[0]
    mb = balls[src].copy()
    mb[:, 1] *= -1.0
    mp = mirror_players(players[src], partner)
    new_balls = np.concatenate([balls[kept], mb])
    new_players = np.concatenate([players[kept], mp])
    out = dataclasses.replace(
        formation, balls=new_balls, players=new_players, options=dict(formation.options)
    )
    out.invalidate()
    return out


def mirror_matches(balls: np.ndarray, tol: float = MATCH_TOLERANCE) -> list[tuple[int, int]]:
    """(i, k) for every sample i whose mirrored ball (x, -y) is sample k (k == i on the axis)."""
    if balls.shape[0] == 0:
        return []
    tree = cKDTree(balls)
    mirrored = balls * np.array([1.0, -1.0])
    dist, idx = tree.query(mirrored, distance_upper_bound=tol)
    return [(i, int(k)) for i, (d, k) in enumerate(zip(dist, idx, strict=True)) if np.isfinite(d)]


def symmetry_errors(formation: Formation) -> list[tuple[int, int, float]]:
    """(sample index, unum, distance) where a player is off its mirror partner's mirrored position.

    Only samples whose mirror sample exists are checked (an axis sample is its own mirror); a pair
    of mirror samples reports the violation in both. Distances below VIOLATION_EPS are omitted.
    """
    balls = np.asarray(formation.balls, dtype=float)
    players = np.asarray(formation.players, dtype=float)
    partner = partner_index(formation.roles, players.shape[1])
    out: list[tuple[int, int, float]] = []
    for i, k in mirror_matches(balls):
        expected = mirror_players(players[k], partner)
        d = np.hypot(*(players[i] - expected).T)
        for j in np.nonzero(d > VIOLATION_EPS)[0].tolist():
            out.append((i, j + 1, float(d[j])))
    return out
