"""Pictures of formations: the pitch, the sample triangulation and the 11 positions for one ball.

matplotlib is the optional ``plot`` extra: it is imported inside the functions only, and a missing
install raises ``PlotUnavailable`` with the pip command. Figures are built with ``matplotlib.figure``
(no pyplot, no global state), +y points down as on a monitor (the y axis is inverted).
Artists carry ``gid`` labels ("players", "samples", "ball", "triangulation", "reference") so tests and
callers can find the plotted data in the returned Figure.
"""

from __future__ import annotations

import dataclasses
import logging
import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from formations.model import PITCH_HALF_LENGTH, PITCH_HALF_WIDTH, Formation, FormationError

log = logging.getLogger(__name__)

INSTALL_HINT = "install the plot extra: pip install delaunay-fc[plot]"
DPI = 100
#: Default picture size in pixels (width, height) of one pitch panel.
PANEL_SIZE = (1000, 700)

# Pitch geometry (metres; rcssserver defaults, see docs/protocol.md).
PENALTY_DEPTH = 16.5
PENALTY_HALF_WIDTH = 20.16
GOAL_AREA_DEPTH = 5.5
GOAL_AREA_HALF_WIDTH = 9.16
GOAL_HALF_WIDTH = 7.01
GOAL_DEPTH = 2.44
CENTRE_CIRCLE_R = 9.15
PENALTY_SPOT = 11.0
VIEW_MARGIN = 4.0


class PlotUnavailable(RuntimeError):
    """matplotlib is not installed; the message says how to install it."""


def _mpl() -> Any:
    """Import matplotlib lazily (Agg-safe: only matplotlib.figure and patches are used)."""
    try:
        import matplotlib
        import matplotlib.collections
        import matplotlib.figure
        import matplotlib.patches
    except ImportError:
        raise PlotUnavailable(INSTALL_HINT) from None
    return matplotlib


def draw_pitch(ax: Any, *, grass: str = "#3f8f3f", line: str = "white") -> None:
    """Draw the pitch on ``ax``: lines, penalty and goal areas, centre circle and spot, goals."""
    mpl = _mpl()
    patches = mpl.patches
    hl, hw = PITCH_HALF_LENGTH, PITCH_HALF_WIDTH
    ax.set_facecolor(grass)
    kw = {"fill": False, "edgecolor": line, "linewidth": 1.2, "zorder": 1}
    ax.add_patch(patches.Rectangle((-hl, -hw), 2 * hl, 2 * hw, **kw))
    ax.plot([0, 0], [-hw, hw], color=line, linewidth=1.2, zorder=1)
    ax.add_patch(patches.Circle((0, 0), CENTRE_CIRCLE_R, **kw))
    ax.plot([0], [0], "o", color=line, markersize=2, zorder=1)
    for sign in (-1, 1):
        x_line = sign * hl
        ax.add_patch(
            patches.Rectangle(
                (x_line - sign * PENALTY_DEPTH if sign > 0 else x_line, -PENALTY_HALF_WIDTH),
                PENALTY_DEPTH, 2 * PENALTY_HALF_WIDTH, **kw,
            )
        )
        ax.add_patch(
            patches.Rectangle(
                (x_line - GOAL_AREA_DEPTH if sign > 0 else x_line, -GOAL_AREA_HALF_WIDTH),
                GOAL_AREA_DEPTH, 2 * GOAL_AREA_HALF_WIDTH, **kw,
            )
        )
        ax.add_patch(
            patches.Rectangle(
                (x_line if sign > 0 else x_line - GOAL_DEPTH, -GOAL_HALF_WIDTH),
                GOAL_DEPTH, 2 * GOAL_HALF_WIDTH,
                fill=True, facecolor="#dddddd", edgecolor=line, linewidth=1.2, zorder=1,
            )
        )
        ax.plot([sign * (hl - PENALTY_SPOT)], [0], "o", color=line, markersize=2, zorder=1)
    ax.set_xlim(-hl - VIEW_MARGIN, hl + VIEW_MARGIN)
    ax.set_ylim(hw + VIEW_MARGIN, -hw - VIEW_MARGIN)  # +y down, as on the monitor
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def _ball_xy(ball: Any) -> tuple[float, float]:
    try:
        x, y = (float(v) for v in ball)
    except (TypeError, ValueError):
        raise FormationError(f"ball must be two numbers (x, y), got {ball!r}") from None
    if not (np.isfinite(x) and np.isfinite(y)):
        raise FormationError(f"ball position ({x}, {y}) is not finite")
    return x, y


def sample_triangles(formation: Formation) -> np.ndarray:
    """The Delaunay triangles (M, 3) of the formation's sample balls; empty if there are none."""
    if formation.n_samples < 3:
        return np.zeros((0, 3), dtype=int)
    pos = formation.positioner() if formation.method == "delaunay" else None
    if pos is None or not hasattr(pos, "triangles"):
        from formations.delaunay import DelaunayPositioner

        pos = DelaunayPositioner(formation.balls, formation.players)
    return np.asarray(pos.triangles, dtype=int).reshape(-1, 3)


def draw_formation(
    ax: Any, formation: Formation, ball: Any, *, reference: np.ndarray | None = None, title: str | None = None
) -> np.ndarray:
    """Draw pitch, triangulation, samples, ball and the 11 positions on ``ax``; returns the positions."""
    mpl = _mpl()
    bx, by = _ball_xy(ball)
    draw_pitch(ax)
    positions = np.asarray(formation.positions((bx, by)), dtype=float).reshape(-1, 2)
    balls = np.asarray(formation.balls, dtype=float).reshape(-1, 2)
    if balls.shape[0]:
        tris = sample_triangles(formation)
        if tris.size:
            edges = {tuple(sorted((int(t[i]), int(t[(i + 1) % 3])))) for t in tris for i in range(3)}
            segs = [balls[[a, b]] for a, b in sorted(edges)]
            ax.add_collection(
                mpl.collections.LineCollection(
                    segs, colors="#ffffff", linewidths=0.5, alpha=0.45, zorder=2, gid="triangulation"
                )
            )
            if formation.method == "delaunay":
                t = formation.positioner().locate((bx, by))
                if t is not None and int(t) >= 0:
                    ax.add_patch(
                        mpl.patches.Polygon(
                            balls[tris[int(t)]], closed=True, facecolor="#ffff66", alpha=0.35,
                            edgecolor="none", zorder=2, gid="ball-triangle",
                        )
                    )
        ax.scatter(balls[:, 0], balls[:, 1], s=6, c="#e8e8e8", zorder=3, gid="samples")
    if reference is not None:
        ref = np.asarray(reference, dtype=float).reshape(-1, 2)
        ax.scatter(ref[:, 0], ref[:, 1], s=260, facecolors="none", edgecolors="#ffd21f", linewidths=1.6,
                   zorder=4, gid="reference")
        ax.add_collection(
            mpl.collections.LineCollection(
                [np.stack([r, p]) for r, p in zip(ref, positions, strict=False)],
                colors="#ffd21f", linewidths=1.2, zorder=4, gid="reference-moves",
            )
        )
    ax.scatter(positions[:, 0], positions[:, 1], s=140, c="#1f4fbf", edgecolors="white", linewidths=1.0,
               zorder=5, gid="players")
    for j, (x, y) in enumerate(positions):
        ax.text(x, y, str(j + 1), color="white", fontsize=7, ha="center", va="center", zorder=6,
                fontweight="bold", gid=f"unum-{j + 1}")
    ax.scatter([bx], [by], s=60, c="white", edgecolors="black", linewidths=1.0, zorder=7, gid="ball")
    if title is None:
        title = f"{formation.name} ({formation.method}), ball ({bx:g}, {by:g})"
    ax.set_title(title, fontsize=10)
    return positions


def _figure(size: tuple[int, int]) -> Any:
    mpl = _mpl()
    w, h = size
    if w <= 0 or h <= 0:
        raise ValueError(f"picture size must be positive pixels, got {size}")
    return mpl.figure.Figure(figsize=(w / DPI, h / DPI), dpi=DPI)


def _save(fig: Any, path: str | os.PathLike[str] | None) -> None:
    if path is not None:
        fig.savefig(os.fspath(path), dpi=DPI, format="png", facecolor="white")
        log.info("wrote %s", path)


def plot_formation(
    formation: Formation,
    ball: Any,
    path: str | os.PathLike[str] | None = None,
    *,
    size: tuple[int, int] = PANEL_SIZE,
) -> Any:
    """Picture of ``formation`` for ``ball`` as a PNG of ``size`` pixels at ``path``; returns the Figure."""
    fig = _figure(size)
    ax = fig.add_axes((0.01, 0.01, 0.98, 0.93))
    draw_formation(ax, formation, ball)
    _save(fig, path)
    return fig


def with_method(formation: Formation, method: str, **options: Any) -> Formation:
    """A copy of ``formation`` using ``method`` (e.g. "ngnet") on the same samples."""
    copy = dataclasses.replace(formation, method=method, options=dict(options))
    copy.invalidate()
    return copy


def _title(formation: Formation) -> str:
    title = f"{formation.name}: {formation.method}"
    pos = formation.positioner()
    err = getattr(pos, "training_error", None)
    if err is not None:
        title += f" (training RMS {float(err):.2f} m)"
    return title


def plot_compare(
    formations_or_methods: Sequence[Formation | str],
    ball: Any,
    path: str | os.PathLike[str] | None = None,
    *,
    size: tuple[int, int] | None = None,
) -> Any:
    """Side-by-side pictures of several methods for one ball; strings are methods on the first formation.

    E.g. ``plot_compare([normal, "ngnet"], (10, -5), "cmp.png")`` trains NGnet on ``normal``'s samples.
    Panels after the first show the first panel's positions as hollow rings joined to their own.
    """
    items = list(formations_or_methods)
    if not items or not isinstance(items[0], Formation):
        raise FormationError("plot_compare needs a Formation first (strings name methods on its samples)")
    base: Formation = items[0]
    forms = [it if isinstance(it, Formation) else with_method(base, str(it)) for it in items]
    bxy = _ball_xy(ball)
    n = len(forms)
    size = size or (PANEL_SIZE[0] * n, PANEL_SIZE[1])
    fig = _figure(size)
    reference = None
    for k, f in enumerate(forms):
        ax = fig.add_axes((k / n + 0.005, 0.01, 1 / n - 0.01, 0.93))
        pos = draw_formation(ax, f, bxy, reference=reference)
        ax.set_title(_title(f), fontsize=10)  # after the first query: NGnet trains lazily
        if reference is None:
            reference = pos
    _save(fig, path)
    return fig


def plot_player_map(
    formation: Formation,
    unum: int,
    path: str | os.PathLike[str] | None = None,
    *,
    ball: Any = None,
    size: tuple[int, int] | None = None,
    fold_tolerance: float = 0.01,
) -> Any:
    """Two panels for one player: the ball triangulation and its image at the player's positions.

    Triangles where the player's map folds (its triangle is reversed, see ``formations.check``) are
    red in both panels, so overlapping red triangles on the right show where the map folds over.
    """
    mpl = _mpl()
    if not 1 <= int(unum) <= len(formation.roles):
        raise FormationError(f"uniform number {unum} is not 1..{len(formation.roles)}")
    j = int(unum) - 1
    balls = np.asarray(formation.balls, dtype=float).reshape(-1, 2)
    tris = sample_triangles(formation)
    if not tris.size:
        raise FormationError(f"{formation.name}: a player map needs at least 3 samples that form triangles")
    mine = np.asarray(formation.players, dtype=float)[:, j, :]
    a, b, c = (balls[tris[:, k]] for k in range(3))
    pa, pb, pc = (mine[tris[:, k]] for k in range(3))
    cross_b = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    cross_p = (pb - pa)[:, 0] * (pc - pa)[:, 1] - (pb - pa)[:, 1] * (pc - pa)[:, 0]
    folded = cross_p / np.where(cross_b == 0, np.inf, cross_b) < -fold_tolerance
    size = size or (PANEL_SIZE[0] * 2, PANEL_SIZE[1])
    fig = _figure(size)
    role = formation.roles[j]
    for k, (pts, label) in enumerate(((balls, "ball samples"), (mine, f"player {unum} ({role.name})"))):
        ax = fig.add_axes((k / 2 + 0.005, 0.01, 0.49, 0.93))
        draw_pitch(ax)
        polys = pts[tris]
        ax.add_collection(
            mpl.collections.PolyCollection(
                polys[~folded], facecolors="#ffffff", edgecolors="#ffffff", linewidths=0.5, alpha=0.25,
                zorder=2, gid="unfolded",
            )
        )
        ax.add_collection(
            mpl.collections.PolyCollection(
                polys[folded], facecolors="#e0302a", edgecolors="#7a0000", linewidths=0.6, alpha=0.6,
                zorder=3, gid="folded",
            )
        )
        ax.scatter(pts[:, 0], pts[:, 1], s=6, c="#e8e8e8", zorder=4, gid="vertices")
        if ball is not None:
            bxy = _ball_xy(ball)
            where = bxy if k == 0 else tuple(np.asarray(formation.positions(bxy))[j])
            ax.scatter([where[0]], [where[1]], s=60, c="white" if k == 0 else "#1f4fbf",
                       edgecolors="black", linewidths=1.0, zorder=7, gid="ball" if k == 0 else "player")
        ax.set_title(f"{formation.name}: {label}; {int(folded.sum())} of {len(tris)} triangles folded",
                     fontsize=10)
    _save(fig, path)
    return fig
