"""Delaunay positioner against independent oracles: the paper's Gouraud construction, scipy's own
barycentric transform, brute-force hull projection, and property tests (hypothesis)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull, Delaunay

from formations.delaunay import DUPLICATE_TOLERANCE, DelaunayPositioner
from formations.model import FormationError

NORMAL = "reference/formations/helios-base/formations-dt/normal-formation.conf"


def read_librcsc_json(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Independent reader of librcsc's JSON sample format: (N, 2) balls, (N, 11, 2) players."""
    data = json.loads(path.read_text())["data"]
    balls = np.array([[s["ball"]["x"], s["ball"]["y"]] for s in data], dtype=float)
    players = np.array([[[s[str(u)]["x"], s[str(u)]["y"]] for u in range(1, 12)] for s in data], dtype=float)
    return balls, players


@pytest.fixture(scope="module")
def normal(shared_dir: Path) -> tuple[np.ndarray, np.ndarray, DelaunayPositioner]:
    balls, players = read_librcsc_json(shared_dir / NORMAL)
    return balls, players, DelaunayPositioner(balls, players)


def gouraud(pa, pb, pc, va, vb, vc, ball):
    """The paper's two-step construction: I = (line Pa->ball) x (edge PbPc); interpolate on PbPc by
    |PbI| / |PbPc|, then on Pa-I by |PaB| / |PaI|."""
    pa, pb, pc, ball = (np.asarray(v, dtype=float) for v in (pa, pb, pc, ball))
    d1 = ball - pa
    d2 = pc - pb
    # Solve pa + s * d1 = pb + m * d2 for (s, m).
    mat = np.array([[d1[0], -d2[0]], [d1[1], -d2[1]]])
    s, _m = np.linalg.solve(mat, pb - pa)
    inter = pa + s * d1
    ratio_bc = math.dist(pb, inter) / math.dist(pb, pc)
    v_i = vb + ratio_bc * (vc - vb)
    ratio_ai = math.dist(pa, ball) / math.dist(pa, inter)
    return va + ratio_ai * (v_i - va)


def random_triangle(rng: np.random.Generator) -> np.ndarray:
    while True:
        pts = rng.uniform(-50, 50, size=(3, 2))
        a, b, c = pts
        area = abs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])) / 2
        if area > 20 and min(math.dist(a, b), math.dist(b, c), math.dist(a, c)) > 3:
            return pts


def test_equals_paper_gouraud_construction_on_random_triangles() -> None:
    rng = np.random.default_rng(7)
    for _ in range(200):
        tri = random_triangle(rng)
        vals = rng.uniform(-50, 50, size=(3, 11, 2))
        pos = DelaunayPositioner(tri, vals)
        for _ in range(5):
            w = rng.dirichlet([1, 1, 1])
            ball = w @ tri
            want = gouraud(tri[0], tri[1], tri[2], vals[0], vals[1], vals[2], ball)
            # Any vertex may play Pa: the construction must not depend on the choice.
            want2 = gouraud(tri[1], tri[2], tri[0], vals[1], vals[2], vals[0], ball)
            np.testing.assert_allclose(want, want2, atol=1e-9)
            np.testing.assert_allclose(pos.positions(tuple(ball)), want, rtol=0, atol=1e-9)
            np.testing.assert_allclose(pos.positions(ball[None])[0], want, rtol=0, atol=1e-9)


def test_matches_scipy_barycentric_on_reference_file(normal) -> None:
    balls, players, pos = normal
    tri = Delaunay(balls)
    rng = np.random.default_rng(1)
    q = rng.uniform([-54, -35.5], [54, 35.5], size=(3000, 2))
    s = tri.find_simplex(q)
    assert (s >= 0).all()
    t = tri.transform[s]
    b2 = np.einsum("nij,nj->ni", t[:, :2], q - t[:, 2])
    w = np.c_[b2, 1 - b2.sum(axis=1)]
    want = np.einsum("nk,nkpc->npc", w, players[tri.simplices[s]])
    np.testing.assert_allclose(pos.positions(q), want, rtol=0, atol=1e-9)
    single = np.array([pos.positions((float(x), float(y))) for x, y in q[:500]])
    np.testing.assert_allclose(single, want[:500], rtol=0, atol=1e-9)


def test_exact_at_every_reference_sample(normal) -> None:
    balls, players, pos = normal
    np.testing.assert_allclose(pos.positions(balls), players, rtol=0, atol=1e-9)
    for b, p in zip(balls, players, strict=True):
        np.testing.assert_allclose(pos.positions(list(b)), p, rtol=0, atol=1e-9)


def nearest_on_polygon(poly: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Brute force: nearest point to p on the closed polygon ``poly`` (vertices in order)."""
    best, best_d = None, math.inf
    for k in range(len(poly)):
        a, b = poly[k], poly[(k + 1) % len(poly)]
        d = b - a
        s = min(max(float((p - a) @ d / (d @ d)), 0.0), 1.0)
        q = a + s * d
        if math.dist(p, q) < best_d:
            best, best_d = q, math.dist(p, q)
    return best


def test_outside_hull_projects_to_nearest_boundary_point(normal) -> None:
    balls, players, pos = normal
    hull = ConvexHull(balls)
    poly = balls[hull.vertices]
    rng = np.random.default_rng(3)
    q = np.concatenate([rng.uniform([-80, -60], [80, 60], size=(400, 2)), [[100, 0], [0, -200], [1e4, 1e4]]])
    outside = [p for p in q if pos.locate(p) == -1]
    assert len(outside) > 100
    proj = np.array([nearest_on_polygon(poly, p) for p in outside])
    # Nudge the projected point a hair inward so the oracle evaluates strictly inside the hull.
    centre = balls.mean(axis=0)
    inner = proj + (centre - proj) * 1e-12
    tri = Delaunay(balls)
    s = tri.find_simplex(inner)
    t = tri.transform[s]
    b2 = np.einsum("nij,nj->ni", t[:, :2], inner - t[:, 2])
    w = np.c_[b2, 1 - b2.sum(axis=1)]
    want = np.einsum("nk,nkpc->npc", w, players[tri.simplices[s]])
    got_batch = pos.positions(np.array(outside))
    got_single = np.array([pos.positions(tuple(p)) for p in outside])
    np.testing.assert_allclose(got_batch, want, rtol=0, atol=1e-7)
    np.testing.assert_allclose(got_single, want, rtol=0, atol=1e-7)


def edge_crossings(pos: DelaunayPositioner, rng: np.random.Generator, eps: float):
    """Pairs of points eps on either side of every triangle edge (interior and hull), at random spots."""
    pts = pos.balls
    pairs = []
    for tri in pos.triangles:
        for k in range(3):
            a, b = pts[tri[k]], pts[tri[(k + 1) % 3]]
            d = b - a
            n = np.array([-d[1], d[0]]) / math.hypot(*d)
            for s in rng.uniform(0.02, 0.98, size=3):
                m = a + s * d
                pairs.append((m + eps * n, m - eps * n))
    return np.array(pairs)


def test_continuous_across_every_edge_and_the_hull(normal) -> None:
    _balls, _players, pos = normal
    rng = np.random.default_rng(5)
    eps = 1e-7
    pairs = edge_crossings(pos, rng, eps)
    left, right = pos.positions(pairs[:, 0]), pos.positions(pairs[:, 1])
    jump = np.abs(left - right).max()
    assert jump < 1e-4, jump
    # The same through the single-query path.
    for p, q in pairs[::7]:
        assert np.abs(pos.positions(tuple(p)) - pos.positions(tuple(q))).max() < 1e-4
    # Crossing the hull boundary specifically: some pairs have one point outside.
    n_out = sum(1 for p, q in pairs if (pos.locate(p) == -1) != (pos.locate(q) == -1))
    assert n_out > 10


def test_locate_inside_and_outside(normal) -> None:
    balls, _players, pos = normal
    rng = np.random.default_rng(11)
    q = rng.uniform([-70, -50], [70, 50], size=(2000, 2))
    hull = Delaunay(balls)
    inside = hull.find_simplex(q) >= 0
    for p, ins in zip(q, inside, strict=True):
        t = pos.locate(p)
        assert (t >= 0) == ins
        if t >= 0:
            a, b, c = balls[pos.triangles[t]]
            lam = np.linalg.solve(np.array([[a[0], b[0], c[0]], [a[1], b[1], c[1]], [1, 1, 1]]), [*p, 1])
            assert lam.min() > -1e-9
    # The triangles are a Delaunay triangulation of the samples (same triangles as scipy's).
    mine = {tuple(sorted(t)) for t in pos.triangles.tolist()}
    theirs = {tuple(sorted(t)) for t in hull.simplices.tolist()}
    assert mine == theirs


def test_fresh_output_arrays(normal) -> None:
    balls, players, pos = normal
    a = pos.positions((1.0, 2.0))
    before = a.copy()
    a[:] = 1e9
    np.testing.assert_array_equal(pos.positions((1.0, 2.0)), before)
    b = pos.positions(balls[:3])
    b[:] = 1e9
    np.testing.assert_allclose(pos.positions(balls[:3]), players[:3], atol=1e-9)
    c = pos.positions(balls[0])
    c[:] = 0
    np.testing.assert_allclose(pos.positions(balls[0]), players[0], atol=1e-9)


def test_input_forms_and_player_at(normal) -> None:
    _balls, _players, pos = normal
    p = (12.3, -4.5)
    want = pos.positions(p)
    assert want.shape == (11, 2)
    np.testing.assert_array_equal(pos.positions(list(p)), want)
    np.testing.assert_array_equal(pos.positions(np.array(p)), want)
    f32 = np.float32(12.3)
    np.testing.assert_array_equal(pos.positions((f32, -4.5)), pos.positions((float(f32), -4.5)))
    assert pos.positions([p, p]).shape == (2, 11, 2)
    assert pos.positions(np.zeros((0, 2))).shape == (0, 11, 2)
    for unum in range(1, 12):
        x, y = pos.player_at(unum, *p)
        assert abs(x - want[unum - 1, 0]) < 1e-12 and abs(y - want[unum - 1, 1]) < 1e-12
    x, y = pos.player_at(4, 90.0, 70.0)
    np.testing.assert_allclose((x, y), pos.positions((90.0, 70.0))[3], atol=1e-12)


@pytest.mark.parametrize("bad", [(math.nan, 0.0), (0.0, math.inf), [[0.0, math.nan]]])
def test_non_finite_ball_is_an_error(normal, bad) -> None:
    _, _, pos = normal
    with pytest.raises(FormationError, match="not finite"):
        pos.positions(bad)


def test_bad_query_shape_is_an_error(normal) -> None:
    _, _, pos = normal
    with pytest.raises(FormationError, match="shape"):
        pos.positions(np.zeros((3, 3)))


# ------------------------------------------------------------------------------- degenerate sets
def test_single_sample_is_constant() -> None:
    vals = np.arange(22.0).reshape(1, 11, 2)
    pos = DelaunayPositioner([[3.0, 4.0]], vals)
    for ball in [(3, 4), (-50, 20), (1e5, -1e5)]:
        np.testing.assert_array_equal(pos.positions(ball), vals[0])
    np.testing.assert_array_equal(pos.positions(np.zeros((4, 2))), np.repeat(vals, 4, axis=0))
    assert pos.locate((3, 4)) == -1 and pos.triangles.shape == (0, 3)


def test_two_samples_interpolate_along_segment_clamped() -> None:
    rng = np.random.default_rng(2)
    a, b = np.array([-10.0, 5.0]), np.array([20.0, -7.0])
    va, vb = rng.uniform(-30, 30, (2, 11, 2))
    pos = DelaunayPositioner([b, a], [vb, va])
    d = b - a
    for _ in range(50):
        p = rng.uniform(-60, 60, 2)
        s = min(max(float((p - a) @ d / (d @ d)), 0.0), 1.0)
        want = va + s * (vb - va)
        np.testing.assert_allclose(pos.positions(tuple(p)), want, atol=1e-9)
        np.testing.assert_allclose(pos.positions(p[None])[0], want, atol=1e-9)


def test_collinear_samples_piecewise_linear() -> None:
    ts = np.array([0.0, 3.0, 4.0, 10.0, 11.5])
    a, u = np.array([-5.0, -5.0]), np.array([0.6, 0.8])
    balls = a + ts[:, None] * u
    rng = np.random.default_rng(4)
    vals = rng.uniform(-30, 30, (5, 11, 2))
    perm = np.array([3, 0, 4, 1, 2])
    pos = DelaunayPositioner(balls[perm], vals[perm])
    normal = np.array([-0.8, 0.6])
    for t in [-4.0, 0.0, 1.5, 3.0, 3.7, 9.0, 11.5, 20.0]:
        off = 7.0 * normal  # moving off the line perpendicular changes nothing
        want = np.array([np.interp(t, ts, vals[:, j, c]) for j in range(11) for c in range(2)]).reshape(11, 2)
        p = a + t * u + off
        np.testing.assert_allclose(pos.positions(tuple(p)), want, atol=1e-9)
        np.testing.assert_allclose(pos.positions(p[None])[0], want, atol=1e-9)


@pytest.mark.parametrize("gap", [0.0, 0.004, DUPLICATE_TOLERANCE * 0.99])
def test_duplicate_ball_positions_name_both_samples(gap: float) -> None:
    balls = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [10.0, 10.0 + gap], [10.0, 10.0]])
    vals = np.zeros((5, 11, 2))
    with pytest.raises(FormationError, match=r"samples 3 and 4"):
        DelaunayPositioner(balls, vals)


def test_samples_just_beyond_tolerance_are_fine() -> None:
    gap = 2 * DUPLICATE_TOLERANCE
    balls = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [10.0, 10.0 + gap], [10.0, 10.0]])
    vals = np.random.default_rng(0).uniform(-1, 1, (5, 11, 2))
    pos = DelaunayPositioner(balls, vals)
    np.testing.assert_allclose(pos.positions(balls), vals, atol=1e-9)


@pytest.mark.parametrize(
    ("balls", "players", "match"),
    [
        (np.zeros((0, 2)), np.zeros((0, 11, 2)), "no samples"),
        (np.zeros((3, 3)), np.zeros((3, 11, 2)), "shape"),
        (np.zeros((3, 2)), np.zeros((2, 11, 2)), "shape"),
        ([[0, 0], [1, math.nan], [0, 1]], np.zeros((3, 11, 2)), "not finite"),
    ],
)
def test_bad_sample_arrays(balls, players, match) -> None:
    with pytest.raises(FormationError, match=match):
        DelaunayPositioner(balls, players)


# --------------------------------------------------------------------------------- property tests
coord = st.integers(-100, 100).map(lambda v: v * 0.5)  # a 0.5 m lattice: many co-circular sets


@st.composite
def sample_sets(draw, min_size=4, max_size=25):
    pts = draw(st.lists(st.tuples(coord, coord), min_size=min_size, max_size=max_size, unique=True))
    balls = np.array(pts, dtype=float)
    centred = balls - balls.mean(axis=0)
    assume(np.linalg.svd(centred, compute_uv=False)[1] > 1.0)  # clearly two-dimensional
    seed = draw(st.integers(0, 2**32 - 1))
    vals = np.random.default_rng(seed).uniform(-50, 50, (len(balls), 11, 2))
    return balls, vals


SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(sample_sets())
def test_property_exact_at_samples(data) -> None:
    balls, vals = data
    pos = DelaunayPositioner(balls, vals)
    np.testing.assert_allclose(pos.positions(balls), vals, rtol=0, atol=1e-9)
    for b, v in zip(balls, vals, strict=True):
        np.testing.assert_allclose(pos.positions(tuple(b)), v, rtol=0, atol=1e-9)


@SETTINGS
@given(sample_sets(), st.randoms(use_true_random=False))
def test_property_independent_of_sample_order(data, rnd) -> None:
    balls, vals = data
    perm = list(range(len(balls)))
    rnd.shuffle(perm)
    a = DelaunayPositioner(balls, vals)
    b = DelaunayPositioner(balls[perm], vals[perm])
    q = np.random.default_rng(rnd.randrange(2**32)).uniform(-70, 70, (300, 2))
    np.testing.assert_array_equal(a.positions(q), b.positions(q))
    for p in q[:50]:
        np.testing.assert_array_equal(a.positions(tuple(p)), b.positions(tuple(p)))


@SETTINGS
@given(sample_sets(), st.tuples(coord, coord), st.integers(0, 2**32 - 1))
def test_property_locality_of_adding_a_sample(data, new, seed) -> None:
    balls, vals = data
    new = np.array(new, dtype=float)
    assume(np.min(np.hypot(*(balls - new).T)) > 0.1)
    rng = np.random.default_rng(seed)
    old = DelaunayPositioner(balls, vals)
    new_vals = rng.uniform(-50, 50, (1, 11, 2))
    more = DelaunayPositioner(np.vstack([balls, new]), np.concatenate([vals, new_vals]))
    key = lambda tri: frozenset(map(tuple, tri.tolist()))  # noqa: E731 - a triangle as its vertex set
    after = {key(balls_of) for balls_of in more.balls[more.triangles]}
    kept = [t for t in old.triangles if key(old.balls[t]) in after]
    assume(kept)
    pts = []
    for t in kept:
        w = rng.dirichlet([2, 2, 2], size=4)
        w = 0.05 + 0.85 * w  # strictly inside, away from the edges
        w /= w.sum(axis=1, keepdims=True)
        pts.append(w @ old.balls[t])
    q = np.concatenate(pts)
    np.testing.assert_array_equal(old.positions(q), more.positions(q))
    for p in q[:40]:
        np.testing.assert_array_equal(old.positions(tuple(p)), more.positions(tuple(p)))


@SETTINGS
@given(sample_sets(), st.integers(0, 2**32 - 1))
def test_property_batch_equals_single_everywhere(data, seed) -> None:
    balls, vals = data
    pos = DelaunayPositioner(balls, vals)
    q = np.random.default_rng(seed).uniform(-120, 120, (200, 2))
    single = np.array([pos.positions(tuple(p)) for p in q])
    np.testing.assert_allclose(pos.positions(q), single, rtol=0, atol=1e-9)


@pytest.mark.parametrize(("off", "mode"), [(1e-8, "line"), (1e-3, "triangles")])
def test_collinearity_tolerance(off: float, mode: str) -> None:
    balls = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0], [5.0, off]])
    vals = np.random.default_rng(6).uniform(-5, 5, (4, 11, 2))
    pos = DelaunayPositioner(balls, vals)
    assert pos.mode == mode
    np.testing.assert_allclose(pos.positions(balls), vals, atol=1e-9)
