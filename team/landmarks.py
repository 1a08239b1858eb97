"""The 55 landmarks (53 flags + 2 goals) and 4 lines of the pitch, and the own-frame/absolute conversions.

Absolute coordinates follow the protocol doc §2.2 (+x towards the right goal, +y down). The world model works
in OUR frame (we attack +x): for side "r" everything absolute is negated once, here.
"""

from __future__ import annotations

from functools import cache

PITCH_HALF_LENGTH = 52.5
PITCH_HALF_WIDTH = 34.0
GOAL_HALF_WIDTH = 7.01
PENALTY_X = 36.0
PENALTY_HALF_WIDTH = 20.16
FLAG_OFFSET = 5.0


def _build_absolute() -> dict[str, tuple[float, float]]:
    """Landmark name (as in see, without brackets) -> absolute (x, y)."""
    hl, hw = PITCH_HALF_LENGTH, PITCH_HALF_WIDTH
    ox, oy = hl + FLAG_OFFSET, hw + FLAG_OFFSET
    t: dict[str, tuple[float, float]] = {
        "f c": (0.0, 0.0),
        "f c t": (0.0, -hw),
        "f c b": (0.0, hw),
        "f l t": (-hl, -hw),
        "f l b": (-hl, hw),
        "f r t": (hl, -hw),
        "f r b": (hl, hw),
        "g l": (-hl, 0.0),
        "g r": (hl, 0.0),
        "f g l t": (-hl, -GOAL_HALF_WIDTH),
        "f g l b": (-hl, GOAL_HALF_WIDTH),
        "f g r t": (hl, -GOAL_HALF_WIDTH),
        "f g r b": (hl, GOAL_HALF_WIDTH),
        "f p l t": (-PENALTY_X, -PENALTY_HALF_WIDTH),
        "f p l c": (-PENALTY_X, 0.0),
        "f p l b": (-PENALTY_X, PENALTY_HALF_WIDTH),
        "f p r t": (PENALTY_X, -PENALTY_HALF_WIDTH),
        "f p r c": (PENALTY_X, 0.0),
        "f p r b": (PENALTY_X, PENALTY_HALF_WIDTH),
        "f t 0": (0.0, -oy),
        "f b 0": (0.0, oy),
        "f l 0": (-ox, 0.0),
        "f r 0": (ox, 0.0),
    }
    for n in (10, 20, 30, 40, 50):
        t[f"f t l {n}"] = (-float(n), -oy)
        t[f"f t r {n}"] = (float(n), -oy)
        t[f"f b l {n}"] = (-float(n), oy)
        t[f"f b r {n}"] = (float(n), oy)
    for n in (10, 20, 30):
        t[f"f l t {n}"] = (-ox, -float(n))
        t[f"f l b {n}"] = (-ox, float(n))
        t[f"f r t {n}"] = (ox, -float(n))
        t[f"f r b {n}"] = (ox, float(n))
    return t


LANDMARKS_ABS: dict[str, tuple[float, float]] = _build_absolute()
"""All 55 landmarks in absolute coordinates."""

LINES_ABS: dict[str, tuple[float, float]] = {
    "l l": (180.0, -PITCH_HALF_LENGTH),
    "l r": (0.0, PITCH_HALF_LENGTH),
    "l t": (-90.0, -PITCH_HALF_WIDTH),
    "l b": (90.0, PITCH_HALF_WIDTH),
}
"""Line name -> (outward normal in degrees, coordinate of the line along that normal's axis), absolute."""


def _check_side(side: str) -> None:
    if side not in ("l", "r"):
        raise ValueError(f"side must be 'l' or 'r', got {side!r}")


@cache
def landmarks_for_side(side: str) -> dict[str, tuple[float, float]]:
    """Landmark table in the own frame of a player on `side` (negated once for "r"); cached, do not mutate."""
    _check_side(side)
    if side == "l":
        return dict(LANDMARKS_ABS)
    return {k: (-x if x else 0.0, -y if y else 0.0) for k, (x, y) in LANDMARKS_ABS.items()}


@cache
def line_normals_for_side(side: str) -> dict[str, float]:
    """Line name -> outward normal (deg) in the own frame of `side` (rotated by 180 for "r")."""
    _check_side(side)
    if side == "l":
        return {k: n for k, (n, _) in LINES_ABS.items()}
    return {k: (n - 180.0 if n > 0 else n + 180.0) for k, (n, _) in LINES_ABS.items()}


def to_absolute(x: float, y: float, side: str) -> tuple[float, float]:
    """Own-frame point -> absolute field coordinates (identity for "l", negation for "r")."""
    return (x, y) if side == "l" else (-x, -y)


def from_absolute(x: float, y: float, side: str) -> tuple[float, float]:
    """Absolute field point -> own frame (the mapping is its own inverse)."""
    return (x, y) if side == "l" else (-x, -y)


def angle_to_absolute(deg: float, side: str) -> float:
    """Own-frame direction -> absolute direction in (-180, 180] (adds 180 for "r")."""
    if side == "l":
        return deg
    a = deg + 180.0
    return a - 360.0 if a > 180.0 else a


def angle_from_absolute(deg: float, side: str) -> float:
    """Absolute direction -> own frame (same rotation as angle_to_absolute)."""
    return angle_to_absolute(deg, side)
