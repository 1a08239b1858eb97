"""Self localisation from seen landmarks (flags, goals) and lines, using the server's quantisation model.

A reported landmark distance r = Q(exp(Q(ln d, 0.01)), 0.1) pins the true distance to a known interval
(`distance_interval`); directions are rounded to 1 degree. The pose (x, y, head) is found by a weighted
Gauss-Newton fit to distances and bearings, started from a closed-form guess. Own frame throughout.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from team.geometry import DEG, RAD, normalize_angle

LANDMARK_STEP = 0.01  # quantize_step_l
MOVING_STEP = 0.1  # quantize_step (ball, players)
_DIR_SIGMA = 0.5 / math.sqrt(3.0) * DEG  # rounding to 1 degree, uniform -> std in radians
_MAX_FLAGS = 12


def distance_interval(reported: float, step: float = LANDMARK_STEP) -> tuple[float, float]:
    """Interval [lo, hi] of true distances d with Q(exp(Q(ln d, step)), 0.1) == reported (focus at self)."""
    if reported <= 0.0:
        return (0.0, math.exp(0.5 * step) * 0.05)
    lo_q = reported - 0.05
    hi_q = reported + 0.05
    # Admissible k: exp(k*step) rounds to `reported` at 0.1 resolution; small slack for float edges.
    k_lo = math.ceil(math.log(max(lo_q, 1e-10)) / step - 1e-9)
    k_hi = math.floor(math.log(hi_q) / step + 1e-9)
    if k_hi < k_lo:  # no grid value inside (cannot happen for genuine reports): nearest grid value
        k_lo = k_hi = round(math.log(reported) / step)
    return (math.exp((k_lo - 0.5) * step), math.exp((k_hi + 0.5) * step))


_ESTIMATES: dict[tuple[float, float], tuple[float, float]] = {}


def distance_estimate(reported: float, step: float = LANDMARK_STEP) -> tuple[float, float]:
    """(centre, standard deviation) of the true distance behind a reported one, uniform over its interval.

    Memoised: reports are quantised to 0.1 m, so there are only a few thousand distinct keys.
    """
    key = (reported, step)
    r = _ESTIMATES.get(key)
    if r is None:
        lo, hi = distance_interval(reported, step)
        r = (0.5 * (lo + hi), (hi - lo) * 0.28867513459481287)
        if len(_ESTIMATES) < 20000:  # unrounded (gaussian_see) reports would otherwise grow it forever
            _ESTIMATES[key] = r
    return r


class Pose(NamedTuple):
    """Localisation result: position (m), head direction (deg), position/head std estimates, flags used."""

    x: float
    y: float
    head: float
    pos_err: float
    head_err: float
    n_flags: int


def head_from_line(dist: float, dir_: float, normal: float) -> float:
    """Head direction from one seen line (doc §2.1 'Lines'): s = d+90 if d<0 else d-90; head = normal - s."""
    s = dir_ + 90.0 if dir_ < 0 else dir_ - 90.0
    return normalize_angle(normal - s)


def _head_from_pair(a: tuple[float, float, float, float], b: tuple[float, float, float, float]) -> float:
    """Head direction from two landmarks (lx, ly, dist, dir): world vector b-a vs head-frame vector b-a."""
    ax, ay = a[2] * math.cos(a[3] * DEG), a[2] * math.sin(a[3] * DEG)
    bx, by = b[2] * math.cos(b[3] * DEG), b[2] * math.sin(b[3] * DEG)
    world = math.atan2(b[1] - a[1], b[0] - a[0])
    local = math.atan2(by - ay, bx - ax)
    return normalize_angle((world - local) * RAD)


def localize(
    obs: list[tuple[float, float, float, float]],
    line_head: float | None = None,
    prior_head: float | None = None,
    iterations: int = 3,
) -> Pose | None:
    """Pose from landmark observations (lx, ly, reported_dist, dir_deg) in the own frame.

    `line_head` is a head estimate from a seen line, `prior_head` one from dead reckoning; they are used when
    fewer than two landmarks are seen (and to start the fit). Returns None when nothing can be inferred.
    """
    n = len(obs)
    if n == 0:
        return None
    if n > _MAX_FLAGS:
        obs = sorted(obs, key=lambda o: o[2])[:_MAX_FLAGS]
        n = _MAX_FLAGS
    # Distances: centre of the consistent interval, std of a uniform over it.
    ds: list[float] = []
    wd: list[float] = []
    for o in obs:
        c, s = distance_estimate(o[2])
        ds.append(c)
        wd.append(1.0 / (s * s + 1e-6))
    # Initial head.
    if n >= 2:
        i_min = min(range(n), key=lambda i: obs[i][3])
        i_max = max(range(n), key=lambda i: obs[i][3])
        if i_min == i_max or obs[i_max][3] - obs[i_min][3] < 5.0:
            i_min = min(range(n), key=lambda i: obs[i][2])
            i_max = max(range(n), key=lambda i: obs[i][2])
        if i_min != i_max:
            head = _head_from_pair(obs[i_min], obs[i_max])
        elif line_head is not None:
            head = line_head
        elif prior_head is not None:
            head = prior_head
        else:
            return None
        if line_head is not None and abs(normalize_angle(head - line_head)) < 10.0:
            head = line_head
    elif line_head is not None:
        head = line_head
    elif prior_head is not None:
        head = prior_head
    else:
        return None
    # Initial position: weighted mean of landmark minus the observed vector.
    sx = sy = sw = 0.0
    for o, d in zip(obs, ds, strict=True):
        a = (head + o[3]) * DEG
        w = 1.0 / (d * d + 1.0)
        sx += w * (o[0] - d * math.cos(a))
        sy += w * (o[1] - d * math.sin(a))
        sw += w
    x, y = sx / sw, sy / sw
    if n == 1:
        d = ds[0]
        err = math.sqrt(1.0 / wd[0]) + d * 1.0 * DEG
        return Pose(x, y, head, err, 1.0, 1)
    # Gauss-Newton on (x, y, theta[rad]) with distance and bearing residuals.
    th = head * DEG
    wb = 1.0 / (_DIR_SIGMA * _DIR_SIGMA)
    a11 = a12 = a13 = a22 = a23 = a33 = 0.0
    for _ in range(iterations):
        a11 = a12 = a13 = a22 = a23 = a33 = 0.0
        g1 = g2 = g3 = 0.0
        for o, d, w in zip(obs, ds, wd, strict=True):
            dx = o[0] - x
            dy = o[1] - y
            r2 = dx * dx + dy * dy
            if r2 < 1e-6:
                continue
            r = math.sqrt(r2)
            # distance residual (predicted - measured), Jacobian (-dx/r, -dy/r, 0)
            rd = r - d
            jx, jy = -dx / r, -dy / r
            a11 += w * jx * jx
            a12 += w * jx * jy
            a22 += w * jy * jy
            g1 += w * jx * rd
            g2 += w * jy * rd
            # bearing residual, Jacobian (dy/r2, -dx/r2, -1)
            rb = math.atan2(dy, dx) - th - o[3] * DEG
            rb = (rb + math.pi) % (2.0 * math.pi) - math.pi
            bx, by = dy / r2, -dx / r2
            a11 += wb * bx * bx
            a12 += wb * bx * by
            a13 -= wb * bx
            a22 += wb * by * by
            a23 -= wb * by
            a33 += wb
            g1 += wb * bx * rb
            g2 += wb * by * rb
            g3 -= wb * rb
        det = a11 * (a22 * a33 - a23 * a23) - a12 * (a12 * a33 - a23 * a13) + a13 * (a12 * a23 - a22 * a13)
        if abs(det) < 1e-12:
            break
        # Solve A * step = -g by Cramer's rule.
        b1, b2, b3 = -g1, -g2, -g3
        s1 = (b1 * (a22 * a33 - a23 * a23) - a12 * (b2 * a33 - a23 * b3) + a13 * (b2 * a23 - a22 * b3)) / det
        s2 = (a11 * (b2 * a33 - a23 * b3) - b1 * (a12 * a33 - a23 * a13) + a13 * (a12 * b3 - b2 * a13)) / det
        s3 = (a11 * (a22 * b3 - b2 * a23) - a12 * (a12 * b3 - b2 * a13) + b1 * (a12 * a23 - a22 * a13)) / det
        x += s1
        y += s2
        th += s3
        if s1 * s1 + s2 * s2 < 1e-6 and abs(s3) < 1e-5:
            break
    # Error estimate from the inverse normal matrix diagonal.
    det = a11 * (a22 * a33 - a23 * a23) - a12 * (a12 * a33 - a23 * a13) + a13 * (a12 * a23 - a22 * a13)
    if abs(det) > 1e-12:
        vxx = (a22 * a33 - a23 * a23) / det
        vyy = (a11 * a33 - a13 * a13) / det
        vtt = (a11 * a22 - a12 * a12) / det
        pos_err = math.sqrt(max(vxx + vyy, 0.0))
        head_err = math.sqrt(max(vtt, 0.0)) * RAD
    else:
        pos_err, head_err = 1.0, 1.0
    return Pose(x, y, normalize_angle(th * RAD), pos_err, head_err, n)
