"""Consistency checker for formation sample sets: finds training data that is likely wrong.

The paper (Akiyama & Noda 2007) names "a method to help us find the inconsistent training data" as
future work. ``check(formation)`` reports near-duplicate samples, samples that disagree with what the
other samples predict (leave-one-out), triangles where a player's interpolated map folds over, players
standing on top of each other, positions off the pitch and broken mirror symmetry.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from formations.model import N_PLAYERS, PITCH_HALF_LENGTH, PITCH_HALF_WIDTH, Formation, FormationError

log = logging.getLogger(__name__)

LEVELS = ("error", "warning", "info")
KINDS = (
    "triangulation",
    "duplicate",
    "loo_outlier",
    "fold",
    "fold_area",
    "degenerate",
    "close_players",
    "off_pitch",
    "asymmetry",
    "skipped",
)


def _t(default: float, help: str) -> Any:
    return field(default=default, metadata={"help": help})


@dataclass(frozen=True)
class Thresholds:
    """Checker thresholds in metres (ratios where noted); every field is a keyword of ``check``."""

    duplicate_distance: float = _t(0.5, "two sample balls closer than this (m) are near-duplicates")
    loo_warning: float = _t(5.0, "leave-one-out prediction this far (m) from a given position: warning")
    loo_error: float = _t(10.0, "leave-one-out prediction this far (m) off: error")
    fold_tolerance: float = _t(0.01, "player/ball signed-area ratio below minus this: the map folds")
    degenerate_ratio: float = _t(1e-3, "|area ratio| below this (player not still): the map collapses")
    player_distance: float = _t(1.0, "two players closer than this (m) at one sample")
    pitch_margin: float = _t(1.0, "player positions more than this (m) outside the lines")
    symmetry_tolerance: float = _t(0.5, "mirror partner's position off by more than this (m)")

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if not isinstance(value, int | float) or not np.isfinite(value) or value < 0:
                raise ValueError(f"threshold {f.name} must be a finite number >= 0, got {value!r}")
        if self.loo_error < self.loo_warning:
            raise ValueError(f"threshold loo_error ({self.loo_error}) < loo_warning ({self.loo_warning})")


@dataclass(frozen=True)
class Finding:
    """One problem: level, kind, message, the sample indices (0-based) and uniform numbers involved."""

    level: str
    kind: str
    message: str
    samples: tuple[int, ...] = ()
    players: tuple[int, ...] = ()
    value: float | None = None
    details: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-able dict (for ``--json``)."""
        return {
            "level": self.level,
            "kind": self.kind,
            "message": self.message,
            "samples": list(self.samples),
            "players": list(self.players),
            "value": self.value,
            "details": self.details,
        }


def check(formation: Formation, **thresholds: float) -> list[Finding]:
    """All findings for ``formation``: errors first, then warnings, then infos (stable within a level)."""
    try:
        th = Thresholds(**thresholds)
    except TypeError as exc:
        names = ", ".join(f.name for f in dataclasses.fields(Thresholds))
        raise ValueError(f"unknown threshold ({exc}); known: {names}") from None
    balls = np.asarray(formation.balls, dtype=float).reshape(-1, 2)
    players = np.asarray(formation.players, dtype=float).reshape(-1, N_PLAYERS, 2)
    findings: list[Finding] = []
    if balls.shape[0] == 0:
        return check_grid(formation, th)
    findings += find_duplicates(balls, th.duplicate_distance)
    findings += find_close_players(players, th.player_distance)
    findings += find_off_pitch(players, th.pitch_margin)
    triangles = _triangles(balls, players, findings)
    if triangles is not None:
        findings += find_folds(balls, players, triangles, th.fold_tolerance, th.degenerate_ratio)
    findings += find_loo_outliers(balls, players, th.loo_warning, th.loo_error)
    findings += find_asymmetry(formation, th.symmetry_tolerance)
    order = {level: i for i, level in enumerate(LEVELS)}
    return sorted(findings, key=lambda f: order[f.level])


#: Ball grid (metres) on which formations without samples (SBSP) are evaluated.
GRID_STEP = 2.5


def check_grid(formation: Formation, th: Thresholds) -> list[Finding]:
    """Formations without samples (SBSP): evaluate the positioner on a ball grid over the pitch and
    report close players and off-pitch positions, one finding per player pair / player (worst ball)."""
    xs = np.arange(-PITCH_HALF_LENGTH, PITCH_HALF_LENGTH + 1e-9, GRID_STEP)
    ys = np.arange(-PITCH_HALF_WIDTH, PITCH_HALF_WIDTH + 1e-9, GRID_STEP)
    gx, gy = np.meshgrid(xs, ys)
    grid = np.stack([gx.ravel(), gy.ravel()], axis=1)
    players = np.asarray(formation.positions(grid), dtype=float).reshape(-1, N_PLAYERS, 2)
    note = Finding(
        "info", "skipped", f"no samples (method {formation.method}): checked positions on a "
        f"{GRID_STEP:g} m grid of {len(grid)} ball positions", value=float(len(grid)),
    )
    worst: dict[tuple[str, tuple[int, ...]], tuple[Finding, int]] = {}
    raw = find_close_players(players, th.player_distance) + find_off_pitch(players, th.pitch_margin)
    for f in raw:
        key = (f.kind, f.players)
        prev, n = worst.get(key, (None, 0))
        better = prev is None or (
            (f.value or 0.0) < (prev.value or 0.0) if f.kind == "close_players"
            else (f.value or 0.0) > (prev.value or 0.0)
        )
        worst[key] = (f if better else prev, n + 1)  # type: ignore[assignment]
    out = []
    for (kind, unums), (f, n) in worst.items():
        ball = grid[f.samples[0]]
        what = f.message.split(": ", 1)[1]
        out.append(
            Finding(
                f.level, kind, f"ball ({_xy(ball)}): {what} (at {n} of {len(grid)} grid balls; worst shown)",
                players=unums, value=f.value, details={"ball": [float(ball[0]), float(ball[1])], "balls": n},
            )
        )
    order = {level: i for i, level in enumerate(LEVELS)}
    return sorted([*out, note], key=lambda f: order[f.level])


def has_errors(findings: Iterable[Finding]) -> bool:
    """True when any finding is error-level (the CLI then exits 1)."""
    return any(f.level == "error" for f in findings)


def _positioner(balls: np.ndarray, players: np.ndarray) -> Any:
    from formations.delaunay import DelaunayPositioner

    return DelaunayPositioner(balls, players)


def _triangles(balls: np.ndarray, players: np.ndarray, findings: list[Finding]) -> np.ndarray | None:
    """The triangulation the Delaunay positioner uses, or None (with an error finding) if it fails."""
    if balls.shape[0] < 3:
        findings.append(Finding("info", "skipped", f"only {balls.shape[0]} samples: no triangles to check"))
        return None
    try:
        return np.asarray(_positioner(balls, players).triangles, dtype=int).reshape(-1, 3)
    except (FormationError, ValueError, RuntimeError) as exc:
        findings.append(Finding("error", "triangulation", f"cannot triangulate the sample balls: {exc}"))
        return None


def find_duplicates(balls: np.ndarray, threshold: float) -> list[Finding]:
    """Pairs of samples whose balls are closer than ``threshold`` (one would shadow the other)."""
    diff = balls[:, None, :] - balls[None, :, :]
    dist = np.hypot(diff[..., 0], diff[..., 1])
    out = []
    for i, j in zip(*np.nonzero(np.triu(dist < threshold, k=1)), strict=True):
        d = float(dist[i, j])
        out.append(
            Finding(
                "error",
                "duplicate",
                f"samples {i} and {j}: balls ({_xy(balls[i])}) and ({_xy(balls[j])}) only {d:.3f} m apart",
                samples=(int(i), int(j)),
                value=d,
            )
        )
    return out


def find_close_players(players: np.ndarray, threshold: float) -> list[Finding]:
    """Pairs of players whose targets at one sample are closer than ``threshold``."""
    out = []
    for s in range(players.shape[0]):
        p = players[s]
        diff = p[:, None, :] - p[None, :, :]
        dist = np.hypot(diff[..., 0], diff[..., 1])
        for a, b in zip(*np.nonzero(np.triu(dist < threshold, k=1)), strict=True):
            d = float(dist[a, b])
            out.append(
                Finding(
                    "error",
                    "close_players",
                    f"sample {s}: players {a + 1} and {b + 1} only {d:.2f} m apart at ({_xy(p[a])})",
                    samples=(s,),
                    players=(int(a) + 1, int(b) + 1),
                    value=d,
                )
            )
    return out


def find_off_pitch(players: np.ndarray, margin: float) -> list[Finding]:
    """Player targets more than ``margin`` outside the touch or goal lines."""
    out = []
    over = np.maximum(
        np.abs(players[..., 0]) - PITCH_HALF_LENGTH, np.abs(players[..., 1]) - PITCH_HALF_WIDTH
    )
    for s, j in zip(*np.nonzero(over > margin), strict=True):
        out.append(
            Finding(
                "error",
                "off_pitch",
                f"sample {s}: player {j + 1} at ({_xy(players[s, j])}) is {over[s, j]:.2f} m off the pitch",
                samples=(int(s),),
                players=(int(j) + 1,),
                value=float(over[s, j]),
            )
        )
    return out


def find_folds(
    balls: np.ndarray,
    players: np.ndarray,
    triangles: np.ndarray,
    fold_tolerance: float,
    degenerate_ratio: float,
) -> list[Finding]:
    """Triangles where a player's piecewise-affine map reverses orientation (folds) or collapses.

    For a triangle of sample balls (a, b, c) and a player's positions there (pa, pb, pc), the map is
    affine with determinant area(pa, pb, pc) / area(a, b, c); a negative ratio means the player moves
    "mirrored" inside this triangle, so the whole map folds over its neighbours. A player standing still
    in all three samples is a deliberate constant map, not a collapse.
    """
    out = []
    a, b, c = balls[triangles[:, 0]], balls[triangles[:, 1]], balls[triangles[:, 2]]
    ball_area = _cross(b - a, c - a)  # (M,)
    pa, pb, pc = players[triangles[:, 0]], players[triangles[:, 1]], players[triangles[:, 2]]
    player_area = _cross(pb - pa, pc - pa)  # (M, 11)
    spread = np.maximum.reduce(
        [np.abs(pb - pa).max(axis=-1), np.abs(pc - pa).max(axis=-1), np.abs(pc - pb).max(axis=-1)]
    )
    for t in range(triangles.shape[0]):
        samples = tuple(int(i) for i in triangles[t])
        if abs(ball_area[t]) < 1e-12:
            out.append(Finding("warning", "degenerate", f"samples {samples}: ball triangle has no area",
                               samples=samples, value=0.0))
            continue
        ratio = player_area[t] / ball_area[t]
        for j in range(N_PLAYERS):
            r = float(ratio[j])
            if r < -fold_tolerance:
                out.append(
                    Finding(
                        "warning",
                        "fold",
                        f"samples {samples}: player {j + 1}'s map folds (area ratio {r:.3f} < 0)",
                        samples=samples,
                        players=(j + 1,),
                        value=r,
                    )
                )
            elif abs(r) < degenerate_ratio and spread[t, j] > 1e-6:
                out.append(
                    Finding(
                        "info",
                        "degenerate",
                        f"samples {samples}: player {j + 1}'s positions are collinear (area ratio {r:.2g})",
                        samples=samples,
                        players=(j + 1,),
                        value=r,
                    )
                )
    # Worst folds first (most negative area ratio); degenerate ones keep triangle order.
    out.sort(key=lambda f: f.value if f.kind == "fold" and f.value is not None else 0.0)
    ratio_all = player_area / np.where(ball_area == 0, np.inf, ball_area)[:, None]
    area = np.abs(ball_area) / 2
    total = float(area.sum())
    folded = ratio_all < -fold_tolerance
    for j in np.nonzero(folded.any(axis=0))[0]:
        share = float(area[folded[:, j]].sum() / total) if total else 0.0
        n = int(folded[:, j].sum())
        out.append(
            Finding(
                "info",
                "fold_area",
                f"player {j + 1}'s map folds on {n} triangles, {100 * share:.1f}% of the sampled area",
                samples=tuple(sorted({int(i) for i in triangles[folded[:, j]].ravel()})),
                players=(int(j) + 1,),
                value=share,
            )
        )
    return out


def loo_errors(balls: np.ndarray, players: np.ndarray) -> list[tuple[int, np.ndarray]]:
    """Leave-one-out errors: for each sample strictly inside the hull of the others, (index, (11,) m).

    The prediction is the barycentric (Delaunay) interpolation of the remaining samples, triangulated
    like ``DelaunayPositioner`` does (scipy Delaunay of the (x, y)-sorted balls); samples on the convex
    hull are skipped, since without them their ball lies outside the remaining triangulation.
    """
    from scipy.spatial import Delaunay, QhullError

    n = balls.shape[0]
    out: list[tuple[int, np.ndarray]] = []
    if n < 4:
        return out
    for i in range(n):
        rest = np.nonzero(np.arange(n) != i)[0]
        rest = rest[np.lexsort((balls[rest, 1], balls[rest, 0]))]
        try:
            tri = Delaunay(balls[rest])
        except QhullError:
            continue
        if not _inside(tri, balls[i]):
            continue
        # Barycentric weights of the ball in every triangle; the containing one has all >= 0.
        affine = tri.transform  # (M, 3, 2): rows 0-1 the inverse, row 2 the offset vertex
        lam = np.einsum("mij,mj->mi", affine[:, :2], balls[i] - affine[:, 2])
        weights = np.concatenate([lam, 1.0 - lam.sum(axis=1, keepdims=True)], axis=1)
        t = int(np.argmax(weights.min(axis=1)))
        predicted = np.tensordot(weights[t], players[rest[tri.simplices[t]]], axes=1)
        out.append((i, np.hypot(*(predicted - players[i]).T)))
    return out


def _inside(tri: Any, point: np.ndarray, eps: float = 1e-9) -> bool:
    """Whether ``point`` lies strictly inside the convex hull of triangulation ``tri``."""
    pts = tri.points
    hull = tri.convex_hull  # (K, 2) point indices of the hull edges
    a, b = pts[hull[:, 0]], pts[hull[:, 1]]
    centre = pts.mean(axis=0)
    side_c = _cross(b - a, centre - a)
    side_p = _cross(b - a, point - a)
    scale = np.hypot(*(b - a).T)
    return bool(np.all(side_p * np.sign(side_c) > eps * scale))


def find_loo_outliers(balls: np.ndarray, players: np.ndarray, warning: float, error: float) -> list[Finding]:
    """Samples the others disagree with: one finding per sample, players ranked by distance, worst first."""
    out = []
    errors = loo_errors(balls, players)
    for i, err in errors:
        bad = [j for j in np.argsort(-err) if err[j] > warning]
        if not bad:
            continue
        worst = float(err[bad[0]])
        level = "error" if worst > error else "warning"
        ranked = ", ".join(f"{j + 1}: {err[j]:.1f} m" for j in bad)
        out.append(
            Finding(
                level,
                "loo_outlier",
                f"sample {i} (ball {_xy(balls[i])}): the other samples predict other positions ({ranked})",
                samples=(i,),
                players=tuple(int(j) + 1 for j in bad),
                value=worst,
                details={"distances": {str(int(j) + 1): round(float(err[j]), 3) for j in bad}},
            )
        )
    out.sort(key=lambda f: -(f.value or 0.0))
    skipped = balls.shape[0] - len(errors)
    if skipped:
        out.append(
            Finding("info", "skipped", f"leave-one-out skipped {skipped} samples on the convex hull",
                    value=float(skipped))
        )
    return out


def find_asymmetry(formation: Formation, tolerance: float) -> list[Finding]:
    """Samples where a player and its mirror partner (role pair) disagree across y = 0."""
    if not any(r.pair for r in formation.roles):
        return []
    from formations.symmetry import symmetry_errors

    per_sample: dict[int, list[tuple[int, float]]] = {}
    for sample, unum, distance in symmetry_errors(formation):
        if distance > tolerance:
            per_sample.setdefault(int(sample), []).append((int(unum), float(distance)))
    out = []
    for sample, items in sorted(per_sample.items()):
        items.sort(key=lambda it: -it[1])
        ranked = ", ".join(f"{u}: {d:.2f} m" for u, d in items)
        out.append(
            Finding(
                "warning",
                "asymmetry",
                f"sample {sample}: mirror partners disagree ({ranked})",
                samples=(sample,),
                players=tuple(u for u, _ in items),
                value=items[0][1],
            )
        )
    return out


def summary(findings: Iterable[Finding]) -> dict[str, dict[str, int]]:
    """Counts by level and kind, e.g. {"error": {"loo_outlier": 2}}."""
    counts: dict[str, dict[str, int]] = {}
    for f in findings:
        counts.setdefault(f.level, {}).setdefault(f.kind, 0)
        counts[f.level][f.kind] += 1
    return counts


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def _xy(p: np.ndarray) -> str:
    return f"{p[0]:.2f}, {p[1]:.2f}"
