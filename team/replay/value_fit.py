"""Possession value fitted from game logs: what having the ball at a point is worth, in goals.

For every play_on show the side in possession (the last side with a player within ``radius`` of the ball)
and the ball's place in that side's frame (it attacks +x) are paired with the goal difference for that side
over the next ``horizon`` cycles. Averaged on a grid (binned, Gaussian-smoothed, shrunk towards a broader
fit where data are thin, mirrored in y) this gives two tables, the value of our possession and of theirs,
which team.tactics.valuation turns into the with-ball decision's gain and loss (one unit: a goal).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from team.landmarks import PITCH_HALF_LENGTH as HALF_L
from team.landmarks import PITCH_HALF_WIDTH as HALF_W
from team.replay.outcomes import Frame
from team.replay.possession import HOLD_RADIUS, ball_holders
from team.replay.rcg import side_sign
from team.tactics.valuation import FORMAT

HORIZON = 300  # cycles after a show whose goals count for it (helios scored ~1 a half: a few chains on)
BIN_M = 2.5
SIGMA_M = 5.0  # smoothing: a possession 5 m away counts e^-1/2 as much
COARSE_SIGMA_M = 15.0  # the broader fit that thin places fall back on
PRIOR_SHOWS = 500.0  # pseudo-shows of the fallback added at every node (a chain is 50-100 shows)


@dataclass(frozen=True)
class ValueSamples:
    """One row per play_on show with a known possessor: ``ours`` True when `team` had the ball; x, y in the
    possessor's frame; ``diff`` the possessor's goals minus the other side's in the next horizon cycles."""

    ours: np.ndarray
    x: np.ndarray
    y: np.ndarray
    diff: np.ndarray

    def __len__(self) -> int:
        return len(self.x)

    @staticmethod
    def concat(parts: list[ValueSamples]) -> ValueSamples:
        """All samples of `parts` in one."""
        if not parts:
            e = np.zeros(0)
            return ValueSamples(e.astype(bool), e, e, e)
        keys = ("ours", "x", "y", "diff")
        return ValueSamples(*(np.concatenate([getattr(p, k) for p in parts]) for k in keys))


def goal_times(frames: Mapping[int, Frame]) -> list[tuple[int, str]]:
    """(cycle, scoring side 'l'/'r') of every goal: the first show of each goal_l / goal_r play mode."""
    out, prev = [], None
    for t in sorted(frames):
        pm = frames[t].playmode
        if pm != prev and pm in ("goal_l", "goal_r"):
            out.append((t, pm[-1]))
        prev = pm
    return out


def possession_samples(frames: Mapping[int, Frame], team_side: str, horizon: int = HORIZON,
                       radius: float = HOLD_RADIUS) -> ValueSamples:
    """The samples of one game (`team_side` 'l'/'r': the side whose possession counts as ``ours``)."""
    goals = goal_times(frames)
    g_t = np.array([t for t, _ in goals], dtype=float)
    g_l = np.array([side_sign(s) for _, s in goals])
    ours, xs, ys, diff = [], [], [], []
    for f, side in ball_holders(frames.values(), radius):
        if f.playmode != "play_on" or side is None:
            continue
        t = f.time
        bx, by = f.ball
        sign = side_sign(side)
        w = (g_t > t) & (g_t <= t + horizon)
        ours.append(side == team_side)
        xs.append(sign * bx)
        ys.append(sign * by)
        diff.append(sign * float(g_l[w].sum()))
    return ValueSamples(np.array(ours, dtype=bool), np.array(xs), np.array(ys), np.array(diff))


def _kernel(n: int, bin_m: float, sigma_m: float) -> np.ndarray:
    idx = np.arange(n)
    d = (idx[:, None] - idx[None, :]) * bin_m
    return np.exp(-0.5 * (d / sigma_m) ** 2)


def fit_grid(x: np.ndarray, y: np.ndarray, v: np.ndarray, bin_m: float = BIN_M, sigma_m: float = SIGMA_M,
             prior: float = PRIOR_SHOWS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x nodes, y nodes, values[x, y]): kernel-smoothed mean of v at bin centres over the pitch, each node
    shrunk by `prior` pseudo-samples towards a broader fit (COARSE_SIGMA_M, itself shrunk towards the overall
    mean): where a team seldom has the ball, the value falls back on its surroundings, not on the pitch's
    average (which made a dip where we seldom are). The samples are mirrored in y, so the table is too."""
    nx, ny = round(2 * HALF_L / bin_m), round(2 * HALF_W / bin_m)
    xs = -HALF_L + bin_m * (np.arange(nx) + 0.5)
    ys = -HALF_W + bin_m * (np.arange(ny) + 0.5)
    ys = ys - ys.mean()  # centred, so that mirroring in y maps nodes onto nodes
    x2, y2, v2 = np.concatenate([x, x]), np.concatenate([y, -y]), np.concatenate([v, v])
    ix = np.clip(((x2 + HALF_L) / bin_m).astype(int), 0, nx - 1)
    iy = np.clip(np.rint((y2 - ys[0]) / bin_m).astype(int), 0, ny - 1)
    count = np.zeros((nx, ny))
    total = np.zeros((nx, ny))
    np.add.at(count, (ix, iy), 1.0)
    np.add.at(total, (ix, iy), v2)
    mean = float(v2.mean()) if len(v2) else 0.0
    fallback: np.ndarray | float = mean
    for sigma in (max(sigma_m, COARSE_SIGMA_M), sigma_m):
        kx, ky = _kernel(nx, bin_m, sigma), _kernel(ny, bin_m, sigma)
        c = kx @ count @ ky.T
        s = kx @ total @ ky.T
        fallback = (s + prior * fallback) / (c + prior)
    return xs, ys, np.asarray(fallback)


def fit_table(samples: ValueSamples, horizon: int = HORIZON, **kw: Any) -> dict[str, Any]:
    """The possession-value table (a plain mapping, as saved): both possessions' grids and the data behind."""
    tables = {}
    for name, m in (("ours", samples.ours), ("theirs", ~samples.ours)):
        xs, ys, grid = fit_grid(samples.x[m], samples.y[m], samples.diff[m], **kw)
        tables[name] = [[round(float(v), 4) for v in row] for row in grid]
    return {
        "format": FORMAT, "version": 1, "horizon": horizon,
        "shows": {"ours": int(samples.ours.sum()), "theirs": int((~samples.ours).sum())},
        "x": [round(float(v), 3) for v in xs], "y": [round(float(v), 3) for v in ys],
        **tables,
    }


def save_table(table: Mapping[str, Any], path: str | Path, comment: str = "") -> None:
    """Write the table as YAML (flow-style rows: one line per x node)."""
    import yaml

    lines = [f"# {c}" for c in comment.splitlines()] if comment else []
    head = {k: v for k, v in table.items() if k not in ("x", "y", "ours", "theirs")}
    lines.append(yaml.safe_dump(head, sort_keys=False).rstrip())
    for k in ("x", "y"):
        lines.append(f"{k}: {yaml.safe_dump(list(table[k]), default_flow_style=True).strip()}")
    for k in ("ours", "theirs"):
        lines.append(f"{k}:")
        lines.extend(f"  - {yaml.safe_dump(list(row), default_flow_style=True).strip()}" for row in table[k])
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
