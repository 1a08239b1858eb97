"""PNG pictures from game logs: one cycle (pitch, numbered players, ball, formation targets) and a
player's position heat map. matplotlib is imported inside the functions (optional ``plot`` extra)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from team.replay.rcg import GameLog, LogError, ShowFrame, slot_index

HALF_LENGTH = 52.5
HALF_WIDTH = 34.0
LEFT_COLOUR = "#f2d024"
RIGHT_COLOUR = "#d43b3b"


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend (no screen); formations.plot.PlotUnavailable (naming the ``plot``
    extra) if it is missing, the one error every picture-drawing script reports in one line."""
    from formations.plot import INSTALL_HINT, PlotUnavailable

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise PlotUnavailable(INSTALL_HINT) from None
    return plt


def draw_pitch(ax: Any, grass: str = "#3a8f3a", line: str = "white") -> None:
    """Draw the pitch on a matplotlib Axes in ABSOLUTE coordinates (+y down, as on a monitor).

    Delegates to :func:`formations.plot.draw_pitch` so formation and replay pictures look the same.
    """
    from formations.plot import draw_pitch as formations_draw_pitch

    formations_draw_pitch(ax, grass=grass, line=line)


def find_frame(game: GameLog, cycle: int, stime: int = 0) -> ShowFrame:
    """The show at (cycle, stime); LogError when the log has none."""
    for f in game:
        if f.time == cycle and f.stime == stime:
            return f
        if f.time > cycle:
            break
    raise LogError(game.path, None, f"no show at cycle {cycle} (stoppage {stime})")


def picture(frame: ShowFrame, out: str | Path, targets: np.ndarray | None = None, target_side: str = "l",
            title: str | None = None) -> Path:
    """PNG of one show: both teams with numbers, the ball, and optional (11, 2) ABSOLUTE targets."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(10.5, 7.2), dpi=100)
    try:
        draw_pitch(ax)
        for side, colour in (("l", LEFT_COLOUR), ("r", RIGHT_COLOUR)):
            for unum in range(1, 12):
                i = slot_index(side, unum)
                if frame.ints[i, 1] == 0:
                    continue
                x, y, body = frame.floats[i, 0], frame.floats[i, 1], np.radians(frame.floats[i, 4])
                ax.add_patch(plt.Circle((x, y), 1.1, facecolor=colour, edgecolor="black", zorder=3))
                ax.plot([x, x + 1.8 * np.cos(body)], [y, y + 1.8 * np.sin(body)], color="black",
                        linewidth=1.0, zorder=4)
                ax.text(x, y, str(unum), ha="center", va="center", fontsize=7, zorder=5)
        if targets is not None:
            colour = LEFT_COLOUR if target_side == "l" else RIGHT_COLOUR
            ax.scatter(targets[:, 0], targets[:, 1], marker="x", s=40, color=colour, zorder=6,
                       linewidths=2, label="formation targets")
            for j in range(len(targets)):
                i = slot_index(target_side, j + 1)
                ax.plot([frame.floats[i, 0], targets[j, 0]], [frame.floats[i, 1], targets[j, 1]],
                        color=colour, linewidth=0.8, linestyle=":", zorder=2)
            ax.legend(loc="lower right", fontsize=8)
        bx, by = frame.ball[0], frame.ball[1]
        ax.add_patch(plt.Circle((bx, by), 0.7, facecolor="white", edgecolor="black", zorder=7))
        name_l, name_r = frame.team_l or "null", frame.team_r or "null"
        when = f"{frame.time}" + (f".{frame.stime}" if frame.stime else "")
        ax.set_title(title or f"{name_l} {frame.score_l} - {frame.score_r} {name_r}   "
                     f"cycle {when}   {frame.playmode}")
        fig.tight_layout()
        p = Path(out)
        fig.savefig(p)
    finally:
        plt.close(fig)
    return p


def heatmap(game: GameLog, side: str, unum: int, out: str | Path, bin_m: float = 2.5,
            modes: tuple[str, ...] = ("play_on",)) -> Path:
    """PNG heat map of where (side, unum) stood in the shows with a play mode in ``modes``."""
    plt = pyplot()
    i = slot_index(side, unum)
    xs, ys = [], []
    name = None
    for f in game:
        if f.playmode in modes and f.ints[i, 1] != 0:
            xs.append(f.floats[i, 0])
            ys.append(f.floats[i, 1])
            name = f.team_l if side == "l" else f.team_r
    if not xs:
        raise LogError(game.path, None, f"player {side} {unum} never played in {', '.join(modes)}")
    xe = np.arange(-HALF_LENGTH - 5, HALF_LENGTH + 5 + 1e-9, bin_m)
    ye = np.arange(-HALF_WIDTH - 5, HALF_WIDTH + 5 + 1e-9, bin_m)
    h, _, _ = np.histogram2d(np.array(xs), np.array(ys), bins=(xe, ye))
    fig, ax = plt.subplots(figsize=(10.5, 7.2), dpi=100)
    try:
        draw_pitch(ax)
        masked = np.ma.masked_where(h.T == 0, h.T)
        mesh = ax.pcolormesh(xe, ye, masked, cmap="inferno", alpha=0.85, zorder=0.5, shading="flat")
        fig.colorbar(mesh, ax=ax, fraction=0.03, label="shows")
        ax.set_title(f"{name or side} #{unum}: {len(xs)} shows ({', '.join(modes)}), "
                     f"mean ({np.mean(xs):.1f}, {np.mean(ys):.1f})")
        fig.tight_layout()
        p = Path(out)
        fig.savefig(p)
    finally:
        plt.close(fig)
    return p
