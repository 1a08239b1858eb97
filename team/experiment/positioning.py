"""Positioning-only comparison of the methods on the paper's sample sets (no matches needed).

For each sample set and method: the error against a dense reference (our normal formation queried on
a grid of ball positions), the leave-one-out error at the set's own samples, and the "midfield
mobility" (how far the players' targets move while the ball crosses the midfield, relative to the
reference, as a median step ratio). ``method_formation`` is also what the match runner uses to
derive NGnet / SBSP teams from a sample set, so both comparisons use the same models.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from formations.model import PITCH_HALF_LENGTH, PITCH_HALF_WIDTH, Formation, FormationError
from formations.sbsp import fit_sbsp

log = logging.getLogger(__name__)

METHODS = ("delaunay", "ngnet", "sbsp")
MIDFIELD_X = 25.0  # |ball x| below this is "midfield" (the biased set has no samples there)
BOX_X, BOX_Y = 36.0, 20.16  # penalty areas: |x| >= 36 and |y| <= 20.16
#: Ball paths across the midfield for the mobility measure and the track pictures: x from -25 to 25.
TRACK_YS = (-15.0, 0.0, 15.0)
TRACK_POINTS = 51
#: Ball positions of the position pictures (midfield, wing, box).
PICTURE_BALLS = ((-10.0, 10.0), (10.0, -15.0), (44.0, 8.0))


def method_formation(
    samples: Formation, method: str, ngnet_options: Mapping[str, Any] | None = None
) -> Formation:
    """``samples`` positioned by ``method``: Delaunay as is, NGnet trained on them, SBSP fitted to them."""
    if method not in METHODS:
        raise FormationError(f"unknown method {method!r} for a sample set (known: {', '.join(METHODS)})")
    base = dataclasses.replace(samples, method="delaunay", sbsp=None, options={})
    if method == "delaunay":
        out = base
    elif method == "ngnet":
        out = dataclasses.replace(base, method="ngnet", options=dict(ngnet_options or {}))
    else:
        out = dataclasses.replace(base, method="sbsp", sbsp=fit_sbsp(base))
    out.invalidate()
    return out


def pitch_grid(step: float = 1.0) -> np.ndarray:
    """Ball positions (N, 2) on a regular grid over the whole pitch (lines included)."""
    if not step > 0:
        raise ValueError(f"grid step must be positive, got {step}")
    xs = np.arange(-PITCH_HALF_LENGTH, PITCH_HALF_LENGTH + 1e-9, step)
    ys = np.arange(-PITCH_HALF_WIDTH, PITCH_HALF_WIDTH + 1e-9, step)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    return np.column_stack([gx.ravel(), gy.ravel()])


def regions(balls: np.ndarray) -> dict[str, np.ndarray]:
    """Boolean masks of the ball positions per region: all, midfield, penalty areas."""
    ax, ay = np.abs(balls[:, 0]), np.abs(balls[:, 1])
    return {
        "all": np.ones(len(balls), dtype=bool),
        "midfield": ax < MIDFIELD_X,
        "penalty": (ax >= BOX_X) & (ay <= BOX_Y),
    }


@dataclass
class ErrorStats:
    """Player-position errors in metres: RMS, mean and max over (ball, player) pairs; n balls."""

    rms: float
    mean: float
    max: float
    n: int

    @staticmethod
    def of(dist: np.ndarray) -> ErrorStats:
        """From an (N, P) array of distances; NaNs when N is 0."""
        if dist.size == 0:
            return ErrorStats(math.nan, math.nan, math.nan, 0)
        return ErrorStats(
            float(np.sqrt(np.mean(dist**2))), float(dist.mean()), float(dist.max()), int(dist.shape[0])
        )


def distances(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per-(ball, player) Euclidean distances between two (N, P, 2) position arrays."""
    return np.sqrt(((a - b) ** 2).sum(axis=2))


def grid_errors(formation: Formation, reference: Formation, balls: np.ndarray) -> dict[str, ErrorStats]:
    """Error of ``formation`` against ``reference`` on ``balls``, per region (see ``regions``)."""
    d = distances(formation.positions(balls), reference.positions(balls))
    return {name: ErrorStats.of(d[mask]) for name, mask in regions(balls).items()}


def leave_one_out(
    samples: Formation,
    method: str,
    ngnet_options: Mapping[str, Any] | None = None,
    limit: int = 0,
    indices: Sequence[int] | None = None,
) -> ErrorStats:
    """Error at each sample of a model built from all the other samples (``limit`` > 0: that many,
    evenly spread over the sample indices; ``indices``: exactly those samples)."""
    n = samples.n_samples
    if n < 2:
        return ErrorStats.of(np.zeros((0, 1)))
    idx = np.arange(n)
    if indices is not None:
        idx = np.asarray(indices, dtype=int)
    elif 0 < limit < n:
        idx = np.unique(np.linspace(0, n - 1, limit).round().astype(int))
    rows = []
    for i in idx:
        keep = np.arange(n) != i
        sub = dataclasses.replace(samples, balls=samples.balls[keep], players=samples.players[keep])
        f = method_formation(sub, method, ngnet_options)
        rows.append(distances(f.positions(samples.balls[i : i + 1]), samples.players[i : i + 1])[0])
    return ErrorStats.of(np.array(rows))


def track_balls(y: float, points: int = TRACK_POINTS) -> np.ndarray:
    """Ball positions (points, 2) along x = -MIDFIELD_X .. MIDFIELD_X at height ``y``."""
    return np.column_stack([np.linspace(-MIDFIELD_X, MIDFIELD_X, points), np.full(points, float(y))])


def step_motion(formation: Formation, balls: np.ndarray) -> np.ndarray:
    """Mean over players of how far the targets move at each step of the ball along ``balls`` (M-1,)."""
    pos = formation.positions(balls)
    return np.sqrt((np.diff(pos, axis=0) ** 2).sum(axis=2)).mean(axis=1)


def mobility(formation: Formation, reference: Formation, ys: Sequence[float] = TRACK_YS) -> float:
    """Median over the midfield ball steps of the players' motion relative to the reference's.

    1 = the targets follow the ball like the reference; near 0 = frozen (a model that stands still
    and then jumps has the same total path length but a median near 0).
    """
    ratios = []
    for y in ys:
        balls = track_balls(y)
        ref = step_motion(reference, balls)
        ours = step_motion(formation, balls)
        ok = ref > 1e-9
        ratios.append(ours[ok] / ref[ok])
    r = np.concatenate(ratios)
    return float(np.median(r)) if r.size else math.nan


@dataclass
class PositioningRow:
    """One (sample set, method) of the comparison."""

    set: str
    method: str
    samples: int
    grid: dict[str, ErrorStats]
    loo: ErrorStats
    mobility: float
    training_error: float | None = None  # NGnet only

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return dataclasses.asdict(self)


def compare(
    sets: Mapping[str, Formation],
    reference: Formation,
    methods: Sequence[str] = METHODS,
    *,
    ngnet_options: Mapping[str, Any] | None = None,
    grid_step: float = 1.0,
    loo_limit: int = 0,
) -> list[PositioningRow]:
    """The comparison table: one row per (set, method)."""
    balls = pitch_grid(grid_step)
    rows = []
    for set_name, samples in sets.items():
        for method in methods:
            f = method_formation(samples, method, ngnet_options)
            grid = grid_errors(f, reference, balls)
            err = getattr(f.positioner(), "training_error", None)
            rows.append(
                PositioningRow(
                    set_name, method, samples.n_samples, grid,
                    leave_one_out(samples, method, ngnet_options, loo_limit), mobility(f, reference),
                    float(err) if err is not None else None,
                )
            )  # fmt: skip
            log.info("positioning: %s/%s done", set_name, method)
    return rows


def format_table(rows: Sequence[PositioningRow]) -> str:
    """Plain-text table of the comparison (errors in metres)."""
    head = (f"{'set':<9}{'method':<10}{'n':>4}{'grid RMS':>10}{'midfield':>10}{'penalty':>9}"
            f"{'grid max':>10}{'LOO RMS':>9}{'LOO max':>9}{'mobility':>10}")  # fmt: skip
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r.set:<9}{r.method:<10}{r.samples:>4}{r.grid['all'].rms:>10.2f}{r.grid['midfield'].rms:>10.2f}"
            f"{r.grid['penalty'].rms:>9.2f}{r.grid['all'].max:>10.2f}{r.loo.rms:>9.2f}{r.loo.max:>9.2f}"
            f"{r.mobility:>10.2f}"
        )
    return "\n".join(lines)


# ------------------------------------------------------------------------------------------------
# pictures (matplotlib imported lazily through formations.plot)
# ------------------------------------------------------------------------------------------------

PANEL = (560, 400)


def _grid_figure(n_rows: int, n_cols: int) -> tuple[Any, list[list[Any]]]:
    from formations.plot import DPI, _mpl

    mpl = _mpl()
    w, h = PANEL[0] * n_cols, PANEL[1] * n_rows + 40
    fig = mpl.figure.Figure(figsize=(w / DPI, h / DPI), dpi=DPI)
    axes = []
    top = 1.0 - 40 / h
    for r in range(n_rows):
        row = []
        for c in range(n_cols):
            row.append(fig.add_axes((c / n_cols + 0.003, top - (r + 1) * top / n_rows + 0.004,
                                     1 / n_cols - 0.006, top / n_rows - 0.045)))  # fmt: skip
        axes.append(row)
    return fig, axes


def plot_positions(
    sets: Mapping[str, Formation],
    reference: Formation,
    ball: tuple[float, float],
    path: str | Path,
    methods: Sequence[str] = METHODS,
    ngnet_options: Mapping[str, Any] | None = None,
) -> Any:
    """Rows = sets, columns = methods: the 11 targets for ``ball``; rings = the reference's targets."""
    from formations.plot import draw_formation

    fig, axes = _grid_figure(len(sets), len(methods))
    ref = reference.positions(ball)
    for r, (set_name, samples) in enumerate(sets.items()):
        for c, method in enumerate(methods):
            f = method_formation(samples, method, ngnet_options)
            err = float(np.sqrt((distances(f.positions(ball)[None], ref[None]) ** 2).mean()))
            draw_formation(axes[r][c], f, ball, reference=ref,
                           title=f"{set_name} / {method}: RMS {err:.1f} m from reference")  # fmt: skip
    fig.suptitle(f"Targets for ball ({ball[0]:g}, {ball[1]:g}); yellow rings: normal formation (reference)",
                 fontsize=12)  # fmt: skip
    fig.savefig(str(path), format="png", facecolor="white")
    return fig


def plot_tracks(
    sets: Mapping[str, Formation],
    reference: Formation,
    path: str | Path,
    methods: Sequence[str] = METHODS,
    ngnet_options: Mapping[str, Any] | None = None,
    y: float = 0.0,
) -> Any:
    """Rows = sets, columns = methods: each player's target path while the ball crosses the midfield."""
    from formations.plot import draw_pitch

    balls = track_balls(y)
    ref = reference.positions(balls)
    fig, axes = _grid_figure(len(sets), len(methods))
    for r, (set_name, samples) in enumerate(sets.items()):
        for c, method in enumerate(methods):
            ax = axes[r][c]
            f = method_formation(samples, method, ngnet_options)
            pos = f.positions(balls)
            draw_pitch(ax)
            ax.plot(balls[:, 0], balls[:, 1], color="white", linewidth=2.5, alpha=0.8, gid="ball-track")
            for j in range(pos.shape[1]):
                ax.plot(
                    ref[:, j, 0],
                    ref[:, j, 1],
                    color="#ffd21f",
                    linewidth=1.0,
                    linestyle="--",
                    gid="reference",
                )
                ax.plot(pos[:, j, 0], pos[:, j, 1], color="#1f4fbf", linewidth=0.8, alpha=0.6)
                # one dot per 5 m of ball travel: a frozen target piles its dots up, a jump leaves a gap
                ax.plot(pos[::5, j, 0], pos[::5, j, 1], "o", color="#1f4fbf", markersize=3.5, gid="players")
            sb = samples.balls
            ax.scatter(sb[:, 0], sb[:, 1], s=5, c="#e8e8e8", zorder=3, gid="samples")
            ax.set_title(f"{set_name} / {method}: mobility {mobility(f, reference):.2f}", fontsize=10)
    fig.suptitle(f"Target paths while the ball moves from x = {-MIDFIELD_X:g} to {MIDFIELD_X:g} at y = {y:g} "
                 "(blue dots: every 5 m of ball travel), yellow dashes: reference", fontsize=12)  # fmt: skip
    fig.savefig(str(path), format="png", facecolor="white")
    return fig


def plot_response(
    sets: Mapping[str, Formation],
    reference: Formation,
    path: str | Path,
    methods: Sequence[str] = METHODS,
    ngnet_options: Mapping[str, Any] | None = None,
    unums: Sequence[int] = (6, 11),
    y: float = 0.0,
) -> Any:
    """One panel per set: target x of players ``unums`` against ball x across the whole pitch."""
    from formations.plot import DPI, _mpl

    mpl = _mpl()
    fig = mpl.figure.Figure(figsize=(5.2 * len(sets), 4.2), dpi=DPI)
    xs = np.linspace(-PITCH_HALF_LENGTH, PITCH_HALF_LENGTH, 211)
    balls = np.column_stack([xs, np.full_like(xs, y)])
    ref = reference.positions(balls)
    colours = {"delaunay": "#1f4fbf", "ngnet": "#d9822b", "sbsp": "#3a9a3a"}
    styles = ("-", "--", ":")
    for k, (set_name, samples) in enumerate(sets.items()):
        ax = fig.add_subplot(1, len(sets), k + 1)
        ax.axvspan(-MIDFIELD_X, MIDFIELD_X, color="#eeeeee", zorder=0)
        for i, u in enumerate(unums):
            ax.plot(xs, ref[:, u - 1, 0], color="black", linewidth=3, alpha=0.25, linestyle=styles[i % 3])
            for m in methods:
                pos = method_formation(samples, m, ngnet_options).positions(balls)
                ax.plot(xs, pos[:, u - 1, 0], color=colours.get(m), linestyle=styles[i % 3], linewidth=1.4,
                        label=f"{m} #{u}", gid=f"response-{m}-{u}")  # fmt: skip
        ax.set_title(f"{set_name} ({samples.n_samples} samples)")
        ax.set_xlabel(f"ball x (y = {y:g}); grey band: |x| < {MIDFIELD_X:g}")
        ax.set_ylabel("target x")
        ax.legend(fontsize=7, ncol=2)
    fig.suptitle("Target x of players " + ", ".join(f"#{u}" for u in unums)
                 + " against ball x; thick grey: reference", fontsize=11)  # fmt: skip
    fig.tight_layout()
    fig.savefig(str(path), format="png", facecolor="white")
    return fig
