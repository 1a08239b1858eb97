"""Marking: a defender takes a point goal-side of the most dangerous opponent near him."""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

OUR_GOAL = (-52.5, 0.0)


def danger(ox: float, oy: float, ball_x: float, ball_y: float) -> float:
    """Higher = more dangerous opponent: close to our goal and to the ball."""
    dg = math.hypot(ox - OUR_GOAL[0], oy - OUR_GOAL[1])
    db = math.hypot(ox - ball_x, oy - ball_y)
    return 1.0 / (1.0 + dg / 15.0) + 0.5 / (1.0 + db / 10.0)


def mark_point(ox: float, oy: float, dist: float = 1.5) -> tuple[float, float]:
    """Point `dist` metres from the opponent on the segment opponent -> centre of our goal (the goal itself if
    nearer)."""
    dx, dy = OUR_GOAL[0] - ox, OUR_GOAL[1] - oy
    d = math.hypot(dx, dy)
    if d <= dist or d < 1e-9:
        return OUR_GOAL
    k = dist / d
    return (ox + dx * k, oy + dy * k)


def mark_target(mx: float, my: float, opponents: Iterable[Sequence[float]], ball_x: float, ball_y: float,
                taken: Iterable[int] = (), radius: float = 15.0, dist: float = 1.5,
                ) -> tuple[float, float, int] | None:
    """(x, y, unum) for a marker at (mx, my): goal-side of the most dangerous opponent within `radius` of him
    (near-ties go to the nearer one), skipping unums in `taken` (already marked by teammates).

    Opponents are (unum, x, y, ...) tuples or PlayerInfo. None when no opponent is within `radius`.
    """
    skip = set(taken)
    best: tuple[float, float, float, int] | None = None
    for o in opponents:
        unum, ox, oy = _unpack(o)
        if unum in skip and unum != 0:
            continue
        d = math.hypot(ox - mx, oy - my)
        if d > radius:
            continue
        score = danger(ox, oy, ball_x, ball_y) - 0.01 * d
        if best is None or score > best[0]:
            best = (score, ox, oy, unum)
    if best is None:
        return None
    tx, ty = mark_point(best[1], best[2], dist)
    return (tx, ty, best[3])


def _unpack(o: object) -> tuple[int, float, float]:
    if hasattr(o, "x"):
        return int(o.unum), float(o.x), float(o.y)  # type: ignore[attr-defined]
    t = o  # type: ignore[assignment]
    return int(t[0]), float(t[1]), float(t[2])  # type: ignore[index]
