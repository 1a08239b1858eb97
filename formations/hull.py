"""Convex-hull geometry for the Delaunay positioner: hull edges and nearest points on them.

A ball outside the sample hull is projected onto the nearest point of the hull boundary; since
projection onto a convex set is continuous, so is the interpolated output.
"""

from __future__ import annotations

import numpy as np


def hull_edges(
    simplices: np.ndarray, neighbors: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Boundary edges -> ((H, 2) vertex pairs, (H,) owning triangle ids, (H,) opposite vertex ids).

    Edge k of triangle t (opposite vertex k) is on the hull when ``neighbors[t, k] == -1``.
    """
    tri_ids, k = np.nonzero(neighbors < 0)
    others = np.array([[1, 2], [2, 0], [0, 1]])[k]  # the two vertices that are not vertex k
    pairs = np.take_along_axis(simplices[tri_ids], others, axis=1)
    return pairs, tri_ids, simplices[tri_ids, k]


def nearest_on_segments(
    points: np.ndarray, starts: np.ndarray, deltas: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For (N, 2) points and H segments (start, start + delta): nearest segment id, point, distance².

    Vectorised over the points, a loop over the (few) segments; returns ((N,) segment index,
    (N, 2) nearest points, (N,) squared distances). Ties go to the lower segment index.
    """
    x, y = points[:, 0], points[:, 1]
    n = len(points)
    best = np.full(n, np.inf)
    seg = np.zeros(n, dtype=np.intp)
    qx, qy = x.copy(), y.copy()
    for h in range(len(starts)):
        ax, ay = float(starts[h, 0]), float(starts[h, 1])
        dx, dy = float(deltas[h, 0]), float(deltas[h, 1])
        s = ((x - ax) * dx + (y - ay) * dy) * (1.0 / (dx * dx + dy * dy))
        np.clip(s, 0.0, 1.0, out=s)
        px = ax + s * dx
        py = ay + s * dy
        d = (x - px) ** 2 + (y - py) ** 2
        better = d < best
        best = np.where(better, d, best)
        seg[better] = h
        qx = np.where(better, px, qx)
        qy = np.where(better, py, qy)
    return seg, np.stack([qx, qy], axis=1), best


def segment_distances(points: np.ndarray, starts: np.ndarray, deltas: np.ndarray) -> np.ndarray:
    """(N, H) distances from N points to H segments (start, start + delta)."""
    len2 = np.einsum("ij,ij->i", deltas, deltas)
    rel = points[:, None, :] - starts[None, :, :]
    s = np.clip(np.einsum("nhj,hj->nh", rel, deltas) / len2, 0.0, 1.0)
    q = starts[None, :, :] + s[:, :, None] * deltas[None, :, :]
    return np.sqrt(np.sum((points[:, None, :] - q) ** 2, axis=2))


def triangles_overlap_boxes(
    tri_xy: np.ndarray, centers: np.ndarray, half: tuple[float, float], slack: float = 1e-9
) -> np.ndarray:
    """Separating-axis test: does triangle (3, 2) overlap each axis-aligned box? -> (K,) bool.

    Boxes are given by (K, 2) centres and common half sizes; ``slack`` grows them slightly so the
    test is conservative (a box touching a triangle counts as overlapping).
    """
    hx, hy = half[0] + slack, half[1] + slack
    ok = (centers[:, 0] + hx >= tri_xy[:, 0].min()) & (centers[:, 0] - hx <= tri_xy[:, 0].max())
    ok &= (centers[:, 1] + hy >= tri_xy[:, 1].min()) & (centers[:, 1] - hy <= tri_xy[:, 1].max())
    for k in range(3):
        e = tri_xy[(k + 1) % 3] - tri_xy[k]
        n = np.array([-e[1], e[0]])
        proj = tri_xy @ n
        lo, hi = proj.min(), proj.max()
        c = centers @ n
        r = hx * abs(n[0]) + hy * abs(n[1])
        ok &= (c + r >= lo) & (c - r <= hi)
    return ok


def inward_halfplanes(
    starts: np.ndarray, deltas: np.ndarray, inner_points: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Unit inward normals (H, 2) and offsets (H,) of hull edges: inside iff normals @ p >= offsets.

    ``inner_points`` (H, 2) holds, per edge, a point strictly on the inner side (the owning
    triangle's third vertex), which fixes the orientation.
    """
    n = np.stack([-deltas[:, 1], deltas[:, 0]], axis=1)
    n /= np.hypot(n[:, 0], n[:, 1])[:, None]
    off = np.einsum("ij,ij->i", n, starts)
    flip = np.einsum("ij,ij->i", n, inner_points) < off
    n[flip] *= -1.0
    off[flip] *= -1.0
    return n, off


def inside_convex(
    points: np.ndarray, normals: np.ndarray, offsets: np.ndarray, tol: float = 0.0
) -> np.ndarray:
    """(N,) bool: points inside (or within ``tol`` outside) the convex polygon given by half-planes."""
    return (points @ normals.T >= offsets[None, :] - tol).all(axis=1)
