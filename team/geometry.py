"""Scalar 2-D geometry in the server's convention (+y down, angles in degrees, positive = clockwise).

Plain floats and tuples only: these run in the per-cycle hot path.
"""

from __future__ import annotations

import math

DEG = math.pi / 180.0
RAD = 180.0 / math.pi


def normalize_angle(a: float) -> float:
    """Angle in degrees mapped into (-180, 180]."""
    if -180.0 < a <= 180.0:
        return a
    a = math.fmod(a, 360.0)
    if a > 180.0:
        a -= 360.0
    elif a <= -180.0:
        a += 360.0
    return a


def angle_diff(a: float, b: float) -> float:
    """Signed smallest difference a - b in degrees, in (-180, 180]."""
    return normalize_angle(a - b)


def polar(r: float, deg: float) -> tuple[float, float]:
    """Vector of length r in direction deg."""
    t = deg * DEG
    return (r * math.cos(t), r * math.sin(t))


def direction(dx: float, dy: float) -> float:
    """Direction of (dx, dy) in degrees, atan2(dy, dx); 0 for the null vector."""
    return math.atan2(dy, dx) * RAD


def distance(ax: float, ay: float, bx: float, by: float) -> float:
    """Euclidean distance between two points."""
    return math.hypot(bx - ax, by - ay)


def rotate(x: float, y: float, deg: float) -> tuple[float, float]:
    """Vector (x, y) rotated by deg."""
    t = deg * DEG
    c, s = math.cos(t), math.sin(t)
    return (x * c - y * s, x * s + y * c)


def to_local(px: float, py: float, ox: float, oy: float, facing: float) -> tuple[float, float]:
    """Point p in the frame of an observer at o facing `facing` (x forward, y to the right)."""
    return rotate(px - ox, py - oy, -facing)


def clamp(v: float, lo: float, hi: float) -> float:
    """v limited to [lo, hi]."""
    return lo if v < lo else hi if v > hi else v


def rint(v: float) -> float:
    """Round half to even, like C rint (Python's round does the same)."""
    return float(round(v))


def quantize(v: float, step: float) -> float:
    """The server's Q(v, s) = rint(v / s) * s."""
    return round(v / step) * step
