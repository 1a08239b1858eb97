"""Mirror symmetry: mirror_samples by hand-built examples, symmetry_errors against a brute-force scan
of the real helios-base formation, and mirrored Delaunay output being mirror-consistent."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from formations.delaunay import DelaunayPositioner
from formations.model import Formation, FormationError, Role
from formations.symmetry import mirror_samples, symmetry_errors

NORMAL = "reference/formations/helios-base/formations-dt/normal-formation.conf"
# 1 centre, 2<->3, 4<->5, 6 centre, 7<->8, 9<->10, 11 centre (as in helios-base).
PAIRS = [0, 3, 2, 5, 4, 0, 8, 7, 10, 9, 0]
ROLES = tuple(Role(u, f"P{u}", pair=PAIRS[u - 1]) for u in range(1, 12))


def mirror_by_hand(players: np.ndarray) -> np.ndarray:
    out = np.empty_like(players)
    for j in range(11):
        src = j if PAIRS[j] == 0 else PAIRS[j] - 1
        out[j] = (players[src, 0], -players[src, 1])
    return out


def half_formation(rng: np.random.Generator, keep: str = "positive") -> Formation:
    ys = [0.0, 5.0, 12.0, 20.0, 33.0] if keep == "positive" else [0.0, -5.0, -12.0, -20.0, -33.0]
    balls = np.array([(x, y) for x in (-45.0, -20.0, 0.0, 25.0, 50.0) for y in ys])
    players = rng.uniform([-50, -30], [50, 30], (len(balls), 11, 2))
    return Formation("half", "delaunay", ROLES, balls, players)


@pytest.mark.parametrize("keep", ["positive", "negative"])
def test_mirror_samples_completes_the_other_half(keep: str) -> None:
    f = half_formation(np.random.default_rng(0), keep)
    m = mirror_samples(f, keep=keep)
    on_axis = np.abs(f.balls[:, 1]) < 1e-9
    assert m.n_samples == f.n_samples + int((~on_axis).sum())
    assert m.name == f.name and m.roles == f.roles and m.method == f.method
    for i in np.nonzero(~on_axis)[0]:
        mb = (f.balls[i, 0], -f.balls[i, 1])
        k = [k for k in range(m.n_samples) if tuple(m.balls[k]) == mb]
        assert len(k) == 1
        np.testing.assert_array_equal(m.players[k[0]], mirror_by_hand(f.players[i]))
    # Only the axis samples (random here, their own mirrors) can be asymmetric.
    errs = symmetry_errors(m)
    assert errs and all(m.balls[i, 1] == 0.0 for i, _, _ in errs)
    assert f.n_samples == 25  # the input is untouched


def test_mirror_drops_the_other_half_and_keeps_axis_once() -> None:
    balls = np.array([[0.0, 0.0], [10.0, 5.0], [10.0, -7.0]])
    players = np.random.default_rng(1).uniform(-30, 30, (3, 11, 2))
    m = mirror_samples(Formation("t", "delaunay", ROLES, balls, players), keep="positive")
    assert sorted(map(tuple, m.balls.tolist())) == [(0.0, 0.0), (10.0, -5.0), (10.0, 5.0)]


def test_symmetric_samples_give_mirror_consistent_delaunay_output() -> None:
    rng = np.random.default_rng(2)
    balls = np.c_[rng.uniform(-52, 52, 40), rng.uniform(0.5, 34, 40)]  # generic (no co-circular sets)
    balls = np.vstack([balls, [[-52.0, 0.0], [52.0, 0.0], [0.0, 0.0]]])
    players = rng.uniform([-50, -30], [50, 30], (len(balls), 11, 2))
    for i in range(len(balls) - 3, len(balls)):  # axis samples must be their own mirrors
        players[i] = 0.5 * (players[i] + mirror_by_hand(players[i]))
    m = mirror_samples(Formation("g", "delaunay", ROLES, balls, players))
    assert symmetry_errors(m) == []
    pos = DelaunayPositioner(m.balls, m.players)
    q = rng.uniform([-60, -40], [60, 40], (600, 2))
    a = pos.positions(q)
    b = pos.positions(q * [1, -1])
    # Mirrored pairs of samples form isosceles trapezoids across y = 0, which are co-circular: there
    # either diagonal is Delaunay, so the output is mirror-consistent only where the ball's triangle
    # and its mirror's triangle are mirror images (documented limitation). Check exactly there.
    def tri_set(t: int, sign: float) -> frozenset:
        return frozenset((x, sign * y) for x, y in m.balls[pos.triangles[t]].tolist())

    checked = 0
    for k in range(len(q)):
        t1, t2 = pos.locate(q[k]), pos.locate(q[k] * [1, -1])
        if t1 >= 0 and t2 >= 0 and tri_set(t1, 1.0) == tri_set(t2, -1.0):
            np.testing.assert_allclose(b[k], mirror_by_hand(a[k]), atol=1e-9)
            checked += 1
    assert checked > 300


def test_symmetry_errors_detect_a_moved_player() -> None:
    f = mirror_samples(half_formation(np.random.default_rng(3)))
    i = int(np.nonzero(f.balls[:, 1] > 1)[0][0])
    k = int(np.nonzero((f.balls[:, 0] == f.balls[i, 0]) & (f.balls[:, 1] == -f.balls[i, 1]))[0][0])
    f.players[i, 6] += (3.0, 4.0)  # player 7 off by 5 m; its partner 8 in the mirror sample disagrees
    errs = [e for e in symmetry_errors(f) if f.balls[e[0], 1] != 0.0]  # axis samples are random here
    assert sorted(errs) == sorted([(i, 7, pytest.approx(5.0)), (k, 8, pytest.approx(5.0))])


def brute_symmetry_errors(balls, players, pairs):
    out = []
    for i in range(len(balls)):
        for k in range(len(balls)):
            if math.dist(balls[i], (balls[k][0], -balls[k][1])) < 0.01:
                for j in range(11):
                    src = j if pairs[j] == 0 else pairs[j] - 1
                    d = math.dist(players[i][j], (players[k][src][0], -players[k][src][1]))
                    if d > 1e-6:
                        out.append((i, j + 1, d))
    return out


def test_symmetry_errors_on_helios_normal_formation(shared_dir: Path) -> None:
    data = json.loads((shared_dir / NORMAL).read_text())
    pairs = [r["pair"] for r in data["role"]]
    roles = tuple(Role(r["number"], r["name"], r["type"], r["side"], r["pair"]) for r in data["role"])
    samples = data["data"]
    balls = np.array([[s["ball"]["x"], s["ball"]["y"]] for s in samples])
    players = np.array([[[s[str(u)]["x"], s[str(u)]["y"]] for u in range(1, 12)] for s in samples])
    got = symmetry_errors(Formation("normal", "delaunay", roles, balls, players))
    want = brute_symmetry_errors(balls.tolist(), players.tolist(), pairs)
    assert len(got) == len(want) > 0
    for (i, u, d), (i2, u2, d2) in zip(sorted(got), sorted(want), strict=True):
        assert (i, u) == (i2, u2) and abs(d - d2) < 1e-9


@pytest.mark.parametrize(
    ("pairs", "match"),
    [
        ([0, 3, 0, 5, 4, 0, 8, 7, 10, 9, 0], "does not point back"),
        ([0, 2, 3, 5, 4, 0, 8, 7, 10, 9, 0], "another uniform number"),
        ([0, 12, 2, 5, 4, 0, 8, 7, 10, 9, 0], "another uniform number"),
    ],
)
def test_inconsistent_pairs_are_errors(pairs, match) -> None:
    roles = tuple(Role(u, f"P{u}", pair=pairs[u - 1]) for u in range(1, 12))
    f = Formation("bad", "delaunay", roles, np.zeros((1, 2)), np.zeros((1, 11, 2)))
    with pytest.raises(FormationError, match=match):
        symmetry_errors(f)
    with pytest.raises(FormationError, match=match):
        mirror_samples(f)


def test_bad_keep() -> None:
    with pytest.raises(FormationError, match="keep"):
        mirror_samples(half_formation(np.random.default_rng(0)), keep="left")
