"""Delaunay-triangulation positioner (Akiyama & Noda 2007): barycentric interpolation of samples.

The sample ball positions are triangulated (scipy.spatial.Delaunay); inside a triangle the 11
positions are the barycentric blend of the triangle's three samples, which equals the paper's
two-step Gouraud construction. A ball outside the convex hull is projected onto the nearest hull
boundary point first, so the output is continuous everywhere.

Speed: each triangle's interpolation is precomputed as an affine map ``A_t @ (x, y, 1)`` of shape
(2 * n_players, 3); the triangle is found through a uniform grid over the hull's bounding box whose
cells hold either the one triangle covering them or a short candidate list (plus candidate hull
edges for cells reaching outside the hull). A single query uses only float arithmetic and one
``numpy.dot``; the batch path is vectorised.

Degenerate sample sets: one sample gives a constant; two samples or collinear ones interpolate along
the line (clamped at the ends); ball positions closer than ``DUPLICATE_TOLERANCE`` are rejected.
"""

from __future__ import annotations

import logging
import math
from bisect import bisect_right
from typing import Any

import numpy as np
from scipy.spatial import Delaunay, QhullError, cKDTree

from formations.hull import (
    hull_edges,
    inside_convex,
    inward_halfplanes,
    nearest_on_segments,
    segment_distances,
    triangles_overlap_boxes,
)
from formations.model import FormationError

log = logging.getLogger(__name__)

#: Two sample ball positions closer than this (metres) are an error: the interpolation would be
#: ill-conditioned (huge gradients) and the file almost certainly has a copy-paste mistake.
DUPLICATE_TOLERANCE = 0.01
#: Samples whose perpendicular spread about their best-fit line is below this (metres) are collinear.
COLLINEAR_TOLERANCE = 1e-6
#: Slack on barycentric coordinates when testing whether a point lies in a triangle.
INSIDE_EPS = 1e-12
#: The grid extends this far (metres) beyond the hull's bounding box; farther balls scan all edges.
GRID_MARGIN = 12.0
#: Target number of grid cells per triangle (finer = more cells covered by a single triangle).
CELLS_PER_TRIANGLE = 100.0
MAX_CELLS = 400_000
BATCH_CHUNK = 8192


def _as_samples(balls: Any, players: Any) -> tuple[np.ndarray, np.ndarray]:
    """Validate and copy the sample arrays -> ((N, 2) balls, (N, P, 2) players)."""
    b = np.array(balls, dtype=float)
    p = np.array(players, dtype=float)
    if b.ndim != 2 or b.shape[1] != 2:
        raise FormationError(f"sample balls must have shape (N, 2), got {b.shape}")
    if p.ndim != 3 or p.shape[0] != b.shape[0] or p.shape[2] != 2:
        raise FormationError(f"sample players must have shape ({b.shape[0]}, n_players, 2), got {p.shape}")
    if b.shape[0] == 0:
        raise FormationError("no samples: a Delaunay formation needs at least one sample")
    bad = np.nonzero(~np.isfinite(b).all(axis=1))[0]
    if bad.size:
        raise FormationError(f"ball position {b[bad[0]].tolist()} is not finite", sample=int(bad[0]))
    bad = np.nonzero(~np.isfinite(p).all(axis=(1, 2)))[0]
    if bad.size:
        raise FormationError("player positions are not finite", sample=int(bad[0]))
    return b, p


def check_duplicates(balls: np.ndarray, tol: float = DUPLICATE_TOLERANCE) -> None:
    """Raise FormationError naming both sample indices if two ball positions are closer than ``tol``."""
    if balls.shape[0] < 2:
        return
    pairs = cKDTree(balls).query_pairs(tol, output_type="ndarray")
    if pairs.size:
        i, j = sorted(int(v) for v in pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))][0])
        d = float(np.hypot(*(balls[i] - balls[j])))
        raise FormationError(
            f"samples {i} and {j} have (nearly) the same ball position "
            f"({balls[i][0]:g}, {balls[i][1]:g}) / ({balls[j][0]:g}, {balls[j][1]:g}), "
            f"{d:.3g} m apart (< {tol} m)",
            sample=i,
        )


class DelaunayPositioner:
    """Barycentric interpolation over the Delaunay triangulation of the sample ball positions.

    ``positions(ball)``: (x, y) -> fresh (P, 2) array; (N, 2) array -> fresh (N, P, 2) array.
    ``triangles``: (M, 3) sample indices per triangle; ``locate(ball)``: triangle index or -1.
    """

    def __init__(self, balls: Any, players: Any) -> None:
        b, p = _as_samples(balls, players)
        check_duplicates(b)
        self.balls = b
        self.players = p
        self.n_players = p.shape[1]
        self._shape = (self.n_players, 2)
        # Sort samples by (x, y) so the triangulation (and every float operation) does not depend on
        # the order the samples were given in.
        order = np.lexsort((b[:, 1], b[:, 0]))
        self._order = order
        self._pts = b[order]
        self._vals = p[order].reshape(len(order), -1)
        self.mode = "triangles"
        self.triangles = np.zeros((0, 3), dtype=np.intp)
        if b.shape[0] == 1:
            self.mode = "constant"
            self._const = self._vals[0].copy()
        elif self._collinear():
            self.mode = "line"
            self._build_line()
        else:
            self._build_triangles()

    # ----------------------------------------------------------------------------------- building
    def _collinear(self) -> bool:
        """True when all samples lie within COLLINEAR_TOLERANCE of one line."""
        centred = self._pts - self._pts.mean(axis=0)
        _, _, vt = np.linalg.svd(centred)
        return bool(np.abs(centred @ vt[1]).max() < COLLINEAR_TOLERANCE)

    def _build_line(self) -> None:
        """Piecewise-linear interpolation along the samples' line, clamped at the end samples."""
        pts = self._pts
        origin = pts.mean(axis=0)
        _, _, vt = np.linalg.svd(pts - origin)
        u = vt[0]
        t = (pts - origin) @ u
        order = np.argsort(t, kind="stable")
        self._line_origin = (float(origin[0]), float(origin[1]))
        self._line_dir = (float(u[0]), float(u[1]))
        self._line_t = t[order]
        self._line_tl = self._line_t.tolist()
        vals = self._vals[order]
        slope = (vals[1:] - vals[:-1]) / (self._line_t[1:] - self._line_t[:-1])[:, None]
        self._line_slope = slope
        self._line_base = vals[:-1] - slope * self._line_t[:-1, None]  # value = base + slope * t
        self._line_vals = vals

    def _build_triangles(self) -> None:
        """Triangulate, precompute per-triangle affine maps, hull edges and the lookup grid."""
        pts = self._pts
        try:
            tri = Delaunay(pts)
        except QhullError as exc:  # pragma: no cover - collinear sets are caught before
            raise FormationError(f"cannot triangulate the sample ball positions: {exc}") from exc
        if len(tri.coplanar):
            k = int(self._order[tri.coplanar[0, 0]])
            raise FormationError("sample ball position left out of the triangulation", sample=k)
        # Canonical vertex order within a triangle (sorted sample index = (x, y) order), so the float
        # operations below depend only on the triangle's vertices; neighbours follow the same order.
        perm = np.argsort(tri.simplices, axis=1)
        simp = np.take_along_axis(tri.simplices, perm, axis=1)
        neighbors = np.take_along_axis(tri.neighbors, perm, axis=1)
        self._tri = tri
        self._simp = simp
        self.triangles = self._order[simp]
        a, b, c = pts[simp[:, 0]], pts[simp[:, 1]], pts[simp[:, 2]]
        xa, ya = a[:, 0], a[:, 1]
        bx, by = b[:, 0] - xa, b[:, 1] - ya
        cx, cy = c[:, 0] - xa, c[:, 1] - ya
        det = bx * cy - cx * by
        scale = np.maximum(np.hypot(bx, by), np.hypot(cx, cy)) ** 2
        flat = np.nonzero(np.abs(det) < 1e-12 * scale)[0]
        if flat.size:
            ids = sorted(int(v) for v in self.triangles[flat[0]])
            raise FormationError(f"samples {ids} form a degenerate (flat) triangle")
        # Barycentric coordinates as affine functions: l_b = kb . (x, y, 1), l_c = kc . (x, y, 1).
        kbx, kby = cy / det, -cx / det
        kcx, kcy = -by / det, bx / det
        kb0 = -(xa * kbx + ya * kby)
        kc0 = -(xa * kcx + ya * kcy)
        self._bary = np.stack([kbx, kby, kb0, kcx, kcy, kc0], axis=1)  # (M, 6)
        self._bary_l = [tuple(r) for r in self._bary.tolist()]
        va, vb, vc = self._vals[simp[:, 0]], self._vals[simp[:, 1]], self._vals[simp[:, 2]]
        db, dc = vb - va, vc - va
        ax = kbx[:, None] * db + kcx[:, None] * dc
        ay = kby[:, None] * db + kcy[:, None] * dc
        a0 = va + kb0[:, None] * db + kc0[:, None] * dc
        self._A = np.ascontiguousarray(np.stack([ax, ay, a0], axis=2))  # (M, 2P, 3)
        self._Ax, self._Ay, self._A0 = (np.ascontiguousarray(m) for m in (ax, ay, a0))
        self._A_l = list(self._A)
        self._A_py = [tuple(r) for r in self._A.reshape(len(self._A), -1).tolist()]  # for player_at
        # Hull edges: start point, delta, owning triangle.
        pairs, owners, opposite = hull_edges(simp, neighbors)
        self._edge_start = pts[pairs[:, 0]]
        self._edge_delta = pts[pairs[:, 1]] - pts[pairs[:, 0]]
        self._edge_tri = owners
        len2 = np.einsum("ij,ij->i", self._edge_delta, self._edge_delta)
        self._edges_l = [
            (float(s[0]), float(s[1]), float(d[0]), float(d[1]), float(1.0 / l2), int(t))
            for s, d, l2, t in zip(self._edge_start, self._edge_delta, len2, owners, strict=True)
        ]
        self._all_edges = tuple(range(len(self._edges_l)))
        self._hull_n, self._hull_off = inward_halfplanes(self._edge_start, self._edge_delta, pts[opposite])
        self._build_grid()

    def _build_grid(self) -> None:
        """Uniform grid over the hull bbox (+ margin): cell -> triangle id, or (triangles, edges)."""
        pts = self._pts
        lo = pts.min(axis=0) - GRID_MARGIN
        hi = pts.max(axis=0) + GRID_MARGIN
        m = len(self._simp)
        size = hi - lo
        inner = size - 2 * GRID_MARGIN
        cell = math.sqrt(max(inner[0] * inner[1], 1e-12) / (CELLS_PER_TRIANGLE * m))
        cell = max(cell, math.sqrt(size[0] * size[1] / MAX_CELLS), 1e-6)
        nx, ny = math.ceil(size[0] / cell), math.ceil(size[1] / cell)
        wx, wy = size[0] / nx, size[1] / ny
        self._gx0, self._gy0 = float(lo[0]), float(lo[1])
        self._gix, self._giy = 1.0 / wx, 1.0 / wy
        self._nx, self._ny = nx, ny
        ii, jj = np.meshgrid(np.arange(nx), np.arange(ny))  # cell id = j * nx + i
        centers = np.stack([lo[0] + (ii.ravel() + 0.5) * wx, lo[1] + (jj.ravel() + 0.5) * wy], axis=1)
        ncell = nx * ny
        # (cell, triangle) pairs for every triangle overlapping a cell (separating-axis test).
        tri_xy = pts[self._simp]  # (M, 3, 2)
        half = (wx / 2, wy / 2)
        pair_c, pair_t = [], []
        for t in range(m):
            txy = tri_xy[t]
            i0 = max(int((txy[:, 0].min() - lo[0]) / wx) - 1, 0)
            i1 = min(int((txy[:, 0].max() - lo[0]) / wx) + 1, nx - 1)
            j0 = max(int((txy[:, 1].min() - lo[1]) / wy) - 1, 0)
            j1 = min(int((txy[:, 1].max() - lo[1]) / wy) + 1, ny - 1)
            ids = (np.arange(j0, j1 + 1)[:, None] * nx + np.arange(i0, i1 + 1)[None, :]).ravel()
            ids = ids[triangles_overlap_boxes(txy, centers[ids], half)]
            pair_c.append(ids)
            pair_t.append(np.full(ids.size, t, dtype=np.intp))
        pc, pt = np.concatenate(pair_c), np.concatenate(pair_t)
        order = np.lexsort((pt, pc))
        pc, pt = pc[order], pt[order]
        count = np.bincount(pc, minlength=ncell)
        first = np.concatenate([[0], np.cumsum(count)[:-1]])
        # A cell lies inside the hull when its four corners do (the hull is convex).
        gx = lo[0] + np.arange(nx + 1) * wx
        gy = lo[1] + np.arange(ny + 1) * wy
        vx, vy = np.meshgrid(gx, gy)
        # (scipy's find_simplex is very slow for points outside the hull; use the hull half-planes.)
        gv = np.stack([vx.ravel(), vy.ravel()], axis=1)
        vin = inside_convex(gv, self._hull_n, self._hull_off, tol=-1e-9).reshape(ny + 1, nx + 1)
        in_hull = (vin[:-1, :-1] & vin[1:, :-1] & vin[:-1, 1:] & vin[1:, 1:]).ravel()
        direct = np.where(in_hull & (count == 1), pt[np.minimum(first, len(pt) - 1)], -1)
        kmax = int(count.max()) if ncell else 1
        padded = np.full((ncell, max(kmax, 1)), -1, dtype=np.intp)
        rank = np.arange(len(pc)) - first[pc]
        padded[pc, rank] = pt
        padded[direct >= 0] = -1
        padded[direct >= 0, 0] = direct[direct >= 0]
        # Candidate hull edges for cells reaching outside the hull: edge e can be the nearest for some
        # point of the cell only if d(centre, e) <= min_e' d(centre, e') + 2 * half-diagonal.
        r = math.hypot(*half)
        need = np.nonzero(~in_hull)[0]
        edge_cand: dict[int, tuple[int, ...]] = {}
        seen: dict[bytes, tuple[int, ...]] = {}
        for k0 in range(0, len(need), 4096):
            sel = need[k0 : k0 + 4096]
            d = segment_distances(centers[sel], self._edge_start, self._edge_delta)
            ok = d <= d.min(axis=1, keepdims=True) + 2 * r + 1e-9
            for cid, row in zip(sel.tolist(), ok, strict=True):
                key = row.tobytes()
                got = seen.get(key)
                if got is None:
                    got = seen[key] = tuple(np.nonzero(row)[0].tolist())
                edge_cand[cid] = got
        cells: list[Any] = direct.tolist()
        starts, counts = first.tolist(), count.tolist()
        ptl = pt.tolist()
        for cid in np.nonzero(direct < 0)[0].tolist():
            s = starts[cid]
            cells[cid] = (tuple(ptl[s : s + counts[cid]]), edge_cand.get(cid, ()))
        self._cells = cells
        self._cell_direct = direct
        self._cell_cand = padded
        n_direct = int((direct >= 0).sum())
        log.debug("delaunay grid %dx%d (%.2f m), %d/%d cells direct", nx, ny, cell, n_direct, ncell)

    # ------------------------------------------------------------------------------------ queries
    def positions(self, ball: Any) -> np.ndarray:
        """Targets for a ball (x, y) -> (P, 2); for an (N, 2) array of balls -> (N, P, 2). Fresh arrays."""
        if isinstance(ball, np.ndarray) and ball.ndim != 1:
            return self.positions_batch(ball)
        try:
            x, y = ball
            x = float(x)
            y = float(y)
        except (TypeError, ValueError):
            return self.positions_batch(np.asarray(ball, dtype=float))
        return self.position_at(x, y)

    def position_at(self, x: float, y: float) -> np.ndarray:
        """Targets for a ball at float coordinates (x, y) -> fresh (P, 2) array (the hot path)."""
        if not (x - x == 0.0 and y - y == 0.0):
            raise FormationError(f"ball position ({x}, {y}) is not finite")
        if self.mode == "triangles":
            t, qx, qy = self._find(x, y)
            return self._A_l[t].dot((qx, qy, 1.0)).reshape(self._shape)
        if self.mode == "line":
            return self._line_at(x, y).reshape(self._shape)
        return self._const.reshape(self._shape).copy()

    def player_at(self, unum: int, x: float, y: float) -> tuple[float, float]:
        """Target of one player (uniform number ``unum``, 1-based) for a ball at (x, y), as floats."""
        if self.mode != "triangles":
            px, py = self.position_at(x, y)[unum - 1]
            return float(px), float(py)
        if not (x - x == 0.0 and y - y == 0.0):
            raise FormationError(f"ball position ({x}, {y}) is not finite")
        t, qx, qy = self._find(x, y)
        k = 6 * (unum - 1)
        ax, ay, a0, bx, by, b0 = self._A_py[t][k : k + 6]
        return ax * qx + ay * qy + a0, bx * qx + by * qy + b0

    def locate(self, ball: Any) -> int:
        """Index into ``triangles`` of the triangle containing ``ball``, or -1 outside the hull."""
        x, y = float(ball[0]), float(ball[1])
        if self.mode != "triangles":
            return -1
        t, qx, qy = self._find(x, y)
        return t if (qx == x and qy == y) else -1

    def _find(self, x: float, y: float) -> tuple[int, float, float]:
        """Triangle id and the (projected) point at which to evaluate it, in pure float arithmetic."""
        fx = (x - self._gx0) * self._gix
        fy = (y - self._gy0) * self._giy
        if 0.0 <= fx < self._nx and 0.0 <= fy < self._ny:
            cell = self._cells[int(fy) * self._nx + int(fx)]
            if cell.__class__ is int:
                return cell, x, y
            tris, edges = cell
        else:
            tris, edges = (), ()
        bary = self._bary_l
        for t in tris:
            kbx, kby, kb0, kcx, kcy, kc0 = bary[t]
            lb = kbx * x + kby * y + kb0
            if lb < -INSIDE_EPS:
                continue
            lc = kcx * x + kcy * y + kc0
            if lc < -INSIDE_EPS or lb + lc > 1.0 + INSIDE_EPS:
                continue
            return t, x, y
        # Outside the hull: nearest point on the boundary.
        best = math.inf
        bt, bx, by = -1, x, y
        el = self._edges_l
        for e in edges or self._all_edges:
            ax, ay, dx, dy, il2, t = el[e]
            s = ((x - ax) * dx + (y - ay) * dy) * il2
            if s < 0.0:
                s = 0.0
            elif s > 1.0:
                s = 1.0
            qx = ax + s * dx
            qy = ay + s * dy
            d = (x - qx) * (x - qx) + (y - qy) * (y - qy)
            if d < best:
                best, bt, bx, by = d, t, qx, qy
        return bt, bx, by

    def _line_at(self, x: float, y: float) -> np.ndarray:
        """Collinear samples: interpolate along the line at the ball's (clamped) projection."""
        ox, oy = self._line_origin
        ux, uy = self._line_dir
        t = (x - ox) * ux + (y - oy) * uy
        ts = self._line_tl
        if t <= ts[0]:
            return self._line_vals[0].copy()
        if t >= ts[-1]:
            return self._line_vals[-1].copy()
        k = min(bisect_right(ts, t) - 1, len(ts) - 2)
        return self._line_base[k] + self._line_slope[k] * t

    # -------------------------------------------------------------------------------------- batch
    def positions_batch(self, balls: Any) -> np.ndarray:
        """Vectorised targets for an (N, 2) array of ball positions -> fresh (N, P, 2) array."""
        q = np.asarray(balls, dtype=float)
        if q.ndim != 2 or q.shape[1] != 2:
            raise FormationError(f"ball positions must be (x, y) or an (N, 2) array, got shape {q.shape}")
        if not np.isfinite(q).all():
            k = int(np.nonzero(~np.isfinite(q).all(axis=1))[0][0])
            raise FormationError(f"ball position {q[k].tolist()} (row {k}) is not finite")
        n = q.shape[0]
        out = np.empty((n, self._vals.shape[1]))
        for k0 in range(0, n, BATCH_CHUNK):
            self._batch_chunk(q[k0 : k0 + BATCH_CHUNK], out[k0 : k0 + BATCH_CHUNK])
        return out.reshape(n, self.n_players, 2)

    def _batch_chunk(self, q: np.ndarray, out: np.ndarray) -> None:
        """(n, 2) balls -> (n, 2P) values written into ``out``."""
        x, y = q[:, 0], q[:, 1]
        if self.mode == "constant":
            out[:] = self._const
        elif self.mode == "line":
            ox, oy = self._line_origin
            ux, uy = self._line_dir
            t = np.clip((x - ox) * ux + (y - oy) * uy, self._line_t[0], self._line_t[-1])
            k = np.clip(np.searchsorted(self._line_t, t, side="right") - 1, 0, len(self._line_t) - 2)
            np.multiply(self._line_slope[k], t[:, None], out=out)
            out += self._line_base[k]
        else:
            t, x, y = self.locate_batch(q, _project=True)
            np.multiply(self._Ax.take(t, axis=0), x[:, None], out=out)
            out += self._Ay.take(t, axis=0) * y[:, None]
            out += self._A0.take(t, axis=0)

    def locate_batch(self, balls: Any, _project: bool = False) -> Any:
        """Triangle index per ball of an (N, 2) array, -1 outside the hull (vectorised ``locate``)."""
        q = np.asarray(balls, dtype=float)
        x, y = q[:, 0].copy(), q[:, 1].copy()
        n = len(q)
        if self.mode != "triangles":
            return np.full(n, -1, dtype=np.intp)
        fx = (x - self._gx0) * self._gix
        fy = (y - self._gy0) * self._giy
        ingrid = (fx >= 0) & (fx < self._nx) & (fy >= 0) & (fy < self._ny)
        cid = np.where(ingrid, fy.astype(np.intp) * self._nx + fx.astype(np.intp), 0)
        t = np.where(ingrid, self._cell_direct[cid], -1)
        todo = np.nonzero((t < 0) & ingrid)[0]
        cand = self._cell_cand
        for k in range(cand.shape[1]):
            if not todo.size:
                break
            ck = cand[cid[todo], k]
            has = ck >= 0
            todo, ck = todo[has], ck[has]
            bk = self._bary[ck]
            tx, ty = x[todo], y[todo]
            lb = bk[:, 0] * tx + bk[:, 1] * ty + bk[:, 2]
            lc = bk[:, 3] * tx + bk[:, 4] * ty + bk[:, 5]
            inside = (lb >= -INSIDE_EPS) & (lc >= -INSIDE_EPS) & (lb + lc <= 1.0 + INSIDE_EPS)
            t[todo[inside]] = ck[inside]
            todo = todo[~inside]
        out_idx = np.nonzero(t < 0)[0]
        if not _project:
            return t
        if out_idx.size:
            e, qq, _ = nearest_on_segments(q[out_idx], self._edge_start, self._edge_delta)
            t[out_idx] = self._edge_tri[e]
            x[out_idx], y[out_idx] = qq[:, 0], qq[:, 1]
        return t, x, y
