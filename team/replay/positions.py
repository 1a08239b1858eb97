"""Replay a log's ball track through a formation: target vs actual positions, and golden-file regression.

A formation works in its team's own frame (the team attacks +x). For the right side the log's absolute
coordinates are mirrored (x, y) -> (-x, -y) before ``Formation.positions`` and the targets mirrored back.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from team.replay.rcg import GameLog, LogError

PLAY_ON = "play_on"


@dataclass
class Track:
    """The play_on shows of a log for one side: cycles (N, 2) = (time, stime), ball (N, 2) and the
    side's 11 players (N, 11, 2), all in ABSOLUTE coordinates."""

    side: str
    cycles: np.ndarray
    ball: np.ndarray
    players: np.ndarray

    def own(self, xy: np.ndarray) -> np.ndarray:
        """Absolute -> the side's own frame (and back: the mirror is its own inverse)."""
        return xy if self.side == "l" else -xy


@dataclass
class PlayerError:
    """Distance between formation target and actual position of one player over the track."""

    unum: int
    mean: float
    p95: float
    max: float
    worst_cycle: tuple[int, int]


@dataclass
class GoldenResult:
    """Comparison of targets against a golden file: the worst deviation and where it happened."""

    ok: bool
    max_error: float
    worst_unum: int
    worst_cycle: tuple[int, int]
    n: int
    reason: str = ""


def ball_track(game: GameLog, side: str, modes: tuple[str, ...] = (PLAY_ON,)) -> Track:
    """Collect the shows whose play mode is in ``modes``."""
    if side not in ("l", "r"):
        raise ValueError(f"side must be 'l' or 'r', not {side!r}")
    cycles, balls, players = [], [], []
    rows = slice(0, 11) if side == "l" else slice(11, 22)
    for f in game:
        if f.playmode in modes:
            cycles.append((f.time, f.stime))
            balls.append(f.ball[:2])
            players.append(f.floats[rows, 0:2])
    if not cycles:
        raise LogError(game.path, None, f"no shows in play modes {', '.join(modes)}")
    return Track(side, np.array(cycles, dtype=np.int64), np.array(balls, dtype=float),
                 np.array(players, dtype=float))


def formation_targets(formation: Any, track: Track) -> np.ndarray:
    """Targets (N, 11, 2) in ABSOLUTE coordinates for the track's ball positions."""
    own_ball = track.own(track.ball)
    out = np.asarray(formation.positions(own_ball), dtype=float)
    if out.shape != (len(own_ball), 11, 2):
        raise ValueError(f"formation.positions returned shape {out.shape}, expected ({len(own_ball)}, 11, 2)")
    return track.own(out)


def player_errors(targets: np.ndarray, track: Track) -> list[PlayerError]:
    """Per player mean / 95th percentile / max of |target - actual| (metres)."""
    d = np.hypot(*(targets - track.players).transpose(2, 0, 1))  # (N, 11)
    out = []
    for j in range(11):
        col = d[:, j]
        w = int(np.argmax(col))
        out.append(PlayerError(j + 1, float(col.mean()), float(np.percentile(col, 95)), float(col[w]),
                               (int(track.cycles[w, 0]), int(track.cycles[w, 1]))))
    return out


def write_golden(path: str | Path, track: Track, targets: np.ndarray, meta: dict[str, Any]) -> Path:
    """Save cycles, ball and targets in the team's OWN frame: ``.npz`` (compressed) or ``.json``."""
    p = Path(path)
    own_ball = track.own(track.ball)
    own_targets = track.own(targets)
    if p.suffix == ".json":
        doc = {"meta": meta, "side": track.side, "cycles": track.cycles.tolist(),
               "ball": np.round(own_ball, 6).tolist(), "targets": np.round(own_targets, 6).tolist()}
        p.write_text(json.dumps(doc), encoding="utf-8")
    else:
        with p.open("wb") as fh:
            np.savez_compressed(fh, cycles=track.cycles, ball=own_ball, targets=own_targets,
                                side=np.array(track.side), meta=np.array(json.dumps(meta)))
    return p


def read_golden(path: str | Path) -> dict[str, Any]:
    """Load a golden file written by :func:`write_golden`; raises ValueError naming the file when bad."""
    p = Path(path)
    try:
        if p.suffix == ".json":
            doc = json.loads(p.read_text(encoding="utf-8"))
            return {"cycles": np.array(doc["cycles"], dtype=np.int64), "ball": np.array(doc["ball"]),
                    "targets": np.array(doc["targets"]), "side": doc["side"]}
        with np.load(p, allow_pickle=False) as z:
            return {"cycles": z["cycles"], "ball": z["ball"], "targets": z["targets"], "side": str(z["side"])}
    except FileNotFoundError:
        raise ValueError(f"{p}: no such golden file") from None
    except (OSError, KeyError, ValueError, json.JSONDecodeError) as exc:
        raise ValueError(f"{p}: not a golden file ({exc})") from None


def compare_golden(golden: dict[str, Any], track: Track, targets: np.ndarray,
                   tolerance: float) -> GoldenResult:
    """Compare targets (absolute) against a golden (own frame); ok when every deviation <= tolerance."""
    own_targets = track.own(targets)
    if golden["side"] != track.side:
        return GoldenResult(False, np.inf, 0, (0, 0), 0, f"golden is for side {golden['side']}")
    if golden["cycles"].shape != track.cycles.shape or not np.array_equal(golden["cycles"], track.cycles):
        return GoldenResult(False, np.inf, 0, (0, 0), 0,
                            f"golden has {len(golden['cycles'])} cycles, the log {len(track.cycles)}: "
                            "not the same log")
    d = np.hypot(*(own_targets - golden["targets"]).transpose(2, 0, 1))
    i, j = np.unravel_index(int(np.argmax(d)), d.shape)
    worst = float(d[i, j])
    return GoldenResult(worst <= tolerance, worst, int(j) + 1,
                        (int(track.cycles[i, 0]), int(track.cycles[i, 1])), len(d))
